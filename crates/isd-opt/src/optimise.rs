//! Certified global minimisation of the r.m.s. measures over a box of
//! design parameters, with measure constraints.
//!
//! The squared measures are exact rational functions `N/D` of the
//! variables (isd-tf derives them after mapping each element's interval
//! to `u ∈ [0, 1]`, from its lower bound, so nothing is expanded in badly
//! scaled units and every shift to a sub-box is nonnegative). Measures of different H2
//! denominators (the Wk-weighted comfort beside the plain measures) are
//! brought to the product of the denominators, constraints `N/D ≤ L²` to
//! the polynomials `L²·D − N ≥ 0`. The minimum is then bounded from below
//! by branch and bound with Bernstein enclosures ([`crate::branch`]); the
//! best design is found by projected Newton steps on the exact rational
//! function from a coarse grid and from every box centre that improves it.

use crate::branch::{Incumbent, Search};

mod robust;
use faer::Mat;
use faer::prelude::Solve;
use isd_tf::{
    Element, Measure, MultiPoly, Network, QuarterCar, Rational, Ring, Road, Unbounded, Vehicle,
};
pub use robust::{Payload, RobustOptimum, WorstCase};

/// A free element: `value = min + width·u` for `u ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Free {
    /// Which leaf of the network.
    leaf: usize,
    /// Its lower bound.
    min: f64,
    /// Its interval's width.
    width: f64,
}

/// A network element (leaf) free within `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Which leaf of the design's network (depth-first index, see
    /// [`Network::leaf_paths`]).
    pub leaf: usize,
    /// Lower bound (SI units).
    pub min: f64,
    /// Upper bound (SI units).
    pub max: f64,
}

/// What is minimised.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// One r.m.s. measure, in its SI unit.
    Measure(Measure),
    /// `Σ wᵢ (Jᵢ / Jᵢ,ref)²`: squared measures normalised by reference
    /// values (the passive design's), dimensionless. Squares keep the
    /// objective an exact rational function.
    Weighted(Vec<WeightedTerm>),
}

/// One term of a weighted objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightedTerm {
    /// The measure.
    pub measure: Measure,
    /// Its weight (> 0).
    pub weight: f64,
    /// The value it is normalised by (> 0, SI units).
    pub reference: f64,
}

impl Objective {
    /// The measures it involves.
    pub fn measures(&self) -> Vec<Measure> {
        match self {
            Objective::Measure(m) => vec![*m],
            Objective::Weighted(terms) => terms.iter().map(|t| t.measure).collect(),
        }
    }

    /// Its name: the measure's, or `w·name + …` for a weighted sum.
    pub fn name(&self) -> String {
        match self {
            Objective::Measure(m) => m.name().to_string(),
            Objective::Weighted(terms) => terms
                .iter()
                .map(|t| {
                    // as written, with an exponent where `{}` would spell
                    // hundreds of digits (a weight of 1e-300)
                    let w = t.weight;
                    match w.abs() {
                        a if a == 0.0 || (1e-5..1e16).contains(&a) => {
                            format!("{w}*{}", t.measure.name())
                        }
                        _ => format!("{w:e}*{}", t.measure.name()),
                    }
                })
                .collect::<Vec<_>>()
                .join("+"),
        }
    }

    /// Objective value from the squared rational value `f`.
    fn of_squared(&self, f: f64) -> f64 {
        match self {
            Objective::Measure(_) => f.max(0.0).sqrt(),
            Objective::Weighted(_) => f,
        }
    }

    /// The objective from the measures of a design.
    pub fn value(&self, rms: &dyn Fn(Measure) -> Result<f64, Unbounded>) -> Result<f64, Unbounded> {
        match self {
            Objective::Measure(m) => rms(*m),
            Objective::Weighted(terms) => terms.iter().try_fold(0.0, |acc, t| {
                let j = rms(t.measure)? / t.reference;
                Ok(acc + t.weight * j * j)
            }),
        }
    }
}

/// `measure ≤ limit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constraint {
    /// The constrained measure.
    pub measure: Measure,
    /// Its largest allowed value (SI units).
    pub limit: f64,
}

/// A certified optimisation problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The design: values of every element that is not a variable.
    pub base: Network,
    /// The random road of the r.m.s. measures.
    pub road: Road,
    /// The free parameters; one with `min == max` is fixed there.
    pub variables: Vec<Variable>,
    /// What is minimised.
    pub objective: Objective,
    /// Constraints on other (or the same) measures.
    pub constraints: Vec<Constraint>,
}

/// How hard to try.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Stop once `(value − bound)/value` is at most this.
    pub tolerance: f64,
    /// Most boxes the branch and bound may bound: a count, so the result is
    /// the same on any machine; a search it stops reports the bound reached.
    pub max_boxes: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-6,
            max_boxes: 200_000,
        }
    }
}

/// The optimum found and its certificate.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The objective at [`Optimum::design`], from the numeric closed form.
    pub value: f64,
    /// Verified lower bound of the objective over the feasible set;
    /// `None` when no bound could be verified.
    pub lower_bound: Option<f64>,
    /// `(value − lower_bound) / value`.
    pub gap: Option<f64>,
    /// The design.
    pub design: Network,
    /// `true` when the lower bound was verified: no design within the
    /// bounds that meets the constraints is better than `lower_bound`
    /// (Bernstein enclosures of the exact rational functions, every
    /// rounding accounted for).
    pub certified: bool,
    /// `false` when the box budget ran out before the gap reached the
    /// tolerance: the bound holds, but is looser than asked.
    pub converged: bool,
    /// Boxes the branch and bound bounded (0 when nothing was free).
    pub boxes: usize,
    /// Where the bound is weakest when the search did not converge: the
    /// free elements there, as (path in the spec's syntax, value in SI).
    pub weakest: Vec<(String, f64)>,
    /// Value of each constraint's measure at the design.
    pub constraint_values: Vec<f64>,
    /// For a robust optimum ([`Problem::solve_robust`]): where the design's
    /// worst case over the payload is.
    pub worst_case: Option<WorstCase>,
}

