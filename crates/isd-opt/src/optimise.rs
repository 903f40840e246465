//! Certified global minimisation of the r.m.s. measures over a box of
//! design parameters, with measure constraints.
//!
//! The squared measures are exact rational functions `N/D` of the
//! variables (isd-tf derives them after mapping each box to `t ∈ [-1, 1]`,
//! so nothing is expanded in badly scaled units). Their minimum is bounded
//! from below by the moment/SOS relaxation of [`crate::sos`], raised in
//! order until the bound meets the best design found; that design is the
//! relaxation's extracted minimiser (or the best of a coarse grid),
//! polished by projected Newton steps on the exact rational function.

use crate::bernstein::{self, Dense};
use crate::sos::{self, Relaxation, Status};

/// Most sub-boxes a verification may make.
const MAX_BOXES: usize = 1000;
use faer::Mat;
use faer::prelude::Solve;
use isd_tf::{Measure, MultiPoly, Network, QuarterCar, Rational, Ring, Road, Unbounded, Vehicle};

/// Free leaves as `(leaf, centre, half-width)`: `value = centre + half-width·t`.
type Free = Vec<(usize, f64, f64)>;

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
                .map(|t| format!("{}*{}", t.weight, t.measure.name()))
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
    /// Stop raising the relaxation order once `(value − bound)/value` is
    /// at most this.
    pub tolerance: f64,
    /// Orders tried above the lowest one.
    pub extra_orders: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-6,
            extra_orders: 2,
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
    /// bounds that meets the constraints is better than `lower_bound` (the
    /// verification recomputes the SOS identity from PSD-projected Gram
    /// matrices and bounds its residual, so it does not rest on the
    /// solver's accuracy claim; see [`Optimum::status`] for that).
    pub certified: bool,
    /// Clarabel's status on the relaxation that gave the bound.
    pub status: Status,
    /// Relaxation order of the bound (0 when nothing was free).
    pub order: usize,
    /// Interior-point iterations over all relaxations.
    pub iterations: u32,
    /// Value of each constraint's measure at the design.
    pub constraint_values: Vec<f64>,
}

/// Why a problem cannot be optimised.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptError {
    /// Bad variable bounds.
    #[error("{0}")]
    Variables(String),
    /// A measure is infinite throughout (or at the centre of) the box.
    #[error("{measure} is unbounded for these bounds: {reason}{hint}", measure = .measure.name(), hint = hint(*.measure, *.reason))]
    Unbounded {
        /// The measure.
        measure: Measure,
        /// Why.
        reason: Unbounded,
    },
    /// The passive reference of weights or `passive` limits is unbounded.
    #[error(
        "{measure} of the passive reference (the design without its inerters) is unbounded: {reason}; give the \
         limit as a value, or weights over bounded measures", measure = .measure.name()
    )]
    PassiveUnbounded {
        /// The measure.
        measure: Measure,
        /// Why.
        reason: Unbounded,
    },
    /// The common denominator of the measures cannot be certified
    /// positive on the box: somewhere inside, a measure is unbounded.
    #[error(
        "the measures cannot be shown bounded throughout the bounds (the H2 denominator is not certified \
         positive: the quarter car may lose asymptotic stability, or a measure grow without limit, inside \
         them, or the bounds span too many decades for the subdivision); {near}; keep the lower bounds of the \
         springs and of whatever damps the body (a damper, or an inerter in series with the only damper) \
         positive, and the intervals narrower, or exclude that design"
    )]
    UnboundedInBox {
        /// Where in the box the denominator comes closest to zero.
        near: Nearest,
    },
    /// A measure whose H2 denominator differs from the others' (the
    /// Wk-weighted comfort beside a plain measure) in one problem.
    #[error(
        "{measure} cannot yet be combined with measures of another H2 denominator in one problem \
         (comfort_iso2631 is weighted by the Wk filter, the others are not): optimise it alone, or \
         combine only comfort, tyre_load and travel", measure = .measure.name()
    )]
    MixedDenominators {
        /// The measure that does not share the denominator.
        measure: Measure,
    },
    /// The exact rational functions overflow floating point for these bounds.
    #[error("the exact rational functions overflow floating point for these bounds: narrow them")]
    Overflow,
    /// The constraints cannot be met (certified by Clarabel).
    #[error(
        "no design within the bounds meets the constraints (the relaxation is certified infeasible)"
    )]
    Infeasible,
    /// The relaxation has a feasible point but none was found.
    #[error("no design meeting the constraints was found (best lower bound {0:.6e})")]
    NoFeasibleDesign(f64),
    /// The relaxation is too large.
    #[error(
        "the relaxation needs {0} moments, more than {max}: vary fewer elements at once (a network's \
         measures are of higher degree than the parallel layout's)",
        max = sos::MAX_MOMENTS
    )]
    TooLarge(usize),
    /// Clarabel failed at every order.
    #[error("the SDP solver failed ({})", .0.name())]
    Solver(Status),
}

