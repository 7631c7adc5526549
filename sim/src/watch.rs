//! What a match report counts on the simulator's truth every frame, in one place for the
//! embedded match and `stp sim --json`: per team, robot-frames faster than the STOP speed and
//! closer to the ball than the rules allow, entries into the defense areas, interference with
//! the other team's ball placement, and possession (frames since each team last touched the
//! ball). Collisions are judged every physics step (`SimStats`), placements by the referee.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use tracing::{debug, info};
use vocab::rules::{
    PLACEMENT_INTERFERENCE_DISTANCE, PLACEMENT_INTERFERENCE_GRACE_S, STOP_BALL_DISTANCE,
    STOP_BRAKING_GRACE_S, STOP_MAX_SPEED,
};
use vocab::{RefereeCommand, TeamColor};

use crate::geometry::Vec2;
use crate::robot::Robot;
use crate::Simulator;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MatchWatch {
    /// Per team (yellow, blue): robot-frames above `STOP_MAX_SPEED` more than
    /// `STOP_BRAKING_GRACE_S` into a STOP.
    pub stop_speed_violations: [u64; 2],
    /// Per team: frames in which it was the last to touch the ball.
    pub possession_frames: [u64; 2],
    /// Per team: robot-frames with the robot's centre closer than `STOP_BALL_DISTANCE` to the
    /// ball's more than `STOP_BRAKING_GRACE_S` into a STOP, or into a kickoff or free kick of
    /// the other team (the rules' "Defender Too Close To Ball"), or after the simulator put the
    /// ball down (it may lie beside a robot).
    #[serde(default)]
    pub stop_distance_violations: [u64; 2],
    /// Per team: a robot's hull entering a defense area, other than the team's goalie entering
    /// its own; each entry once, however long the robot stays.
    #[serde(default)]
    pub defense_area_entries: [u64; 2],
    /// Per team: robot-frames with such a robot inside a defense area.
    #[serde(default)]
    pub defense_area_robot_frames: [u64; 2],
    /// Per team: robot-frames during the other team's ball placement with the robot's centre
    /// closer than `PLACEMENT_INTERFERENCE_DISTANCE` to the line from the ball to the
    /// designated position for longer than `PLACEMENT_INTERFERENCE_GRACE_S` (the rules' "Ball
    /// Placement Interference").
    #[serde(default)]
    pub placement_interference_robot_frames: [u64; 2],
    /// The referee command counter last seen and when that command began.
    #[serde(skip)]
    command_since: Option<(i32, f64)>,
    /// The team whose kickoff the NORMAL_START after PREPARE_KICKOFF belongs to.
    #[serde(skip)]
    kickoff_by: Option<TeamColor>,
    #[serde(skip)]
    robots: BTreeMap<(usize, u32), Tracked>,
}

/// What the watch remembers of one robot between frames.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Tracked {
    /// Inside the defense area at positive x, at negative x.
    inside: [bool; 2],
    /// Too close to the placement's line since.
    interfering_since: Option<f64>,
    /// Too close to the ball against the rules since (for logging episodes, not frames).
    too_close_since: Option<f64>,
}

const SIDES: [f64; 2] = [1.0, -1.0];

impl MatchWatch {
    /// After every frame.
    pub fn observe(&mut self, sim: &Simulator) {
        let time = sim.time();
        let referee = &sim.referee;
        let command = referee.command;
        let since = match self.command_since {
            Some((counter, since)) if counter == referee.command_counter => since,
            _ => {
                self.command_since = Some((referee.command_counter, time));
                time
            }
        };
        if let RefereeCommand::PrepareKickoff(team) = command {
            self.kickoff_by = Some(team);
        }
        let after_grace = time - since > STOP_BRAKING_GRACE_S;
        // A ball the simulator just put down (on the centre spot, on a free kick's spot) may lie
        // beside a robot: the grace to keep off it starts then.
        let ball_since = referee.put_down_at().map_or(since, |at| at.max(since));
        let ball_grace_over = time - ball_since > STOP_BRAKING_GRACE_S;
        if command == RefereeCommand::Stop && after_grace {
            for r in &sim.world.robots {
                if r.velocity.norm() > STOP_MAX_SPEED {
                    self.stop_speed_violations[r.team.index()] += 1;
                }
            }
        }
        if let Some(team) = sim.world.events.last_team() {
            self.possession_frames[team.index()] += 1;
        }
        if !referee.config().enabled {
            // Without a referee there are no rules to keep (training, skill benches).
            return;
        }
        for r in &sim.world.robots {
            let mut tracked = self
                .robots
                .remove(&(r.team.index(), r.id))
                .unwrap_or_default();
            self.watch_areas(sim, r, &mut tracked);
            let close = (r.position - sim.world.ball.position).norm() < STOP_BALL_DISTANCE;
            let violating = close && ball_grace_over && self.keeps_off(command, r.team);
            if violating {
                self.stop_distance_violations[r.team.index()] += 1;
            }
            log_too_close(sim, r, violating, &mut tracked.too_close_since);
            self.watch_placement(sim, r, &mut tracked);
            self.robots.insert((r.team.index(), r.id), tracked);
        }
    }

