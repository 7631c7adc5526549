//! Simulator speed: in-process physics, and lockstep over memq:// and udpm:// with two scripted
//! teams answering every frame. Figures are time per simulated second; the real-time factor is
//! its inverse.

use std::sync::atomic::{AtomicBool, AtomicU16, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{RobotCommand, TeamCommands, Twist2d, VisionFrame};
use sim::robot::Command;
use sim::{ModelKind, NodeOptions, Peer, SimConfig, SimNode, Simulator, TeamColor, WaitFor};

fn config(model: ModelKind) -> SimConfig {
    let mut config = SimConfig::builtin().expect("built-in config");
    config.model = model;
    config.referee.enabled = true;
    config
}

/// A robot-frame command that chases a point running round a 0.6 m circle about the robot's
/// kickoff spot (at about 1.3 m/s) while turning: all robots always move, as in a match, and
/// neighbours brush each other now and then.
fn chase(sim: &Simulator, team: TeamColor, id: u32, k: usize) -> [f64; 3] {
    let Some(i) = sim.world.robot_index(team, id) else {
        return [0.0; 3];
    };
    let robot = &sim.world.robots[i];
    let side = if team == TeamColor::Blue { 1.0 } else { -1.0 };
    let home = sim::geometry::Vec2::new(
        side * (0.9 + 0.5 * (id % 3) as f64),
        (id as f64 - 2.5) * 0.9,
    );
    let phase = k as f64 * 0.02 + id as f64;
    let target = home + sim::geometry::Vec2::new(phase.cos(), phase.sin()) * 0.6;
    let error = target - robot.position;
    let (s, c) = robot.heading.sin_cos();
    let local =
        sim::geometry::Vec2::new(c * error.x + s * error.y, -s * error.x + c * error.y) * 4.0;
    [local.x, local.y, 1.0 - 0.5 * (phase * 0.5).sin()]
}

/// The same pattern for a team that only knows the frame: a fixed robot-frame swirl.
fn swirl(n: usize, id: u32) -> [f64; 3] {
    let phase = n as f64 * 0.02 + id as f64;
    [1.0 * phase.cos(), 1.0 * phase.sin(), 1.0]
}

fn in_process(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_in_process");
    for model in [ModelKind::Wheels, ModelKind::Ideal] {
        let mut sim = Simulator::new(config(model));
        let mut k = 0usize;
        group.bench_function(
            format!("{model:?}_12_robots_1ms_per_sim_second").to_lowercase(),
            |b| {
                b.iter(|| {
                    for _ in 0..100 {
                        for team in TeamColor::BOTH {
                            for id in 0..6 {
                                let command = Command {
                                    velocity: chase(&sim, team, id, k),
                                    ..Command::default()
                                };
                                sim.set_command(team, id, command);
                            }
                        }
                        sim.advance();
                        k += 1;
                    }
                    sim.vision_frame()
                })
            },
        );
    }
    let mut sim = Simulator::new(config(ModelKind::Wheels));
    group.bench_function("vision_frame_12_robots", |b| b.iter(|| sim.vision_frame()));
    group.finish();
}

/// A team that answers every vision frame for its six robots.
struct ScriptedTeam {
    lcm: Lcm,
    team: TeamColor,
    vision: lcm_rs::Subscription<lcm_rs::Received<VisionFrame>>,
    answered: Arc<AtomicU64>,
}

impl ScriptedTeam {
    fn new(lcm: Lcm, team: TeamColor, answered: Arc<AtomicU64>) -> ScriptedTeam {
        let vision = lcm
            .subscribe_message::<VisionFrame>(channels::VISION)
            .expect("subscribe");
        vision.set_queue_capacity(0);
        ScriptedTeam {
            lcm,
            team,
            vision,
            answered,
        }
    }

    fn answer(&self, frame: &VisionFrame) {
        let channel = match self.team {
            TeamColor::Yellow => channels::COMMANDS_YELLOW,
            TeamColor::Blue => channels::COMMANDS_BLUE,
        };
        let n = frame.frame_number;
        let commands = TeamCommands {
            frame_number: n,
            team: self.team.index() as i8,
            num_commands: 6,
            commands: (0..6)
                .map(|id| {
                    let [vx, vy, omega] = swirl(n as usize, id);
                    RobotCommand {
                        id: id as i32,
                        velocity: Twist2d { vx, vy, omega },
                        ..RobotCommand::default()
                    }
                })
                .collect(),
        };
        self.lcm
            .publish_message(channel, &commands)
            .expect("publish");
        self.answered.fetch_add(1, Ordering::Relaxed);
    }

    /// On a thread of its own; with `own_dispatch` it handles its own LCM instance (a separate
    /// node), otherwise the simulator dispatches the shared one and wakes it.
    fn spawn(self, own_dispatch: bool, stop: Arc<AtomicBool>) -> thread::JoinHandle<()> {
        thread::spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                if own_dispatch {
                    self.lcm
                        .handle_timeout(Duration::from_millis(50))
                        .expect("handle");
                    while let Some(received) = self.vision.try_recv() {
                        self.answer(&received.message);
                    }
                } else if let Some(received) = self.vision.recv_timeout(Duration::from_millis(50)) {
                    self.answer(&received.message);
                }
            }
        })
    }
}

