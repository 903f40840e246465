//! The exact response to any road that is linear between its points
//! (first-order hold), by the exact discrete recurrence of the modal form:
//! no time stepping, so the value at every point is the exact response of
//! the piecewise-linear road, however coarse or uneven the points.
//!
//! A road `r` linear between knots `t₀ < t₁ < …`, with slope `σₖ` after
//! `tₖ` (0 after the last), is `r(t₀)` plus ramps `Δσₖ·(t − tₖ)₊`. With the
//! unit-ramp response `R(τ) = A + B·τ + Σᵢ cᵢ e^{pᵢτ}` (`B = H(0)`,
//! `A = H′(0)`, `cᵢ = N(pᵢ)/(pᵢ² Δ′(pᵢ))`), the output at `tₙ⁺` is
//! `B·r(tₙ) + A·σₙ + Re Σᵢ cᵢ zᵢ(n)` with `zᵢ(n) = e^{pᵢ(tₙ − tₙ₋₁)} zᵢ(n−1) + Δσₙ`:
//! a few complex multiply–adds per point, the sum over earlier ramps
//! carried by `zᵢ` (the car at rest, in static equilibrium on `r(t₀)`).

use crate::quarter_car::QuarterCar;
use crate::step::{StepError, check_separation};
use crate::tf::Tf;
use num_complex::Complex64;

/// The state of the recurrence for one quarter car and some outputs.
#[derive(Clone, Debug)]
pub struct ForcedResponse {
    /// The roots of `Δ` on or above the real axis (one of each pair).
    poles: Vec<Complex64>,
    /// Per output: `(B, A)`.
    gains: Vec<(f64, f64)>,
    /// Per output, its `cᵢ` for every pole, output after output.
    weights: Vec<Complex64>,
    /// `zᵢ`, and the last knot's time and slope (`None` before the first).
    z: Vec<Complex64>,
    last: Option<(f64, f64)>,
    /// `e^{pᵢh}` for the last step `h` (reused while the spacing repeats,
    /// to a relative 1e-13).
    step: (f64, Vec<Complex64>),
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
        let mut weights = Vec::with_capacity(tfs.len() * poles.len());
        for tf in tfs {
            if tf.num.coeffs().len() > delta.coeffs().len() + 1 {
                return Err(StepError::Improper);
            }
            let (n0, n1) = (tf.num.eval(0.0), tf.num.derivative().eval(0.0));
            let (d0, d1) = (delta.eval(0.0), d.eval(0.0));
            let b = n0 / d0;
            let a = (n1 * d0 - n0 * d1) / (d0 * d0);
            let c = poles
                .iter()
                .map(|&p| weight(&p) * tf.num.eval_complex(p) / (p * p * d.eval_complex(p)));
            weights.extend(c);
            if !(a.is_finite() && b.is_finite() && weights.iter().all(|c| c.is_finite())) {
                return Err(StepError::NotFinite);
            }
            gains.push((b, a));
        }
        Ok(ForcedResponse {
            z: vec![Complex64::new(0.0, 0.0); poles.len()],
            poles,
            gains,
            weights,
            last: None,
            step: (f64::NAN, Vec::new()),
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
        let change = match self.last {
            None => slope,
            Some((t0, s0)) => {
                let h = t - t0;
                // Evenly spaced points differ in their last bits once
                // divided by a speed: the exponentials are reused within a
                // relative 1e-13 of the step, where the change in e^{ph} is
                // below |ph|·1e-13, the order of its own rounding.
                if self.step.1.is_empty() || (h - self.step.0).abs() > 1e-13 * h {
                    self.step = (h, self.poles.iter().map(|p| (p * h).exp()).collect());
                }
                for (z, e) in self.z.iter_mut().zip(&self.step.1) {
                    *z *= e;
                }
                slope - s0
            }
        };
        for z in &mut self.z {
            z.re += change;
        }
        self.last = Some((t, slope));
        let modes = self.z.len().max(1);
        for ((out, &(b, a)), c) in y
            .iter_mut()
            .zip(&self.gains)
            .zip(self.weights.chunks_exact(modes))
        {
            let modal: f64 = c
                .iter()
                .zip(&self.z)
                .map(|(c, z)| c.re * z.re - c.im * z.im)
                .sum();
            *out = b * height + a * slope + modal;
        }
    }
}
