//! The exact response to any road that is linear between its points
//! (first-order hold), by the exact discrete recurrence of the modal form:
//! no time stepping, so the value at every point is the exact response of
//! the piecewise-linear road, however coarse or uneven the points.
//!
//! A road `r` linear between knots `t₀ < t₁ < …`, with slope `σₖ` after
//! `tₖ` (0 after the last), is `r(t₀)` plus ramps `Δσₖ·(t − tₖ)₊`. With the
//! unit-ramp response `R(τ) = A + B·τ + Σᵢ cᵢ e^{pᵢτ}` (`B = H(0)`,
//! `A = H′(0)`, `cᵢ = N(pᵢ)/(pᵢ² Δ′(pᵢ))`), the output at `tₙ⁺` is
//! `B·r(tₙ) + A·σₙ + Re Σᵢ cᵢ zᵢ(n)` with `zᵢ(n) = e^{pᵢ(tₙ − tₙ₋₁)} zᵢ(n−1) + Δσₙ`.
//! Carried as `wᵢ = zᵢ − σₙ`, that is `B·r(tₙ) + E·σₙ + Re Σᵢ cᵢ wᵢ(n)` with
//! `wᵢ(n) = e^{pᵢh} wᵢ(n−1) + σₙ₋₁·(e^{pᵢh} − 1)` and `E = A + Re Σᵢ cᵢ = R(0⁺)`
//! (0 unless `H` is improper by one, then the ratio of leading
//! coefficients, exact): no slope is added and taken away again, so a
//! segment of 1e-15 s (slope 1e13 m/s) or a step of 1e-11 s loses no
//! digits, `e^{pᵢh} − 1` computed as such. A few complex multiply–adds per
//! point, the car at rest, in static equilibrium on `r(t₀)`.

use crate::quarter_car::QuarterCar;
use crate::step::{StepError, check_separation};
use crate::tf::Tf;
use num_complex::Complex64;

/// The state of the recurrence for one quarter car and some outputs.
#[derive(Clone, Debug)]
pub struct ForcedResponse {
    /// The roots of `Δ` on or above the real axis (one of each pair).
    poles: Vec<Complex64>,
    /// Per output: `(B, E)`.
    gains: Vec<(f64, f64)>,
    /// The real and imaginary parts of every `cᵢ`, pole after pole (each
    /// pole's weights of all outputs side by side, so that one pole's
    /// contribution to every output is one vectorised multiply–add).
    weights_re: Vec<f64>,
    weights_im: Vec<f64>,
    /// `wᵢ`, and the last knot's time and slope (`None` before the first).
    w: Vec<Complex64>,
    last: Option<(f64, f64)>,
    /// The exponentials of the steps: see [`Exponentials`].
    step: Exponentials,
}

/// `e^{pᵢh}` and `e^{pᵢh} − 1` for the step `h` between two points, found
/// without calling `exp` again while the spacing repeats: evenly spaced
/// points differ in their last bits once divided by a speed or printed and
/// read back, so the step `h` is mostly a base step `h₀` plus a
/// rounding-level `δ`, where `e^{pᵢh} = e^{pᵢh₀}·(1 + g)` and `e^{pᵢh} − 1 =
/// (e^{pᵢh₀} − 1) + e^{pᵢh₀}·g`, `g = u + u²/2`, `u = pᵢδ`, exact to rounding
/// while `|pᵢδ| ≤ 1e-8` (the next term is below 2e-25).
#[derive(Clone, Debug)]
struct Exponentials {
    /// `h₀`, `e^{pᵢh₀}` and `e^{pᵢh₀} − 1` (no base before the first step).
    base: (f64, Vec<(Complex64, Complex64)>),
    /// The last step and its exponentials.
    last: (f64, Vec<(Complex64, Complex64)>),
    /// `max |pᵢ|`.
    largest: f64,
}

/// `(e^z, e^z − 1)`, the second without cancellation for small `|z|`:
/// `Re = expm1(x)·cos y − 2 sin²(y/2)`, `Im = eˣ sin y`.
fn exp_and_expm1(z: Complex64) -> (Complex64, Complex64) {
    let (x, y) = (z.re, z.im);
    let (sin, cos) = y.sin_cos();
    let ex = x.exp();
    let half = (0.5 * y).sin();
    (
        Complex64::new(ex * cos, ex * sin),
        Complex64::new(x.exp_m1() * cos - 2.0 * half * half, ex * sin),
    )
}

