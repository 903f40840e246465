//! A lower bound on the passive limit: the Lagrangian dual of the
//! programme over *every* stable `R`, not a basis.
//!
//! Every passive suspension has `1/Q − G = 1/Y₂` positive-real, so at every
//! point `s` of the open right half-plane `Q(s)` lies in the disc
//! `|2g Q(s) − 1| ≤ 1`, `g = Re G(s)`, and (`Y₂` real) at `s̄` with the
//! conjugate value. At points `s_i` — near the axis, where the programme's
//! cones bind, and on the real axis, where a negative static spring would
//! hide from cones on the axis — and their mirrors, a second-order-cone
//! multiplier `(t_i, λ_i)` on each disc (the mirror's `λ̄_i`: what keeps
//! `R` real) and `μ_k ≥ 0` on the measures' constraints make the
//! Lagrangian a quadratic in `R` plus terms linear in the bounded
//! functionals `R(s_i)`. Its infimum over every causal `R` is closed-form
//! (Wiener–Hopf, with the reproducing kernels at the points), a concave
//! quadratic in the multipliers, maximised by Clarabel; by weak duality no
//! passive suspension beats it.
//!
//! It is computed on the circle `z = (s − ω₀)/(s + ω₀)` by FFT: the outer
//! factor of the objective's spectral density from its cepstrum, the
//! causal part by dropping the negative Fourier modes. The bound rests on
//! that discretisation; its error is estimated by doubling the grid and
//! subtracted.

use super::plant::Plant;
use super::programme::upper_csc;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use isd_tf::{Measure, Poly};
use num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

type C = Complex64;

/// The quadratic bounded: `Σ w_i h2_i` (squared H2 norms from road
/// velocity, no road factor) over passive suspensions with `h2_k ≤ X_k`.
pub(crate) struct Lagrangian<'a> {
    pub plant: &'a Plant,
    /// `(measure, w_i)`.
    pub objective: Vec<(Measure, f64)>,
    /// `(measure, X_k)`.
    pub constraints: Vec<(Measure, f64)>,
}

/// A lower bound on the quadratic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bound {
    /// The dual value on the finer grid, less its estimated error.
    pub value: f64,
    /// The estimated error: the change from the coarser grid to the finer.
    pub error: f64,
}

/// Grid sizes: the constraints' multipliers are chosen on the first, the
/// bound evaluated on the other two.
const CHOICE: usize = 1 << 13;
const COARSE: usize = 1 << 15;
const FINE: usize = 1 << 16;
/// Points per decade near the axis, over `[ω₁/100, 100 ω₂]`.
const PER_DECADE: f64 = 12.0;
/// Their distances from the axis, as fractions of their frequency.
const DEPTHS: [f64; 3] = [0.03, 0.15, 0.6];
/// Rounds of refinement around the points whose multipliers are active
/// (above `ACTIVE` of the largest; the `REFINED` largest refined): on the
/// committed cars they bring the gap from 1.2–6.3 % to 0.4–4.1 %, at
/// about 1–2 s (the programme's size grows with the cube of the points).
const REFINEMENTS: usize = 2;
const ACTIVE: f64 = 1e-5;
const REFINED: usize = 30;
/// Golden-section steps per constraint multiplier, and sweeps over them
/// (with fewer points and a coarser grid than the bound's).
const STEPS: usize = 14;
const SWEEPS: usize = 2;

/// A point `s` of the right half-plane, where every passive suspension
/// has `|2g Q(s) − 1| ≤ 1`, `g = Re G(s) > 0`.
#[derive(Clone, Copy, Debug)]
struct Point {
    /// `z = (s − ω₀)/(s + ω₀)`.
    z: C,
    s: C,
    g: f64,
    /// `Q₀(s)` and `N(s)`.
    q0: C,
    n: C,
}

/// Everything on the `M` points `θ = 2π(k + ½)/M`, `ω = ω₀ cot(θ/2)`, that
/// does not depend on the multipliers.
struct Grid {
    /// `dω/dθ`.
    jac: Vec<f64>,
    /// Per measure of [`Lagrangian::measures`]: `(A, B)` at each point.
    affine: Vec<Vec<(C, C)>>,
    /// `F(jω)`, the factor of every `B` with zeros on or near the axis.
    axis: Vec<C>,
    axis_factor: Option<Poly>,
    /// `|1 − z|²` and `|1 + z|²`.
    ends: Vec<(f64, f64)>,
}

