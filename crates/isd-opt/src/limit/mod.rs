//! The passive limit: the least value of an objective over every
//! positive-real admittance `Y₂` in parallel with the static spring — no
//! network of any layout or size does better.
//!
//! Convex in `Q = Y₂/(1 + G·Y₂)` ([`plant`]): the measures are exact
//! quadratics in `Q`'s coefficients ([`programme::gram`]) and `Re Y₂ ≥ 0` a
//! cone at each sampled frequency. The sampled programme is solved by
//! Clarabel, the samples refined where a dense check finds `Q` outside its
//! cone, and the basis grown until the value stops improving. The answer is
//! then rebuilt as an admittance, proven positive-real (Hamiltonian test:
//! no crossing of `Re Y₂ = 0`), and its measures computed afresh from the
//! closed loop: what is reported is an achievable design, not the solver's
//! estimate.

mod admittance;
mod basis;
mod dual;
mod plant;
mod programme;
mod study;
mod system;

pub use admittance::Realisation;
pub use study::{Compared, DesignValue, LimitLevel, LimitStudy, same_stiffness};

use crate::optimise::{Constraint, Objective};
use basis::Basis;
use faer::Mat;
use isd_tf::{Measure, PoleResidue, Road, Vehicle};
use num_complex::Complex64;
use plant::Plant;
use programme::{Failure, Programme, Sample, Solution, gram, value};

/// What the limit is asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitProblem {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The random road.
    pub road: Road,
    /// The static spring `k_s` in parallel with `Y₂` (N/m).
    pub static_stiffness: f64,
    /// What is minimised (a weighted sum is normalised by its terms'
    /// references, as `optimise` does).
    pub objective: Objective,
    /// `measure ≤ limit` held.
    pub constraints: Vec<Constraint>,
    /// The most real poles of the basis: it doubles from 16 up to this
    /// while the value improves by more than 10⁻⁴ of itself.
    pub basis: usize,
    /// The degree of the reduced admittance.
    pub degree: usize,
    /// The damper (N·s/m) of the spring–damper the programme starts from
    /// (`R = 0`): the best spring–damper's, so that the limit is never
    /// above it; it is also a candidate of its own.
    pub damper: f64,
}

/// The default [`LimitProblem::basis`].
pub const BASIS: usize = 64;

/// The default [`LimitProblem::degree`].
pub const DEGREE: usize = 4;

/// The positive-real certificate of the reported admittance.
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// Largest real part of a pole (1/s; < 0: stable).
    pub largest_pole_real: f64,
    /// `Re Y₂(j∞)` (N·s/m; > 0, the Hamiltonian test needs it).
    pub direct: f64,
    /// Crossings of `Re Y₂(jω) = 0` found by the Hamiltonian test (0: none,
    /// so `Re Y₂ > 0` at every frequency).
    pub crossings: usize,
    /// Least `Re Y₂(jω)` on a dense grid refined at its minima (N·s/m).
    pub least_real_part: f64,
    /// The damper added in parallel so that the test holds strictly
    /// (N·s/m; 0 when none was needed).
    pub added_damper: f64,
}

/// An admittance proven positive-real, with what it does on the car.
#[derive(Clone, Debug)]
pub struct Verified {
    /// The admittance `Y₂`.
    pub admittance: Realisation,
    /// The same in pole–residue form, `Y₂(s) = D + Σ r/(s − p)`,
    /// conjugate pairs both listed and exactly conjugate.
    pub pole_residue: PoleResidue,
    /// The certificate.
    pub certificate: Certificate,
    /// The car's four measures with `k_s ∥ Y₂` (SI units), in
    /// [`Measure::EVERY`] order; `None` where not finite.
    pub measures: [Option<f64>; 4],
    /// The objective, from the closed loop.
    pub value: f64,
    /// Whether every constraint holds (to 10⁻⁹ of its limit).
    pub holds: bool,
}

