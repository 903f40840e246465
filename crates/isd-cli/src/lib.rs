//! `isd`: thin glue from the command line to isd-spec (input), isd-tf
//! (analysis), isd-opt (search) and isd-report (documents). A library so
//! that the fuzz targets drive the same parser and dispatch as the binary.

#![deny(missing_docs)]

use clap::{Args, Parser, Subcommand};
use isd_report::FrequencyGrid;
mod output;
mod terminal;

use std::io::Write;
use std::path::PathBuf;

/// Inerter–spring–damper quarter-car suspensions in closed form.
#[derive(Parser)]
#[command(name = "isd", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The design-review report: report.md, report.json and SVG figures in --out (and the paper's claims checked, when the spec gives them).
    Report(ReportArgs),
    /// r.m.s. comfort (body acceleration), tyre load, travel and ISO 2631-1 comfort on the spec's random road, and H∞ peaks.
    Norms(NormsArgs),
    /// Exact peaks of body and wheel displacement and acceleration after the spec's road step.
    Step(StepArgs),
    /// Frequency response (magnitude dB, phase deg) per unit road displacement.
    Bode(BodeArgs),
    /// One-sided power spectral densities per Hz of the six outputs and ISO 2631-1 weighted comfort on the spec's random road.
    Psd(PsdArgs),
    /// Every design driven over a road profile (a CSV file, an ISO 8608 realisation or a bump): the six outputs at every point, exact for the road linear between its points.
    Simulate(SimulateArgs),
    /// Transfer functions, poles and modes of each design.
    Tf(Common),
    /// Pitch × flywheel-mass grid of one design's r.m.s. measures, written to a file.
    Sweep(SweepArgs),
    /// Certified global optimum of one design's spring, damper and inerter within bounds.
    Optimise(OptimiseArgs),
    /// Non-dominated designs for two r.m.s. measures within bounds, each certified.
    Pareto(ParetoArgs),
    /// Every layout of the spec optimised at the same static stiffness, against the best spring–damper with it.
    Layouts(LayoutsArgs),
    /// The passive limit: the best any spring–damper–inerter network in parallel with the static spring could do (a convex programme solved by Clarabel, its answer rebuilt as an admittance and verified), against the best spring–damper and the spec's designs.
    Limit(LimitArgs),
    /// Print the JSON Schema of spec files.
    Schema,
    /// Write a starting spec for your own car (the example car: edit its vehicle and designs).
    Init(InitArgs),
}

#[derive(Args)]
struct InitArgs {
    /// The spec file to write.
    file: PathBuf,
    /// Replace the file if it exists.
    #[arg(long)]
    force: bool,
}

/// The starting spec `isd init` writes: `specs/example-car.json`, which a
/// test keeps valid and its report current.
const TEMPLATE: &str = include_str!("../../../specs/example-car.json");

#[derive(Args)]
struct ReportArgs {
    /// The spec file (JSON).
    spec: PathBuf,
    /// The folder to write into (created if missing).
    #[arg(long)]
    out: PathBuf,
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
    /// Write even when the output looks larger than the free space on its file system.
    #[arg(long)]
    force: bool,
    /// The measures, one column each, in this order (comma separated).
    #[arg(
        long,
        value_delimiter = ',',
        value_parser = isd_spec::parse_measure,
        default_values_t = isd_tf::Measure::EVERY
    )]
    measures: Vec<isd_tf::Measure>,
}

#[derive(Args)]
struct LayoutsArgs {
    /// The spec file (JSON): each design is a layout.
    spec: PathBuf,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// Print CSV: a row per static stiffness and layout.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// The measure minimised: comfort, tyre_load, travel or comfort_iso2631.
    #[arg(long, default_value_t = isd_tf::Measure::Comfort, value_parser = isd_spec::parse_measure)]
    objective: isd_tf::Measure,
    /// Static stiffnesses MIN:MAX:N (N/m); default: the first layout's.
    #[arg(long)]
    static_stiffness: Option<isd_opt::Range>,
    /// Bounds MIN:MAX of every spring other than the static one (N/m).
    #[arg(long, default_value_t = isd_spec::LAYOUT_BOUNDS[0].into())]
    springs: isd_opt::Interval,
    /// Bounds MIN:MAX of every damper, the reference's too (N·s/m).
    #[arg(long, default_value_t = isd_spec::LAYOUT_BOUNDS[1].into())]
    dampers: isd_opt::Interval,
    /// Bounds MIN:MAX of every inerter (kg).
    #[arg(long, default_value_t = isd_spec::LAYOUT_BOUNDS[2].into())]
    inerters: isd_opt::Interval,
    /// MEASURE<=LIMIT (SI units), met by every layout and the reference; repeatable.
    #[arg(long = "constraint", value_parser = isd_spec::parse_constraint)]
    constraints: Vec<(isd_tf::Measure, isd_opt::Limit)>,
    /// Most boxes each branch and bound may bound.
    #[arg(long, default_value_t = isd_opt::Options::default().max_boxes)]
    max_boxes: usize,
}

#[derive(Args)]
struct LimitArgs {
    /// The spec file (JSON): its vehicle and road; its designs are set against the limit.
    spec: PathBuf,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// Print CSV: a row per static stiffness and entry (the limit, the best spring–damper, each design).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// MEASURE or MEASURE:WEIGHT,… (a weighted sum of squares, each normalised by the best spring–damper's value of that measure).
    #[arg(long, default_value_t = ObjectiveTerms(vec![(isd_tf::Measure::Comfort, 1.0)]), value_parser = parse_objective)]
    objective: ObjectiveTerms,
    /// The static stiffness K, or MIN:MAX:N (N/m); default: each distinct static stiffness of the spec's designs.
    #[arg(long, value_parser = parse_levels)]
    static_stiffness: Option<Levels>,
    /// MEASURE<=LIMIT (SI units, or `passive`: the best spring–damper's value); repeatable.
    #[arg(long = "constraint", value_parser = isd_spec::parse_constraint)]
    constraints: Vec<(isd_tf::Measure, isd_opt::Limit)>,
    /// Bounds MIN:MAX of the best spring–damper's damper (N·s/m).
    #[arg(long, default_value_t = isd_spec::LAYOUT_BOUNDS[1].into())]
    dampers: isd_opt::Interval,
    /// The most real poles of the basis of the admittance (16 to 256): it doubles from 16 while the value improves.
    #[arg(long, default_value_t = isd_opt::limit::BASIS)]
    basis: usize,
    /// The degree of the reduced admittance (1 to 8): balanced truncation of the limit's, proven positive-real.
    #[arg(long, default_value_t = isd_opt::limit::DEGREE)]
    degree: usize,
    /// The passive frontier A,B: the limit of A with B held to each of --points levels, from B's own limit to A's.
    #[arg(long, value_delimiter = ',', value_parser = isd_spec::parse_measure, num_args = 1.., conflicts_with = "objective")]
    objectives: Vec<isd_tf::Measure>,
    /// Points of the frontier, both ends included.
    #[arg(long, default_value_t = 10, requires = "objectives")]
    points: usize,
    /// Write a copy of the spec with each point's reduced admittance (and the limit's own, where
    /// its degree is at most 12) added as designs beside the static spring, for norms, bode,
    /// step, psd, simulate and report to take as they are.
    #[arg(long, value_name = "FILE")]
    save_spec: Option<PathBuf>,
}

