//! Exact response to a road step (or ramp) from the modes: partial fractions
//! of `H(s)·Z_r(s)`, peaks located to full precision.
//!
//! The model is seed eqs. 1–4 as written: the tyre damper sees the road
//! velocity, so an ideal step of height `h` gives the wheel the impulse
//! `c_t·h` at `t = 0`. For `t > 0` the response is
//! `y(t) = h·(H(0) + Σ Res_{p_i} H(s)/s · e^{p_i t})`; impulses at `t = 0`
//! (accelerations of an improper output) are outside `(0, T]` and so do not
//! enter the peaks, whose supremum includes the limit `t → 0⁺`.

use crate::quarter_car::{Output, QuarterCar, Signal};
use num_complex::Complex64;
use std::fmt;

/// The road input: a step of `height`, or a ramp to it over `rise_time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInput {
    /// Final road height `h` (m).
    pub height: f64,
    /// Length of the window `(0, T]` the peaks are taken over (s).
    pub duration: f64,
    /// Rise time of the road ramp (s); `0` for an ideal step.
    pub rise_time: f64,
}

/// Why the exact step response could not be formed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// Two poles coincide to within the given relative distance: partial
    /// fractions would lose too many digits to be trusted.
    ClusteredPoles(f64),
    /// Resolving every oscillation would take more than the sample budget.
    TooManyOscillations,
    /// The poles could not be computed (eigenvalue iteration failed).
    NoPoles,
    /// A response value exceeds the floating-point range (a huge step
    /// height, or a ramp so steep that the accelerations during it overflow).
    Overflow,
    /// The response could not be evaluated to any digit (a result that is
    /// not a number): the coefficients are beyond double precision.
    NotFinite,
    /// An output's transfer function exceeds the relative degree a road
    /// ramp can drive without impulses (none of the quarter car's do).
    Improper,
    /// A pole on or right of the imaginary axis: the car has no static
    /// equilibrium to start a road from.
    NotAsymptoticallyStable,
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::ClusteredPoles(d) => write!(
                f,
                "two poles coincide to a relative distance of {d:.1e}: the modal step response is ill-conditioned"
            ),
            StepError::TooManyOscillations => {
                f.write_str("the window holds too many oscillations to resolve every extremum")
            }
            StepError::NoPoles => f.write_str(
                "the poles could not be computed (coefficients span too many orders of magnitude)",
            ),
            StepError::Overflow => f.write_str(
                "the response exceeds the floating-point range (step height or ramp steepness beyond double precision)",
            ),
            StepError::NotFinite => f.write_str(
                "the response cannot be evaluated in double precision (the modal coefficients are not finite)",
            ),
            StepError::Improper => f.write_str(
                "an output's transfer function is improper by more than one degree, which a road ramp drives with impulses",
            ),
            StepError::NotAsymptoticallyStable => f.write_str(
                "not asymptotically stable: a pole on or right of the imaginary axis, so there is no static equilibrium to start from",
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// Largest modal terms kept; the quarter car with the networks of interest
/// stays far below.
const SAMPLE_BUDGET: usize = 4_000_000;
/// Samples per period of the fastest live mode.
const SAMPLES_PER_PERIOD: f64 = 32.0;
/// Poles closer than this (relative) are refused.
const CLUSTER_TOL: f64 = 1e-7;

/// `y(t) = a + b·u + Σ wᵢ Re(cᵢ f(pᵢ u))` on one piece, `u = t − start`, with
/// `f(z) = e^z` or, on a [`Segment::shifted`] segment, `f(z) = e^z − 1 − z`
/// (the ramp's form: exact for a ramp of any length, where the classical
/// form cancels catastrophically as the rise time goes to 0).
#[derive(Clone, Debug, PartialEq)]
struct Piece {
    a: f64,
    b: f64,
    c: Vec<Complex64>,
}

/// One time interval of the response, shared by every output.
#[derive(Clone, Debug, PartialEq)]
struct Segment {
    start: f64,
    end: f64,
    /// Pieces in the shifted form `e^z − 1 − z`.
    shifted: bool,
    /// One entry per signal, in the order of `StepResponse::signals`.
    pieces: Vec<Piece>,
}

/// The largest `|y(t)|` over the window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// `sup |y(t)|` over `(0, T]`.
    pub value: f64,
    /// Where it is attained (`0` for the limit `t → 0⁺`).
    pub time: f64,
    /// `y` at that time (with its sign).
    pub signed_value: f64,
}

