//! The r.m.s. measures as exact rational functions of chosen design
//! parameters, laid out for fast repeated evaluation (sweeps, optimisers).

use crate::h2::{Road, Unbounded, is_hurwitz};
use crate::measures::{Measure, MeasureValues};
use crate::multipoly::MultiPoly;
use crate::network::Network;
use crate::quarter_car::{QuarterCar, Vehicle};

/// Most variables a compiled function takes.
pub const MAX_VARS: usize = 4;
/// Highest power of one variable a compiled polynomial may hold (the
/// Wk-weighted comfort is of degree 11–13 in an inertance).
const MAX_POWER: usize = 15;

/// Side of the power table: `x_v^e` sits at `v * POWERS + e`.
const POWERS: usize = MAX_POWER + 1;
// Indices are masked into the table (no bounds checks): its size must be a
// power of two.
const _: () = assert!((MAX_VARS * POWERS).is_power_of_two());

/// A [`MultiPoly`] flattened for evaluation: its terms grouped by the
/// exponents of every variable but the last one used, so that a term costs
/// one load and one multiply–add (`c·x_last^e`), and a group one product of
/// its prefix powers. Power-table indices (`0`, `x₀⁰ = 1`, for an absent
/// variable) are masked into the table: no bounds checks, no branches.
#[derive(Clone, Debug, PartialEq)]
struct CompiledPoly {
    /// Per group: the power-table indices of its prefix (every variable
    /// but the last) and the end of its terms in `terms`.
    groups: Vec<([u8; MAX_VARS - 1], u32)>,
    /// Coefficient and power-table index of the last variable's power.
    terms: Vec<(f64, u8)>,
}

/// Powers `x_v^e` for every variable `v` and `e ≤ MAX_POWER`, flat.
struct Powers([f64; MAX_VARS * POWERS]);

impl Powers {
    /// Fills the table for `x` in place (the table is large enough that
    /// returning it by value would cost a copy per evaluation).
    fn fill(&mut self, x: &[f64], max_power: usize) {
        let p = &mut self.0;
        for (v, &xv) in x.iter().enumerate().take(MAX_VARS) {
            for e in 1..=max_power.min(MAX_POWER) {
                p[v * POWERS + e] = p[v * POWERS + e - 1] * xv;
            }
        }
    }
}

impl CompiledPoly {
    /// `p` in variables `0..vars`, grouped by all but variable `vars − 1`.
    fn new(p: &MultiPoly, vars: usize) -> Self {
        let last = vars.clamp(1, MAX_VARS) - 1;
        let index = |v: usize, e: u8| -> u8 {
            if e == 0 {
                0
            } else {
                (v * POWERS + (e as usize).min(MAX_POWER)) as u8
            }
        };
        let mut groups: Vec<([u8; MAX_VARS - 1], u32)> = Vec::new();
        let mut terms = Vec::with_capacity(p.len());
        for (m, c) in p.terms() {
            let e = |v: usize| m.get(v).copied().unwrap_or(0);
            let mut prefix = [0u8; MAX_VARS - 1];
            for (slot, v) in prefix.iter_mut().zip((0..MAX_VARS).filter(|&v| v != last)) {
                *slot = index(v, e(v));
            }
            terms.push((c, index(last, e(last))));
            match groups.last_mut() {
                Some((g, end)) if *g == prefix => *end = terms.len() as u32,
                _ => groups.push((prefix, terms.len() as u32)),
            }
        }
        Self { groups, terms }
    }

    /// The value and `Σ|term|` (the scale of its rounding error: the value
    /// is within `terms · ε · Σ|term|` of exact, whatever cancels).
    #[inline]
    fn eval_with_scale(&self, pw: &Powers) -> (f64, f64) {
        let p = &pw.0;
        let mask = MAX_VARS * POWERS - 1;
        let (mut total, mut scale) = (0.0, 0.0);
        let mut start = 0;
        for &(prefix, end) in &self.groups {
            let end = end as usize;
            let (mut sum, mut abs) = (0.0, 0.0);
            for &(c, i) in &self.terms[start..end] {
                let t = c * p[i as usize & mask];
                sum += t;
                abs += t.abs();
            }
            let product = p[prefix[0] as usize & mask]
                * p[prefix[1] as usize & mask]
                * p[prefix[2] as usize & mask];
            total += sum * product;
            scale += abs * product.abs();
            start = end;
        }
        (total, scale)
    }

    #[inline]
    fn eval(&self, pw: &Powers) -> f64 {
        let p = &pw.0;
        let mask = MAX_VARS * POWERS - 1;
        let mut total = 0.0;
        let mut start = 0;
        for &(prefix, end) in &self.groups {
            let end = end as usize;
            let sum: f64 = self.terms[start..end]
                .iter()
                .map(|&(c, i)| c * p[i as usize & mask])
                .sum();
            total += sum
                * p[prefix[0] as usize & mask]
                * p[prefix[1] as usize & mask]
                * p[prefix[2] as usize & mask];
            start = end;
        }
        total
    }
}

