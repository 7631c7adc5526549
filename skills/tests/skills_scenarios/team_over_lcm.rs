//! A team and the simulator in one process over memq:// (the team stepped on the simulator's
//! thread): a SKILL_REQUEST drives one robot with pd_move to its target, telemetry reports it,
//! a release makes it idle again, and bad requests are refused without disturbing anything.

use std::sync::{Arc, Mutex};

use engine::team::{Team, TeamConfig};
use engine::world::TeamColor;
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{SkillRequest, Telemetry};
use sim::{ModelKind, NodeOptions, SimConfig, SimNode, Simulator, WaitFor};

/// A team without roles: only skill requests drive it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
enum NoRoles {}

impl engine::role::RoleSpec for NoRoles {
    fn role_name(&self) -> &'static str {
        match *self {}
    }
    fn role_names() -> &'static [&'static str] {
        &[]
    }
}

type TeamNode = engine::node::TeamNode<engine::team::Team<skills::SkillCommand, NoRoles>>;

/// The team node as a simulator peer.
struct Embedded(Arc<Mutex<TeamNode>>);

impl sim::Peer for Embedded {
    fn pump(&mut self) -> Result<(), String> {
        let mut node = self.0.lock().map_err(|_| "poisoned".to_string())?;
        node.pump().map(|_| ()).map_err(|e| e.to_string())
    }
    fn name(&self) -> String {
        "yellow team".into()
    }
}

fn request(id: i64, robot: i32, skill: &str, parameters: &str, release: bool) -> SkillRequest {
    SkillRequest {
        request_id: id,
        team: 0,
        robot_id: robot,
        release,
        skill: skill.into(),
        parameters: parameters.into(),
    }
}

#[test]
fn a_skill_request_drives_a_robot_to_its_target_and_a_release_stops_it() {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.robots.yellow = 2;
    config.robots.blue = 0;
    config.referee.enabled = false;
    let team = Team::new(
        TeamConfig::new(
            TeamColor::Yellow,
            skills::SkillCommand::halt(),
            skills::MoveSkill::PdMove,
        ),
        skills::registry(),
        engine::role::role_registry(),
    )
    .expect("team");
    let team_node = Arc::new(Mutex::new(
        TeamNode::new(team, lcm.clone()).expect("team node"),
    ));
    let telemetry = lcm
        .subscribe_message::<Telemetry>(channels::TELEMETRY_YELLOW)
        .expect("subscribe");
    telemetry.set_queue_capacity(0);
    let run = |frames: u64, sim: Simulator| {
        let options = NodeOptions {
            wait_for: WaitFor::Teams(vec![TeamColor::Yellow]),
            max_frames: Some(frames),
            max_sim_time: None,
        };
        let mut node = SimNode::new(sim, lcm.clone(), options).expect("sim node");
        node.add_peer(Box::new(Embedded(team_node.clone())));
        let stats = node.run().expect("run");
        assert_eq!(stats.lockstep_timeouts, 0);
        node.into_simulator()
    };
    // Good and bad requests; the bad ones change nothing.
    let target = "(target: (x: 1.0, y: -1.0, theta: 1.2))";
    for r in [
        request(1, 1, "pd_move", target, false),
        request(2, 0, "warp_drive", "()", false),
        request(3, 0, "pd_move", "(target: (x: 1.0,", false),
        request(4, 0, "pd_move", "(target: (x: 1.0, y: 2.0))", false),
    ] {
        lcm.publish_message(channels::SKILL_REQUEST, &r)
            .expect("publish");
    }
    let sim = run(500, Simulator::new(config));
    let truth = |sim: &Simulator, id: u32| {
        let i = sim.world.robot_index(TeamColor::Yellow, id).expect("robot");
        sim.world.robots[i].clone()
    };
    let moved = truth(&sim, 1);
    assert!(
        (moved.position - nalgebra::Vector2::new(1.0, -1.0)).norm() < 0.02,
        "robot 1 at {:?}",
        moved.position
    );
    assert!((moved.heading - 1.2).abs() < 0.035);
    // Robot 0 had only bad requests: it stayed idle where it stood.
    assert!(truth(&sim, 0).velocity.norm() < 1e-6);
    let last = telemetry.drain().pop().expect("telemetry").message;
    let r1 = last.robots.iter().find(|r| r.id == 1).expect("robot 1");
    assert_eq!(
        (r1.skill.as_str(), r1.role.as_str(), r1.status),
        ("pd_move", "requested", 2)
    );
    assert!(r1.has_target && (r1.target.x - 1.0).abs() < 1e-12);
    let r0 = last.robots.iter().find(|r| r.id == 0).expect("robot 0");
    assert_eq!((r0.skill.as_str(), r0.role.as_str()), ("halt", "idle"));
    // A new target for the same skill, then a release half-way: the robot ends at rest short of it.
    lcm.publish_message(
        channels::SKILL_REQUEST,
        &request(
            5,
            1,
            "pd_move",
            "(target: (x: -2.0, y: -1.0, theta: 1.2))",
            false,
        ),
    )
    .expect("publish");
    let sim = run(60, sim);
    assert!(
        truth(&sim, 1).position.x < 0.9,
        "the new target did not take"
    );
    lcm.publish_message(channels::SKILL_REQUEST, &request(6, 1, "", "", true))
        .expect("publish");
    let sim = run(150, sim);
    let stopped = truth(&sim, 1);
    assert!(
        stopped.velocity.norm() < 0.02,
        "still moving at {:?}",
        stopped.velocity
    );
    assert!(
        stopped.position.x < 0.9 && stopped.position.x > -1.9,
        "at {:?}",
        stopped.position
    );
}