/// The exact response of several signals to one road input.
#[derive(Clone, Debug, PartialEq)]
pub struct StepResponse {
    signals: Vec<Signal>,
    /// The step height: the response is computed for a unit step and scaled,
    /// so that it stays finite up to the floating-point range.
    height: f64,
    /// Upper-half-plane poles (one per conjugate pair) and their weights.
    poles: Vec<(Complex64, f64)>,
    segments: Vec<Segment>,
    duration: f64,
}

/// Peaks of the four responses the seed paper reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepPeaks {
    /// Peak `|z_s|` (m).
    pub sprung_displacement: Peak,
    /// Peak `|z̈_s|` (m/s²).
    pub sprung_acceleration: Peak,
    /// Peak `|z_u|` (m).
    pub unsprung_displacement: Peak,
    /// Peak `|z̈_u|` (m/s²).
    pub unsprung_acceleration: Peak,
}

/// The outputs [`StepPeaks`] reports, in its field order.
pub const PEAK_OUTPUTS: [Output; 4] = [
    Output::SprungDisplacement,
    Output::BodyAcceleration,
    Output::UnsprungDisplacement,
    Output::UnsprungAcceleration,
];

impl QuarterCar {
    /// Exact response of `signals` (outputs, or [`Signal`]s) to the road input.
    pub fn step_response<S: Copy + Into<Signal>>(
        &self,
        signals: &[S],
        input: &StepInput,
    ) -> Result<StepResponse, StepError> {
        let signals: Vec<Signal> = signals.iter().map(|&s| s.into()).collect();
        let delta = self.characteristic();
        if delta.overflows() {
            return Err(StepError::Overflow);
        }
        let roots = delta.roots().ok_or(StepError::NoPoles)?;
        check_separation(&roots)?;
        let d_delta = delta.derivative();
        let poles: Vec<(Complex64, f64)> = roots
            .iter()
            .filter(|p| p.im >= 0.0)
            .map(|&p| (p, if p.im > 0.0 { 2.0 } else { 1.0 }))
            .collect();
        let tau = input.rise_time;
        let tfs: Vec<_> = signals.iter().map(|&o| self.signal_tf(o)).collect();
        // H(p)/(p Δ'(p)) without the factor Δ: N(p) / (p Δ'(p)).
        let residue = |num: &crate::Poly, p: Complex64, power: i32| {
            let (a, b) = (num.eval_complex(p), p.powi(power) * d_delta.eval_complex(p));
            // p·Δ'(p) may be as small as 1e-195, whose square underflows in
            // the plain division: then the scaled one.
            let q = a / b;
            if q.is_finite() { q } else { a.fdiv(b) }
        };
        // Unit height; `height` scales the result.
        let step = |tf: &crate::Tf| Piece {
            a: tf.dc_gain(),
            b: 0.0,
            c: poles.iter().map(|&(p, _)| residue(&tf.num, p, 1)).collect(),
        };
        let steep = tau > 0.0 && !(1.0 / tau).is_finite();
        let segments = if tau <= 0.0 || steep {
            // A ramp shorter than 1/f64::MAX s is the ideal step, exactly
            // (the rise is below any representable time), except for the
            // outputs it drives with a jump of order 1/τ.
            if steep && tfs.iter().any(|tf| at_infinity(tf, delta).0 != 0.0) {
                return Err(StepError::Overflow);
            }
            vec![Segment {
                start: 0.0,
                end: input.duration,
                shifted: false,
                pieces: tfs.iter().map(step).collect(),
            }]
        } else {
            // y = (1/τ)·[e + d₀·u + Σ r₂ (e^{pu} − 1 − pu)] during the ramp,
            // where e and d₀ (the expansion of H(s)/s² at infinity) are the
            // sums of its residues, computed exactly from the coefficients.
            let mut rise = Vec::with_capacity(tfs.len());
            for tf in &tfs {
                let (e, d0) = at_infinity(tf, delta);
                if !e.is_finite() {
                    return Err(StepError::Improper);
                }
                rise.push(Piece {
                    a: e / tau,
                    b: d0 / tau,
                    c: poles
                        .iter()
                        .map(|&(p, _)| residue(&tf.num, p, 2) / tau)
                        .collect(),
                });
            }
            // After it: the ramp's modes, each weighted by (e^{pτ} − 1)/τ = p·φ₁(pτ).
            let settle = tfs
                .iter()
                .map(|tf| Piece {
                    a: tf.dc_gain(),
                    b: 0.0,
                    c: poles
                        .iter()
                        .map(|&(p, _)| residue(&tf.num, p, 2) * p * phi1(p * tau))
                        .collect(),
                })
                .collect();
            let mut segs = vec![Segment {
                start: 0.0,
                end: tau.min(input.duration),
                shifted: true,
                pieces: rise,
            }];
            if tau < input.duration {
                segs.push(Segment {
                    start: tau,
                    end: input.duration,
                    shifted: false,
                    pieces: settle,
                });
            }
            segs
        };
        let finite = segments
            .iter()
            .flat_map(|s| &s.pieces)
            .all(|p| p.a.is_finite() && p.b.is_finite() && p.c.iter().all(|c| c.is_finite()));
        if !finite {
            return Err(if segments.iter().any(|s| s.shifted) {
                StepError::Overflow
            } else {
                StepError::NotFinite
            });
        }
        Ok(StepResponse {
            signals,
            height: input.height,
            poles,
            segments,
            duration: input.duration,
        })
    }