/// The passive limit at one static stiffness.
#[derive(Clone, Debug)]
pub struct PassiveLimit {
    /// The objective of [`PassiveLimit::design`] on the car, from the
    /// closed loop (what a network realising it achieves).
    pub value: f64,
    /// The programme's own value at its solution (before the check).
    pub programme_value: f64,
    /// The admittance and its certificate.
    pub design: Verified,
    /// The admittance reduced to [`LimitProblem::degree`] by balanced
    /// truncation, proven positive-real in turn (a damper added where
    /// needed): what a low-degree network keeps of the limit.
    pub reduced: Result<Verified, LimitError>,
    /// The Hankel singular values of the admittance, largest first.
    pub hankel: Vec<f64>,
    /// The reduced admittance did better than the programme's (which then
    /// had not converged): it is [`PassiveLimit::design`].
    pub reduced_is_better: bool,
    /// The programme's value for each basis tried (its number of
    /// functions): how it converged.
    pub convergence: Vec<(usize, f64)>,
    /// Cutting-plane rounds of the final basis.
    pub rounds: usize,
    /// What no passive suspension can beat: `None` where the dual could not
    /// be formed (said by the caller).
    pub lower_bound: Option<LowerBound>,
}

/// A lower bound on the objective over every passive suspension with the
/// static stiffness (not only those of the programme's basis): the
/// Lagrangian dual of the programme at multipliers chosen from its
/// solution, its inner problem solved by spectral factorisation. Sound up
/// to the discretisation of that factorisation, whose estimated error is
/// already subtracted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowerBound {
    /// The bound, in the objective's unit.
    pub value: f64,
    /// The discretisation's estimated error (subtracted from `value`).
    pub error: f64,
}

/// Why there is no limit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LimitError {
    /// No passive suspension meets the constraints (the programme is
    /// infeasible; a relaxation of its sampled cones is too).
    #[error(
        "the programme found no admittance of its basis meeting the constraints (not a proof that no passive suspension does: loosen them, or raise --basis)"
    )]
    Infeasible,
    /// A measure's Gramian cannot be computed in double precision: the
    /// car's modes, the static spring and the road's scales too far apart.
    #[error(
        "{0} cannot be computed in double precision for this car and static stiffness (its modes and scales too far apart)"
    )]
    Numerical(Measure),
    /// The infimum is 0 and not attained: travel alone (or constrained
    /// only in travel) falls without end as the suspension stiffens
    /// towards a rigid link.
    #[error(
        "travel alone has no passive limit above 0 (an ever stiffer damper keeps lowering it); minimise another measure, or constrain one, e.g. --constraint comfort<=2"
    )]
    Rigid,
    /// No spring–damper to start from: none within the damper bounds, or
    /// a `passive` constraint without its reference.
    #[error("no spring–damper to start from: {0}")]
    NoStart(String),
    /// The solver failed.
    #[error("the convex programme could not be solved ({0})")]
    Solver(String),
    /// The solution could not be verified as a positive-real admittance.
    #[error("the solution is not a verified positive-real admittance: {0}")]
    Unverified(String),
}

/// Relative improvement below which the basis stops doubling.
const CONVERGED: f64 = 1e-4;
/// Most cutting-plane rounds per basis.
const ROUNDS: usize = 12;

