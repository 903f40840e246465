//! The `isd` binary: parses the command line and prints what isd-cli's
//! `run` returns.

use clap::Parser;
use isd_cli::{Cli, run, stdout_failure};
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
    // clap's own messages echo the arguments: escaped as isd's are
    // (help and version go to stdout, exit 0; a usage error to stderr, exit 2)
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let text = e.render().to_string();
            let text = isd_report::printable_lines(&text);
            let _ = if e.use_stderr() {
                write!(std::io::stderr(), "{text}")
            } else {
                write!(std::io::stdout(), "{text}")
            };
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    let mut stdout = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // What was printed goes out before a failure's message.
        let result = run(cli, &mut stdout);
        let flushed = stdout.flush().map_err(stdout_failure);
        result.and(flushed)
    }));
    match result {
        Err(_) => ExitCode::from(3),
        Ok(Ok(())) => ExitCode::SUCCESS,
        // The reader closed the pipe: it has what it wanted.
        Ok(Err(f)) if f.status == 0 => ExitCode::SUCCESS,
        Ok(Err(f)) => {
            let message = isd_report::printable_lines(&f.message);
            let _ = writeln!(std::io::stderr(), "isd: {message}");
            ExitCode::from(f.status)
        }
    }
}