/// The static stiffnesses of `isd limit` (N/m).
#[derive(Clone, Debug)]
struct Levels(Vec<f64>);

/// `K` or `MIN:MAX:N` (N/m).
fn parse_levels(s: &str) -> Result<Levels, String> {
    if s.contains(':') {
        let r: isd_opt::Range = s.parse().map_err(|e: isd_opt::RangeError| e.to_string())?;
        if r.points > MAX_PARETO_POINTS {
            return Err(format!(
                "at most {MAX_PARETO_POINTS} levels (got {})",
                r.points
            ));
        }
        if r.points == 1 && r.min != r.max {
            return Err(format!(
                "{s:?}: one level from MIN ≠ MAX; give K alone, or N ≥ 2"
            ));
        }
        return Ok(Levels((0..r.points).map(|i| r.value(i)).collect()));
    }
    match s.trim().parse::<f64>() {
        Ok(k) if k.is_finite() && k > 0.0 => Ok(Levels(vec![k])),
        _ => Err(format!("{s:?} is not a positive stiffness K or MIN:MAX:N")),
    }
}

/// `isd limit`: the limit at each static stiffness, against the spec's
/// designs; and the line saying what `--save-spec` wrote.
fn limit(a: &LimitArgs) -> Result<(isd_report::PassiveLimitDoc, String), Failure> {
    let file = a.spec.display().to_string();
    // read once: the spec saved is the one the limit was computed for
    let text = isd_spec::read(&a.spec).map_err(|e| usage(e.to_string()))?;
    let model = isd_spec::parse(&file, &text).map_err(|e| usage(e.to_string()))?;
    let save = a
        .save_spec
        .as_deref()
        .map(|p| output::OutputFile::new(p, &[&a.spec], "--save-spec"))
        .transpose()?;
    if !(16..=256).contains(&a.basis) {
        return Err(usage(format!("--basis: from 16 to 256 (got {})", a.basis)));
    }
    if !(1..=8).contains(&a.degree) {
        return Err(usage(format!("--degree: from 1 to 8 (got {})", a.degree)));
    }
    let d = a.dampers;
    if !(d.min.is_finite() && d.max.is_finite() && d.min > 0.0 && d.max > d.min) {
        return Err(usage(format!(
            "--dampers: need 0 < MIN < MAX (got {}:{})",
            d.min, d.max
        )));
    }
    if let Some(m) = repeated(&a.objective.0.iter().map(|t| t.0).collect::<Vec<_>>()) {
        return Err(usage(format!("--objective: {m} is named twice")));
    }
    let travel = |m: &isd_tf::Measure| *m == isd_tf::Measure::Travel;
    let (objective, frontier) = match a.objectives.as_slice() {
        [] => (a.objective.0.clone(), None),
        [first, second] if first != second => {
            if travel(first) {
                return Err(usage(
                    "--objectives: travel first has no limit at the end where the second is free; give it second, e.g. comfort,travel".into(),
                ));
            }
            if !(3..=MAX_FRONTIER_POINTS).contains(&a.points) {
                return Err(usage(format!(
                    "--points: from 3 to {MAX_FRONTIER_POINTS} (got {}): each point is one programme of a few seconds",
                    a.points
                )));
            }
            if a.constraints.iter().any(|c| c.1 == isd_opt::Limit::Passive) {
                return Err(usage(
                    "--constraint M<=passive with --objectives: `passive` would be read against each end's objective differently; give the value".into(),
                ));
            }
            (vec![(*first, 1.0)], Some((*second, a.points)))
        }
        other => {
            return Err(usage(format!(
                "--objectives: two different measures A,B (got {})",
                other.iter().map(|m| m.name()).collect::<Vec<_>>().join(",")
            )));
        }
    };
    if objective.iter().all(|t| travel(&t.0)) && a.constraints.iter().all(|c| travel(&c.0)) {
        return Err(usage(format!(
            "--objective: {}",
            isd_opt::limit::LimitError::Rigid
        )));
    }
    let designs = isd_opt::limit::Compared::of_model(&model);
    let distinct = |ks: &mut dyn Iterator<Item = f64>| {
        let mut levels: Vec<f64> = Vec::new();
        for k in ks {
            if k.is_finite()
                && k > 0.0
                && !levels.iter().any(|&l| isd_opt::limit::same_stiffness(l, k))
            {
                levels.push(k);
            }
        }
        levels
    };
    let levels = match &a.static_stiffness {
        Some(levels) => distinct(&mut levels.0.iter().copied()),
        None => {
            let levels = distinct(&mut designs.iter().map(|d| d.static_stiffness));
            if levels.is_empty() {
                return Err(usage(format!(
                    "{}: no design has a positive static stiffness; give --static-stiffness K",
                    a.spec.display()
                )));
            }
            levels
        }
    };
    if frontier.is_some() && levels.len() != 1 {
        return Err(usage(format!(
            "--objectives: a frontier is at one static stiffness ({} here); give --static-stiffness K",
            levels.len()
        )));
    }
    let study = isd_opt::limit::LimitStudy {
        constraints: a.constraints.clone(),
        frontier,
        levels,
        designs,
        damper: d,
        basis: a.basis,
        degree: a.degree,
        ..isd_opt::limit::LimitStudy::new(model.vehicle, model.road, objective)
    };
    let doc = isd_report::limit(&model.name, &study.run());
    let saved = match (&save, &a.save_spec) {
        (Some(target), Some(path)) => {
            let designs = limit_designs(&doc);
            for p in &doc.points {
                if let Some(r) = p
                    .reduced
                    .as_ref()
                    .filter(|r| r.captured_percent.is_some_and(|c| c < 0.0))
                {
                    warn(&format!(
                        "--save-spec: at {} N/m the reduced admittance of degree {} is worse than the best \
                         spring–damper ({:.1} % of the possible gain): saved as computed; a higher --degree keeps more",
                        p.static_stiffness,
                        r.admittance.degree,
                        r.captured_percent.unwrap_or(0.0)
                    ));
                }
            }
            if designs.is_empty() {
                return Err(usage(
                    "--save-spec: no point has an admittance to save (see the warnings)".into(),
                ));
            }
            let (spec, names) = isd_spec::append(&file, &text, designs)
                .map_err(|e| usage(format!("--save-spec: {e}")))?;
            target.write(|w| w.write_all(spec.as_bytes()))?;
            let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
            format!(
                "wrote designs {} to {}\n",
                quoted.join(", "),
                path.display()
            )
        }
        _ => String::new(),
    };
    Ok((doc, saved))
}

