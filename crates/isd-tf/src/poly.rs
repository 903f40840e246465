//! Univariate polynomials in the Laplace variable `s`, with coefficients in a [`Ring`].

use crate::ring::Ring;
use num_complex::Complex64;
use smallvec::{SmallVec, smallvec};
use std::ops::{Add, Mul, Neg, Sub};

/// A polynomial `c[0] + c[1] s + c[2] s² + …` (ascending powers).
///
/// Trailing coefficients that are exactly zero are removed, so [`Poly::degree`]
/// is the exact degree: a parameter that is exactly zero (no inerter) lowers it.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly<R: Ring = f64> {
    coeffs: Coeffs<R>,
}

/// Inline storage: quarter-car polynomials stay on the stack (no allocation
/// on the numeric hot paths).
type Coeffs<R> = SmallVec<[R; 12]>;

impl<R: Ring> Poly<R> {
    /// From ascending coefficients.
    pub fn new(coeffs: impl IntoIterator<Item = R>) -> Self {
        Self::trimmed(coeffs.into_iter().collect())
    }

    fn trimmed(mut coeffs: Coeffs<R>) -> Self {
        while coeffs.last().is_some_and(Ring::is_zero) {
            coeffs.pop();
        }
        Self { coeffs }
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self {
            coeffs: SmallVec::new(),
        }
    }

    /// A constant polynomial.
    pub fn constant(c: R) -> Self {
        Self::new([c])
    }

    /// Ascending coefficients, without trailing zeros.
    pub fn coeffs(&self) -> &[R] {
        &self.coeffs
    }

    /// Coefficient of `s^i` (zero beyond the degree).
    pub fn coeff(&self, i: usize) -> R {
        self.coeffs.get(i).cloned().unwrap_or_else(R::zero)
    }

    /// Exact degree; `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coeffs.len().checked_sub(1)
    }

    /// `true` for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Multiplies by `s^k` (exact: only shifts coefficients).
    pub fn shift(&self, k: usize) -> Self {
        if self.is_zero() {
            return Self::zero();
        }
        let mut c: Coeffs<R> = smallvec![R::zero(); k];
        c.extend(self.coeffs.iter().cloned());
        Self { coeffs: c }
    }

    /// Divides by `s^k`, which must be an exact factor.
    ///
    /// # Panics
    /// If one of the `k` lowest coefficients is not exactly zero; callers build
    /// such factors by [`Poly::shift`], so that never happens on valid models.
    pub fn unshift(&self, k: usize) -> Self {
        assert!(
            self.coeffs.iter().take(k).all(Ring::is_zero),
            "s^{k} is not an exact factor"
        );
        Self::new(self.coeffs.iter().skip(k).cloned())
    }

    /// Multiplies every coefficient by `c`.
    pub fn scale(&self, c: &R) -> Self {
        let mut out = self.coeffs.clone();
        for a in &mut out {
            *a = a.clone() * c;
        }
        Self::trimmed(out)
    }

    /// Maps the coefficients into another ring (for example evaluates
    /// parameter polynomials at a point).
    pub fn map<S: Ring>(&self, f: impl Fn(&R) -> S) -> Poly<S> {
        Poly::new(self.coeffs.iter().map(f))
    }
}

