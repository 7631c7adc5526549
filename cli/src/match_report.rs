//! The report of a match, one type for the embedded match and the match of separate processes:
//! what the simulator counted on its truth (score, kicks, shots, passes, goals, possession,
//! collisions, and per team the rules kept or broken: STOP speed and distance, defense areas,
//! crash fouls, ball placements) and what each team measured (time to position).

use engine::arrivals::ArrivalSummary;
use serde::{Deserialize, Serialize};
use sim::placement::PlacementReport;
use sim::referee::GameEvent;
use sim::watch::MatchWatch;
use sim::{SimStats, Simulator};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamReport {
    pub score: i32,
    pub kicks: u64,
    /// Kicks aimed into the mouth of the goal the team attacks.
    pub shots: u64,
    /// Kicks whose next touch is a team-mate's.
    pub passes: u64,
    /// From a new move target to within 0.1 m of it, as the team measured it.
    pub time_to_position: Option<ArrivalSummary>,
    pub possession_share: f64,
    pub stop_speed_violation_robot_frames: u64,
    /// Robot-frames closer than 0.5 m to the ball (centre to centre) in STOP after the braking
    /// grace, and in the other team's kickoffs and free kicks (`MatchWatch`).
    #[serde(default)]
    pub stop_distance_violation_robot_frames: u64,
    /// Robot-robot collisions (as `robot_collisions` counts them) in which this team's robot
    /// was the faster along the line between the centres; the two teams' sum is
    /// `robot_collisions`.
    #[serde(default)]
    pub collisions_at_fault: u64,
    /// Crashes with the other team that the rules make this team's foul (closing faster than
    /// 1.5 m/s, this robot the faster; a drawn one counts for both).
    #[serde(default)]
    pub collision_fouls: u64,
    /// Hulls of this team's robots entering a defense area (but the goalie its own), each
    /// entry once.
    #[serde(default)]
    pub defense_area_entries: u64,
    /// Robot-frames spent inside.
    #[serde(default)]
    pub defense_area_robot_frames: u64,
    /// Robot-frames too close to the other team's ball placement for longer than the rules
    /// allow.
    #[serde(default)]
    pub placement_interference_robot_frames: u64,
    /// This team's ball placements.
    #[serde(default)]
    pub placements: PlacementReport,
    /// Robots it fielded at the start.
    #[serde(default = "six")]
    pub robots: u32,
    /// The team file.
    pub config: String,
}

fn six() -> u32 {
    6
}

fn six_each() -> [u32; 2] {
    [6, 6]
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    pub time_s: f64,
    pub team: String,
}

/// What the simulator counted (`stp sim --json` writes it; the embedded match reads it off the
/// simulator it ran).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSummary {
    pub sim_seconds: f64,
    pub frames: u64,
    /// Yellow, blue.
    pub score: [i32; 2],
    /// Robots on the field at the start, yellow, blue.
    #[serde(default = "six_each")]
    pub robots: [u32; 2],
    pub kicks: [u64; 2],
    pub shots: [u64; 2],
    pub passes: [u64; 2],
    pub goals: Vec<Goal>,
    pub balls_out: u64,
    /// Open play stopped and restarted because the ball did not move for 10 s.
    #[serde(default)]
    pub no_progress: u64,
    pub robot_collisions: u64,
    /// Per team, as in `TeamReport`.
    #[serde(default)]
    pub collisions_at_fault: [u64; 2],
    #[serde(default)]
    pub collision_fouls: [u64; 2],
    #[serde(default)]
    pub placements: [PlacementReport; 2],
    pub lockstep_timeouts: u64,
    pub commands_applied: u64,
    pub commands_lost: u64,
    pub commands_rejected: u64,
    pub controls_applied: u64,
    pub controls_rejected: u64,
    pub watch: MatchWatch,
}

