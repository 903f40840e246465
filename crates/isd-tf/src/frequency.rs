//! Frequency-domain summaries for design reviews, in closed form: the H∞
//! peak of a transfer function (largest gain and where), and the r.m.s. of
//! an output on a white-velocity road restricted to a frequency band.

use crate::h2::{Road, Unbounded, stability};
use crate::poly::Poly;
use crate::tf::Tf;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The largest gain of a transfer function on the imaginary axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HinfPeak {
    /// `sup_ω |T(jω)|`.
    pub gain: f64,
    /// Where it is reached (Hz); `None` when it is only approached as the
    /// frequency grows without bound (a biproper `T` whose gain rises to
    /// its high-frequency limit).
    pub frequency_hz: Option<f64>,
}

/// `A(x)` with `A(ω²) = |p(jω)|²`: from `p(jω) = E(ω²) + jω·O(ω²)`,
/// `A = E² + x·O²`.
fn magnitude_squared(p: &Poly) -> Poly {
    let (mut even, mut odd) = (Vec::new(), Vec::new());
    for (k, &c) in p.coeffs().iter().enumerate() {
        let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
        if k % 2 == 0 {
            even.push(sign * c)
        } else {
            odd.push(sign * c)
        }
    }
    let (e, o) = (Poly::new(even), Poly::new(odd));
    &(&e * &e) + &(&(&o * &o) * &Poly::new([0.0, 1.0]))
}

/// The H∞ peak of a stable, proper `tf`, from the critical points of
/// `|T(jω)|² = A(ω²)/B(ω²)`: the positive real roots of `A′B − AB′`, with
/// `ω = 0` and `ω → ∞`; each root is polished by Newton's method and the
/// gain evaluated from `tf` itself.
///
/// ```
/// use isd_tf::{Poly, Tf, hinf_peak};
/// // 1/(s² + 0.2s + 1): peak 1/(2ζ√(1−ζ²)) at ω = √(1 − 2ζ²), ζ = 0.1.
/// let p = hinf_peak(&Tf::new(Poly::new([1.0]), Poly::new([1.0, 0.2, 1.0]))).unwrap();
/// assert!((p.gain - 1.0 / (0.2 * (0.99f64).sqrt())).abs() < 1e-12);
/// assert!((p.frequency_hz.unwrap() * 2.0 * std::f64::consts::PI - 0.98f64.sqrt()).abs() < 1e-12);
/// ```
pub fn hinf_peak(tf: &Tf) -> Result<HinfPeak, Unbounded> {
    if tf.overflows() {
        return Err(Unbounded::Overflow);
    }
    let (Some(dn), Some(dd)) = (tf.num.degree(), tf.den.degree()) else {
        return Ok(HinfPeak {
            gain: 0.0,
            frequency_hz: Some(0.0),
        });
    };
    if dn > dd {
        return Err(Unbounded::Improper);
    }
    stability(tf.den.coeffs())?;
    let gain = |x: f64| tf.eval_jw(x.max(0.0).sqrt()).norm();
    let (a, b) = (magnitude_squared(&tf.num), magnitude_squared(&tf.den));
    let c = &(&a.derivative() * &b) - &(&a * &b.derivative());
    let dc = c.derivative();
    let mut best = HinfPeak {
        gain: gain(0.0),
        frequency_hz: Some(0.0),
    };
    let mut consider = |x: f64| {
        let g = gain(x);
        if g > best.gain {
            best = HinfPeak {
                gain: g,
                frequency_hz: Some(x.sqrt() / (2.0 * PI)),
            };
        }
    };
    match c.roots() {
        Some(roots) => {
            for r in roots {
                if r.re > 0.0 && r.im.abs() <= 1e-6 * r.re {
                    let mut x = r.re;
                    for _ in 0..8 {
                        let (v, d) = (c.eval(x), dc.eval(x));
                        let next = x - v / d;
                        if d == 0.0 || next.is_nan() || next <= 0.0 {
                            break;
                        }
                        x = next;
                    }
                    consider(x);
                }
            }
        }
        // No companion eigenvalues: a dense log scan over twelve decades
        // about the poles, each maximum refined by golden sections.
        None => {
            let scale = tf.den.coeffs()[0].abs().max(f64::MIN_POSITIVE) / tf.den.coeffs()[dd].abs();
            let centre = scale.powf(1.0 / dd as f64);
            let x = |i: usize| (centre * 10f64.powf(-6.0 + 12.0 * i as f64 / 20_000.0)).powi(2);
            for i in 1..20_000 {
                if gain(x(i)) >= gain(x(i - 1)) && gain(x(i)) >= gain(x(i + 1)) {
                    let (mut lo, mut hi) = (x(i - 1), x(i + 1));
                    for _ in 0..100 {
                        let (m1, m2) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
                        if gain(m1) < gain(m2) {
                            lo = m1
                        } else {
                            hi = m2
                        }
                    }
                    consider(0.5 * (lo + hi));
                }
            }
        }
    }
    if dn == dd {
        let limit = (tf.num.coeffs()[dn] / tf.den.coeffs()[dd]).abs();
        if limit > best.gain {
            best = HinfPeak {
                gain: limit,
                frequency_hz: None,
            };
        }
    }
    Ok(best)
}