impl Exponentials {
    fn new(poles: &[Complex64]) -> Self {
        Self {
            base: (f64::NAN, Vec::new()),
            last: (
                f64::NAN,
                vec![(Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)); poles.len()],
            ),
            largest: poles.iter().map(|p| p.norm()).fold(0.0, f64::max),
        }
    }

    /// `(e^{pᵢh}, e^{pᵢh} − 1)` for every pole.
    #[inline]
    fn of(&mut self, h: f64, poles: &[Complex64]) -> &[(Complex64, Complex64)] {
        if h != self.last.0 {
            let delta = h - self.base.0;
            let near = delta.abs() * self.largest <= 1e-8;
            if self.base.1.is_empty() || !near {
                self.base = (h, poles.iter().map(|p| exp_and_expm1(p * h)).collect());
                self.last.1.copy_from_slice(&self.base.1);
            } else {
                for ((e, (b, bm1)), p) in self.last.1.iter_mut().zip(&self.base.1).zip(poles) {
                    let u = p * delta;
                    let g = u * (1.0 + 0.5 * u);
                    *e = (b * (1.0 + g), bm1 + b * g);
                }
            }
            self.last.0 = h;
        }
        &self.last.1
    }
}

impl QuarterCar {
    /// The recurrence for the outputs whose transfer functions from road
    /// displacement are `tfs` (this car's: [`QuarterCar::tf`],
    /// [`QuarterCar::tyre_force_tf`]), fed the road's points in order by
    /// [`ForcedResponse::next`]. Fails when the car is not asymptotically
    /// stable (it has no static equilibrium to start from), when its poles
    /// cannot be found, or when two coincide (partial fractions would lose
    /// the digits).
    pub fn forced_response(&self, tfs: &[Tf]) -> Result<ForcedResponse, StepError> {
        let delta = self.characteristic();
        if delta.overflows() {
            return Err(StepError::Overflow);
        }
        let poles = delta.roots().ok_or(StepError::NoPoles)?;
        if poles.iter().any(|p| p.re >= 0.0) {
            return Err(StepError::NotAsymptoticallyStable);
        }
        check_separation(&poles)?;
        // One pole of each conjugate pair, its weight doubled: the sum is
        // real, so `Re Σ` over the upper half-plane counts both.
        let poles: Vec<Complex64> = poles.into_iter().filter(|p| p.im >= 0.0).collect();
        let weight = |p: &Complex64| if p.im > 0.0 { 2.0 } else { 1.0 };
        let d = delta.derivative();
        let mut gains = Vec::with_capacity(tfs.len());
        let mut weights = vec![Complex64::new(0.0, 0.0); tfs.len() * poles.len()];
        for (k, tf) in tfs.iter().enumerate() {
            if tf.num.coeffs().len() > delta.coeffs().len() + 1 {
                return Err(StepError::Improper);
            }
            let b = tf.num.eval(0.0) / delta.eval(0.0);
            // E = R(0⁺) = lim H(s)/s: the leading ratio where H is improper by one
            let lead = |p: &crate::poly::Poly| p.coeffs().last().copied().unwrap_or(0.0);
            let a = if tf.num.coeffs().len() == delta.coeffs().len() + 1 {
                lead(&tf.num) / lead(&delta)
            } else {
                0.0
            };
            for (i, &p) in poles.iter().enumerate() {
                let c = weight(&p) * tf.num.eval_complex(p) / (p * p * d.eval_complex(p));
                if !c.is_finite() {
                    return Err(StepError::NotFinite);
                }
                weights[i * tfs.len() + k] = c;
            }
            if !(a.is_finite() && b.is_finite()) {
                return Err(StepError::NotFinite);
            }
            gains.push((b, a));
        }
        Ok(ForcedResponse {
            w: vec![Complex64::new(0.0, 0.0); poles.len()],
            step: Exponentials::new(&poles),
            poles,
            gains,
            weights_re: weights.iter().map(|c| c.re).collect(),
            weights_im: weights.iter().map(|c| c.im).collect(),
            last: None,
        })
    }
}

impl ForcedResponse {
    /// The outputs at the next knot `t` (s, after the previous one) where
    /// the road is at `height` (m) and leaves with `slope` (m/s; 0 after
    /// the last point): the values just after `t`, written into `y` (one per
    /// output).
    #[inline]
    pub fn next(&mut self, t: f64, height: f64, slope: f64, y: &mut [f64]) {
        if let Some((t0, s0)) = self.last {
            let h = t - t0;
            for (w, (e, em1)) in self.w.iter_mut().zip(self.step.of(h, &self.poles)) {
                *w = *w * e + em1 * s0;
            }
        }
        self.last = Some((t, slope));
        let n = self.gains.len();
        let y = &mut y[..n];
        y.fill(0.0);
        for ((z, re), im) in self
            .w
            .iter()
            .zip(self.weights_re.chunks_exact(n))
            .zip(self.weights_im.chunks_exact(n))
        {
            for ((out, &cr), &ci) in y.iter_mut().zip(re).zip(im) {
                *out += cr * z.re - ci * z.im;
            }
        }
        for (out, &(b, a)) in y.iter_mut().zip(&self.gains) {
            *out += b * height + a * slope;
        }
    }
}