impl Lagrangian<'_> {
    /// Every measure of the objective and the constraints, once.
    fn measures(&self) -> Vec<Measure> {
        let mut m: Vec<Measure> = self
            .objective
            .iter()
            .chain(&self.constraints)
            .map(|t| t.0)
            .collect();
        m.sort();
        m.dedup();
        m
    }

    /// The weight of each of [`Lagrangian::measures`] at the constraints'
    /// multipliers `mu`.
    fn weights(&self, mu: &[f64]) -> Vec<f64> {
        let measures = self.measures();
        let at = |m: Measure| measures.iter().position(|&x| x == m).expect("listed");
        let mut w = vec![0.0; measures.len()];
        for &(m, v) in &self.objective {
            w[at(m)] += v;
        }
        for (&(m, _), &u) in self.constraints.iter().zip(mu) {
            w[at(m)] += u;
        }
        w
    }

    /// The lower bound, with the half-planes facing the programme's
    /// solution `x` in `basis`; `None` where the spectral factor cannot be
    /// formed or the quadratic programme fails.
    pub(crate) fn bound(&self) -> Option<Bound> {
        let mut planner = FftPlanner::new();
        let mu = self.constraint_multipliers(&self.points(&[0.15], 4.0), &mut planner)?;
        // the multipliers chosen on the finer grid, where the active
        // points are refined; the coarser's value at the same multipliers
        // says how far the discretisation moves it
        let grid = self.grid(FINE);
        let mut points = self.points(&DEPTHS, PER_DECADE);
        let (mut fine, mut lambda) = self.dual(&grid, &points, &mu, None, &mut planner)?;
        let mut steps = (10f64.powf(1.0 / PER_DECADE), 10f64.powf(0.25));
        for _ in 0..REFINEMENTS {
            steps = (steps.0.sqrt(), steps.1.sqrt());
            let (mut next, largest) = active(&points, &lambda);
            next.extend(self.at(beside(&largest, steps)));
            let Some((value, l)) = self.dual(&grid, &next, &mu, None, &mut planner) else {
                break;
            };
            if !(value > fine) {
                break;
            }
            (fine, lambda, points) = (value, l, next);
        }
        let (coarse, _) = self.dual(
            &self.grid(COARSE),
            &points,
            &mu,
            Some(&lambda),
            &mut planner,
        )?;
        let error = (fine - coarse).abs();
        Some(Bound {
            value: fine - error,
            error,
        })
    }

    /// `μ` by golden section on each constraint's in turn (the dual is
    /// concave in them), on the coarsest grid: in decades of the
    /// objective's value at `R = 0` per unit of the constraint's level, from
    /// 10⁻⁶ to 10³ of it, or 0.
    fn constraint_multipliers(
        &self,
        points: &[Point],
        planner: &mut FftPlanner<f64>,
    ) -> Option<Vec<f64>> {
        let n = self.constraints.len();
        let mut mu = vec![0.0; n];
        if n == 0 {
            return Some(mu);
        }
        let grid = self.grid(CHOICE);
        let measures = self.measures();
        let objective: f64 = self
            .objective
            .iter()
            .map(|&(m, w)| {
                let i = measures.iter().position(|&x| x == m).expect("listed");
                let sum: f64 = grid.affine[i]
                    .iter()
                    .zip(&grid.jac)
                    .map(|((a, _), j)| a.norm_sqr() * j)
                    .sum();
                w * sum / grid.jac.len() as f64
            })
            .sum();
        for _ in 0..if n == 1 { 1 } else { SWEEPS } {
            for k in 0..n {
                let scale = objective / self.constraints[k].1;
                let mut at = |u: Option<f64>, mu: &mut Vec<f64>| {
                    mu[k] = u.map_or(0.0, |u| scale * 10f64.powf(u));
                    self.dual(&grid, points, mu, None, planner)
                        .map_or(f64::NEG_INFINITY, |d| d.0)
                };
                let (mut a, mut b) = (-6.0, 3.0);
                let r = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..STEPS {
                    let (c, d) = (b - r * (b - a), a + r * (b - a));
                    if at(Some(c), &mut mu) >= at(Some(d), &mut mu) {
                        b = d;
                    } else {
                        a = c;
                    }
                }
                let best = [None, Some(0.5 * (a + b))]
                    .into_iter()
                    .map(|u| (u, at(u, &mut mu)))
                    .fold(
                        (None, f64::NEG_INFINITY),
                        |x, y| if y.1 > x.1 { y } else { x },
                    );
                mu[k] = best.0.map_or(0.0, |u| scale * 10f64.powf(u));
            }
        }
        Some(mu)
    }

    /// The points: near the axis at `depths`, `per_decade`, and on the
    /// real axis.
    fn points(&self, depths: &[f64], per_decade: f64) -> Vec<Point> {
        let (w1, w2) = self.plant.modes();
        let log_grid = |lo: f64, hi: f64, per_decade: f64| {
            let n = ((hi / lo).log10() * per_decade).ceil() as usize;
            (0..=n).map(move |k| lo * (hi / lo).powf(k as f64 / n as f64))
        };
        let near = log_grid(w1 / 100.0, w2 * 100.0, per_decade)
            .flat_map(|w| depths.iter().map(move |e| C::new(e * w, w)));
        let real = log_grid(w1 / 1000.0, w2 * 100.0, 4.0).map(|w| C::new(w, 0.0));
        self.at(near.chain(real))
    }

    /// The points at `s` where `Re G(s) > 0`.
    fn at(&self, s: impl IntoIterator<Item = C>) -> Vec<Point> {
        let plant = self.plant;
        let w0 = plant.scale;
        s.into_iter()
            .filter_map(|s| {
                let (q0, n, g) = plant.at_point(s);
                (g.re > 0.0 && g.re.is_finite()).then(|| Point {
                    z: (s - w0) / (s + w0),
                    s,
                    g: g.re,
                    q0,
                    n,
                })
            })
            .collect()
    }

    /// The samples at `m` points.
    fn grid(&self, m: usize) -> Grid {
        let plant = self.plant;
        let w0 = plant.scale;
        let measures = self.measures();
        let factors: Vec<Poly> = measures.iter().map(|&m| plant.axis_factor(m)).collect();
        let axis_factor = factors
            .windows(2)
            .all(|p| p[0] == p[1])
            .then(|| factors[0].clone())
            .filter(|f| f.degree().is_some_and(|d| d > 0));
        let mut g = Grid {
            jac: Vec::with_capacity(m),
            affine: vec![Vec::with_capacity(m); measures.len()],
            axis: Vec::with_capacity(m),
            axis_factor,
            ends: Vec::with_capacity(m),
        };
        let affine: Vec<_> = measures.iter().map(|&m| plant.affine(m)).collect();
        for k in 0..m {
            let theta = 2.0 * PI * (k as f64 + 0.5) / m as f64;
            let omega = w0 / (theta / 2.0).tan();
            g.jac.push((w0 * w0 + omega * omega) / (2.0 * w0));
            for (i, f) in affine.iter().enumerate() {
                g.affine[i].push(f(omega));
            }
            g.axis.push(
                g.axis_factor
                    .as_ref()
                    .map_or(C::new(1.0, 0.0), |f| f.eval_jw(omega)),
            );
            let z = C::from_polar(1.0, theta);
            g.ends.push(((1.0 - z).norm_sqr(), (1.0 + z).norm_sqr()));
        }
        g
    }

    /// The dual function at the constraints' multipliers `mu` and the
    /// points' multipliers: `fixed`, or those maximising it (by Clarabel);
    /// with the points' multipliers.
    fn dual(
        &self,
        grid: &Grid,
        points: &[Point],
        mu: &[f64],
        fixed: Option<&[Multiplier]>,
        planner: &mut FftPlanner<f64>,
    ) -> Option<(f64, Vec<Multiplier>)> {
        let w = self.weights(mu);
        let m = grid.jac.len();
        let (mut phi, mut eta, mut c) = (Vec::with_capacity(m), Vec::with_capacity(m), 0.0);
        for k in 0..m {
            let (mut p, mut e, mut ck) = (0.0, C::new(0.0, 0.0), 0.0);
            for (i, wi) in w.iter().enumerate() {
                let (a, b) = grid.affine[i][k];
                p += wi * b.norm_sqr();
                e += a * b.conj() * *wi;
                ck += wi * a.norm_sqr();
            }
            let j = grid.jac[k];
            phi.push(p * j);
            eta.push(e * j);
            c += ck * j;
        }
        let c = c / m as f64;
        let outer = Outer::new(grid, &phi, planner)?;
        let u: Vec<C> = eta
            .iter()
            .zip(&outer.values)
            .map(|(e, f)| e / f.conj())
            .collect();
        let causal = coefficients(&u, planner);
        let energy: f64 = causal.iter().map(|v| v.norm_sqr()).sum();
        // each point's multiplier (t, λ), |λ| ≤ t, adds
        // −t + Re λ − Re(λ̄ (2g Q(s))) to the Lagrangian; through
        // R(s) = ⟨ρ, k⟩/φ(z), with β = −2g N/φ(z), it shifts P₊u by
        // Σ λ β̄ k/2
        let terms: Vec<(C, C)> = points
            .iter()
            .map(|p| {
                (
                    -2.0 * p.g * p.n / outer.at(grid, p.z, p.s),
                    horner(&causal, p.z),
                )
            })
            .collect();
        let n = points.len();
        // ⟨k_i, k_j⟩ and, for the mirror points conj(s_j) (a real Y₂ meets
        // the disc there too, with the conjugate multiplier: what keeps R
        // real), ⟨k_i, k̄_j⟩
        let gram = |i: usize, j: usize| {
            terms[i].0.conj() * terms[j].0 / (1.0 - points[i].z.conj() * points[j].z)
        };
        let mirror = |i: usize, j: usize| {
            (terms[i].0 * terms[j].0).conj() / (1.0 - (points[i].z * points[j].z).conj())
        };
        let linear: Vec<(f64, f64)> = points
            .iter()
            .zip(&terms)
            .map(|(p, (beta, pu))| {
                let bp = beta * pu;
                (
                    -1.0 + 2.0 * p.g * p.q0.re + bp.re,
                    2.0 * p.g * p.q0.im + bp.im,
                )
            })
            .collect();
        let lambda = match fixed {
            Some(l) => l.to_vec(),
            None => conic_qp(n, &gram, &mirror, &linear, c)?,
        };
        let qp = lagrangian(&lambda, &gram, &mirror, &linear);
        let held: f64 = self
            .constraints
            .iter()
            .zip(mu)
            .map(|(&(_, x), &u)| u * x)
            .sum();
        let value = c - energy - qp - held;
        value.is_finite().then_some((value, lambda))
    }
}

