//! # isd-report
//!
//! Turns a validated spec ([`isd_spec::Model`]) into the documents the `isd`
//! commands print: serialisable structs for JSON, plus CSV and plain text for
//! people. Unbounded quantities are `None` (JSON `null`) with a warning that
//! says why — never NaN or a huge number.

#![deny(missing_docs)]

mod bode;
mod layouts;
mod limit;
mod norms;
pub mod number;
mod optimise;
mod paper;
mod plots;
mod psd;
mod review;
mod simulate;
mod step;
pub mod stream;
mod sweep;
mod tf;

pub use bode::{Bode, BodeOptions, FrequencyGrid, bode_csv_header};
pub use layouts::{BoundsDoc, LayoutDoc, LayoutsDoc, LevelDoc, layouts};
pub use limit::{
    AdmittanceDoc, CertificateDoc, ConvergenceDoc, LimitDesignDoc, LimitPointDoc, MeasuresDoc,
    PassiveDoc, PassiveLimitDoc, ReducedDoc, limit,
};
pub use norms::{HinfDoc, NormsDesign, NormsDoc, norms};
pub use optimise::{
    CatalogueDoc, ConstraintDoc, InfeasibleDoc, LimitDoc, MassesDoc, OptimalDesign, OptimiseDoc,
    ParetoDoc, ParetoPointDoc, PayloadDoc, SolverDoc, WorstCaseDoc, infeasible, optimise, pareto,
    pareto_infeasible,
};
pub use paper::{ClaimDoc, CrossingDoc, NominalDoc, PitchPenaltyDoc};
pub use psd::{Psd, psd_csv_header};
pub use review::{
    PeakValued, PlotDoc, Report, ReviewDesign, ReviewDoc, ReviewedDoc, RoadValues, StepValues,
    SummaryDoc, SuspensionDoc, Valued, report,
};
pub use simulate::{OutputSummary, Simulate};
pub use step::{StepDesign, StepDoc, StepSamples, step, step_samples_header};
pub use sweep::SweepFormat;
pub use tf::{ModeDoc, ModesDoc, TfDesign, TfDoc, TfPair, tf};

use isd_spec::{Design, Suspension};

/// A warning: what could not be computed or is unbounded, and about which
/// designs. Typed so that it is grouped and rendered once, in each format
/// (text, markdown, JSON as its text), never parsed back from a string.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// The designs it is about (none: the whole document).
    pub designs: Vec<String>,
    /// What is wrong, without the designs: `comfort is unbounded: …`.
    pub message: String,
}

impl Warning {
    /// A warning about one design.
    pub fn about(design: &str, message: String) -> Self {
        Self {
            designs: vec![design.to_string()],
            message,
        }
    }

    /// A warning about the whole document.
    pub fn general(message: String) -> Self {
        Self {
            designs: Vec::new(),
            message,
        }
    }

    /// Warnings with the same message as one, listing their designs, in
    /// order of first appearance.
    pub fn grouped(warnings: Vec<Warning>) -> Vec<Warning> {
        let mut out: Vec<Warning> = Vec::new();
        for w in warnings {
            match out.iter_mut().find(|o| o.message == w.message) {
                Some(o) => o.designs.extend(w.designs),
                None => out.push(w),
            }
        }
        out
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.designs[..] {
            [] => f.write_str(&self.message),
            [one] => write!(f, "design {one:?}: {}", self.message),
            many => {
                let names: Vec<String> = many.iter().map(|d| format!("{d:?}")).collect();
                write!(f, "designs {}: {}", names.join(", "), self.message)
            }
        }
    }
}

impl Serialize for Warning {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// A number for people, in bounded digits: as written where that is short,
/// in exponent form for very large or small magnitudes (`1e308`, not 309 digits).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A text table's name column: as wide as the longest of `names` as
/// [`printable`] shows them, and at least `least`, so that every row's
/// numbers line up.
pub(crate) fn name_width<'a>(names: impl IntoIterator<Item = &'a str>, least: usize) -> usize {
    names
        .into_iter()
        .map(|n| printable(n).chars().count())
        .fold(least, usize::max)
}

/// `s` safe to show on a terminal: every control character (new lines and
/// tabs included, and ESC, which starts a terminal's commands) and every
/// bidirectional formatting character (U+202E would reverse what follows)
/// spelled as a Rust escape, `\u{1b}`. Text that has none is borrowed.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(unprintable) {
        return s.into();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if unprintable(c) {
            out.push_str(&escaped(c));
        } else {
            out.push(c);
        }
    }
    out.into()
}