/// Relative separation below which two poles count as repeated.
const CLUSTERED: f64 = 1e-7;

/// A pole whose real part is below this fraction of its modulus lies on
/// the imaginary axis (an undamped mode, its roots found to rounding).
const AXIS: f64 = 1e-9;

/// `(1/π) ∫_{ω₁}^{ω₂} |T(jω)|² dω` by adaptive Gauss–Kronrod (7–15) on
/// each decade of the band (from 1e-12 rad/s when it starts at 0), to
/// 1e-13 of each piece: for bands where the closed form has no partial
/// fractions (repeated poles, undamped modes outside the band). `None`
/// where the integrand leaves the floating-point range.
pub fn band_quadrature(tf: &Tf, omega_lo: f64, omega_hi: f64) -> Option<f64> {
    let f = |w: f64| tf.eval_jw(w).norm_sqr();
    let mut cuts = vec![omega_lo];
    let mut at = if omega_lo > 0.0 {
        omega_lo
    } else {
        omega_hi.min(1e-12)
    };
    if omega_lo == 0.0 && at < omega_hi {
        cuts.push(at);
    }
    while at * 10.0 < omega_hi {
        at *= 10.0;
        cuts.push(at);
    }
    cuts.push(omega_hi);
    // a first estimate sets the absolute floor (rounding near a zero of T
    // never meets a relative test)
    let coarse: f64 = cuts
        .windows(2)
        .map(|w| gauss_kronrod(&f, w[0], w[1], 0.0, 0))
        .sum();
    let floor = 1e-15 * coarse.abs();
    let total: f64 = cuts
        .windows(2)
        .map(|w| gauss_kronrod(&f, w[0], w[1], floor, 30))
        .sum();
    total.is_finite().then_some(total.max(0.0) / PI)
}

/// Adaptive Gauss–Kronrod (7–15) of `f` on `[a, b]`, halving where the two
/// rules differ by more than 1e-13 of the estimate and by more than
/// `floor`, at most `depth` times.
fn gauss_kronrod(f: &dyn Fn(f64) -> f64, a: f64, b: f64, floor: f64, depth: u32) -> f64 {
    const XK: [f64; 7] = [
        0.991455371120812639,
        0.949107912342758525,
        0.864864423359769073,
        0.741531185599394440,
        0.586087235467691130,
        0.405845151377397167,
        0.207784955007898468,
    ];
    const WK: [f64; 8] = [
        0.022935322010529225,
        0.063092092629978553,
        0.104790010322250184,
        0.140653259715525919,
        0.169004726639267903,
        0.190350578064785410,
        0.204432940075298892,
        0.209482141084727828,
    ];
    const WG: [f64; 4] = [
        0.129484966168869693,
        0.279705391489276668,
        0.381830050505118945,
        0.417959183673469388,
    ];
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let fc = f(c);
    let (mut k, mut g) = (WK[7] * fc, WG[3] * fc);
    for (i, x) in XK.iter().enumerate() {
        let pair = f(c - h * x) + f(c + h * x);
        k += WK[i] * pair;
        if i % 2 == 1 {
            g += WG[i / 2] * pair;
        }
    }
    let (k, g) = (k * h, g * h);
    let error = (k - g).abs();
    if error <= 1e-13 * k.abs() || error <= floor || depth == 0 || !k.is_finite() {
        k
    } else {
        gauss_kronrod(f, a, c, floor, depth - 1) + gauss_kronrod(f, c, b, floor, depth - 1)
    }
}

