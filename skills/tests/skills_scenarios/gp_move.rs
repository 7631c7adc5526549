//! `gp_move`: drives with a policy file, takes a new one when announced, and falls back to
//! `pd_move` (saying why) when the file is missing, damaged or made for another state layout.

use crate::support;

use engine::geometry::{Pose, Vec2};
use engine::skill::{Command, SkillContext};
use engine::tracker::Estimate;
use engine::world::{TeamColor, World, WorldModel};
use faer::Mat;
use learn::presets::{state_kernel, ACTION_NAMES, STATE_NAMES};
use learn::{GpData, MultiGpPolicy, PolicyMetadata, SupportRecord, WeightedGp};
use msgs::stp::PolicyAnnouncement;
use sim::ModelKind;
use skills::pd_move::PdGains;
use skills::policy_store::PolicyStore;
use skills::SkillCommand;

/// A policy of the PD law as its base and GPs fitted to a correction of `push` m/s on vx.
fn policy(push: f64) -> MultiGpPolicy {
    let g = PdGains::builtin();
    let n = 40;
    let inputs = Mat::from_fn(n, 6, |i, j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
    let weights = vec![1.0; n];
    let gps = (0..3)
        .map(|a| {
            let targets = vec![if a == 0 { push } else { 0.0 }; n];
            let data = GpData {
                inputs: inputs.as_ref(),
                targets: &targets,
                weights: &weights,
            };
            WeightedGp::fit(&state_kernel(Some(1.0)), data, 0.1, None).expect("fit")
        })
        .collect();
    MultiGpPolicy {
        state_names: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        action_limits: vec![(-3.0, 3.0), (-3.0, 3.0), (-10.0, 10.0)],
        gps,
        base: Some(skills::pd_move::pd_base(&g, 0.1)),
        support: SupportRecord {
            method: "test".into(),
            max_points: n,
            from_samples: n,
            chosen: n,
        },
        metadata: PolicyMetadata {
            iteration: 0,
            seed: 0,
            samples: n,
            mean_reward: 0.0,
            created_by: "gp_move test".into(),
        },
    }
}

/// Writes `policy` to `path` and announces it to `store` as the trainer would on `POLICY`.
fn save_and_announce(store: &PolicyStore, policy: &MultiGpPolicy, path: &std::path::Path) {
    let checksum = learn::policy_file::save(policy, path).expect("save");
    store
        .announce(&PolicyAnnouncement {
            version: 1,
            skill: "gp_move".into(),
            path: path.display().to_string(),
            checksum,
        })
        .expect("announce");
}

/// One command from `gp_move` at rest 1 m behind the target.
fn first_command(store: &PolicyStore, extra: &str) -> [f64; 3] {
    first_tick(store, extra).0
}

/// The same, and what telemetry shows as the skill after it.
fn first_tick(store: &PolicyStore, extra: &str) -> ([f64; 3], &'static str) {
    let (commands, shown) = ticks(store, extra, 1);
    (commands[0], shown)
}

/// `n` commands from `gp_move` held at rest 1 m behind the target, and what telemetry shows.
fn ticks(store: &PolicyStore, extra: &str, n: usize) -> (Vec<[f64; 3]>, &'static str) {
    let command = SkillCommand::parse(
        "gp_move",
        &format!("(target: (x: 1.0, y: 0.0, theta: 0.0){extra})"),
    )
    .expect("command");
    let mut skill =
        engine::skill::create(&skills::registry_with(store.clone()), &command).expect("skill");
    let world: World = WorldModel::new(
        TeamColor::Yellow,
        Default::default(),
        vocab::FieldConfig::division_b(),
        vocab::robot::builtin().clone(),
    )
    .on_vision(&msgs::stp::VisionFrame::default())
    .expect("a good frame");
    let robot = Estimate {
        id: 0,
        pose: Pose::default(),
        velocity: Vec2::zeros(),
        angular: 0.0,
        visible: true,
    };
    let commands = (0..n)
        .map(|_| {
            skill
                .tick(&SkillContext {
                    world: &world,
                    robot: &robot,
                    dt: 0.01,
                })
                .velocity
        })
        .collect();
    (commands, skill.shown_name())
}

/// pd_move's first command from rest, one control period of its speeding up.
fn first_step(pd: &PdGains) -> f64 {
    let achievable = vocab::robot::builtin().achievable.acceleration;
    pd.max_acceleration.min(achievable) * 0.01
}

#[test]
fn a_policy_file_drives_and_a_missing_one_falls_back_to_pd() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("move.ron");
    let store = PolicyStore::new(Some(path.clone()));
    // No file yet: pd_move, whose first command from rest is one step of its acceleration
    // (speeding up, no more than the robot spec's achievable), and telemetry says so.
    let (fallback, shown) = first_tick(&store, "");
    assert_eq!(shown, skills::gp_move::FALLBACK_NAME);
    let pd = PdGains::builtin();
    assert!((fallback[0] - first_step(&pd)).abs() < 1e-9, "{fallback:?}");
    // The store remembers the failure; a new file is taken when announced.
    save_and_announce(&store, &policy(0.5), &path);
    // The policy: the PD law (kp 3 on 1 m, clamped to the speed limit) plus its correction,
    // reached at the robot spec's achievable acceleration (2 m/s^2: 2 cm/s per frame), each
    // frame's change within it.
    let (commands, shown) = ticks(&store, "", 150);
    assert_eq!(shown, "gp_move");
    let spec = vocab::robot::builtin();
    let step = spec
        .limits
        .max_acceleration
        .min(spec.achievable.acceleration)
        * 0.01;
    assert!((commands[0][0] - step).abs() < 1e-9, "{:?}", commands[0]);
    let mut last = [0.0; 3];
    for c in &commands {
        let change = (c[0] - last[0]).hypot(c[1] - last[1]);
        assert!(change <= step + 1e-9, "{c:?} after {last:?}");
        last = *c;
    }
    let expected = (pd.kp_xy * 1.0).min(pd.max_speed) + 0.5;
    assert!(
        (last[0] - expected).abs() < 0.1,
        "{last:?}, expected vx {expected}"
    );
}