    /// Peaks of body and wheel displacement and acceleration (seed §6).
    ///
    /// ```
    /// use isd_tf::{ParallelIsd, QuarterCar, StepInput, Vehicle};
    /// let vehicle = Vehicle { sprung_mass: 118.0, unsprung_mass: 30.0,
    ///                         tyre_stiffness: 2e5, tyre_damping: 2000.0 };
    /// let car = QuarterCar::new(&vehicle, &ParallelIsd { spring: 1e5, damper: 1e3, inertance: 0.0 }.admittance());
    /// let peaks = car.step_peaks(&StepInput { height: 0.11, duration: 3.0, rise_time: 0.0 }).unwrap();
    /// assert!(peaks.sprung_displacement.value > 0.11); // overshoot
    /// ```
    pub fn step_peaks(&self, input: &StepInput) -> Result<StepPeaks, StepError> {
        let peaks = self.step_response(&PEAK_OUTPUTS, input)?.peaks()?;
        Ok(StepPeaks {
            sprung_displacement: peaks[0],
            sprung_acceleration: peaks[1],
            unsprung_displacement: peaks[2],
            unsprung_acceleration: peaks[3],
        })
    }
}

pub(crate) fn check_separation(roots: &[Complex64]) -> Result<(), StepError> {
    let mut worst = f64::INFINITY;
    for (i, a) in roots.iter().enumerate() {
        for b in &roots[i + 1..] {
            let scale = a.norm().max(b.norm());
            if scale > 0.0 {
                worst = worst.min((a - b).norm() / scale);
            }
        }
    }
    if worst < CLUSTER_TOL {
        Err(StepError::ClusteredPoles(worst))
    } else {
        Ok(())
    }
}