/// The designs `isd limit --save-spec` writes: at each point, the reduced
/// admittance, and the limit's own where the spec takes its degree, each
/// beside the static spring.
fn limit_designs(
    doc: &isd_report::PassiveLimitDoc,
) -> Vec<(String, serde_json::Map<String, serde_json::Value>)> {
    // five significant digits: a name, not a value
    let short = |x: f64| format!("{x:.4e}").parse::<f64>().unwrap_or(x).to_string();
    let mut designs = Vec::new();
    for p in &doc.points {
        let at = match &p.frontier {
            Some(f) => match f.bound {
                Some(b) => format!(", {}<={}", f.measure, short(b)),
                None => format!(", {} free", f.measure),
            },
            None if doc.points.len() > 1 => format!(" at {} N/m", short(p.static_stiffness)),
            None => String::new(),
        };
        let full = p
            .admittance
            .as_ref()
            .filter(|y| y.degree <= isd_spec::MAX_ADMITTANCE_DEGREE);
        let reduced = p.reduced.as_ref().map(|r| &r.admittance);
        for y in [full, reduced].into_iter().flatten() {
            let mut form = serde_json::to_value(y).expect("a document serialises");
            let keys = form.as_object_mut().expect("an object");
            // the pole–residue form is the exact one; polynomials are printed for reading
            keys.remove("num");
            keys.remove("den");
            let name = format!("{} limit{at}, degree {}", doc.objective, y.degree);
            designs.push((
                name,
                serde_json::Map::from_iter([
                    (
                        "spring".to_string(),
                        serde_json::Value::from(p.static_stiffness),
                    ),
                    ("admittance".to_string(), form),
                ]),
            ));
        }
    }
    designs
}

/// The design, its variables and constraints: what `optimise` and `pareto` share.
#[derive(Args)]
struct SearchArgs {
    /// The spec file (JSON).
    spec: PathBuf,
    /// Print one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// The design to optimise (what is not bounded keeps its value).
    #[arg(long)]
    design: String,
    /// Ball-screw pitch bounds MIN:MAX (m), with --mass; radius and shape from the design's inerter.
    #[arg(long, requires = "mass", conflicts_with_all = ["inertance", "pitch_catalogue"])]
    pitch: Option<isd_opt::Interval>,
    /// Flywheel mass bounds MIN:MAX (kg), with --pitch or --pitch-catalogue.
    #[arg(long)]
    mass: Option<isd_opt::Interval>,
    /// Available pitches (m), comma separated: the best mass for each, and the best overall.
    #[arg(
        long,
        value_delimiter = ',',
        requires = "mass",
        conflicts_with = "inertance"
    )]
    pitch_catalogue: Option<Vec<f64>>,
    /// Inertance bounds MIN:MAX (kg).
    #[arg(long, conflicts_with = "mass")]
    inertance: Option<isd_opt::Interval>,
    /// Damper bounds MIN:MAX (N·s/m).
    #[arg(long)]
    damper: Option<isd_opt::Interval>,
    /// Spring bounds MIN:MAX (N/m).
    #[arg(long)]
    spring: Option<isd_opt::Interval>,
    /// A network element's bounds, PATH=MIN:MAX in its unit (N/m, N·s/m or kg), the path as in the spec
    /// below "network", e.g. parallel[1].series[0].damper=500:5000; repeatable.
    #[arg(long = "element", value_parser = parse_element)]
    elements: Vec<(String, isd_opt::Interval)>,
    /// MEASURE<=LIMIT (SI units), or MEASURE<=passive for the design without inerter; repeatable.
    #[arg(long = "constraint", value_parser = isd_spec::parse_constraint)]
    constraints: Vec<(isd_tf::Measure, isd_opt::Limit)>,
    /// Stop once the relative gap between the value and the certified lower bound is at most this.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Most boxes the branch and bound may bound (a count, so results are the same on any machine);
    /// a search it stops reports the bound reached and where it is weakest.
    #[arg(long, default_value_t = isd_opt::Options::default().max_boxes)]
    max_boxes: usize,
    /// The design whose measures normalise weights and give `passive` limits (default: this design
    /// without its inerters), e.g. the passive design when removing the inerter leaves the body undamped.
    #[arg(long, value_name = "NAME")]
    reference: Option<String>,
    /// Write a copy of the spec with the optimum (or every Pareto point) added as named designs
    /// (DESIGN-optimum, DESIGN-pareto-1, …), for bode, step and report to take as they are.
    #[arg(long, value_name = "FILE")]
    save_spec: Option<PathBuf>,
}

#[derive(Args)]
struct OptimiseArgs {
    #[command(flatten)]
    search: SearchArgs,
    /// comfort, tyre_load, travel or comfort_iso2631; or weighted, e.g. comfort:1,tyre_load:0.5 (Σ w·(J/J_passive)²).
    #[arg(long, default_value_t = ObjectiveTerms(vec![(isd_tf::Measure::Comfort, 1.0)]), value_parser = parse_objective)]
    objective: ObjectiveTerms,
    #[command(flatten)]
    payload: PayloadArgs,
}

/// `--sprung-mass`, `--unsprung-mass`: a payload to be robust to.
#[derive(Args)]
struct PayloadArgs {
    /// Robust to payload: sprung mass MIN:MAX (kg). The worst case of the objective over the masses is
    /// minimised, the constraints held throughout them, both bounds certified.
    #[arg(long, value_name = "MIN:MAX")]
    sprung_mass: Option<isd_opt::Interval>,
    /// Robust to payload: unsprung mass MIN:MAX (kg), alone or with --sprung-mass.
    #[arg(long, value_name = "MIN:MAX")]
    unsprung_mass: Option<isd_opt::Interval>,
}

impl PayloadArgs {
    /// The payload, checked (`command` names the command in messages);
    /// `None` without either flag.
    fn payload(&self, command: &str) -> Result<Option<isd_opt::Payload>, Failure> {
        if self.sprung_mass.is_none() && self.unsprung_mass.is_none() {
            return Ok(None);
        }
        let payload = isd_opt::Payload {
            sprung: self.sprung_mass,
            unsprung: self.unsprung_mass,
        };
        payload
            .check()
            .map_err(|e| usage(format!("{command}: {e}")))?;
        Ok(Some(payload))
    }
}

/// `--objective`: measures and their weights.
#[derive(Clone)]
struct ObjectiveTerms(Vec<(isd_tf::Measure, f64)>);

impl std::fmt::Display for ObjectiveTerms {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let terms: Vec<String> = self
            .0
            .iter()
            .map(|(m, w)| {
                if *w == 1.0 {
                    m.to_string()
                } else {
                    format!("{m}:{w}")
                }
            })
            .collect();
        f.write_str(&terms.join(","))
    }
}

#[derive(Args)]
struct ParetoArgs {
    #[command(flatten)]
    search: SearchArgs,
    /// The two measures, e.g. comfort,tyre_load: the first is minimised for levels of the second.
    #[arg(long, value_delimiter = ',', value_parser = isd_spec::parse_measure, num_args = 1..)]
    objectives: Vec<isd_tf::Measure>,
    /// Number of levels of the second measure.
    #[arg(long, default_value_t = 11)]
    points: usize,
    /// Print CSV: a row per point (both measures, the bound, the design).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    #[command(flatten)]
    payload: PayloadArgs,
}

fn parse_objective(s: &str) -> Result<ObjectiveTerms, String> {
    isd_spec::parse_objective(s).map(ObjectiveTerms)
}

