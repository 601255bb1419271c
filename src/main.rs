//! The `binpick` command line: parses the arguments, sets up logging, runs the command
//! (`binpick::app`) and reports its error.

use clap::Parser;

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info,k=warn".into()))
        .with_writer(std::io::stderr)
        .init();
    match binpick::app::run(binpick::app::Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.chain());
            std::process::ExitCode::FAILURE
        }
    }
}
