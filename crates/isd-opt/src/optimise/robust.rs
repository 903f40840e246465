//! Robust optima: the worst case of the objective over a payload (an
//! interval of sprung mass, of unsprung mass, or both), minimised with a
//! certificate, by exchange of masses (cutting planes):
//!
//! 1. the *master* minimises, over the free elements, the largest objective
//!    over a finite set `S` of masses (the box's corners to start), every
//!    constraint holding at each of them: branch and bound on the largest
//!    of the exact rational functions, so its bound is a certified lower
//!    bound of the min–max over `S`, hence of the min–max over the whole
//!    payload (a maximum over more masses is no smaller);
//! 2. the *oracle* takes the master's design and maximises, with the same
//!    certificate, the objective (and each constrained measure) over the
//!    whole payload, the mass now the variable of the exact rational
//!    function: a certified upper bound of that design's worst case, and
//!    the mass where it is;
//! 3. when that upper bound is within the tolerance of the master's lower
//!    bound (and the constraints hold throughout), the design is the robust
//!    optimum with both bounds certified; otherwise the worst mass joins `S`.
//!
//! Every count is fixed (rounds, boxes), so the result is the same on any
//! machine.

use super::{
    Free, Objective, OptError, Optimum, Options, Problem, denominator_scale, inside,
    unit_coefficients,
};
use crate::branch::{Incumbent, Search};
use crate::study::Interval;
use isd_tf::{Measure, MultiPoly, Network, QuarterCar, Rational, Ring, Vehicle};

/// The masses a car carries: intervals of sprung and of unsprung mass (kg),
/// `None` for the vehicle's own.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Payload {
    /// Sprung (body) mass interval (kg).
    pub sprung: Option<Interval>,
    /// Unsprung (wheel) mass interval (kg).
    pub unsprung: Option<Interval>,
}

/// A design's worst case over the payload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorstCase {
    /// Certified upper bound of the objective over the whole payload.
    pub value: f64,
    /// Where it is largest (found; the bound holds everywhere): sprung and
    /// unsprung mass (kg).
    pub sprung_mass: f64,
    /// See `sprung_mass`.
    pub unsprung_mass: f64,
}

/// A robust optimum and its certificate.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustOptimum {
    /// The design; `value` is a certified upper bound of its worst case
    /// over the payload, `lower_bound` a certified lower bound of the
    /// min–max, `constraint_values` the constrained measures' worst cases,
    /// `worst_case` where the objective's is.
    pub optimum: Optimum,
    /// The masses the master held the constraints and objective at.
    pub masses: Vec<(f64, f64)>,
    /// Rounds of the exchange.
    pub rounds: usize,
}

/// Most rounds of the exchange: each adds a mass to the master.
const ROUNDS: usize = 12;

impl Payload {
    /// Checks the intervals: positive masses, `min < max` (a fixed mass is
    /// the vehicle's own, not a payload).
    pub fn check(&self) -> Result<(), OptError> {
        for (name, i) in [
            ("--sprung-mass", self.sprung),
            ("--unsprung-mass", self.unsprung),
        ] {
            if let Some(i) = i {
                if !(i.min.is_finite() && i.max.is_finite() && i.min > 0.0 && i.max > i.min) {
                    return Err(OptError::Variables(format!(
                        "{name}: a mass interval must satisfy 0 < MIN < MAX (got {}:{})",
                        i.min, i.max
                    )));
                }
            }
        }
        if self.sprung.is_none() && self.unsprung.is_none() {
            return Err(OptError::Variables(
                "a payload needs a sprung or unsprung mass interval".into(),
            ));
        }
        Ok(())
    }

    /// The number of intervals given: the payload's scaled coordinates.
    fn dimension(&self) -> usize {
        usize::from(self.sprung.is_some()) + usize::from(self.unsprung.is_some())
    }

    /// The sprung and unsprung masses in the ring: `at(k, interval)` for the
    /// `k`-th interval given (sprung first), the vehicle's own otherwise.
    fn masses_in<R: Ring>(&self, vehicle: &Vehicle, at: impl Fn(usize, Interval) -> R) -> (R, R) {
        let mut k = 0;
        let mut one = |i: Option<Interval>, own: f64| match i {
            Some(i) => {
                k += 1;
                at(k - 1, i)
            }
            None => R::constant(own),
        };
        let ms = one(self.sprung, vehicle.sprung_mass);
        (ms, one(self.unsprung, vehicle.unsprung_mass))
    }

    /// The masses at scaled point `u` (one coordinate per interval given).
    fn masses(&self, vehicle: &Vehicle, u: &[f64]) -> (f64, f64) {
        self.masses_in(vehicle, |k, i| i.min + (i.max - i.min) * u[k])
    }

