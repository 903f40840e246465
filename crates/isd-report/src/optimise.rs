//! `isd optimise` and `isd pareto`: certified optima and Pareto fronts.

use isd_opt::{Objective, Optimum, ParetoPoint, StudyResult};
use isd_tf::Measure;
use serde::Serialize;

/// A design found by the optimiser: the parallel layout's spring, damper
/// and inertance, or a network's elements by path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalDesign {
    /// Spring stiffness (N/m), for the parallel layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring: Option<f64>,
    /// Damping (N·s/m), for the parallel layout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper: Option<f64>,
    /// Inertance (kg): the parallel layout's, or the searched inerter's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertance: Option<f64>,
    /// A network design, e.g. `parallel(spring 50000, series(damper 2400, inerter 120))`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network: Option<String>,
    /// A network's element values by path (N/m, N·s/m or kg).
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub elements: std::collections::BTreeMap<String, f64>,
    /// Ball-screw pitch (m), when pitch was a variable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch: Option<f64>,
    /// Flywheel mass (kg), when it was a variable: the lightest that gives the inertance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flywheel_mass: Option<f64>,
}

/// How the bound was obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverDoc {
    /// `bernstein_branch_and_bound`.
    pub method: &'static str,
    /// `converged` (the gap is within the tolerance) or `budget` (the box
    /// budget ran out first: the bound holds, but is looser).
    pub status: &'static str,
    /// Boxes bounded (0: nothing was free).
    pub boxes: usize,
    /// `true` when the lower bound is verified: no design within the bounds
    /// that meets the constraints is better.
    pub certified: bool,
}

/// A constraint and its value at the optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintDoc {
    /// The measure.
    pub measure: &'static str,
    /// Its limit (SI units).
    pub limit: f64,
    /// Its value at the optimum.
    pub value: f64,
}

/// Where a design's objective is worst over the payload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstCaseDoc {
    /// Certified upper bound of the objective over the whole payload.
    pub value: f64,
    /// The sprung mass where it is largest (kg).
    pub sprung_mass: f64,
    /// The unsprung mass where it is largest (kg).
    pub unsprung_mass: f64,
}

/// The masses of a payload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassesDoc {
    /// Sprung mass interval `[min, max]` (kg), when given.
    pub sprung_mass: Option<[f64; 2]>,
    /// Unsprung mass interval `[min, max]` (kg), when given.
    pub unsprung_mass: Option<[f64; 2]>,
}

impl MassesDoc {
    /// The intervals of `payload`.
    pub fn of(payload: &isd_opt::Payload) -> Self {
        let interval = |i: Option<isd_opt::Interval>| i.map(|i| [i.min, i.max]);
        Self {
            sprung_mass: interval(payload.sprung),
            unsprung_mass: interval(payload.unsprung),
        }
    }

    /// "sprung mass 200–450 kg, unsprung mass 30–40 kg".
    pub fn describe(&self) -> String {
        let range = |name: &str, i: Option<[f64; 2]>| i.map(|[a, b]| format!("{name} {a}–{b} kg"));
        [
            range("sprung mass", self.sprung_mass),
            range("unsprung mass", self.unsprung_mass),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(", ")
    }
}

/// The masses a robust optimum holds over.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadDoc {
    /// The masses (`sprung_mass`, `unsprung_mass`).
    #[serde(flatten)]
    pub masses: MassesDoc,
    /// The optimum's worst case.
    pub worst_case: WorstCaseDoc,
    /// The spec's design as given: its own worst case (`null` when it
    /// cannot be computed, with a warning).
    pub nominal_worst_case: Option<WorstCaseDoc>,
}

