//! `ftauv view`: the co-simulation live in a window. The closed loop (the scheme on the MuJoCo
//! plant) runs on its own thread and hands every record to the window through a bounded
//! channel; the window shows the run at `--speed` simulated seconds per second of wall time
//! (the loop waits when the window falls behind or is paused), drawn by MuJoCo's renderer with
//! the reference path, the path flown so far, and the commanded wrench: the force `τ₁` and the
//! moment `τ₂` as arrows.
//!
//! Keys: space pauses and resumes, → and ← double and halve the speed, Esc (or closing the
//! window) quits. Needs a display (GLFW); under a virtual one: `xvfb-run -a ftauv view`.
//! `--frames N --screenshot F.png` stops after N frames and writes the last one (tests, CI).

use ftauv::sim::scheme_name::builtin;
use super::choice::choice;
use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use super::overrides::Overrides;
use ftauv::model::plant::Coupling;
use ftauv::sim::registry::SchemeName;
use ftauv::outputs::video::CameraMode;

/// Arguments of `view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// The vehicle's MJCF model (the MuJoCo plant).
    /// Default: the model the scenario names, else `models/kambara.xml`.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// How the MuJoCo plant applies the hydrodynamics (callback: every RK4 stage).
    #[arg(long, value_parser = choice::<Coupling>(), default_value = "callback")]
    pub coupling: Coupling,
    /// Control scheme (`ftauv schemes`).
    #[arg(long, default_value = builtin::FT_OUTPUT)]
    pub scheme: SchemeName,
    /// A preset or a scenario .toml file.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// Simulated seconds per second of wall time (1: real time).
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Window size `WIDTHxHEIGHT` (px).
    #[arg(long, default_value = "1280x720", value_parser = super::render::parse_size)]
    pub size: (u32, u32),
    /// Camera.
    #[arg(long, value_parser = choice::<CameraMode>(), default_value = "follow")]
    pub camera: CameraMode,
    /// Stop after this many frames, 1 to 1000000 (else when the window is closed).
    #[arg(long)]
    pub frames: Option<usize>,
    /// Write the last frame shown to this PNG file (needs `--frames`: the last of those).
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Scenario overrides.
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Run `view`.
pub fn view(a: &ViewArgs) -> Result<(), Failure> {
    let usage = |m: String| Failure::Usage(anyhow::anyhow!(m));
    super::render::check_speed(a.speed)?;
    if let Some(n) = a.frames
        && !(1..=MAX_FRAMES).contains(&n)
    {
        return Err(usage(format!("--frames {n} must lie in [1, {MAX_FRAMES}]")));
    }
    if let Some(p) = &a.screenshot {
        if p.extension().is_none_or(|e| e != "png") {
            return Err(usage(format!("--screenshot {}: a screenshot is a .png file", p.display())));
        }
        if a.frames.is_none() {
            return Err(usage(format!(
                "--screenshot {} is written at the last of --frames N frames: without --frames it would be ignored",
                p.display()
            )));
        }
        // where it goes must take a file before any frame is drawn
        writable(p).map_err(|e| usage(format!("--screenshot {}: cannot write there: {e}", p.display())))?;
    }
    let sc = super::run::scenario(&a.scenario, &a.overrides)?;
    if a.coupling == Coupling::Xfrc && sc.control == ftauv::sim::scenario::ControlTiming::Continuous {
        return Err(Failure::Usage(anyhow::anyhow!(
            "the xfrc coupling needs sampled control: add --control-rate HZ, or use --coupling callback"
        )));
    }
    imp::view(a, sc)
}

/// The most frames `--frames` may ask for (4.6 h at 60 frames a second).
pub const MAX_FRAMES: usize = 1_000_000;

/// Whether a file can be written at `p`: its directory exists, and `p` is not a directory; a
/// file created to find out is removed again.
fn writable(p: &std::path::Path) -> std::io::Result<()> {
    let existed = p.exists();
    if p.is_dir() {
        return Err(std::io::Error::other("it is a directory"));
    }
    std::fs::OpenOptions::new().create(true).append(true).open(p)?;
    if !existed {
        std::fs::remove_file(p)?;
    }
    Ok(())
}

#[cfg(feature = "mujoco")]
mod imp {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::mpsc::{Receiver, TryRecvError, sync_channel};
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};

    use crate::cli::shared::Failure;