/// Why a problem cannot be optimised.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptError {
    /// Bad variable bounds.
    #[error("{0}")]
    Variables(String),
    /// A measure is infinite (or cannot be computed in double precision)
    /// throughout, or at the centre of, the box.
    #[error(
        "{measure} {is} for these bounds: {reason}{hint}",
        measure = .measure.name(),
        is = if .reason.is_infinite() { "is unbounded" } else { "cannot be computed" },
        hint = hint(*.measure, *.reason)
    )]
    Unbounded {
        /// The measure.
        measure: Measure,
        /// Why.
        reason: Unbounded,
    },
    /// The passive reference of weights or `passive` limits is unbounded.
    #[error(
        "{measure} of the reference (the design without its inerters, or --reference) is unbounded: {reason}; give \
         the limit as a value, weights over bounded measures, or another reference design (--reference NAME)",
        measure = .measure.name()
    )]
    PassiveUnbounded {
        /// The measure.
        measure: Measure,
        /// Why.
        reason: Unbounded,
    },
    /// The exact rational functions overflow floating point for these bounds.
    #[error("the exact rational functions overflow floating point for these bounds: narrow them")]
    Overflow,
    /// The constraints cannot be met: certified, every box was shown to
    /// violate one.
    #[error(
        "no design within the bounds meets the constraints (certified: throughout the bounds some \
         constraint is exceeded)"
    )]
    Infeasible,
    /// The constraints were not shown impossible, but no design meeting
    /// them was found within the box budget.
    #[error("no design meeting the constraints was found (best lower bound {0:.6e})")]
    NoFeasibleDesign(f64),
    /// The exact rational functions and the numeric closed form disagree at
    /// the design found (or the numeric one has no value there): near an
    /// element value where the model changes — an element in series near,
    /// not at, 0 — floating point resolves neither, and no bound is given.
    #[error(
        "the exact rational functions and the numeric closed form disagree at the design found ({measure}: \
         {rational:.6e} against {numeric}): the bounds reach where double precision cannot resolve the model \
         (an element in series near 0: modes decades apart); raise that element's lower bound, or start it at \
         exactly 0 (the design without its branch)",
        measure = .measure.name(),
        numeric = .numeric.map_or("no value".to_string(), |x| format!("{x:.6e}"))
    )]
    Unresolved {
        /// The measure.
        measure: Measure,
        /// Its value from the rational functions.
        rational: f64,
        /// Its value from the numeric closed form, if it has one.
        numeric: Option<f64>,
    },
    /// Robust to payload: every design found met the constraints at the
    /// masses tried but not throughout the payload, for as many rounds as
    /// the exchange may take.
    #[error(
        "no design was found that meets the constraints over the whole payload: each design found in {0} rounds \
         met them at the masses tried but not between them (widen the limits or narrow the payload)"
    )]
    NotRobust(usize),
}

/// A finite alternative for an unbounded measure.
fn hint(measure: Measure, reason: Unbounded) -> &'static str {
    match (measure, reason) {
        (Measure::Comfort, Unbounded::DirectFeedthrough) => {
            " (with tyre damping, an inerter passes road velocity straight to body acceleration, whose white-noise \
             r.m.s. is then infinite); optimise comfort_iso2631 (ISO 2631-1 weighted, finite), tyre_load or travel instead, or set the tyre damping to 0"
        }
        _ => "",
    }
}

impl Problem {
    /// The design at scaled point `t`.
    fn design_at(&self, base: &Network, free: &[Free], t: &[f64]) -> Network {
        let mut d = base.clone();
        for (f, &ti) in free.iter().zip(t) {
            d.set_leaf(f.leaf, f.min + f.width * ti);
        }
        d
    }

    /// The r.m.s. measures of a design, numerically.
    fn rms(&self, design: &Network) -> impl Fn(Measure) -> Result<f64, Unbounded> + use<> {
        let car = QuarterCar::new(&self.vehicle, &design.admittance());
        let road = self.road;
        move |m| car.rms(m, &road)
    }

    /// Splits the variables into the fixed (folded into the base) and the free.
    fn split(&self) -> Result<(Network, Vec<Free>), OptError> {
        let mut base = self.base.clone();
        let mut free = Vec::new();
        let paths = self.base.leaf_paths();
        for (i, v) in self.variables.iter().enumerate() {
            let Some(name) = paths.get(v.leaf) else {
                return Err(OptError::Variables(format!(
                    "the network has no element {} (it has {})",
                    v.leaf,
                    paths.len()
                )));
            };
            if self.variables[..i].iter().any(|w| w.leaf == v.leaf) {
                return Err(OptError::Variables(format!("{name} is given twice")));
            }
            if !(v.min.is_finite() && v.max.is_finite() && v.min >= 0.0 && v.max >= v.min) {
                return Err(OptError::Variables(format!(
                    "{name}: bounds must satisfy 0 ≤ MIN ≤ MAX (got {}:{})",
                    v.min, v.max
                )));
            }
            if v.min == v.max {
                base.set_leaf(v.leaf, v.min);
            } else {
                free.push(Free {
                    leaf: v.leaf,
                    min: v.min,
                    width: v.max - v.min,
                });
            }
        }
        Ok((base, free))
    }