    /// The corners of the payload box, as masses.
    fn corners(&self, vehicle: &Vehicle) -> Vec<(f64, f64)> {
        corners(self.dimension())
            .map(|u| self.masses(vehicle, &u))
            .collect()
    }
}

/// The corners of `[0, 1]ⁿ`.
fn corners(n: usize) -> impl Iterator<Item = Vec<f64>> {
    (0..1usize << n).map(move |c| (0..n).map(|k| ((c >> k) & 1) as f64).collect())
}

impl Problem {
    /// The vehicle carrying masses `(sprung, unsprung)`.
    fn carrying(&self, (ms, mu): (f64, f64)) -> Vehicle {
        Vehicle {
            sprung_mass: ms,
            unsprung_mass: mu,
            ..self.vehicle
        }
    }

    /// The squared objective (what the rational functions give) and the
    /// constrained measures of `design` on `vehicle`, from the closed form;
    /// `None` where one is unbounded.
    fn squared_at(&self, vehicle: &Vehicle, design: &Network) -> Option<(f64, Vec<f64>)> {
        let car = QuarterCar::new(vehicle, &design.admittance());
        let rms = |m: Measure| car.rms(m, &self.road);
        let value = self.objective.value(&rms).ok()?;
        let squared = match self.objective {
            Objective::Measure(_) => value * value,
            Objective::Weighted(_) => value,
        };
        let constraints = self
            .constraints
            .iter()
            .map(|c| rms(c.measure).ok())
            .collect::<Option<Vec<f64>>>()?;
        Some((squared, constraints))
    }

    /// Minimises the worst case of the objective over `payload`, the
    /// constraints holding throughout it: see the module's description.
    pub fn solve_robust(
        &self,
        payload: &Payload,
        options: &Options,
    ) -> Result<RobustOptimum, OptError> {
        payload.check()?;
        self.check_faces()?;
        // An element in series free from 0: its face apart, as in `solve`.
        self.split_faces(
            0,
            options.tolerance,
            &|p| p.solve_robust_closure(payload, options),
            |r| &mut r.optimum,
        )
    }

    /// [`Problem::solve_robust`] over the box's closure.
    fn solve_robust_closure(
        &self,
        payload: &Payload,
        options: &Options,
    ) -> Result<RobustOptimum, OptError> {
        let (base, free) = self.split()?;
        if free.is_empty() {
            return self.fixed_worst_case(&base, payload, options);
        }
        let mut masses = payload.corners(&self.vehicle);
        for round in 1..=ROUNDS {
            let (design, lower_bound, boxes, converged) =
                self.master(&base, &free, &masses, options)?;
            let worst = self.worst_case(&design, payload, None, options)?;
            let constraint_worst = self.constraints_worst(&design, payload, options)?;
            let violated: Vec<(f64, f64)> = self
                .constraints
                .iter()
                .zip(&constraint_worst)
                .filter(|(c, w)| w.value > c.limit)
                .map(|(_, w)| (w.sprung_mass, w.unsprung_mass))
                .collect();
            let gap = (worst.value - lower_bound) / worst.value.abs().max(f64::MIN_POSITIVE);
            let done = violated.is_empty() && gap <= options.tolerance;
            let mut added = false;
            if !done {
                for m in violated
                    .iter()
                    .copied()
                    .chain([(worst.sprung_mass, worst.unsprung_mass)])
                {
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
                    if !masses.iter().any(|s| close(s.0, m.0) && close(s.1, m.1)) {
                        masses.push(m);
                        added = true;
                    }
                }
            }
            if done || !added || round == ROUNDS {
                if !violated.is_empty() {
                    // The design meets the constraints at the masses of the
                    // master only: no certified robust design was found.
                    return Err(OptError::NotRobust(round));
                }
                let lower_bound = lower_bound.min(worst.value);
                return Ok(RobustOptimum {
                    optimum: Optimum {
                        value: worst.value,
                        lower_bound: Some(lower_bound),
                        gap: Some(
                            (worst.value - lower_bound) / worst.value.abs().max(f64::MIN_POSITIVE),
                        ),
                        design,
                        certified: true,
                        converged: converged && gap <= options.tolerance,
                        boxes,
                        weakest: Vec::new(),
                        constraint_values: constraint_worst.iter().map(|w| w.value).collect(),
                        worst_case: Some(worst),
                    },
                    masses,
                    rounds: round,
                });
            }
        }
        unreachable!("the last round returns")
    }

    /// Every constrained measure's certified worst case at `design`.
    fn constraints_worst(
        &self,
        design: &Network,
        payload: &Payload,
        options: &Options,
    ) -> Result<Vec<WorstCase>, OptError> {
        (0..self.constraints.len())
            .map(|j| self.worst_case(design, payload, Some(j), options))
            .collect()
    }

