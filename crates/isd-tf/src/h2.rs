//! Closed-form H2 norms from transfer-function coefficients, and the random
//! road model that turns them into r.m.s. responses.
//!
//! For a stable, strictly proper `T = B/A` of order `n`, the even polynomial
//! `B(s)B(−s)` is split as `A(s)X(−s) + A(−s)X(s)` with `deg X = n − 1`;
//! then `‖T‖₂² = x_{n−1}/a_n`. Matching the `n` even powers gives an `n × n`
//! linear system in the coefficients of `A` alone — solved numerically on the
//! stack after frequency scaling, or by Cramer's rule with division-free
//! determinants when the coefficients are parameter polynomials.

use crate::multipoly::{MultiPoly, Rational};
use crate::poly::Poly;
use crate::ring::Ring;
use crate::tf::Tf;
use std::fmt;

/// Highest denominator degree the stack-allocated solver takes.
pub const MAX_ORDER: usize = 16;

/// Why an H2 norm (and so an r.m.s. response) is infinite.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unbounded {
    /// `deg num = deg den`: white noise passes straight through.
    DirectFeedthrough,
    /// `deg num > deg den`: the response grows without bound with frequency.
    Improper,
    /// A pole at `s = 0`: the output drifts like a random walk.
    PoleAtOrigin,
    /// A pole on or right of the imaginary axis.
    NotAsymptoticallyStable,
    /// The denominator is of higher order than [`MAX_ORDER`] (not a physical
    /// bound: the solver's stack size).
    OrderTooHigh,
    /// The H2 system is singular to double precision although the
    /// denominator passed Routh's test in floating point: a mode exactly on
    /// the imaginary axis (the norm is infinite) cannot be told from modes
    /// too many decades apart for double precision.
    NumericallySingular,
    /// The value is finite in exact arithmetic but beyond the floating-point
    /// range (parameters near 1e308).
    Overflow,
}

impl Unbounded {
    /// Every reason, in a fixed order (for codes in arrays).
    pub const ALL: [Unbounded; 7] = [
        Unbounded::DirectFeedthrough,
        Unbounded::Improper,
        Unbounded::PoleAtOrigin,
        Unbounded::NotAsymptoticallyStable,
        Unbounded::OrderTooHigh,
        Unbounded::NumericallySingular,
        Unbounded::Overflow,
    ];

    /// `true` when the quantity is infinite; `false` when it exists but
    /// could not be computed here (order too high, ill-conditioned, overflow).
    pub fn is_infinite(self) -> bool {
        !matches!(
            self,
            Unbounded::OrderTooHigh | Unbounded::NumericallySingular | Unbounded::Overflow
        )
    }

    /// `Ok(v)` for a finite `v`, else `Err(Overflow)`: no `inf` is ever reported as a value.
    pub fn check(v: f64) -> Result<f64, Unbounded> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Unbounded::Overflow)
        }
    }
}

impl fmt::Display for Unbounded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Unbounded::DirectFeedthrough => {
                "direct feedthrough: the transfer function from road velocity is not strictly proper, so white-noise road velocity gives infinite r.m.s."
            }
            Unbounded::Improper => {
                "the transfer function from road velocity is improper: its gain grows without bound with frequency"
            }
            Unbounded::PoleAtOrigin => {
                "a pole at s = 0: under white road velocity the output drifts without bound"
            }
            Unbounded::NotAsymptoticallyStable => {
                "the system is not asymptotically stable (a pole on or right of the imaginary axis)"
            }
            Unbounded::OrderTooHigh => {
                "the model's order exceeds the H2 solver's limit of 16 (the quantity itself may be finite)"
            }
            Unbounded::Overflow => {
                "the value exceeds the floating-point range (parameters beyond double precision)"
            }
            Unbounded::NumericallySingular => {
                "the H2 system is singular to double precision: a mode on the imaginary axis (unbounded) or modes too many decades apart to resolve"
            }
        })
    }
}

impl std::error::Error for Unbounded {}

