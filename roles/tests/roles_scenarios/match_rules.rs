//! A refereed six-against-six game, both teams planning their moves: no robot but a goalie
//! ever touches a defense area (its hull never past the line), and robots do not collide (contacts closing faster than 0.5 m/s, as the simulator counts
//! them), always.

use crate::support;

use engine::world::TeamColor;
use sim::{ModelKind, SimConfig, Simulator};

/// From `p` to the defense area on side `side` (0 inside it), m.
fn area_distance(field: &vocab::FieldConfig, p: sim::geometry::Vec2, side: f64) -> f64 {
    let (x, y) = field.nearest_in_penalty_area(p.x, p.y, side);
    (x - p.x).hypot(y - p.y)
}

#[test]
fn in_a_game_no_robot_but_the_goalie_touches_a_defense_area_and_none_collide() {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Wheels;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.referee.half_duration_s = 45.0;
    config.seed = 3;
    let mut sim = Simulator::new(config);
    let mut yellow = support::team_with(TeamColor::Yellow, None);
    let mut blue = support::team_with(TeamColor::Blue, None);
    let radius = sim.world.robot_config.radius;
    let mut checked = 0;
    let mut worst = f64::NEG_INFINITY;
    while sim.time() < 90.0 {
        let referee = support::game_step(&mut sim, &mut yellow, &mut blue).referee;
        for r in &sim.world.robots {
            let goalie = referee.goalie_id[r.team.index()] as u32 == r.id;
            for side in [1.0, -1.0] {
                // Our own area is the goalie's; a touch is the hull inside the lines.
                let blue_side = (side > 0.0) == sim.referee.blue_on_positive_half;
                let own = blue_side == (r.team == TeamColor::Blue);
                if goalie && own {
                    continue;
                }
                let past = radius - area_distance(&sim.world.field.config, r.position, side);
                worst = worst.max(past);
                assert!(
                    past <= 0.0,
                    "{:?} {} touches the defense area at x {side}: {:?} (t = {:.2}, {:?})",
                    r.team,
                    r.id,
                    r.position,
                    sim.time(),
                    sim.referee.command
                );
            }
            checked += 1;
        }
        assert_eq!(
            sim.world.collisions,
            0,
            "a collision at t = {:.2} ({:?})",
            sim.time(),
            sim.referee.command
        );
    }
    assert!(checked > 100_000, "{checked} robot-frames checked");
    eprintln!("{checked} robot-frames; the deepest a hull reached past a line: {worst:.4} m");
}
