//! `isd layouts`: every layout of a spec optimised at the same static
//! stiffness, against the best spring–damper with that stiffness.

use crate::number;
use isd_opt::{KindBounds, Layout, Level, Optimum};
use isd_tf::Measure;
use serde::Serialize;
use std::collections::BTreeMap;

/// Bounds of the free elements, `[min, max]` by kind (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundsDoc {
    /// Springs other than the static one (N/m).
    pub spring: [f64; 2],
    /// Dampers (N·s/m).
    pub damper: [f64; 2],
    /// Inerters (kg).
    pub inerter: [f64; 2],
}

/// One layout at one static stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayoutDoc {
    /// The design's name.
    pub design: String,
    /// The certified optimum's value (`null` when none was found).
    pub value: Option<f64>,
    /// Its certified lower bound.
    pub lower_bound: Option<f64>,
    /// `(value − lower_bound)/value`.
    pub gap: Option<f64>,
    /// Whether the bound is certified.
    pub certified: bool,
    /// `false` when the box budget ran out before the gap reached the tolerance.
    pub converged: bool,
    /// `100·(reference − value)/reference` against the best spring–damper
    /// with the same static stiffness.
    pub improvement_percent: Option<f64>,
    /// The optimum design.
    pub network: Option<String>,
    /// Its element values by path (N/m, N·s/m, kg).
    pub elements: BTreeMap<String, f64>,
    /// Free elements at a bound of theirs, `PATH (upper)` or `PATH (lower)`:
    /// widening that bound may give a better design.
    pub at_bounds: Vec<String>,
    /// Why there is no optimum.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// Every layout at one static stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LevelDoc {
    /// The static stiffness (N/m).
    pub static_stiffness: f64,
    /// The best spring–damper's value at it.
    pub passive_value: Option<f64>,
    /// Its damper (N·s/m).
    pub passive_damper: Option<f64>,
    /// The layouts, in spec order.
    pub layouts: Vec<LayoutDoc>,
}

/// The `isd layouts --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayoutsDoc {
    /// The spec's name.
    pub spec: String,
    /// The measure minimised.
    pub objective: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Bounds of the free elements.
    pub bounds: BoundsDoc,
    /// One entry per static stiffness.
    pub levels: Vec<LevelDoc>,
    /// Layouts left out, budgets that ran out.
    pub warnings: Vec<String>,
}

fn pair(i: isd_opt::Interval) -> [f64; 2] {
    [i.min, i.max]
}

/// The free elements of `o` at a bound of theirs ([`isd_opt::Interval::end_at`]).
fn at_bounds(layout: &Layout, o: &Optimum) -> Vec<String> {
    let paths = o.design.leaf_paths();
    let values = o.design.elements();
    layout
        .free
        .iter()
        .filter_map(|&(leaf, i)| {
            let end = if i.end_at(values[leaf].1)? {
                "upper"
            } else {
                "lower"
            };
            Some(format!("{} ({end})", paths[leaf]))
        })
        .collect()
}

/// The document of a comparison of `layouts`.
pub fn layouts(
    spec: &str,
    measure: Measure,
    bounds: &KindBounds,
    layouts: &[Layout],
    levels: &[Level],
    mut warnings: Vec<String>,
) -> LayoutsDoc {
    let value = |o: &Optimum| o.value;
    let levels = levels
        .iter()
        .map(|l| {
            let passive = l.passive.as_ref().ok();
            let layouts = l
                .layouts
                .iter()
                .map(|r| {
                    let layout = &layouts[r.layout];
                    let design = layout.name.clone();
                    match &r.optimum {
                        Ok(o) => {
                            if !o.converged {
                                warnings.push(format!(
                                    "{design} at {} N/m: the box budget ran out before the gap reached the \
                                     tolerance (its lower bound holds, but is looser; raise --max-boxes)",
                                    crate::num(l.static_stiffness)
                                ));
                            }
                            LayoutDoc {
                                design,
                                value: Some(o.value),
                                lower_bound: o.lower_bound,
                                gap: o.gap,
                                certified: o.certified,
                                converged: o.converged,
                                improvement_percent: passive
                                    .map(value)
                                    .filter(|p| *p > 0.0)
                                    .map(|p| 100.0 * (p - o.value) / p),
                                network: Some(o.design.to_string()),
                                elements: o
                                    .design
                                    .leaf_paths()
                                    .into_iter()
                                    .zip(o.design.elements().into_iter().map(|e| e.1))
                                    .collect(),
                                at_bounds: at_bounds(layout, o),
                                error: None,
                            }
                        }
                        Err(e) => LayoutDoc {
                            design,
                            value: None,
                            lower_bound: None,
                            gap: None,
                            certified: false,
                            converged: false,
                            improvement_percent: None,
                            network: None,
                            elements: BTreeMap::new(),
                            at_bounds: Vec::new(),
                            error: Some(e.to_string()),
                        },
                    }
                })
                .collect();
            if let Err(e) = &l.passive {
                warnings.push(format!(
                    "no spring–damper reference at {} N/m: {e}",
                    crate::num(l.static_stiffness)
                ));
            }
            LevelDoc {
                static_stiffness: l.static_stiffness,
                passive_value: passive.map(value),
                passive_damper: passive.map(|p| p.design.elements()[isd_tf::ParallelIsd::DAMPER].1),
                layouts,
            }
        })
        .collect();
    LayoutsDoc {
        spec: spec.to_string(),
        objective: measure.name(),
        unit: measure.unit(),
        bounds: BoundsDoc {
            spring: pair(bounds.spring),
            damper: pair(bounds.damper),
            inerter: pair(bounds.inerter),
        },
        levels,
        warnings,
    }
}