/// Fills the `n × n` matrix `M` of the system `M x = c` whose solution gives
/// `‖B/A‖₂² = x_{n−1}/a_n`: `M[m][j] = 2(−1)^j a_{2m−j}`. It depends on `A` only.
fn h2_matrix<R: Ring>(a: &[R], mut put: impl FnMut(usize, usize, R)) {
    let n = a.len() - 1;
    for m in 0..n {
        for j in 0..n {
            let i = (2 * m) as isize - j as isize;
            let v = if (0..=n as isize).contains(&i) {
                let e = a[i as usize].clone() * &R::constant(2.0);
                if j % 2 == 1 { -e } else { e }
            } else {
                R::zero()
            };
            put(m, j, v);
        }
    }
}

/// The right-hand side `c_m`: coefficient of `s^{2m}` in `B(s)B(−s)`.
fn h2_rhs<R: Ring>(b: &[R], m: usize) -> R {
    let mut c = R::zero();
    for i in 0..b.len().min(2 * m + 1) {
        let l = 2 * m - i;
        if l < b.len() {
            let t = b[i].clone() * &b[l];
            c = if l % 2 == 1 { c - t } else { c + t };
        }
    }
    c
}

/// `Σ |b_i||b_l|` over the products of [`h2_rhs`]: bounds its rounding.
fn h2_rhs_abs(b: &[f64], m: usize) -> f64 {
    (0..b.len().min(2 * m + 1))
        .filter_map(|i| b.get(2 * m - i).map(|bl| b[i] * bl))
        .sum()
}

/// Routh's test: `true` when every root of `den` (ascending coefficients) is
/// in the open left half-plane.
pub fn is_hurwitz(den: &[f64]) -> bool {
    hurwitz(den) == Some(true)
}

/// Routh's test that tells when double precision cannot decide: `None` when
/// a pivot is lost to cancellation (its sign is below the rounding of the
/// terms it comes from) or leaves the floating-point range even after
/// balancing — an inertance of 1e300 kg beside 1e5 N/m springs, say.
pub fn hurwitz(den: &[f64]) -> Option<bool> {
    if den.iter().any(|c| !c.is_finite()) {
        return None;
    }
    // The test is invariant under s = 2ᵉσ and a positive factor: where the
    // recurrence overflows, it is repeated on the balanced coefficients.
    match routh(den) {
        Err(Lost::Range) => routh(&balanced(den)).ok(),
        r => r.ok(),
    }
}

/// `Ok` for a Hurwitz denominator; not asymptotically stable, or
/// numerically singular where double precision cannot decide.
pub(crate) fn stability(den: &[f64]) -> Result<(), Unbounded> {
    match hurwitz(den) {
        Some(true) => Ok(()),
        Some(false) => Err(Unbounded::NotAsymptoticallyStable),
        None => Err(Unbounded::NumericallySingular),
    }
}

/// Why Routh's recurrence could not decide.
enum Lost {
    /// An intermediate left the floating-point range.
    Range,
    /// A pivot cancelled below its rounding error.
    Digits,
}

/// `den` (ascending) under `s = 2ᵉσ` with `e` balancing the end
/// coefficients, divided by a power of two so that the largest is near 1:
/// exact, since only exponents change.
fn balanced(den: &[f64]) -> Vec<f64> {
    let n = den.len() - 1;
    let log = |c: f64| c.abs().log2();
    let e = if n > 0 && den[0] != 0.0 && den[n] != 0.0 {
        ((log(den[0]) - log(den[n])) / n as f64).round() as i32
    } else {
        0
    };
    let top = den
        .iter()
        .enumerate()
        .filter(|(_, c)| **c != 0.0)
        .map(|(k, c)| log(*c) + (e * k as i32) as f64)
        .fold(f64::NEG_INFINITY, f64::max)
        .round() as i32;
    den.iter()
        .enumerate()
        .map(|(k, &c)| times_power_of_two(c, e * k as i32 - top))
        .collect()
}

/// `x·2ᵖ` without overflow in the factor (steps of at most 2⁵⁰⁰).
fn times_power_of_two(mut x: f64, mut p: i32) -> f64 {
    while p != 0 {
        let step = p.clamp(-500, 500);
        x *= 2f64.powi(step);
        p -= step;
    }
    x
}

