//! What a user asks of the optimiser, in the spec's terms: bounds on the
//! spring, the damper and the inerter (as an inertance, or as a ball-screw
//! pitch and flywheel mass, or a catalogue of pitches), an objective, and
//! constraints that may refer to the passive design. Resolves them into
//! [`Problem`]s, solves, and compares with the best passive design.

use crate::optimise::{
    Constraint, Objective, OptError, Optimum, Options, Payload, Problem, Variable, WeightedTerm,
    WorstCase,
};
use isd_tf::{Admittance, FlywheelShape, Measure, Network, QuarterCar, Road, Vehicle};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::str::FromStr;

/// A closed interval `MIN:MAX` of a nonnegative parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Why an interval cannot be parsed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntervalError {
    /// Not two fields.
    #[error("expected MIN:MAX, e.g. 500:5000")]
    Form,
    /// A bound is not a nonnegative number.
    #[error("{0:?} is not a nonnegative number")]
    Bound(String),
    /// `max < min`.
    #[error("MAX must not be below MIN")]
    Order,
}

impl Interval {
    /// Which end `v` sits on, to 1e-6 of the width: `Some(true)` the upper,
    /// `Some(false)` the lower, `None` inside (or a fixed interval, `min == max`).
    pub fn end_at(self, v: f64) -> Option<bool> {
        let slack = 1e-6 * (self.max - self.min);
        match () {
            _ if self.max <= self.min => None,
            _ if v >= self.max - slack => Some(true),
            _ if v <= self.min + slack => Some(false),
            _ => None,
        }
    }
}

impl std::fmt::Display for Interval {
    /// `MIN:MAX`, as it is parsed.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.min, self.max)
    }
}

impl From<(f64, f64)> for Interval {
    fn from((min, max): (f64, f64)) -> Self {
        Interval { min, max }
    }
}

impl FromStr for Interval {
    type Err = IntervalError;
    fn from_str(s: &str) -> Result<Self, IntervalError> {
        let (lo, hi) = s.split_once(':').ok_or(IntervalError::Form)?;
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| IntervalError::Bound(t.to_string()))
        };
        let (min, max) = (num(lo)?, num(hi)?);
        if max < min {
            return Err(IntervalError::Order);
        }
        Ok(Interval { min, max })
    }
}

/// A ball-screw inerter's flywheel: `b = (2π/p)²·I_f(m)`, `I_f = α·m·r²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallScrew {
    /// Flywheel radius (m).
    pub radius: f64,
    /// Flywheel shape.
    pub shape: FlywheelShape,
}

impl BallScrew {
    /// `b·p²/m`, the same for every pitch and mass.
    fn factor(&self) -> f64 {
        4.0 * PI * PI * self.shape.inertia(1.0, self.radius)
    }

    /// Inertance (kg) at `pitch` (m) and flywheel `mass` (kg).
    pub fn inertance(&self, pitch: f64, mass: f64) -> f64 {
        self.factor() * mass / (pitch * pitch)
    }

    /// The inertances reachable with pitch and mass in their intervals:
    /// `b` falls with pitch and rises with mass, so the ends are corners.
    pub fn inertance_range(&self, pitch: Interval, mass: Interval) -> Interval {
        Interval {
            min: self.inertance(pitch.max, mass.min),
            max: self.inertance(pitch.min, mass.max),
        }
    }

    /// The lightest flywheel within the intervals that gives `inertance`,
    /// as `(pitch, mass)`: the finest pitch allowed, unless the mass bound
    /// binds first. Every other point of the curve `b(p, m) = b*` gives the
    /// same dynamics in this (ideal-inerter) model.
    pub fn lightest(&self, inertance: f64, pitch: Interval, mass: Interval) -> (f64, f64) {
        let m = mass
            .min
            .max(inertance * pitch.min * pitch.min / self.factor())
            .min(mass.max);
        if inertance <= 0.0 {
            return (pitch.max, m);
        }
        let p = (self.factor() * m / inertance)
            .sqrt()
            .clamp(pitch.min, pitch.max);
        (p, m)
    }
}