fn parse_element(s: &str) -> Result<(String, isd_opt::Interval), String> {
    let (path, bounds) = s.split_once('=').ok_or_else(|| {
        format!("{s:?}: expected PATH=MIN:MAX, e.g. parallel[1].series[0].damper=500:5000")
    })?;
    let bounds = bounds
        .parse()
        .map_err(|e| format!("{s:?}: bounds {bounds:?}: {e}"))?;
    Ok((path.trim().to_string(), bounds))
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
struct NormsArgs {
    #[command(flatten)]
    common: Common,
    /// Count only frequencies FMIN:FMAX (Hz) in the r.m.s. measures.
    #[arg(long)]
    band: Option<isd_opt::Interval>,
}

#[derive(Args)]
struct StepArgs {
    #[command(flatten)]
    common: Common,
    /// The response itself at N evenly spaced times over the window (t = 0 meaning 0⁺): a table, --csv or --json.
    #[arg(long)]
    samples: Option<usize>,
    /// Print the samples as CSV (one row per design and time).
    #[arg(long, requires = "samples", conflicts_with = "json")]
    csv: bool,
}

#[derive(Args)]
struct BodeArgs {
    #[command(flatten)]
    common: Common,
    /// Print CSV (one row per design and frequency).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    #[command(flatten)]
    grid: GridArgs,
    /// Phase in (−180°, 180°] at every frequency instead of continuous along frequency.
    #[arg(long)]
    wrap_phase: bool,
    /// The complex gain's real and imaginary parts too.
    #[arg(long)]
    complex: bool,
    /// The outputs, in column order (comma separated; default all six).
    #[arg(
        long,
        value_delimiter = ',',
        value_parser = parse_signal,
        default_values_t = isd_tf::Output::ALL
    )]
    outputs: Vec<isd_tf::Output>,
}

fn parse_signal(s: &str) -> Result<isd_tf::Output, String> {
    s.trim()
        .parse()
        .map_err(|e: isd_tf::UnknownOutput| e.to_string())
}

/// The frequencies of `bode` and `psd`.
#[derive(Args)]
struct GridArgs {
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

#[derive(Args)]
struct PsdArgs {
    #[command(flatten)]
    common: Common,
    /// Print CSV (one row per design and frequency).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    #[command(flatten)]
    grid: GridArgs,
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    common: Common,
    /// Print CSV: a row per design and road point (`design,time,distance,road,` then the outputs).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// The road: a CSV file with the header `distance,height` (m; driven at the spec's road.speed) or
    /// `time,height` (s); `iso8608:CLASS` (A–H: a random realisation, --length, --spacing, --seed); or
    /// `bump:height=H,length=L` (a half-sine bump, m, after 5 m flat, over --length).
    #[arg(long)]
    road: String,
    /// Length of a generated road (m).
    #[arg(long, default_value_t = 100.0)]
    length: f64,
    /// Spacing of a generated road's points (m).
    #[arg(long, default_value_t = 0.05)]
    spacing: f64,
    /// Seed of an ISO 8608 realisation (the same road on every machine).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Also write the road driven as CSV (`distance,height`).
    #[arg(long, value_name = "FILE")]
    save_road: Option<PathBuf>,
}

/// The road a `simulate` asks for, at the spec's speed.
fn road_profile(a: &SimulateArgs, speed: f64) -> Result<isd_spec::Profile, Failure> {
    // `length`: the road's whole length (a bump's run-up and bump included)
    let generated = |what: &str, length: f64| -> Result<(), Failure> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(length) && ok(a.spacing) && length / a.spacing <= 1e8 && length >= a.spacing) {
            return Err(usage(format!(
                "--road {what}: --length and --spacing must be positive, the length at least one spacing and at most 10⁸ of them (got {length:e} and {:e})",
                a.spacing
            )));
        }
        Ok(())
    };
    if let Some(class) = a.road.strip_prefix("iso8608:") {
        let class = isd_tf::RoadClass::ALL
            .into_iter()
            .find(|c| c.letter().eq_ignore_ascii_case(class))
            .ok_or_else(|| {
                usage(format!(
                    "--road: {class:?} is not an ISO 8608 class (A to H)"
                ))
            })?;
        generated("iso8608", a.length)?;
        return Ok(isd_spec::Profile::iso8608(
            class, a.length, a.spacing, speed, a.seed,
        ));
    }
    if let Some(spec) = a.road.strip_prefix("bump:") {
        let (mut height, mut length) = (None, None);
        for part in spec.split(',') {
            let (key, value) = part.split_once('=').unwrap_or((part, ""));
            let v: f64 = value
                .trim()
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| usage(format!("--road bump: {part:?} is not KEY=NUMBER")))?;
            match key.trim() {
                "height" => height = Some(v),
                "length" if v > 0.0 => length = Some(v),
                "length" => {
                    return Err(usage(format!(
                        "--road bump: length must be positive (got {v})"
                    )));
                }
                other => {
                    return Err(usage(format!(
                        "--road bump: unknown key {other:?} (height, length)"
                    )));
                }
            }
        }
        let (Some(h), Some(l)) = (height, length) else {
            return Err(usage("--road bump: needs height=H,length=L (m)".into()));
        };
        let total = a.length.max(5.0 + l);
        generated("bump", total)?;
        if l < 4.0 * a.spacing {
            // fewer points across it than a half sine needs: at one or none
            // it vanishes from the road altogether
            return Err(usage(format!(
                "--road bump: length {l:e} m spans fewer than 4 spacings of --spacing {:e} m: give --spacing {:e} or less",
                a.spacing,
                l / 4.0
            )));
        }
        return Ok(isd_spec::Profile::bump(h, l, 5.0, total, a.spacing, speed));
    }
    isd_spec::Profile::open_csv(std::path::Path::new(&a.road), speed)
        .map_err(|e| usage(format!("--road: {e}")))
}

/// Most levels of a Pareto front or a layout comparison (each is a
/// certified optimisation).
const MAX_PARETO_POINTS: usize = 1_000;
/// Most points of a passive frontier (`isd limit --objectives`).
const MAX_FRONTIER_POINTS: usize = 50;

/// A failure and the exit status it gets.
pub struct Failure {
    /// 2 for bad input, 1 for an I/O failure, 0 when the reader closed
    /// stdout (nothing more to say).
    pub status: u8,
    /// What went wrong, naming the file and field.
    pub message: String,
}

fn usage(message: String) -> Failure {
    Failure { status: 2, message }
}

impl GridArgs {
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

/// Runs a parsed command line, writing what it prints to `out` (stdout):
/// text for a terminal escaped (see [`terminal`]), JSON and CSV as they are.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), Failure> {
    output::started();
    if cli.command.prints_text() {
        let mut printable = terminal::Printable::new(out);
        let result = run_command(cli, &mut printable);
        let finished = printable.finish().map_err(stdout_failure);
        result.and(finished)
    } else {
        run_command(cli, out)
    }
}

impl Command {
    /// `true` when the command prints text for people rather than JSON or
    /// CSV data (which keep every character as the spec spells it).
    fn prints_text(&self) -> bool {
        match self {
            Command::Report(_) | Command::Sweep(_) | Command::Init(_) => true,
            Command::Schema => false,
            Command::Tf(c) | Command::Norms(NormsArgs { common: c, .. }) => !c.json,
            Command::Step(a) => !(a.common.json || a.csv),
            Command::Bode(a) => !(a.common.json || a.csv),
            Command::Psd(a) => !(a.common.json || a.csv),
            Command::Simulate(a) => !(a.common.json || a.csv),
            Command::Optimise(a) => !a.search.json,
            Command::Pareto(a) => !(a.search.json || a.csv),
            Command::Layouts(a) => !(a.json || a.csv),
            Command::Limit(a) => !(a.json || a.csv),
        }
    }
}

