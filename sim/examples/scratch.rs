use sim::config::{ModelKind, Team};
use sim::geometry::Vec2;
use sim::world::World;
use sim::SimConfig;
fn main() {
    let mut cfg = SimConfig::builtin().unwrap();
    cfg.robots.yellow = 1; cfg.robots.blue = 0;
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        cfg.model = model;
        for (name, cmd) in [("fwd", [2.0,0.0,0.0]), ("side", [0.0,2.0,0.0]), ("diag", [1.414,1.414,0.0]), ("diag3", [2.12,2.12,0.0]), ("spin", [0.0,0.0,6.0])] {
            let mut w = World::new(&cfg, true);
            let m = w.model.clone();
            w.robots[0].teleport(Vec2::new(-2.0, 0.0), 0.0, Vec2::zeros(), 0.0, &m);
            w.robots[0].command.velocity = cmd;
            let mut t = 0.0; let dt = 0.001;
            let mut t90 = None;
            for k in 0..2000 {
                w.robots[0].command_time = t;
                w.step(t, dt, 0.1); t += dt;
                let bv = w.robots[0].body_velocity();
                let speed = bv[0].hypot(bv[1]);
                let target = cmd[0].hypot(cmd[1]);
                if t90.is_none() && target > 0.0 && speed > 0.9*target { t90 = Some(t); }
                if k == 1999 { println!("{model:?} {name}: v_body=({:.3},{:.3},{:.3}) heading={:.1}deg pos=({:.3},{:.3}) t90={:?} wheels={:?}", bv[0], bv[1], bv[2], w.robots[0].heading.to_degrees(), w.robots[0].position.x, w.robots[0].position.y, t90, w.robots[0].wheels.wheel_speed.map(|x| (x*10.0).round()/10.0)); }
            }
        }
    }
    let _ = Team::Yellow;
}