impl LimitProblem {
    /// The limit: solved, rebuilt as an admittance, verified.
    pub fn solve(&self) -> Result<PassiveLimit, LimitError> {
        let travel = |m: Measure| m == Measure::Travel;
        if self.objective.measures().into_iter().all(travel)
            && self.constraints.iter().all(|c| travel(c.measure))
        {
            return Err(LimitError::Rigid);
        }
        let plant = Plant::new(&self.vehicle, self.static_stiffness, self.damper);
        let (w1, w2) = plant.modes();
        let ws = plant.scale;
        let mut measures: Vec<Measure> = self.objective.measures();
        measures.extend(self.constraints.iter().map(|c| c.measure));
        measures.sort();
        measures.dedup();
        let mut convergence = Vec::new();
        let mut best: Option<(Basis, Solution, f64, usize)> = None;
        let sizes = std::iter::successors(Some(16), |n| Some(n * 2))
            .take_while(|&n| n <= self.basis.max(16));
        for n in sizes {
            let basis = Basis::for_modes(n, w1 / ws, w2 / ws);
            let grams = measures
                .iter()
                .map(|&m| {
                    gram(&plant, m, &basis)
                        .ok_or(LimitError::Numerical(m))
                        .map(|g| (m, g))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let of = |m: Measure| {
                &grams
                    .iter()
                    .find(|(g, _)| *g == m)
                    .expect("every measure")
                    .1
            };
            let last = n * 2 > self.basis.max(16);
            let (solution, rounds) = match self.cutting_planes(&plant, &basis, &of, w1, w2) {
                Ok(s) => s,
                // constraints a smaller basis cannot meet: a larger may
                Err(LimitError::Infeasible) if !last && best.is_none() => continue,
                // a larger basis the solver cannot handle: the smaller one's
                // answer stands, and `convergence` shows where it stopped
                Err(LimitError::Solver(_)) if best.is_some() => break,
                Err(e) => return Err(e),
            };
            let v = self.objective_of(&|m| value(of(m), &solution.x));
            convergence.push((basis.len(), v));
            let previous = best.as_ref().map(|b| b.2);
            if previous.is_none_or(|p| v < p) {
                best = Some((basis, solution, v, rounds));
            }
            if previous.is_some_and(|p| p - v <= CONVERGED * p) {
                break;
            }
        }
        let (basis, solution, programme_value, rounds) = best.expect("one basis solved");
        let lower_bound = self.lower_bound(&plant);
        let raw = Realisation::of_solution(&plant, &basis, &solution.x);
        let design = self.verify(&plant, &raw)?;
        // R = 0 is the spring–damper the programme starts from: nothing
        // verified may be worse than it.
        let start = self.verify(
            &plant,
            &Realisation::of_solution(&plant, &basis, &vec![0.0; solution.x.len()]),
        )?;
        if start.holds && design.value > start.value * (1.0 + 1e-9) {
            return Err(LimitError::Unverified(format!(
                "the programme's answer ({:.9e}) is not below the spring–damper it starts from ({:.9e})",
                design.value, start.value
            )));
        }
        if self.objective.measures().into_iter().all(travel)
            && self.constraints.iter().all(|c| {
                design.measures[c.measure.index()].is_some_and(|v| v < c.limit * (1.0 - 1e-4))
            })
        {
            // nothing holds travel up: it falls on with the basis, to 0
            return Err(LimitError::Rigid);
        }
        let (reduced, hankel) = match raw.truncated(self.degree, plant.scale) {
            Some((r, hankel)) => (self.verify(&plant, &r), hankel),
            None => (
                Err(LimitError::Unverified(
                    "no balanced truncation (a Gramian did not converge)".into(),
                )),
                Vec::new(),
            ),
        };
        // The reduced admittance is verified too: where it is better (and
        // meets the constraints), the programme did not converge, and it is
        // the better answer.
        let (design, reduced, improved) = match reduced {
            Ok(r) if r.holds && r.value < design.value => (r.clone(), Ok(r), true),
            reduced => (design, reduced, false),
        };
        // the two come from independent computations: a value below the
        // bound means one of them is numerically wrong, and neither is given
        if let Some(b) = lower_bound
            && b.value > design.value * (1.0 + 1e-6)
        {
            return Err(LimitError::Unverified(format!(
                "its value {:.9e} is below the dual lower bound {:.9e}, so one of the two is numerically wrong",
                design.value, b.value
            )));
        }
        let lower_bound = lower_bound.map(|b| LowerBound {
            value: b.value.min(design.value),
            ..b
        });
        Ok(PassiveLimit {
            value: design.value,
            programme_value,
            design,
            reduced,
            reduced_is_better: improved,
            hankel,
            convergence,
            rounds,
            lower_bound,
        })
    }

    /// The dual bound in the objective's unit ([`dual::Lagrangian`]).
    fn lower_bound(&self, plant: &Plant) -> Option<LowerBound> {
        let rf = self.road.rms_factor();
        let (objective, to_value): (Vec<(Measure, f64)>, Box<dyn Fn(f64) -> f64>) =
            match &self.objective {
                Objective::Measure(m) => (
                    vec![(*m, 1.0)],
                    Box::new(move |j: f64| rf * j.max(0.0).sqrt()),
                ),
                Objective::Weighted(terms) => (
                    terms
                        .iter()
                        .map(|t| (t.measure, t.weight / (t.reference * t.reference)))
                        .collect(),
                    Box::new(move |j: f64| rf * rf * j.max(0.0)),
                ),
            };
        let lagrangian = dual::Lagrangian {
            plant,
            objective,
            constraints: self
                .constraints
                .iter()
                .map(|c| (c.measure, (c.limit / rf).powi(2)))
                .collect(),
        };
        let bound = lagrangian.bound()?;
        let value = to_value(bound.value);
        // a bound of 0, or one its own discretisation error is 1 % of, says
        // nothing: none (and a warning) rather than a number
        if !(bound.value > 0.0 && bound.error <= 1e-2 * bound.value) {
            return None;
        }
        Some(LowerBound {
            value,
            error: to_value(bound.value + bound.error) - value,
        })
    }

    /// `y` proven positive-real (a damper added where needed), its poles
    /// and residues, and the car's measures and objective with it, from the
    /// closed loop.
    fn verify(&self, plant: &Plant, y: &Realisation) -> Result<Verified, LimitError> {
        let (w1, w2) = plant.modes();
        let (admittance, certificate) = certify(y, w1, w2)?;
        let (poles, residues) = admittance
            .poles_residues()
            .ok_or_else(|| LimitError::Unverified("no eigendecomposition".into()))?;
        let pole_residue = PoleResidue {
            direct: admittance.d,
            inerter: 0.0,
            poles,
            residues,
        }
        .paired(1e-9);
        let measures = Measure::EVERY.map(|m| {
            admittance::closed_loop_rms(
                &self.vehicle,
                self.static_stiffness,
                &admittance,
                m,
                &self.road,
                plant.scale,
            )
        });
        let rms = |m: Measure| measures[m.index()];
        let value = match &self.objective {
            Objective::Measure(m) => rms(*m),
            Objective::Weighted(terms) => terms.iter().try_fold(0.0, |acc, t| {
                rms(t.measure).map(|v| acc + t.weight * (v / t.reference).powi(2))
            }),
        }
        .ok_or_else(|| LimitError::Unverified("the closed loop is not stable".into()))?;
        let holds = self
            .constraints
            .iter()
            .all(|c| rms(c.measure).is_some_and(|v| v <= c.limit * (1.0 + 1e-9)));
        Ok(Verified {
            admittance,
            pole_residue,
            certificate,
            measures,
            value,
            holds,
        })
    }

    /// The objective from squared H2 norms (no road factor) by measure.
    fn objective_of(&self, h2: &dyn Fn(Measure) -> f64) -> f64 {
        let rf = self.road.rms_factor();
        match &self.objective {
            Objective::Measure(m) => rf * h2(*m).max(0.0).sqrt(),
            Objective::Weighted(terms) => terms
                .iter()
                .map(|t| t.weight * rf * rf * h2(t.measure) / (t.reference * t.reference))
                .sum(),
        }
    }

    /// Solves on a grid of samples, adding the frequencies where a dense
    /// check finds `Q` outside its cone, until none is.
    fn cutting_planes<'a>(
        &self,
        plant: &Plant,
        basis: &Basis,
        of: &dyn Fn(Measure) -> &'a Mat<f64>,
        w1: f64,
        w2: f64,
    ) -> Result<(Solution, usize), LimitError> {
        let rf = self.road.rms_factor();
        let objective = match &self.objective {
            Objective::Measure(m) => vec![(of(*m), 1.0)],
            Objective::Weighted(terms) => terms
                .iter()
                .map(|t| (of(t.measure), t.weight / (t.reference * t.reference)))
                .collect(),
        };
        let constraints = self
            .constraints
            .iter()
            .map(|c| (of(c.measure), (c.limit / rf).powi(2)))
            .collect();
        let programme = Programme {
            objective,
            constraints,
        };
        let mut omegas = vec![0.0, f64::INFINITY];
        omegas.extend(logspace(w1 * 1e-4, w2 * 1e2, 40));
        let mut samples: Vec<Sample> = omegas
            .iter()
            .map(|&w| Sample::new(plant, basis, w))
            .collect();
        let dense = logspace(w1 * 1e-5, w2 * 1e3, 160);
        let mut last = None;
        for round in 1..=ROUNDS {
            let solution = match programme.solve(&samples) {
                Ok(s) => s,
                Err(Failure::Infeasible) => return Err(LimitError::Infeasible),
                // A later round the solver cannot finish: the last round's
                // solution stands (its small excursions out of the cones
                // are what the certificate's damper repairs).
                Err(Failure::Solver(_)) if last.is_some() => {
                    return Ok(last.expect("a round solved"));
                }
                Err(Failure::Solver(s)) => return Err(LimitError::Solver(s)),
            };
            let margin = |w: f64| Sample::new(plant, basis, w).margin(&solution.x);
            let worst = local_minima(&dense, &margin);
            let violated: Vec<f64> = worst
                .into_iter()
                .filter(|&(_, m)| m < -1e-7)
                .map(|(w, _)| w)
                .collect();
            if violated.is_empty() || round == ROUNDS {
                return Ok((solution, round));
            }
            let added = refinement(&omegas, &violated);
            samples.extend(added.iter().map(|&w| Sample::new(plant, basis, w)));
            omegas.extend(added);
            omegas.sort_by(f64::total_cmp);
            last = Some((solution, round));
        }
        unreachable!("the last round returns")
    }
}

/// Samples to add for the violations at `violated`: each frequency and
/// the thirds (in its logarithm) of the gaps to the samples beside it in
/// `sorted`. Between samples where the cones bind the excursion is a bump
/// growing with the square of the gap: a ninth of the gap leaves about a
/// fortieth of it, where the violation alone would leave a quarter.
fn refinement(sorted: &[f64], violated: &[f64]) -> Vec<f64> {
    let mut added = Vec::new();
    for &w in violated {
        added.push(w);
        let at = sorted.partition_point(|&s| s < w);
        let beside = [at.checked_sub(1), Some(at)];
        for s in beside.into_iter().flatten().filter_map(|i| sorted.get(i)) {
            if s.is_finite() && *s > 0.0 {
                let (a, b) = (w.ln(), s.ln());
                added.extend([1.0 / 3.0, 2.0 / 3.0].map(|f| (a + f * (b - a)).exp()));
            }
        }
    }
    added
}

/// `per_decade` points per decade from `lo` to `hi`, both included.
fn logspace(lo: f64, hi: f64, per_decade: usize) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let n = (decades * per_decade as f64).ceil() as usize + 1;
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// The local minima of `f` over the grid, each refined by golden-section
/// search between its neighbours (in the logarithm of the frequency).
fn local_minima(grid: &[f64], f: &dyn Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let values: Vec<f64> = grid.iter().map(|&w| f(w)).collect();
    let n = grid.len();
    let mut minima = Vec::new();
    for i in 0..n {
        let left = if i > 0 { values[i - 1] } else { f64::INFINITY };
        let right = if i + 1 < n {
            values[i + 1]
        } else {
            f64::INFINITY
        };
        if values[i] <= left && values[i] <= right {
            let (a, b) = (
                grid[i.saturating_sub(1)].ln(),
                grid[(i + 1).min(n - 1)].ln(),
            );
            minima.push(golden(a, b, &|t| f(t.exp())));
        }
    }
    minima
}

/// The minimum of `f` on `[a, b]` (log-frequency) by golden section:
/// `(frequency, value)`.
fn golden(a: f64, b: f64, f: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let (t, v) = isd_tf::golden_section(a, b, f);
    (t.exp(), v)
}

/// Proves `y` positive-real, adding the least damper that makes the
/// Hamiltonian test strict: poles in the open left half-plane, `D > 0`,
/// and no frequency where `Re Y₂ = 0`.
fn certify(y: &Realisation, w1: f64, w2: f64) -> Result<(Realisation, Certificate), LimitError> {
    let (poles, residues) = y
        .poles_residues()
        .ok_or_else(|| LimitError::Unverified("no eigendecomposition".into()))?;
    let largest_pole_real = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    if largest_pole_real >= 0.0 {
        return Err(LimitError::Unverified(format!(
            "a pole with real part {largest_pole_real:e} 1/s"
        )));
    }
    let at = |w: f64| -> Complex64 {
        let s = Complex64::new(0.0, w);
        poles
            .iter()
            .zip(&residues)
            .map(|(p, r)| r / (s - p))
            .sum::<Complex64>()
            + y.d
    };
    // dense over the car's band and every pole's, with each pole's own
    // frequency besides: a pair far below the band can hide a negative
    // real part from a grid of the band alone
    let (lo, hi) = poles.iter().fold((w1 * 1e-3, w2 * 1e3), |(lo, hi), p| {
        (lo.min(p.norm() * 1e-2), hi.max(p.norm() * 1e2))
    });
    let mut grid = logspace(lo.max(1e-300), hi, 160);
    grid.extend(poles.iter().map(|p| p.im.abs()).filter(|&w| w > 0.0));
    grid.sort_by(f64::total_cmp);
    let real = |w: f64| at(w).re;
    let mut least = local_minima(&grid, &real)
        .into_iter()
        .map(|(_, v)| v)
        .fold(y.d, f64::min);
    let size = grid.iter().map(|&w| at(w).norm()).fold(y.d.abs(), f64::max);
    // The least damper that keeps Re Y₂ + δ ≥ 10⁻⁹·max|Y₂| everywhere.
    let mut delta = (1e-9 * size - least).max(0.0);
    for _ in 0..8 {
        let candidate = y.with_damper(delta);
        let Some(crossings) = candidate.crossings(1e-8) else {
            delta = delta.max(1e-9 * size);
            continue;
        };
        if crossings.is_empty() {
            return Ok((
                candidate.clone(),
                Certificate {
                    largest_pole_real,
                    direct: candidate.d,
                    crossings: 0,
                    least_real_part: least,
                    added_damper: delta,
                },
            ));
        }
        // Re Y₂ + δ touches 0 at the crossings: lower the floor there.
        for w in crossings {
            let (_, v) = golden((w * 0.9).max(1e-300).ln(), (w * 1.1).ln(), &|t| {
                real(t.exp())
            });
            least = least.min(v).min(real(w));
        }
        delta = (2.0 * (1e-9 * size - least)).max(delta * 2.0);
    }
    Err(LimitError::Unverified(
        "the Hamiltonian test still finds frequencies where Re Y₂ = 0".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use isd_tf::{ParallelIsd, QuarterCar};

    fn cars() -> [(Vehicle, f64); 2] {
        [
            (
                Vehicle {
                    sprung_mass: 118.0,
                    unsprung_mass: 30.0,
                    tyre_stiffness: 2e5,
                    tyre_damping: 2000.0,
                },
                1e5,
            ),
            (Vehicle::SMITH_WANG, 5e4),
        ]
    }

    /// At `R = 0` the programme's quadratic and the closed loop are the
    /// spring–damper `k_s ∥ c₀`, whose r.m.s. isd's closed form gives.
    #[test]
    fn at_zero_every_route_is_the_spring_damper() {
        let road = Road::SMITH_WANG;
        for (v, ks) in cars() {
            let plant = Plant::new(&v, ks, (ks * v.sprung_mass).sqrt());
            let basis = Basis::logarithmic(6, 0.1, 10.0);
            let x = vec![0.0; 7];
            let y = Realisation::of_solution(&plant, &basis, &x);
            let car = QuarterCar::new(
                &v,
                &ParallelIsd {
                    spring: ks,
                    damper: plant.damper,
                    inertance: 0.0,
                }
                .admittance(),
            );
            for m in Measure::EVERY {
                let exact = car.rms(m, &road).unwrap();
                let g = gram(&plant, m, &basis).unwrap();
                let quad = road.rms_factor() * value(&g, &x).sqrt();
                let cl = admittance::closed_loop_rms(&v, ks, &y, m, &road, plant.scale).unwrap();
                assert!(
                    (quad / exact - 1.0).abs() < 1e-9,
                    "{m}: gram {quad} vs {exact}"
                );
                assert!(
                    (cl / exact - 1.0).abs() < 1e-9,
                    "{m}: closed loop {cl} vs {exact}"
                );
            }
        }
    }

    /// r.m.s. by quadrature of the car's frequency response with `Y₂(jω)`
    /// (a 2×2 solve per frequency), on a fine logarithmic grid.
    pub(super) fn quadrature_rms(
        v: &Vehicle,
        ks: f64,
        y: &Realisation,
        m: Measure,
        road: &Road,
    ) -> f64 {
        let (lo, hi, n) = (1e-3f64.ln(), 1e5f64.ln(), 100_000);
        let h = (hi - lo) / n as f64;
        let wk = isd_tf::wk();
        let mut sum = 0.0;
        for k in 0..=n {
            let w = (lo + h * k as f64).exp();
            let s = Complex64::new(0.0, w);
            let k2 = s * y.at(w) + ks;
            let t = Complex64::new(v.tyre_stiffness, v.tyre_damping * w);
            let a11 = s * s * v.sprung_mass + k2;
            let a22 = s * s * v.unsprung_mass + k2 + t;
            let zr = 1.0 / s;
            let det = a11 * a22 - k2 * k2;
            let zs = k2 * t * zr / det;
            let zu = a11 * t * zr / det;
            let out = match m {
                Measure::Comfort => s * s * zs,
                Measure::ComfortIso2631 => s * s * zs * wk.eval_jw(w),
                Measure::TyreLoad => (zu - zr) * v.tyre_stiffness,
                Measure::Travel => zs - zu,
            };
            let weight = if k == 0 || k == n { 0.5 } else { 1.0 };
            sum += weight * out.norm_sqr() * w * h;
        }
        road.rms_factor() * (sum / std::f64::consts::PI).sqrt()
    }

    /// At a random `R` the quadratic and the closed loop of `Y₂` agree.
    #[test]
    fn the_quadratic_is_the_closed_loop() {
        let road = Road::SMITH_WANG;
        for (v, ks) in cars() {
            let plant = Plant::new(&v, ks, (ks * v.sprung_mass).sqrt());
            let basis = Basis::logarithmic(6, 0.1, 10.0);
            let x = vec![0.3, 0.2, -0.1, 0.05, 0.1, -0.2, 0.15];
            let y = Realisation::of_solution(&plant, &basis, &x);
            for m in Measure::EVERY {
                let g = gram(&plant, m, &basis).unwrap();
                let quad = road.rms_factor() * value(&g, &x).sqrt();
                let cl = admittance::closed_loop_rms(&v, ks, &y, m, &road, plant.scale).unwrap();
                assert!(
                    (cl / quad - 1.0).abs() < 1e-10,
                    "{m} c_t={}: closed loop {cl} vs gram {quad}",
                    v.tyre_damping
                );
                // the measures that fall fast enough for the quadrature's span
                if matches!(m, Measure::Travel | Measure::ComfortIso2631) {
                    let q = quadrature_rms(&v, ks, &y, m, &road);
                    assert!(
                        (q / quad - 1.0).abs() < 1e-9,
                        "{m}: quadrature {q} vs gram {quad}"
                    );
                }
            }
        }
    }

    /// The Hamiltonian test finds where `Re Y = 0`: `(s − 1)/(s + 1)` at
    /// `ω = 1`, and nothing for the positive-real `(s + 1)/(s + 2)`.
    #[test]
    fn the_hamiltonian_finds_the_crossings() {
        let all_pass = Realisation {
            a: vec![vec![-1.0]],
            b: vec![1.0],
            c: vec![-2.0],
            d: 1.0,
        };
        let w = all_pass.crossings(1e-8).unwrap();
        assert_eq!(w.len(), 1);
        assert!((w[0] - 1.0).abs() < 1e-12, "{w:?}");
        let pr = Realisation {
            a: vec![vec![-2.0]],
            b: vec![1.0],
            c: vec![-1.0],
            d: 1.0,
        };
        assert_eq!(pr.crossings(1e-8).unwrap(), Vec::<f64>::new());
        // D = 0 is outside the test
        assert!(Realisation { d: 0.0, ..pr }.crossings(1e-8).is_none());
    }
}