fn run_command(cli: Cli, out: &mut dyn Write) -> Result<(), Failure> {
    let text = match cli.command {
        Command::Norms(n) => {
            let band = match n.band {
                Some(b) if !(b.min > 0.0 && b.max > b.min) => {
                    return Err(usage(format!(
                        "--band: need 0 < FMIN < FMAX (got {}:{})",
                        b.min, b.max
                    )));
                }
                b => b.map(|b| (b.min, b.max)),
            };
            let doc = isd_report::norms(&load(&n.common)?, band);
            if n.common.json {
                json(&doc)
            } else {
                doc.to_text()
            }
        }
        Command::Step(a) => match a.samples {
            Some(n) if n < 2 => {
                return Err(usage(format!("--samples must be at least 2 (got {n})")));
            }
            Some(n) => {
                let doc = isd_report::StepSamples::new(&load(&a.common)?, n);
                return print(&doc, a.common.json, a.csv, out);
            }
            None => {
                let doc = isd_report::step(&load(&a.common)?);
                if a.common.json {
                    json(&doc)
                } else {
                    doc.to_text()
                }
            }
        },
        Command::Tf(c) => {
            let doc = isd_report::tf(&load(&c)?);
            if c.json { json(&doc) } else { doc.to_text() }
        }
        Command::Bode(b) => {
            if let Some(o) = repeated(&b.outputs) {
                return Err(usage(format!("--outputs: {} is listed twice", o.name())));
            }
            let options = isd_report::BodeOptions {
                outputs: b.outputs.clone(),
                wrap_phase: b.wrap_phase,
                complex: b.complex,
            };
            let doc = isd_report::Bode::new(&load(&b.common)?, b.grid.grid()?, options);
            return print(&doc, b.common.json, b.csv, out);
        }
        Command::Simulate(a) => {
            let model = load(&a.common)?;
            let road = std::path::Path::new(&a.road);
            let saved = a
                .save_road
                .as_ref()
                .map(|p| output::OutputFile::new(p, &[&a.common.spec, road], "--save-road"))
                .transpose()?;
            let profile = road_profile(&a, model.road.speed)?;
            if let Some(target) = saved {
                target.write(|w| profile.write_csv(w))?;
            }
            let doc = isd_report::Simulate::new(&model, profile);
            return print(&doc, a.common.json, a.csv, out);
        }
        Command::Psd(p) => {
            let doc = isd_report::Psd::new(&load(&p.common)?, p.grid.grid()?);
            return print(&doc, p.common.json, p.csv, out);
        }
        Command::Sweep(a) => sweep(&a)?,
        Command::Report(a) => {
            let model = isd_spec::load(&a.spec).map_err(|e| usage(e.to_string()))?;
            // Computed whole before the first file is written.
            let report = isd_report::report(&model);
            output::write_files(&a.out, &report.files, &[&a.spec], "--out")?;
            // Unbounded quantities are part of the report (its Warnings section), not errors.
            let mut out = format!(
                "wrote {} files to {} ({} notes on unbounded or uncomputed quantities in report.md)\n",
                report.files.len(),
                a.out.display(),
                report.doc.warnings.len()
            );
            for v in &report.doc.summary.verdicts {
                out += &format!("- {v}\n");
            }
            out
        }
        Command::Optimise(a) => {
            let save = a.search.save_target()?;
            let (text, model) = a.search.spec()?;
            let mut study = a.search.study(&model, a.objective.0.clone())?;
            study.payload = a.payload.payload("optimise")?;
            let result = match study.run() {
                Err(
                    e @ (isd_opt::OptError::Infeasible
                    | isd_opt::OptError::NoFeasibleDesign(_)
                    | isd_opt::OptError::NotRobust(_)),
                ) if a.search.json => {
                    // Still a document, saying so; and still a failure.
                    let fail = |e: isd_opt::OptError| usage(format!("optimise: {e}"));
                    let doc = isd_report::infeasible(
                        &study.resolved_objective().map_err(fail)?,
                        &study.resolved_constraints().map_err(fail)?,
                        e.to_string(),
                    );
                    out.write_all(json(&doc).as_bytes())
                        .map_err(stdout_failure)?;
                    return Err(fail(e));
                }
                r => r.map_err(|e| usage(format!("optimise: {e}")))?,
            };
            let mut doc = isd_report::optimise(&result);
            let bounds = study.at_bounds(&result);
            doc.warnings.extend(
                bounds
                    .into_iter()
                    .map(|b| a.search.at_bound(&study, &result, b)),
            );
            let saved = match &save {
                Some(target) => {
                    let name = format!("{}-optimum", a.search.design);
                    let screw = (result.pitch, result.flywheel_mass);
                    a.search.save(
                        target,
                        &text,
                        vec![derived(name, &study, &result.optimum, screw)],
                    )?
                }
                None => String::new(),
            };
            let printed = if a.search.json {
                json(&doc)
            } else {
                doc.to_text()
            };
            with_saved(printed, &saved, !a.search.json)
        }
        Command::Pareto(a) => {
            let [first, second] = a.objectives[..] else {
                return Err(usage(format!(
                    "--objectives: give two measures, e.g. comfort,tyre_load (got {})",
                    a.objectives.len()
                )));
            };
            if first == second || !(2..=MAX_PARETO_POINTS).contains(&a.points) {
                return Err(usage(format!(
                    "--objectives must differ and --points be from 2 to {MAX_PARETO_POINTS} (got {})",
                    a.points
                )));
            }
            let save = a.search.save_target()?;
            let (text, model) = a.search.spec()?;
            let mut study = a.search.study(&model, vec![(first, 1.0)])?;
            study.payload = a.payload.payload("pareto")?;
            let front = match study.pareto(first, second, a.points) {
                Err(
                    e @ (isd_opt::OptError::Infeasible
                    | isd_opt::OptError::NoFeasibleDesign(_)
                    | isd_opt::OptError::NotRobust(_)),
                ) if a.search.json => {
                    let doc = isd_report::pareto_infeasible(
                        first,
                        second,
                        e.to_string(),
                        study.payload.as_ref(),
                    );
                    out.write_all(json(&doc).as_bytes())
                        .map_err(stdout_failure)?;
                    return Err(usage(format!("pareto: {e}")));
                }
                r => r.map_err(|e| usage(format!("pareto: {e}")))?,
            };
            let doc = isd_report::pareto(first, second, &front, a.points, study.payload.as_ref());
            let saved = match &save {
                Some(target) => {
                    let designs = front
                        .iter()
                        .enumerate()
                        .map(|(k, p)| {
                            let name = format!("{}-pareto-{}", a.search.design, k + 1);
                            derived(name, &study, &p.optimum, (p.pitch, p.flywheel_mass))
                        })
                        .collect();
                    a.search.save(target, &text, designs)?
                }
                None => String::new(),
            };
            let printed = tabular(
                &doc,
                a.search.json,
                a.csv,
                &doc.warnings,
                |d| d.to_csv(),
                |d| d.to_text(),
            );
            with_saved(printed, &saved, !a.search.json && !a.csv)
        }
        Command::Layouts(a) => {
            let doc = layouts(&a)?;
            tabular(
                &doc,
                a.json,
                a.csv,
                &doc.warnings,
                |d| d.to_csv(),
                |d| d.to_text(),
            )
        }
        Command::Limit(a) => {
            let (doc, saved) = limit(&a)?;
            let printed = tabular(
                &doc,
                a.json,
                a.csv,
                &doc.warnings,
                |d| d.to_csv(),
                |d| d.to_text(),
            );
            with_saved(printed, &saved, !(a.json || a.csv))
        }
        Command::Schema => json(&isd_spec::schema()),
        Command::Init(a) => {
            if !a.force && std::fs::symlink_metadata(&a.file).is_ok() {
                return Err(usage(format!(
                    "{} exists: choose another name, or --force to replace it",
                    a.file.display()
                )));
            }
            output::OutputFile::new(&a.file, &[], "FILE")?
                .write(|w| w.write_all(TEMPLATE.as_bytes()))?;
            let f = a.file.display();
            format!(
                "wrote {f}: the example car (400/45 kg, ISO 8608 class C road, four designs); edit its vehicle \
                 and designs, then run\n  isd norms {f}\n  isd step {f}\n  isd report {f} --out report\n"
            )
        }
    };
    out.write_all(text.as_bytes()).map_err(stdout_failure)
}

