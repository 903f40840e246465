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
    /// The complex gain of this magnitude and phase (0 where it underflows,
    /// infinite where it overflows).
    pub fn gain(&self) -> Complex64 {
        Complex64::from_polar(
            10f64.powf(self.magnitude_db / 20.0),
            self.phase_deg.to_radians(),
        )
    }

    /// Converts a complex gain.
    pub fn from_gain(h: Complex64) -> Self {
        let deg = h.arg().to_degrees();
        Self {
            magnitude_db: 10.0 * h.norm_sqr().log10(),
            // atan2(−0, x < 0) is −180°: the phase is in (−180°, 180°]
            phase_deg: if deg == -180.0 { 180.0 } else { deg },
        }
    }
}

/// Angular frequencies (rad/s) where `H(jω)` evaluated as it stands keeps
/// its digits (no power of `ω` of a quarter car's degree near the
/// floating-point range's ends); beyond, [`Tf::scaled_bode_at_hz`].
pub const PLAIN_OMEGA: std::ops::RangeInclusive<f64> = 1e-20..=1e20;

/// `r` with a real part right of the imaginary axis by rounding only
/// (below 1e-9 of its modulus: an undamped mode's root, found 1e-61 off
/// where 0 is exact) set to 0: on the axis, where a passive car's roots
/// can be and right of it, where they cannot.
pub fn on_axis(mut r: Complex64) -> Complex64 {
    if r.re > 0.0 && r.re <= 1e-9 * r.norm() {
        r.re = 0.0;
    }
    r
}

/// A numerator that keeps less than this (log10) of its terms' size at a
/// frequency has a zero there to double precision ([`Poly::kept_jw`]).
const ZERO_KEPT: f64 = -13.0;

/// The phase of a transfer function as a continuous function of frequency
/// (python-control's and MATLAB's unwrapped phase). The value is the exact
/// `arg H(jω)` plus the whole turns that `arg(a/b) + Σ arg(jω − zₖ) −
/// Σ arg(jω − pₖ)` says: each term is continuous in ω (in (−180°, 180°] for
/// a root with `Re ≤ 0`, in [0°, 360°) for one with `Re > 0`), so no jump
/// is guessed from neighbouring samples, however coarse the grid. The sum
/// only has to pick the turn, so a fast arctangent does (0.3° per term at
/// most: a turn is misjudged only past 600 roots).
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuousPhase {
    zeros: Vec<Complex64>,
    poles: Vec<Complex64>,
    /// `arg(a/b)` in degrees, plus the whole turns [`ContinuousPhase::anchored`] adds.
    offset: f64,
    /// A bound on `|dφ/dω|` for `ω > 0` (degrees per rad/s): `Σ 1/|Re r|`
    /// over the roots off the imaginary axis (a root at the origin adds a
    /// constant 90°), infinite with a root on the axis elsewhere (the phase
    /// jumps by 180° there).
    rate: f64,
}

/// `atan2(y, x)` in degrees to within 0.3° (a cubic on the octant).
#[inline]
fn rough_atan2_deg(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let (t, swap) = if ay > ax {
        (ax / ay, true)
    } else {
        (ay / ax, false)
    };
    // atan t on [0, 1], error below 0.29°
    let mut a = (0.97239411 - 0.19194795 * t * t) * t * (180.0 / std::f64::consts::PI);
    if swap {
        a = 90.0 - a;
    }
    if x < 0.0 {
        a = 180.0 - a;
    }
    if y < 0.0 { -a } else { a }
}

impl ContinuousPhase {
    /// The phase of `tf`; `None` when its roots cannot be found.
    pub fn new(tf: &Tf) -> Option<Self> {
        let lead = |p: &Poly| p.coeffs().last().copied().unwrap_or(0.0);
        let ratio = lead(&tf.num) / lead(&tf.den);
        if !ratio.is_finite() || ratio == 0.0 {
            return None;
        }
        // its phase steps as the damped system's limit does (−180° for a
        // pole on the axis), not the other way
        let roots = |p: &Poly| {
            p.roots()
                .map(|r| r.into_iter().map(on_axis).collect::<Vec<_>>())
        };
        let (zeros, poles) = (roots(&tf.num)?, roots(&tf.den)?);
        let rate = zeros
            .iter()
            .chain(&poles)
            .map(|r| match (r.re, r.im) {
                (0.0, 0.0) => 0.0,
                (0.0, _) => f64::INFINITY,
                (re, _) => 1.0 / re.abs(),
            })
            .sum::<f64>()
            .to_degrees();
        Some(Self {
            zeros,
            poles,
            offset: if ratio < 0.0 { 180.0 } else { 0.0 },
            rate,
        })
    }