    /// Minimises the objective: a design, its value, and a verified lower
    /// bound of the objective over every design within the bounds that
    /// meets the constraints.
    ///
    /// An element in a series chain free from 0 splits the box: at 0 the
    /// chain carries no force and the network is another one, where a
    /// measure may jump (comfort under a tyre damper, as a spring–inerter
    /// branch's resonance runs off to infinite frequency). The face where
    /// it is 0 is solved as that network, the rest over its closure (the
    /// rational functions are continuous to the face: their limit), and the
    /// better design is taken with the lesser of the two bounds.
    pub fn solve(&self, options: &Options) -> Result<Optimum, OptError> {
        self.check_faces()?;
        self.split_faces(0, options.tolerance, &|p| p.solve_closure(options), |o| o)
    }

    /// `Err` when a spring and an inerter of one series chain are both free
    /// from 0: at their common corner the measures have no limit (it
    /// depends on the ratio of the two, which places the branch's undamped
    /// resonance √(k/b) anywhere), so no bound near it holds anything. (A
    /// damper in the chain bounds its admittance by its value: those
    /// corners have the branchless design as their limit.)
    pub(crate) fn check_faces(&self) -> Result<(), OptError> {
        let (paths, kinds) = (self.base.leaf_paths(), self.base.elements());
        let from_zero: Vec<(usize, usize)> = self
            .variables
            .iter()
            .filter(|v| v.min == 0.0 && v.max > 0.0)
            .filter_map(|v| self.base.series_chain(v.leaf).map(|c| (c, v.leaf)))
            .collect();
        let kind = |l: usize| kinds.get(l).map(|e| e.0);
        let resonant = |a: usize, b: usize| {
            matches!(
                (kind(a), kind(b)),
                (Some(Element::Spring), Some(Element::Inerter))
                    | (Some(Element::Inerter), Some(Element::Spring))
            )
        };
        for (k, &(chain, a)) in from_zero.iter().enumerate() {
            if let Some(&(_, b)) = from_zero[k + 1..]
                .iter()
                .find(|&&(c, b)| c == chain && resonant(a, b))
            {
                let name = |l: usize| paths.get(l).cloned().unwrap_or_default();
                return Err(OptError::Variables(format!(
                    "{} and {} (a spring and an inerter of one series chain) are both free from 0: where \
                     both are 0 the measures have no limit (it depends on how the corner is approached, which \
                     places the branch's undamped resonance), so nothing near it can be certified; start one \
                     of them above 0",
                    name(a),
                    name(b)
                )));
            }
        }
        Ok(())
    }

    /// Solves with `solve` the box split at the faces of the variables from
    /// `from` on (see [`Problem::solve`]), `optimum` the optimum within a
    /// result.
    pub(crate) fn split_faces<T>(
        &self,
        from: usize,
        tolerance: f64,
        solve: &dyn Fn(&Problem) -> Result<T, OptError>,
        optimum: fn(&mut T) -> &mut Optimum,
    ) -> Result<T, OptError> {
        let opens = |v: &Variable| v.min == 0.0 && v.max > 0.0 && self.base.in_series(v.leaf);
        let Some(i) = (from..self.variables.len()).find(|&i| opens(&self.variables[i])) else {
            return solve(self);
        };
        let closure = self.split_faces(i + 1, tolerance, solve, optimum);
        let mut face = self.clone();
        let v = face.variables.remove(i);
        face.base.set_leaf(v.leaf, 0.0);
        let face = face.split_faces(i, tolerance, solve, optimum);
        better_of(closure, face, v.leaf, tolerance, optimum)
    }