use super::ViewArgs;
    use ftauv::sim::experiment::{PlantKind, PlantSetup, RunSpec, run_into};
    use ftauv::sim::log::Record;
    use ftauv::base::math::Quat;
    use ftauv::model::mujoco::{GlContext, Key, Model, Renderer};
    use ftauv::model::plant::PlantState;
    use ftauv::gnc::reference::{Reference, Target};
    use ftauv::sim::log::Recorder;
    use ftauv::sim::scenario::Scenario;
    use ftauv::outputs::video::shot::Shot;
    use ftauv::outputs::video::track::{Pose, Track};

    /// Hands every record of the loop to the window; the channel's bound throttles the loop.
    struct ToWindow {
        tx: std::sync::mpsc::SyncSender<Record>,
        gone: bool,
        /// Set by the window on a signal: the loop parks at its next record, outside MuJoCo,
        /// and says so in `halted`, so that the process exits with no thread inside a library.
        halt: Arc<AtomicBool>,
        halted: Arc<AtomicBool>,
    }

    impl Recorder for ToWindow {
        fn thrusters(&mut self, _: &ftauv::gnc::actuation::ThrusterLayout, _: usize) {}
        fn thrust(&mut self, _: &ftauv::gnc::actuation::Thrusts, _: &ftauv::gnc::actuation::Thrusts) {}
        fn record(&mut self, rec: Record, _: &PlantState, _: bool, _: Option<&Target>) {
            if self.halt.load(Ordering::SeqCst) {
                self.halted.store(true, Ordering::SeqCst);
                loop {
                    std::thread::park();
                }
            }
            // the window was closed: the loop finishes unthrottled, unseen
            if !self.gone && self.tx.send(rec).is_err() {
                self.gone = true;
            }
        }
    }

    fn pose(rec: &Record, reference: &dyn Reference) -> Pose {
        Pose {
            t: rec.t,
            r: rec.x.r,
            q: rec.x.q,
            r_d: reference.at(rec.t).r_d,
            force: rec.tau_cmd.force,
            moment: rec.tau_cmd.moment,
        }
    }

    /// The reference over the run, as a track (for the path drawn and the fixed camera).
    fn reference_track(sc: &Scenario) -> Track {
        let poses = (0..=2000)
            .map(|k| {
                let t = sc.duration_s * f64::from(k) / 2000.0;
                let r_d = sc.reference.at(t).r_d;
                Pose {
                    t,
                    r: r_d,
                    q: Quat::identity(),
                    r_d,
                    force: nalgebra::Vector3::zeros(),
                    moment: nalgebra::Vector3::zeros(),
                }
            })
            .collect();
        Track { poses, sha256: String::new() }
    }

    pub(super) fn view(a: &ViewArgs, sc: Scenario) -> Result<(), Failure> {
        // from here a signal only asks to stop: the window and its OpenGL context are made,
        // used and dropped on this thread, which stops between frames (a process exit while
        // GLFW or Mesa is in use on another thread can crash in their teardown)
        let grace = ftauv::io::output::signals::Grace::register();
        let model_path = crate::cli::shared::mujoco_model(a.model.as_deref(), &sc).to_path_buf();
        let setup = PlantSetup::for_scenario(PlantKind::Mujoco, a.coupling, Some(&model_path), None, &sc)
            .map_err(crate::cli::shared::experiment_failure)?;
        let spec = RunSpec::new(setup, &a.scheme, sc).map_err(crate::cli::shared::experiment_failure)?;
        let model = Model::load(&model_path).map_err(|e| Failure::Usage(e.into()))?;
        let (w, h) = a.size;
        let title = format!("ftauv view: {}, {}, MuJoCo plant", a.scheme.name(), spec.scenario.name);
        let gl = GlContext::window(w, h, &title).map_err(|e| Failure::Usage(e.into()))?;
        let mut renderer = Renderer::new(&model, gl, w, h).map_err(|e| Failure::Runtime(e.into()))?;
        let reference: Arc<dyn Reference> = Arc::new(spec.scenario.reference.clone());
        let c = ftauv::outputs::report::style::scheme_colour(a.scheme.name());
        let mut shot = Shot::new(
            &reference_track(&spec.scenario),
            a.camera,
            &format!("{}, {}, MuJoCo plant", a.scheme.name(), spec.scenario.name),
            (c.0, c.1, c.2),
        );

        // the loop, on its own thread
        let (tx, rx) = sync_channel::<Record>(256);
        // why the loop stopped early, for the window to say (set before the channel closes)
        let failure: Arc<Mutex<Option<String>>> = Arc::default();
        let (halt, halted) = (Arc::new(AtomicBool::new(false)), Arc::new(AtomicBool::new(false)));
        let sim = {
            let spec = spec.clone();
            let reference = reference.clone();
            let failure = failure.clone();
            let (halt, halted) = (halt.clone(), halted.clone());
            std::thread::spawn(move || -> Result<(), String> {
                let run = || -> Result<(), String> {
                    let sc = &spec.scenario;
                    let params = sc.uncertainty.apply(&spec.nominal).map_err(|e| e.to_string())?;
                    let mut plant = spec.plant.build(&params, sc.dt_s, 0.0, &sc.initial_state()).map_err(|e| e.to_string())?;
                    let mut to = ToWindow { tx, gone: false, halt, halted };
                    run_into(plant.as_mut(), &spec, &reference, &mut to).map_err(|e| e.to_string())
                };
                let r = run();
                if let Err(e) = &r {
                    *failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.clone());
                }
                r
            })
        };
        // a signal stops the window between frames: the renderer and its window go on this
        // thread before the signal handler exits the process
        let result = show(a, &mut renderer, &mut shot, &rx, reference.as_ref(), &failure, grace.stop_flag());
        // on a signal the loop parks at its next record (a send blocked on a full channel
        // returns once the receiver is dropped): at most 10 s for it to get there
        let halt_sim = || {
            halt.store(true, Ordering::SeqCst);
            let t0 = Instant::now();
            while !halted.load(Ordering::SeqCst) && !sim.is_finished() && t0.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(2));
            }
        };
        let stopping = grace.stop_flag().load(Ordering::SeqCst);
        if stopping {
            halt.store(true, Ordering::SeqCst);
        }
        drop(rx);
        if stopping {
            halt_sim();
        }
        drop(renderer);
        if grace.leave() {
            halt_sim();
            grace.drained();
            loop {
                std::thread::park();
            }
        }
        let sim = sim.join().map_err(|_| Failure::Runtime(anyhow::anyhow!("the simulation thread panicked")))?;
        result?;
        sim.map_err(|e| Failure::Runtime(anyhow::anyhow!("the run failed: {e}")))
    }

    fn show(
        a: &ViewArgs,
        r: &mut Renderer,
        shot: &mut Shot,
        rx: &Receiver<Record>,
        reference: &dyn Reference,
        failure: &Mutex<Option<String>>,
        stop: &std::sync::atomic::AtomicBool,
    ) -> Result<(), Failure> {
        let rt = |e: ftauv::model::mujoco::MjError| Failure::Runtime(e.into());
        let mut track = Track { poses: vec![], sha256: String::new() };
        let (mut speed, mut paused, mut ended) = (a.speed, false, false);
        let (mut sim_t, mut last) = (0.0_f64, Instant::now());
        let mut held = [false; 3];
        let mut frame = 0usize;
        let mut rgb = vec![];
        let started = Instant::now();
        loop {
            if stop.load(std::sync::atomic::Ordering::SeqCst) {
                return Ok(());
            }
            let now = Instant::now();
            if !paused {
                sim_t += now.duration_since(last).as_secs_f64() * speed;
            }
            last = now;
            // take the records up to the simulated time shown
            while !ended && track.poses.last().is_none_or(|p| p.t < sim_t) {
                match rx.try_recv() {
                    Ok(rec) => track.poses.push(pose(&rec, reference)),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => ended = true,
                }
            }
            if let Some((fw, fh)) = r.gl().framebuffer_size() {
                r.set_size(fw, fh);
            }
            if let Some(k) = track.poses.len().checked_sub(1) {
                let state = if paused {
                    "   PAUSED".to_string()
                } else if ended {
                    match failure.lock().unwrap_or_else(|p| p.into_inner()).as_deref() {
                        Some(e) => format!("   RUN FAILED: {}", e.chars().take(90).collect::<String>()),
                        None => "   run ended".to_string(),
                    }
                } else {
                    format!("   x{}", ftauv::io::input::num(speed))
                };
                shot.draw(r, &track, k, &format!("{state}   [space: pause, arrows: speed, esc: quit]")).map_err(rt)?;
            }
            frame += 1;
            let last_frame = a.frames.is_some_and(|n| frame >= n);
            if last_frame && let Some(p) = &a.screenshot {
                r.read_rgb(&mut rgb).map_err(rt)?;
                let (w, h) = r.size();
                super::super::render::write_png(p, &rgb, w, h).map_err(Failure::runtime)?;
            }
            r.present();
            if last_frame || r.gl().should_close() || r.gl().key_down(Key::Escape) {
                let t = track.poses.last().map_or(0.0, |p| p.t);
                let fps = frame as f64 / started.elapsed().as_secs_f64().max(1e-9);
                ftauv::outln!(
                    "{frame} frames at {fps:.1} frames/s; shown up to t = {t:.3} s of the run{}",
                    if ended { " (the run ended)" } else { "" }
                );
                return Ok(());
            }
            // keys act once per press
            for (i, key) in [Key::Space, Key::Right, Key::Left].into_iter().enumerate() {
                let down = r.gl().key_down(key);
                if down && !held[i] {
                    match key {
                        Key::Space => paused = !paused,
                        Key::Right => speed = (speed * 2.0).min(1000.0),
                        Key::Left => speed = (speed / 2.0).max(1.0 / 64.0),
                        Key::Escape => {}
                    }
                }
                held[i] = down;
            }
            // about 60 frames per second where nothing else paces the loop (no vsync)
            let spent = now.elapsed();
            if spent < Duration::from_millis(16) {
                std::thread::sleep(Duration::from_millis(16) - spent);
            }
        }
    }
}

#[cfg(not(feature = "mujoco"))]
mod imp {
    use crate::cli::shared::Failure;
use super::ViewArgs;

    pub(super) fn view(_: &ViewArgs, _: ftauv::sim::scenario::Scenario) -> Result<(), Failure> {
        Err(crate::cli::shared::experiment_failure(ftauv::sim::experiment::ExperimentError::NoMujoco))
    }
}
