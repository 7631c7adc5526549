//! Writes the base controller of a training config alone as a policy file (a reference for
//! `stp compare --policy`): `cargo run --release -p train --example base_policy CONFIG OUT`.
use train::config::base_controller;
use train::run::{base_only_policy, iteration_config};
use train::TrainConfig;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(config), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: base_policy CONFIG OUT");
        std::process::exit(2);
    };
    let run = || -> Result<(), Box<dyn std::error::Error>> {
        let config = TrainConfig::load(std::path::Path::new(config))?;
        let base = base_controller(&config.learner).ok_or("the config learns without a base")?;
        let policy = base_only_policy(&iteration_config(&config), base)?;
        learn::policy_file::save(&policy, std::path::Path::new(out))?;
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