impl Poly<f64> {
    /// Value at a real point (Horner).
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }

    /// Value at a complex point (Horner).
    pub fn eval_complex(&self, z: Complex64) -> Complex64 {
        self.coeffs
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * z + c)
    }

    /// Value on the imaginary axis, `p(jω)`, from the even and odd parts in
    /// `ω²` (two real Horner passes: cheaper than complex arithmetic).
    pub fn eval_jw(&self, omega: f64) -> Complex64 {
        let w2 = -omega * omega;
        let (mut even, mut odd) = (0.0, 0.0);
        for (i, &c) in self.coeffs.iter().enumerate().rev() {
            if i % 2 == 0 {
                even = even * w2 + c;
            } else {
                odd = odd * w2 + c;
            }
        }
        Complex64::new(even, odd * omega)
    }

    /// `log10 |p(jω)|` and `arg p(jω)` (radians) at `ω = 2π·f_hz`, for any
    /// finite `f_hz > 0`: the power of `jω` that dominates is factored out
    /// (the lowest below 1 rad/s, the highest above), so neither an
    /// underflowed `ω²ᵏ` nor an overflowed `ωⁿ` (nor `ω` itself, beyond
    /// 2.9e307 Hz) loses it. `None` for the zero polynomial, or where even
    /// the scaled value leaves the floating-point range (coefficients there).
    pub fn log_jw(&self, f_hz: f64) -> Option<(f64, f64)> {
        let (log_w, power, value, _) = self.scaled_jw(f_hz)?;
        let m = value.norm();
        (m.is_finite() && m > 0.0 && log_w.is_finite()).then(|| {
            (
                power as f64 * log_w + m.log10(),
                value.arg() + power as f64 * std::f64::consts::FRAC_PI_2,
            )
        })
    }

    /// `log10 |p(jω)| − log10 Σ|aᵢ|ωⁱ`: how much of its terms' size the
    /// value keeps (about −16 where they cancel to rounding: a zero of `p`
    /// on the axis, as far as double precision can tell). `None` as
    /// [`Poly::log_jw`].
    pub fn kept_jw(&self, f_hz: f64) -> Option<f64> {
        let (_, _, value, terms) = self.scaled_jw(f_hz)?;
        (terms > 0.0 && terms.is_finite()).then(|| value.norm().log10() - terms.log10())
    }

    /// `p(jω)` divided by its dominant power of `jω`, with that power, `log10
    /// ω` and the same division of `Σ|aᵢ|ωⁱ`.
    fn scaled_jw(&self, f_hz: f64) -> Option<(f64, usize, Complex64, f64)> {
        let c = &self.coeffs;
        let low = c.iter().position(|&a| a != 0.0)?;
        let high = c.iter().rposition(|&a| a != 0.0)?;
        let used = &c[low..=high];
        let log_w = std::f64::consts::TAU.log10() + f_hz.log10();
        Some(if log_w <= 0.0 {
            // p = (jω)^low · Σ c[low + i] (jω)^i
            let w = std::f64::consts::TAU * f_hz;
            let s = Complex64::new(0.0, w);
            let v = used
                .iter()
                .rev()
                .fold(Complex64::from(0.0), |v, &a| v * s + a);
            let t = used.iter().rev().fold(0.0, |t, &a| t * w + a.abs());
            (log_w, low, v, t)
        } else {
            // p = (jω)^high · Σ c[high − i] (1/jω)^i
            let u = (1.0 / std::f64::consts::TAU) / f_hz;
            let s = Complex64::new(0.0, -u);
            let v = used.iter().fold(Complex64::from(0.0), |v, &a| v * s + a);
            let t = used.iter().fold(0.0, |t, &a| t * u + a.abs());
            (log_w, high, v, t)
        })
    }

    /// The derivative `dp/ds`.
    pub fn derivative(&self) -> Self {
        Self::new(
            self.coeffs
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, &c)| c * i as f64),
        )
    }
}

impl<R: Ring> Add for &Poly<R> {
    type Output = Poly<R>;
    fn add(self, rhs: &Poly<R>) -> Poly<R> {
        let (long, short) = if self.coeffs.len() >= rhs.coeffs.len() {
            (self, rhs)
        } else {
            (rhs, self)
        };
        let mut c = long.coeffs.clone();
        for (a, b) in c.iter_mut().zip(&short.coeffs) {
            *a = a.clone() + b;
        }
        Poly::trimmed(c)
    }
}

impl<R: Ring> Sub for &Poly<R> {
    type Output = Poly<R>;
    fn sub(self, rhs: &Poly<R>) -> Poly<R> {
        self + &(-rhs)
    }
}

impl<R: Ring> Mul for &Poly<R> {
    type Output = Poly<R>;
    fn mul(self, rhs: &Poly<R>) -> Poly<R> {
        if self.is_zero() || rhs.is_zero() {
            return Poly::zero();
        }
        let mut c: Coeffs<R> = smallvec![R::zero(); self.coeffs.len() + rhs.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in rhs.coeffs.iter().enumerate() {
                c[i + j] = c[i + j].clone() + a.clone() * b;
            }
        }
        Poly::trimmed(c)
    }
}

impl<R: Ring> Neg for &Poly<R> {
    type Output = Poly<R>;
    fn neg(self) -> Poly<R> {
        let mut c = self.coeffs.clone();
        for a in &mut c {
            *a = -a.clone();
        }
        Poly { coeffs: c }
    }
}

impl Poly<f64> {
    /// `true` when a coefficient is beyond the floating-point range (`inf`
    /// or NaN from parameters near 1e308): nothing computed from it means anything.
    pub fn overflows(&self) -> bool {
        self.coeffs.iter().any(|c| !c.is_finite())
    }

