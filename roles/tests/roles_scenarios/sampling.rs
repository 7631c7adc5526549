//! The fast path (`train::sampler`, one robot on its own field) and the `policy_trainer` role
//! (in a team, through the tracker and its skills) sample the same way: with the same seed and
//! settings on the same field they give the same samples, border returns included.

use std::sync::{Arc, Mutex};

use engine::world::TeamColor;
use learn::presets::MoveReward;
use learn::rollout::SamplingSettings;
use msgs::stp::LearningSamples;
use rand::SeedableRng;
use roles::policy_trainer::PolicyTrainerParams;
use roles::{RoleSpec, TeamConfig};
use sim::{ModelKind, SimConfig, Simulator};
use skills::{MoveSkill, SkillCommand};

const SEED: u64 = 5;
const SAMPLES: usize = 600;

fn settings() -> SamplingSettings {
    SamplingSettings {
        sample_period_s: 0.04,
        reset_probability: 0.05,
        // Long moves, so the border sends the robot back now and then.
        target_distance: (0.05, 4.0),
        border_margin: 0.3,
    }
}

/// The role's samples: a team of one `policy_trainer` on the field `train::field_robot` makes.
fn role_samples() -> Vec<LearningSamples> {
    let mut config = SimConfig::builtin().expect("config");
    config.model = ModelKind::Ideal;
    config.realism = config.realism_source.load("none").expect("profile");
    config.seed = SEED;
    config.robots.yellow = 1;
    config.robots.blue = 0;
    config.referee.enabled = false;
    let mut sim = Simulator::new(config);
    let got = Arc::new(Mutex::new(Vec::new()));
    let sink_got = got.clone();
    let sink: roles::SampleSink = Arc::new(move |b| {
        if let Ok(mut v) = sink_got.lock() {
            v.push(b);
        }
    });
    let s = settings();
    let params: PolicyTrainerParams = ron::from_str(&format!(
        "(seed: {SEED}, batch: 1, reset_probability: {}, sample_period_s: {}, target_distance: ({}, {}), border_margin: {})",
        s.reset_probability, s.sample_period_s, s.target_distance.0, s.target_distance.1, s.border_margin
    ))
    .expect("parameters");
    let mut team = roles::build::team(
        TeamConfig::new(TeamColor::Yellow, SkillCommand::halt(), MoveSkill::PdMove),
        None,
        &skills::policy_store::PolicyStore::awaiting_announcement(),
        sink,
    )
    .expect("team");
    team.set_roles("train", &[RoleSpec::PolicyTrainer(params)])
        .expect("play");
    while got.lock().map(|g| g.len()).unwrap_or(0) < SAMPLES && sim.time() < 600.0 {
        let out = team.on_vision(&sim.vision_frame()).expect("a good frame");
        sim.receive_commands(TeamColor::Yellow, &out.commands);
        sim.advance();
    }
    let v = got.lock().expect("samples").clone();
    v
}

#[test]
fn the_fast_path_and_the_policy_trainer_give_the_same_samples() {
    let role = role_samples();
    assert!(role.len() >= SAMPLES, "only {} samples", role.len());
    let mut field =
        train::field_robot::FieldRobot::new(ModelKind::Ideal, "none", SEED).expect("field");
    // The trainer's generator: its seed mixed with the robot id (0).
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(SEED);
    let mut behaviour = train::sampler::Behaviour::Noisy {
        base: Some(train::config::pd_base(0.0)),
        noise: [0.4, 0.4, 1.0],
    };
    let (fast, stats) = train::sampler::collect(
        &mut field,
        &mut behaviour,
        &settings(),
        &MoveReward::default(),
        SAMPLES,
        &mut rng,
    )
    .expect("samples");
    assert!(
        stats.border_returns >= 1,
        "no border return to compare: {stats:?}"
    );
    for (i, batch) in role.iter().take(SAMPLES).enumerate() {
        let row = |m: &faer::Mat<f64>| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>();
        assert_eq!(batch.states[0], row(&fast.states), "state of sample {i}");
        assert_eq!(batch.actions[0], row(&fast.actions), "action of sample {i}");
        assert_eq!(
            batch.next_states[0],
            row(&fast.next_states),
            "next state of sample {i}"
        );
        assert_eq!(batch.rewards[0], fast.rewards[i], "reward of sample {i}");
        let means = fast.behaviour_means.as_ref().expect("means");
        assert_eq!(batch.mean_actions[0], row(means), "mean of sample {i}");
    }
}