/// A point's multiplier `(t, a, b)`, `λ = a + j b`, `|λ| ≤ t`.
type Multiplier = (f64, f64, f64);

/// The points whose multipliers are above [`ACTIVE`] of the largest, and the
/// [`REFINED`] of them with the largest.
fn active(points: &[Point], lambda: &[Multiplier]) -> (Vec<Point>, Vec<Point>) {
    let top = lambda.iter().map(|l| l.0).fold(0.0, f64::max);
    let mut kept: Vec<(Point, f64)> = points
        .iter()
        .zip(lambda)
        .filter(|(_, l)| l.0 > ACTIVE * top)
        .map(|(p, l)| (*p, l.0))
        .collect();
    kept.sort_by(|a, b| b.1.total_cmp(&a.1));
    let all: Vec<Point> = kept.iter().map(|k| k.0).collect();
    let largest = all.iter().take(REFINED).copied().collect();
    (all, largest)
}

/// Points beside `points`: near the axis (`s = (ε + j)ω`) a `steps.0`
/// in frequency either side, and those three at half the depth `ε`; on
/// the real axis a `steps.1` either side.
fn beside(points: &[Point], steps: (f64, f64)) -> Vec<C> {
    let mut s = Vec::new();
    for p in points {
        if p.s.im > 0.0 {
            let (w, e, h) = (p.s.im, p.s.re / p.s.im, steps.0);
            s.extend([w * h, w / h].map(|w| C::new(e * w, w)));
            s.extend([w, w * h, w / h].map(|w| C::new(0.5 * e * w, w)));
        } else {
            let h = steps.1;
            s.extend([p.s.re * h, p.s.re / h].map(|w| C::new(w, 0.0)));
        }
    }
    s
}

