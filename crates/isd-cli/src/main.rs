//! The `isd` binary: parses the command line and prints what isd-cli's
//! `run` returns.

use clap::Parser;
use isd_cli::{Cli, run};
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(out) => {
            // A closed pipe (`isd … | head`) is not an error worth a panic.
            let _ = std::io::stdout().lock().write_all(out.as_bytes());
            ExitCode::SUCCESS
        }
        Err(f) => {
            eprintln!("isd: {}", f.message);
            ExitCode::from(f.status)
        }
    }
}