/// The design in a refused box where the shared H2 denominator comes
/// closest to zero: the one to look at.
#[derive(Clone, Debug, PartialEq)]
pub struct Nearest {
    /// The free elements there, as (path in the spec's syntax, value in SI).
    pub elements: Vec<(String, f64)>,
    /// Why a needed measure is unbounded there, if one is (else the
    /// measures are finite but grow without limit towards it).
    pub reason: Option<(Measure, Unbounded)>,
}

impl std::fmt::Display for Nearest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // six significant digits
        let value = |v: f64| match v {
            0.0 => "0".to_string(),
            v => format!(
                "{v:.*}",
                (5 - v.abs().log10().floor() as i32).max(0) as usize
            ),
        };
        let at: Vec<String> = self
            .elements
            .iter()
            .map(|(p, v)| format!("{p} = {}", value(*v)))
            .collect();
        write!(
            f,
            "the denominator comes closest to zero at {}",
            at.join(", ")
        )?;
        match self.reason {
            Some((m, why)) => write!(f, ", where {} is unbounded: {why}", m.name()),
            None => write!(f, " (a mode nearly undamped there)"),
        }
    }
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
    fn design_at(&self, base: &Network, free: &[(usize, f64, f64)], t: &[f64]) -> Network {
        let mut d = base.clone();
        for (&(leaf, mid, half), &ti) in free.iter().zip(t) {
            d.set_leaf(leaf, mid + half * ti);
        }
        d
    }

    /// Where the (normalised) denominator `d` of the exact rational
    /// functions is least over the box: a grid over `t ∈ [−1, 1]ⁿ` (4001
    /// points in one variable, 201² in two, 21ⁿ beyond), refined by golden
    /// sections in one variable, so that an isolated undamped design is
    /// named to many digits.
    fn nearest_zero(
        &self,
        base: &Network,
        free: &Free,
        d: &MultiPoly,
        needed: &[Measure],
    ) -> Nearest {
        let n = free.len();
        let per_axis: usize = match n {
            1 => 4001,
            2 => 201,
            _ => 21,
        };
        let step = 2.0 / (per_axis - 1) as f64;
        let mut t = vec![0.0; n];
        let mut best = (f64::INFINITY, vec![0.0; n]);
        for k in 0..per_axis.pow(n as u32) {
            let mut rest = k;
            for ti in t.iter_mut() {
                *ti = -1.0 + step * (rest % per_axis) as f64;
                rest /= per_axis;
            }
            let v = d.eval(&t);
            if v < best.0 {
                best = (v, t.clone());
            }
        }
        // Refine one coordinate at a time within a grid step: golden
        // sections, then the ends of the bracket (a least value on the
        // box's boundary is where `d` is not stationary).
        let mut t = best.1;
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..2 {
            for i in 0..n {
                let at = |t: &[f64], x: f64| {
                    let mut u = t.to_vec();
                    u[i] = x;
                    d.eval(&u)
                };
                let (end_lo, end_hi) = ((t[i] - step).max(-1.0), (t[i] + step).min(1.0));
                let (mut lo, mut hi) = (end_lo, end_hi);
                for _ in 0..60 {
                    let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
                    if at(&t, a) < at(&t, b) {
                        hi = b;
                    } else {
                        lo = a;
                    }
                }
                let candidates = [t[i], 0.5 * (lo + hi), end_lo, end_hi];
                t[i] = candidates
                    .into_iter()
                    .min_by(|&a, &b| at(&t, a).total_cmp(&at(&t, b)))
                    .unwrap_or(t[i]);
            }
        }
        let design = self.design_at(base, free, &t);
        let rms = self.rms(&design);
        let paths = self.base.leaf_paths();
        let values = design.elements();
        Nearest {
            elements: free
                .iter()
                .map(|&(leaf, _, _)| (paths[leaf].clone(), values[leaf].1))
                .collect(),
            reason: needed
                .iter()
                .find_map(|&m| rms(m).err().map(|why| (m, why))),
        }
    }

    /// The r.m.s. measures of a design, numerically.
    fn rms(&self, design: &Network) -> impl Fn(Measure) -> Result<f64, Unbounded> + use<> {
        let car = QuarterCar::new(&self.vehicle, &design.admittance());
        let road = self.road;
        move |m| car.rms(m, &road)
    }

    /// Splits the variables into the fixed (folded into the base) and the
    /// free, as `(parameter, centre, half-width)`.
    fn split(&self) -> Result<(Network, Free), OptError> {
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
                free.push((v.leaf, 0.5 * (v.min + v.max), 0.5 * (v.max - v.min)));
            }
        }
        Ok((base, free))
    }

    /// Minimises the objective: a design, its value, and a verified lower
    /// bound of the objective over every design within the bounds that
    /// meets the constraints.
    pub fn solve(&self, options: &Options) -> Result<Optimum, OptError> {
        let (base, free) = self.split()?;
        let needed: Vec<Measure> = self
            .objective
            .measures()
            .into_iter()
            .chain(self.constraints.iter().map(|c| c.measure))
            .collect();
        let centre = self.design_at(&base, &free, &vec![0.0; free.len()]);
        let rms = self.rms(&centre);
        for &m in &needed {
            rms(m).map_err(|reason| OptError::Unbounded { measure: m, reason })?;
        }
        if free.is_empty() {
            return self.evaluate_fixed(&centre);
        }

        // Exact rational functions in t ∈ [-1, 1]ⁿ.
        let sym = QuarterCar::with_ring(&self.vehicle, &base.symbolic_admittance(&free));
        let rational = |m: Measure| {
            sym.squared_rms_rational(m, &self.road)
                .map_err(|reason| OptError::Unbounded { measure: m, reason })
        };
        let mut den: Option<MultiPoly> = None;
        let mut numerator = |m: Measure| -> Result<MultiPoly, OptError> {
            let Rational { num, den: d } = rational(m)?;
            match &den {
                None => den = Some(d),
                Some(existing) if *existing == d => {}
                // The plain measures share the H2 denominator of Δ(s); the
                // Wk-weighted comfort has its own (Δ times the filter's).
                Some(_) => return Err(OptError::MixedDenominators { measure: m }),
            }
            Ok(num)
        };
        let mut objective = MultiPoly::zero();
        match &self.objective {
            Objective::Measure(m) => objective = numerator(*m)?,
            Objective::Weighted(terms) => {
                for t in terms {
                    let w = t.weight / (t.reference * t.reference);
                    objective = objective + numerator(t.measure)? * &MultiPoly::constant(w);
                }
            }
        }
        let constraint_nums: Vec<MultiPoly> = self
            .constraints
            .iter()
            .map(|c| numerator(c.measure))
            .collect::<Result<_, _>>()?;
        let Some(den) = den else {
            return Err(OptError::Variables("the objective names no measure".into()));
        };

        let n = free.len();
        let g: Vec<MultiPoly> = self
            .constraints
            .iter()
            .zip(constraint_nums)
            .map(|(c, num)| den.clone() * &MultiPoly::constant(c.limit * c.limit) - num)
            .collect();
        let Some((p, d, g, f_scale)) = normalise(objective, den, g, n) else {
            return Err(OptError::Overflow);
        };
        let finite = |q: &MultiPoly| q.terms().all(|(_, c)| c.is_finite());
        if !(finite(&p) && finite(&d) && g.iter().all(finite)) {
            return Err(OptError::Overflow);
        }
        let dense = |q: &MultiPoly| Dense::new(q, n);
        let (p_dense, d_dense) = (dense(&p), dense(&d));
        let mut work = Vec::new();
        let d_min = bernstein::lower_bound(n, f64::MIN_POSITIVE, MAX_BOXES, |lo, hi| {
            d_dense.range(lo, hi, &mut work).0
        });
        if d_min.is_nan() || d_min <= 0.0 {
            return Err(OptError::UnboundedInBox {
                near: self.nearest_zero(&base, &free, &d, &needed),
            });
        }
        let relax = Relaxation {
            vars: n,
            p: &p,
            d: &d,
            constraints: &g,
        };
        let local = Local::new(n, &p, &d, &g);
        let starts = local.grid_starts(n);

        let mut best: Option<(Vec<f64>, f64)> = None;
        // Best verified bound, with the status and order of its relaxation.
        let mut certificate: Option<(f64, Status, usize)> = None;
        let mut iterations = 0;
        let mut last_status = Status::Failed;
        let r0 = relax.min_order();
        for order in r0..=r0 + options.extra_orders {
            let moments = relax.moments(order);
            if moments > sos::MAX_MOMENTS {
                if certificate.is_none() {
                    return Err(OptError::TooLarge(moments));
                }
                break;
            }
            let bound = relax.solve(order);
            iterations += bound.iterations;
            last_status = bound.status;
            match bound.status {
                Status::Infeasible => return Err(OptError::Infeasible),
                Status::Failed => continue,
                Status::Solved | Status::AlmostSolved | Status::Inaccurate => {}
            }
            for start in std::iter::once(&bound.point).chain(&starts) {
                if let Some((t, f)) = local.polish(start) {
                    if best.as_ref().is_none_or(|(_, fb)| f < *fb) {
                        best = Some((t, f));
                    }
                }
            }
            let target = bound.gamma - 0.5 * options.tolerance * bound.gamma.abs();
            let lb = bernstein::verify_ratio(
                n,
                bound.gamma,
                &p_dense,
                &d_dense,
                &dense(&bound.residual),
                target,
                MAX_BOXES,
            );
            if lb.is_finite() {
                // The verification is rigorous whatever the solver's accuracy: keep the highest.
                if certificate.is_none_or(|(l, _, _)| lb > l) {
                    certificate = Some((lb, bound.status, bound.order));
                }
            }
            if let (Some((_, f)), Some((lb, _, _))) = (&best, certificate) {
                if (f - lb) <= options.tolerance * f.abs() {
                    break;
                }
            }
        }
        // Not tight yet: subdivide the box. On each sub-box the polynomials
        // are re-expanded about its centre, so the SDP sees a smaller dynamic
        // range (a nearly vanishing denominator in one corner no longer
        // spoils it); the bound is the least over the leaves.
        if let (Some((_, f)), Some((lb, status, order))) = (best.clone(), certificate) {
            if f - lb > options.tolerance * f.abs() {
                let budget = if n == 1 { 48 } else { 16 };
                let mut refine = Refinement {
                    n,
                    p: &p,
                    d: &d,
                    g: &g,
                    order,
                    tolerance: options.tolerance,
                    local: &local,
                    best: &mut best,
                    iterations: 0,
                };
                let refined = refine.run(lb, budget);
                iterations += refine.iterations;
                if refined > lb {
                    certificate = Some((refined, status, order));
                }
            }
        }
        let Some((t, _)) = best else {
            return match certificate {
                Some((lb, _, _)) => Err(OptError::NoFeasibleDesign(
                    self.objective.of_squared(lb * f_scale),
                )),
                None => Err(OptError::Solver(last_status)),
            };
        };
        let design = self.design_at(&base, &free, &t);
        let rms = self.rms(&design);
        let value = self
            .objective
            .value(&rms)
            .map_err(|reason| OptError::Unbounded {
                measure: needed[0],
                reason,
            })?;
        let lower_bound =
            certificate.map(|(lb, _, _)| self.objective.of_squared(lb * f_scale).min(value));
        let (status, order) =
            certificate.map_or((last_status, 0), |(_, status, order)| (status, order));
        Ok(Optimum {
            value,
            lower_bound,
            gap: lower_bound.map(|lb| {
                if value != 0.0 {
                    (value - lb) / value.abs()
                } else {
                    0.0
                }
            }),
            design,
            certified: lower_bound.is_some(),
            status,
            order,
            iterations,
            constraint_values: self
                .constraints
                .iter()
                .map(|c| rms(c.measure).unwrap_or(f64::INFINITY))
                .collect(),
        })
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
            status: Status::Solved,
            order: 0,
            iterations: 0,
            constraint_values,
        })
    }
}