/// Largest bound on the relative rounding error of a compiled rational's
/// value before the design's own closed form is used instead.
const COMPILED_TOLERANCE: f64 = 1e-6;

/// How one measure is evaluated.
#[derive(Clone, Debug, PartialEq)]
enum Form {
    /// `num/den` (squared r.m.s., road factor included), `den` by its
    /// index in [`RmsFunctions`]'s distinct denominators.
    Rational(CompiledPoly, usize),
    /// Direct feedthrough for generic parameters: unbounded wherever this
    /// leading numerator coefficient is non-zero; where it vanishes (an
    /// inertance of exactly zero) the numeric closed form decides.
    Feedthrough(CompiledPoly),
}

/// Squared r.m.s. measures of one vehicle on one road (Smith & Wang's three,
/// or any of the four) as exact rational functions of chosen elements
/// (leaves) of a network.
///
/// Building costs a symbolic derivation (milliseconds); each evaluation is a
/// few dozen multiply–adds plus Routh's test of `Δ(s)` at the point.
///
/// ```
/// use isd_tf::{Measure, ParallelIsd, QuarterCar, Road, RmsFunctions, Vehicle};
/// let v = Vehicle { sprung_mass: 250.0, unsprung_mass: 35.0, tyre_stiffness: 150e3, tyre_damping: 0.0 };
/// let base = ParallelIsd { spring: 50e3, damper: 3e3, inertance: 0.0 };
/// let f = RmsFunctions::new(&v, &base.network(), &[ParallelIsd::INERTER], &Road::SMITH_WANG).unwrap();
/// let at = f.eval(&[100.0]);
/// let car = QuarterCar::new(&v, &ParallelIsd { inertance: 100.0, ..base }.admittance());
/// let exact = car.rms_measures(&Road::SMITH_WANG);
/// let comfort = at.get(Measure::Comfort).unwrap().unwrap();
/// assert!((comfort / exact.comfort.unwrap() - 1.0).abs() < 1e-10);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RmsFunctions {
    vehicle: Vehicle,
    base: Network,
    road: Road,
    /// Leaf indices of the variables.
    variables: Vec<usize>,
    /// Coefficients of `Δ(s)`, ascending powers.
    delta: Vec<CompiledPoly>,
    /// The measures compiled, and how each is evaluated.
    forms: Vec<(Measure, Form)>,
    /// The distinct denominators: `det M · a_n` depends on `Δ` alone, so
    /// the plain measures share one, evaluated once (the Wk-weighted comfort
    /// has its own).
    dens: Vec<CompiledPoly>,
    max_power: usize,
}

/// Why a set of parameters cannot be compiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompileError {
    /// More than [`MAX_VARS`] variables, one listed twice, or not a leaf.
    Variables,
    /// A polynomial's degree in one variable exceeds the power table.
    DegreeTooHigh,
}

impl std::fmt::Display for CompileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            CompileError::Variables => {
                "at most four distinct leaves of the network can be compiled"
            }
            CompileError::DegreeTooHigh => "a polynomial's degree exceeds the compiled power table",
        })
    }
}

impl std::error::Error for CompileError {}

impl RmsFunctions {
    /// Derives and compiles Smith & Wang's three measures ([`Measure::ALL`]),
    /// the leaves `variables` (depth-first indices) free and the others
    /// fixed at `base`'s values.
    pub fn new(
        vehicle: &Vehicle,
        base: &Network,
        variables: &[usize],
        road: &Road,
    ) -> Result<Self, CompileError> {
        Self::with_measures(vehicle, base, variables, road, &Measure::ALL)
    }

    /// The same for the measures listed (each once, in this order).
    pub fn with_measures(
        vehicle: &Vehicle,
        base: &Network,
        variables: &[usize],
        road: &Road,
        measures: &[Measure],
    ) -> Result<Self, CompileError> {
        let distinct = variables
            .iter()
            .enumerate()
            .all(|(i, v)| !variables[..i].contains(v) && *v < base.leaves());
        if variables.len() > MAX_VARS || !distinct {
            return Err(CompileError::Variables);
        }
        let unscaled: Vec<(usize, f64, f64)> = variables.iter().map(|&i| (i, 0.0, 1.0)).collect();
        let sym = QuarterCar::with_ring(vehicle, &base.symbolic_admittance(&unscaled));
        let mut max_power = 0;
        let mut compile = |p: &MultiPoly| {
            max_power = (0..variables.len())
                .map(|i| p.degree_in(i) as usize)
                .fold(max_power, usize::max);
            CompiledPoly::new(p, variables.len())
        };
        let delta: Vec<CompiledPoly> = sym
            .characteristic()
            .coeffs()
            .iter()
            .map(&mut compile)
            .collect();
        let mut dens: Vec<MultiPoly> = Vec::new();
        let forms = measures
            .iter()
            .map(|&m| {
                let form = match sym.squared_rms_rational(m, road) {
                    Ok(r) => {
                        let k = dens.iter().position(|d| *d == r.den).unwrap_or_else(|| {
                            dens.push(r.den.clone());
                            dens.len() - 1
                        });
                        Form::Rational(compile(&r.num), k)
                    }
                    Err(_) => {
                        let num = sym.velocity_numerator(m.output());
                        let lead = num.coeffs().last().cloned().unwrap_or_default();
                        Form::Feedthrough(compile(&lead))
                    }
                };
                (m, form)
            })
            .collect();
        let dens: Vec<CompiledPoly> = dens.iter().map(&mut compile).collect();
        if max_power > MAX_POWER {
            return Err(CompileError::DegreeTooHigh);
        }
        Ok(Self {
            vehicle: *vehicle,
            base: base.clone(),
            road: *road,
            variables: variables.to_vec(),
            delta,
            forms,
            dens,
            max_power,
        })
    }