/// One catalogue pitch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CatalogueDoc {
    /// Pitch (m).
    pub pitch: f64,
    /// Best flywheel mass for it (kg); `null` when none.
    pub flywheel_mass: Option<f64>,
    /// The inertance (kg).
    pub inertance: Option<f64>,
    /// Objective value.
    pub value: Option<f64>,
    /// Verified lower bound.
    pub lower_bound: Option<f64>,
    /// Relative gap.
    pub gap: Option<f64>,
    /// Why there is no value, when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The `isd optimise --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimiseDoc {
    /// The objective's name.
    pub objective: String,
    /// Unit of `value` (`1` for a weighted, normalised objective).
    pub unit: &'static str,
    /// `true`: a design within the bounds meets the constraints (see
    /// [`InfeasibleDoc`] for the document when none does).
    pub feasible: bool,
    /// The objective at `design`.
    pub value: f64,
    /// Verified lower bound of the objective within the bounds (≤ value).
    pub lower_bound: Option<f64>,
    /// `(value − lower_bound) / value`.
    pub gap: Option<f64>,
    /// The best passive design's value within the same spring and damper bounds.
    pub passive_value: Option<f64>,
    /// `100·(passive_value − value)/passive_value`.
    pub improvement_percent: Option<f64>,
    /// The optimum.
    pub design: OptimalDesign,
    /// The best passive design.
    pub passive_design: Option<OptimalDesign>,
    /// Certificate details.
    pub solver: SolverDoc,
    /// Constraints at the optimum.
    pub constraints: Vec<ConstraintDoc>,
    /// Per catalogue pitch (when `--pitch-catalogue` was given).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub catalogue: Vec<CatalogueDoc>,
    /// The payload of a robust optimum (`--sprung-mass`, `--unsprung-mass`):
    /// `value` is then a certified upper bound of the design's worst case
    /// over it, `lower_bound` one of the min–max, and the constraints'
    /// values their worst cases.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadDoc>,
    /// Plain statements about the result.
    pub notes: Vec<String>,
    /// What could not be done, and why.
    pub warnings: Vec<String>,
}

fn unit(o: &Objective) -> &'static str {
    match o {
        Objective::Measure(m) => m.unit(),
        Objective::Weighted(_) => "1",
    }
}

/// SI unit of a measure.
fn design(
    o: &Optimum,
    inertance: Option<f64>,
    pitch: Option<f64>,
    flywheel_mass: Option<f64>,
) -> OptimalDesign {
    let parallel = isd_tf::ParallelIsd::from_network(&o.design);
    let network = &o.design;
    OptimalDesign {
        spring: parallel.map(|p| p.spring),
        damper: parallel.map(|p| p.damper),
        inertance: parallel.map(|p| p.inertance).or(inertance),
        network: parallel.is_none().then(|| network.to_string()),
        elements: match parallel {
            Some(_) => Default::default(),
            None => network
                .leaf_paths()
                .into_iter()
                .zip(network.elements().into_iter().map(|e| e.1))
                .collect(),
        },
        pitch,
        flywheel_mass,
    }
}

fn solver(o: &Optimum) -> SolverDoc {
    SolverDoc {
        method: "bernstein_branch_and_bound",
        status: if o.converged { "converged" } else { "budget" },
        boxes: o.boxes,
        certified: o.certified,
    }
}

/// A constraint as asked: its measure and limit (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitDoc {
    /// The measure.
    pub measure: &'static str,
    /// Its limit, resolved (`passive` as the passive design's value).
    pub limit: f64,
}

/// The `optimise --json` document when no design within the bounds meets
/// the constraints (certified): the keys of [`OptimiseDoc`] that still mean
/// something, `null` where there is no design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InfeasibleDoc {
    /// The objective's name.
    pub objective: String,
    /// Its unit.
    pub unit: &'static str,
    /// `false`.
    pub feasible: bool,
    /// `null`: no design.
    pub value: Option<f64>,
    /// `null`.
    pub lower_bound: Option<f64>,
    /// `null`.
    pub design: Option<OptimalDesign>,
    /// The constraints that cannot all be met within the bounds.
    pub constraints: Vec<LimitDoc>,
    /// Why.
    pub warnings: Vec<String>,
}

/// The document of an infeasible `optimise` request.
pub fn infeasible(
    objective: &Objective,
    constraints: &[isd_opt::Constraint],
    why: String,
) -> InfeasibleDoc {
    InfeasibleDoc {
        objective: objective.name(),
        unit: unit(objective),
        feasible: false,
        value: None,
        lower_bound: None,
        design: None,
        constraints: constraints
            .iter()
            .map(|c| LimitDoc {
                measure: c.measure.name(),
                limit: c.limit,
            })
            .collect(),
        warnings: vec![why],
    }
}