    /// Nothing free: the design's own worst case, its value certified from
    /// above by the oracle and from below by the value attained where the
    /// worst case is; the constraints checked over the whole payload.
    fn fixed_worst_case(
        &self,
        design: &Network,
        payload: &Payload,
        options: &Options,
    ) -> Result<RobustOptimum, OptError> {
        let worst = self.worst_case(design, payload, None, options)?;
        let constraint_worst = self.constraints_worst(design, payload, options)?;
        if self
            .constraints
            .iter()
            .zip(&constraint_worst)
            .any(|(c, w)| w.value > c.limit)
        {
            return Err(OptError::NotRobust(1));
        }
        let at = self.carrying((worst.sprung_mass, worst.unsprung_mass));
        let attained = self
            .squared_at(&at, design)
            .map_or(worst.value, |(f, _)| self.objective.of_squared(f))
            .min(worst.value);
        Ok(RobustOptimum {
            optimum: Optimum {
                value: worst.value,
                lower_bound: Some(attained),
                gap: Some((worst.value - attained) / worst.value.abs().max(f64::MIN_POSITIVE)),
                design: design.clone(),
                certified: true,
                converged: true,
                boxes: 0,
                weakest: Vec::new(),
                constraint_values: constraint_worst.iter().map(|w| w.value).collect(),
                worst_case: Some(worst),
            },
            masses: vec![(worst.sprung_mass, worst.unsprung_mass)],
            rounds: 0,
        })
    }

    /// The master: the design minimising the largest objective over
    /// `masses`, the constraints holding at each; its certified lower
    /// bound (objective units), boxes, and whether the search closed.
    fn master(
        &self,
        base: &Network,
        free: &[Free],
        masses: &[(f64, f64)],
        options: &Options,
    ) -> Result<(Network, f64, usize, bool), OptError> {
        let n = free.len();
        let mid = vec![0.5; n];
        let mut ratios = Vec::with_capacity(masses.len());
        let mut g = Vec::new();
        for &m in masses {
            let at = Problem {
                vehicle: self.carrying(m),
                ..self.clone()
            };
            let (p, d, constraints) = at.rational_functions(base, free)?;
            let (p, d) = unit_denominator(p, d, &mid).ok_or(OptError::Overflow)?;
            ratios.push((p, d));
            for (c, Rational { num, den }) in self.constraints.iter().zip(constraints) {
                g.push(unit_coefficients(
                    den * &MultiPoly::constant(c.limit * c.limit) - num,
                ));
            }
        }
        // One scale for every mass, so that their bounds compare.
        let scale = ratios
            .iter()
            .map(|(p, d)| p.eval(&mid) / d.eval(&mid))
            .filter(|r| r.is_finite() && *r > 0.0)
            .fold(0.0, f64::max);
        let scale = if scale > 0.0 { scale } else { 1.0 };
        let ratios: Vec<(MultiPoly, MultiPoly)> = ratios
            .into_iter()
            .map(|(p, d)| (p * &MultiPoly::constant(1.0 / scale), d))
            .collect();
        let finite = |q: &MultiPoly| q.terms().all(|(_, c)| c.is_finite());
        if !ratios.iter().all(|(p, d)| finite(p) && finite(d)) || !g.iter().all(finite) {
            return Err(OptError::Overflow);
        }
        let pairs: Vec<(&MultiPoly, &MultiPoly)> = ratios.iter().map(|(p, d)| (p, d)).collect();
        let search = Search::largest(n, &pairs, &g, true);
        let mut best = Largest {
            problem: self,
            base,
            free,
            vehicles: masses.iter().map(|&m| self.carrying(m)).collect(),
            scale,
            point: None,
        };
        let outcome = search.run(options.tolerance, options.max_boxes, &mut best);
        let Some((t, _)) = best.point else {
            return Err(if outcome.lower_bound == f64::INFINITY {
                OptError::Infeasible
            } else {
                OptError::NoFeasibleDesign(self.objective.of_squared(outcome.lower_bound * scale))
            });
        };
        let bound = self
            .objective
            .of_squared(outcome.lower_bound.max(0.0) * scale);
        Ok((
            self.design_at(base, free, &t),
            bound,
            outcome.boxes,
            outcome.converged,
        ))
    }