/// A control or bidirectional formatting character, which [`printable`]
/// escapes.
pub(crate) fn unprintable(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `c` as its Rust escape, `\u{202e}`.
pub(crate) fn escaped(c: char) -> String {
    format!("\\u{{{:x}}}", c as u32)
}

/// [`printable`] line by line: the new lines between them kept.
pub fn printable_lines(s: &str) -> std::borrow::Cow<'_, str> {
    match printable(s) {
        std::borrow::Cow::Borrowed(b) => b.into(),
        std::borrow::Cow::Owned(_) => s
            .split('\n')
            .map(printable)
            .collect::<Vec<_>>()
            .join("\n")
            .into(),
    }
}

/// `v` with `decimals` decimals in a table column, in exponent form beyond
/// 1e9 (bounded width) and below the last decimal shown.
pub(crate) fn fixed(v: f64, decimals: usize) -> String {
    Fixed(v, decimals).to_string()
}

/// [`fixed`] without the allocation, right-aligned to the width asked
/// (`{:>12}`): for rows written by the million.
pub(crate) struct Fixed(pub f64, pub usize);

/// [`Fixed`] for a quantity read to a fixed absolute precision (dB,
/// degrees): no exponent below the last decimal (`-0.00`, not `-2.250e-299`).
pub(crate) struct Absolute(pub f64, pub usize);

/// `v` to `decimals`, right-aligned in `f`'s width, in exponent form from
/// 1e9 and, when `small` is set, below the last decimal shown.
fn write_fixed(
    f: &mut std::fmt::Formatter<'_>,
    v: f64,
    decimals: usize,
    small: bool,
) -> std::fmt::Result {
    let width = f.width().unwrap_or(0);
    let a = v.abs();
    if v == 0.0 || (a < 1e9 && (!small || a >= 0.5 * 10f64.powi(-(decimals as i32)))) {
        write!(f, "{v:>width$.decimals$}")
    } else {
        write!(f, "{v:>width$.3e}")
    }
}

impl std::fmt::Display for Fixed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write_fixed(f, self.0, self.1, true)
    }
}

impl std::fmt::Display for Absolute {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write_fixed(f, self.0, self.1, false)
    }
}
use serde::Serialize;

/// What every per-design entry says about the design itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignInfo {
    /// Design name.
    pub name: String,
    /// Spring stiffness (N/m) of the parallel layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring: Option<f64>,
    /// Damping (N·s/m) of the parallel layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper: Option<f64>,
    /// Inertance (kg); 0 without an inerter; a network's total.
    pub inertance: f64,
    /// A network design, written out: `parallel(spring 36000, series(damper 2400, inerter 120))`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network: Option<String>,
    /// A network's static stiffness (N/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_stiffness: Option<f64>,
    /// Flywheel mass the body carries for this design (kg), when any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub added_sprung_mass: Option<f64>,
    /// Flywheel mass the wheel carries for this design (kg), when any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub added_unsprung_mass: Option<f64>,
    /// Ball-screw pitch (m), when the spec gave one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch: Option<f64>,
    /// Flywheel moment of inertia (kg·m²), when the spec gave a ball screw.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flywheel_inertia: Option<f64>,
    /// Flywheel mass (kg), when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flywheel_mass: Option<f64>,
    /// Flywheel radius (m), when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flywheel_radius: Option<f64>,
}

impl DesignInfo {
    /// From a validated design.
    pub fn of(d: &Design) -> Self {
        let g = d.geometry;
        Self {
            name: d.name.clone(),
            spring: d.suspension.parallel().map(|p| p.spring),
            damper: d.suspension.parallel().map(|p| p.damper),
            inertance: d.suspension.inertance(),
            network: match &d.suspension {
                Suspension::Network(n) => Some(n.to_string()),
                Suspension::Rational(r) => Some(r.to_string()),
                Suspension::Parallel(_) => None,
            },
            static_stiffness: match &d.suspension {
                Suspension::Parallel(_) => None,
                s => Some(s.static_stiffness()),
            },
            added_sprung_mass: Some(d.added_mass.sprung).filter(|m| *m > 0.0),
            added_unsprung_mass: Some(d.added_mass.unsprung).filter(|m| *m > 0.0),
            pitch: g.map(|g| g.pitch),
            flywheel_inertia: g.map(|g| g.flywheel_inertia),
            flywheel_mass: g.and_then(|g| g.flywheel.map(|f| f.mass)),
            flywheel_radius: g.and_then(|g| g.flywheel.map(|f| f.radius)),
        }
    }
}

impl DesignInfo {
    /// One line for people: the parallel layout's values, or the network.
    pub fn summary(&self) -> String {
        match (&self.network, self.spring, self.damper) {
            (Some(n), _, _) => format!(
                "{n}; static stiffness {} N/m",
                self.static_stiffness.unwrap_or(0.0)
            ),
            (None, Some(k), Some(c)) => format!(
                "spring {} N/m, damper {} N·s/m, inertance {} kg",
                num(k),
                num(c),
                fixed(self.inertance, 4)
            ),
            _ => format!("inertance {} kg", fixed(self.inertance, 4)),
        }
    }
}