    /// Minimises over the box's closure.
    fn solve_closure(&self, options: &Options) -> Result<Optimum, OptError> {
        let (base, free) = self.split()?;
        let needed: Vec<Measure> = self
            .objective
            .measures()
            .into_iter()
            .chain(self.constraints.iter().map(|c| c.measure))
            .collect();
        let centre = self.design_at(&base, &free, &vec![0.5; free.len()]);
        let rms = self.rms(&centre);
        for &m in &needed {
            rms(m).map_err(|reason| OptError::Unbounded { measure: m, reason })?;
        }
        if free.is_empty() {
            return self.evaluate_fixed(&centre);
        }
        let n = free.len();
        let (p, d, constraints) = self.rational_functions(&base, &free)?;
        // Designs are taken only from the slightly smaller set of the limits
        // less a relative [`inside`]: the rational functions (expanded in
        // floating point) and the numeric closed form agree to ~1e-12 for
        // the plain measures and ~5e-8 for the degree-11 Wk-weighted
        // comfort, so a design on a constraint's boundary in one is never
        // beyond it in the other. The bound uses the limits themselves.
        let within = |shrink: &[f64]| -> Vec<MultiPoly> {
            self.constraints
                .iter()
                .zip(&constraints)
                .zip(shrink)
                .map(|((c, Rational { num, den }), shrink)| {
                    let limit = c.limit * shrink;
                    den.clone() * &MultiPoly::constant(limit * limit) - num.clone()
                })
                .collect()
        };
        let inside: Vec<f64> = self
            .constraints
            .iter()
            .map(|c| 1.0 - inside(c.measure))
            .collect();
        let (g, inner) = (within(&vec![1.0; inside.len()]), within(&inside));
        let k = g.len();
        let Some((p, d, mut g, f_scale)) = normalise(p, d, [g, inner].concat(), n) else {
            return Err(OptError::Overflow);
        };
        let finite = |q: &MultiPoly| q.terms().all(|(_, c)| c.is_finite());
        if !(finite(&p) && finite(&d) && g.iter().all(finite)) {
            return Err(OptError::Overflow);
        }
        let inner = g.split_off(k);

        // The incumbent from a coarse grid, polished; then the bound.
        let local = Local::new(n, &p, &d, &inner);
        let mut best = Best {
            local: &local,
            point: None,
        };
        for start in local.grid_starts(n) {
            best.polish(&start);
        }
        let lambda = best
            .point
            .as_ref()
            .map_or_else(Vec::new, |(t, _)| local.multipliers(t));
        let search = Search::new(n, &p, &d, &g).with_multipliers(&p, &d, &g, &lambda);
        let outcome = search.run(options.tolerance, options.max_boxes, &mut best);
        let Some((t, f)) = best.point else {
            return Err(if outcome.lower_bound == f64::INFINITY {
                OptError::Infeasible
            } else {
                OptError::NoFeasibleDesign(self.objective.of_squared(outcome.lower_bound * f_scale))
            });
        };
        let design = self.design_at(&base, &free, &t);
        let rms = self.rms(&design);
        let numeric =
            |m: Measure| rms(m).map_err(|reason| OptError::Unbounded { measure: m, reason });
        let value = self
            .objective
            .value(&rms)
            .map_err(|reason| OptError::Unbounded {
                measure: needed[0],
                reason,
            });
        let constraint_values: Vec<f64> = self
            .constraints
            .iter()
            .map(|c| rms(c.measure).unwrap_or(f64::INFINITY))
            .collect();
        // (A design on a face where an element in series is 0 is another
        // network, the rational functions' limit there: `split_faces`
        // drops it and solves the face apart.)
        let on_face = free
            .iter()
            .zip(&t)
            .any(|(f, &x)| f.min == 0.0 && x == 0.0 && self.base.in_series(f.leaf));
        // The bound is of the rational functions, the values of the numeric
        // closed form: the two must agree at the design, to their rounding
        // (near an element value where the model changes — an element in
        // series near, not at, 0 — floating point resolves neither).
        let car = QuarterCar::new(&self.vehicle, &design.admittance());
        let bound = |measures: &[Measure]| {
            measures
                .iter()
                .map(|&m| {
                    car.rms_with_error_bound(m, &self.road)
                        .map_or(f64::INFINITY, |b| b.1)
                })
                .fold(0.0, f64::max)
        };
        let agree = |m: Measure, bound: f64, rational: f64, numeric: &Result<f64, OptError>| {
            match numeric {
                Ok(x) if (x - rational).abs() <= DISAGREE.max(10.0 * bound) * x.abs() => Ok(()),
                x => Err(OptError::Unresolved {
                    measure: m,
                    rational,
                    numeric: x.as_ref().ok().copied(),
                }),
            }
        };
        if !on_face {
            let objective = self.objective.measures();
            agree(
                needed[0],
                bound(&objective),
                self.objective.of_squared(f * f_scale),
                &value,
            )?;
            for ((c, r), &x) in self
                .constraints
                .iter()
                .zip(&constraints)
                .zip(&constraint_values)
            {
                let rational = (r.num.eval(&t) / r.den.eval(&t)).max(0.0).sqrt();
                agree(
                    c.measure,
                    bound(&[c.measure]),
                    rational,
                    &numeric(c.measure),
                )?;
                // The rational functions' sign, not only their value, must
                // hold: where their digits are lost the design may be taken
                // for feasible.
                if x > c.limit * (1.0 + DISAGREE) {
                    return Err(OptError::Unresolved {
                        measure: c.measure,
                        rational: c.limit,
                        numeric: Some(x),
                    });
                }
            }
        }
        let value = value?;
        let lower_bound = self
            .objective
            .of_squared(outcome.lower_bound.max(0.0) * f_scale)
            .min(value);
        let weakest = if outcome.converged {
            Vec::new()
        } else {
            let at = self.design_at(&base, &free, &outcome.weakest);
            let (paths, values) = (self.base.leaf_paths(), at.elements());
            free.iter()
                .map(|f| (paths[f.leaf].clone(), values[f.leaf].1))
                .collect()
        };
        Ok(Optimum {
            value,
            lower_bound: Some(lower_bound),
            gap: Some(if value != 0.0 {
                (value - lower_bound) / value.abs()
            } else {
                0.0
            }),
            design,
            certified: true,
            converged: outcome.converged,
            boxes: outcome.boxes,
            weakest,
            constraint_values,
            worst_case: None,
        })
    }

    /// The problem as polynomials in `u ∈ [0, 1]ⁿ`: the squared objective
    /// `p/d` (over the product of the distinct H2 denominators of its
    /// measures) and each constraint's squared measure `N/D` (signed so
    /// that `D` is positive at the centre of the box; the constraint is
    /// `L²·D − N ≥ 0`).
    fn rational_functions(
        &self,
        base: &Network,
        free: &[Free],
    ) -> Result<(MultiPoly, MultiPoly, Vec<Rational>), OptError> {
        let scaled: Vec<(usize, f64, f64)> =
            free.iter().map(|f| (f.leaf, f.min, f.width)).collect();
        let sym = QuarterCar::with_ring(&self.vehicle, &base.symbolic_admittance(&scaled));
        self.rationals_of(&sym, free.len())
    }

