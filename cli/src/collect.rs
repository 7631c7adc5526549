//! The LCM path of training: a simulated field (lockstep over `memq://` or any URL) with one
//! team whose robots run the training playbook (`plays/training/train.lua`: the `policy_trainer` role). Samples come back on
//! `SAMPLES`; a new policy goes to the team as a `POLICY` announcement, which its `gp_move` /
//! `policy_trainer` store reloads after checking the file's checksum. The field persists
//! between collections, as a real training session would.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use anyhow::{Context, Result};
use engine::world::TeamColor;
use faer::Mat;
use lcm_rs::{Lcm, Received, Subscription};
use learn::Samples;
use msgs::stp::{LearningSamples, PolicyAnnouncement};
use roles::TeamNode;
use sim::{ModelKind, NodeOptions, SimNode, Simulator, WaitFor};
use skills::policy_store::PolicyStore;

/// How a training field is set up.
#[derive(Debug, Clone)]
pub struct FieldSettings {
    pub url: String,
    pub robots: u32,
    pub model: ModelKind,
    pub realism: String,
    pub seed: u64,
    /// The training playbook's folder; the built-in one (`plays/training`) when None.
    pub plays: Option<PathBuf>,
    /// The policy the trainers explore with (until an announcement names another).
    pub policy: Option<PathBuf>,
    /// Numbers handed to the play as `world.vars` besides `seed`.
    pub vars: Vec<(String, f64)>,
}

/// What one collection brought.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct CollectStats {
    pub samples: usize,
    pub batches: usize,
    /// Batches refused (a non-finite entry or a wrong shape): never learned from.
    pub dropped_batches: usize,
    pub dropped_samples: usize,
    pub sim_seconds: f64,
    pub mean_reward: f64,
}

struct Embedded(TeamNode);

impl sim::Peer for Embedded {
    fn pump(&mut self) -> Result<(), String> {
        self.0.pump().map(|_| ()).map_err(|e| e.to_string())
    }
    fn name(&self) -> String {
        "training team".into()
    }
}

pub struct TrainingField {
    lcm: Lcm,
    node: SimNode,
    /// The training team's policy store (the field announces its new policies to it directly).
    store: PolicyStore,
    samples: Subscription<Received<LearningSamples>>,
    dropped_batches: usize,
    dropped_samples: usize,
}

/// Checks one batch: the shape it claims and finite numbers everywhere.
pub fn batch_is_usable(b: &LearningSamples) -> bool {
    let n = b.num_samples as usize;
    let shape = b.state_dim == 6
        && b.action_dim == 3
        && b.states.len() == n
        && b.actions.len() == n
        && b.mean_actions.len() == n
        && b.rewards.len() == n
        && b.next_states.len() == n
        && b.states.iter().chain(&b.next_states).all(|r| r.len() == 6)
        && b.actions
            .iter()
            .chain(&b.mean_actions)
            .all(|r| r.len() == 3);
    let finite = b
        .states
        .iter()
        .chain(&b.next_states)
        .chain(&b.actions)
        .chain(&b.mean_actions)
        .flatten()
        .chain(&b.rewards)
        .all(|v| v.is_finite());
    shape && finite
}

