#!/usr/bin/env python3
"""An LCM client in Python, independent of the project's Rust code: it uses the PyPI `lcm`
module and Python types that `lcm-gen -p` generates from msgs/lcmtypes/.

  lcm_client.py listen URL TYPES_DIR COUNT   print one JSON line per message: channel, type,
                                              and the message re-encoded by Python (hex)
  lcm_client.py publish URL TYPES_DIR        publish a few fixed messages
"""
import importlib
import json
import pkgutil
import sys
import time

import lcm


def load_types(types_dir):
    sys.path.insert(0, types_dir)
    package = importlib.import_module("stp")
    classes = {}
    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module("stp." + info.name)
        cls = getattr(module, info.name)
        classes[cls._get_packed_fingerprint()] = cls
    return classes


def normalise(value):
    """Debian's lcm-gen 1.3.1 writes Python-2-era code that decodes boolean arrays into a
    `map` object, which its own encoder cannot slice on Python 3. Turn those into lists."""
    if isinstance(value, map):
        value = list(value)
    if isinstance(value, (list, tuple)):
        return [normalise(v) for v in value]
    if hasattr(value, "__slots__"):
        for name in value.__slots__:
            setattr(value, name, normalise(getattr(value, name)))
    return value


def listen(url, types_dir, count):
    classes = load_types(types_dir)
    lc = lcm.LCM(url)
    seen = []

    def handler(channel, data):
        cls = classes.get(data[:8])
        record = {"channel": channel, "type": None}
        if cls is not None:
            msg = normalise(cls.decode(data))
            record["type"] = "stp." + cls.__name__
            record["reencoded"] = msg.encode().hex()
        seen.append(record)
        print(json.dumps(record), flush=True)

    lc.subscribe("SELFCHECK_.*", handler)
    print("ready", file=sys.stderr, flush=True)
    deadline = time.time() + 20
    while len(seen) < count and time.time() < deadline:
        lc.handle_timeout(100)
    return 0 if len(seen) >= count else 1


def publish(url, types_dir):
    load_types(types_dir)
    from stp.pose2d import pose2d
    from stp.twist2d import twist2d
    from stp.vision_frame import vision_frame
    from stp.vision_robot import vision_robot
    from stp.referee_state import referee_state
    from stp.skill_request import skill_request

    lc = lcm.LCM(url)
    frame = vision_frame()
    frame.frame_number = 77
    frame.sim_time = 1.25
    frame.ball_visible = True
    frame.ball_position = [0.5, -0.25, 0.0]
    for i in range(2):
        r = vision_robot()
        r.team = vision_frame.TEAM_BLUE
        r.id = 3 + i
        r.visible = True
        r.pose = pose2d()
        r.pose.x, r.pose.y, r.pose.theta = 1.0 + i, -2.0, 0.5
        r.velocity = twist2d()
        r.velocity.vx = 0.75
        frame.robots.append(r)
    frame.num_robots = len(frame.robots)

    ref = referee_state()
    ref.command = referee_state.PREPARE_KICKOFF_BLUE
    ref.score = [2, 1]
    ref.goalie_id = [0, 5]
    ref.designated_position = [1.5, 0.0]

    req = skill_request()
    req.robot_id = 4
    req.skill = "pd_move"
    req.parameters = "(target: (x: 1.0, y: 0.5, theta: 0.0))"

    for _ in range(50):
        lc.publish("VISION", frame.encode())
        lc.publish("REFEREE", ref.encode())
        lc.publish("SKILL_REQUEST", req.encode())
        time.sleep(0.1)
    return 0


if __name__ == "__main__":
    mode, url, types_dir = sys.argv[1], sys.argv[2], sys.argv[3]
    if mode == "listen":
        sys.exit(listen(url, types_dir, int(sys.argv[4])))
    sys.exit(publish(url, types_dir))
