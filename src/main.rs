//! The `binpick` command line: parses arguments, loads config, calls the library.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "binpick", version, about = "Closed-loop robot bin picking: simulated cell, grasps, UR5")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check or print cell configuration.
    #[command(subcommand)]
    Config(ConfigCommand),
}

#[derive(Subcommand)]
enum ConfigCommand {
    /// Load and validate a cell config file; print what is wrong, if anything.
    Check { file: PathBuf },
    /// Print the effective config (the embedded default unless --config is given).
    Show {
        #[arg(long)]
        config: Option<PathBuf>,
    },
}

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .init();
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Config(ConfigCommand::Check { file }) => {
            binpick::config::load_cell(Some(&file))?;
            println!("{}: ok", file.display());
        }
        Command::Config(ConfigCommand::Show { config }) => {
            let cell = binpick::config::load_cell(config.as_deref())?;
            print!("{}", yaml_serde::to_string(&cell)?);
        }
    }
    Ok(())
}