impl TrainingField {
    pub fn new(settings: &FieldSettings) -> Result<TrainingField> {
        let mut config = sim::SimConfig::builtin()?;
        config.model = settings.model;
        config.realism = config.realism_source.load(&settings.realism)?;
        config.seed = settings.seed;
        config.robots.yellow = settings.robots;
        config.robots.blue = 0;
        config.referee.enabled = false;
        let lcm = Lcm::new(&settings.url)?;
        // Without a policy given the trainers start from the noisy PD law, not from whatever
        // policies/move.ron holds.
        let store = match &settings.policy {
            Some(path) => PolicyStore::new(Some(path.clone())),
            None => PolicyStore::awaiting_announcement(),
        };
        // The training team: the training playbook, the simulator's field and robot.
        let mut setup = roles::team_file::TeamSetup::bare(skills::MoveSkill::PdMove);
        setup.plays = Some(match &settings.plays {
            Some(dir) => roles::team_file::Plays::Folder(dir.clone()),
            None => roles::team_file::Plays::BuiltinTraining,
        });
        let mut team_config = setup.team_config(
            TeamColor::Yellow,
            skills::SkillCommand::halt(),
            &config.field,
            &config.robot,
        );
        team_config.vars.insert("seed".into(), settings.seed as f64);
        for (k, v) in &settings.vars {
            team_config.vars.insert(k.clone(), *v);
        }
        let team_node = roles::build::team_node_with_store(&setup, team_config, &store, &lcm)?;
        let samples = lcm.subscribe_message::<LearningSamples>(msgs::channels::SAMPLES)?;
        samples.set_queue_capacity(0);
        let options = NodeOptions {
            wait_for: WaitFor::Teams(vec![TeamColor::Yellow]),
            max_sim_time: None,
            max_frames: None,
        };
        let mut node = SimNode::new(Simulator::new(config), lcm.clone(), options)?;
        node.add_peer(Box::new(Embedded(team_node)));
        Ok(TrainingField {
            lcm,
            node,
            store,
            samples,
            dropped_batches: 0,
            dropped_samples: 0,
        })
    }

    /// Runs the field until at least `count` usable samples have arrived (at most
    /// `max_sim_seconds`).
    pub fn collect(
        &mut self,
        count: usize,
        max_sim_seconds: f64,
    ) -> Result<(Samples, CollectStats)> {
        let stop = self.node.stop_flag();
        stop.store(false, Ordering::Relaxed);
        let started = self.node.simulator().time();
        let mut batches: Vec<LearningSamples> = Vec::new();
        let mut have = 0usize;
        let (mut dropped_batches, mut dropped_samples) = (0usize, 0usize);
        let samples = &self.samples;
        self.node.run_with(|sim| {
            for b in samples.drain() {
                let batch = b.message;
                if batch_is_usable(&batch) {
                    have += batch.num_samples as usize;
                    batches.push(batch);
                } else {
                    dropped_batches += 1;
                    dropped_samples += batch.num_samples.max(0) as usize;
                }
            }
            if have >= count || sim.time() - started >= max_sim_seconds {
                stop.store(true, Ordering::Relaxed);
            }
        })?;
        self.dropped_batches += dropped_batches;
        self.dropped_samples += dropped_samples;
        let n = have;
        let mut out = Samples {
            states: Mat::zeros(n, 6),
            actions: Mat::zeros(n, 3),
            rewards: Vec::with_capacity(n),
            next_states: Mat::zeros(n, 6),
            behaviour_means: None,
        };
        let mut means = Mat::zeros(n, 3);
        let mut row = 0;
        for b in &batches {
            for i in 0..b.num_samples as usize {
                for j in 0..6 {
                    out.states[(row, j)] = b.states[i][j];
                    out.next_states[(row, j)] = b.next_states[i][j];
                }
                for j in 0..3 {
                    out.actions[(row, j)] = b.actions[i][j];
                    means[(row, j)] = b.mean_actions[i][j];
                }
                out.rewards.push(b.rewards[i]);
                row += 1;
            }
        }
        out.behaviour_means = Some(means);
        let stats = CollectStats {
            samples: n,
            batches: batches.len(),
            dropped_batches,
            dropped_samples,
            sim_seconds: self.node.simulator().time() - started,
            mean_reward: out.rewards.iter().sum::<f64>() / n.max(1) as f64,
        };
        if n == 0 {
            anyhow::bail!(
                "no samples arrived on SAMPLES in {:.0} simulated s (does the play give the robots policy_trainer?)",
                stats.sim_seconds
            );
        }
        Ok((out, stats))
    }