/// Routh's test on `den` (ascending), or why it cannot decide.
fn routh(den: &[f64]) -> Result<bool, Lost> {
    let n = den.len() - 1;
    if n > MAX_ORDER {
        return Ok(false);
    }
    let sign = den[n].signum();
    // Routh rows in descending powers, two at a time.
    let mut r0 = [0.0; MAX_ORDER / 2 + 2];
    let mut r1 = [0.0; MAX_ORDER / 2 + 2];
    for k in 0..=n {
        let v = den[n - k] * sign;
        if v <= 0.0 {
            return Ok(false);
        }
        if k % 2 == 0 {
            r0[k / 2] = v;
        } else {
            r1[k / 2] = v;
        }
    }
    // Each new row overwrites the older of the two in place (entry i reads
    // only entries above i), then the two swap roles.
    let (mut older, mut newer) = (&mut r0, &mut r1);
    for row in 1..n {
        let pivot = newer[0];
        if !pivot.is_finite() {
            return Err(Lost::Range);
        }
        if pivot <= 0.0 {
            return Ok(false);
        }
        let ratio = older[0] / pivot;
        let len = (n - row) / 2 + 1;
        // The next pivot, and whether its sign survives the rounding of
        // the two terms it is the difference of.
        let (a, b) = (older[1], ratio * newer[1]);
        let next = a - b;
        if (a != 0.0 || b != 0.0) && next.abs() <= 64.0 * f64::EPSILON * (a.abs() + b.abs()) {
            return Err(Lost::Digits);
        }
        for i in 0..len {
            older[i] = older[i + 1] - ratio * newer[i + 1];
        }
        older[len] = 0.0;
        std::mem::swap(&mut older, &mut newer);
    }
    let r1 = newer;
    if !r1[0].is_finite() {
        return Err(Lost::Range);
    }
    Ok(r1[0] > 0.0 || n == 0)
}

/// `‖T‖₂² = (1/2π) ∫ |T(jω)|² dω` in closed form (python-control's
/// `norm(sys, 2)` squared), or why it is infinite.
///
/// ```
/// use isd_tf::{Poly, Tf, h2_squared};
/// // 1/(s + 2): ‖T‖₂² = 1/4
/// let t = Tf::new(Poly::new([1.0]), Poly::new([2.0, 1.0]));
/// assert!((h2_squared(&t).unwrap() - 0.25).abs() < 1e-15);
/// ```
pub fn h2_squared(tf: &Tf) -> Result<f64, Unbounded> {
    H2Solver::new(&tf.den)?.norm_squared(&tf.num)
}

/// The H2 system of one stable denominator, factored once: each numerator
/// over it then costs one pair of triangular solves. The quarter car's
/// measures share `Δ(s)`, so three norms cost little more than one.
///
/// The frequency is scaled by a power of two, `s = ω₀σ` (exact in floating
/// point), so that the end coefficients of the denominator balance.
#[derive(Clone, Debug)]
pub struct H2Solver {
    n: usize,
    /// Power-of-two frequency scale ω₀.
    w0: f64,
    /// `a_n ω₀ⁿ`: the scaled denominator is divided by it (monic).
    lead: f64,
    /// LU factors of `M`, row-major with stride `n`.
    lu: [f64; MAX_ORDER * MAX_ORDER],
    /// Reciprocals of the diagonal of `U` (multiplication in the solves).
    inv_diag: [f64; MAX_ORDER],
    /// Row permutation of the partial pivoting.
    perm: [u8; MAX_ORDER],
    /// The scaled, monic denominator `M` is built from (for the error bound).
    den: [f64; MAX_ORDER + 1],
}