/// Bounds on an inerter.
#[derive(Clone, Debug, PartialEq)]
pub enum InerterBounds {
    /// Inertance within an interval (kg).
    Inertance(Interval),
    /// Pitch and flywheel mass within intervals.
    BallScrew {
        /// The flywheel.
        screw: BallScrew,
        /// Pitch (m).
        pitch: Interval,
        /// Flywheel mass (kg).
        mass: Interval,
    },
    /// One of the listed pitches, flywheel mass within an interval.
    Catalogue {
        /// The flywheel.
        screw: BallScrew,
        /// Available pitches (m).
        pitches: Vec<f64>,
        /// Flywheel mass (kg).
        mass: Interval,
    },
}

pub use isd_spec::Limit;

/// An optimisation as the user states it.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The design's network (a parallel layout as
    /// [`isd_tf::ParallelIsd::network`]): values of whatever is not bounded.
    pub base: Network,
    /// The random road.
    pub road: Road,
    /// Measures and weights: one measure of weight 1 is minimised in its
    /// unit; otherwise `Σ w (J/J_passive)²`.
    pub objective: Vec<(Measure, f64)>,
    /// Bounds on elements by leaf (depth-first index), each in its unit:
    /// N/m, N·s/m or kg.
    pub elements: Vec<(usize, Interval)>,
    /// Bounds on the inerter at a leaf, as a ball screw or catalogue (an
    /// inertance interval may be given here or in `elements`).
    pub inerter: Option<(usize, InerterBounds)>,
    /// `measure ≤ limit` constraints.
    pub constraints: Vec<(Measure, Limit)>,
    /// The design whose measures normalise a weighted objective and give
    /// `passive` limits, on its vehicle; `None`: this design without its
    /// inerters.
    pub reference: Option<(Vehicle, Admittance)>,
    /// Solver options.
    pub options: Options,
    /// A payload: the worst case of the objective over these masses is
    /// minimised, the constraints held throughout them
    /// ([`Problem::solve_robust`]).
    pub payload: Option<Payload>,
}

/// What a robust study adds to its answer.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustResult {
    /// The payload.
    pub payload: Payload,
    /// Where the optimum's worst case is.
    pub worst_case: WorstCase,
    /// The spec's design as given: its own worst case over the payload.
    pub nominal: Result<WorstCase, OptError>,
}

/// The best mass for one catalogue pitch.
#[derive(Clone, Debug, PartialEq)]
pub struct CatalogueEntry {
    /// The pitch (m).
    pub pitch: f64,
    /// The optimum with this pitch and its flywheel mass, or why none.
    pub result: Result<(Optimum, f64), OptError>,
}

/// A bound the optimum sits on: widening it may give a better design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtBound {
    /// An element's interval ([`Study::elements`], or the inerter's
    /// inertance interval), by leaf; `upper` or lower end.
    Element {
        /// The leaf (depth-first index).
        leaf: usize,
        /// At the upper end.
        upper: bool,
    },
    /// A ball screw's inertance at an end of what its pitch and mass
    /// intervals allow: the upper end is the finest pitch with the heaviest
    /// flywheel, the lower the coarsest with the lightest.
    BallScrew {
        /// At the upper end.
        upper: bool,
    },
    /// The catalogue pitch chosen, with its flywheel at an end of the mass
    /// interval.
    Mass {
        /// At the upper end.
        upper: bool,
    },
}

/// A study's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyResult {
    /// The objective as minimised.
    pub objective: Objective,
    /// The optimum.
    pub optimum: Optimum,
    /// Leaf of the searched inerter, when one was searched.
    pub inerter: Option<usize>,
    /// Its inertance at the optimum (kg).
    pub inertance: Option<f64>,
    /// Pitch of the optimum (m), when pitch was a variable.
    pub pitch: Option<f64>,
    /// Flywheel mass of the optimum (kg), when it was a variable.
    pub flywheel_mass: Option<f64>,
    /// The best passive design over the same spring and damper bounds.
    pub passive: Result<Optimum, OptError>,
    /// The constraints with their limits resolved.
    pub constraints: Vec<Constraint>,
    /// Per catalogue pitch, when a catalogue was given.
    pub catalogue: Vec<CatalogueEntry>,
    /// The payload's worst cases, for a robust study.
    pub robust: Option<RobustResult>,
    /// Plain statements about the result (which flywheel, why).
    pub notes: Vec<String>,
}

