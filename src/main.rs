//! `ftauv`: see `ftauv --help` and the README.
fn main() -> std::process::ExitCode {
    ftauv::cli::main()
}
