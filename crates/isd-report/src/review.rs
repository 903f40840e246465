//! `isd report`: the design-review report. One [`ReviewDoc`] holds every
//! number; report.md, report.json and the SVG figures are all drawn from
//! it, so nothing in the markdown is typed by hand.

use crate::norms::HinfDoc;
use crate::paper::{ClaimDoc, NominalDoc, PitchPenaltyDoc};
use crate::plots::{self, Marker, Panel, Series};
use crate::{DesignInfo, ModesDoc, OptimiseDoc, Warning};
use isd_opt::paper::{
    self as check, Consistency, Curve, MassSweep, NominalCheck, PitchSweep, Readings, SweepCurves,
};
use isd_spec::{Design, Model, Paper};
use isd_tf::{Measure, Output, QuarterCar, StepInput};
use serde::Serialize;
use std::collections::BTreeMap;

/// A value and its change against the reference design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Valued {
    /// The value (SI units); `null` when unbounded or not computed.
    pub value: Option<f64>,
    /// `100·(value/reference − 1)` (%).
    pub change_percent: Option<f64>,
    /// `true` when `value` is `null` because the measure is infinite (not
    /// merely not computed); omitted otherwise.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub unbounded: bool,
}

/// A step-response peak and its change.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakValued {
    /// `sup |y|` over `(0, T]` (m or m/s²).
    pub value: Option<f64>,
    /// Where (s).
    pub time: Option<f64>,
    /// Change against the reference (%).
    pub change_percent: Option<f64>,
}

/// One design in the review.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReviewDesign {
    /// The design.
    #[serde(flatten)]
    pub design: DesignInfo,
    /// Modes; `null` when the poles could not be computed.
    pub modes: Option<ModesDoc>,
    /// r.m.s. measures on the spec's road: comfort, tyre_load, travel, comfort_iso2631.
    pub rms: BTreeMap<Measure, Valued>,
    /// Step-response peaks (the model as written).
    pub step: BTreeMap<Output, PeakValued>,
    /// H∞ peak of each output per unit road displacement.
    pub hinf: BTreeMap<&'static str, HinfDoc>,
}

/// The top of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryDoc {
    /// The design with the least value of each r.m.s. measure (bounded ones only).
    pub best: BTreeMap<Measure, Option<String>>,
    /// The verdicts, one sentence each.
    pub verdicts: Vec<String>,
}

/// One figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlotDoc {
    /// File name in the report folder.
    pub file: String,
    /// The CSV beside it with every number it plots
    /// (`panel,x_label,y_label,series,x,y`).
    pub data: String,
    /// What it shows.
    pub title: String,
}

/// The reproduction criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriterionDoc {
    /// Percentage points.
    pub points: f64,
    /// Fraction of the paper's value.
    pub relative: f64,
}

/// The report.json document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReviewDoc {
    /// Spec name.
    pub spec: String,
    /// What was reviewed: vehicle, road, step and designs, the defaults named.
    pub reviewed: ReviewedDoc,
    /// The design changes are measured against; `null` when there is none.
    pub reference: Option<String>,
    /// The road of the r.m.s. measures.
    pub road: RoadValues,
    /// The road step.
    pub step: StepValues,
    /// Summary and verdicts.
    pub summary: SummaryDoc,
    /// Every design.
    pub designs: Vec<ReviewDesign>,
    /// The certified optimum the spec asks for.
    pub optimum: Option<OptimiseDoc>,
    /// The spec's layouts compared at equal static stiffness, when it asks.
    pub layouts: Option<crate::LayoutsDoc>,
    /// The paper checked, when the spec gives one.
    pub paper: Option<String>,
    /// When a claim counts as reproduced: same sign, and within
    /// `max(points, relative·|paper|)` percentage points.
    pub reproduced_within: Option<CriterionDoc>,
    /// Its claims, each checked.
    pub claims: Vec<ClaimDoc>,
    /// Claims about designs with the same dynamics, which must agree.
    pub paper_consistency: Vec<Consistency>,
    /// The paper's nominal inertance against its stated ball screw.
    pub nominal: Option<NominalDoc>,
    /// Where the body acceleration returns to the passive value along the pitch sweep.
    pub pitch_penalty: Option<PitchPenaltyDoc>,
    /// The figures.
    pub plots: Vec<PlotDoc>,
    /// What could not be computed, and why.
    pub warnings: Vec<Warning>,
}

/// A white-velocity road.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadValues {
    /// Roughness κ (m³/cycle).
    pub roughness: f64,
    /// Speed (m/s).
    pub speed: f64,
}

/// A road step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepValues {
    /// Height (m).
    pub height: f64,
    /// Window of the peaks (s).
    pub duration: f64,
    /// Rise time of the ramp (s); 0 for an ideal step.
    pub rise_time: f64,
}

/// What a report reviewed, as the spec gave it (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReviewedDoc {
    /// Sprung mass (kg).
    pub sprung_mass: f64,
    /// Unsprung mass (kg).
    pub unsprung_mass: f64,
    /// Tyre stiffness (N/m).
    pub tyre_stiffness: f64,
    /// Tyre damping (N·s/m).
    pub tyre_damping: f64,
    /// The ISO 8608 road class, when the road was given as one.
    pub road_class: Option<&'static str>,
    /// Road roughness κ (m³/cycle).
    pub road_roughness: f64,
    /// Road speed (m/s).
    pub road_speed: f64,
    /// Step height (m).
    pub step_height: f64,
    /// Window of the step peaks (s).
    pub step_duration: f64,
    /// Rise time of the road ramp (s); 0 for an ideal step.
    pub step_rise_time: f64,
    /// The inputs the spec left to their defaults, by spec path (`step.height`).
    pub defaults: Vec<&'static str>,
    /// Every design's suspension for people, rounded to 6 significant digits
    /// (the exact values are in `designs`).
    pub suspensions: Vec<SuspensionDoc>,
}

/// One design's suspension as a line for people.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuspensionDoc {
    /// The design.
    pub design: String,
    /// `spring 50000 N/m ∥ damper 3000 N·s/m ∥ inertance 250 kg`, or the network.
    pub elements: String,
    /// Static stiffness (N/m): what carries the body's weight.
    pub static_stiffness: f64,
    /// The ball screw, when the spec gave one: `pitch 20 mm, flywheel 1.5 kg × 0.059 m`.
    pub ball_screw: Option<String>,
}

