//! What `isd limit` asks: the passive limit at each static stiffness, the
//! best spring–damper there (certified, the share's reference) and each of
//! the spec's designs with that static stiffness set against both.

use super::{BASIS, DEGREE, LimitError, LimitProblem, PassiveLimit};
use crate::optimise::{
    Constraint, Objective, OptError, Optimum, Options, Problem, Variable, WeightedTerm,
};
use crate::study::{Interval, Limit};
use isd_tf::{Admittance, Measure, ParallelIsd, QuarterCar, Road, Unbounded, Vehicle};
use rayon::prelude::*;

/// The request.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitStudy {
    /// The bare vehicle.
    pub vehicle: Vehicle,
    /// The random road.
    pub road: Road,
    /// Measures and weights: one measure of weight 1 is minimised in its
    /// unit; otherwise `Σ w (J/J_ref)²`, each `J_ref` the best
    /// spring–damper's value of that measure alone.
    pub objective: Vec<(Measure, f64)>,
    /// `measure ≤ limit`; `passive` is the best spring–damper's value.
    pub constraints: Vec<(Measure, Limit)>,
    /// The static stiffnesses (N/m).
    pub levels: Vec<f64>,
    /// The designs compared.
    pub designs: Vec<Compared>,
    /// The spring–damper reference's damper bounds (N·s/m).
    pub damper: Interval,
    /// The most real poles of the basis ([`LimitProblem::basis`]).
    pub basis: usize,
    /// The degree of the reduced admittance ([`LimitProblem::degree`]).
    pub degree: usize,
    /// The passive frontier: this second measure and the number of points,
    /// at the one static stiffness of `levels` ([`LimitStudy::run`]).
    pub frontier: Option<(Measure, usize)>,
}

/// A design set against the limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    /// Its name.
    pub name: String,
    /// The vehicle it sees (a flywheel's mass carried where it is).
    pub vehicle: Vehicle,
    /// Its static stiffness (N/m): it is compared at the level it has.
    pub static_stiffness: f64,
    /// Its admittance.
    pub admittance: Admittance,
}

impl Compared {
    /// Each design of `model`, on the vehicle it sees.
    pub fn of_model(model: &isd_spec::Model) -> Vec<Compared> {
        model
            .designs
            .iter()
            .map(|d| Compared {
                name: d.name.clone(),
                vehicle: model.vehicle_for(d),
                static_stiffness: d.suspension.static_stiffness(),
                admittance: d.suspension.admittance(),
            })
            .collect()
    }
}

impl LimitStudy {
    /// A study of `vehicle` on `road` with the defaults: no constraint, the
    /// default basis, dampers from 1 to 10⁶ N·s/m.
    pub fn new(vehicle: Vehicle, road: Road, objective: Vec<(Measure, f64)>) -> LimitStudy {
        LimitStudy {
            vehicle,
            road,
            objective,
            constraints: Vec::new(),
            levels: Vec::new(),
            designs: Vec::new(),
            damper: Interval { min: 1.0, max: 1e6 },
            basis: BASIS,
            degree: DEGREE,
            frontier: None,
        }
    }
}

/// A design's objective.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignValue {
    /// Its name.
    pub name: String,
    /// Its objective (numeric closed form), or why it has none.
    pub value: Result<f64, Unbounded>,
    /// The constrained measures it exceeds or has no value of (its share
    /// is then not a fair comparison).
    pub breaks: Vec<Measure>,
    /// Whether it is on the limit's vehicle (a flywheel's mass carried by
    /// the body or the wheel makes another car, whose limit differs).
    pub same_vehicle: bool,
}

/// One static stiffness.
#[derive(Clone, Debug)]
pub struct LimitLevel {
    /// The static stiffness (N/m).
    pub static_stiffness: f64,
    /// The objective as minimised (a weighted sum's references included).
    pub objective: Objective,
    /// The best spring–damper with this static stiffness, certified, under
    /// the same constraints.
    pub passive: Result<Optimum, OptError>,
    /// The passive limit.
    pub limit: Result<PassiveLimit, LimitError>,
    /// The spec's designs with this static stiffness.
    pub designs: Vec<DesignValue>,
    /// The best spring–damper's damper is at an end of its bounds: the
    /// limit starts from it, and a wider interval may start it better.
    pub passive_at_bound: bool,
    /// On a frontier: the second measure and the level it is held to
    /// (`None` at the end where it is free).
    pub frontier: Option<(Measure, Option<f64>)>,
}