impl Piece {
    /// `y`, `y'` and `y''` at local time `u` from each pole's basis (see [`basis`]).
    #[inline]
    fn eval(&self, u: f64, poles: &[(Complex64, f64)], f: &[[Complex64; 3]]) -> [f64; 3] {
        let mut y = [self.a + self.b * u, self.b, 0.0];
        for ((c, &(p, w)), fi) in self.c.iter().zip(poles).zip(f) {
            let cp = c * p;
            y[0] += w * (c * fi[0]).re;
            y[1] += w * (cp * fi[1]).re;
            y[2] += w * (cp * p * fi[2]).re;
        }
        y
    }
}

/// The functions a piece's value, slope and curvature take of each pole at
/// local time `u`: `e^{pu}` thrice, or `(e^{pu} − 1 − pu, e^{pu} − 1, e^{pu})`
/// on a shifted segment.
#[inline]
fn basis(f: &mut [[Complex64; 3]], poles: &[(Complex64, f64)], u: f64, shifted: bool) {
    for (fi, &(p, _)) in f.iter_mut().zip(poles) {
        let z = p * u;
        let e = z.exp();
        *fi = if shifted {
            [expm2(z), expm1(z), e]
        } else {
            [e, e, e]
        };
    }
}

/// `e^z − 1`, accurate near 0 (`e^x cos y − 1 = expm1(x) cos y − 2 sin²(y/2)`).
fn expm1(z: Complex64) -> Complex64 {
    let (sin, cos) = z.im.sin_cos();
    let half = (0.5 * z.im).sin();
    Complex64::new(z.re.exp_m1() * cos - 2.0 * half * half, z.re.exp() * sin)
}

/// `e^z − 1 − z`, accurate near 0 (its Taylor series there).
fn expm2(z: Complex64) -> Complex64 {
    if z.norm() < 0.5 {
        let mut term = 0.5 * z * z;
        let mut sum = term;
        for k in 3..=20 {
            term *= z / k as f64;
            sum += term;
        }
        sum
    } else {
        expm1(z) - z
    }
}

/// `(e^z − 1)/z`, 1 at 0.
fn phi1(z: Complex64) -> Complex64 {
    if z.norm() < 1e-5 {
        1.0 + z * (0.5 + z / 6.0)
    } else {
        expm1(z) / z
    }
}

/// The coefficients of `1/s` and `1/s²` in the expansion of `H(s)/s²` at
/// infinity, `H = N/Δ`: the sums of the residues of `H(s)/s²` and of
/// `H(s)/s`. Not finite when `H` is improper by more than one degree.
fn at_infinity(tf: &crate::Tf, delta: &crate::Poly) -> (f64, f64) {
    let (n, d) = (tf.num.coeffs(), delta.coeffs());
    let (Some(nn), Some(nd)) = (tf.num.degree(), delta.degree()) else {
        return (0.0, 0.0);
    };
    match nn as isize - nd as isize {
        k if k < 0 => (0.0, 0.0),
        0 => (0.0, n[nn] / d[nd]),
        1 => {
            let e = n[nn] / d[nd];
            let below = if nd >= 1 { d[nd - 1] } else { 0.0 };
            (e, (n[nn - 1] - e * below) / d[nd])
        }
        _ => (f64::INFINITY, f64::INFINITY),
    }
}

impl StepResponse {
    /// The signals, in the order of [`StepResponse::peaks`] and
    /// [`StepResponse::eval`].
    pub fn signals(&self) -> &[Signal] {
        &self.signals
    }