impl SimSummary {
    /// The summary of a simulator that has run (its game events are taken).
    pub fn of(sim: &mut Simulator, stats: &SimStats, watch: &MatchWatch) -> SimSummary {
        let goals = sim
            .take_events()
            .into_iter()
            .filter_map(|(t, e)| match e {
                GameEvent::Goal { scored_by } => Some(Goal {
                    time_s: t,
                    team: scored_by.name().into(),
                }),
                _ => None,
            })
            .collect();
        let events = &sim.world.events;
        SimSummary {
            sim_seconds: sim.time(),
            frames: stats.frames,
            score: sim.referee.score,
            robots: [sim.config().robots.yellow, sim.config().robots.blue],
            kicks: events.kicks_by_team,
            shots: events.shots_by_team,
            passes: events.passes_by_team,
            goals,
            balls_out: stats.balls_out,
            no_progress: stats.no_progress,
            robot_collisions: sim.world.collisions,
            collisions_at_fault: stats.collisions_at_fault,
            collision_fouls: stats.collision_fouls,
            placements: sim.referee.placements.clone().map(|p| p.report()),
            lockstep_timeouts: stats.lockstep_timeouts,
            commands_applied: stats.commands_applied,
            commands_lost: stats.commands_lost,
            commands_rejected: stats.commands_rejected,
            controls_applied: stats.controls_applied,
            controls_rejected: stats.controls_rejected,
            watch: watch.clone(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatchReport {
    pub yellow: TeamReport,
    pub blue: TeamReport,
    pub robot_collisions: u64,
    pub goals: Vec<Goal>,
    pub balls_out: u64,
    /// Restarts for no progress (the ball still for 10 s in open play).
    #[serde(default)]
    pub no_progress: u64,
    /// Both teams'.
    pub kicks: u64,
    pub minutes: f64,
    pub seed: u64,
    pub model: String,
    pub realism: String,
    /// `memq://`: one process; otherwise the URL the processes met on.
    pub url: String,
    pub sim_seconds: f64,
    pub wall_seconds: f64,
    pub frames: u64,
    pub lockstep_timeouts: u64,
    /// Robot commands the simulator applied, both teams (12 a frame when neither misses one).
    #[serde(default)]
    pub commands_applied: u64,
    pub commands_rejected: u64,
    pub version: String,
}

/// How a match was set up, for its report.
pub struct Setup<'a> {
    pub configs: [&'a std::path::Path; 2],
    pub minutes: f64,
    pub seed: u64,
    pub model: String,
    pub realism: String,
    pub url: String,
}

impl MatchReport {
    pub fn new(
        setup: &Setup<'_>,
        sim: &SimSummary,
        arrivals: [Option<ArrivalSummary>; 2],
        wall_seconds: f64,
    ) -> MatchReport {
        let [yellow, blue] = arrivals;
        let team = |i: usize, time_to_position| TeamReport {
            score: sim.score[i],
            kicks: sim.kicks[i],
            shots: sim.shots[i],
            passes: sim.passes[i],
            time_to_position,
            possession_share: sim.watch.possession_share(i),
            stop_speed_violation_robot_frames: sim.watch.stop_speed_violations[i],
            stop_distance_violation_robot_frames: sim.watch.stop_distance_violations[i],
            collisions_at_fault: sim.collisions_at_fault[i],
            collision_fouls: sim.collision_fouls[i],
            defense_area_entries: sim.watch.defense_area_entries[i],
            defense_area_robot_frames: sim.watch.defense_area_robot_frames[i],
            placement_interference_robot_frames: sim.watch.placement_interference_robot_frames[i],
            placements: sim.placements[i].clone(),
            robots: sim.robots[i],
            config: setup.configs[i].display().to_string(),
        };
        MatchReport {
            yellow: team(0, yellow),
            blue: team(1, blue),
            robot_collisions: sim.robot_collisions,
            goals: sim.goals.clone(),
            balls_out: sim.balls_out,
            no_progress: sim.no_progress,
            kicks: sim.kicks[0] + sim.kicks[1],
            minutes: setup.minutes,
            seed: setup.seed,
            model: setup.model.clone(),
            realism: setup.realism.clone(),
            url: setup.url.clone(),
            sim_seconds: sim.sim_seconds,
            wall_seconds,
            frames: sim.frames,
            lockstep_timeouts: sim.lockstep_timeouts,
            commands_applied: sim.commands_applied,
            commands_rejected: sim.commands_rejected,
            version: env!("CARGO_PKG_VERSION").into(),
        }
    }

    /// A few lines for the terminal: one row per team, then the match's figures.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<8}{:>7}{:>7}{:>8}{:>7}{:>12}{:>16}{:>12}\n",
            "team", "score", "shots", "passes", "kicks", "possession", "to position s", "STOP fast"
        );
        for (name, t) in [("yellow", &self.yellow), ("blue", &self.blue)] {
            let to_position = t
                .time_to_position
                .as_ref()
                .and_then(|a| a.mean_time_to_position_s)
                .map_or("-".to_string(), |s| format!("{s:.2}"));
            out += &format!(
                "{:<8}{:>7}{:>7}{:>8}{:>7}{:>12.2}{:>16}{:>12}\n",
                name,
                t.score,
                t.shots,
                t.passes,
                t.kicks,
                t.possession_share,
                to_position,
                t.stop_speed_violation_robot_frames,
            );
        }
        out += &format!(
            "{:<8}{:>11}{:>7}{:>13}{:>11}{:>11}{:>18}\n",
            "team", "at fault", "fouls", "area entries", "STOP near", "placed", "placement s"
        );
        for (name, t) in [("yellow", &self.yellow), ("blue", &self.blue)] {
            let p = &t.placements;
            out += &format!(
                "{:<8}{:>11}{:>7}{:>13}{:>11}{:>11}{:>18}\n",
                name,
                t.collisions_at_fault,
                t.collision_fouls,
                t.defense_area_entries,
                t.stop_distance_violation_robot_frames,
                format!("{}/{}", p.succeeded, p.succeeded + p.failed),
                p.median_time_s
                    .map_or("-".to_string(), |s| format!("{s:.1} median")),
            );
        }
        out += &format!(
            "{:.1} simulated minutes in {:.1} s wall; {} balls out, {} no-progress restarts, {} robot collisions, {} frames, {:.1} robot commands a frame, {} lockstep timeouts\n",
            self.sim_seconds / 60.0,
            self.wall_seconds,
            self.balls_out,
            self.no_progress,
            self.robot_collisions,
            self.frames,
            self.commands_applied as f64 / self.frames.max(1) as f64,
            self.lockstep_timeouts
        );
        out
    }
}
