//! `POLICY` announcements from outside cannot stall or flood a team: files outside the team's
//! policy folders, devices, FIFOs and oversized files are refused at once, a good file is read
//! off the control loop, and the team answers every frame meanwhile.

use std::time::{Duration, Instant};

use engine::world::TeamColor;
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{PolicyAnnouncement, TeamCommands};
use sim::{ModelKind, SimConfig, Simulator};
use skills::{MoveSkill, SkillCommand};

fn announcement(path: &str, checksum: &str) -> PolicyAnnouncement {
    PolicyAnnouncement {
        version: 7,
        skill: "gp_move".into(),
        path: path.into(),
        checksum: checksum.into(),
    }
}

#[test]
fn hostile_announcements_are_refused_at_once_and_commands_keep_flowing() {
    let dir = std::env::temp_dir().join(format!("stp-policy-ann-{}", std::process::id()));
    let policies = dir.join("policies");
    std::fs::create_dir_all(&policies).expect("dir");
    // The team's policy: the shipped one, copied into its folder.
    let shipped = include_str!("../../../policies/move.ron");
    let own = policies.join("move.ron");
    std::fs::write(&own, shipped).expect("write");
    // A 1 GiB file (sparse) in the folder, a FIFO in the folder, a file outside it.
    let huge = policies.join("huge.ron");
    std::fs::File::create(&huge)
        .and_then(|f| f.set_len(1 << 30))
        .expect("huge");
    let fifo = policies.join("fifo.ron");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    std::fs::write(dir.join("outside.ron"), shipped).expect("write");

    let mut setup = roles::team_file::TeamSetup::bare(MoveSkill::GpMove);
    setup.policy = Some(own.clone());
    let config = setup.team_config(
        TeamColor::Yellow,
        SkillCommand::halt(),
        &vocab::FieldConfig::division_b(),
        vocab::robot::builtin(),
    );
    let lcm = Lcm::new("memq://").expect("memq");
    let mut node = roles::build::team_node(&setup, config, &lcm).expect("node");
    let answers = lcm
        .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
        .expect("subscribe");
    answers.set_queue_capacity(0);
    let mut sim_config = SimConfig::builtin().expect("config");
    sim_config.model = ModelKind::Ideal;
    sim_config.robots.yellow = 2;
    sim_config.robots.blue = 0;
    sim_config.referee.enabled = false;
    let mut sim = Simulator::new(sim_config);

    let hostile = [
        "/dev/zero".to_string(),
        fifo.display().to_string(),
        huge.display().to_string(),
        dir.join("outside.ron").display().to_string(),
        format!("{}/../outside.ron", policies.display()),
        "/etc/shadow".to_string(),
        "p".repeat(60_000),
    ];
    for (k, path) in hostile.iter().enumerate() {
        lcm.publish_message(channels::POLICY, &announcement(path, "0"))
            .expect("publish");
        lcm.publish_message(channels::VISION, &sim.vision_frame())
            .expect("publish");
        lcm.handle_pending().expect("dispatch");
        let started = Instant::now();
        assert_eq!(node.pump().expect("pump"), 1, "announcement {k}: no answer");
        assert!(
            started.elapsed() < Duration::from_millis(500),
            "announcement {k} took {:?}",
            started.elapsed()
        );
        lcm.handle_pending().expect("dispatch");
        let sent = answers.drain();
        assert_eq!(sent.len(), 1);
        sim.receive_commands(TeamColor::Yellow, &sent[0].message);
        sim.advance();
    }
    assert_eq!(node.counts().policies_refused, hostile.len() as u64);
    // A good announcement of the team's own file is taken (in the background).
    let (_, checksum) =
        learn::policy_file::load_with_checksum(&own, &learn::policy_file::Expected::default())
            .expect("checksum");
    lcm.publish_message(
        channels::POLICY,
        &announcement(&own.display().to_string(), &checksum),
    )
    .expect("publish");
    lcm.publish_message(channels::VISION, &sim.vision_frame())
        .expect("publish");
    lcm.handle_pending().expect("dispatch");
    assert_eq!(node.pump().expect("pump"), 1);
    assert_eq!(node.counts().policies_refused, hostile.len() as u64);
    let _ = std::fs::remove_dir_all(&dir);
}
