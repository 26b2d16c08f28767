//! A sweep's run for instruction counts under `valgrind --tool=callgrind` (repeatable, unlike
//! wall-clock time on a shared machine): the paper scenario with the sweep's settings (1 kHz,
//! explicit law, 1000 N), `ft-output` on the analytic plant, for `SECONDS` of simulated time,
//! either one run (`single`: `experiment::run_metrics`) or four or eight in the lanes (`lanes`:
//! `lanes::closed_loop::run_metrics`, as many as a sweep's batch, `FTAUV_LANES`). Instructions per run-step = (count - count of a 0 s
//! run) / (runs x steps):
//!
//! ```sh
//! cargo build --release --example sweep_run
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/sweep_run lanes 5
//! ```
//!
//! Further words: `implicit` takes the implicit law (the sweeps' default) instead, `disturbed`
//! adds the Sec. V-B disturbance (on in the default sweep's draws).
use ftauv::gnc::control::Discretization;
use ftauv::sim::experiment::{self, RunSpec};
use ftauv::sim::scenario::{ControlTiming, Scenario};
use ftauv::sim::registry::SchemeName;

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "lanes".into());
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(5.0);
    let (mut discretization, mut disturbed) = (Discretization::Explicit, false);
    for word in args {
        match word.as_str() {
            "explicit" => discretization = Discretization::Explicit,
            "implicit" => discretization = Discretization::Implicit,
            "disturbed" => disturbed = true,
            other => {
                eprintln!("error: {other:?}: expected `explicit`, `implicit` or `disturbed`");
                std::process::exit(2);
            }
        }
    }
    let mut sc = Scenario::paper();
    sc.duration_s = seconds;
    sc.limits.force_n = Some(1000.0);
    sc.control = ControlTiming::Sampled { rate_hz: 1000.0, discretization };
    if disturbed {
        sc.disturbance = ftauv::model::disturbance::Disturbance::paper();
    }
    let spec = RunSpec::analytic(SchemeName::FT_OUTPUT, sc);
    match mode.as_str() {
        "single" => {
            let m = experiment::run_metrics(&spec).expect("the paper scenario runs");
            println!("1 run of {seconds} s: tail e_r {:e}", m.tail20_mean.e_r);
        }
        "lanes" => {
            // as many runs as a sweep's batch of them takes on this CPU (`FTAUV_LANES` sets it)
            let n = ftauv::sim::lanes::batch_key(&spec).expect("in lanes").width();
            let m = ftauv::sim::lanes::closed_loop::run_metrics(&vec![&spec; n]);
            let m = m[0].as_ref().expect("the paper scenario runs");
            println!("{n} runs of {seconds} s in lanes: tail e_r {:e}", m.tail20_mean.e_r);
        }
        other => {
            eprintln!("error: mode {other:?}: expected `single` or `lanes`");
            std::process::exit(2);
        }
    }
}
