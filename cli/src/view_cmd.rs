//! `stp view`: the field viewer (docs/viewer.md), and `--view PORT` that runs one inside
//! `stp sim` and `stp match`.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};
use clap::Args;
use vocab::FieldConfig;

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// LCM URL of a live field to watch.
    #[arg(long, default_value = crate::DEFAULT_URL, conflicts_with = "log")]
    pub url: String,
    /// Replay this LCM log (lcm-logger's, or one the record button wrote) instead.
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// Port of the web page and its WebSocket (0: any free port, printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Address to listen on. The default serves this machine only; another address lets other
    /// machines watch (and, with --control, move robots).
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    pub bind: IpAddr,
    /// Let the page teleport robots and the ball and pause the simulator (SIM_CONTROL).
    #[arg(long)]
    pub control: bool,
    /// The field to draw until a FIELD message names another (a field config, RON).
    #[arg(long)]
    pub field: Option<PathBuf>,
    /// Where the record button writes its logs.
    #[arg(long, default_value = ".")]
    pub record_dir: PathBuf,
    /// Stop after this many wall seconds (tests, scripted captures); without it, Ctrl-C stops.
    #[arg(long)]
    pub seconds: Option<f64>,
}

/// `--view PORT` of `stp sim` and `stp match`.
#[derive(Debug, Clone, Args)]
pub struct EmbeddedViewArgs {
    /// Serve the field viewer on this port while running (http://127.0.0.1:PORT/).
    #[arg(long, value_name = "PORT")]
    pub view: Option<u16>,
    /// Address the viewer listens on (with --view).
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST), requires = "view")]
    pub view_bind: IpAddr,
    /// Let the viewer's page teleport robots and pause the simulator (with --view).
    #[arg(long, requires = "view")]
    pub view_control: bool,
}

impl Default for EmbeddedViewArgs {
    fn default() -> Self {
        EmbeddedViewArgs {
            view: None,
            view_bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            view_control: false,
        }
    }
}

fn options(addr: SocketAddr, control: bool, record_dir: PathBuf) -> Result<view::ViewOptions> {
    let robot = vocab::RobotConfig::builtin().map_err(anyhow::Error::msg)?;
    let ball = vocab::BallConfig::builtin().map_err(anyhow::Error::msg)?;
    Ok(view::ViewOptions {
        addr,
        control,
        record_dir,
        robot_radius: robot.radius,
        ball_radius: ball.radius,
    })
}

fn field(path: Option<&PathBuf>) -> Result<FieldConfig> {
    match path {
        None => Ok(FieldConfig::division_b()),
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("{}", p.display()))?;
            FieldConfig::from_ron(&p.display().to_string(), &text).map_err(anyhow::Error::msg)
        }
    }
}

pub fn run(args: &ViewArgs) -> Result<()> {
    if let Some(s) = args.seconds {
        if !(s > 0.0 && s.is_finite()) {
            anyhow::bail!("--seconds must be positive, is {s}");
        }
    }
    let addr = SocketAddr::new(args.bind, args.port);
    let options = options(addr, args.control, args.record_dir.clone())?;
    let field = field(args.field.as_ref())?;
    let viewer = match &args.log {
        Some(path) => view::Viewer::replay(path, field, options)?,
        None => {
            let lcm = lcm_rs::Lcm::new(&args.url).with_context(|| args.url.clone())?;
            view::Viewer::live(lcm, true, field, options)?
        }
    };
    warn_if_open(args.bind, args.control);
    // Tests and scripts read the address from here (with --port 0 the system picks it).
    println!("stp view: http://{}/", viewer.addr());
    let stop = Arc::new(AtomicBool::new(false));
    crate::interrupt::forward_to(stop.clone());
    viewer.run(&stop, args.seconds.map(Duration::from_secs_f64));
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    Ok(())
}

fn warn_if_open(bind: IpAddr, control: bool) {
    if !bind.is_loopback() {
        eprintln!(
            "stp view: listening on {bind}: other machines can watch{}",
            if control { " and move robots" } else { "" }
        );
    }
}

/// A viewer running beside a simulator in this process; it stops when dropped.
pub struct EmbeddedView {
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl EmbeddedView {
    /// Starts the viewer `args` asks for, if any, on `lcm` (dispatched by the simulator).
    pub fn start(
        args: &EmbeddedViewArgs,
        lcm: &lcm_rs::Lcm,
        field: FieldConfig,
    ) -> Result<Option<EmbeddedView>> {
        let Some(port) = args.view else {
            return Ok(None);
        };
        let addr = SocketAddr::new(args.view_bind, port);
        let options = options(addr, args.view_control, PathBuf::from("."))?;
        let viewer = view::Viewer::live(lcm.clone(), false, field, options)?;
        warn_if_open(args.view_bind, args.view_control);
        eprintln!("stp view: http://{}/", viewer.addr());
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let thread = std::thread::Builder::new()
            .name("view".into())
            .spawn(move || viewer.run(&flag, None))?;
        Ok(Some(EmbeddedView {
            stop,
            thread: Some(thread),
        }))
    }
}

impl Drop for EmbeddedView {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
