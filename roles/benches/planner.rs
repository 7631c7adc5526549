//! The path planner for one robot, on the worlds of a real game (six against six, both teams
//! planning): every robot of yellow planned on every frame, with its target where the game's
//! roles sent it.

#[path = "../tests/roles_scenarios/support/mod.rs"]
mod support;

use criterion::{criterion_group, criterion_main, Criterion};
use engine::planner::Planner;
use engine::tracker::TrackerConfig;
use engine::world::{TeamColor, World, WorldModel};
use sim::{ModelKind, SimConfig, Simulator};

/// 20 s of a game: yellow's world and its robots' move targets on every frame.
fn game_worlds() -> Vec<(World, Vec<(u32, engine::geometry::Pose)>)> {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    let mut sim = Simulator::new(config);
    let mut yellow = support::team_with(TeamColor::Yellow, None);
    let mut blue = support::team_with(TeamColor::Blue, None);
    let mut model = WorldModel::new(
        TeamColor::Yellow,
        TrackerConfig::default(),
        vocab::FieldConfig::division_b(),
        vocab::robot::builtin().clone(),
    );
    let mut worlds = Vec::new();
    for _ in 0..2000 {
        let step = support::game_step(&mut sim, &mut yellow, &mut blue);
        model.on_referee(&step.referee);
        let world = model.on_vision(&step.frame).expect("a good frame");
        let targets = step
            .yellow
            .telemetry
            .robots
            .iter()
            .filter(|r| r.has_target)
            .map(|r| {
                let t = &r.target;
                (r.id as u32, engine::geometry::Pose::new(t.x, t.y, t.theta))
            })
            .collect();
        worlds.push((world, targets));
    }
    worlds
}

fn bench(c: &mut Criterion) {
    let worlds = game_worlds();
    let mut planners: Vec<Planner> = (0..16).map(|_| Planner::default()).collect();
    let plan_all = |planners: &mut Vec<Planner>, world: &World, targets: &[(u32, _)]| {
        for &(id, target) in targets {
            let Some(robot) = world.our_robot(id) else {
                continue;
            };
            criterion::black_box(planners[id as usize].plan(
                world,
                id,
                robot.pose,
                robot.velocity,
                target,
            ));
        }
    };
    let mut k = 0;
    c.bench_function("planner_all_robots_of_a_frame", |b| {
        b.iter(|| {
            let (world, targets) = &worlds[k % worlds.len()];
            k += 1;
            plan_all(&mut planners, world, targets)
        })
    });
    // Per robot.
    let mut planners: Vec<Planner> = (0..16).map(|_| Planner::default()).collect();
    let mut times = Vec::new();
    for (world, targets) in &worlds {
        for &(id, target) in targets {
            let Some(robot) = world.our_robot(id) else {
                continue;
            };
            let started = std::time::Instant::now();
            criterion::black_box(planners[id as usize].plan(
                world,
                id,
                robot.pose,
                robot.velocity,
                target,
            ));
            times.push(started.elapsed().as_secs_f64() * 1e6);
        }
    }
    support::print_percentiles("planner per robot, plans", times);
}

criterion_group!(benches, bench);
criterion_main!(benches);