    /// [`Problem::rational_functions`] of a quarter car whose coefficients
    /// are polynomials in `n` variables of `[0, 1]` (free elements, or a
    /// payload's masses).
    pub(crate) fn rationals_of(
        &self,
        sym: &QuarterCar<MultiPoly>,
        n: usize,
    ) -> Result<(MultiPoly, MultiPoly, Vec<Rational>), OptError> {
        let rational = |m: Measure| {
            sym.squared_rms_rational(m, &self.road)
                .map_err(|reason| OptError::Unbounded { measure: m, reason })
        };
        // Σ wᵢ Nᵢ/Dᵢ, the terms of one denominator summed first.
        let mut groups: Vec<(MultiPoly, MultiPoly)> = Vec::new();
        let terms: Vec<(Measure, f64)> = match &self.objective {
            Objective::Measure(m) => vec![(*m, 1.0)],
            Objective::Weighted(terms) => terms
                .iter()
                .map(|t| (t.measure, t.weight / (t.reference * t.reference)))
                .collect(),
        };
        for (m, w) in terms {
            let Rational { num, den } = rational(m)?;
            let num = num * &MultiPoly::constant(w);
            match groups.iter_mut().find(|(d, _)| *d == den) {
                Some((_, sum)) => *sum = std::mem::take(sum) + &num,
                None => groups.push((den, num)),
            }
        }
        let mut p = MultiPoly::zero();
        let mut d = MultiPoly::constant(1.0);
        for (k, (_, num)) in groups.iter().enumerate() {
            let others = groups
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .fold(num.clone(), |acc, (_, (den, _))| acc * den);
            p = p + &others;
        }
        for (den, _) in &groups {
            d = d * den;
        }
        // Cancel a common monomial factor exactly (a factor uᵢ is a zero
        // of both at a bound, where no box could be bounded otherwise).
        let common = p.monomial_gcd(&d);
        let (p, d) = (p.div_monomial(&common), d.div_monomial(&common));
        let mid = vec![0.5; n];
        let g = self
            .constraints
            .iter()
            .map(|c| {
                let Rational { num, den } = rational(c.measure)?;
                // (the common monomial cancelled as the objective's is: a
                // constraint would otherwise be 0 = 0 along the face)
                let common = num.monomial_gcd(&den);
                let (num, den) = (num.div_monomial(&common), den.div_monomial(&common));
                let sign = MultiPoly::constant(if den.eval(&mid) < 0.0 { -1.0 } else { 1.0 });
                Ok(Rational {
                    num: num * &sign,
                    den: den * &sign,
                })
            })
            .collect::<Result<_, OptError>>()?;
        Ok((p, d, g))
    }

    /// Nothing free: the design is the answer, exactly.
    fn evaluate_fixed(&self, design: &Network) -> Result<Optimum, OptError> {
        let rms = self.rms(design);
        let value = self
            .objective
            .value(&rms)
            .map_err(|reason| OptError::Unbounded {
                measure: self.objective.measures()[0],
                reason,
            })?;
        let constraint_values: Vec<f64> = self
            .constraints
            .iter()
            .map(|c| rms(c.measure).unwrap_or(f64::INFINITY))
            .collect();
        if self
            .constraints
            .iter()
            .zip(&constraint_values)
            .any(|(c, v)| *v > c.limit)
        {
            return Err(OptError::Infeasible);
        }
        Ok(Optimum {
            value,
            lower_bound: Some(value),
            gap: Some(0.0),
            design: design.clone(),
            certified: true,
            converged: true,
            boxes: 0,
            weakest: Vec::new(),
            constraint_values,
            worst_case: None,
        })
    }
}

/// Relative disagreement between the rational functions and the numeric
/// closed form beyond which a design is unresolved ([`OptError::Unresolved`])
/// where the numeric one's own error bound is smaller: the Wk-weighted
/// comfort's agree to about 5e-8.
const DISAGREE: f64 = 1e-6;

/// What one part of a split box says: its lower bound (infinite where it
/// is certified infeasible, or on a face where a measure is infinite) and
/// its result, when it has a design; its box count, whether its bound is
/// certified, and where it is weakest.
struct Part<T> {
    lower_bound: Option<f64>,
    result: Option<T>,
    boxes: usize,
    certified: bool,
    /// Where its bound is weakest (free elements and values), when its
    /// search did not converge.
    weakest: Vec<(String, f64)>,
}

impl<T> Part<T> {
    fn of(
        result: Result<T, OptError>,
        face: bool,
        optimum: fn(&mut T) -> &mut Optimum,
    ) -> Result<Self, OptError> {
        let none = |lower_bound: f64| Part {
            lower_bound: Some(lower_bound),
            result: None,
            boxes: 0,
            certified: true,
            weakest: Vec::new(),
        };
        match result {
            Ok(mut r) => {
                let o = optimum(&mut r);
                Ok(Part {
                    lower_bound: o.lower_bound,
                    boxes: o.boxes,
                    certified: o.certified,
                    weakest: o.weakest.clone(),
                    result: Some(r),
                })
            }
            Err(OptError::Infeasible) => Ok(none(f64::INFINITY)),
            Err(OptError::NoFeasibleDesign(lower_bound)) => Ok(none(lower_bound)),
            Err(OptError::Unbounded { reason, .. }) if face && reason.is_infinite() => {
                Ok(none(f64::INFINITY))
            }
            Err(e) => Err(e),
        }
    }
}