impl Study {
    /// The study a spec's `report.optimise` asks for: its design's inerter
    /// free (as an inertance, as a pitch and flywheel mass on the design's
    /// flywheel, or a catalogue pitch and a flywheel mass), the other
    /// elements it bounds too, the objective, constraints and reference as
    /// `isd optimise` takes them.
    pub fn of_report(model: &isd_spec::Model, o: &isd_spec::ReportOptimise) -> Self {
        let design = &model.designs[o.design];
        let interval = |(min, max): (f64, f64)| Interval { min, max };
        let screw = |f: &isd_spec::Flywheel| BallScrew {
            radius: f.radius,
            shape: f.shape,
        };
        let inerter = o.bounds.as_ref().map(|(leaf, bounds)| {
            let bounds = match bounds {
                isd_spec::OptimiseBounds::Inertance(min, max) => {
                    InerterBounds::Inertance(interval((*min, *max)))
                }
                isd_spec::OptimiseBounds::BallScrew {
                    pitch,
                    flywheel_mass,
                    flywheel,
                } => InerterBounds::BallScrew {
                    screw: screw(flywheel),
                    pitch: interval(*pitch),
                    mass: interval(*flywheel_mass),
                },
                isd_spec::OptimiseBounds::Catalogue {
                    pitches,
                    flywheel_mass,
                    flywheel,
                } => InerterBounds::Catalogue {
                    screw: screw(flywheel),
                    pitches: pitches.clone(),
                    mass: interval(*flywheel_mass),
                },
            };
            (*leaf, bounds)
        });
        Self {
            vehicle: model.vehicle_for(design),
            base: design
                .network()
                .expect("validated: report.optimise's design has elements"),
            road: model.road,
            objective: o.objective.clone(),
            elements: o
                .elements
                .iter()
                .map(|&(leaf, b)| (leaf, interval(b)))
                .collect(),
            inerter,
            constraints: o.constraints.clone(),
            reference: o.reference.map(|r| {
                let r = &model.designs[r];
                (model.vehicle_for(r), r.suspension.admittance())
            }),
            options: Options::default(),
            payload: match o.payload {
                [None, None] => None,
                [sprung, unsprung] => Some(Payload {
                    sprung: sprung.map(interval),
                    unsprung: unsprung.map(interval),
                }),
            },
        }
    }

    /// The bounds the optimum of `r` sits on (to 1e-6 of the interval's
    /// width; a fixed interval, `min == max`, is never reported).
    pub fn at_bounds(&self, r: &StudyResult) -> Vec<AtBound> {
        let at = |v: f64, i: Interval| i.end_at(v);
        let values = r.optimum.design.elements();
        let mut found: Vec<AtBound> = self
            .elements
            .iter()
            .filter_map(|&(leaf, i)| {
                at(values[leaf].1, i).map(|upper| AtBound::Element { leaf, upper })
            })
            .collect();
        match (&self.inerter, r.inertance) {
            (Some((leaf, InerterBounds::Inertance(i))), Some(b)) => {
                found.extend(at(b, *i).map(|upper| AtBound::Element { leaf: *leaf, upper }));
            }
            (Some((_, InerterBounds::BallScrew { screw, pitch, mass })), Some(b)) => {
                found.extend(
                    at(b, screw.inertance_range(*pitch, *mass))
                        .map(|upper| AtBound::BallScrew { upper }),
                );
            }
            (Some((_, InerterBounds::Catalogue { screw, mass, .. })), Some(b)) => {
                if let Some(p) = r.pitch {
                    let at_pitch = Interval { min: p, max: p };
                    found.extend(
                        at(b, screw.inertance_range(at_pitch, *mass))
                            .map(|upper| AtBound::Mass { upper }),
                    );
                }
            }
            _ => {}
        }
        found
    }

    /// The passive reference: the design without its inerters (the limit
    /// of every inertance → 0, [`Network::without_inerters`]), and where
    /// each leaf went.
    pub fn passive_design(&self) -> Result<(Network, Vec<Option<usize>>), OptError> {
        self.base.without_inerters().ok_or(OptError::Variables(
            "the design has no passive counterpart".into(),
        ))
    }