/// A power of two near `|x|^(1/n)` (within a factor `√2`), from the
/// exponent bits in integer arithmetic.
pub(crate) fn pow2_root(x: f64, n: usize) -> f64 {
    let e = ((x.abs().to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let n = n as i64;
    let k = (2 * e + n).div_euclid(2 * n);
    f64::from_bits(((k.clamp(-1000, 1000) + 1023) as u64) << 52)
}

impl H2Solver {
    /// Checks the denominator (no pole at the origin, Hurwitz by Routh's
    /// test) and factors its system.
    pub fn new(den: &Poly) -> Result<Self, Unbounded> {
        let a = den.coeffs();
        // Coefficients beyond the range (a spring of 1e308 N/m) say nothing of stability.
        if den.overflows() {
            return Err(Unbounded::Overflow);
        }
        let Some(n) = den.degree() else {
            return Err(Unbounded::NotAsymptoticallyStable);
        };
        if a[0] == 0.0 {
            return Err(Unbounded::PoleAtOrigin);
        }
        if n > MAX_ORDER {
            return Err(Unbounded::OrderTooHigh);
        }
        // Where Routh's test loses its digits, neither answer can be shown.
        stability(a)?;
        let w0 = pow2_root(a[0] / a[n], n);
        let lead = a[n] * w0.powi(n as i32);
        let mut scaled = [0.0; MAX_ORDER + 1];
        let mut w = 1.0 / lead;
        for (s, &c) in scaled.iter_mut().zip(a) {
            *s = c * w;
            w *= w0;
        }
        let mut lu = [0.0; MAX_ORDER * MAX_ORDER];
        h2_matrix(&scaled[..=n], |i, j, v| lu[i * n + j] = v);
        let mut perm = [0u8; MAX_ORDER];
        for (i, p) in perm.iter_mut().enumerate().take(n) {
            *p = i as u8;
        }
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| lu[i * n + k].abs().total_cmp(&lu[j * n + k].abs()))
                .unwrap_or(k);
            if p != k {
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
                perm.swap(k, p);
            }
            let d = lu[k * n + k];
            for i in k + 1..n {
                let f = lu[i * n + k] / d;
                lu[i * n + k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        lu[i * n + j] -= f * lu[k * n + j];
                    }
                }
            }
        }
        let mut inv_diag = [0.0; MAX_ORDER];
        for (i, d) in inv_diag.iter_mut().enumerate().take(n) {
            *d = 1.0 / lu[i * n + i];
        }
        Ok(Self {
            n,
            w0,
            lead,
            lu,
            inv_diag,
            perm,
            den: scaled,
        })
    }

    /// `‖num/den‖₂²`, or why it is infinite.
    pub fn norm_squared(&self, num: &Poly) -> Result<f64, Unbounded> {
        Ok(self.system(num)?.map_or(0.0, |s| s.h2))
    }

    /// [`H2Solver::norm_squared`] for `num`, with a first-order bound on
    /// its relative error: the componentwise (Skeel)
    /// sensitivity of the solved component to the backward error of the
    /// refined solve (`(n + 1)·u·|M|`, Skeel 1980) and the rounding of `c`,
    /// `u·Σᵢ |yᵢ|((n + 1)|M||x| + |c|)ᵢ / |x_{n−1}|` with `y` the last row
    /// of `M⁻¹` — or the relative size of the refinement step, if larger:
    /// the theorem holds only where refinement converges, and a large step
    /// says it may not have. Invariant to the scaling of the rows, so much
    /// tighter than a normwise condition number — except where that number
    /// times `u` reaches 1e-3: then the estimate, computed from the same
    /// factors, is itself unreliable, and the normwise bound is taken when
    /// larger. Large for nearly undamped modes many decades apart; `0` for
    /// a zero numerator.
    pub fn norm_squared_with_bound(&self, num: &Poly) -> Result<(f64, f64), Unbounded> {
        let Some(sys) = self.system(num)? else {
            return Ok((0.0, 0.0));
        };
        let n = self.n;
        let mut m = [0.0; MAX_ORDER * MAX_ORDER];
        h2_matrix(&self.den[..=n], |i, j, v| m[i * n + j] = v);
        let y = self.solve_transposed(n - 1);
        let mut sum = 0.0;
        for i in 0..n {
            let mx: f64 = (0..n).map(|j| (m[i * n + j] * sys.x[j]).abs()).sum();
            sum += y[i].abs() * ((n + 1) as f64 * mx + sys.c_abs[i]);
        }
        let componentwise = (f64::EPSILON * sum / sys.x[n - 1].abs()).max(sys.correction);
        // `y` and `x` come from the same factors: when `M` is so
        // ill-conditioned that they may have few right digits, so may the
        // estimate, and the normwise bound `‖M‖₁‖M⁻¹‖₁·u` takes over.
        let norm = (0..n)
            .map(|j| (0..n).map(|i| m[i * n + j].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let inv_norm = (0..n)
            .map(|j| {
                let mut e = [0.0; MAX_ORDER];
                e[j] = 1.0;
                self.solve(&e)[..n].iter().map(|v| v.abs()).sum::<f64>()
            })
            .fold(0.0, f64::max);
        let normwise = norm * inv_norm * f64::EPSILON;
        let bound = if normwise < 1e-3 {
            componentwise
        } else {
            componentwise.max(normwise)
        };
        Ok((sys.h2, bound))
    }

    /// The scaled right-hand side and solution for `num` (`None` for the
    /// zero numerator), or why the norm is infinite.
    fn system(&self, num: &Poly) -> Result<Option<System>, Unbounded> {
        let n = self.n;
        match num.degree() {
            None => return Ok(None),
            Some(d) if d > n => return Err(Unbounded::Improper),
            Some(d) if d == n => return Err(Unbounded::DirectFeedthrough),
            _ => {}
        }
        let b = num.coeffs();
        let mut scaled = [0.0; MAX_ORDER];
        let mut w = 1.0 / self.lead;
        let mut bmax = 0.0f64;
        for (s, &c) in scaled.iter_mut().zip(b) {
            *s = c * w;
            bmax = bmax.max(s.abs());
            w *= self.w0;
        }
        let inv = 1.0 / bmax;
        for s in &mut scaled[..b.len()] {
            *s *= inv;
        }
        let abs = scaled.map(f64::abs);
        let mut c = [0.0; MAX_ORDER];
        let mut c_abs = [0.0; MAX_ORDER];
        for m in 0..n {
            c[m] = h2_rhs(&scaled[..b.len()], m);
            c_abs[m] = h2_rhs_abs(&abs[..b.len()], m);
        }
        let mut x = self.solve(&c);
        // One step of iterative refinement in working precision: it makes
        // the elimination componentwise backward stable (Skeel 1980), so
        // the error is governed by `M` itself, not by growth in `L` and `U`.
        let mut mx = [0.0; MAX_ORDER];
        h2_matrix(&self.den[..=n], |i, j, v| mx[i] += v * x[j]);
        let r: [f64; MAX_ORDER] = std::array::from_fn(|i| c[i] - mx[i]);
        let dx = self.solve(&r);
        for (xi, di) in x.iter_mut().zip(&dx).take(n) {
            *xi += di;
        }
        let correction = (dx[n - 1] / x[n - 1]).abs();
        let h2 = x[n - 1] * self.w0 * bmax * bmax;
        // A denominator that passed Routh's test in floating point while
        // `M` is singular to working precision (an exact pole pair on the
        // imaginary axis, or modes decades apart) gives no finite,
        // nonnegative norm, and none is claimed.
        if h2.is_finite() && h2 >= 0.0 {
            Ok(Some(System {
                x,
                c_abs,
                correction,
                h2,
            }))
        } else {
            Err(Unbounded::NumericallySingular)
        }
    }

    /// Solves `M x = c` with the stored factors.
    fn solve(&self, c: &[f64; MAX_ORDER]) -> [f64; MAX_ORDER] {
        let n = self.n;
        let mut x = [0.0; MAX_ORDER];
        for (i, xi) in x.iter_mut().enumerate().take(n) {
            *xi = c[self.perm[i] as usize];
        }
        let lu = &self.lu;
        for i in 1..n {
            let s: f64 = (0..i).map(|j| lu[i * n + j] * x[j]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| lu[i * n + j] * x[j]).sum();
            x[i] = (x[i] - s) * self.inv_diag[i];
        }
        x
    }

    /// Row `k` of `M⁻¹`: solves `Mᵀ y = e_k` with the stored factors
    /// (`PM = LU`, so `Mᵀ = UᵀLᵀP`).
    fn solve_transposed(&self, k: usize) -> [f64; MAX_ORDER] {
        let n = self.n;
        let lu = &self.lu;
        let mut z = [0.0; MAX_ORDER];
        z[k] = 1.0;
        for i in 0..n {
            let s: f64 = (0..i).map(|j| lu[j * n + i] * z[j]).sum();
            z[i] = (z[i] - s) * self.inv_diag[i];
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| lu[j * n + i] * z[j]).sum();
            z[i] -= s;
        }
        let mut y = [0.0; MAX_ORDER];
        for i in 0..n {
            y[self.perm[i] as usize] = z[i];
        }
        y
    }
}