/// `(1/π) ∫_{ω₁}^{ω₂} |T(jω)|² dω` in closed form, for stable proper `T`
/// with simple poles: the partial fractions `T(s)T(−s) = d₀² + Σ_k r_k
/// [1/(s − p_k) − 1/(s + p_k)]`, `r_k = Res_{p_k}T · T(−p_k)`, integrate to
/// logarithms, `∫ dω/(jω − p) = −j·log(jω − p)` (continuous for `Re p < 0`).
/// Where no closed form applies but the integral is finite — poles
/// repeated to within 1e-7, or undamped modes (poles on the imaginary
/// axis) outside the band — by adaptive Gauss–Kronrod quadrature
/// ([`band_quadrature`]). `Err(Unbounded::NotAsymptoticallyStable)` for a
/// pole right of the axis, or on it within the band; `None` inside when
/// even the quadrature has no finite value.
pub fn band_h2_squared(tf: &Tf, omega_lo: f64, omega_hi: f64) -> Result<Option<f64>, Unbounded> {
    if tf.overflows() {
        return Err(Unbounded::Overflow);
    }
    let (Some(dn), Some(dd)) = (tf.num.degree(), tf.den.degree()) else {
        return Ok(Some(0.0));
    };
    if dn > dd {
        return Err(Unbounded::Improper);
    }
    let stable = stability(tf.den.coeffs());
    let Some(poles) = tf.den.roots() else {
        stable?;
        return Ok(None);
    };
    if let Err(why) = stable {
        // Undamped modes outside the band leave the band's integral finite.
        let on_axis = |p: &Complex64| p.re.abs() <= AXIS * p.norm();
        let outside = |p: &Complex64| {
            let w = p.im.abs();
            w < omega_lo * (1.0 - AXIS.sqrt()) || w > omega_hi * (1.0 + AXIS.sqrt())
        };
        return if poles
            .iter()
            .all(|p| if on_axis(p) { outside(p) } else { p.re < 0.0 })
        {
            Ok(band_quadrature(tf, omega_lo, omega_hi))
        } else {
            Err(why)
        };
    }
    for (i, p) in poles.iter().enumerate() {
        if poles[..i]
            .iter()
            .any(|q| (p - q).norm() <= CLUSTERED * p.norm().max(q.norm()))
        {
            return Ok(band_quadrature(tf, omega_lo, omega_hi));
        }
    }
    let lead = tf.den.coeffs()[dd];
    let d0 = if dn == dd {
        tf.num.coeffs()[dn] / lead
    } else {
        0.0
    };
    let ddash = tf.den.derivative();
    let t = |s: Complex64| tf.num.eval_complex(s) / tf.den.eval_complex(s);
    let j = Complex64::new(0.0, 1.0);
    let antiderivative = |w: f64| -> Complex64 {
        let s = j * w;
        let mut acc = Complex64::new(d0 * d0 * w, 0.0);
        for &p in &poles {
            let residue = tf.num.eval_complex(p) / ddash.eval_complex(p) * t(-p);
            acc += residue * (-j) * ((s - p).ln() - (-s - p).ln());
        }
        acc
    };
    // A limit beyond any finite frequency (f·2π overflowing) is the limit ω → ∞:
    // log(jω − p) − log(−jω − p) → jπ, and the feedthrough d₀²ω diverges.
    let at = |w: f64| -> Result<Complex64, Unbounded> {
        if w.is_finite() {
            Ok(antiderivative(w))
        } else if d0 != 0.0 {
            Err(Unbounded::DirectFeedthrough)
        } else {
            Ok(poles.iter().fold(Complex64::new(0.0, 0.0), |acc, &p| {
                acc + tf.num.eval_complex(p) / ddash.eval_complex(p) * t(-p) * PI
            }))
        }
    };
    let integral = (at(omega_hi)? - at(omega_lo)?).re;
    Ok(Some(integral.max(0.0) / PI))
}

impl Road {
    /// r.m.s. of an output with velocity transfer function `tf` counting
    /// only frequencies in `[f_lo, f_hi]` Hz; finite for a biproper `tf`
    /// too. `Ok(None)` when even quadrature has no finite value (see [`band_h2_squared`]).
    pub fn band_rms(&self, tf: &Tf, f_lo: f64, f_hi: f64) -> Result<Option<f64>, Unbounded> {
        let h2 = band_h2_squared(tf, 2.0 * PI * f_lo, 2.0 * PI * f_hi)?;
        Ok(h2.map(|h| self.rms_factor() * h.sqrt()))
    }
}
