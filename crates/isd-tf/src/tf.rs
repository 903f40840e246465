//! Rational transfer functions `num(s)/den(s)`: evaluation, poles, gains.

use crate::poly::Poly;
use crate::ring::Ring;
use num_complex::Complex64;

/// A transfer function `num(s) / den(s)` (python-control's `tf`).
#[derive(Clone, Debug, PartialEq)]
pub struct Tf<R: Ring = f64> {
    /// Numerator.
    pub num: Poly<R>,
    /// Denominator.
    pub den: Poly<R>,
}

impl<R: Ring> Tf<R> {
    /// From numerator and denominator.
    pub fn new(num: Poly<R>, den: Poly<R>) -> Self {
        Self { num, den }
    }
}

/// One point of a frequency response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodePoint {
    /// `20·log₁₀|H(jω)|`.
    pub magnitude_db: f64,
    /// `arg H(jω)` in degrees, in (−180°, 180°].
    pub phase_deg: f64,
}

impl BodePoint {
    /// Converts a complex gain.
    pub fn from_gain(h: Complex64) -> Self {
        Self {
            magnitude_db: 10.0 * h.norm_sqr().log10(),
            phase_deg: h.arg().to_degrees(),
        }
    }
}

impl Tf<f64> {
    /// `true` when a coefficient is beyond the floating-point range (`inf`
    /// or NaN from parameters near 1e308): no result of it is meaningful.
    pub fn overflows(&self) -> bool {
        self.num.overflows() || self.den.overflows()
    }

    /// `H(jω)` at angular frequency `omega` (rad/s).
    #[inline]
    pub fn eval_jw(&self, omega: f64) -> Complex64 {
        self.num.eval_jw(omega) / self.den.eval_jw(omega)
    }

    /// `H(s)` at a complex point.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.num.eval_complex(s) / self.den.eval_complex(s)
    }

    /// Gain at `s = 0`.
    pub fn dc_gain(&self) -> f64 {
        self.num.eval(0.0) / self.den.eval(0.0)
    }

    /// Magnitude (dB) and phase (degrees) at a frequency in hertz
    /// (python-control's `bode` at one point).
    pub fn bode_at_hz(&self, frequency_hz: f64) -> BodePoint {
        BodePoint::from_gain(self.eval_jw(2.0 * std::f64::consts::PI * frequency_hz))
    }

    /// Poles: roots of the denominator (`None` if root finding fails).
    pub fn poles(&self) -> Option<Vec<Complex64>> {
        self.den.roots()
    }
}
