//! The command-line interface (clap). `main.rs` only calls [`main`].
//!
//! Exit codes: 0 success; 2 a bad argument, scenario, gain or model file (anything the user can
//! fix in the invocation); 1 a run that failed (divergence, I/O).

mod compare;
mod gains;
mod main_job;
mod overrides;
mod paper;
mod plant_args;
mod replay;
mod run;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use overrides::Overrides;

/// Finite-time output-feedback tracking of the Kambara AUV (analytic and MuJoCo plants).
///
/// Without a command: the paper's Sec. V study on the MuJoCo plant (every scheme, with and without
/// disturbances, at the paper's and at a feasible force limit), e.g.
/// `ftauv --model models/kambara.xml --out results`.
#[derive(Parser, Debug)]
#[command(name = "ftauv", version, about, long_about = None, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    main: main_job::MainArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scenario with one scheme on one plant; write timeseries.csv and summary.json.
    Run(run::RunArgs),
    /// Lower bounds of Theorems 1, 2 and 4 beside the paper's Table I.
    Gains(gains::GainsArgs),
    /// Compare the analytic and the MuJoCo plant: open loop, per-term breakdown, closed loop.
    Compare(compare::CompareArgs),
    /// Drive a plant with a recorded body-frame wrench (CSV) and write the state trajectory.
    Replay(replay::ReplayArgs),
    /// The paper's comparison: finite-time vs backstepping, report.md and Figs. 2-14.
    Paper(paper::PaperArgs),
    /// Print a scenario (preset or file) as a complete TOML file.
    Scenario {
        /// `paper`, `paper-disturbed`, or a .toml path.
        #[arg(default_value = "paper")]
        scenario: String,
    },
}

/// A failure with the exit code it maps to.
#[derive(Debug)]
pub enum Failure {
    /// Something the user can fix in the invocation (exit 2).
    Usage(anyhow::Error),
    /// A run that failed (exit 1).
    Runtime(anyhow::Error),
}

impl Failure {
    fn code(&self) -> u8 {
        match self {
            Failure::Usage(_) => 2,
            Failure::Runtime(_) => 1,
        }
    }
}

/// Parse the command line, run, and map the outcome to an exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    // at start-up: the MuJoCo library must be the 2.2.2 the bindings were generated for, and its
    // error and warning handlers are installed before anything else can call into it
    #[cfg(feature = "mujoco")]
    if let Err(e) = crate::mujoco::init() {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let result = match cli.command {
        Some(Command::Run(a)) => run::run(&a),
        Some(Command::Gains(a)) => gains::gains(&a),
        Some(Command::Compare(a)) => compare::compare(&a),
        Some(Command::Replay(a)) => replay::run(&a),
        Some(Command::Paper(a)) => paper::paper(&a),
        Some(Command::Scenario { scenario }) => match crate::scenario::Scenario::load(&scenario) {
            Ok(s) => {
                print!("{}", s.to_toml());
                Ok(())
            }
            Err(e) => Err(Failure::Usage(e.into())),
        },
        None => main_job::main_job(&cli.main),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            let code = f.code();
            let (Failure::Usage(e) | Failure::Runtime(e)) = f;
            eprintln!("error: {e:#}");
            ExitCode::from(code)
        }
    }
}