/// A failed write to stdout: exit status 1, or 0 with nothing said when
/// the reader closed the pipe (`isd … | head` has what it wanted).
pub fn stdout_failure(e: std::io::Error) -> Failure {
    match e.kind() {
        std::io::ErrorKind::BrokenPipe => Failure {
            status: 0,
            message: String::new(),
        },
        _ => Failure {
            status: 1,
            message: format!("cannot write to stdout: {e}"),
        },
    }
}

/// A document as JSON, CSV (its warnings on stderr: CSV stays data) or text.
fn tabular<T: serde::Serialize>(
    doc: &T,
    as_json: bool,
    as_csv: bool,
    warnings: &[String],
    csv: impl FnOnce(&T) -> String,
    text: impl FnOnce(&T) -> String,
) -> String {
    if as_json {
        json(doc)
    } else if as_csv {
        warnings.iter().for_each(|w| warn(w));
        csv(doc)
    } else {
        text(doc)
    }
}

/// Writes a streamed document to `out` as JSON, CSV (its warnings on
/// stderr: CSV stays data) or text.
fn print(
    doc: &dyn isd_report::stream::Streamed,
    json: bool,
    csv: bool,
    out: &mut dyn Write,
) -> Result<(), Failure> {
    if json {
        doc.write_json(out).map_err(stdout_failure)
    } else if csv {
        for w in doc.write_csv(out).map_err(stdout_failure)? {
            warn(&w.to_string());
        }
        Ok(())
    } else {
        doc.write_text(out).map_err(stdout_failure)
    }
}

/// The network of `design`, whose elements `flag` varies: a rational
/// admittance has none.
fn elements_of(
    design: &isd_spec::Design,
    index: usize,
    spec: &std::path::Path,
    flag: &str,
) -> Result<isd_tf::Network, Failure> {
    design.network().ok_or_else(|| {
        usage(format!(
            "{flag}: {}: designs[{index}] ({:?}) is a rational admittance: it has no elements to vary",
            spec.display(),
            design.name
        ))
    })
}

/// The leaf of `design` with a role (`--spring`, `--damper`, `--inertance`,
/// `--pitch`), or a message saying how to name one with `--element`.
fn role(
    design: &isd_spec::Design,
    index: usize,
    spec: &std::path::Path,
    (flag, kind): (&str, isd_tf::Element),
    leaf: Option<usize>,
) -> Result<usize, Failure> {
    let Some(leaf) = leaf else {
        let network = elements_of(design, index, spec, flag)?;
        let paths: Vec<String> = network
            .leaf_paths()
            .into_iter()
            .zip(network.elements())
            .filter(|(_, e)| e.0 == kind)
            .map(|(p, _)| p)
            .collect();
        return Err(usage(format!(
            "{flag}: {}: designs[{index}] ({:?}) has {} {}s in its network ({paths:?}); bound one with \
             --element PATH=MIN:MAX",
            spec.display(),
            design.name,
            paths.len(),
            kind.name()
        )));
    };
    Ok(leaf)
}

/// The ball screw of the inerter `--pitch`/`--mass` vary, and its leaf.
fn ball_screw(
    design: &isd_spec::Design,
    index: usize,
    spec: &std::path::Path,
    flag: &str,
) -> Result<(usize, isd_opt::BallScrew), Failure> {
    let leaf = role(
        design,
        index,
        spec,
        (flag, isd_tf::Element::Inerter),
        design.roles.inerter,
    )?;
    let file = spec.display();
    let at = match design.suspension {
        isd_spec::Suspension::Parallel(_) => format!("designs[{index}].inerter"),
        isd_spec::Suspension::Rational(_) => format!("designs[{index}].admittance"),
        isd_spec::Suspension::Network(ref n) => {
            format!("designs[{index}].network.{}", n.leaf_paths()[leaf])
        }
    };
    let Some(isd_spec::Flywheel { radius, shape, .. }) = design.geometry.and_then(|g| g.flywheel)
    else {
        return Err(usage(format!(
            "{flag}: {file}: {at} must give flywheel_mass and flywheel_radius to vary pitch and flywheel \
             mass (or use --inertance)"
        )));
    };
    if design.added_mass != isd_spec::AddedMass::default() {
        return Err(usage(format!(
            "{flag}: {file}: {at} sets flywheel_mass_on, so the mass it adds to the \
             vehicle would change with the flywheel mass, which pitch × mass searches hold out of the model; \
             vary --inertance instead or drop flywheel_mass_on"
        )));
    }
    Ok((leaf, isd_opt::BallScrew { radius, shape }))
}

/// The design named by `--design`, or a message listing the spec's designs.
fn find_design<'m>(
    model: &'m isd_spec::Model,
    spec: &std::path::Path,
    name: &str,
) -> Result<(usize, &'m isd_spec::Design), Failure> {
    model
        .designs
        .iter()
        .enumerate()
        .find(|(_, d)| d.name == name)
        .ok_or_else(|| {
            let shown: Vec<&str> = model
                .designs
                .iter()
                .take(12)
                .map(|d| d.name.as_str())
                .collect();
            let more = match model.designs.len().saturating_sub(shown.len()) {
                0 => String::new(),
                n => format!(" and {n} more"),
            };
            usage(format!(
                "--design: {} has no design {name:?} (it has {shown:?}{more})",
                spec.display()
            ))
        })
}

impl SearchArgs {
    /// The study these arguments ask for.
    /// The `--save-spec` file, checked before anything is computed (never the spec itself).
    fn save_target(&self) -> Result<Option<output::OutputFile>, Failure> {
        self.save_spec
            .as_deref()
            .map(|p| output::OutputFile::new(p, &[&self.spec], "--save-spec"))
            .transpose()
    }

    /// The spec's text and the model it gives, read once: what is optimised
    /// and what `--save-spec` copies are the same, even if the file changes
    /// meanwhile or is a pipe.
    fn spec(&self) -> Result<(String, isd_spec::Model), Failure> {
        let text = isd_spec::read(&self.spec).map_err(|e| usage(e.to_string()))?;
        let model = isd_spec::parse(&self.spec.display().to_string(), &text)
            .map_err(|e| usage(e.to_string()))?;
        Ok((text, model))
    }

