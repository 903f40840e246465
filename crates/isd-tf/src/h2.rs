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
            Unbounded::OrderTooHigh => "the model order exceeds the solver's limit of 16",
        })
    }
}

impl std::error::Error for Unbounded {}

/// Builds the `n × n` system `M x = c` whose solution gives `‖B/A‖₂²`.
/// `a` has `n + 1` coefficients, `b` at most `n`; entries go to `put`.
fn h2_system<R: Ring>(
    a: &[R],
    b: &[R],
    mut put: impl FnMut(usize, usize, R),
    mut rhs: impl FnMut(usize, R),
) {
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
        let mut c = R::zero();
        for i in 0..b.len().min(2 * m + 1) {
            let l = 2 * m - i;
            if l < b.len() {
                let t = b[i].clone() * &b[l];
                c = if l % 2 == 1 { c - t } else { c + t };
            }
        }
        rhs(m, c);
    }
}

/// Classifies the transfer function; `Ok(())` when its H2 norm is finite.
fn check_bounded(num_degree: Option<usize>, den: &[f64]) -> Result<(), Unbounded> {
    let n = den.len() - 1;
    match num_degree {
        Some(d) if d > n => return Err(Unbounded::Improper),
        Some(d) if d == n => return Err(Unbounded::DirectFeedthrough),
        _ => {}
    }
    if den[0] == 0.0 {
        return Err(Unbounded::PoleAtOrigin);
    }
    if n > MAX_ORDER {
        return Err(Unbounded::OrderTooHigh);
    }
    if !is_hurwitz(den) {
        return Err(Unbounded::NotAsymptoticallyStable);
    }
    Ok(())
}

/// Routh's test: `true` when every root of `den` (ascending coefficients) is
/// in the open left half-plane.
pub fn is_hurwitz(den: &[f64]) -> bool {
    let n = den.len() - 1;
    if n > MAX_ORDER {
        return false;
    }
    let sign = den[n].signum();
    // Routh rows in descending powers, two at a time.
    let mut r0 = [0.0; MAX_ORDER / 2 + 2];
    let mut r1 = [0.0; MAX_ORDER / 2 + 2];
    for k in 0..=n {
        let v = den[n - k] * sign;
        if v <= 0.0 {
            return false;
        }
        if k % 2 == 0 {
            r0[k / 2] = v;
        } else {
            r1[k / 2] = v;
        }
    }
    for row in 1..n {
        let pivot = r1[0];
        if pivot <= 0.0 || !pivot.is_finite() {
            return false;
        }
        let ratio = r0[0] / pivot;
        let len = (n - row) / 2 + 1;
        let mut next = [0.0; MAX_ORDER / 2 + 2];
        for i in 0..len {
            next[i] = r0[i + 1] - ratio * r1[i + 1];
        }
        r0 = r1;
        r1 = next;
    }
    r1[0] > 0.0 || n == 0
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
    let den = tf.den.coeffs();
    check_bounded(tf.num.degree(), den)?;
    let num = tf.num.coeffs();
    if num.is_empty() {
        return Ok(0.0);
    }
    let n = den.len() - 1;
    // Scale frequency (s = ω₀σ) so that the denominator's end coefficients
    // balance, and normalise both polynomials.
    let w0 = (den[0] / den[n]).abs().powf(1.0 / n as f64);
    let mut a = [0.0; MAX_ORDER + 1];
    let mut b = [0.0; MAX_ORDER];
    let mut w = 1.0;
    let lead = den[n] * w0.powi(n as i32);
    for i in 0..=n {
        a[i] = den[i] * w / lead;
        if i < num.len() {
            b[i] = num[i] * w / lead;
        }
        w *= w0;
    }
    let bmax = b[..num.len()].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for x in &mut b[..num.len()] {
        *x /= bmax;
    }
    let mut m = [[0.0; MAX_ORDER]; MAX_ORDER];
    let mut c = [0.0; MAX_ORDER];
    h2_system(
        &a[..=n],
        &b[..num.len()],
        |i, j, v| m[i][j] = v,
        |i, v| c[i] = v,
    );
    let x = solve_last(&mut m, &mut c, n);
    Ok(x * w0 * bmax * bmax)
}

/// Gaussian elimination with partial pivoting on the leading `n × n` block;
/// returns the last unknown.
fn solve_last(m: &mut [[f64; MAX_ORDER]; MAX_ORDER], c: &mut [f64; MAX_ORDER], n: usize) -> f64 {
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        m.swap(k, p);
        c.swap(k, p);
        let d = m[k][k];
        for i in k + 1..n {
            let f = m[i][k] / d;
            if f != 0.0 {
                for j in k..n {
                    m[i][j] -= f * m[k][j];
                }
                c[i] -= f * c[k];
            }
        }
    }
    let mut x = [0.0; MAX_ORDER];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * x[j]).sum();
        x[k] = (c[k] - s) / m[k][k];
    }
    x[n - 1]
}

/// Determinant without division (expansion over column subsets, `O(n 2ⁿ)`),
/// valid in any [`Ring`].
pub fn determinant<R: Ring>(m: &[Vec<R>]) -> R {
    let n = m.len();
    let mut minors: Vec<R> = vec![R::zero(); 1 << n];
    minors[0] = R::constant(1.0);
    for set in 0usize..(1 << n) {
        let row = set.count_ones() as usize;
        if row >= n || minors[set].is_zero() {
            continue;
        }
        for (j, entry) in m[row].iter().enumerate() {
            if set & (1 << j) != 0 || entry.is_zero() {
                continue;
            }
            let above = (set >> (j + 1)).count_ones();
            let term = minors[set].clone() * entry;
            let target = set | (1 << j);
            minors[target] = if above % 2 == 1 {
                minors[target].clone() - term
            } else {
                minors[target].clone() + term
            };
        }
    }
    minors[(1 << n) - 1].clone()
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
    let mut m = vec![vec![MultiPoly::zero(); n]; n];
    let mut c = vec![MultiPoly::zero(); n];
    h2_system(den, tf.num.coeffs(), |i, j, v| m[i][j] = v, |i, v| c[i] = v);
    let det_m = determinant(&m);
    for (row, ci) in m.iter_mut().zip(c) {
        row[n - 1] = ci;
    }
    Ok(Rational {
        num: determinant(&m),
        den: det_m * &den[n],
    })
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
        2.0 * std::f64::consts::PI * (self.roughness * self.speed).sqrt()
    }

    /// r.m.s. of an output whose velocity transfer function is `tf`.
    pub fn rms(&self, tf: &Tf) -> Result<f64, Unbounded> {
        Ok(self.rms_factor() * h2_squared(tf)?.sqrt())
    }
}