    /// Announces the policy file at `path` on `POLICY` and lets the team take it in: the
    /// field's own team takes it at once, from the folder the field wrote it to (so the run
    /// stays deterministic), other listeners from the message.
    pub fn announce(&mut self, path: &Path, version: i64) -> Result<()> {
        let (_, checksum) =
            learn::policy_file::load_with_checksum(path, &learn::policy_file::Expected::default())
                .with_context(|| format!("announcing {}", path.display()))?;
        let message = PolicyAnnouncement {
            version,
            skill: "gp_move".into(),
            path: path.display().to_string(),
            checksum,
        };
        let folder = path.parent().unwrap_or(Path::new("."));
        self.store
            .allow_folder(folder)
            .map_err(anyhow::Error::msg)?;
        self.store.announce(&message).map_err(anyhow::Error::msg)?;
        self.lcm.publish_message(msgs::channels::POLICY, &message)?;
        // The team reads it at its next pump: one frame.
        let stop = self.node.stop_flag();
        stop.store(false, Ordering::Relaxed);
        self.node
            .run_with(|_| stop.store(true, Ordering::Relaxed))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(n: usize) -> LearningSamples {
        LearningSamples {
            policy_version: 0,
            source: "test".into(),
            dt: 0.1,
            state_dim: 6,
            action_dim: 3,
            num_samples: n as i32,
            states: vec![vec![0.1; 6]; n],
            actions: vec![vec![0.2; 3]; n],
            mean_actions: vec![vec![0.1; 3]; n],
            rewards: vec![-1.0; n],
            next_states: vec![vec![0.1; 6]; n],
            rollout_id: vec![1; n],
            rollout_start: vec![false; n],
        }
    }

    #[test]
    fn batches_with_non_finite_numbers_or_a_wrong_shape_are_refused() {
        assert!(batch_is_usable(&batch(4)));
        let mut nan = batch(4);
        nan.next_states[2][3] = f64::NAN;
        assert!(!batch_is_usable(&nan));
        let mut inf = batch(4);
        inf.rewards[0] = f64::INFINITY;
        assert!(!batch_is_usable(&inf));
        let mut short = batch(4);
        short.actions[1].pop();
        assert!(!batch_is_usable(&short));
        let mut no_means = batch(4);
        no_means.mean_actions.pop();
        assert!(!batch_is_usable(&no_means));
        let mut nan_mean = batch(4);
        nan_mean.mean_actions[3][0] = f64::NAN;
        assert!(!batch_is_usable(&nan_mean));
    }

    #[test]
    fn a_nan_batch_on_samples_is_dropped_and_counted_never_learned_from() {
        let settings = FieldSettings {
            url: "memq://".into(),
            robots: 1,
            model: ModelKind::Ideal,
            realism: "none".into(),
            seed: 3,
            plays: None,
            policy: None,
            vars: vec![],
        };
        let mut field = TrainingField::new(&settings).expect("field");
        let mut bad = batch(50);
        bad.states[0][0] = f64::NAN;
        field
            .lcm
            .publish_message(msgs::channels::SAMPLES, &bad)
            .expect("publish");
        let (samples, stats) = field.collect(300, 120.0).expect("collect");
        assert_eq!(stats.dropped_batches, 1);
        assert_eq!(stats.dropped_samples, 50);
        assert!(samples.len() >= 300);
        let finite = (0..samples.len()).all(|i| (0..6).all(|j| samples.states[(i, j)].is_finite()));
        assert!(finite);
        // The trainers' mean actions came along: the actions are those plus the noise.
        let means = samples.behaviour_means.as_ref().expect("behaviour means");
        let n = samples.len() as f64;
        let noise = (0..samples.len())
            .map(|i| (samples.actions[(i, 0)] - means[(i, 0)]).abs())
            .sum::<f64>()
            / n;
        assert!(noise > 0.05 && noise < 2.0, "mean |a - mean| {noise}");
    }
}