    /// Value of each output at time `t` in `(0, T]` (the right limit at
    /// `t = 0` and at the end of a ramp).
    pub fn eval(&self, t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.signals.len()];
        self.eval_into(t, &mut out);
        out
    }

    /// [`StepResponse::eval`] into `out` (one value per output), without
    /// allocating for models of up to 32 poles: for sampling in a loop.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) {
        const STACK: usize = 32;
        let seg = self
            .segments
            .iter()
            .rev()
            .find(|s| t > s.start)
            .unwrap_or(&self.segments[0]);
        let u = t - seg.start;
        let zero = [Complex64::new(0.0, 0.0); 3];
        let mut stack = [zero; STACK];
        let mut heap = Vec::new();
        let f: &mut [[Complex64; 3]] = match self.poles.len() {
            n if n <= STACK => &mut stack[..n],
            n => {
                heap.resize(n, zero);
                &mut heap
            }
        };
        basis(f, &self.poles, u, seg.shifted);
        for (o, p) in out.iter_mut().zip(&seg.pieces) {
            *o = self.height * p.eval(u, &self.poles, f)[0];
        }
    }

    /// `sup |y|` of every output over `(0, T]`, each extremum refined to full
    /// precision by safeguarded Newton iteration on `y' = 0`.
    pub fn peaks(&self) -> Result<Vec<Peak>, StepError> {
        // No placeholder can leak: every output starts from its value at 0⁺.
        let mut best: Vec<Option<Peak>> = vec![None; self.signals.len()];
        let n = self.poles.len();
        let mut f = vec![[Complex64::new(0.0, 0.0); 3]; n];
        let mut prev: Vec<[f64; 3]> = vec![[0.0; 3]; self.signals.len()];
        let mut prev_u = 0.0;
        let mut samples = 0usize;
        for seg in &self.segments {
            let len = seg.end - seg.start;
            // Magnitude of each pole's largest coefficient, for liveness.
            let weight: Vec<f64> = (0..n)
                .map(|i| seg.pieces.iter().map(|p| p.c[i].norm()).fold(0.0, f64::max))
                .collect();
            let scale = seg
                .pieces
                .iter()
                .map(|p| p.a.abs() + p.b.abs() * len + p.c.iter().map(|c| c.norm()).sum::<f64>())
                .fold(0.0, f64::max)
                .max(f64::MIN_POSITIVE);
            let mut u = 0.0;
            let mut first = true;
            loop {
                basis(&mut f, &self.poles, u, seg.shifted);
                let t = seg.start + u;
                for (k, piece) in seg.pieces.iter().enumerate() {
                    let y = piece.eval(u, &self.poles, &f);
                    consider(&mut best[k], t, y[0]);
                    if !first && prev[k][1] * y[1] < 0.0 {
                        let (ur, yr) =
                            refine(piece, &self.poles, seg.shifted, prev_u, u, prev[k][1]);
                        consider(&mut best[k], seg.start + ur, yr);
                    }
                    prev[k] = y;
                }
                prev_u = u;
                if u >= len {
                    break;
                }
                // Step: a fraction of the period of the fastest live pole.
                let mut fastest = 0.0f64;
                for (i, &(p, _)) in self.poles.iter().enumerate() {
                    if weight[i] * (p.re * u).exp() * p.norm().max(1.0) > 1e-17 * scale {
                        fastest = fastest.max(p.norm());
                    }
                }
                let dt = if fastest > 0.0 {
                    2.0 * std::f64::consts::PI / (SAMPLES_PER_PERIOD * fastest)
                } else {
                    len
                };
                u = (u + dt).min(len);
                first = false;
                samples += 1;
                if samples > SAMPLE_BUDGET {
                    return Err(StepError::TooManyOscillations);
                }
            }
        }
        let h = self.height;
        best.into_iter()
            .map(|b| {
                let b = b.ok_or(StepError::NotFinite)?;
                let peak = Peak {
                    value: b.value * h.abs(),
                    time: b.time,
                    signed_value: b.signed_value * h,
                };
                if peak.value.is_finite() {
                    Ok(peak)
                } else {
                    Err(StepError::Overflow)
                }
            })
            .collect()
    }

    /// Window length `T`.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `∫_0^T y(t)² dt` of output `k` (index into [`StepResponse::signals`]),
    /// in closed form: on each segment `y = a + b·u + Σ κⱼ e^{λⱼ u}` (each
    /// pole with its conjugate), and every product integrates exactly.
    pub fn integral_of_square(&self, k: usize) -> f64 {
        let mut total = 0.0;
        for seg in &self.segments {
            let len = seg.end - seg.start;
            let piece = &seg.pieces[k];
            // The classical form of a shifted piece: a − Σ w Re c, b − Σ w Re(c p).
            let (a, b) = if seg.shifted {
                piece
                    .c
                    .iter()
                    .zip(&self.poles)
                    .fold((piece.a, piece.b), |(a, b), (c, &(p, w))| {
                        (a - w * c.re, b - w * (c * p).re)
                    })
            } else {
                (piece.a, piece.b)
            };
            let mut exps: Vec<(Complex64, Complex64)> = Vec::with_capacity(2 * self.poles.len());
            for (&c, &(p, w)) in piece.c.iter().zip(&self.poles) {
                exps.push((0.5 * w * c, p));
                exps.push((0.5 * w * c.conj(), p.conj()));
            }
            let mut sum = Complex64::new(
                a * a * len + a * b * len * len + b * b * len * len * len / 3.0,
                0.0,
            );
            for &(kj, lj) in &exps {
                sum += 2.0 * kj * (a * e0(lj, len) + b * e1(lj, len));
                for &(kl, ll) in &exps {
                    sum += kj * kl * e0(lj + ll, len);
                }
            }
            total += sum.re;
        }
        self.height * self.height * total
    }
}