/// Scales `p/d` and the constraints `g ≥ 0` for the SDP: `d` to unit
/// coefficients and positive at the centre of the box, `p/d` of unit size
/// there (the factor is returned: bounds of the scaled ratio times it are
/// bounds of `p/d`), each `g` to unit coefficients. `None` when `d` has no
/// finite nonzero coefficient.
fn normalise(
    p: MultiPoly,
    d: MultiPoly,
    g: Vec<MultiPoly>,
    n: usize,
) -> Option<(MultiPoly, MultiPoly, Vec<MultiPoly>, f64)> {
    let zero = vec![0.0; n];
    let sign = if d.eval(&zero) < 0.0 { -1.0 } else { 1.0 };
    let sd = sign * d.max_abs_coeff();
    if !sd.is_finite() || sd == 0.0 {
        return None;
    }
    let ratio = p.eval(&zero) / d.eval(&zero);
    let scale = if ratio > 0.0 && ratio.is_finite() {
        ratio
    } else {
        1.0
    };
    let g = g
        .into_iter()
        .map(|g| {
            let s = sign * g.max_abs_coeff().max(f64::MIN_POSITIVE);
            g * &MultiPoly::constant(1.0 / s)
        })
        .collect();
    Some((
        p * &MultiPoly::constant(1.0 / (sd * scale)),
        d * &MultiPoly::constant(1.0 / sd),
        g,
        scale,
    ))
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
const FEASIBILITY: f64 = 1e-10;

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

    fn f(&self, t: &[f64]) -> f64 {
        self.p.eval(t) / self.d.eval(t)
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
        let mut t: Vec<f64> = start.iter().map(|x| x.clamp(-1.0, 1.0)).collect();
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
                    .map(|(x, g)| (x + alpha * g).clamp(-1.0, 1.0))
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
                        -1.0 + 2.0 * i as f64 / (side - 1) as f64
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
    fn polish(&self, start: &[f64]) -> Option<(Vec<f64>, f64)> {
        let n = start.len();
        let mut t: Vec<f64> = start.iter().map(|x| x.clamp(-1.0, 1.0)).collect();
        if !self.feasible(&t) {
            t = self.restore(&t)?;
        }
        let mut f = self.f(&t);
        let (mut g, mut gp, mut gm) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for _ in 0..100 {
            self.gradient(&t, &mut g);
            // Variables held at a bound the gradient pushes against.
            let free: Vec<usize> = (0..n)
                .filter(|&i| !((t[i] >= 1.0 && g[i] < 0.0) || (t[i] <= -1.0 && g[i] > 0.0)))
                .collect();
            if free.is_empty() {
                break;
            }
            let h = 1e-6;
            let k = free.len();
            let mut hess = Mat::<f64>::zeros(k, k);
            for (a, &i) in free.iter().enumerate() {
                let (mut tp, mut tm) = (t.clone(), t.clone());
                tp[i] += h;
                tm[i] -= h;
                self.gradient(&tp, &mut gp);
                self.gradient(&tm, &mut gm);
                for (b, &j) in free.iter().enumerate() {
                    hess[(b, a)] = (gp[j] - gm[j]) / (2.0 * h);
                }
            }
            let rhs = Mat::<f64>::from_fn(k, 1, |a, _| -g[free[a]]);
            let scale = (0..k).map(|a| hess[(a, a)].abs()).fold(1e-300, f64::max);
            let mut step = None;
            for mu in [0.0, 1e-10, 1e-6, 1e-3, 1.0] {
                let damped = Mat::<f64>::from_fn(k, k, |a, b| {
                    0.5 * (hess[(a, b)] + hess[(b, a)]) + if a == b { mu * scale } else { 0.0 }
                });
                if let Ok(llt) = damped.llt(faer::Side::Lower) {
                    step = Some(llt.solve(&rhs));
                    break;
                }
            }
            let dir: Vec<f64> = match step {
                Some(s) => (0..k).map(|a| s[(a, 0)]).collect(),
                None => (0..k).map(|a| rhs[(a, 0)]).collect(),
            };
            let mut alpha = 1.0;
            let mut moved = false;
            while alpha > 1e-14 {
                let mut trial = t.clone();
                for (a, &i) in free.iter().enumerate() {
                    trial[i] = (t[i] + alpha * dir[a]).clamp(-1.0, 1.0);
                }
                let ft = self.f(&trial);
                if ft < f && self.feasible(&trial) {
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
            if !moved {
                break;
            }
        }
        Some((t, f))
    }
}

/// Branch and bound over sub-boxes of `[-1, 1]ⁿ`, each bounded by its own
/// relaxation (re-expanded and re-normalised) and verified like the whole.
struct Refinement<'a, 'l> {
    n: usize,
    p: &'a MultiPoly,
    d: &'a MultiPoly,
    g: &'a [MultiPoly],
    order: usize,
    tolerance: f64,
    local: &'a Local<'l>,
    best: &'a mut Option<(Vec<f64>, f64)>,
    iterations: u32,
}

impl Refinement<'_, '_> {
    /// A verified lower bound of `p/d` on the sub-box `[lo, hi]` (`+∞` when
    /// certified infeasible); its relaxation's minimiser estimate polishes
    /// the incumbent.
    fn bound(&mut self, lo: &[f64], hi: &[f64]) -> f64 {
        let centre: Vec<f64> = lo.iter().zip(hi).map(|(a, b)| 0.5 * (a + b)).collect();
        let half: Vec<f64> = lo.iter().zip(hi).map(|(a, b)| 0.5 * (b - a)).collect();
        let restrict = |q: &MultiPoly| sos::restrict(q, &centre, &half);
        let g = self.g.iter().map(restrict).collect();
        let Some((p, d, g, scale)) = normalise(restrict(self.p), restrict(self.d), g, self.n)
        else {
            return f64::NEG_INFINITY;
        };
        let relax = Relaxation {
            vars: self.n,
            p: &p,
            d: &d,
            constraints: &g,
        };
        let bound = relax.solve(self.order);
        self.iterations += bound.iterations;
        match bound.status {
            Status::Infeasible => return f64::INFINITY,
            Status::Failed => return f64::NEG_INFINITY,
            _ => {}
        }
        let start: Vec<f64> = bound
            .point
            .iter()
            .zip(&centre)
            .zip(&half)
            .map(|((u, c), h)| c + h * u)
            .collect();
        if let Some((t, fv)) = self.local.polish(&start) {
            if self.best.as_ref().is_none_or(|(_, fb)| fv < *fb) {
                *self.best = Some((t, fv));
            }
        }
        let dense = |q: &MultiPoly| Dense::new(q, self.n);
        let target = bound.gamma - 0.5 * self.tolerance * bound.gamma.abs();
        let lb = bernstein::verify_ratio(
            self.n,
            bound.gamma,
            &dense(&p),
            &dense(&d),
            &dense(&bound.residual),
            target,
            MAX_BOXES,
        );
        if lb.is_finite() {
            lb * scale
        } else {
            f64::NEG_INFINITY
        }
    }

    /// Splits the weakest box until the bound meets the incumbent within
    /// the tolerance or `budget` relaxations were solved (a count, never a
    /// time: the result does not depend on the machine's speed); returns the bound.
    fn run(&mut self, root: f64, budget: usize) -> f64 {
        let mut leaves: Vec<(Vec<f64>, Vec<f64>, f64)> =
            vec![(vec![-1.0; self.n], vec![1.0; self.n], root)];
        let mut solved = 0;
        loop {
            let (k, weakest) = leaves
                .iter()
                .enumerate()
                .map(|(k, l)| (k, l.2))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("at least one leaf");
            let incumbent = self.best.as_ref().map_or(f64::INFINITY, |b| b.1);
            if incumbent - weakest <= self.tolerance * incumbent.abs() || solved + 2 > budget {
                return weakest;
            }
            let (lo, hi, _) = leaves.swap_remove(k);
            let v = (0..self.n)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
                .unwrap_or(0);
            let mid = 0.5 * (lo[v] + hi[v]);
            let (mut hi_left, mut lo_right) = (hi.clone(), lo.clone());
            hi_left[v] = mid;
            lo_right[v] = mid;
            for (l, h) in [(lo, hi_left), (lo_right, hi)] {
                let b = self.bound(&l, &h);
                leaves.push((l, h, b));
                solved += 1;
            }
        }
    }
}
