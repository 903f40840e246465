//! `isd report`: the design-review report. One [`ReviewDoc`] holds every
//! number; report.md, report.json and the SVG figures are all drawn from
//! it, so nothing in the markdown is typed by hand. Three parts: this
//! module gathers the document from the analyses (isd-tf's closed forms,
//! isd-opt's optimiser, layouts and paper checks), [`markdown`] words it,
//! [`figures`] draws it.

mod figures;
mod markdown;

use crate::norms::HinfDoc;
use crate::paper::{ClaimDoc, NominalDoc, PitchPenaltyDoc};
use crate::plots::{self, Marker, Panel, Series};
use crate::{DesignInfo, ModesDoc, OptimiseDoc, Warning};
use figures::*;
use isd_opt::paper::{
    self as check, Consistency, Curve, MassSweep, NominalCheck, PitchSweep, Readings, SweepCurves,
};
use isd_spec::{Design, Model, Paper};
use isd_tf::{Measure, Output, QuarterCar, StepInput};
use markdown::*;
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

/// The report's certified optimum: `isd optimise`'s document, and what the
/// spec set free, for the words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportOptimum {
    /// The optimisation's result, as `isd optimise --json` gives it.
    #[serde(flatten)]
    pub result: OptimiseDoc,
    /// What was free: `inertance`, or `pitch` and `flywheel_mass`, or
    /// `pitch_catalogue` and `flywheel_mass`; then `spring`, `damper`, and
    /// network elements by path.
    pub free: Vec<String>,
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
    pub optimum: Option<ReportOptimum>,
    /// The spec's layouts compared at equal static stiffness, when it asks.
    pub layouts: Option<crate::LayoutsDoc>,
    /// The passive limit over static stiffness, when it asks.
    pub limit: Option<crate::PassiveLimitDoc>,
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
    /// Where the body acceleration returns to the reference's value along the pitch sweep.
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
                    isd_spec::Suspension::Rational(r) => r.to_string(),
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
                    static_stiffness: d.suspension.static_stiffness(),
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
}

/// The report: its document and the files it makes.
pub struct Report {
    /// report.json's content.
    pub doc: ReviewDoc,
    /// `(file name, content)`: report.md, report.json and the SVG figures.
    pub files: Vec<(String, String)>,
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
            Ok(result) => Some(ReportOptimum {
                result: crate::optimise(&result),
                free: o.free.clone(),
            }),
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

    let limit = model.report.limit.as_ref().map(|l| limit_study(model, l));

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
                    .map(|c| PitchPenaltyDoc::of(c, &model.designs[k].name))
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

    if let Some(doc) = &limit {
        add(
            "limit.svg".into(),
            format!(
                "The passive limit over static stiffness ({}), beneath the best spring–damper{}",
                doc.objective,
                if layouts.is_some() {
                    " and each layout's certified optimum"
                } else {
                    ""
                }
            ),
            limit_figure(doc, layouts.as_ref()),
            &mut warnings,
        );
        add(
            "limit-admittance.svg".into(),
            format!(
                "The limit's admittance Y₂(jω) beside the static spring ({}), at each static stiffness",
                doc.objective
            ),
            limit_admittance_figure(doc),
            &mut warnings,
        );
    }

    let mut summary = summary(
        &designs,
        reference.map(|k| model.designs[k].name.as_str()),
        &claims,
        nominal.as_ref(),
        penalty.as_ref(),
        optimum.as_ref().map(|o| &o.result),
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
        limit,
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

/// The passive limit at each static stiffness of the spec's `report.limit`.
fn limit_study(model: &Model, l: &isd_spec::ReportLimit) -> crate::PassiveLimitDoc {
    let study = isd_opt::limit::LimitStudy {
        levels: l.levels.clone(),
        designs: isd_opt::limit::Compared::of_model(model),
        damper: l.dampers.into(),
        basis: l.basis,
        ..isd_opt::limit::LimitStudy::new(model.vehicle, model.road, vec![(l.objective, 1.0)])
    };
    crate::limit(&model.name, &study.run())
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