impl Peer for ScriptedTeam {
    fn pump(&mut self) -> Result<(), String> {
        while let Some(received) = self.vision.try_recv() {
            self.answer(&received.message);
        }
        Ok(())
    }
    fn name(&self) -> String {
        format!("scripted {} team", self.team.name())
    }
}

/// How the two teams run beside the simulator.
#[derive(Clone, Copy, PartialEq)]
enum Teams {
    /// On the simulator's thread, sharing its memq:// instance.
    Embedded,
    /// On threads of their own, sharing the simulator's instance.
    Threads,
    /// On threads with LCM instances of their own (as separate processes would).
    Nodes,
}

fn udpm_url() -> String {
    static NEXT: AtomicU16 = AtomicU16::new(0);
    let port =
        21000 + (std::process::id() % 1000) as u16 * 8 + NEXT.fetch_add(1, Ordering::Relaxed);
    format!("udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304")
}

/// Runs `frames` lockstep frames with two scripted teams; returns the wall time and the number
/// of frames that timed out (a lost frame or answer).
fn lockstep(url: &str, teams: Teams, frames: u64) -> (Duration, u64) {
    let sim_lcm = Lcm::new(url).expect("lcm");
    let stop = Arc::new(AtomicBool::new(false));
    let answered = Arc::new(AtomicU64::new(0));
    let options = NodeOptions {
        wait_for: WaitFor::Teams(TeamColor::BOTH.to_vec()),
        max_frames: Some(frames),
        max_sim_time: None,
    };
    let mut threads = Vec::new();
    let mut peers = Vec::new();
    for team in TeamColor::BOTH {
        let lcm = match teams {
            Teams::Nodes => Lcm::new(url).expect("team lcm"),
            _ => sim_lcm.clone(),
        };
        let scripted = ScriptedTeam::new(lcm, team, answered.clone());
        match teams {
            Teams::Embedded => peers.push(scripted),
            Teams::Threads => threads.push(scripted.spawn(false, stop.clone())),
            Teams::Nodes => threads.push(scripted.spawn(true, stop.clone())),
        }
    }
    let mut node =
        SimNode::new(Simulator::new(config(ModelKind::Wheels)), sim_lcm, options).expect("node");
    for peer in peers {
        node.add_peer(Box::new(peer));
    }
    let started = Instant::now();
    let stats = node.run().expect("run");
    let elapsed = started.elapsed();
    stop.store(true, Ordering::Relaxed);
    for t in threads {
        t.join().expect("team");
    }
    (elapsed, stats.lockstep_timeouts)
}

fn lockstep_benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_lockstep");
    group.sample_size(10);
    // 100 frames of 10 ms: one simulated second per iteration.
    for (name, teams) in [
        ("memq_embedded_teams_per_sim_second", Teams::Embedded),
        ("memq_team_threads_per_sim_second", Teams::Threads),
    ] {
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let (elapsed, timeouts) = lockstep("memq://", teams, 100);
                    assert_eq!(timeouts, 0, "memq lockstep lost frames");
                    total += elapsed;
                }
                total
            })
        });
    }
    // udpm: each iteration is 10,000 frames (100 simulated seconds), 10 samples = 100,000 frames.
    let lost = Arc::new(AtomicU64::new(0));
    let frames_run = Arc::new(AtomicU64::new(0));
    group.bench_function("udpm_two_teams_per_100_sim_seconds", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let (elapsed, timeouts) = lockstep(&udpm_url(), Teams::Nodes, 10_000);
                lost.fetch_add(timeouts, Ordering::Relaxed);
                frames_run.fetch_add(10_000, Ordering::Relaxed);
                total += elapsed;
            }
            total
        })
    });
    group.finish();
    println!(
        "udpm lockstep: {} frames answered late or lost out of {}",
        lost.load(Ordering::Relaxed),
        frames_run.load(Ordering::Relaxed)
    );
}

criterion_group!(benches, in_process, lockstep_benches);
criterion_main!(benches);
