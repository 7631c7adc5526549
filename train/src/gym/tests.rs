use super::vector::{StepBuffers, VecMoveEnv};
use super::*;
use skills::pd_move::{pd_law, PdGains};

fn config(model: ModelKind) -> MoveEnvConfig {
    let mut c = MoveEnvConfig::builtin().expect("the built-in task");
    c.model = model;
    c
}

/// The PD law on the observation (the state of eq. 1 is what `pd_law` takes).
fn pd(observation: &[f64; OBSERVATION_SIZE]) -> [f64; 3] {
    pd_law(&PdGains::builtin(), observation)
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn the_same_seed_gives_the_same_rollout_and_another_seed_another() {
    let run = |seed: u64| {
        let mut env = MoveEnv::new(config(ModelKind::Wheels), seed).expect("env");
        let mut trace = env.reset(Some(seed)).expect("reset").to_vec();
        for _ in 0..300 {
            let action = pd(&env.observation());
            let step = env.step(action);
            trace.extend(step.observation);
            trace.push(step.reward);
            if step.truncated() {
                trace.extend(env.reset(None).expect("reset"));
            }
        }
        bits(&trace)
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}

#[test]
fn the_pd_law_brings_the_robot_to_its_target_and_the_reward_rises_on_the_way() {
    let mut c = config(ModelKind::Ideal);
    c.sampling.reset_probability = 0.0;
    c.max_episode_s = 8.0;
    let mut env = MoveEnv::new(c, 5).expect("env");
    let first = env.reset(Some(5)).expect("reset");
    let start = first[0].hypot(first[1]);
    let mut rewards = Vec::new();
    let mut end = None;
    while end.is_none() {
        let step = env.step(pd(&env.observation()));
        rewards.push(step.reward);
        end = step.end;
    }
    assert_eq!(end, Some(EpisodeEnd::TimeLimit));
    let last = env.observation();
    assert!(start > 0.05, "a target to go to: {start} m");
    assert!(
        last[0].hypot(last[1]) < 0.02,
        "at the target: {:?} from {start} m",
        last
    );
    assert!(rewards.last() > rewards.first(), "{rewards:?}");
    assert_eq!(
        rewards.len() as u64,
        env.max_episode_steps(),
        "8 s of steps"
    );
}

#[test]
fn an_episode_ends_at_the_border_and_the_next_starts_at_the_centre() {
    let mut c = config(ModelKind::Ideal);
    c.sampling.reset_probability = 0.0;
    let mut env = MoveEnv::new(c, 2).expect("env");
    env.reset(Some(2)).expect("reset");
    let (_, high) = env.action_bounds();
    let mut end = None;
    for _ in 0..1000 {
        // Full speed ahead along the robot's x axis, whatever the target.
        end = env.step([high[0] * 10.0, 0.0, 0.0]).end;
        if end.is_some() {
            break;
        }
    }
    assert_eq!(end, Some(EpisodeEnd::Border));
    assert!(env.truth()[0].abs() > 4.0, "{:?}", env.truth());
    env.reset(None).expect("reset");
    let at = env.truth();
    assert!(at[0].hypot(at[1]) < 1e-9, "at the centre: {at:?}");
}

#[test]
fn a_new_target_comes_with_the_reset_probability() {
    let mut c = config(ModelKind::Ideal);
    c.sampling.reset_probability = 0.25;
    let mut env = MoveEnv::new(c, 9).expect("env");
    env.reset(Some(9)).expect("reset");
    let (mut steps, mut ends) = (0, 0);
    while steps < 4000 {
        let step = env.step(pd(&env.observation()));
        steps += 1;
        if step.end == Some(EpisodeEnd::NewTarget) {
            ends += 1;
            let before = env.target();
            env.reset(None).expect("reset");
            assert_ne!(env.target(), before);
        } else if step.truncated() {
            env.reset(None).expect("reset");
        }
    }
    let rate = ends as f64 / steps as f64;
    assert!((rate - 0.25).abs() < 0.03, "{rate}");
}

#[test]
fn the_vector_equals_single_environments_step_for_step() {
    let n = 4;
    let c = config(ModelKind::Wheels);
    let mut vector = VecMoveEnv::new(c.clone(), n, 11).expect("vector");
    let mut singles: Vec<MoveEnv> = (0..n)
        .map(|k| MoveEnv::new(c.clone(), 11 + k as u64).expect("env"))
        .collect();
    let mut obs = vec![0.0; n * OBSERVATION_SIZE];
    vector.reset(Some(11), &mut obs).expect("reset");
    for (k, env) in singles.iter_mut().enumerate() {
        let o = env.reset(Some(11 + k as u64)).expect("reset");
        assert_eq!(bits(&o), bits(&obs[k * 6..k * 6 + 6]));
    }
    let mut rewards = vec![0.0; n];
    let (mut terminated, mut truncated) = (vec![false; n], vec![false; n]);
    let mut finals = vec![0.0; n * OBSERVATION_SIZE];
    let mut ends = vec![None; n];
    let mut episodes = 0;
    for _ in 0..400 {
        let actions: Vec<f64> = obs
            .chunks_exact(OBSERVATION_SIZE)
            .flat_map(|o| pd(&[o[0], o[1], o[2], o[3], o[4], o[5]]))
            .collect();
        vector
            .step(
                &actions,
                StepBuffers {
                    observations: &mut obs,
                    rewards: &mut rewards,
                    terminated: &mut terminated,
                    truncated: &mut truncated,
                    final_observations: &mut finals,
                    ends: &mut ends,
                },
            )
            .expect("step");
        for (k, env) in singles.iter_mut().enumerate() {
            let a = &actions[k * 3..k * 3 + 3];
            let step = env.step([a[0], a[1], a[2]]);
            assert_eq!(step.reward.to_bits(), rewards[k].to_bits());
            assert_eq!(step.truncated(), truncated[k]);
            assert_eq!(step.end, ends[k]);
            let row = &obs[k * 6..k * 6 + 6];
            if step.truncated() {
                episodes += 1;
                assert_eq!(bits(&step.observation), bits(&finals[k * 6..k * 6 + 6]));
                assert_eq!(bits(&env.reset(None).expect("reset")), bits(row));
            } else {
                assert_eq!(bits(&step.observation), bits(row));
            }
        }
    }
    assert!(episodes > 4, "episodes ended and were reset: {episodes}");
}

#[test]
fn buffers_of_the_wrong_size_and_bad_configs_are_refused_with_their_names() {
    let mut vector = VecMoveEnv::new(config(ModelKind::Ideal), 2, 1).expect("vector");
    let err = vector
        .reset(None, &mut [0.0; 6])
        .expect_err("one row for two");
    assert!(err.to_string().contains("observations has 6"), "{err}");
    let mut c = config(ModelKind::Ideal);
    c.max_episode_s = f64::NAN;
    let err = MoveEnv::new(c, 1).err().expect("refused");
    assert!(err.to_string().contains("max_episode_s"), "{err}");
    let mut c = config(ModelKind::Ideal);
    c.sampling.reset_probability = 2.0;
    let err = MoveEnv::new(c, 1).err().expect("refused");
    assert!(
        err.to_string().contains("sampling.reset_probability"),
        "{err}"
    );
    assert!(VecMoveEnv::new(config(ModelKind::Ideal), 0, 1).is_err());
}

#[test]
fn actions_are_clipped_to_the_robots_limits_and_nan_is_zero() {
    let mut a = MoveEnv::new(config(ModelKind::Ideal), 1).expect("env");
    let mut b = MoveEnv::new(config(ModelKind::Ideal), 1).expect("env");
    a.reset(Some(1)).expect("reset");
    b.reset(Some(1)).expect("reset");
    let (_, high) = a.action_bounds();
    for _ in 0..20 {
        let x = a.step([100.0, f64::NAN, -100.0]);
        let y = b.step([high[0], 0.0, -high[2]]);
        assert_eq!(bits(&x.observation), bits(&y.observation));
        assert_eq!(x.reward.to_bits(), y.reward.to_bits());
    }
}
