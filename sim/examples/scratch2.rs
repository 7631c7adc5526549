use sim::config::ModelKind;
use sim::geometry::Vec2;
use sim::world::World;
use sim::SimConfig;
fn main() {
    let mut cfg = SimConfig::builtin().unwrap();
    cfg.robots.yellow = 1; cfg.robots.blue = 0; cfg.model = ModelKind::Wheels;
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let cmd = [args[0], args[1], args[2]];
    let mut w = World::new(&cfg, true);
    let m = w.model.clone();
    w.robots[0].teleport(Vec2::new(-2.0, 0.0), 0.0, Vec2::zeros(), 0.0, &m);
    w.robots[0].command.velocity = cmd;
    let mut t = 0.0; let dt = 0.001;
    for k in 0..1500 {
        w.robots[0].command_time = t;
        w.step(t, dt, 0.1); t += dt;
        if k % 50 == 0 { let r = &w.robots[0]; let bv = r.body_velocity();
          println!("t={t:.2} sp=({:.2},{:.2},{:.2}) v=({:.3},{:.3},{:.3}) hdg={:.1} acc=({:.2},{:.2}) w={:?}", r.setpoint[0], r.setpoint[1], r.setpoint[2], bv[0], bv[1], bv[2], r.heading.to_degrees(), r.wheels.acceleration.x, r.wheels.acceleration.y, r.wheels.wheel_speed.map(|x| (x*10.0).round()/10.0)); }
    }
}
