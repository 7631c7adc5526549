use sim::config::{ModelKind, Team};
use sim::SimConfig;
use sim::robot::Command;
fn main() {
    let mut cfg = SimConfig::builtin().unwrap();
    cfg.robots.yellow = 1; cfg.robots.blue = 0; cfg.model = ModelKind::Wheels; cfg.referee.enabled=false;
    let mut sim = sim::Simulator::new(cfg);
    let mut prev = 0.0; let mut k=0;
    for command in [40.0, -40.0, 0.0, 15.0] {
        for _ in 0..60 {
            sim.set_command(Team::Yellow, 0, Command{velocity:[0.0,0.0,command], ..Default::default()});
            sim.advance(); k+=1;
            let r = &sim.world.robots[0];
            let om = r.angular;
            println!("{k} cmd={command} sp={:.2} om={om:.3} alpha={:.1} w={:?}", r.setpoint[2], (om-prev)/0.01, r.wheels.wheel_speed.map(|x| (x*10.0).round()/10.0));
            prev = om;
        }
    }
}