    /// The certified worst case of `design` over the payload: of the
    /// objective (`constraint: None`, in its units) or of constraint `j`'s
    /// measure (SI units).
    pub fn worst_case(
        &self,
        design: &Network,
        payload: &Payload,
        constraint: Option<usize>,
        options: &Options,
    ) -> Result<WorstCase, OptError> {
        let n = payload.dimension();
        let (ms, mu) = payload.masses_in(&self.vehicle, |k, i| {
            MultiPoly::constant(i.min) + MultiPoly::var(k) * &MultiPoly::constant(i.max - i.min)
        });
        let sym = QuarterCar::with_masses(ms, mu, &self.vehicle, &design.symbolic_admittance(&[]));
        // The function maximised: the objective, or constraint j's measure.
        let problem = match constraint {
            None => Problem {
                constraints: Vec::new(),
                ..self.clone()
            },
            Some(j) => Problem {
                objective: Objective::Measure(self.constraints[j].measure),
                constraints: Vec::new(),
                ..self.clone()
            },
        };
        let (p, d, _) = problem.rationals_of(&sym, n)?;
        let mid = vec![0.5; n];
        let (p, d) = unit_denominator(p, d, &mid).ok_or(OptError::Overflow)?;
        let centre = p.eval(&mid) / d.eval(&mid);
        let scale = if centre.is_finite() && centre > 0.0 {
            centre
        } else {
            1.0
        };
        let neg = p * &MultiPoly::constant(-1.0 / scale);
        if !(neg.terms().all(|(_, c)| c.is_finite()) && d.terms().all(|(_, c)| c.is_finite())) {
            return Err(OptError::Overflow);
        }
        let search = Search::largest(n, &[(&neg, &d)], &[], false);
        let mut best = Heaviest {
            problem: &problem,
            design,
            payload,
            scale,
            point: None,
        };
        for u in corners(n) {
            best.offer(&u);
        }
        let outcome = search.run(options.tolerance * 0.1, options.max_boxes, &mut best);
        let Some((u, _)) = best.point else {
            return Err(OptError::Unbounded {
                measure: problem.objective.measures()[0],
                reason: isd_tf::Unbounded::NotAsymptoticallyStable,
            });
        };
        // The bound of −f/scale is a lower bound: −bound·scale bounds f above.
        let squared = (-outcome.lower_bound * scale).max(0.0);
        let value = problem.objective.of_squared(squared);
        let (sprung_mass, unsprung_mass) = payload.masses(&self.vehicle, &u);
        Ok(WorstCase {
            value,
            sprung_mass,
            unsprung_mass,
        })
    }
}

/// `p/d` with `d` of unit coefficients and positive at `mid` (the ratio
/// unchanged); `None` when `d` has no finite nonzero coefficient.
fn unit_denominator(p: MultiPoly, d: MultiPoly, mid: &[f64]) -> Option<(MultiPoly, MultiPoly)> {
    let k = MultiPoly::constant(1.0 / denominator_scale(&d, mid)?);
    Some((p * &k, d * &k))
}

/// The master's incumbent: the design with the least largest objective
/// over the masses, every constraint met at each (with the margin
/// [`inside`]), from the closed form.
struct Largest<'a> {
    problem: &'a Problem,
    base: &'a Network,
    free: &'a [Free],
    vehicles: Vec<Vehicle>,
    scale: f64,
    point: Option<(Vec<f64>, f64)>,
}

impl Incumbent for Largest<'_> {
    fn value(&self) -> f64 {
        self.point.as_ref().map_or(f64::INFINITY, |p| p.1)
    }

    fn offer(&mut self, t: &[f64]) {
        let design = self.problem.design_at(self.base, self.free, t);
        let mut largest = f64::NEG_INFINITY;
        for v in &self.vehicles {
            let Some((f, c)) = self.problem.squared_at(v, &design) else {
                return;
            };
            let met = self
                .problem
                .constraints
                .iter()
                .zip(&c)
                .all(|(k, &x)| x <= k.limit * (1.0 - inside(k.measure)));
            if !met {
                return;
            }
            largest = largest.max(f / self.scale);
        }
        if largest < self.value() {
            self.point = Some((t.to_vec(), largest));
        }
    }
}

/// The oracle's incumbent: the mass where the (scaled, negated) squared
/// objective of one design is largest, from the closed form.
struct Heaviest<'a> {
    problem: &'a Problem,
    design: &'a Network,
    payload: &'a Payload,
    scale: f64,
    point: Option<(Vec<f64>, f64)>,
}

impl Incumbent for Heaviest<'_> {
    fn value(&self) -> f64 {
        self.point.as_ref().map_or(f64::INFINITY, |p| p.1)
    }

    fn offer(&mut self, u: &[f64]) {
        let vehicle = self
            .problem
            .carrying(self.payload.masses(&self.problem.vehicle, u));
        let Some((f, _)) = self.problem.squared_at(&vehicle, self.design) else {
            return;
        };
        let v = -f / self.scale;
        if v < self.value() {
            self.point = Some((u.to_vec(), v));
        }
    }
}