/// The better of a box's closure and its face where leaf `leaf` is 0. A
/// design of the closure on that face is a limit, not that face's design
/// (its network is the face's own, solved apart), so it is not taken.
fn better_of<T>(
    closure: Result<T, OptError>,
    face: Result<T, OptError>,
    leaf: usize,
    tolerance: f64,
    optimum: fn(&mut T) -> &mut Optimum,
) -> Result<T, OptError> {
    let mut closure = Part::of(closure, false, optimum)?;
    let face = Part::of(face, true, optimum)?;
    let on_face = |r: &mut T| {
        let e = optimum(r).design.elements();
        e.get(leaf).is_some_and(|e| e.1 == 0.0)
    };
    if let Some(r) = closure.result.as_mut() {
        if on_face(r) {
            // (its best is the face's limit: there, if anywhere, its bound
            // is weakest)
            if closure.weakest.is_empty() {
                let paths = optimum(r).design.leaf_paths();
                closure.weakest = vec![(paths.get(leaf).cloned().unwrap_or_default(), 0.0)];
            }
            closure.result = None;
        }
    }
    let lower_bound = closure
        .lower_bound
        .zip(face.lower_bound)
        .map(|(a, b)| a.min(b));
    let (boxes, certified) = (
        closure.boxes + face.boxes,
        closure.certified && face.certified,
    );
    let mut best: Option<T> = None;
    for mut r in [closure.result, face.result].into_iter().flatten() {
        let better = match best.as_mut() {
            None => true,
            Some(b) => optimum(&mut r).value < optimum(b).value,
        };
        if better {
            best = Some(r);
        }
    }
    let Some(mut r) = best else {
        return Err(match lower_bound {
            Some(b) if b == f64::INFINITY => OptError::Infeasible,
            b => OptError::NoFeasibleDesign(b.unwrap_or(f64::NEG_INFINITY)),
        });
    };
    let o = optimum(&mut r);
    o.lower_bound = lower_bound;
    o.gap = lower_bound.map(|b| {
        if o.value != 0.0 {
            (o.value - b) / o.value.abs()
        } else {
            0.0
        }
    });
    o.converged = o.gap.is_some_and(|g| g <= tolerance);
    // Not converged: where the part that holds the bound down is weakest.
    o.weakest = if o.converged {
        Vec::new()
    } else if closure.lower_bound <= face.lower_bound {
        closure.weakest
    } else {
        face.weakest
    };
    (o.boxes, o.certified) = (boxes, certified);
    Ok(r)
}

/// Scales `p/d` and the constraints `g ≥ 0`: `d` to unit
/// coefficients and positive at the centre of the box, `p/d` of unit size
/// there (the factor is returned: bounds of the scaled ratio times it are
/// bounds of `p/d`), each `g` to unit coefficients (each already signed
/// by its own denominator, so never by `d`'s). `None` when `d` has no
/// finite nonzero coefficient.
fn normalise(
    p: MultiPoly,
    d: MultiPoly,
    g: Vec<MultiPoly>,
    n: usize,
) -> Option<(MultiPoly, MultiPoly, Vec<MultiPoly>, f64)> {
    let mid = vec![0.5; n];
    let sd = denominator_scale(&d, &mid)?;
    let ratio = p.eval(&mid) / d.eval(&mid);
    let scale = if ratio > 0.0 && ratio.is_finite() {
        ratio
    } else {
        1.0
    };
    Some((
        p * &MultiPoly::constant(1.0 / (sd * scale)),
        d * &MultiPoly::constant(1.0 / sd),
        g.into_iter().map(unit_coefficients).collect(),
        scale,
    ))
}

/// The factor that brings `d` to unit coefficients, positive at `mid`:
/// its largest coefficient's size, signed as `d(mid)`; `None` when `d` has
/// no finite nonzero coefficient.
fn denominator_scale(d: &MultiPoly, mid: &[f64]) -> Option<f64> {
    let sign = if d.eval(mid) < 0.0 { -1.0 } else { 1.0 };
    let sd = sign * d.max_abs_coeff();
    (sd.is_finite() && sd != 0.0).then_some(sd)
}

/// A constraint `g ≥ 0` scaled to unit coefficients (by a positive factor,
/// so the constraint is the same).
fn unit_coefficients(g: MultiPoly) -> MultiPoly {
    let s = g.max_abs_coeff().max(f64::MIN_POSITIVE);
    g * &MultiPoly::constant(1.0 / s)
}

/// Local refinement on the exact scaled rational function `p/d` over the
/// box, keeping the constraints `g ≥ 0`.
struct Local<'a> {
    p: &'a MultiPoly,
    d: &'a MultiPoly,
    g: &'a [MultiPoly],
    dp: Vec<MultiPoly>,
    dd: Vec<MultiPoly>,
    /// `dg[j][i]`: derivative of constraint `j` in variable `i`.
    dg: Vec<Vec<MultiPoly>>,
}

/// Slack allowed on a normalised constraint (its coefficients are of unit size).
const FEASIBILITY: f64 = 1e-13;

/// Relative margin inside a constraint's limit for the designs reported:
/// ten times the rational functions' disagreement with the closed form
/// (1e-12 for the plain measures, 5e-8 for ISO 2631 comfort), so that an
/// optimum on the constraint is its KKT point to about that.
fn inside(m: Measure) -> f64 {
    match m {
        Measure::ComfortIso2631 => 1e-7,
        _ => 1e-11,
    }
}

/// A normalised constraint this close to 0 is held as an equality by the
/// polish (its working set), with the others met as inequalities.
const ACTIVE: f64 = 1e-9;

impl<'a> Local<'a> {
    fn new(n: usize, p: &'a MultiPoly, d: &'a MultiPoly, g: &'a [MultiPoly]) -> Self {
        Local {
            p,
            d,
            g,
            dp: (0..n).map(|i| p.partial(i)).collect(),
            dd: (0..n).map(|i| d.partial(i)).collect(),
            dg: g
                .iter()
                .map(|g| (0..n).map(|i| g.partial(i)).collect())
                .collect(),
        }
    }

    /// `p/d`, or `+∞` where `d ≤ 0` (there the quarter car is not
    /// asymptotically stable and `p/d` is not its measure).
    fn f(&self, t: &[f64]) -> f64 {
        let d = self.d.eval(t);
        if d > 0.0 {
            self.p.eval(t) / d
        } else {
            f64::INFINITY
        }
    }