/// The multipliers minimising `Σ t_i + Σ (a_i f_i + b_i e_i) + ¼ (μᴴ G μ +
/// Re λᵀ W λ)` over `|λ_i| ≤ t_i`, `λ = a + j b`, `μ = λ̄`: each point and
/// its mirror with the conjugate multiplier. By Clarabel, each
/// point's variables scaled by `G`'s diagonal and the objective's scale
/// `c`.
fn conic_qp(
    n: usize,
    gram: &dyn Fn(usize, usize) -> C,
    mirror: &dyn Fn(usize, usize) -> C,
    linear: &[(f64, f64)],
    c: f64,
) -> Option<Vec<Multiplier>> {
    if n == 0 {
        return Some(Vec::new());
    }
    let scale: Vec<f64> = (0..n)
        .map(|i| (0.5 * gram(i, i).re).max(1e-300).sqrt())
        .collect();
    let root = c.abs().max(1e-300).sqrt();
    // x = (t_i, a_i, b_i) per point, each √c·(scaled)/scale_i
    let m = 3 * n;
    let mut p = vec![vec![0.0; m]; m];
    for i in 0..n {
        for j in 0..n {
            let g = gram(i, j) * (0.5 / (scale[i] * scale[j]));
            p[3 * i + 1][3 * j + 1] = g.re;
            p[3 * i + 2][3 * j + 2] = g.re;
            p[3 * i + 1][3 * j + 2] = g.im;
            p[3 * i + 2][3 * j + 1] = -g.im;
            // Re(λ_i λ_j W_ij)/2 over ½xᵀPx
            let w = mirror(i, j) * (0.5 / (scale[i] * scale[j]));
            p[3 * i + 1][3 * j + 1] += w.re;
            p[3 * i + 2][3 * j + 2] -= w.re;
            p[3 * i + 1][3 * j + 2] -= w.im;
            p[3 * i + 2][3 * j + 1] -= w.im;
        }
        for k in 0..3 {
            p[3 * i + k][3 * i + k] += 1e-12;
        }
    }
    let mut q = vec![0.0; m];
    for i in 0..n {
        let f = 1.0 / (scale[i] * root);
        q[3 * i] = f;
        q[3 * i + 1] = linear[i].0 * f;
        q[3 * i + 2] = linear[i].1 * f;
    }
    let pm = upper_csc(&p);
    let a = CscMatrix::new(m, m, (0..=m).collect(), (0..m).collect(), vec![-1.0; m]);
    let b = vec![0.0; m];
    let cones = vec![SupportedConeT::SecondOrderConeT(3); n];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        // its KKT system is dense (the kernels couple every point):
        // faer's supernodal factor is 1.6× QDLDL's here; one thread, as
        // the levels of a study already run in parallel
        .direct_solve_method("faer".into())
        .max_threads(1)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&pm, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        _ => return None,
    }
    // the solver's point, pulled into the cones, unscaled
    let x = &solver.solution.x;
    Some(
        (0..n)
            .map(|i| {
                let k = root / scale[i];
                let (a, b) = (x[3 * i + 1] * k, x[3 * i + 2] * k);
                ((x[3 * i] * k).max(a.hypot(b)), a, b)
            })
            .collect(),
    )
}