    /// Whether the rules keep `team` `STOP_BALL_DISTANCE` from the ball under `command`.
    fn keeps_off(&self, command: RefereeCommand, team: TeamColor) -> bool {
        match command {
            RefereeCommand::Stop => true,
            RefereeCommand::PrepareKickoff(kicker) | RefereeCommand::DirectFree(kicker) => {
                team != kicker
            }
            RefereeCommand::NormalStart => self.kickoff_by.is_some_and(|kicker| team != kicker),
            // Placement interference is watched apart; in play there is no such rule.
            _ => false,
        }
    }

    /// Defense-area entries: the robot's hull (a circle) past the area's lines.
    fn watch_areas(&mut self, sim: &Simulator, r: &Robot, tracked: &mut Tracked) {
        let field = &sim.world.field.config;
        let radius = sim.world.robot_config.radius;
        let goalie = sim.referee.goalie_id[r.team.index()] == r.id as i32;
        let own = sim.referee.own_side(r.team);
        let mut inside_any = false;
        for (k, side) in SIDES.into_iter().enumerate() {
            let (x, y) = field.nearest_in_penalty_area(r.position.x, r.position.y, side);
            let inside = !(goalie && side == own)
                && Vec2::new(x - r.position.x, y - r.position.y).norm() < radius;
            if inside && !tracked.inside[k] {
                self.defense_area_entries[r.team.index()] += 1;
                info!(
                    "t={:.2}: {} {} entered the defense area at {} x in {} (at {:.3}, {:.3})",
                    sim.time(),
                    r.team.name(),
                    r.id,
                    if side > 0.0 { "positive" } else { "negative" },
                    sim.referee.command,
                    r.position.x,
                    r.position.y
                );
            }
            tracked.inside[k] = inside;
            inside_any |= inside;
        }
        if inside_any {
            self.defense_area_robot_frames[r.team.index()] += 1;
        }
    }

    /// Interference with the other team's placement.
    fn watch_placement(&mut self, sim: &Simulator, r: &Robot, tracked: &mut Tracked) {
        let Some(placing) = sim.referee.placing() else {
            tracked.interfering_since = None;
            return;
        };
        if placing.team == r.team {
            tracked.interfering_since = None;
            return;
        }
        let ball = sim.world.ball.position;
        let spot = sim.referee.designated_position;
        let close = segment_distance(r.position, ball, spot) < PLACEMENT_INTERFERENCE_DISTANCE;
        if !close {
            tracked.interfering_since = None;
            return;
        }
        let since = *tracked.interfering_since.get_or_insert(sim.time());
        if sim.time() - since > PLACEMENT_INTERFERENCE_GRACE_S {
            let frames = &mut self.placement_interference_robot_frames[r.team.index()];
            if *frames == 0 || sim.time() - since < PLACEMENT_INTERFERENCE_GRACE_S + 0.015 {
                debug!(
                    "t={:.2}: {} {} in {}'s placement (at {:.2}, {:.2}; ball ({:.2}, {:.2}) to \
                     ({:.2}, {:.2}))",
                    sim.time(),
                    r.team.name(),
                    r.id,
                    placing.team.name(),
                    r.position.x,
                    r.position.y,
                    ball.x,
                    ball.y,
                    spot.x,
                    spot.y
                );
            }
            *frames += 1;
        }
    }

    /// A team's share of the frames in which someone had touched the ball.
    pub fn possession_share(&self, team: usize) -> f64 {
        let touched = (self.possession_frames[0] + self.possession_frames[1]).max(1) as f64;
        self.possession_frames[team] as f64 / touched
    }
}

/// A debug line where a robot comes too close to the ball against the rules and where it
/// leaves: who, in which command, how close, how fast, and for how long.
fn log_too_close(sim: &Simulator, r: &Robot, violating: bool, since: &mut Option<f64>) {
    let time = sim.time();
    match (violating, *since) {
        (true, None) => {
            *since = Some(time);
            let ball = &sim.world.ball;
            debug!(
                "t={time:.2}: {} {} {:.2} m from the ball in {} (robot at ({:.2}, {:.2}) \
                 {:.2} m/s, ball at ({:.2}, {:.2}) {:.2} m/s)",
                r.team.name(),
                r.id,
                (r.position - ball.position).norm(),
                sim.referee.command,
                r.position.x,
                r.position.y,
                r.velocity.norm(),
                ball.position.x,
                ball.position.y,
                ball.velocity.norm()
            );
        }
        (false, Some(start)) => {
            *since = None;
            debug!(
                "t={time:.2}: {} {} clear of the ball after {:.2} s",
                r.team.name(),
                r.id,
                time - start
            );
        }
        _ => {}
    }
}

/// From `p` to the segment from `a` to `b`.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let length_sq = ab.norm_squared();
    let t = if length_sq > 1e-12 {
        ((p - a).dot(&ab) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}