    /// Karush–Kuhn–Tucker multipliers at `t`: `∇f = Σ λⱼ ∇gⱼ` over the
    /// active constraints, in least squares over the coordinates not held
    /// at a bound, clipped at 0 (0 for inactive constraints).
    fn multipliers(&self, t: &[f64]) -> Vec<f64> {
        let n = t.len();
        let active: Vec<usize> = (0..self.g.len())
            .filter(|&j| self.g[j].eval(t) <= 1e-7)
            .collect();
        let mut lambda = vec![0.0; self.g.len()];
        let interior: Vec<usize> = (0..n).filter(|&i| t[i] > 0.0 && t[i] < 1.0).collect();
        if active.is_empty() || interior.is_empty() {
            return lambda;
        }
        let mut grad = vec![0.0; n];
        self.gradient(t, &mut grad);
        let a = Mat::<f64>::from_fn(interior.len(), active.len(), |r, c| {
            self.dg[active[c]][interior[r]].eval(t)
        });
        let b = Mat::<f64>::from_fn(interior.len(), 1, |r, _| grad[interior[r]]);
        let normal = a.transpose() * &a;
        let rhs = a.transpose() * &b;
        let scale = (0..active.len())
            .map(|k| normal[(k, k)])
            .fold(0.0, f64::max);
        let damped = Mat::<f64>::from_fn(active.len(), active.len(), |r, c| {
            normal[(r, c)] + if r == c { 1e-12 * scale } else { 0.0 }
        });
        if let Ok(llt) = damped.llt(faer::Side::Lower) {
            let x = llt.solve(&rhs);
            for (k, &j) in active.iter().enumerate() {
                lambda[j] = x[(k, 0)].max(0.0);
            }
        }
        lambda
    }

    fn feasible(&self, t: &[f64]) -> bool {
        self.g.iter().all(|g| g.eval(t) >= -FEASIBILITY)
    }