/// `∫_0^L e^{λu} du`, accurate for small `|λL|`.
fn e0(lambda: Complex64, len: f64) -> Complex64 {
    let z = lambda * len;
    if z.norm() < 1e-4 {
        len * (1.0 + z / 2.0 + z * z / 6.0)
    } else {
        (z.exp() - 1.0) / lambda
    }
}

/// `∫_0^L u e^{λu} du`, accurate for small `|λL|`.
fn e1(lambda: Complex64, len: f64) -> Complex64 {
    let z = lambda * len;
    if z.norm() < 1e-4 {
        len * len * (0.5 + z / 3.0 + z * z / 8.0)
    } else {
        (len * z.exp() - e0(lambda, len)) / lambda
    }
}

fn consider(best: &mut Option<Peak>, t: f64, y: f64) {
    // NaN never wins; an output that is NaN everywhere stays `None`.
    if y.abs() > best.map_or(-1.0, |b| b.value) {
        *best = Some(Peak {
            value: y.abs(),
            time: t,
            signed_value: y,
        });
    }
}

/// Root of `y'` in `[lo, hi]` (local times, `y'(lo)` has sign of `d_lo`):
/// Newton steps kept inside a shrinking bracket, bisection otherwise.
fn refine(
    piece: &Piece,
    poles: &[(Complex64, f64)],
    shifted: bool,
    lo: f64,
    hi: f64,
    d_lo: f64,
) -> (f64, f64) {
    let (mut lo, mut hi) = (lo, hi);
    let mut e = vec![[Complex64::new(0.0, 0.0); 3]; poles.len()];
    let at = |u: f64, e: &mut Vec<[Complex64; 3]>| {
        basis(e, poles, u, shifted);
        piece.eval(u, poles, e)
    };
    let s_lo = d_lo.signum();
    let mut u = 0.5 * (lo + hi);
    for _ in 0..200 {
        let y = at(u, &mut e);
        if y[1] == 0.0 {
            break;
        }
        if y[1].signum() == s_lo {
            lo = u
        } else {
            hi = u
        }
        let newton = u - y[1] / y[2];
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let converged = (next - u).abs() <= 2.0 * f64::EPSILON * u.abs().max(f64::MIN_POSITIVE);
        u = next;
        if converged || hi - lo <= 2.0 * f64::EPSILON * hi.abs() {
            break;
        }
    }
    (u, at(u, &mut e)[0])
}