/// The `optimise` document of a study's result.
pub fn optimise(r: &StudyResult) -> OptimiseDoc {
    let o = &r.optimum;
    let mut warnings = Vec::new();
    if !o.converged {
        let at: Vec<String> = o
            .weakest
            .iter()
            .map(|(p, v)| format!("{p} = {v:.6e}"))
            .collect();
        let near = if at.is_empty() {
            String::new()
        } else {
            format!("; it is weakest near {}", at.join(", "))
        };
        warnings.push(format!(
            "the gap did not reach the tolerance after {} boxes (the box budget ran out, or the best designs \
             approach a face where an element in series is 0 without reaching it): the lower bound holds, \
             but is looser than asked{near} (raise --max-boxes, or narrow the bounds there)",
            o.boxes
        ));
    }
    let passive = match &r.passive {
        Ok(p) => Some(p),
        Err(e) => {
            warnings.push(format!(
                "no passive comparison (the design without its inerters, within the same bounds): {e}"
            ));
            None
        }
    };
    let passive_value = passive.map(|p| p.value);
    OptimiseDoc {
        objective: r.objective.name(),
        unit: unit(&r.objective),
        feasible: true,
        value: o.value,
        lower_bound: o.lower_bound,
        gap: o.gap,
        passive_value,
        improvement_percent: passive_value
            .filter(|v| *v > 0.0)
            .map(|v| 100.0 * (v - o.value) / v),
        design: design(o, r.inertance, r.pitch, r.flywheel_mass),
        passive_design: passive.map(|p| design(p, None, None, None)),
        solver: solver(o),
        constraints: r
            .constraints
            .iter()
            .zip(&o.constraint_values)
            .map(|(c, v)| ConstraintDoc {
                measure: c.measure.name(),
                limit: c.limit,
                value: *v,
            })
            .collect(),
        catalogue: r
            .catalogue
            .iter()
            .map(|e| match &e.result {
                Ok((opt, m)) => CatalogueDoc {
                    pitch: e.pitch,
                    flywheel_mass: Some(*m),
                    inertance: r.inertance_at(opt),
                    value: Some(opt.value),
                    lower_bound: opt.lower_bound,
                    gap: opt.gap,
                    error: None,
                },
                Err(err) => CatalogueDoc {
                    pitch: e.pitch,
                    flywheel_mass: None,
                    inertance: None,
                    value: None,
                    lower_bound: None,
                    gap: None,
                    error: Some(err.to_string()),
                },
            })
            .collect(),
        payload: r.robust.as_ref().map(|robust| {
            let worst = |w: &isd_opt::WorstCase| WorstCaseDoc {
                value: w.value,
                sprung_mass: w.sprung_mass,
                unsprung_mass: w.unsprung_mass,
            };
            let nominal = match &robust.nominal {
                Ok(w) => Some(worst(w)),
                Err(e) => {
                    warnings.push(format!("no worst case of the design as given: {e}"));
                    None
                }
            };
            PayloadDoc {
                masses: MassesDoc::of(&robust.payload),
                worst_case: worst(&robust.worst_case),
                nominal_worst_case: nominal,
            }
        }),
        notes: r.notes.clone(),
        warnings,
    }
}

impl OptimalDesign {
    /// One line: the parallel layout's values, or the network.
    pub fn describe(&self) -> String {
        match (&self.network, self.spring, self.damper, self.inertance) {
            (Some(n), ..) => n.clone(),
            (None, Some(k), Some(c), Some(b)) => {
                format!("spring {k:.3} N/m, damper {c:.3} N·s/m, inertance {b:.4} kg")
            }
            _ => String::new(),
        }
    }
}