    /// [`ContinuousPhase::deg`] at `omega`, given its value `previous.1`
    /// at a nearby `previous.0` (both > 0): where the phase cannot move by
    /// 90° between them ([`ContinuousPhase::rate`]'s bound), the turn is
    /// the one nearest the previous value, the same exact phase without
    /// summing over the roots; otherwise the sum decides.
    #[inline]
    pub fn deg_after(&self, omega: f64, wrapped: f64, previous: Option<(f64, f64)>) -> f64 {
        match previous {
            Some((w0, d0)) if w0 > 0.0 && omega > 0.0 && (omega - w0).abs() * self.rate < 90.0 => {
                wrapped + 360.0 * round((d0 - wrapped) / 360.0)
            }
            _ => self.deg(omega, wrapped),
        }
    }

    /// The same, shifted by whole turns so that its value at `omega`, where
    /// `arg H` is `wrapped`, lies in (−180°, 180°] (a grid's first frequency).
    pub fn anchored(mut self, omega: f64, wrapped: f64) -> Self {
        let turns = (self.deg(omega, wrapped) - wrapped) / 360.0;
        self.offset -= 360.0 * turns.round();
        self
    }

    /// The continuous phase at `omega` (rad/s), in degrees, where the exact
    /// `arg H(jω)` is `wrapped` (degrees, in (−180°, 180°]).
    #[inline]
    pub fn deg(&self, omega: f64, wrapped: f64) -> f64 {
        let term = |z: &Complex64| {
            let a = rough_atan2_deg(omega - z.im, -z.re);
            if z.re > 0.0 && a < 0.0 { a + 360.0 } else { a }
        };
        let rough = self.offset + self.zeros.iter().map(term).sum::<f64>()
            - self.poles.iter().map(term).sum::<f64>();
        wrapped + 360.0 * round((rough - wrapped) / 360.0)
    }
}