impl LayoutsDoc {
    /// A table per static stiffness, then the warnings.
    pub fn to_text(&self) -> String {
        let b = &self.bounds;
        let mut s = format!(
            "{}: {} ({}) of each layout, its other elements free: springs {}–{} N/m, dampers {}–{} N·s/m, \
             inerters {}–{} kg\n",
            self.spec,
            self.objective,
            self.unit,
            crate::num(b.spring[0]),
            crate::num(b.spring[1]),
            crate::num(b.damper[0]),
            crate::num(b.damper[1]),
            crate::num(b.inerter[0]),
            crate::num(b.inerter[1])
        );
        for l in &self.levels {
            s += &format!("\nstatic stiffness {} N/m", crate::num(l.static_stiffness));
            match (l.passive_value, l.passive_damper) {
                (Some(v), Some(c)) => {
                    s += &format!(": best spring–damper {v:.6} (damper {c:.3} N·s/m)\n")
                }
                _ => s += ": no spring–damper reference\n",
            }
            s += &format!(
                "{:<26} {:>12} {:>9} {:>12}  design\n",
                "layout", self.objective, "gap", "improvement"
            );
            for d in &l.layouts {
                match (d.value, &d.network) {
                    (Some(v), Some(n)) => {
                        let gap = d.gap.map_or("-".into(), |g| format!("{g:.1e}"));
                        let better = d
                            .improvement_percent
                            .map_or("-".into(), |p| format!("{p:.3} %"));
                        s += &format!(
                            "{:<26} {v:>12.6} {gap:>9} {better:>12}  {n}\n",
                            crate::printable(&d.design)
                        );
                    }
                    _ => {
                        s += &format!(
                            "{:<26} {:>12}  {}\n",
                            crate::printable(&d.design),
                            "-",
                            d.error.as_deref().unwrap_or("")
                        )
                    }
                }
            }
            let at: Vec<String> = l
                .layouts
                .iter()
                .filter(|d| !d.at_bounds.is_empty())
                .map(|d| format!("{}: {}", d.design, d.at_bounds.join(", ")))
                .collect();
            if !at.is_empty() {
                s += &format!(
                    "at a bound (widening it may do better): {}\n",
                    at.join("; ")
                );
            }
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}\n");
        }
        s
    }

    /// One row per static stiffness and layout:
    /// `static_stiffness,design,value,lower_bound,certified,converged,passive_value,improvement_percent,network,at_bounds`
    /// (`at_bounds` separated by `;`).
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "static_stiffness,design,value,lower_bound,certified,converged,passive_value,improvement_percent,network,at_bounds\n",
        );
        for l in &self.levels {
            for d in &l.layouts {
                number::csv(&mut s, Some(l.static_stiffness));
                s.push(',');
                number::csv_text(&mut s, &d.design);
                for v in [d.value, d.lower_bound] {
                    s.push(',');
                    number::csv(&mut s, v);
                }
                s.push_str(if d.certified { ",true" } else { ",false" });
                s.push_str(if d.converged { ",true" } else { ",false" });
                for v in [l.passive_value, d.improvement_percent] {
                    s.push(',');
                    number::csv(&mut s, v);
                }
                s.push(',');
                number::csv_text(&mut s, d.network.as_deref().unwrap_or(""));
                s.push(',');
                number::csv_text(&mut s, &d.at_bounds.join(";"));
                s.push('\n');
            }
        }
        s
    }
}