/// The solved H2 system of one numerator.
struct System {
    /// Solution of `M x = c`.
    x: [f64; MAX_ORDER],
    /// `Σ |bᵢ||b_l|` over the products making `c_m`: bounds its rounding.
    c_abs: [f64; MAX_ORDER],
    /// Relative size of the refinement step in `x_{n−1}`: the error of the
    /// unrefined solve, an upper estimate of the refined one's.
    correction: f64,
    /// `‖num/den‖₂²`.
    h2: f64,
}

/// Relative error bound above which a result is reported as ill-conditioned.
pub const ILL_CONDITIONED: f64 = 1e-8;

/// The minors of the first `rows` rows of `m` over every subset of its
/// columns (`minors[set]` for `|set|` up to `rows`), by expansion over
/// column subsets without division (`O(n 2ⁿ)`), valid in any [`Ring`].
fn leading_minors<R: Ring>(m: &[Vec<R>], rows: usize) -> Vec<R> {
    let n = m.len();
    let mut minors: Vec<R> = vec![R::zero(); 1 << n];
    minors[0] = R::constant(1.0);
    for set in 0usize..(1 << n) {
        let row = set.count_ones() as usize;
        if row >= rows || minors[set].is_zero() {
            continue;
        }
        for (j, entry) in m[row].iter().enumerate() {
            if set & (1 << j) == 0 && !entry.is_zero() {
                add_expansion(&mut minors, set, j, entry);
            }
        }
    }
    minors
}

