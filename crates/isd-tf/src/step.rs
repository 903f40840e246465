//! Exact response to a road step (or ramp) from the modes: partial fractions
//! of `H(s)·Z_r(s)`, peaks located to full precision.
//!
//! The model is seed eqs. 1–4 as written: the tyre damper sees the road
//! velocity, so an ideal step of height `h` gives the wheel the impulse
//! `c_t·h` at `t = 0`. For `t > 0` the response is
//! `y(t) = h·(H(0) + Σ Res_{p_i} H(s)/s · e^{p_i t})`; impulses at `t = 0`
//! (accelerations of an improper output) are outside `(0, T]` and so do not
//! enter the peaks, whose supremum includes the limit `t → 0⁺`.

use crate::quarter_car::{Output, QuarterCar};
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

/// `y(t) = a + b·(t − start) + Σ wᵢ Re(cᵢ e^{pᵢ (t − start)})` on one piece.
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
    /// One entry per output, in the order of `StepResponse::outputs`.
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

/// The exact response of several outputs to one road input.
#[derive(Clone, Debug, PartialEq)]
pub struct StepResponse {
    outputs: Vec<Output>,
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
    /// Exact response of `outputs` to the road input.
    pub fn step_response(
        &self,
        outputs: &[Output],
        input: &StepInput,
    ) -> Result<StepResponse, StepError> {
        let delta = self.characteristic();
        let roots = delta.roots().ok_or(StepError::NoPoles)?;
        check_separation(&roots)?;
        let d_delta = delta.derivative();
        let poles: Vec<(Complex64, f64)> = roots
            .iter()
            .filter(|p| p.im >= 0.0)
            .map(|&p| (p, if p.im > 0.0 { 2.0 } else { 1.0 }))
            .collect();
        let h = input.height;
        let tau = input.rise_time;
        let tfs: Vec<_> = outputs.iter().map(|&o| self.tf(o)).collect();
        // H(p)/(p Δ'(p)) without the factor Δ: N(p) / (p Δ'(p)).
        let residue = |num: &crate::Poly, p: Complex64, power: i32| {
            num.eval_complex(p) / (p.powi(power) * d_delta.eval_complex(p))
        };
        let segments = if tau <= 0.0 {
            vec![Segment {
                start: 0.0,
                end: input.duration,
                pieces: tfs
                    .iter()
                    .map(|tf| Piece {
                        a: h * tf.dc_gain(),
                        b: 0.0,
                        c: poles
                            .iter()
                            .map(|&(p, _)| h * residue(&tf.num, p, 1))
                            .collect(),
                    })
                    .collect(),
            }]
        } else {
            let slope = h / tau;
            let rise = tfs
                .iter()
                .map(|tf| {
                    let (n0, d0) = (tf.num.eval(0.0), delta.eval(0.0));
                    let g1 =
                        (tf.num.derivative().eval(0.0) * d0 - n0 * d_delta.eval(0.0)) / (d0 * d0);
                    Piece {
                        a: slope * g1,
                        b: slope * tf.dc_gain(),
                        c: poles
                            .iter()
                            .map(|&(p, _)| slope * residue(&tf.num, p, 2))
                            .collect(),
                    }
                })
                .collect();
            let settle = tfs
                .iter()
                .map(|tf| Piece {
                    a: h * tf.dc_gain(),
                    b: 0.0,
                    c: poles
                        .iter()
                        .map(|&(p, _)| slope * residue(&tf.num, p, 2) * ((p * tau).exp() - 1.0))
                        .collect(),
                })
                .collect();
            let mut segs = vec![Segment {
                start: 0.0,
                end: tau.min(input.duration),
                pieces: rise,
            }];
            if tau < input.duration {
                segs.push(Segment {
                    start: tau,
                    end: input.duration,
                    pieces: settle,
                });
            }
            segs
        };
        Ok(StepResponse {
            outputs: outputs.to_vec(),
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

fn check_separation(roots: &[Complex64]) -> Result<(), StepError> {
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
    /// `y`, `y'` and `y''` at local time `u` from the pole exponentials `e`.
    #[inline]
    fn eval(&self, u: f64, poles: &[(Complex64, f64)], e: &[Complex64]) -> [f64; 3] {
        let mut y = [self.a + self.b * u, self.b, 0.0];
        for ((c, &(p, w)), &ei) in self.c.iter().zip(poles).zip(e) {
            let t0 = c * ei;
            let t1 = t0 * p;
            let t2 = t1 * p;
            y[0] += w * t0.re;
            y[1] += w * t1.re;
            y[2] += w * t2.re;
        }
        y
    }
}

impl StepResponse {
    /// The outputs, in the order of [`StepResponse::peaks`] and
    /// [`StepResponse::eval`].
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    /// Value of each output at time `t` in `(0, T]` (the right limit at
    /// `t = 0` and at the end of a ramp).
    pub fn eval(&self, t: f64) -> Vec<f64> {
        let seg = self
            .segments
            .iter()
            .rev()
            .find(|s| t > s.start)
            .unwrap_or(&self.segments[0]);
        let u = t - seg.start;
        let e = self.exponentials(u);
        seg.pieces
            .iter()
            .map(|p| p.eval(u, &self.poles, &e)[0])
            .collect()
    }

    fn exponentials(&self, u: f64) -> Vec<Complex64> {
        self.poles.iter().map(|&(p, _)| (p * u).exp()).collect()
    }

    /// `sup |y|` of every output over `(0, T]`, each extremum refined to full
    /// precision by safeguarded Newton iteration on `y' = 0`.
    pub fn peaks(&self) -> Result<Vec<Peak>, StepError> {
        let mut best: Vec<Peak> = self
            .outputs
            .iter()
            .map(|_| Peak {
                value: -1.0,
                time: 0.0,
                signed_value: 0.0,
            })
            .collect();
        let n = self.poles.len();
        let mut e = vec![Complex64::new(0.0, 0.0); n];
        let mut prev: Vec<[f64; 3]> = vec![[0.0; 3]; self.outputs.len()];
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
                for (ei, &(p, _)) in e.iter_mut().zip(&self.poles) {
                    *ei = (p * u).exp();
                }
                let t = seg.start + u;
                for (k, piece) in seg.pieces.iter().enumerate() {
                    let y = piece.eval(u, &self.poles, &e);
                    consider(&mut best[k], t, y[0]);
                    if !first && prev[k][1] * y[1] < 0.0 {
                        let (ur, yr) = refine(piece, &self.poles, prev_u, u, prev[k][1]);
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
        Ok(best)
    }

    /// Window length `T`.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `∫_0^T y(t)² dt` of output `k` (index into [`StepResponse::outputs`]),
    /// in closed form: on each segment `y = a + b·u + Σ κⱼ e^{λⱼ u}` (each
    /// pole with its conjugate), and every product integrates exactly.
    pub fn integral_of_square(&self, k: usize) -> f64 {
        let mut total = 0.0;
        for seg in &self.segments {
            let len = seg.end - seg.start;
            let piece = &seg.pieces[k];
            let mut exps: Vec<(Complex64, Complex64)> = Vec::with_capacity(2 * self.poles.len());
            for (&c, &(p, w)) in piece.c.iter().zip(&self.poles) {
                exps.push((0.5 * w * c, p));
                exps.push((0.5 * w * c.conj(), p.conj()));
            }
            let (a, b) = (piece.a, piece.b);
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
        total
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

fn consider(best: &mut Peak, t: f64, y: f64) {
    if y.abs() > best.value {
        *best = Peak {
            value: y.abs(),
            time: t,
            signed_value: y,
        };
    }
}

/// Root of `y'` in `[lo, hi]` (local times, `y'(lo)` has sign of `d_lo`):
/// Newton steps kept inside a shrinking bracket, bisection otherwise.
fn refine(piece: &Piece, poles: &[(Complex64, f64)], lo: f64, hi: f64, d_lo: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (lo, hi);
    let mut e = vec![Complex64::new(0.0, 0.0); poles.len()];
    let at = |u: f64, e: &mut Vec<Complex64>| {
        for (ei, &(p, _)) in e.iter_mut().zip(poles) {
            *ei = (p * u).exp();
        }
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