/// `x.round()` (half away from zero), inline: without SSE4.1, which the
/// baseline x86-64 target lacks, `round` is a call into libm, a fiftieth of
/// a many-row `bode`. Exact: below 2⁵² in magnitude `x − trunc(x)` is
/// exact; beyond, and for NaN and infinities, `f64::round` itself.
#[inline]
fn round(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        let r = if (x - t).abs() >= 0.5 {
            t + x.signum()
        } else {
            t
        };
        r.copysign(x)
    } else {
        x.round()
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
    /// (python-control's `bode` at one point): `H(jω)` as it stands
    /// ([`Tf::eval_jw`]) within [`PLAIN_OMEGA`], scaled
    /// ([`Tf::scaled_bode_at_hz`]) beyond it or where the plain value left
    /// the floating-point range.
    pub fn bode_at_hz(&self, frequency_hz: f64) -> BodePoint {
        let omega = std::f64::consts::TAU * frequency_hz;
        let plain = BodePoint::from_gain(self.eval_jw(omega));
        self.rescued(frequency_hz, plain).unwrap_or(plain)
    }

    /// `H(jω)` at `frequency_hz`: [`Tf::eval_jw`] where that keeps its
    /// digits, else from [`Tf::rescued`]'s magnitude and phase (0 where the
    /// gain underflows, infinite where it overflows).
    #[inline]
    pub fn gain_at_hz(&self, frequency_hz: f64) -> Complex64 {
        let omega = std::f64::consts::TAU * frequency_hz;
        let gain = self.eval_jw(omega);
        let n = gain.norm_sqr();
        if PLAIN_OMEGA.contains(&omega) && n.is_finite() && n > 0.0 {
            return gain;
        }
        match self.rescued(frequency_hz, BodePoint::from_gain(gain)) {
            Some(p) => p.gain(),
            None => gain,
        }
    }

    /// The scaled [`BodePoint`] at `frequency_hz` where `plain` (`H(jω)`
    /// evaluated as it stands there) cannot be trusted: outside
    /// [`PLAIN_OMEGA`], overflowed within it, or 0 there by underflow (an
    /// `|H| = 0` whose numerator's terms cancel to their rounding is a
    /// transmission zero on the grid, and stays). `None` where it can, or
    /// where the scaled one has no value either.
    #[inline]
    pub fn rescued(&self, frequency_hz: f64, plain: BodePoint) -> Option<BodePoint> {
        let omega = std::f64::consts::TAU * frequency_hz;
        let m = plain.magnitude_db;
        if !PLAIN_OMEGA.contains(&omega) || !(m.is_finite() || m == f64::NEG_INFINITY) {
            self.scaled_bode_at_hz(frequency_hz)
        } else if m == f64::NEG_INFINITY && self.num.kept_jw(frequency_hz)? > ZERO_KEPT {
            self.scaled_bode_at_hz(frequency_hz)
        } else {
            None
        }
    }

    /// Magnitude (dB) and phase (degrees, in (−180°, 180°]) at any finite
    /// frequency above 0 Hz, from numerator and denominator each scaled by
    /// their dominant power of `jω` ([`Poly::log_jw`]): finite where `H`
    /// itself underflows (1e-300 Hz: −5 000 dB) or overflows.
    pub fn scaled_bode_at_hz(&self, frequency_hz: f64) -> Option<BodePoint> {
        let (n, a) = self.num.log_jw(frequency_hz)?;
        let (d, b) = self.den.log_jw(frequency_hz)?;
        let deg = (a - b).to_degrees();
        let deg = deg - 360.0 * (deg / 360.0).round();
        Some(BodePoint {
            magnitude_db: 20.0 * (n - d),
            phase_deg: if deg <= -180.0 { deg + 360.0 } else { deg },
        })
    }

    /// The continuous phase anchored at `f0_hz` (a grid's first frequency),
    /// where it lies in (−180°, 180°]; `None` when the roots cannot be found.
    pub fn phase_from(&self, f0_hz: f64) -> Option<ContinuousPhase> {
        let w = std::f64::consts::TAU * f0_hz;
        let at = self.bode_at_hz(f0_hz).phase_deg;
        ContinuousPhase::new(self).map(|c| c.anchored(w, if at.is_finite() { at } else { 0.0 }))
    }

    /// Magnitude (dB) and phase (degrees) on frequencies `f_hz`, the phase
    /// continuous along them with its first value in (−180°, 180°]
    /// ([`Tf::phase_from`]; wrapped where the roots cannot be found):
    /// python-control's `bode(sys, omega)`.
    pub fn bode(&self, f_hz: &[f64]) -> Vec<BodePoint> {
        let phase = f_hz.first().and_then(|&f0| self.phase_from(f0));
        let mut previous = None;
        f_hz.iter()
            .map(|&f| {
                let p = self.bode_at_hz(f);
                let w = std::f64::consts::TAU * f;
                BodePoint {
                    phase_deg: phase.as_ref().map_or(p.phase_deg, |c| {
                        let d = c.deg_after(w, p.phase_deg, previous);
                        // no anchor where |H| = 0 (its phase is arbitrary)
                        if p.magnitude_db.is_finite() {
                            previous = Some((w, d));
                        }
                        d
                    }),
                    ..p
                }
            })
            .collect()
    }

    /// Poles: roots of the denominator (`None` if root finding fails).
    pub fn poles(&self) -> Option<Vec<Complex64>> {
        self.den.roots()
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// The inline `round` is `f64::round` bit for bit: any f64 (NaN
        /// compared as NaN), and the halves and turn counts the phase takes.
        #[test]
        fn round_is_libm_round(bits in any::<u64>(), n in -1e6f64..1e6) {
            for x in [f64::from_bits(bits), n, n.trunc() + 0.5, n.trunc() - 0.5, n / 360.0] {
                let (ours, libm) = (super::round(x), x.round());
                prop_assert!(ours.to_bits() == libm.to_bits() || (ours.is_nan() && libm.is_nan()), "{x}");
            }
        }
    }
}