/// `minors[set ∪ {j}] ±= minors[set]·entry`, the sign that of the columns
/// of `set` after `j`.
fn add_expansion<R: Ring>(minors: &mut [R], set: usize, j: usize, entry: &R) {
    let above = (set >> (j + 1)).count_ones();
    let term = minors[set].clone() * entry;
    let target = set | (1 << j);
    let sum = std::mem::replace(&mut minors[target], R::zero());
    minors[target] = if above % 2 == 1 {
        sum - term
    } else {
        sum + term
    };
}

/// The determinant of `m` with its last row replaced by `last`, from the
/// [`leading_minors`] of its other rows: so matrices that differ only in
/// their last row share the expensive part.
fn with_last_row<R: Ring>(minors: &[R], last: &[R]) -> R {
    let full = (1usize << last.len()) - 1;
    let mut det = R::zero();
    // in the order the expansion over ascending column sets adds them
    for (j, entry) in last.iter().enumerate().rev() {
        let set = full & !(1 << j);
        if minors[set].is_zero() || entry.is_zero() {
            continue;
        }
        let term = minors[set].clone() * entry;
        det = if (set >> (j + 1)).count_ones() % 2 == 1 {
            det - term
        } else {
            det + term
        };
    }
    det
}

/// Determinant without division (expansion over column subsets, `O(n 2ⁿ)`),
/// valid in any [`Ring`].
pub fn determinant<R: Ring>(m: &[Vec<R>]) -> R {
    match m.len() {
        0 => R::constant(1.0),
        n => with_last_row(&leading_minors(m, n - 1), &m[n - 1]),
    }
}