    /// The most violated constraint's value and index (`None` without constraints).
    fn worst(&self, t: &[f64]) -> Option<(f64, usize)> {
        self.g
            .iter()
            .enumerate()
            .map(|(j, g)| (g.eval(t), j))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// From an infeasible point, projected gradient ascent on the most
    /// violated constraint until every constraint holds; `None` if stuck.
    fn restore(&self, start: &[f64]) -> Option<Vec<f64>> {
        let mut t: Vec<f64> = start.iter().map(|x| x.clamp(0.0, 1.0)).collect();
        for _ in 0..200 {
            let (v, j) = self.worst(&t)?;
            if v >= -FEASIBILITY {
                return Some(t);
            }
            let grad: Vec<f64> = self.dg[j].iter().map(|q| q.eval(&t)).collect();
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if norm == 0.0 {
                return None;
            }
            // Newton-like step to the constraint's zero, halved until the worst violation shrinks.
            let mut alpha = (-v / (norm * norm)).min(1.0 / norm);
            loop {
                let trial: Vec<f64> = t
                    .iter()
                    .zip(&grad)
                    .map(|(x, g)| (x + alpha * g).clamp(0.0, 1.0))
                    .collect();
                if self.worst(&trial).is_some_and(|(w, _)| w > v) {
                    t = trial;
                    break;
                }
                alpha *= 0.5;
                if alpha * norm < 1e-15 {
                    return None;
                }
            }
        }
        None
    }

    fn gradient(&self, t: &[f64], out: &mut [f64]) {
        let (p, d) = (self.p.eval(t), self.d.eval(t));
        for (i, o) in out.iter_mut().enumerate() {
            let (dp, dd) = self
                .dp
                .get(i)
                .map_or((0.0, 0.0), |q| (q.eval(t), self.dd[i].eval(t)));
            *o = (dp * d - p * dd) / (d * d);
        }
    }

    /// About a thousand grid points over the box, the feasible best few.
    fn grid_starts(&self, n: usize) -> Vec<Vec<f64>> {
        let side = ((1000f64).powf(1.0 / n as f64).floor() as usize).max(3);
        let total = side.pow(n as u32);
        let mut scored: Vec<(f64, Vec<f64>)> = (0..total)
            .map(|mut k| {
                (0..n)
                    .map(|_| {
                        let i = k % side;
                        k /= side;
                        i as f64 / (side - 1) as f64
                    })
                    .collect::<Vec<f64>>()
            })
            .filter(|t| self.feasible(t))
            .map(|t| (self.f(&t), t))
            .filter(|(f, _)| f.is_finite())
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        scored.into_iter().take(3).map(|(_, t)| t).collect()
    }

    /// Projected Newton (Hessian by differences of the exact gradient,
    /// Levenberg damping), with backtracking that keeps the point feasible;
    /// an infeasible start is first restored; `None` when that fails.
    /// Constraints that block a full step, or lie within [`ACTIVE`] of 0,
    /// join a working set held as equalities (Newton on the Karush–Kuhn–
    /// Tucker system, the Lagrangian's Hessian), and leave it when their
    /// multiplier turns negative: an optimum on a constraint lands on its
    /// KKT point, not where the first blocked step stopped.
    fn polish(&self, start: &[f64]) -> Option<(Vec<f64>, f64)> {
        let n = start.len();
        let mut t: Vec<f64> = start.iter().map(|x| x.clamp(0.0, 1.0)).collect();
        if !self.feasible(&t) {
            t = self.restore(&t)?;
        }
        let mut f = self.f(&t);
        let (mut g, mut gp, mut gm) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut working: Vec<usize> = Vec::new();
        let mut lambda: Vec<f64> = Vec::new();
        let h = 1e-6;
        for _ in 0..100 {
            self.gradient(&t, &mut g);
            for (j, c) in self.g.iter().enumerate() {
                if c.eval(&t) <= ACTIVE && !working.contains(&j) {
                    working.push(j);
                    lambda.push(0.0);
                }
            }
            // Variables held at a bound the gradient pushes against.
            let free: Vec<usize> = (0..n)
                .filter(|&i| !((t[i] >= 1.0 && g[i] < 0.0) || (t[i] <= 0.0 && g[i] > 0.0)))
                .collect();
            if free.is_empty() {
                break;
            }
            let k = free.len();
            // The Lagrangian's Hessian f'' − Σ λⱼ gⱼ'' by differences.
            let mut hess = Mat::<f64>::zeros(k, k);
            for (a, &i) in free.iter().enumerate() {
                let (mut tp, mut tm) = (t.clone(), t.clone());
                tp[i] += h;
                tm[i] -= h;
                self.gradient(&tp, &mut gp);
                self.gradient(&tm, &mut gm);
                for (b, &j) in free.iter().enumerate() {
                    hess[(b, a)] = (gp[j] - gm[j]) / (2.0 * h);
                    for (&c, &l) in working.iter().zip(&lambda) {
                        let d = &self.dg[c][j];
                        hess[(b, a)] -= l * (d.eval(&tp) - d.eval(&tm)) / (2.0 * h);
                    }
                }
            }
            let scale = (0..k).map(|a| hess[(a, a)].abs()).fold(1e-300, f64::max);
            let (dir, multipliers) = match self.kkt_step(&t, &g, &free, &hess, scale, &working) {
                Some(step) => step,
                None => (
                    (0..k).map(|a| -g[free[a]]).collect(),
                    vec![0.0; working.len()],
                ),
            };
            let mut alpha = 1.0;
            let mut moved = false;
            let mut blocked = Vec::new();
            while alpha > 1e-14 {
                let mut trial = t.clone();
                for (a, &i) in free.iter().enumerate() {
                    trial[i] = (t[i] + alpha * dir[a]).clamp(0.0, 1.0);
                }
                let ft = self.f(&trial);
                // no constraint may fall below min(its value here, 0): the
                // slack FEASIBILITY (2e-11 of a measure, more than the
                // margin inside) is for the starts only
                let feasible = self.g.iter().all(|c| c.eval(&trial) >= c.eval(&t).min(0.0));
                if alpha == 1.0 && !feasible {
                    blocked = (0..self.g.len())
                        .filter(|&j| self.g[j].eval(&trial) < 0.0 && !working.contains(&j))
                        .collect();
                }
                if ft < f && feasible {
                    let change = trial
                        .iter()
                        .zip(&t)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    t = trial;
                    f = ft;
                    moved = change > 1e-15;
                    break;
                }
                alpha *= 0.5;
            }
            // A constraint whose multiplier is negative leaves the working set.
            let keep: Vec<bool> = multipliers.iter().map(|&l| l >= 0.0).collect();
            let left = keep.iter().any(|k| !k);
            let (mut w, mut l) = (Vec::new(), Vec::new());
            for ((&j, &m), keep) in working.iter().zip(&multipliers).zip(keep) {
                if keep {
                    w.push(j);
                    l.push(m);
                }
            }
            (working, lambda) = (w, l);
            let joined = !blocked.is_empty();
            for j in blocked {
                working.push(j);
                lambda.push(0.0);
            }
            if !moved && !joined && !left {
                break;
            }
        }
        Some((t, f))
    }

    /// The Newton step over `free` with the `working` constraints held as
    /// equalities (their linearisation reaching [`FEASIBILITY`] above 0, so
    /// that rounding leaves them met), and their multipliers:
    /// `[H Aᵀ; A 0][d; −λ] = [−∇f; ε − g]`, Levenberg-damped until it solves.
    fn kkt_step(
        &self,
        t: &[f64],
        grad: &[f64],
        free: &[usize],
        hess: &Mat<f64>,
        scale: f64,
        working: &[usize],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let (k, m) = (free.len(), working.len());
        let a = |r: usize, c: usize| self.dg[working[r]][free[c]].eval(t);
        let rhs = Mat::<f64>::from_fn(k + m, 1, |r, _| {
            if r < k {
                -grad[free[r]]
            } else {
                FEASIBILITY - self.g[working[r - k]].eval(t)
            }
        });
        for mu in [0.0, 1e-10, 1e-6, 1e-3, 1.0] {
            let system = Mat::<f64>::from_fn(k + m, k + m, |r, c| match (r < k, c < k) {
                (true, true) => {
                    0.5 * (hess[(r, c)] + hess[(c, r)]) + if r == c { mu * scale } else { 0.0 }
                }
                (true, false) => a(c - k, r),
                (false, true) => a(r - k, c),
                (false, false) => 0.0,
            });
            let x = if m == 0 {
                match system.llt(faer::Side::Lower) {
                    Ok(llt) => llt.solve(&rhs),
                    Err(_) => continue,
                }
            } else {
                system.partial_piv_lu().solve(&rhs)
            };
            let x: Vec<f64> = (0..k + m).map(|r| x[(r, 0)]).collect();
            if x.iter().all(|v| v.is_finite()) {
                // the second block is −λ
                return Some((x[..k].to_vec(), x[k..].iter().map(|l| -l).collect()));
            }
        }
        None
    }
}

/// The best feasible point known, improved by polishing from every box
/// centre that beats it.
struct Best<'a, 'l> {
    local: &'a Local<'l>,
    point: Option<(Vec<f64>, f64)>,
}

impl Best<'_, '_> {
    fn polish(&mut self, start: &[f64]) {
        if let Some((t, f)) = self.local.polish(start) {
            if self.point.as_ref().is_none_or(|(_, fb)| f < *fb) {
                self.point = Some((t, f));
            }
        }
    }
}

impl Incumbent for Best<'_, '_> {
    fn value(&self) -> f64 {
        self.point.as_ref().map_or(f64::INFINITY, |p| p.1)
    }

    fn offer(&mut self, t: &[f64]) {
        if self.local.feasible(t) && self.local.f(t) < self.value() {
            self.polish(t);
        }
    }
}