    /// Writes `designs` (named from `--design`) into a copy of the spec's
    /// `text` at `target`; returns the line that says so.
    fn save(
        &self,
        target: &output::OutputFile,
        text: &str,
        designs: Vec<isd_spec::Derived>,
    ) -> Result<String, Failure> {
        let file = self.spec.display().to_string();
        let (spec, names) = isd_spec::derive(&file, text, &self.design, &designs)
            .map_err(|e| usage(format!("--save-spec: {e}")))?;
        target.write(|w| w.write_all(spec.as_bytes()))?;
        let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
        let path = self
            .save_spec
            .as_deref()
            .unwrap_or(std::path::Path::new(""))
            .display();
        Ok(format!("wrote designs {} to {path}\n", quoted.join(", ")))
    }

    /// Says which bound the optimum sits on, by the flag that set it.
    fn at_bound(
        &self,
        study: &isd_opt::Study,
        result: &isd_opt::StudyResult,
        at: isd_opt::AtBound,
    ) -> String {
        use isd_opt::AtBound;
        let end = |upper: bool| if upper { "upper" } else { "lower" };
        match at {
            AtBound::Element { leaf, upper } => {
                let path = &study.base.leaf_paths()[leaf];
                let (kind, value) = result.optimum.design.elements()[leaf];
                let flag = if self.elements.iter().any(|(p, _)| p == path) {
                    format!("--element {path}")
                } else {
                    match kind {
                        isd_tf::Element::Spring => "--spring",
                        isd_tf::Element::Damper => "--damper",
                        isd_tf::Element::Inerter => "--inertance",
                    }
                    .to_string()
                };
                let then = if value == 0.0 {
                    "an element of value 0 does nothing (in series, its branch carries no force): \
                     within these bounds the layout is better without it"
                } else {
                    "widening it may give a better design"
                };
                format!(
                    "the optimum is at the {} bound of {flag} ({path} = {value} {}): {then}",
                    end(upper),
                    kind.unit()
                )
            }
            AtBound::BallScrew { upper: true } => "the optimum is at the largest inertance --pitch and --mass allow \
                 (the finest pitch with the heaviest flywheel): a finer pitch or a heavier flywheel may give a better design"
                .into(),
            AtBound::BallScrew { upper: false } => "the optimum is at the smallest inertance --pitch and --mass allow \
                 (the coarsest pitch with the lightest flywheel): a coarser pitch or a lighter flywheel may give a better design"
                .into(),
            AtBound::Mass { upper } => format!(
                "the optimum's flywheel is at the {} bound of --mass: widening it may give a better design",
                end(upper)
            ),
        }
    }

    fn study(
        &self,
        model: &isd_spec::Model,
        objective: Vec<(isd_tf::Measure, f64)>,
    ) -> Result<isd_opt::Study, Failure> {
        use isd_opt::InerterBounds;
        use isd_tf::Element;
        let (index, design) = find_design(&model, &self.spec, &self.design)?;
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(usage(format!(
                "--tolerance must be in (0, 1) (got {})",
                self.tolerance
            )));
        }
        let spec = &self.spec;
        let roles = design.roles;
        let mut elements = Vec::new();
        for (flag, kind, leaf, bounds) in [
            ("--spring", Element::Spring, roles.spring, self.spring),
            ("--damper", Element::Damper, roles.damper, self.damper),
            (
                "--inertance",
                Element::Inerter,
                roles.inerter,
                self.inertance,
            ),
        ] {
            if let Some(b) = bounds {
                elements.push((role(design, index, spec, (flag, kind), leaf)?, b));
            }
        }
        let network = elements_of(design, index, spec, "--design")?;
        let paths = network.leaf_paths();
        for (path, bounds) in &self.elements {
            let Some(leaf) = paths.iter().position(|p| p == path) else {
                return Err(usage(format!(
                    "--element: {}: designs[{index}] ({:?}) has no element {path:?} (its elements: {paths:?})",
                    spec.display(),
                    design.name
                )));
            };
            if let Some((other, _)) = elements.iter().find(|(l, _)| *l == leaf) {
                return Err(usage(format!(
                    "--element: {path} is bounded twice (also as element {})",
                    paths[*other]
                )));
            }
            elements.push((leaf, *bounds));
        }
        let inerter = match (&self.pitch, &self.pitch_catalogue, &self.mass) {
            (Some(pitch), _, Some(mass)) => {
                if pitch.min <= 0.0 {
                    return Err(usage("--pitch: MIN must be positive".into()));
                }
                let (leaf, screw) = ball_screw(design, index, spec, "--pitch")?;
                Some((
                    leaf,
                    InerterBounds::BallScrew {
                        screw,
                        pitch: *pitch,
                        mass: *mass,
                    },
                ))
            }
            (_, Some(pitches), Some(mass)) => {
                if let Some(p) = pitches.iter().find(|p| !(p.is_finite() && **p > 0.0)) {
                    return Err(usage(format!(
                        "--pitch-catalogue: {p} is not a positive pitch in metres"
                    )));
                }
                let (leaf, screw) = ball_screw(design, index, spec, "--pitch-catalogue")?;
                Some((
                    leaf,
                    InerterBounds::Catalogue {
                        screw,
                        pitches: pitches.clone(),
                        mass: *mass,
                    },
                ))
            }
            (None, None, Some(_)) => {
                return Err(usage("--mass needs --pitch or --pitch-catalogue".into()));
            }
            _ => None,
        };
        if let Some((leaf, _)) = &inerter {
            if elements.iter().any(|e| e.0 == *leaf) {
                return Err(usage(format!(
                    "--pitch/--pitch-catalogue: {} is already bounded by --element",
                    paths[*leaf]
                )));
            }
        }
        // An inertance bound on a single inerter is also the searched inerter (for the report).
        let inerter = inerter.or_else(|| {
            self.inertance
                .zip(roles.inerter)
                .map(|(b, leaf)| (leaf, InerterBounds::Inertance(b)))
        });
        if let Some((leaf, InerterBounds::Inertance(_))) = &inerter {
            elements.retain(|e| e.0 != *leaf);
        }
        let reference = match &self.reference {
            Some(name) => {
                let (_, r) = find_design(&model, &self.spec, name)?;
                Some((model.vehicle_for(r), r.suspension.admittance()))
            }
            None => None,
        };
        Ok(isd_opt::Study {
            reference,
            vehicle: model.vehicle_for(design),
            base: network,
            road: model.road,
            objective,
            elements,
            inerter,
            constraints: self.constraints.clone(),
            options: isd_opt::Options {
                tolerance: self.tolerance,
                max_boxes: self.max_boxes,
            },
            payload: None,
        })
    }
}