/// `‖T‖₂²` as an exact rational function of the parameters, for a transfer
/// function whose coefficients are parameter polynomials.
///
/// Fails with [`Unbounded`] when the structure has direct feedthrough or a
/// pole at the origin for generic parameter values. Stability is not decided
/// here (it depends on the values): evaluate only where
/// [`h2_squared`] of the numeric transfer function is finite.
pub fn h2_squared_rational(tf: &Tf<MultiPoly>) -> Result<Rational, Unbounded> {
    let den = tf.den.coeffs();
    let n = den.len() - 1;
    match tf.num.degree() {
        None => {
            return Ok(Rational {
                num: MultiPoly::zero(),
                den: MultiPoly::constant(1.0),
            });
        }
        Some(d) if d > n => return Err(Unbounded::Improper),
        Some(d) if d == n => return Err(Unbounded::DirectFeedthrough),
        _ => {}
    }
    if den[0].is_zero() {
        return Err(Unbounded::PoleAtOrigin);
    }
    // Scale first, as the numeric solver does, or high-order expansions
    // overflow: s = ω₀σ with a power of two ω₀ balancing the end
    // coefficients at the origin of the variables, and numerator and
    // denominator divided by their largest coefficient there. With
    // T'(σ) = (c_d/c_n)·T(ω₀σ), ‖T‖² = ω₀·(c_n/c_d)²·‖T'‖².
    let at0 = |p: &MultiPoly| p.constant_term().abs();
    let (a0, an) = (at0(&den[0]), at0(&den[n]));
    let w0 = if a0 > 0.0 && an > 0.0 {
        2f64.powi(((a0 / an).log2() / n as f64).round() as i32)
    } else {
        1.0
    };
    let scaled = |p: &[MultiPoly]| -> (Vec<MultiPoly>, f64) {
        let mut w = 1.0;
        let q: Vec<MultiPoly> = p
            .iter()
            .map(|c| {
                let v = c.clone() * &MultiPoly::constant(w);
                w *= w0;
                v
            })
            .collect();
        let big = q.iter().map(at0).fold(0.0, f64::max);
        let c = if big > 0.0 { big } else { 1.0 };
        (
            q.into_iter()
                .map(|v| v * &MultiPoly::constant(1.0 / c))
                .collect(),
            c,
        )
    };
    let (den_s, c_d) = scaled(den);
    let (num_s, c_n) = scaled(tf.num.coeffs());
    // Transposed, so that the numerator's matrix (the last column replaced
    // by the right-hand side) differs in the last row: both determinants
    // share every minor of the other rows, computed once.
    let mut mt = vec![vec![MultiPoly::zero(); n]; n];
    h2_matrix(&den_s, |i, j, v| mt[j][i] = v);
    let minors = leading_minors(&mt, n - 1);
    let rhs: Vec<MultiPoly> = (0..n).map(|i| h2_rhs(&num_s, i)).collect();
    let (mut num, mut den) = (
        with_last_row(&minors, &rhs),
        with_last_row(&minors, &mt[n - 1]) * &den_s[n],
    );
    // Where a variable at 0 drops a root of the denominator (its leading or
    // its constant coefficient has a factor of it: an inerter, or the
    // spring, of a spring–inerter branch in series free from 0), both
    // determinants have a power of it as a factor in exact arithmetic,
    // which rounding hides from the optimiser's cancellation: the lowest
    // powers come out as sums that should cancel and leave rounding. So
    // where a variable at 0 leaves the system lossless (a damper free from 0
    // in a car with no other damping: the determinant has a factor of it
    // though no coefficient of the denominator has), seen as a lowest power
    // of the determinant's that is rounding-sized against its largest
    // coefficient. The same expansions in magnitudes bound that rounding,
    // and a lowest power whose every term (in both) is below it is
    // completed to zero, until a power with a term above it is left. (Only
    // there: elsewhere the second expansion would double the time and
    // memory of the largest.)
    let vanishing: Vec<usize> = {
        let factor = |c: &MultiPoly| c.monomial_gcd(c);
        let (low, high) = (factor(&den_s[0]), factor(&den_s[n]));
        let largest = den.max_abs_coeff();
        let lossless = |i: usize| {
            den.order_in(i).is_some_and(|k| {
                den.terms()
                    .filter(|(m, _)| m.get(i).copied().unwrap_or(0) == k)
                    .all(|(_, c)| c.abs() <= ROUNDING * largest)
                    && den.degree_in(i) > u32::from(k)
            })
        };
        let variables = den.terms().map(|(m, _)| m.len()).max().unwrap_or(0);
        (0..variables.max(low.len()).max(high.len()))
            .filter(|&i| {
                low.get(i).is_some_and(|&e| e > 0)
                    || high.get(i).is_some_and(|&e| e > 0)
                    || lossless(i)
            })
            .collect()
    };
    if !vanishing.is_empty() {
        let magnitudes = |row: &[MultiPoly]| -> Vec<Magnitude> {
            row.iter().map(|c| Magnitude(c.abs())).collect()
        };
        let mt_abs: Vec<Vec<Magnitude>> = mt.iter().map(|r| magnitudes(r)).collect();
        let minors_abs = leading_minors(&mt_abs, n - 1);
        let num_abs = magnitudes(&num_s);
        let rhs_abs: Vec<Magnitude> = (0..n).map(|i| h2_rhs(&num_abs, i)).collect();
        let num_sums = with_last_row(&minors_abs, &rhs_abs).0;
        let den_sums = with_last_row(&minors_abs, &mt_abs[n - 1]).0 * &den_s[n].abs();
        for i in vanishing {
            while let Some(k) = num.order_in(i).into_iter().chain(den.order_in(i)).min() {
                let rest =
                    |p: &MultiPoly| p.terms().any(|(m, _)| m.get(i).copied().unwrap_or(0) > k);
                let noise = num.is_rounding_at(i, k, &num_sums, ROUNDING)
                    && den.is_rounding_at(i, k, &den_sums, ROUNDING);
                if !(noise && rest(&num) && rest(&den)) {
                    break;
                }
                num = num.without_order(i, k);
                den = den.without_order(i, k);
            }
        }
    }
    let factor = w0 * (c_n / c_d) * (c_n / c_d);
    Ok(Rational {
        num: num * &MultiPoly::constant(factor),
        den,
    })
}