    /// `m` of the reference: [`Study::reference`], or the passive design.
    fn passive_rms(&self, m: Measure) -> Result<f64, OptError> {
        let (vehicle, admittance) = match &self.reference {
            Some((v, y)) => (*v, y.clone()),
            None => (self.vehicle, self.passive_design()?.0.admittance()),
        };
        QuarterCar::new(&vehicle, &admittance)
            .rms(m, &self.road)
            .map_err(|reason| OptError::PassiveUnbounded { measure: m, reason })
    }

    /// The objective, normalised by the passive design's values when weighted.
    pub fn resolved_objective(&self) -> Result<Objective, OptError> {
        match self.objective[..] {
            [(m, 1.0)] => Ok(Objective::Measure(m)),
            _ => self
                .objective
                .iter()
                .map(|&(measure, weight)| {
                    Ok(WeightedTerm {
                        measure,
                        weight,
                        reference: self.passive_rms(measure)?,
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Objective::Weighted),
        }
    }

    /// The constraints with `passive` limits replaced by values.
    pub fn resolved_constraints(&self) -> Result<Vec<Constraint>, OptError> {
        self.constraints
            .iter()
            .map(|&(measure, limit)| {
                let limit = match limit {
                    Limit::Value(v) => v,
                    Limit::Passive => self.passive_rms(measure)?,
                };
                Ok(Constraint { measure, limit })
            })
            .collect()
    }

    /// The element variables, and the inerter's as an inertance interval.
    fn variables(&self, inertance: Option<Interval>) -> Vec<Variable> {
        let searched = self.inerter.as_ref().map(|(leaf, _)| *leaf);
        self.elements
            .iter()
            .filter(|(leaf, _)| Some(*leaf) != searched || inertance.is_none())
            .copied()
            .chain(searched.zip(inertance))
            .map(|(leaf, b)| Variable {
                leaf,
                min: b.min,
                max: b.max,
            })
            .collect()
    }

    fn problem(
        &self,
        objective: &Objective,
        constraints: &[Constraint],
        inertance: Option<Interval>,
    ) -> Problem {
        Problem {
            vehicle: self.vehicle,
            base: self.base.clone(),
            road: self.road,
            variables: self.variables(inertance),
            objective: objective.clone(),
            constraints: constraints.to_vec(),
        }
    }

    /// The inertance interval the inerter bounds allow (`None` without inerter bounds).
    /// The inertance boxes a Pareto front searches, each with the pitch
    /// interval it stands for: none, one, or one per catalogue pitch.
    fn inertance_boxes(&self) -> Vec<(Option<Interval>, Option<Interval>)> {
        match &self.inerter {
            None => vec![(None, None)],
            Some((_, InerterBounds::Inertance(b))) => vec![(Some(*b), None)],
            Some((_, InerterBounds::BallScrew { screw, pitch, mass })) => {
                vec![(Some(screw.inertance_range(*pitch, *mass)), Some(*pitch))]
            }
            Some((
                _,
                InerterBounds::Catalogue {
                    screw,
                    pitches,
                    mass,
                },
            )) => pitches
                .iter()
                .map(|&p| {
                    let at = Interval { min: p, max: p };
                    (Some(screw.inertance_range(at, *mass)), Some(at))
                })
                .collect(),
        }
    }

    /// The pitch and lightest flywheel mass of an optimum whose inerter
    /// searched the pitch interval `pitch` (ball-screw bounds only).
    fn screw_of(&self, o: &Optimum, pitch: Option<Interval>) -> (Option<f64>, Option<f64>) {
        match (&self.inerter, pitch) {
            (
                Some((
                    leaf,
                    InerterBounds::BallScrew { screw, mass, .. }
                    | InerterBounds::Catalogue { screw, mass, .. },
                )),
                Some(pitch),
            ) => {
                let (p, m) = screw.lightest(o.design.elements()[*leaf].1, pitch, *mass);
                (Some(p), Some(m))
            }
            _ => (None, None),
        }
    }

    /// Solves `problem`, robustly when the study has a payload.
    fn solve(&self, problem: &Problem) -> Result<Optimum, OptError> {
        match &self.payload {
            None => problem.solve(&self.options),
            Some(payload) => problem
                .solve_robust(payload, &self.options)
                .map(|r| r.optimum),
        }
    }

    /// Solves the study.
    pub fn run(&self) -> Result<StudyResult, OptError> {
        let objective = self.resolved_objective()?;
        let constraints = self.resolved_constraints()?;
        let solve = |b: Option<Interval>| self.solve(&self.problem(&objective, &constraints, b));
        let inertance_at = |o: &Optimum, leaf: usize| o.design.elements()[leaf].1;
        let mut notes = Vec::new();
        let (optimum, inertance, pitch, flywheel_mass, catalogue) = match &self.inerter {
            None => (solve(None)?, None, None, None, Vec::new()),
            Some((leaf, InerterBounds::Inertance(b))) => {
                let opt = solve(Some(*b))?;
                let b = inertance_at(&opt, *leaf);
                (opt, Some(b), None, None, Vec::new())
            }
            Some((leaf, InerterBounds::BallScrew { screw, pitch, mass })) => {
                let opt = solve(Some(screw.inertance_range(*pitch, *mass)))?;
                let b = inertance_at(&opt, *leaf);
                let (p, m) = screw.lightest(b, *pitch, *mass);
                notes.push(format!(
                    "every pitch and flywheel mass with (2π/p)²·I_f(m) = {b:.6} kg gives the same dynamics in this \
                     model; the lightest flywheel within the bounds is {m:.6} kg at pitch {:.6} mm",
                    p * 1e3
                ));
                (opt, Some(b), Some(p), Some(m), Vec::new())
            }
            Some((
                leaf,
                InerterBounds::Catalogue {
                    screw,
                    pitches,
                    mass,
                },
            )) => {
                let entries: Vec<CatalogueEntry> = pitches
                    .par_iter()
                    .map(|&p| {
                        let at = Interval { min: p, max: p };
                        let result = solve(Some(screw.inertance_range(at, *mass))).map(|opt| {
                            let m = screw.lightest(inertance_at(&opt, *leaf), at, *mass).1;
                            (opt, m)
                        });
                        CatalogueEntry { pitch: p, result }
                    })
                    .collect();
                let found: Vec<(f64, &Optimum, f64)> = entries
                    .iter()
                    .filter_map(|e| e.result.as_ref().ok().map(|(o, m)| (e.pitch, o, *m)))
                    .collect();
                // Of the pitches that reach the best value (to 1e-9), the lightest flywheel.
                let least = found
                    .iter()
                    .map(|f| f.1.value)
                    .fold(f64::INFINITY, f64::min);
                let best = found
                    .iter()
                    .filter(|f| f.1.value <= least * (1.0 + 1e-9))
                    .min_by(|a, b| a.2.total_cmp(&b.2))
                    .copied();
                let Some((p, opt, m)) = best else {
                    return Err(entries
                        .into_iter()
                        .find_map(|e| e.result.err())
                        .unwrap_or(OptError::Infeasible));
                };
                let b = inertance_at(opt, *leaf);
                notes.push(format!(
                    "best catalogue pitch {:.6} mm with a {m:.6} kg flywheel (inertance {b:.6} kg; the lightest \
                     flywheel among the pitches that reach the best value)",
                    p * 1e3,
                ));
                (opt.clone(), Some(b), Some(p), Some(m), entries)
            }
        };
        let passive = self.passive_design().and_then(|(base, map)| {
            let problem = Problem {
                vehicle: self.vehicle,
                base,
                road: self.road,
                // The elements that survive without the inerters, renumbered.
                variables: self
                    .variables(None)
                    .into_iter()
                    .filter_map(|v| map[v.leaf].map(|leaf| Variable { leaf, ..v }))
                    .collect(),
                objective: objective.clone(),
                constraints: constraints.clone(),
            };
            self.solve(&problem)
        });
        let robust = self
            .payload
            .zip(optimum.worst_case)
            .map(|(payload, worst_case)| RobustResult {
                payload,
                worst_case,
                nominal: self.problem(&objective, &constraints, None).worst_case(
                    &self.base,
                    &payload,
                    None,
                    &self.options,
                ),
            });
        Ok(StudyResult {
            objective,
            optimum,
            inerter: self.inerter.as_ref().map(|(leaf, _)| *leaf),
            inertance,
            pitch,
            flywheel_mass,
            passive,
            constraints,
            catalogue,
            notes,
            robust,
        })
    }

    /// The non-dominated designs for two objectives over the study's bounds
    /// (the study's own objective is ignored): each point minimises the
    /// first measure subject to the second at most a level, the levels
    /// evenly spaced between the second's certified minimum and its value at
    /// the first's optimum (the ε-constraint method, every point certified);
    /// the two ends are the single-objective optima.
    /// With a payload every point is robust: its first measure's worst case
    /// over the masses minimised, its second's held below the level
    /// throughout them, and both reported as certified worst cases.
    pub fn pareto(
        &self,
        first: Measure,
        second: Measure,
        points: usize,
    ) -> Result<Vec<ParetoPoint>, OptError> {
        let constraints = self.resolved_constraints()?;
        let boxes = self.inertance_boxes();
        let boxes_searched = boxes.len();
        // The best over the inertance boxes (a catalogue's pitches), with the
        // pitch interval of the box it came from.
        let solve = |m: Measure, extra: Option<Constraint>| {
            let mut c = constraints.clone();
            c.extend(extra);
            let found: Vec<_> = boxes
                .par_iter()
                .map(|&(b, pitch)| {
                    self.solve(&self.problem(&Objective::Measure(m), &c, b))
                        .map(|o| (o, pitch))
                })
                .collect();
            let mut reached: Vec<(Optimum, Option<Interval>)> = Vec::new();
            let mut error = None;
            // Over several boxes the bound is the least of theirs: what a
            // box certified infeasible leaves out holds; any other failure
            // leaves the whole uncertified.
            let (mut bound, mut certified, mut converged, mut counted) =
                (Some(f64::INFINITY), true, true, 0);
            for f in found {
                match f {
                    Ok((o, pitch)) => {
                        bound = bound.zip(o.lower_bound).map(|(a, b)| a.min(b));
                        certified &= o.certified;
                        converged &= o.converged;
                        counted += o.boxes;
                        reached.push((o, pitch));
                    }
                    Err(e) => {
                        certified &= e == OptError::Infeasible;
                        error.get_or_insert(e);
                    }
                }
            }
            // Of the pitches that reach the best value (to 1e-9), the
            // lightest flywheel, as `optimise` chooses (ties are common: the
            // mass is free, so two pitches often reach one inertance).
            let least = reached
                .iter()
                .map(|r| r.0.value)
                .fold(f64::INFINITY, f64::min);
            let mass = |r: &(Optimum, Option<Interval>)| self.screw_of(&r.0, r.1).1.unwrap_or(0.0);
            let mut best = reached
                .into_iter()
                .filter(|r| r.0.value <= least * (1.0 + 1e-9))
                .min_by(|a, b| mass(a).total_cmp(&mass(b)));
            if let Some((o, _)) = best.as_mut().filter(|_| boxes_searched > 1) {
                o.lower_bound = bound;
                o.gap = bound.map(|b| (o.value - b) / o.value);
                o.certified = certified;
                o.converged = converged;
                o.boxes = counted;
            }
            best.ok_or_else(|| error.unwrap_or(OptError::Infeasible))
        };
        let best_first = solve(first, None)?;
        let best_second = solve(second, None)?;
        // A point's measures at its design; over a payload, their
        // certified worst cases.
        let rms = |o: &Optimum, m: Measure| match &self.payload {
            None => QuarterCar::new(&self.vehicle, &o.design.admittance())
                .rms(m, &self.road)
                .unwrap_or(f64::INFINITY),
            Some(payload) => self
                .problem(&Objective::Measure(m), &[], None)
                .worst_case(&o.design, payload, None, &self.options)
                .map_or(f64::INFINITY, |w| w.value),
        };
        let (lo, hi) = (best_second.0.value, rms(&best_first.0, second));
        let points = points.max(2);
        let mut front: Vec<ParetoPoint> = (0..points)
            .into_par_iter()
            .filter_map(|i| {
                let level = lo + (hi - lo) * i as f64 / (points - 1) as f64;
                // The ends are the two single-objective optima, so neither is
                // lost to a level held at a minimum that only a bound or a
                // tolerance reaches: the last is the first measure's own
                // optimum, the first the second's, certified for the first
                // measure by the bound of the level held just above that
                // minimum (which the second's optimum meets).
                let held = |limit: f64| {
                    solve(
                        first,
                        Some(Constraint {
                            measure: second,
                            limit,
                        }),
                    )
                };
                let (opt, pitch) = if i == points - 1 {
                    best_first.clone()
                } else if i == 0 {
                    let (mut end, pitch) = best_second.clone();
                    let value = rms(&end, first);
                    let bound = held(lo * (1.0 + 1e-6)).ok().map(|(o, _)| o);
                    let certified = bound.as_ref().filter(|o| o.certified);
                    end.lower_bound = certified
                        .and_then(|o| o.lower_bound)
                        .or(best_first.0.lower_bound.filter(|_| best_first.0.certified))
                        .map(|b| b.min(value));
                    end.gap = end.lower_bound.map(|b| (value - b) / value);
                    end.certified = end.lower_bound.is_some();
                    end.converged = certified.is_some_and(|o| o.converged);
                    end.weakest = bound.map(|o| o.weakest).unwrap_or_default();
                    end.value = value;
                    (end, pitch)
                } else {
                    held(level).ok()?
                };
                let (pitch, flywheel_mass) = self.screw_of(&opt, pitch);
                Some(ParetoPoint {
                    first: rms(&opt, first),
                    second: rms(&opt, second),
                    level,
                    optimum: opt,
                    pitch,
                    flywheel_mass,
                })
            })
            .collect();
        front.sort_by(|a, b| a.second.total_cmp(&b.second));
        let mut kept: Vec<ParetoPoint> = Vec::new();
        for p in front {
            if kept.last().is_none_or(|k| p.first < k.first) {
                kept.push(p);
            }
        }
        Ok(kept)
    }
}

impl StudyResult {
    /// The searched inerter's inertance in `optimum` (kg).
    pub fn inertance_at(&self, optimum: &Optimum) -> Option<f64> {
        self.inerter.map(|leaf| optimum.design.elements()[leaf].1)
    }
}

/// One point of a Pareto front.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoPoint {
    /// First measure at the design.
    pub first: f64,
    /// Second measure at the design.
    pub second: f64,
    /// The level the second measure was held to.
    pub level: f64,
    /// The optimum (its value and bound are the first measure's).
    pub optimum: Optimum,
    /// Ball-screw pitch (m), when the inerter was bounded by pitch and
    /// flywheel mass or a pitch catalogue.
    pub pitch: Option<f64>,
    /// The lightest flywheel mass (kg) within the bounds that gives the
    /// point's inertance at that pitch.
    pub flywheel_mass: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lightest_flywheel_uses_the_finest_pitch() {
        let screw = BallScrew {
            radius: 0.059,
            shape: FlywheelShape::Disc,
        };
        let pitch = Interval {
            min: 0.005,
            max: 0.04,
        };
        let mass = Interval { min: 0.2, max: 3.0 };
        let b = screw.inertance(0.02, 1.5);
        let (p, m) = screw.lightest(b, pitch, mass);
        assert!((screw.inertance(p, m) / b - 1.0).abs() < 1e-12);
        assert!(m < 1.5 && (m - mass.min).abs() < 1e-12 || (p - pitch.min).abs() < 1e-15);
        let range = screw.inertance_range(pitch, mass);
        assert!(range.min <= b && b <= range.max);
    }

    #[test]
    fn intervals_parse() {
        assert_eq!("1:2".parse(), Ok(Interval { min: 1.0, max: 2.0 }));
        assert_eq!("2:1".parse::<Interval>(), Err(IntervalError::Order));
        assert_eq!(
            "-1:2".parse::<Interval>(),
            Err(IntervalError::Bound("-1".into()))
        );
        assert_eq!("1".parse::<Interval>(), Err(IntervalError::Form));
    }
}
