//! The `isd` binary: parses the command line and prints what isd-cli's
//! `run` returns.

use clap::Parser;
use isd_cli::{Cli, run};
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    // A panic is a bug, never the user's fault: one line on stderr and exit
    // status 3, no backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let _ = writeln!(
            std::io::stderr(),
            "isd: internal error: {what}{at} (a bug in isd: please report it with the command line)"
        );
    }));
    let cli = Cli::parse();
    match std::panic::catch_unwind(|| run(cli)) {
        Err(_) => ExitCode::from(3),
        Ok(Ok(out)) => {
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(out.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Ok(()) => ExitCode::SUCCESS,
                // A closed pipe (`isd … | head`): the reader has what it wanted.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(std::io::stderr(), "isd: cannot write to stdout: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Ok(Err(f)) => {
            let _ = writeln!(std::io::stderr(), "isd: {}", f.message);
            ExitCode::from(f.status)
        }
    }
}