impl ReviewedDoc {
    fn of(model: &Model) -> Self {
        let v = &model.vehicle;
        let d = model.defaults;
        let defaults = [
            (d.road_roughness, "road.roughness"),
            (d.road_speed, "road.speed"),
            (d.step_height, "step.height"),
            (d.step_duration, "step.duration"),
            (d.step_rise_time, "step.rise_time"),
        ]
        .into_iter()
        .filter_map(|(used, path)| used.then_some(path))
        .collect();
        let round = |x: f64| crate::num(format!("{x:.5e}").parse().unwrap_or(x));
        let suspensions = model
            .designs
            .iter()
            .map(|d| {
                let elements = match &d.suspension {
                    isd_spec::Suspension::Parallel(p) => {
                        let mut e = format!(
                            "spring {} N/m ∥ damper {} N·s/m",
                            round(p.spring),
                            round(p.damper)
                        );
                        if p.inertance > 0.0 {
                            e += &format!(" ∥ inerter {} kg", round(p.inertance));
                        }
                        e
                    }
                    isd_spec::Suspension::Network(n) => format!("{n:.6} (N/m, N·s/m, kg)"),
                };
                let ball_screw = d.geometry.map(|g| match g.flywheel {
                    Some(f) => format!(
                        "pitch {} mm, flywheel {} kg, radius {} m",
                        round(g.pitch * 1e3),
                        round(f.mass),
                        round(f.radius)
                    ),
                    None => format!(
                        "pitch {} mm, flywheel inertia {} kg·m²",
                        round(g.pitch * 1e3),
                        round(g.flywheel_inertia)
                    ),
                });
                SuspensionDoc {
                    design: d.name.clone(),
                    elements,
                    static_stiffness: d.network().static_stiffness(),
                    ball_screw,
                }
            })
            .collect();
        Self {
            sprung_mass: v.sprung_mass,
            unsprung_mass: v.unsprung_mass,
            tyre_stiffness: v.tyre_stiffness,
            tyre_damping: v.tyre_damping,
            road_class: model.road_class.map(|c| c.letter()),
            road_roughness: model.road.roughness,
            road_speed: model.road.speed,
            step_height: model.step.height,
            step_duration: model.step.duration,
            step_rise_time: model.step.rise_time,
            defaults,
            suspensions,
        }
    }

    /// The "What was reviewed" section of report.md.
    fn to_markdown(&self) -> String {
        let default = |path: &str| {
            if self.defaults.contains(&path) {
                " (default)"
            } else {
                ""
            }
        };
        let n = crate::num;
        let mut s = String::from(
            "## What was reviewed

",
        );
        s += &format!(
            "- **Vehicle** (quarter car): sprung mass {} kg, unsprung mass {} kg, tyre stiffness {} N/m, {}.
",
            n(self.sprung_mass),
            n(self.unsprung_mass),
            n(self.tyre_stiffness),
            if self.tyre_damping > 0.0 {
                format!("tyre damping {} N·s/m (fed by the road velocity)", n(self.tyre_damping))
            } else {
                "no tyre damping".into()
            }
        );
        let road = match self.road_class {
            Some(c) => format!(
                "ISO 8608 class {c} (κ = {:e} m³/cycle)",
                self.road_roughness
            ),
            None => format!(
                "roughness κ = {:e} m³/cycle{}",
                self.road_roughness,
                default("road.roughness")
            ),
        };
        s += &format!(
            "- **Random road** (r.m.s. measures): white road velocity, {road}, at V = {} m/s{}.
",
            n(self.road_speed),
            default("road.speed")
        );
        s += &format!(
            "- **Road step** (step peaks): height {} m{}, peaks over (0, {}] s{}, {}.
",
            n(self.step_height),
            default("step.height"),
            n(self.step_duration),
            default("step.duration"),
            if self.step_rise_time > 0.0 {
                format!("ramped over {} s", n(self.step_rise_time))
            } else {
                format!("an ideal step{}", default("step.rise_time"))
            }
        );
        s += "
| design | suspension | static stiffness N/m | ball screw |
|---|---|---:|---|
";
        for d in &self.suspensions {
            s += &format!(
                "| {} | {} | {} | {} |
",
                md(&d.design),
                md(&d.elements),
                n(d.static_stiffness),
                md(d.ball_screw.as_deref().unwrap_or("—"))
            );
        }
        s + "
"
    }
}

/// The report: its document and the files it makes.
pub struct Report {
    /// report.json's content.
    pub doc: ReviewDoc,
    /// `(file name, content)`: report.md, report.json and the SVG figures.
    pub files: Vec<(String, String)>,
}