impl OptimiseDoc {
    /// Plain text for people.
    pub fn to_text(&self) -> String {
        // six decimals, in exponent form where they would show nothing or
        // hundreds of digits (a value of 1e-10 is not 0.000000)
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| crate::fixed(v, 6));
        let mut s = format!(
            "objective {} ({})\nvalue        {}\nlower bound  {}  (gap {}, {})\npassive      {}  (improvement {} %)\n\
             design       {}",
            self.objective,
            self.unit,
            crate::fixed(self.value, 6),
            opt(self.lower_bound),
            self.gap.map_or("-".into(), |g| format!("{g:.2e}")),
            if self.solver.certified {
                "certified"
            } else {
                "not certified"
            },
            opt(self.passive_value),
            self.improvement_percent
                .map_or("-".into(), |v| format!("{v:.3}")),
            self.design.describe(),
        );
        if let (Some(p), Some(m)) = (self.design.pitch, self.design.flywheel_mass) {
            s += &format!(", pitch {:.4} mm, flywheel {m:.4} kg", p * 1e3);
        }
        s.push('\n');
        for c in &self.catalogue {
            s += &format!(
                "  pitch {:>7.3} mm: flywheel {} kg, value {}\n",
                c.pitch * 1e3,
                opt(c.flywheel_mass),
                opt(c.value)
            );
        }
        if let Some(p) = &self.payload {
            let at = |w: &WorstCaseDoc| {
                format!(
                    "{} at sprung mass {:.3} kg, unsprung mass {:.3} kg",
                    crate::fixed(w.value, 6),
                    w.sprung_mass,
                    w.unsprung_mass
                )
            };
            s += &format!(
                "payload      {}\nworst case   {} (the value above: certified over the whole payload)\n",
                p.masses.describe(),
                at(&p.worst_case)
            );
            if let Some(n) = &p.nominal_worst_case {
                s += &format!(
                    "as designed  {} (the spec's design, its worst case)\n",
                    at(n)
                );
            }
        }
        for n in self.notes.iter().chain(&self.warnings) {
            s += &format!("{n}\n");
        }
        s
    }
}

/// One point of the front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoPointDoc {
    /// First objective's value (keyed by its name in JSON).
    #[serde(skip)]
    pub first: f64,
    /// Second objective's value.
    #[serde(skip)]
    pub second: f64,
    /// Verified lower bound of the first objective given the second's level.
    pub lower_bound: Option<f64>,
    /// Whether that bound is verified.
    pub certified: bool,
    /// The design.
    pub design: OptimalDesign,
    /// Both values by measure name.
    #[serde(flatten)]
    pub values: serde_json::Map<String, serde_json::Value>,
}