/// Relative size below which a coefficient of an H2 determinant is
/// rounding: 2⁻⁴⁰ of the sum of magnitudes it comes from, 4 096 machine
/// epsilons — the expansions are at most 16 rows deep, each a sum
/// of products, so their rounding is far smaller (it is near one unit
/// where seen), while a whole power of real coefficients that small would
/// carry no correct digit.
const ROUNDING: f64 = 1.0 / (1u64 << 40) as f64;

/// A polynomial of magnitudes: subtraction adds, so that an expansion run
/// in it gives, per coefficient, the sum of the magnitudes of the terms
/// the signed expansion adds and subtracts.
#[derive(Clone, PartialEq)]
struct Magnitude(MultiPoly);

impl Ring for Magnitude {
    fn zero() -> Self {
        Magnitude(MultiPoly::zero())
    }
    fn constant(value: f64) -> Self {
        Magnitude(MultiPoly::constant(value.abs()))
    }
    fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
}

impl std::ops::Add for Magnitude {
    type Output = Magnitude;
    fn add(self, rhs: Magnitude) -> Magnitude {
        Magnitude(self.0 + &rhs.0)
    }
}

impl<'a> std::ops::Add<&'a Magnitude> for Magnitude {
    type Output = Magnitude;
    fn add(self, rhs: &'a Magnitude) -> Magnitude {
        Magnitude(self.0 + &rhs.0)
    }
}

impl std::ops::Sub for Magnitude {
    type Output = Magnitude;
    // a magnitude bound: what is subtracted adds to it
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn sub(self, rhs: Magnitude) -> Magnitude {
        Magnitude(self.0 + &rhs.0)
    }
}

impl std::ops::Neg for Magnitude {
    type Output = Magnitude;
    fn neg(self) -> Magnitude {
        self
    }
}

impl std::ops::Mul for Magnitude {
    type Output = Magnitude;
    fn mul(self, rhs: Magnitude) -> Magnitude {
        Magnitude(self.0 * &rhs.0)
    }
}

impl<'a> std::ops::Mul<&'a Magnitude> for Magnitude {
    type Output = Magnitude;
    fn mul(self, rhs: &'a Magnitude) -> Magnitude {
        Magnitude(self.0 * &rhs.0)
    }
}

/// Random road whose vertical velocity is white noise (Smith & Wang 2004):
/// displacement spectrum `κ/n²` in spatial frequency `n` (cycle/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Road {
    /// Roughness `κ` (m³/cycle).
    pub roughness: f64,
    /// Vehicle speed `V` (m/s).
    pub speed: f64,
}

impl Road {
    /// Smith & Wang's road: `κ = 5·10⁻⁷ m³/cycle` at `V = 25 m/s`.
    pub const SMITH_WANG: Road = Road {
        roughness: 5e-7,
        speed: 25.0,
    };

    /// Factor from `‖T‖₂` (road velocity to output) to r.m.s. output:
    /// `2π·√(κV)`.
    pub fn rms_factor(&self) -> f64 {
        // √κ·√V: the product κV may overflow where the factor does not.
        2.0 * std::f64::consts::PI * self.roughness.sqrt() * self.speed.sqrt()
    }

    /// One-sided power spectral density per hertz of the road velocity,
    /// `8π²κV` ((m/s)²/Hz): times `|T(j2πf)|²` it gives the density of the
    /// output whose velocity transfer function is `T`.
    pub fn velocity_density(&self) -> f64 {
        use std::f64::consts::PI;
        8.0 * PI * PI * self.roughness * self.speed
    }

    /// r.m.s. of an output whose velocity transfer function is `tf`.
    pub fn rms(&self, tf: &Tf) -> Result<f64, Unbounded> {
        Unbounded::check(self.rms_factor() * h2_squared(tf)?.sqrt())
    }
}