/// Text from the spec (names, and messages that quote them) made safe for
/// markdown: no table cell, line, link or HTML tag can be opened by it.
fn md(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' | '|' | '[' | ']' | '`' | '*' => {
                out.push('\\');
                out.push(c);
            }
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\n' | '\r' => out.push(' '),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A file-name-safe form of a design name.
fn slug(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// Longest figure file name kept as it is (bytes, before `.svg`); file systems allow 255.
const MAX_STEM: usize = 96;

/// The report's file names: file-system safe, short enough, and unique even
/// on file systems that fold case. A name that would collide with an earlier
/// one, or is too long, gets a short suffix from a hash of the design name,
/// stable from run to run.
#[derive(Default)]
struct FileNames(std::collections::HashSet<String>);

impl FileNames {
    /// Takes `name` as it is (report.md, report.json, fixed figure names).
    fn reserve(&mut self, name: &str) {
        self.0.insert(name.to_lowercase());
    }

    /// `KIND-DESIGN.svg`, made unique.
    fn figure(&mut self, kind: &str, design: &str) -> String {
        let full = format!("{kind}-{}", slug(design));
        let mut stem: String = full.clone();
        if stem.len() > MAX_STEM {
            let mut cut = MAX_STEM;
            while !stem.is_char_boundary(cut) {
                cut -= 1;
            }
            stem.truncate(cut);
        }
        let hash = fnv1a(design.as_bytes());
        let mut candidate = if stem.len() < full.len() {
            format!("{stem}-{hash:08x}.svg")
        } else {
            format!("{stem}.svg")
        };
        let mut k = 1u32;
        while self.0.contains(&candidate.to_lowercase()) {
            candidate = if k == 1 {
                format!("{stem}-{hash:08x}.svg")
            } else {
                format!("{stem}-{hash:08x}-{k}.svg")
            };
            k += 1;
        }
        self.reserve(&candidate);
        candidate
    }
}

/// 32-bit FNV-1a: a stable hash for file-name suffixes (not for security).
fn fnv1a(bytes: &[u8]) -> u32 {
    bytes.iter().fold(0x811c_9dc5u32, |h, &b| {
        (h ^ u32::from(b)).wrapping_mul(0x0100_0193)
    })
}

/// Builds the report of a spec.
pub fn report(model: &Model) -> Report {
    let norms = crate::norms(model, None);
    let steps = crate::step(model);
    let tfs = crate::tf(model);
    let mut warnings: Vec<Warning> = norms.warnings.clone();
    warnings.extend(steps.warnings.iter().cloned());
    warnings.extend(tfs.warnings.iter().cloned());
    let reference = model.report.reference;
    let rms_of = |i: usize| -> [Option<f64>; 4] {
        let n = &norms.designs[i];
        [n.comfort, n.tyre_load, n.travel, n.comfort_iso2631]
    };
    const RMS: [Measure; 4] = [
        Measure::Comfort,
        Measure::TyreLoad,
        Measure::Travel,
        Measure::ComfortIso2631,
    ];
    let step_of = |i: usize| -> [(Option<f64>, Option<f64>); 4] {
        let s = &steps.designs[i];
        [
            (s.peak_sprung_displacement, s.time_sprung_displacement),
            (s.peak_sprung_acceleration, s.time_sprung_acceleration),
            (s.peak_unsprung_displacement, s.time_unsprung_displacement),
            (s.peak_unsprung_acceleration, s.time_unsprung_acceleration),
        ]
    };
    let pct = |x: Option<f64>, x0: Option<f64>| match (x, x0) {
        (Some(x), Some(x0)) if x0 > 0.0 => Some(check::change(x, x0)),
        _ => None,
    };
    let designs: Vec<ReviewDesign> = (0..model.designs.len())
        .map(|i| {
            let rms = rms_of(i);
            let rms0 = reference.map(rms_of);
            let step = step_of(i);
            let step0 = reference.map(step_of);
            ReviewDesign {
                design: norms.designs[i].design.clone(),
                modes: tfs.designs[i].modes.clone(),
                rms: RMS
                    .into_iter()
                    .enumerate()
                    .map(|(k, m)| {
                        (
                            m,
                            Valued {
                                value: rms[k],
                                change_percent: pct(rms[k], rms0.and_then(|r| r[k])),
                                unbounded: norms.designs[i].unbounded.contains(&m),
                            },
                        )
                    })
                    .collect(),
                step: isd_tf::PEAK_OUTPUTS
                    .into_iter()
                    .enumerate()
                    .map(|(k, o)| {
                        (
                            o,
                            PeakValued {
                                value: step[k].0,
                                time: step[k].1,
                                change_percent: pct(step[k].0, step0.and_then(|s| s[k].0)),
                            },
                        )
                    })
                    .collect(),
                hinf: norms.designs[i].hinf.clone(),
            }
        })
        .collect();

    let optimum = model.report.optimise.as_ref().and_then(|o| {
        let design = &model.designs[o.design];
        let study = isd_opt::Study::of_report(model, o);
        match study.run() {
            Ok(result) => Some(crate::optimise(&result)),
            Err(e) => {
                warnings.push(Warning::about(&design.name, format!("optimise: {e}")));
                None
            }
        }
    });

    let layouts = model
        .report
        .layouts
        .as_ref()
        .map(|l| layout_comparison(model, l));

    let paper = model.report.paper.as_ref();
    let (claims, consistency, nominal, penalty) = match (paper, reference) {
        (Some(p), Some(k)) => {
            let readings: Vec<Readings> = model
                .quarter_cars()
                .map(|(_, car)| Readings::of(&car, &model.step))
                .collect();
            let checked = check::claims(model, p, k, &readings);
            let consistency = check::consistency(model, p, &checked);
            // Only where the paper claims a crossing, at its pitches.
            let penalty = p.pitch_penalty.and_then(|claim| {
                PitchSweep::new(model, p)
                    .and_then(|s| check::pitch_penalty(&s, &model.designs[k], claim))
                    .map(PitchPenaltyDoc::of)
            });
            let claims = checked.into_iter().map(ClaimDoc::of).collect();
            (claims, consistency, nominal(p), penalty)
        }
        (Some(p), None) => {
            warnings.push(Warning::general(
                "the paper's claims need a reference design (report.reference)".into(),
            ));
            (Vec::new(), Vec::new(), nominal(p), None)
        }
        _ => (Vec::new(), Vec::new(), None, None),
    };

    let mut files: Vec<(String, String)> = Vec::new();
    let mut names = FileNames::default();
    for fixed in [
        "report.md",
        "report.json",
        "pitch-sweep.svg",
        "mass-sweep.svg",
        "bode-all.svg",
        "step-all.svg",
    ] {
        names.reserve(fixed);
    }
    let mut plots_made: Vec<PlotDoc> = Vec::new();
    let mut add = |file: String,
                   title: String,
                   svg: Result<plots::Figure, String>,
                   warnings: &mut Vec<Warning>| match svg {
        Ok(figure) => {
            let data = format!("{}.csv", file.trim_end_matches(".svg"));
            files.push((file.clone(), figure.svg));
            files.push((data.clone(), figure.csv));
            plots_made.push(PlotDoc { file, data, title });
        }
        Err(e) => warnings.push(Warning::general(format!("figure {file} not drawn: {e}"))),
    };
    let cars: Vec<(&Design, QuarterCar)> = model.quarter_cars().collect();
    if cars.len() > 1 {
        let all: Vec<(&str, &QuarterCar)> =
            cars.iter().map(|(d, car)| (d.name.as_str(), car)).collect();
        let title = format!("Frequency response of every design ({})", model.name);
        add(
            "bode-all.svg".into(),
            title.clone(),
            bode_figure(&title, &all, reference, &[], false),
            &mut warnings,
        );
        let title = format!(
            "Step response of every design ({} m road step)",
            crate::num(model.step.height)
        );
        add(
            "step-all.svg".into(),
            title.clone(),
            step_figure(&title, &all, reference, &model.step),
            &mut warnings,
        );
    }
    if let Some(k) = reference {
        for (i, (d, car)) in cars.iter().enumerate() {
            if i == k {
                continue;
            }
            let reference = (model.designs[k].name.as_str(), &cars[k].1);
            let pair = [reference, (d.name.as_str(), car)];
            let markers = [
                mode_markers(reference.0, designs[k].modes.as_ref(), plots::REFERENCE),
                mode_markers(&d.name, designs[i].modes.as_ref(), plots::MARKER),
            ]
            .concat();
            let title = format!("Frequency response: {} against {}", d.name, reference.0);
            add(
                names.figure("bode", &d.name),
                title.clone(),
                bode_figure(&title, &pair, Some(0), &markers, true),
                &mut warnings,
            );
            let title = format!(
                "Response spectra on the road (κ = {} m³/cycle, V = {} m/s): {} against {}",
                crate::num(model.road.roughness),
                crate::num(model.road.speed),
                d.name,
                reference.0
            );
            add(
                names.figure("psd", &d.name),
                title.clone(),
                psd_figure(&title, &model.road, &pair, Some(0)),
                &mut warnings,
            );
            let title = format!(
                "Step response ({} m road step): {} against {}",
                crate::num(model.step.height),
                d.name,
                reference.0
            );
            add(
                names.figure("step", &d.name),
                title.clone(),
                step_figure(&title, &pair, Some(0), &model.step),
                &mut warnings,
            );
        }
        if let Some(p) = paper {
            if let Some(svg) = pitch_figure(model, p, &model.designs[k], &claims, penalty.as_ref())
            {
                add(
                    "pitch-sweep.svg".into(),
                    format!(
                        "Changes against {} along the pitch sweep (b·p² fixed)",
                        model.designs[k].name
                    ),
                    svg,
                    &mut warnings,
                );
            }
            if let Some(svg) = mass_figure(model, p, &model.designs[k], &claims) {
                add(
                    "mass-sweep.svg".into(),
                    format!(
                        "Changes against {} along the flywheel-mass sweep",
                        model.designs[k].name
                    ),
                    svg,
                    &mut warnings,
                );
            }
        }
    }

    if let Some(doc) = &layouts {
        add(
            "layouts.svg".into(),
            format!(
                "Layouts against the best spring–damper over static stiffness ({})",
                doc.objective
            ),
            layouts_figure(doc),
            &mut warnings,
        );
    }

    let mut summary = summary(
        &designs,
        reference.map(|k| model.designs[k].name.as_str()),
        &claims,
        nominal.as_ref(),
        penalty.as_ref(),
        optimum.as_ref(),
    );
    let clashes: Vec<&Consistency> = consistency.iter().filter(|c| !c.consistent).collect();
    if !clashes.is_empty() {
        summary.verdicts.insert(
            summary.verdicts.len().min(3),
            format!(
                "The paper contradicts itself: {}.",
                clashes
                    .iter()
                    .map(|c| format!(
                        "for one and the same design (b = {:.1} kg) it states {} for the {} ({}), where the model has one value ({})",
                        c.inertance,
                        c.paper_percents.iter().map(|p| signed(Some(*p))).collect::<Vec<_>>().join(", "),
                        c.quantity.label(),
                        c.claims.join(", "),
                        signed(c.model_percent)
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        );
    }
    let warnings = Warning::grouped(warnings);
    let doc = ReviewDoc {
        spec: model.name.clone(),
        reviewed: ReviewedDoc::of(model),
        reference: reference.map(|k| model.designs[k].name.clone()),
        road: RoadValues {
            roughness: model.road.roughness,
            speed: model.road.speed,
        },
        step: StepValues {
            height: model.step.height,
            duration: model.step.duration,
            rise_time: model.step.rise_time,
        },
        summary,
        designs,
        optimum,
        layouts,
        paper: paper.map(|p| p.title.clone()),
        reproduced_within: paper.map(|_| CriterionDoc {
            points: check::POINTS,
            relative: check::RELATIVE,
        }),
        claims,
        paper_consistency: consistency,
        nominal,
        pitch_penalty: penalty,
        plots: plots_made,
        warnings,
    };
    files.insert(
        0,
        (
            "report.json".into(),
            serde_json::to_string_pretty(&doc).expect("serialises") + "\n",
        ),
    );
    files.insert(0, ("report.md".into(), doc.to_markdown()));
    Report { doc, files }
}

/// The paper's nominal inertance checked, when it states one.
fn nominal(paper: &Paper) -> Option<NominalDoc> {
    paper.nominal.map(|n| NominalDoc::of(NominalCheck::of(n)))
}

fn summary(
    designs: &[ReviewDesign],
    reference: Option<&str>,
    claims: &[ClaimDoc],
    nominal: Option<&NominalDoc>,
    penalty: Option<&PitchPenaltyDoc>,
    optimum: Option<&OptimiseDoc>,
) -> SummaryDoc {
    let best: BTreeMap<Measure, Option<String>> = Measure::EVERY
        .into_iter()
        .map(|m| {
            let b = designs
                .iter()
                .filter_map(|d| d.rms[&m].value.map(|v| (v, &d.design.name)))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, n)| n.clone());
            (m, b)
        })
        .collect();
    let mut verdicts = Vec::new();
    if let Some(name) = &best[&Measure::ComfortIso2631] {
        let d = designs
            .iter()
            .find(|d| &d.design.name == name)
            .expect("named");
        let v = &d.rms[&Measure::ComfortIso2631];
        verdicts.push(format!(
            "Best ride comfort (ISO 2631-1 Wk-weighted r.m.s. body acceleration on the spec's road): {name}, {} m/s²{}.",
            num(v.value, 4),
            match (v.change_percent, reference) {
                (Some(c), Some(r)) if r != name => format!(" ({} against {r})", signed(Some(c))),
                (_, Some(r)) if r == name => " (the reference itself: no other design does better)".to_string(),
                _ => String::new(),
            }
        ));
    }
    if let Some(o) = optimum {
        verdicts.push(format!(
            "Certified optimum of {}: {} {} at {}, lower bound {} (gap {}), {} the design without its inerter.",
            o.objective,
            num(Some(o.value), 4),
            o.unit,
            match o.design.pitch.zip(o.design.flywheel_mass) {
                Some((p, m)) => format!(
                    "pitch {} mm and flywheel mass {} kg (inertance {} kg)",
                    num(Some(p * 1e3), 2),
                    num(Some(m), 3),
                    num(o.design.inertance, 2)
                ),
                None => format!("inertance {} kg", num(o.design.inertance, 2)),
            },
            num(o.lower_bound, 4),
            o.gap.map_or("-".into(), |g| format!("{g:.1e}")),
            o.improvement_percent.map_or("no comparison".into(), |p| if p >= 0.0 {
                format!("{p:.1} % better than")
            } else {
                format!("{:.1} % worse than", -p)
            })
        ));
    }
    if !claims.is_empty() {
        let written = claims.iter().filter(|c| c.check.reproduced).count();
        let other: Vec<&str> = claims
            .iter()
            .filter(|c| !c.check.reproduced && !c.check.reproduced_by.is_empty())
            .map(|c| c.check.id.as_str())
            .collect();
        let none = claims
            .iter()
            .filter(|c| c.check.reproduced_by.is_empty())
            .count();
        verdicts.push(format!(
            "The paper's claims: {written} of {} reproduced by the model as written (same sign, within max({} point, {} %)); \
             {} more only under another reading{}; {none} under no reading.",
            claims.len(),
            check::POINTS,
            check::RELATIVE * 100.0,
            other.len(),
            if other.is_empty() { String::new() } else { format!(" ({})", other.join(", ")) },
        ));
    }
    if let Some(n) = nominal {
        verdicts.push(format!("Nominal inertance: {}.", n.note));
    }
    if let Some(p) = penalty {
        verdicts.push(p.verdict.clone());
    }
    SummaryDoc { best, verdicts }
}

/// Something with a value and its change against the reference.
trait Changed {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>);
    /// The value is infinite (shown as such, not as "not computed").
    fn unbounded(&self) -> bool {
        false
    }
}

impl Changed for Valued {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>) {
        (self.value, self.change_percent)
    }
    fn unbounded(&self) -> bool {
        self.unbounded
    }
}

impl Changed for PeakValued {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>) {
        (self.value, self.change_percent)
    }
}

/// One markdown row per design: each column `(key, scale, decimals)` as
/// "value (change)".
fn change_rows<'d, K: Copy, C: Changed + 'd>(
    designs: &'d [ReviewDesign],
    get: impl Fn(&'d ReviewDesign, K) -> &'d C,
    columns: &[(K, f64, usize)],
) -> String {
    let mut s = String::new();
    for d in designs {
        s += &format!("| {} |", md(&d.design.name));
        for &(key, scale, digits) in columns {
            let cell = get(d, key);
            let (value, change) = cell.value_and_change();
            let shown = match value {
                None if cell.unbounded() => "unbounded".to_string(),
                v => num(v.map(|x| x * scale), digits),
            };
            s += &format!(" {shown} ({}) |", signed(change));
        }
        s.push('\n');
    }
    s
}

/// The sentence with its first letter in capitals.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A number with `digits` decimals, or "unbounded".
fn num(v: Option<f64>, digits: usize) -> String {
    // `None` is unbounded or not computed: the Warnings section says which.
    v.map_or("—".into(), |v| crate::fixed(v, digits))
}

/// A percent change with its sign, or "—"; exponent form beyond ±10⁶ %.
fn signed(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| {
        // no "-0.0 %": a change that rounds to zero is shown as +0.0 %
        let v = if v.abs() < 0.05 { 0.0 } else { v };
        if v.abs() < 1e6 {
            format!("{v:+.1} %")
        } else {
            format!("{v:+.2e} %")
        }
    })
}

/// One curve per design, in the figure's colours: the reference (when
/// drawn) in grey and the design under review in blue where there are two,
/// the palette where there are more.
fn series<'a>(curves: &'a [(&'a str, Curve)], reference: Option<usize>) -> Vec<Series<'a>> {
    let two = curves.len() == 2 && reference == Some(0);
    curves
        .iter()
        .enumerate()
        .map(|(k, (label, points))| Series {
            label,
            color: match (Some(k) == reference, two) {
                (true, _) => plots::REFERENCE,
                (false, true) => plots::DESIGN,
                (false, false) => plots::palette(k - usize::from(reference.is_some_and(|r| r < k))),
            },
            points,
        })
        .collect()
}

/// The report's frequencies: 0.1 to 100 Hz, 241 points log-spaced.
fn frequencies() -> Vec<f64> {
    (0..241)
        .map(|i| 0.1 * 1000f64.powf(i as f64 / 240.0))
        .collect()
}

/// The outputs of the Bode figures.
const BODE_OUTPUTS: [Output; 3] = [
    Output::BodyAcceleration,
    Output::SuspensionTravel,
    Output::TyreLoad,
];

/// The outputs of the step figures.
const STEP_OUTPUTS: [Output; 4] = isd_tf::PEAK_OUTPUTS;

/// A design's body and wheel-hop modes as vertical markers in `color`,
/// labelled with the design's name `who`.
fn mode_markers(
    who: &str,
    modes: Option<&ModesDoc>,
    color: plotters::style::RGBColor,
) -> Vec<Marker> {
    modes
        .map(|m| {
            [("body", &m.body), ("wheel hop", &m.wheel_hop)]
                .map(|(name, mode)| Marker {
                    x: mode.frequency_hz,
                    label: format!("{who}: {name} {:.2} Hz", mode.frequency_hz),
                    color,
                })
                .to_vec()
        })
        .unwrap_or_default()
}

/// Bode figure of `cars` (name, quarter car): per output of
/// [`BODE_OUTPUTS`] its magnitude and, with `phase`, its continuous phase.
fn bode_figure(
    title: &str,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
    markers: &[Marker],
    phase: bool,
) -> Result<plots::Figure, String> {
    let f = frequencies();
    // curves[output][0 magnitude, 1 phase][design]
    let curves: Vec<[Vec<(&str, Curve)>; 2]> = BODE_OUTPUTS
        .iter()
        .map(|&o| {
            let (mut m, mut p) = (Vec::new(), Vec::new());
            for (name, car) in cars {
                let points = car.tf(o).bode(&f);
                m.push((
                    *name,
                    f.iter()
                        .zip(&points)
                        .map(|(&x, b)| (x, b.magnitude_db))
                        .collect(),
                ));
                p.push((
                    *name,
                    f.iter()
                        .zip(&points)
                        .map(|(&x, b)| (x, b.phase_deg))
                        .collect(),
                ));
            }
            [m, p]
        })
        .collect();
    let units: Vec<String> = BODE_OUTPUTS
        .iter()
        .map(|o| format!("dB ({} per m)", o.unit()))
        .collect();
    let titles: Vec<[String; 2]> = BODE_OUTPUTS
        .iter()
        .map(|o| {
            [
                format!("{}: magnitude", o.label()),
                format!("{}: phase", o.label()),
            ]
        })
        .collect();
    let kinds = if phase { 2 } else { 1 };
    let mut panels = Vec::new();
    for k in 0..BODE_OUTPUTS.len() {
        for j in 0..kinds {
            panels.push(Panel {
                title: &titles[k][j],
                x_label: "frequency (Hz)",
                y_label: if j == 0 { &units[k] } else { "degrees" },
                log_x: true,
                series: series(&curves[k][j], reference),
                markers: markers.to_vec(),
                points: None,
            });
        }
    }
    plots::figure(title, BODE_OUTPUTS.len(), kinds, &panels)
}

/// The response spectra on the spec's road, in dB re one unit²/Hz: body
/// acceleration, its ISO 2631-1 weighting, suspension travel and tyre load.
fn psd_figure(
    title: &str,
    road: &isd_tf::Road,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
) -> Result<plots::Figure, String> {
    let f = frequencies();
    let spectrum = |car: &QuarterCar, m: Option<Measure>, o: Output| -> Curve {
        let tf = match m {
            Some(m) => car.measure_tf(m),
            None => car.velocity_tf(o),
        };
        f.iter()
            .map(|&x| {
                let s = road.velocity_density() * tf.eval_jw(std::f64::consts::TAU * x).norm_sqr();
                (x, 10.0 * s.log10())
            })
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let spectra = [
        (
            Output::BodyAcceleration.label(),
            None,
            Output::BodyAcceleration,
        ),
        (
            "ISO 2631-1 Wk-weighted body acceleration",
            Some(Measure::ComfortIso2631),
            Output::BodyAcceleration,
        ),
        (
            Output::SuspensionTravel.label(),
            None,
            Output::SuspensionTravel,
        ),
        (Output::TyreLoad.label(), None, Output::TyreLoad),
    ];
    let units: Vec<String> = spectra
        .iter()
        .map(|(_, _, o)| format!("dB re 1 {}", o.density_unit()))
        .collect();
    let curves: Vec<Vec<(&str, Curve)>> = spectra
        .iter()
        .map(|&(_, m, o)| {
            cars.iter()
                .map(|(n, car)| (*n, spectrum(car, m, o)))
                .collect()
        })
        .collect();
    let panels: Vec<Panel> = spectra
        .iter()
        .zip(&curves)
        .zip(&units)
        .map(|(((t, _, _), c), y)| Panel {
            title: t,
            x_label: "frequency (Hz)",
            y_label: y,
            log_x: true,
            series: series(c, reference),
            markers: Vec::new(),
            points: None,
        })
        .collect();
    plots::figure(title, 2, 2, &panels)
}

/// The step response of `cars` (name, quarter car), each of
/// [`STEP_OUTPUTS`] at 401 times over the window.
fn step_figure(
    title: &str,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
    step: &StepInput,
) -> Result<plots::Figure, String> {
    let n = 400;
    // curves[output][design]
    let mut curves: Vec<Vec<(&str, Curve)>> = vec![Vec::new(); STEP_OUTPUTS.len()];
    for (name, car) in cars {
        let r = car
            .step_response(&STEP_OUTPUTS, step)
            .map_err(|e| e.to_string())?;
        let mut y = [0.0; STEP_OUTPUTS.len()];
        for c in curves.iter_mut() {
            c.push((*name, Vec::with_capacity(n + 1)));
        }
        for i in 0..=n {
            let t = step.duration * i as f64 / n as f64;
            r.eval_into(t, &mut y);
            for (c, &v) in curves.iter_mut().zip(&y) {
                if let Some(last) = c.last_mut() {
                    last.1.push((t, v));
                }
            }
        }
    }
    let panels: Vec<Panel> = STEP_OUTPUTS
        .iter()
        .zip(&curves)
        .map(|(o, c)| Panel {
            title: o.label(),
            x_label: "time (s)",
            y_label: o.unit(),
            log_x: false,
            series: series(c, reference),
            markers: Vec::new(),
            points: None,
        })
        .collect();
    plots::figure(title, 2, 2, &panels)
}

/// The paper's points of one quantity along a sweep: `(x, paper %)`.
fn paper_points(
    claims: &[ClaimDoc],
    quantity: Output,
    x_of: &dyn Fn(&str) -> Option<f64>,
) -> Vec<(f64, f64)> {
    claims
        .iter()
        .filter(|c| c.check.quantity == quantity)
        .filter_map(|c| x_of(&c.check.design).map(|x| (x, c.check.paper_percent)))
        .collect()
}

/// The two panels of a sweep figure (body displacement; body acceleration
/// by three measures), with the paper's points of the designs `x_of` places.
fn sweep_panels<'a>(
    x_label: &'a str,
    y_label: &'a str,
    curves: &'a SweepCurves,
    claims: &[ClaimDoc],
    x_of: &dyn Fn(&str) -> Option<f64>,
    markers: Vec<Marker>,
) -> Vec<Panel<'a>> {
    vec![
        Panel {
            title: "sprung displacement (step peak)",
            x_label,
            y_label,
            log_x: false,
            series: vec![Series {
                label: "model: peak",
                color: plots::DESIGN,
                points: &curves.displacement_peak,
            }],
            markers: Vec::new(),
            points: Some((
                "paper",
                paper_points(claims, Output::SprungDisplacement, x_of),
            )),
        },
        Panel {
            title: "sprung (body) acceleration",
            x_label,
            y_label,
            log_x: false,
            series: vec![
                Series {
                    label: "model: step peak",
                    color: plots::DESIGN,
                    points: &curves.acceleration_peak,
                },
                Series {
                    label: "model: step energy after 0+",
                    color: plots::OTHERS[0],
                    points: &curves.acceleration_energy,
                },
                Series {
                    label: "model: ISO 2631 Wk r.m.s.",
                    color: plots::OTHERS[1],
                    points: &curves.comfort_iso2631,
                },
            ],
            markers,
            points: Some((
                "paper",
                paper_points(claims, Output::BodyAcceleration, x_of),
            )),
        },
    ]
}

/// The layout comparison's section: improvement over the best
/// spring–damper per layout and static stiffness, every value certified.
fn layouts_markdown(l: &crate::LayoutsDoc) -> String {
    let b = &l.bounds;
    let mut s = format!(
        "\n## Layouts at equal static stiffness\n\nEach layout's {} ({}) minimised, certified, with its static spring \
         held at the static stiffness and its other elements free (springs {}–{} N/m, dampers {}–{} N·s/m, inerters \
         {}–{} kg), against the best spring–damper with the same static stiffness (its damper within the same \
         bounds): improvement in percent (negative: worse). Every element value is in report.json.\n\n",
        l.objective,
        l.unit,
        b.spring[0],
        b.spring[1],
        b.damper[0],
        b.damper[1],
        b.inerter[0],
        b.inerter[1]
    );
    s += "| layout |";
    for level in &l.levels {
        s += &format!(" {} kN/m |", num(Some(level.static_stiffness / 1e3), 1));
    }
    s += "\n|---|";
    s += &"---:|".repeat(l.levels.len());
    s += "\n| best spring–damper |";
    for level in &l.levels {
        s += &format!(" {} |", num(level.passive_value, 4));
    }
    s += "\n";
    let names: Vec<&str> = l
        .levels
        .first()
        .map(|x| x.layouts.iter().map(|d| d.design.as_str()).collect())
        .unwrap_or_default();
    for (k, name) in names.iter().enumerate() {
        s += &format!("| {name} |");
        for level in &l.levels {
            let d = &level.layouts[k];
            let mark = if d.at_bounds.is_empty() { "" } else { "\\*" };
            s += &format!(" {}{mark} |", signed(d.improvement_percent));
        }
        s += "\n";
    }
    s += "\n\\* some element at a bound of its interval (listed in report.json as `at_bounds`): widening it may do better.\n";
    for w in &l.warnings {
        s += &format!("\n{}\n", md(w));
    }
    s
}

/// The spec's layouts at each static stiffness of its `report.layouts`.
fn layout_comparison(model: &Model, l: &isd_spec::ReportLayouts) -> crate::LayoutsDoc {
    let bounds = isd_opt::KindBounds {
        spring: l.springs.into(),
        damper: l.dampers.into(),
        inerter: l.inerters.into(),
    };
    let (layouts, left_out) = isd_opt::Layout::of_model(model, &bounds);
    let comparison = isd_opt::Comparison {
        vehicle: model.vehicle,
        road: model.road,
        measure: l.objective,
        constraints: Vec::new(),
        damper: bounds.damper,
        levels: l.levels.clone(),
        options: isd_opt::Options::default(),
    };
    let levels = comparison.run(&layouts);
    crate::layouts(
        &model.name,
        l.objective,
        &bounds,
        &layouts,
        &levels,
        left_out,
    )
}

/// Each layout's improvement over the best spring–damper against static
/// stiffness (kN/m).
fn layouts_figure(doc: &crate::LayoutsDoc) -> Result<plots::Figure, String> {
    let names: Vec<&str> = doc
        .levels
        .first()
        .map(|l| l.layouts.iter().map(|d| d.design.as_str()).collect())
        .unwrap_or_default();
    let curves: Vec<Curve> = (0..names.len())
        .map(|k| {
            doc.levels
                .iter()
                .filter_map(|l| {
                    l.layouts[k]
                        .improvement_percent
                        .map(|p| (l.static_stiffness / 1e3, p))
                })
                .collect()
        })
        .collect();
    let series = names
        .iter()
        .zip(&curves)
        .enumerate()
        .map(|(k, (name, points))| plots::Series {
            label: name,
            color: plots::palette(k),
            points,
        })
        .collect();
    let panel = plots::Panel {
        title: "improvement over the best spring–damper",
        x_label: "static stiffness (kN/m)",
        y_label: "improvement (%)",
        log_x: false,
        series,
        markers: Vec::new(),
        points: None,
    };
    plots::figure(
        &format!(
            "{}: {} of each layout at equal static stiffness",
            doc.spec, doc.objective
        ),
        1,
        1,
        &[panel],
    )
}

fn pitch_figure(
    model: &Model,
    paper: &Paper,
    reference: &Design,
    claims: &[ClaimDoc],
    penalty: Option<&PitchPenaltyDoc>,
) -> Option<Result<plots::Figure, String>> {
    let sweep = PitchSweep::new(model, paper)?;
    let curves = check::pitch_curves(&sweep, paper, reference).scale_x(1e3);
    let pitch_of = |name: &str| -> Option<f64> {
        let d = model.design(name)?;
        paper
            .pitch_sweep
            .iter()
            .any(|&i| model.designs[i].name == name)
            .then(|| d.geometry.map(|g| g.pitch * 1e3))?
    };
    let markers: Vec<Marker> = penalty
        .map(|p| {
            [
                ("energy", &p.check.step_energy),
                ("peak", &p.check.step_peak),
                ("Wk", &p.check.comfort_iso2631),
            ]
            .into_iter()
            .filter_map(|(n, c)| {
                c.crossing.crossing_pitch.map(|x| Marker {
                    x: x * 1e3,
                    label: format!("{n} = {}, {:.1} mm", reference.name, x * 1e3),
                    color: plots::MARKER,
                })
            })
            .collect()
        })
        .unwrap_or_default();
    let y_label = format!("change against {} (%)", reference.name);
    let panels = sweep_panels(
        "screw pitch (mm)",
        &y_label,
        &curves,
        claims,
        &pitch_of,
        markers,
    );
    Some(plots::figure(
        &format!(
            "Pitch sweep at b·p² = {:.4} kg·m² against {}",
            sweep.k, reference.name
        ),
        1,
        2,
        &panels,
    ))
}

fn mass_figure(
    model: &Model,
    paper: &Paper,
    reference: &Design,
    claims: &[ClaimDoc],
) -> Option<Result<plots::Figure, String>> {
    let sweep = MassSweep::new(model, paper, reference)?;
    let mass_of = |name: &str| -> Option<f64> {
        paper
            .mass_sweep
            .iter()
            .find(|&&i| model.designs[i].name == name)
            .and_then(|&i| model.designs[i].geometry?.flywheel.map(|f| f.mass))
    };
    let y_label = format!("change against {} (%)", reference.name);
    let panels = sweep_panels(
        "flywheel mass (kg)",
        &y_label,
        &sweep.curves,
        claims,
        &mass_of,
        Vec::new(),
    );
    Some(plots::figure(
        &format!(
            "Flywheel-mass sweep at pitch {} mm, radius {:.4} m, against {}",
            sweep.pitch * 1e3,
            sweep.radius,
            reference.name
        ),
        1,
        2,
        &panels,
    ))
}

impl ReviewDoc {
    /// report.md.
    pub fn to_markdown(&self) -> String {
        let mut s = format!("# Design review: {}\n\n", md(&self.spec));
        s += &match &self.reference {
            Some(r) => format!("Changes are against **{}**.\n\n", md(r)),
            None => "No design serves as the reference (none is without an inerter, and report.reference names none): \
                     values are given without changes.\n\n"
                .to_string(),
        };
        s += &self.reviewed.to_markdown();
        s += "## Summary\n\n";
        for v in &self.summary.verdicts {
            s += &format!("- {}\n", md(v));
        }
        s += "\n| measure | best design |\n|---|---|\n";
        for (m, d) in &self.summary.best {
            // Best only among the designs where the measure is finite: say so.
            let bounded = self
                .designs
                .iter()
                .filter(|x| x.rms[m].value.is_some())
                .count();
            let unbounded = self.designs.iter().filter(|x| x.rms[m].unbounded).count();
            let note = match (bounded, unbounded) {
                (_, 0) => String::new(),
                (1, u) => format!(" (the only design where it is bounded; {u} unbounded)"),
                (b, u) => format!(" (best of the {b} where it is bounded; {u} unbounded)"),
            };
            s += &format!(
                "| {m} | {}{note} |\n",
                md(d.as_deref().unwrap_or("none bounded"))
            );
        }

        s += "\n## Designs\n\n| design | inertance kg | pitch mm | flywheel kg | body mode Hz | ζ | wheel hop Hz | ζ |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
        for d in &self.designs {
            let (b, w) = match &d.modes {
                Some(m) => (
                    (
                        crate::fixed(m.body.frequency_hz, 3),
                        crate::fixed(m.body.damping_ratio, 3),
                    ),
                    (
                        crate::fixed(m.wheel_hop.frequency_hz, 3),
                        crate::fixed(m.wheel_hop.damping_ratio, 3),
                    ),
                ),
                None => (("—".into(), "—".into()), ("—".into(), "—".into())),
            };
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                md(&d.design.name),
                crate::fixed(d.design.inertance, 2),
                d.design
                    .pitch
                    .map_or("—".into(), |p| format!("{:.1}", p * 1e3)),
                d.design
                    .flywheel_mass
                    .map_or("—".into(), |m| format!("{m:.2}")),
                b.0,
                b.1,
                w.0,
                w.1
            );
        }

        s += "\n## r.m.s. on the random road\n\nValue, and change against the reference.\n\n| design | comfort m/s² | tyre load N | travel mm | ISO 2631 Wk m/s² |\n|---|---:|---:|---:|---:|\n";
        s += &change_rows(
            &self.designs,
            |d, m| &d.rms[&m],
            &[
                (Measure::Comfort, 1.0, 4),
                (Measure::TyreLoad, 1.0, 2),
                (Measure::Travel, 1e3, 3),
                (Measure::ComfortIso2631, 1.0, 4),
            ],
        );
        // A measure equal across the designs, said and, where known, explained.
        for m in Measure::EVERY {
            let values: Vec<f64> = self
                .designs
                .iter()
                .filter_map(|d| d.rms[&m].value)
                .collect();
            let equal = values.len() == self.designs.len()
                && values.len() > 1
                && values
                    .iter()
                    .all(|v| (v - values[0]).abs() <= 1e-9 * values[0].abs());
            if !equal {
                continue;
            }
            let dampers: Vec<Option<f64>> = self.designs.iter().map(|d| d.design.damper).collect();
            let why = if m == Measure::Travel
                && self.reviewed.tyre_damping == 0.0
                && dampers.iter().all(|c| c.is_some() && *c == dampers[0])
            {
                ": with no tyre damping, r.m.s. travel under white road velocity depends on neither the spring nor \
                 the inerter of the parallel layout (its square is inversely proportional to the damping), and every \
                 design here has the same damper"
            } else {
                ""
            };
            s += &format!(
                "\n{} is the same for every design{why}.\n",
                capitalised(m.name())
            );
        }
        // Only where it applies: some design's plain comfort is infinite.
        if self
            .designs
            .iter()
            .any(|d| d.rms[&Measure::Comfort].unbounded)
        {
            s += "\nComfort (unweighted) is unbounded wherever the tyre damper, fed by the road velocity, and an inerter pass white road velocity straight to the body acceleration; the ISO 2631-1 weighted measure stays finite.\n";
        }

        s += "\n## Step-response peaks\n\nsup |y| over the window (the model as written), and change against the reference.\n\n| design | sprung displacement mm | sprung acceleration m/s² | unsprung displacement mm | unsprung acceleration m/s² |\n|---|---:|---:|---:|---:|\n";
        s += &change_rows(
            &self.designs,
            |d, o| &d.step[&o],
            &[
                (Output::SprungDisplacement, 1e3, 2),
                (Output::BodyAcceleration, 1.0, 2),
                (Output::UnsprungDisplacement, 1e3, 2),
                (Output::UnsprungAcceleration, 1.0, 2),
            ],
        );

        s += "\n## H∞ peaks\n\nLargest gain per metre of road and its frequency.\n\n| design | body acceleration (m/s²)/m | suspension travel m/m | tyre load N/m |\n|---|---:|---:|---:|\n";
        for d in &self.designs {
            let cell = |o: &str| {
                let h = &d.hinf[o];
                match (h.gain, h.frequency_hz) {
                    (Some(g), Some(f)) => format!("{g:.4e} at {f:.3} Hz"),
                    (Some(g), None) => format!("{g:.4e} as f → ∞"),
                    _ => "unbounded".into(),
                }
            };
            s += &format!(
                "| {} | {} | {} | {} |\n",
                md(&d.design.name),
                cell(Output::BodyAcceleration.name()),
                cell(Output::SuspensionTravel.name()),
                cell(Output::TyreLoad.name())
            );
        }

        if let Some(o) = &self.optimum {
            let screw = o.design.pitch.zip(o.design.flywheel_mass);
            let (free, head, cells) = match screw {
                Some((p, m)) => (
                    "the pitch and flywheel mass within the spec's bounds (on the design's flywheel)",
                    " pitch mm | flywheel kg | inertance kg |",
                    format!(
                        " {} | {} | {} |",
                        num(Some(p * 1e3), 3),
                        num(Some(m), 3),
                        num(o.design.inertance, 3)
                    ),
                ),
                None => (
                    "the inertance within the spec's bounds",
                    " inertance kg |",
                    format!(" {} |", num(o.design.inertance, 3)),
                ),
            };
            let columns = head.matches('|').count();
            s += &format!(
                "\n## Certified optimum\n\nObjective {} ({}), {free}, spring and damper as designed.\n\n\
                 | | value | lower bound | gap |{head} certified | boxes |\n|---|---:|---:|---:|{}---|---:|\n\
                 | optimum | {} | {} | {} |{cells} {} | {} |\n| without inerter | {} | | |{} | |\n",
                o.objective,
                o.unit,
                "---:|".repeat(columns),
                num(Some(o.value), 6),
                num(o.lower_bound, 6),
                o.gap.map_or("—".into(), |g| format!("{g:.1e}")),
                o.solver.certified,
                o.solver.boxes,
                num(o.passive_value, 6),
                " |".repeat(columns - 1) + " 0 |",
            );
            for n in o.notes.iter().chain(&o.warnings) {
                s += &format!("\n{}\n", md(n));
            }
        }

        if let Some(l) = &self.layouts {
            s += &layouts_markdown(l);
        }

        if let Some(p) = &self.paper {
            s += &format!("\n## The paper's claims\n\n{p}.\n\n");
            s += &format!(
                "Each claim is a percent change of a step-response quantity against the reference. **Model** is the model as \
                 written (peak over the window, tyre damper fed by the road velocity); the other columns are the readings a \
                 careful reader would try: the road through the tyre spring only (*spring in*), the energy of the response after \
                 t = 0⁺ (accelerations), and the r.m.s. over the window. Reproduced: same sign and within max({} point, {} %).\n\n",
                self.reproduced_within
                    .as_ref()
                    .map_or(check::POINTS, |c| c.points),
                self.reproduced_within
                    .as_ref()
                    .map_or(check::RELATIVE, |c| c.relative)
                    * 100.0
            );
            s += "| claim | paper | model | reproduced | peak, spring in | energy | energy, spring in | window r.m.s. | window r.m.s., spring in |\n|---|---:|---:|---|---:|---:|---:|---:|---:|\n";
            for ClaimDoc { check: c, .. } in &self.claims {
                let r = |k: &str| signed(c.readings.get(k).copied().flatten());
                s += &format!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                    c.id,
                    signed(Some(c.paper_percent)),
                    signed(c.model_percent),
                    if c.reproduced {
                        "yes"
                    } else if c.reproduced_by.is_empty() {
                        "no"
                    } else {
                        "other reading"
                    },
                    r("peak_tyre_spring_input"),
                    r("energy"),
                    r("energy_tyre_spring_input"),
                    r("window_rms"),
                    r("window_rms_tyre_spring_input")
                );
            }
            s += "\n";
            for c in &self.claims {
                s += &format!("- `{}`: {}.\n", c.check.id, c.note);
            }
            if !self.paper_consistency.is_empty() {
                s += "\nClaims about designs with the same dynamics (same vehicle, spring, damper and inertance) must agree:\n\n\
                      | quantity | inertance kg | claims | paper | model | paper consistent |\n|---|---:|---|---|---:|---|\n";
                for c in &self.paper_consistency {
                    s += &format!(
                        "| {} | {:.1} | {} | {} | {} | {} |\n",
                        c.quantity,
                        c.inertance,
                        c.claims.join(", "),
                        c.paper_percents
                            .iter()
                            .map(|p| signed(Some(*p)))
                            .collect::<Vec<_>>()
                            .join(", "),
                        signed(c.model_percent),
                        if c.consistent { "yes" } else { "no" }
                    );
                }
            }
        }
        if let Some(NominalDoc { check: n, note }) = &self.nominal {
            s += &format!(
                "\n## Nominal inertance\n\n| reading of the stated flywheel | inertance kg |\n|---|---:|\n| stated by the paper | {:.1} |\n\
                 | solid disc, size as radius | {:.1} |\n| thin ring, size as radius | {:.1} |\n| solid disc, size as diameter | {:.1} |\n\n{}.\n",
                n.stated_inertance,
                n.inertance_size_as_radius,
                n.inertance_ring_size_as_radius,
                n.inertance_size_as_diameter,
                capitalised(note)
            );
        }
        if let Some(PitchPenaltyDoc { check: p, verdict }) = &self.pitch_penalty {
            let lo = crate::num(p.claimed_above_at_pitch * 1e3);
            s += &format!(
                "\n## The {lo} mm acceleration penalty\n\nAlong the pitch sweep b = {:.4} kg·m² / p², where does the body acceleration return to the passive value?\n\n\
                 | measure | crossing inertance kg | crossing pitch mm | change at {lo} mm |\n|---|---:|---:|---:|\n",
                p.inertance_times_pitch_squared
            );
            for (name, c) in [
                ("step energy after 0⁺", &p.step_energy),
                ("step peak", &p.step_peak),
                ("ISO 2631 Wk r.m.s.", &p.comfort_iso2631),
            ] {
                let c = &c.crossing;
                s += &format!(
                    "| {name} | {} | {} | {} |\n",
                    c.crossing_inertance
                        .map_or("never".into(), |b| format!("{b:.3}")),
                    c.crossing_pitch
                        .map_or("never".into(), |x| format!("{:.3}", x * 1e3)),
                    signed(c.value_at_10mm_percent)
                );
            }
            s += "\n";
            for (name, c) in [
                ("Step energy", &p.step_energy),
                ("Step peak", &p.step_peak),
                ("ISO 2631", &p.comfort_iso2631),
            ] {
                s += &format!("- {name}: {}; {}.\n", c.note, c.crossing.method);
            }
            s += &format!("\n**Verdict.** {verdict}\n");
        }
        if !self.plots.is_empty() {
            s += "\n## Figures\n\n";
            for p in &self.plots {
                let title = md(&p.title);
                s += &format!(
                    "### {title}\n\n![{title}]({})\n\nThe data: [{}]({}).\n\n",
                    p.file, p.data, p.data
                );
            }
        }
        if !self.warnings.is_empty() {
            s += "\n## Warnings\n\n";
            for w in &self.warnings {
                s += &format!("- {}\n", md(&w.to_string()));
            }
        }
        s
    }
}
