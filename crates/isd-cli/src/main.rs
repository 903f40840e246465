//! `isd`: thin glue from the command line to isd-spec (input), isd-tf
//! (analysis) and isd-report (documents).

use clap::{Args, Parser, Subcommand};
use isd_report::FrequencyGrid;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Inerter–spring–damper quarter-car suspensions in closed form.
#[derive(Parser)]
#[command(name = "isd", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// r.m.s. comfort (body acceleration), tyre load and travel on the spec's random road.
    Norms(Common),
    /// Exact peaks of body and wheel displacement and acceleration after the spec's road step.
    Step(Common),
    /// Frequency response (magnitude dB, phase deg) per unit road displacement.
    Bode(BodeArgs),
    /// Transfer functions, poles and modes of each design.
    Tf(Common),
    /// Pitch × flywheel-mass grid of one design's r.m.s. measures, written to a file.
    Sweep(SweepArgs),
    /// Print the JSON Schema of spec files.
    Schema,
}

#[derive(Args)]
struct SweepArgs {
    /// The spec file (JSON).
    spec: PathBuf,
    /// The design whose inerter is swept (its spring, damper, flywheel radius and shape are kept).
    #[arg(long)]
    design: String,
    /// Pitches MIN:MAX:N in metres, evenly spaced.
    #[arg(long, allow_hyphen_values = true)]
    pitch: isd_opt::Range,
    /// Flywheel masses MIN:MAX:N in kilograms, evenly spaced.
    #[arg(long, allow_hyphen_values = true)]
    mass: isd_opt::Range,
    /// Output file: CSV with a header line, or JSON lines if it ends in .jsonl.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Args)]
struct Common {
    /// The spec file (JSON).
    spec: PathBuf,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct BodeArgs {
    #[command(flatten)]
    common: Common,
    /// Print CSV (one row per design and frequency).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Frequencies in Hz, comma separated.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["fmin", "fmax", "points"])]
    frequencies: Option<Vec<f64>>,
    /// Lowest frequency of the log grid (Hz).
    #[arg(long, default_value_t = 0.1)]
    fmin: f64,
    /// Highest frequency of the log grid (Hz).
    #[arg(long, default_value_t = 100.0)]
    fmax: f64,
    /// Number of points of the log grid.
    #[arg(long, default_value_t = 301)]
    points: usize,
}

/// A failure and the exit status it gets.
struct Failure {
    status: u8,
    message: String,
}

fn usage(message: String) -> Failure {
    Failure { status: 2, message }
}

impl BodeArgs {
    fn grid(&self) -> Result<FrequencyGrid, Failure> {
        let ok = |f: f64| f.is_finite() && f > 0.0;
        if let Some(list) = &self.frequencies {
            if let Some(f) = list.iter().find(|f| !ok(**f)) {
                return Err(usage(format!(
                    "--frequencies: {f} is not a positive frequency in Hz"
                )));
            }
            return Ok(FrequencyGrid::List(list.clone()));
        }
        if !ok(self.fmin) {
            return Err(usage(format!(
                "--fmin must be a positive frequency in Hz (got {})",
                self.fmin
            )));
        }
        if !(ok(self.fmax) && self.fmax > self.fmin) {
            return Err(usage(format!(
                "--fmax must exceed --fmin (got {} ≤ {})",
                self.fmax, self.fmin
            )));
        }
        if self.points < 2 {
            return Err(usage(format!(
                "--points must be at least 2 (got {})",
                self.points
            )));
        }
        Ok(FrequencyGrid::Log {
            fmin: self.fmin,
            fmax: self.fmax,
            points: self.points,
        })
    }
}

fn load(common: &Common) -> Result<isd_spec::Model, Failure> {
    isd_spec::load(&common.spec).map_err(|e| usage(e.to_string()))
}

fn json<T: serde::Serialize>(doc: &T) -> String {
    serde_json::to_string_pretty(doc).expect("documents serialise") + "\n"
}

fn run(cli: Cli) -> Result<String, Failure> {
    Ok(match cli.command {
        Command::Norms(c) => {
            let doc = isd_report::norms(&load(&c)?);
            if c.json { json(&doc) } else { doc.to_text() }
        }
        Command::Step(c) => {
            let doc = isd_report::step(&load(&c)?);
            if c.json { json(&doc) } else { doc.to_text() }
        }
        Command::Tf(c) => {
            let doc = isd_report::tf(&load(&c)?);
            if c.json { json(&doc) } else { doc.to_text() }
        }
        Command::Bode(b) => {
            let grid = b.grid()?;
            let doc = isd_report::bode(&load(&b.common)?, &grid);
            if b.common.json {
                json(&doc)
            } else if b.csv {
                // CSV stays data; what is missing is said on stderr
                for w in &doc.warnings {
                    eprintln!("isd: warning: {w}");
                }
                doc.to_csv()
            } else {
                doc.to_text()
            }
        }
        Command::Sweep(a) => sweep(&a)?,
        Command::Schema => json(&isd_spec::schema()),
    })
}

/// Runs a sweep into `--out` (through a temporary file renamed at the end,
/// so an interrupted run never leaves a truncated file behind) and returns
/// the summary for stdout.
fn sweep(a: &SweepArgs) -> Result<String, Failure> {
    use std::io::IsTerminal;
    let model = isd_spec::load(&a.spec).map_err(|e| usage(e.to_string()))?;
    let file = a.spec.display();
    let Some(index) = model.designs.iter().position(|d| d.name == a.design) else {
        let names: Vec<&str> = model.designs.iter().map(|d| d.name.as_str()).collect();
        return Err(usage(format!(
            "--design: {file} has no design {:?} (it has {names:?})",
            a.design
        )));
    };
    let design = &model.designs[index];
    let Some((_, radius, shape)) = design.geometry.and_then(|g| g.flywheel) else {
        return Err(usage(format!(
            "--mass: {file}: designs[{index}].inerter must give flywheel_mass and flywheel_radius to sweep the flywheel mass"
        )));
    };
    let sweep = isd_opt::Sweep::new(
        &model.vehicle,
        &design.suspension,
        (radius, shape),
        &model.road,
        a.pitch,
        a.mass,
    );
    let format = isd_report::SweepFormat::for_path(&a.out);
    let io_error = |e: std::io::Error| Failure {
        status: 1,
        message: format!("{}: {e}", a.out.display()),
    };
    let partial = a.out.with_extension("partial");
    let mut w = std::io::BufWriter::new(std::fs::File::create(&partial).map_err(io_error)?);
    if let Some(h) = format.header() {
        w.write_all(h.as_bytes()).map_err(io_error)?;
    }
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(sweep.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let found = sweep
        .run(
            |s, p| format.write_row(s, p),
            |rows, done| {
                for r in rows {
                    w.write_all(r.as_bytes())?;
                }
                bar.set_position(done as u64);
                Ok(())
            },
        )
        .map_err(io_error)?;
    bar.finish_and_clear();
    w.flush().map_err(io_error)?;
    drop(w);
    std::fs::rename(&partial, &a.out).map_err(io_error)?;
    for (k, name) in ["comfort", "tyre_load", "travel"].iter().enumerate() {
        if let (n @ 1.., Some(why)) = (found.unbounded[k], found.reason[k]) {
            eprintln!(
                "isd: warning: {name} is unbounded at {n} of {} designs (left empty or null): {why}",
                sweep.len()
            );
        }
    }
    Ok(format!(
        "wrote {} designs to {}\n",
        sweep.len(),
        a.out.display()
    ))
}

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