/// Two static stiffnesses equal to rounding (10⁻¹² relative): one level.
pub fn same_stiffness(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

impl LimitStudy {
    /// Every level, in parallel; with [`LimitStudy::frontier`], the points
    /// of the frontier at the first level instead.
    pub fn run(&self) -> Vec<LimitLevel> {
        match (self.frontier, self.levels.first()) {
            (Some((second, points)), Some(&ks)) => self.frontier(ks, second, points),
            _ => self
                .levels
                .par_iter()
                .map(|&k| self.level(k, &[]))
                .collect(),
        }
    }

    /// The passive frontier between the objective and `second`: the limit
    /// of the objective with `second` held to `points − 1` levels from
    /// just above (10⁻³) its own limit to its value at the objective's
    /// limit, then that limit itself (the free end). Each point is one
    /// programme, in parallel.
    fn frontier(&self, ks: f64, second: Measure, points: usize) -> Vec<LimitLevel> {
        let free = {
            let mut l = self.level(ks, &[]);
            l.frontier = Some((second, None));
            l
        };
        let alone = LimitStudy {
            objective: vec![(second, 1.0)],
            frontier: None,
            ..self.clone()
        }
        .level(ks, &[]);
        let ends = free
            .limit
            .as_ref()
            .ok()
            .and_then(|l| l.design.measures[second.index()])
            .zip(alone.limit.as_ref().ok().map(|l| l.value));
        let Some((high, low)) = ends.filter(|(h, l)| l * (1.0 + 1e-3) < *h) else {
            // the second measure's limit is no lower than where the
            // objective's leaves it (or one of them failed): one point
            return vec![free];
        };
        let low = low * (1.0 + 1e-3);
        let mut out: Vec<LimitLevel> = (0..points.saturating_sub(1))
            .into_par_iter()
            .map(|k| {
                let bound = low + (high - low) * k as f64 / (points - 1) as f64;
                let mut l = self.level(ks, &[(second, Limit::Value(bound))]);
                l.frontier = Some((second, Some(bound)));
                l
            })
            .collect();
        out.push(free);
        out
    }

    /// The level at `ks`, with `extra` constraints beside the study's.
    fn level(&self, ks: f64, extra: &[(Measure, Limit)]) -> LimitLevel {
        let spring_damper = |objective: Objective, constraints: Vec<Constraint>| {
            Problem {
                vehicle: self.vehicle,
                base: ParallelIsd {
                    spring: ks,
                    damper: self.damper.min,
                    inertance: 0.0,
                }
                .network(),
                road: self.road,
                variables: vec![Variable {
                    leaf: ParallelIsd::DAMPER,
                    min: self.damper.min,
                    max: self.damper.max,
                }],
                objective,
                constraints,
            }
            .solve(&Options::default())
        };
        let objective = match self.objective.as_slice() {
            [(m, w)] if *w == 1.0 => Ok(Objective::Measure(*m)),
            terms => terms
                .iter()
                .map(|&(measure, weight)| {
                    spring_damper(Objective::Measure(measure), Vec::new()).map(|o| WeightedTerm {
                        measure,
                        weight,
                        reference: o.value,
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Objective::Weighted),
        };
        let objective = match objective {
            Ok(o) => o,
            Err(e) => {
                return LimitLevel {
                    static_stiffness: ks,
                    objective: Objective::Weighted(Vec::new()),
                    passive: Err(e.clone()),
                    limit: Err(LimitError::NoStart(format!(
                        "no reference for the weighted sum: {e}"
                    ))),
                    designs: Vec::new(),
                    passive_at_bound: false,
                    frontier: None,
                };
            }
        };
        // `passive` limits: the best unconstrained spring–damper's measures.
        let free = spring_damper(objective.clone(), Vec::new());
        let constraints: Result<Vec<Constraint>, OptError> = self
            .constraints
            .iter()
            .chain(extra)
            .map(|&(measure, limit)| match limit {
                Limit::Value(limit) => Ok(Constraint { measure, limit }),
                Limit::Passive => {
                    let o = free.as_ref().map_err(|e| e.clone())?;
                    let car = QuarterCar::new(&self.vehicle, &o.design.admittance());
                    // the spring–damper itself meets it, to rounding
                    car.rms(measure, &self.road)
                        .map(|v| Constraint {
                            measure,
                            limit: v * (1.0 + 1e-9),
                        })
                        .map_err(|reason| OptError::PassiveUnbounded { measure, reason })
                }
            })
            .collect();
        let held = constraints.clone().unwrap_or_default();
        let (passive, limit) = match constraints {
            Ok(constraints) => {
                // The free optimum, where it meets the constraints, is the
                // constrained one (and a search of a feasible set that is a
                // point, as under `M<=passive` of the objective, need not
                // find it).
                let meets = |o: &Optimum| {
                    let car = QuarterCar::new(&self.vehicle, &o.design.admittance());
                    constraints
                        .iter()
                        .all(|c| car.rms(c.measure, &self.road).is_ok_and(|v| v <= c.limit))
                };
                let free_damper = free
                    .as_ref()
                    .ok()
                    .map(|o| o.design.elements()[ParallelIsd::DAMPER].1);
                let passive = match free {
                    Ok(o) if meets(&o) => Ok(o),
                    _ => spring_damper(objective.clone(), constraints.clone()),
                };
                // Start from the constrained spring–damper, or where none
                // meets the constraints (passive networks still may), from
                // the free one.
                let start = passive
                    .as_ref()
                    .ok()
                    .map(|o| o.design.elements()[ParallelIsd::DAMPER].1)
                    .or(free_damper);
                let limit = match start {
                    Some(damper) => LimitProblem {
                        vehicle: self.vehicle,
                        road: self.road,
                        static_stiffness: ks,
                        objective: objective.clone(),
                        constraints,
                        basis: self.basis,
                        degree: self.degree,
                        damper,
                    }
                    .solve(),
                    None => Err(LimitError::NoStart(
                        passive
                            .as_ref()
                            .err()
                            .map(|e| e.to_string())
                            .unwrap_or_default(),
                    )),
                };
                (passive, limit)
            }
            Err(e) => (Err(e.clone()), Err(LimitError::NoStart(e.to_string()))),
        };
        let designs = self
            .designs
            .iter()
            .filter(|d| same_stiffness(d.static_stiffness, ks))
            .map(|d| {
                let car = QuarterCar::new(&d.vehicle, &d.admittance);
                // a value with no right digit is none (`isd norms` withholds it too)
                let rms = |m: Measure| {
                    car.rms_with_error_bound(m, &self.road)
                        .and_then(|(v, bound)| {
                            if bound < 1.0 {
                                Ok(v)
                            } else {
                                Err(Unbounded::NumericallySingular)
                            }
                        })
                };
                let mut breaks: Vec<Measure> = held
                    .iter()
                    .filter(|c| rms(c.measure).ok().is_none_or(|v| v > c.limit))
                    .map(|c| c.measure)
                    .collect();
                breaks.dedup();
                DesignValue {
                    name: d.name.clone(),
                    value: objective.value(&rms),
                    breaks,
                    same_vehicle: d.vehicle == self.vehicle,
                }
            })
            .collect();
        let passive_at_bound = passive.as_ref().is_ok_and(|o| {
            let c = o.design.elements()[ParallelIsd::DAMPER].1;
            c <= self.damper.min * (1.0 + 1e-6) || c >= self.damper.max * (1.0 - 1e-6)
        });
        LimitLevel {
            static_stiffness: ks,
            objective,
            passive,
            limit,
            designs,
            passive_at_bound,
            frontier: None,
        }
    }
}