/// The `isd pareto --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoDoc {
    /// The two objectives, the first minimised for levels of the second.
    pub objectives: [&'static str; 2],
    /// Their units.
    pub units: [&'static str; 2],
    /// `false` when no design within the bounds meets the constraints
    /// (then `points` is empty and a warning says so).
    pub feasible: bool,
    /// Non-dominated designs, the second objective ascending.
    pub points: Vec<ParetoPointDoc>,
    /// The payload every point is robust to (its measures are then
    /// certified worst cases over it); `null` without one.
    pub payload: Option<MassesDoc>,
    /// What could not be done.
    pub warnings: Vec<String>,
}

/// The `pareto --json` document when no design within the bounds meets
/// the constraints: no points, and why.
pub fn pareto_infeasible(
    first: Measure,
    second: Measure,
    why: String,
    payload: Option<&isd_opt::Payload>,
) -> ParetoDoc {
    ParetoDoc {
        objectives: [first.name(), second.name()],
        units: [first.unit(), second.unit()],
        feasible: false,
        points: Vec::new(),
        payload: payload.map(MassesDoc::of),
        warnings: vec![why],
    }
}

/// The `pareto` document (robust to `payload`, when given).
pub fn pareto(
    first: Measure,
    second: Measure,
    front: &[ParetoPoint],
    asked: usize,
    payload: Option<&isd_opt::Payload>,
) -> ParetoDoc {
    let points: Vec<ParetoPointDoc> = front
        .iter()
        .map(|p| {
            let mut values = serde_json::Map::new();
            values.insert(first.name().into(), p.first.into());
            values.insert(second.name().into(), p.second.into());
            ParetoPointDoc {
                first: p.first,
                second: p.second,
                lower_bound: p.optimum.lower_bound,
                certified: p.optimum.certified,
                design: design(&p.optimum, None, p.pitch, p.flywheel_mass),
                values,
            }
        })
        .collect();
    let mut warnings = Vec::new();
    let budget: Vec<String> = front
        .iter()
        .filter(|p| !p.optimum.converged)
        .map(|p| format!("{} = {}", second.name(), crate::fixed(p.second, 6)))
        .collect();
    if !budget.is_empty() {
        warnings.push(format!(
            "the box budget ran out before the gap reached the tolerance at {} of {} points ({}): their lower bounds \
             hold, but are looser than asked (raise --max-boxes)",
            budget.len(),
            points.len(),
            budget.join(", ")
        ));
    }
    if points.len() < asked {
        warnings.push(format!(
            "{} of {asked} levels gave a distinct non-dominated design (the others were dominated, coincided or had no \
             feasible design)",
            points.len()
        ));
    }
    ParetoDoc {
        objectives: [first.name(), second.name()],
        units: [first.unit(), second.unit()],
        feasible: true,
        points,
        payload: payload.map(MassesDoc::of),
        warnings,
    }
}

impl ParetoDoc {
    /// Plain text: a header with the units, then one line per point.
    pub fn to_text(&self) -> String {
        let parallel = self.points.iter().all(|p| p.design.network.is_none());
        let screw = self.points.iter().any(|p| p.design.pitch.is_some());
        let [a, b] = self.objectives;
        let [ua, ub] = self.units;
        let mut s = if parallel {
            format!(
                "{a:>14} {b:>14} {:>12} {:>12} {:>12}{}\n{ua:>14} {ub:>14} {:>12} {:>12} {:>12}{}\n",
                "spring",
                "damper",
                "inertance",
                if screw {
                    format!(" {:>12} {:>13}", "pitch", "flywheel_mass")
                } else {
                    String::new()
                },
                "N/m",
                "N·s/m",
                "kg",
                if screw {
                    format!(" {:>12} {:>13}", "mm", "kg")
                } else {
                    String::new()
                },
            )
        } else {
            format!("{a:>14} {b:>14}  design\n{ua:>14} {ub:>14}\n")
        };
        if let Some(m) = &self.payload {
            s = format!(
                "payload {} (each point's measures: certified worst cases over it)\n{s}",
                m.describe()
            );
        }
        for p in &self.points {
            let d = &p.design;
            s += &match (d.spring, d.damper, d.inertance) {
                (Some(k), Some(c), Some(b)) if parallel => {
                    let mut line = format!(
                        "{:>14.6} {:>14.6} {k:>12.3} {c:>12.3} {b:>12.4}",
                        p.first, p.second
                    );
                    if let (Some(pitch), Some(m)) = (d.pitch, d.flywheel_mass) {
                        line += &format!(" {:>12.4} {m:>13.4}", pitch * 1e3);
                    }
                    line + "\n"
                }
                _ => format!("{:>14.6} {:>14.6}  {}\n", p.first, p.second, d.describe()),
            };
        }
        for w in &self.warnings {
            s += &format!("{w}\n");
        }
        s
    }

    /// CSV: one row per point, the two measures (SI units), the first's
    /// certified lower bound and whether it is certified, then the design:
    /// `spring,damper,inertance` for the parallel layout or one column per
    /// element path of a network, and `pitch,flywheel_mass` when the inerter
    /// was bounded by them. Warnings are not data: the caller says them.
    pub fn to_csv(&self) -> String {
        let mut columns: Vec<String> = Vec::new();
        let mut add = |c: &str| {
            if !columns.iter().any(|k| k == c) {
                columns.push(c.to_string());
            }
        };
        for p in &self.points {
            let d = &p.design;
            for (name, v) in [
                ("spring", d.spring),
                ("damper", d.damper),
                ("inertance", d.inertance),
            ] {
                if v.is_some() {
                    add(name);
                }
            }
            d.elements.keys().for_each(|k| add(k));
        }
        if self.points.iter().any(|p| p.design.pitch.is_some()) {
            add("pitch");
            add("flywheel_mass");
        }
        let mut s = String::new();
        for (i, c) in self
            .objectives
            .iter()
            .copied()
            .chain(["lower_bound", "certified"])
            .map(String::from)
            .chain(columns.iter().cloned())
            .enumerate()
        {
            if i > 0 {
                s.push(',');
            }
            crate::number::csv_text(&mut s, &c);
        }
        s.push('\n');
        for p in &self.points {
            let d = &p.design;
            crate::number::csv(&mut s, Some(p.first));
            s.push(',');
            crate::number::csv(&mut s, Some(p.second));
            s.push(',');
            crate::number::csv(&mut s, p.lower_bound);
            s.push_str(if p.certified { ",true" } else { ",false" });
            for c in &columns {
                let v = match c.as_str() {
                    "spring" => d.spring,
                    "damper" => d.damper,
                    "inertance" => d.inertance,
                    "pitch" => d.pitch,
                    "flywheel_mass" => d.flywheel_mass,
                    path => d.elements.get(path).copied(),
                };
                s.push(',');
                crate::number::csv(&mut s, v);
            }
            s.push('\n');
        }
        s
    }
}