#[test]
fn an_announcement_whose_file_differs_is_refused() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("move.ron");
    learn::policy_file::save(&policy(0.0), &path).expect("save");
    let store = PolicyStore::new(Some(path.clone()));
    let error = store
        .announce(&PolicyAnnouncement {
            version: 2,
            skill: "gp_move".into(),
            path: path.display().to_string(),
            checksum: "0000".into(),
        })
        .expect_err("stale checksum");
    assert!(
        error.contains("checksum") && error.contains("move.ron"),
        "{error}"
    );
}

#[test]
fn a_policy_for_another_state_layout_or_a_damaged_file_is_refused() {
    let dir = tempfile::tempdir().expect("dir");
    let other = dir.path().join("other.ron");
    let mut p = policy(0.0);
    p.state_names[3] = "speed".into();
    learn::policy_file::save(&p, &other).expect("save");
    let store = PolicyStore::default();
    let (loaded, _) = store.get(Some(&other));
    let error = loaded.expect_err("other layout");
    assert!(error.contains("other.ron"), "{error}");
    let damaged = dir.path().join("damaged.ron");
    let text = std::fs::read_to_string(&other).expect("read");
    std::fs::write(&damaged, &text[..text.len() / 2]).expect("write");
    assert!(store.get(Some(&damaged)).0.is_err());
    // The skill still drives (with pd_move).
    let command = first_command(
        &store,
        &format!(", policy: {:?}", damaged.display().to_string()),
    );
    assert!(
        (command[0] - first_step(&PdGains::builtin())).abs() < 1e-9,
        "{command:?}"
    );
}

#[test]
fn gp_move_with_a_pd_based_policy_settles_on_the_target() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("move.ron");
    learn::policy_file::save(&policy(0.0), &path).expect("save");
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut sim = support::field(model, "none", Pose::default());
        let params = format!(
            "(target: (x: 1.5, y: -0.8, theta: 1.0), policy: {:?})",
            path.display().to_string()
        );
        let mut settled = false;
        support::drive(&mut sim, "gp_move", &params, 6.0, |sim, _| {
            let r = &sim.world.robots[0];
            settled = (r.position - Vec2::new(1.5, -0.8)).norm() < 0.02
                && (r.heading - 1.0).abs() < 0.035
                && r.velocity.norm() < 0.05;
            settled
        });
        assert!(settled, "{model:?}: did not settle on the target");
    }
}

#[test]
fn a_store_awaiting_an_announcement_has_no_policy_until_one_comes() {
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("first.ron");
    let store = PolicyStore::awaiting_announcement();
    let error = store.get(None).0.expect_err("nothing yet");
    assert!(error.contains("no policy announced"), "{error}");
    // Announcements are taken from the store's policy folders only.
    let checksum = learn::policy_file::save(&policy(0.0), &path).expect("save");
    let message = PolicyAnnouncement {
        version: 1,
        skill: "gp_move".into(),
        path: path.display().to_string(),
        checksum,
    };
    let e = store.announce(&message).expect_err("no folder");
    assert!(e.contains("no policy folder"), "{e}");
    store.allow_folder(dir.path()).expect("folder");
    save_and_announce(&store, &policy(0.0), &path);
    assert!(store.get(None).0.is_ok());
}