    /// The variables' leaves, in the order [`RmsFunctions::eval`] takes them.
    pub fn variables(&self) -> &[usize] {
        &self.variables
    }

    /// The design at a point.
    pub fn design(&self, x: &[f64]) -> Network {
        let mut d = self.base.clone();
        for (&leaf, &v) in self.variables.iter().zip(x) {
            d.set_leaf(leaf, v);
        }
        d
    }

    /// The measures compiled, in the order they were asked for.
    pub fn measures(&self) -> impl Iterator<Item = Measure> + '_ {
        self.forms.iter().map(|(m, _)| *m)
    }

    /// `measure` of the design at `x` by its own closed form, withheld
    /// (numerically singular) where that bounds its own error above 1e-6.
    fn closed_form(&self, x: &[f64], measure: Measure) -> Result<f64, Unbounded> {
        let car = QuarterCar::new(&self.vehicle, &self.design(x).admittance());
        match car.rms_with_error_bound(measure, &self.road)? {
            (value, bound) if bound <= COMPILED_TOLERANCE => Ok(value),
            _ => Err(Unbounded::NumericallySingular),
        }
    }

    /// The compiled measures at `x` (one value per variable): the same
    /// values as [`QuarterCar::rms`], from the compiled rational functions
    /// where their rounding keeps six digits, else from the design's own
    /// closed form.
    pub fn eval(&self, x: &[f64]) -> MeasureValues {
        let mut pw = Powers([1.0; MAX_VARS * POWERS]);
        pw.fill(x, self.max_power);
        let mut delta = [0.0; crate::MAX_ORDER + 1];
        for (d, c) in delta.iter_mut().zip(&self.delta) {
            *d = c.eval(&pw);
        }
        let mut n = self.delta.len();
        while n > 1 && delta[n - 1] == 0.0 {
            n -= 1;
        }
        // A parameter or coefficient beyond the range (an inertance
        // (2π/p)²·I_f overflowing at a pitch of 5e-324 m) is said so, not
        // taken for instability.
        let stable = if x.iter().chain(&delta[..n]).any(|v| !v.is_finite()) {
            Err(Unbounded::Overflow)
        } else if delta[0] == 0.0 {
            Err(Unbounded::PoleAtOrigin)
        } else if is_hurwitz(&delta[..n]) {
            Ok(())
        } else {
            Err(Unbounded::NotAsymptoticallyStable)
        };
        let mut dens = [(0.0, 0.0); Measure::EVERY.len()];
        if stable.is_ok() {
            for (d, c) in dens.iter_mut().zip(&self.dens) {
                *d = c.eval_with_scale(&pw);
            }
        }
        let mut values = MeasureValues::default();
        for (m, form) in &self.forms {
            let value = stable.and_then(|()| match form {
                Form::Rational(num, den) => {
                    let ((n, n_scale), (d, d_scale)) = (num.eval_with_scale(&pw), dens[*den]);
                    // where numerator or denominator cancel past 1e-6 of
                    // themselves in rounding (a damper of 1e-6 N·s/m under
                    // an inerter: ISO 2631 comfort 1669 where it is 39 166),
                    // the design's own closed form, which bounds its error
                    let lost = num.terms.len().max(self.dens[*den].terms.len()) as f64
                        * f64::EPSILON
                        * (n_scale / n.abs() + d_scale / d.abs());
                    if lost <= COMPILED_TOLERANCE {
                        Unbounded::check((n / d).sqrt())
                    } else {
                        self.closed_form(x, *m)
                    }
                }
                Form::Feedthrough(lead) if lead.eval(&pw) != 0.0 => {
                    Err(Unbounded::DirectFeedthrough)
                }
                Form::Feedthrough(_) => self.closed_form(x, *m),
            });
            values.set(*m, value);
        }
        values
    }
}