    /// All complex roots, from the eigenvalues of the balanced companion
    /// matrix (faer), each polished by Newton's method on the polynomial.
    ///
    /// The variable is scaled first (`s = ω₀σ` with `ω₀ = |c₀/cₙ|^(1/n)`) so
    /// that the companion matrix is well balanced; exact zero roots (a zero
    /// constant term) are returned exactly. `None` when the eigenvalue
    /// iteration does not converge (coefficients spanning hundreds of orders
    /// of magnitude).
    ///
    /// Roots of very different sizes (a spring of 1e-200 N/m beside the
    /// tyre: moduli 1e-204 and 1e2) are found in groups: the upper convex
    /// hull of `(k, log|c_k|)` (the Newton polygon) tells each group's
    /// modulus, and each group is solved from its own balanced
    /// sub-polynomial before Newton polishes every root on the whole.
    pub fn roots(&self) -> Option<Vec<Complex64>> {
        let Some(n) = self.degree() else {
            return Some(Vec::new());
        };
        let zeros = self.coeffs.iter().take_while(|c| **c == 0.0).count();
        let mut roots = vec![Complex64::new(0.0, 0.0); zeros];
        let reduced = self.unshift(zeros);
        let m = n - zeros;
        if m == 0 {
            return Some(roots);
        }
        let dp = reduced.derivative();
        let groups = newton_groups(reduced.coeffs());
        // A group's roots start off by the neglected neighbours (a relative
        // 1e-12 or less): more Newton steps than for the whole polynomial.
        // Their corrections are up to 2^-SPLIT_BITS relative, so a larger step
        // is allowed than the 1e-3 that guards the whole polynomial's.
        let (steps, guard) = if groups.len() == 1 {
            (3, 1e-3)
        } else {
            (12, 0.1)
        };
        for (lo, hi) in groups {
            let c = &reduced.coeffs()[lo..=hi];
            let scale = (c[0] / c[hi - lo]).abs().powf(1.0 / (hi - lo) as f64);
            for z in Poly::new(c.iter().copied()).balanced_roots(hi - lo)? {
                roots.push(polish(&reduced, &dp, z, scale, (steps, guard)));
            }
        }
        roots.iter().all(|z| z.is_finite()).then_some(roots)
    }

    /// The `m` roots of this polynomial (degree `m`, `c₀ ≠ 0`) from the
    /// companion matrix scaled by `ω₀ = |c₀/cₘ|^(1/m)`.
    fn balanced_roots(&self, m: usize) -> Option<Vec<Complex64>> {
        let c = self.coeffs();
        let w0 = (c[0] / c[m]).abs().powf(1.0 / m as f64);
        // monic scaled polynomial: σ^m + Σ d_i σ^i, d_i = c_i ω₀^(i-m) / c_m
        let d: Vec<f64> = (0..m)
            .map(|i| c[i] / c[m] * w0.powi(i as i32 - m as i32))
            .collect();
        let companion = faer::Mat::<f64>::from_fn(m, m, |i, j| {
            if j == m - 1 {
                -d[i]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        let eig = companion.eigenvalues().ok()?;
        Some(
            eig.into_iter()
                .map(|z| Complex64::new(z.re, z.im) * w0)
                .collect(),
        )
    }
}

/// Up to `steps` Newton steps on `p` from `z`, each kept only while it is a
/// correction below `guard` times `|z|` or the group's modulus `scale` (a
/// step that would jump to another root is refused).
fn polish(
    p: &Poly,
    dp: &Poly,
    mut z: Complex64,
    scale: f64,
    (steps, guard): (usize, f64),
) -> Complex64 {
    for _ in 0..steps {
        let f = p.eval_complex(z);
        let g = dp.eval_complex(z);
        if g.norm() == 0.0 {
            break;
        }
        // The plain quotient, unless its intermediates leave the normal range
        // (roots near 1e-60 and below): then the scaled one.
        let tiny = 1e-150;
        let step = if f.norm() > tiny && g.norm() > tiny {
            f / g
        } else {
            f.fdiv(g)
        };
        if !step.is_finite() || step.norm() > guard * z.norm().max(scale) {
            break;
        }
        z -= step;
    }
    z
}

/// Index ranges `(lo, hi)` of the coefficients whose sub-polynomials hold
/// the roots of one size: the edges of the Newton polygon (upper hull of
/// `(k, log₂|c_k|)`), adjacent edges merged unless their moduli differ by
/// more than a factor `2^SPLIT_BITS`. One range `(0, n)` when the roots are
/// of comparable size (the usual case: the whole polynomial, as before).
fn newton_groups(c: &[f64]) -> Vec<(usize, usize)> {
    /// Roots whose moduli differ by more than 2^10 ≈ 1000 are solved apart:
    /// each group's sub-polynomial then starts its roots within about 1e-3,
    /// which Newton's method on the whole polynomial polishes to full precision.
    const SPLIT_BITS: f64 = 10.0;
    let points: Vec<(usize, f64)> = c
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(k, v)| (k, v.abs().log2()))
        .collect();
    let mut hull: Vec<(usize, f64)> = Vec::with_capacity(points.len());
    for &p in &points {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // drop b when it lies on or below the chord from a to p
            let cross = (b.0 - a.0) as f64 * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0) as f64;
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    // log₂ of each edge's root modulus, increasing along the hull
    let mut groups: Vec<(usize, usize, f64)> = Vec::new();
    for e in hull.windows(2) {
        let (i, j) = (e[0].0, e[1].0);
        let log_r = (e[0].1 - e[1].1) / (j - i) as f64;
        match groups.last_mut() {
            Some(g) if log_r - g.2 <= SPLIT_BITS => {
                g.1 = j;
                g.2 = log_r;
            }
            _ => groups.push((i, j, log_r)),
        }
    }
    if groups.is_empty() {
        return vec![(0, c.len() - 1)];
    }
    groups.into_iter().map(|(i, j, _)| (i, j)).collect()
}
