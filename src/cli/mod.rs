//! Command-line parsing and the subcommands.

mod common;
mod oracle_cmd;

use clap::{Parser, Subcommand};
use drivepref::input_error::InputError;

/// Learn how you want a car to drive, from your answers to "A or B?".
#[derive(Parser, Debug)]
#[command(name = "drivepref", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a simulated user headless (the paper's simulation experiment, one run).
    Oracle(oracle_cmd::OracleArgs),
}

/// Run the program; returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return e.exit_code();
        }
    };
    let result = match cli.command {
        Some(Command::Oracle(args)) => oracle_cmd::run(&args),
        None => Err(CliError::Input(InputError::new(
            "command line",
            "no subcommand given; try `drivepref oracle` or `drivepref --help`",
        ))),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// A failure of a subcommand.
#[derive(Debug)]
pub enum CliError {
    /// Bad user input (exit code 2).
    Input(InputError),
    /// Could not write output or a file (exit code 1).
    Io(String),
}

impl CliError {
    fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Io(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Input(e) => write!(f, "{e}"),
            CliError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl From<InputError> for CliError {
    fn from(e: InputError) -> Self {
        CliError::Input(e)
    }
}