/// Twice the minimised quantity of [`conic_qp`] at `lam`, from the exact
/// kernels (or 0, at `λ = 0`, where that is lower): the dual's value at
/// any multipliers in the cones is a bound, whatever the solver's
/// accuracy.
fn lagrangian(
    lam: &[Multiplier],
    gram: &dyn Fn(usize, usize) -> C,
    mirror: &dyn Fn(usize, usize) -> C,
    linear: &[(f64, f64)],
) -> f64 {
    let n = lam.len();
    let mu: Vec<C> = lam.iter().map(|&(_, a, b)| C::new(a, -b)).collect();
    let mut quad = 0.0;
    for i in 0..n {
        for j in 0..n {
            quad += (mu[i].conj() * gram(i, j) * mu[j]).re
                + (mu[i].conj() * mu[j].conj() * mirror(i, j)).re;
        }
    }
    let value = 0.25 * quad
        + lam
            .iter()
            .zip(linear)
            .map(|(&(t, a, b), &(f, e))| t + a * f + b * e)
            .sum::<f64>();
    2.0 * value.min(0.0)
}

/// The Fourier coefficients `f_k`, `0 ≤ k < M/2`, of samples on the grid
/// (`f(θ) = Σ f_k e^{ikθ}`).
fn coefficients(f: &[C], planner: &mut FftPlanner<f64>) -> Vec<C> {
    let m = f.len();
    let mut buf = f.to_vec();
    planner.plan_fft_forward(m).process(&mut buf);
    buf.truncate(m / 2);
    // the grid's half-step offset
    buf.iter_mut()
        .enumerate()
        .for_each(|(k, v)| *v *= C::from_polar(1.0 / m as f64, -PI * k as f64 / m as f64));
    buf
}