/// Runs a sweep into `--out` (through a temporary renamed at the end, so an
/// interrupted or failed run leaves no truncated file and the previous file
/// as it was) and returns the summary for stdout.
fn sweep(a: &SweepArgs) -> Result<String, Failure> {
    use std::io::IsTerminal;
    let model = isd_spec::load(&a.spec).map_err(|e| usage(e.to_string()))?;
    let file = a.spec.display();
    let (index, design) = find_design(&model, &a.spec, &a.design)?;
    let (leaf, screw) = ball_screw(design, index, &a.spec, "--mass")?;
    if let Some(m) = repeated(&a.measures) {
        return Err(usage(format!("--measures: {} is listed twice", m.name())));
    }
    let Some(points) = a.pitch.points.checked_mul(a.mass.points) else {
        return Err(usage(format!(
            "--pitch, --mass: a grid of {} × {} points is more than this machine can count",
            a.pitch.points, a.mass.points
        )));
    };
    let out = output::OutputFile::new(&a.out, &[&a.spec], "--out")?;
    let sweep = isd_opt::Sweep::new(
        &model.vehicle_for(design),
        &elements_of(design, index, &a.spec, "--design")?,
        leaf,
        (screw.radius, screw.shape),
        &model.road,
        (a.pitch, a.mass),
        &a.measures,
    )
    .map_err(|e| usage(format!("--design: {file}: designs[{index}]: {e}")))?;
    let format = isd_report::SweepFormat::for_path(&a.out);
    if let Some(free) = out.free_space().filter(|_| !a.force) {
        // Size from the widest of a few rows, with a margin for longer digits.
        let mut row = String::new();
        for (i, j) in [(0, 0), (a.pitch.points - 1, a.mass.points - 1)] {
            let mut r = String::new();
            format.write_row(&mut r, &sweep.point(i, j), &a.measures);
            row = row.max(r);
        }
        let estimate = (row.len() as f64 * 1.1 + 8.0) * points as f64;
        if estimate > free as f64 {
            return Err(usage(format!(
                "--out: the sweep writes about {} ({points} rows) but {} has only {} free; \
                 use --force to write it anyway",
                bytes(estimate),
                a.out.display(),
                bytes(free as f64)
            )));
        }
    }
    // A signal stops the sweep between blocks; the temporary is removed and
    // the output is left as it was.
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(points as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let found = out.write(|w| {
        format.write(&sweep, w, |done| {
            if output::interrupted().is_some() {
                return Err(output::interruption());
            }
            bar.set_position(done as u64);
            Ok(())
        })
    });
    bar.finish_and_clear();
    let found = found?;
    for measure in &a.measures {
        let k = measure.index();
        if let (n @ 1.., Some(why)) = (found.unbounded[k], found.reason[k]) {
            warn(&format!(
                "{} is unbounded at {n} of {points} designs (left empty or null): {why}",
                measure.name()
            ));
        }
    }
    Ok(format!("wrote {points} designs to {}\n", a.out.display()))
}

/// A byte count for people.
fn bytes(n: f64) -> String {
    match n {
        n if n >= 1e12 => format!("{:.1} TB", n / 1e12),
        n if n >= 1e9 => format!("{:.1} GB", n / 1e9),
        n if n >= 1e6 => format!("{:.1} MB", n / 1e6),
        n => format!("{:.0} kB", (n / 1e3).ceil()),
    }
}

/// `isd layouts`: the spec's layouts ([`isd_opt::Layout::of_model`]) at each
/// static stiffness.
fn layouts(a: &LayoutsArgs) -> Result<isd_report::LayoutsDoc, Failure> {
    let model = isd_spec::load(&a.spec).map_err(|e| usage(e.to_string()))?;
    let bounds = isd_opt::KindBounds {
        spring: a.springs,
        damper: a.dampers,
        inerter: a.inerters,
    };
    for (flag, i) in [
        ("--springs", a.springs),
        ("--dampers", a.dampers),
        ("--inerters", a.inerters),
    ] {
        if !(i.min.is_finite() && i.max.is_finite() && i.min >= 0.0 && i.max > i.min) {
            return Err(usage(format!(
                "{flag}: need 0 ≤ MIN < MAX (got {}:{})",
                i.min, i.max
            )));
        }
    }
    let (layouts, warnings) = isd_opt::Layout::of_model(&model, &bounds);
    let Some(first) = layouts.first() else {
        return Err(usage(format!(
            "{}: no design has a single parallel spring that sets its static stiffness",
            a.spec.display()
        )));
    };
    let levels: Vec<f64> = match a.static_stiffness {
        Some(r) if r.points > MAX_PARETO_POINTS => {
            return Err(usage(format!(
                "--static-stiffness: at most {MAX_PARETO_POINTS} levels (got {}): each is a certified optimisation per layout",
                r.points
            )));
        }
        Some(r) => (0..r.points).map(|i| r.value(i)).collect(),
        None => vec![first.network.static_stiffness()],
    };
    let constraints = a
        .constraints
        .iter()
        .map(|&(measure, limit)| match limit {
            isd_opt::Limit::Value(limit) => Ok(isd_opt::Constraint { measure, limit }),
            isd_opt::Limit::Passive => Err(usage(
                "--constraint: give layouts a limit as a value (each layout's passive counterpart differs)".into(),
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let comparison = isd_opt::Comparison {
        vehicle: model.vehicle,
        road: model.road,
        measure: a.objective,
        constraints,
        damper: a.dampers,
        levels,
        options: isd_opt::Options {
            max_boxes: a.max_boxes,
            ..isd_opt::Options::default()
        },
    };
    let levels = comparison.run(&layouts);
    Ok(isd_report::layouts(
        &model.name,
        a.objective,
        &bounds,
        &layouts,
        &levels,
        warnings,
    ))
}

/// `optimum` as a design derived from the study's: the leaves it changed,
/// and the ball screw's pitch and flywheel mass when they were bounded.
fn derived(
    name: String,
    study: &isd_opt::Study,
    optimum: &isd_opt::Optimum,
    (pitch, mass): (Option<f64>, Option<f64>),
) -> isd_spec::Derived {
    let base = study.base.elements();
    let screw = match (&study.inerter, pitch, mass) {
        (Some((leaf, _)), Some(p), Some(m)) => Some((*leaf, p, m)),
        _ => None,
    };
    let values = optimum
        .design
        .elements()
        .iter()
        .enumerate()
        .filter(|(i, (_, v))| *v != base[*i].1 && screw.is_none_or(|s| s.0 != *i))
        .map(|(i, (_, v))| (i, *v))
        .collect();
    isd_spec::Derived {
        name,
        values,
        screw,
    }
}

/// What a command prints, and `saved` (what it wrote besides): after it in
/// a text for people, on stderr when stdout holds data (JSON, CSV).
fn with_saved(printed: String, saved: &str, text: bool) -> String {
    if text {
        printed + saved
    } else {
        if !saved.is_empty() {
            let _ = write!(std::io::stderr(), "isd: {saved}");
        }
        printed
    }
}

/// The first entry of `list` that an earlier one repeats.
fn repeated<T: PartialEq>(list: &[T]) -> Option<&T> {
    list.iter()
        .enumerate()
        .find_map(|(i, x)| list[..i].contains(x).then_some(x))
}

/// A warning on stderr; a stderr that cannot be written (`2> /dev/full`)
/// is no reason to fail the command whose result went to stdout.
pub fn warn(message: &str) {
    // one line, whatever a name or path in it holds
    let message = isd_report::printable(message);
    let _ = writeln!(std::io::stderr(), "isd: warning: {message}");
}