/// `Σ c_k z^k`.
fn horner(c: &[C], z: C) -> C {
    c.iter().rev().fold(C::new(0.0, 0.0), |acc, v| acc * z + v)
}

/// The outer function `φ` with `|φ|² = Φ` on the circle: the zeros of `Φ`
/// at `z = ±1` (`ω = ∞`, `0`) and on the axis (the grid's `F`) factored
/// exactly, the rest from the cepstrum.
struct Outer {
    values: Vec<C>,
    /// `log` of the rest: `Σ c_k z^k`.
    cepstrum: Vec<C>,
    ends: (i32, i32),
}

impl Outer {
    /// `None` where the orders of the zeros at the ends are not whole.
    fn new(grid: &Grid, phi: &[f64], planner: &mut FftPlanner<f64>) -> Option<Outer> {
        let m = phi.len();
        let rest: Vec<f64> = phi
            .iter()
            .zip(&grid.axis)
            .map(|(p, a)| p / a.norm_sqr())
            .collect();
        // orders at ω = ∞ (k = 0, 1) and ω = 0 (k = m/2 − 1, m/2 − 2), in
        // powers of |1 ∓ z|²
        let order = |i: usize, j: usize, e: fn(&(f64, f64)) -> f64| -> Option<i32> {
            let slope = (rest[i] / rest[j]).ln() / (e(&grid.ends[i]) / e(&grid.ends[j])).ln();
            let r = slope.round();
            ((slope - r).abs() < 0.25 && r.is_finite()).then_some(r as i32)
        };
        let p = order(0, 1, |e| e.0)?;
        let q = order(m / 2 - 1, m / 2 - 2, |e| e.1)?;
        let log: Vec<C> = (0..m)
            .map(|k| {
                let (a, b) = grid.ends[k];
                C::new(rest[k].ln() - p as f64 * a.ln() - q as f64 * b.ln(), 0.0)
            })
            .collect();
        if log.iter().any(|v| !v.re.is_finite()) {
            return None;
        }
        let mut cepstrum = coefficients(&log, planner);
        cepstrum[0] *= 0.5;
        let mut outer = Outer {
            values: Vec::new(),
            cepstrum,
            ends: (p, q),
        };
        // on the grid, from the same series (the offset undone)
        let mut buf = vec![C::new(0.0, 0.0); m];
        for (k, c) in outer.cepstrum.iter().enumerate() {
            buf[k] = c * C::from_polar(1.0, PI * k as f64 / m as f64);
        }
        planner.plan_fft_inverse(m).process(&mut buf);
        outer.values = (0..m)
            .map(|k| {
                let z = C::from_polar(1.0, 2.0 * PI * (k as f64 + 0.5) / m as f64);
                outer.ends_at(z) * buf[k].exp() * grid.axis[k]
            })
            .collect();
        Some(outer)
    }

    /// `(1 − z)^p (1 + z)^q`.
    fn ends_at(&self, z: C) -> C {
        (1.0 - z).powi(self.ends.0) * (1.0 + z).powi(self.ends.1)
    }

    /// `φ(z)` inside the disc (`s` its point of the half-plane).
    fn at(&self, grid: &Grid, z: C, s: C) -> C {
        let axis = grid
            .axis_factor
            .as_ref()
            .map_or(C::new(1.0, 0.0), |f| f.eval_complex(s));
        self.ends_at(z) * horner(&self.cepstrum, z).exp() * axis
    }
}
