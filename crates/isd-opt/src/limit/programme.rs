//! The convex programme over `R = c₀(d + Σ c_k φ_k)`: every measure's
//! squared H2 norm is an exact quadratic `zᵀ M z` in `z = (1, d, c)` (the
//! Gramian of one joint realisation: no frequency sampling), and
//! positive-realness is a second-order cone at each sampled frequency
//! (`|2g Q − 1| ≤ 1`, `g = Re G`; `Re Q ≥ 0` where `g = 0`). Solved by
//! Clarabel.

use super::basis::Basis;
use super::plant::Plant;
use super::system::{System, Tap, quadratic};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use faer::Mat;
use isd_tf::Measure;
use num_complex::Complex64;

/// A measure's squared H2 norm (road velocity to output, no road factor)
/// as `zᵀ M z`, `z = (1, d, c_1 … c_n)`.
pub(crate) fn gram(plant: &Plant, measure: Measure, basis: &Basis) -> Option<Mat<f64>> {
    let sections = plant.measure_sections(measure);
    let mut sys = System::default();
    let road = sys.cascade(&sections.weighting, &Tap::input());
    let reference = sys.cascade(&sections.reference, &road);
    let response = sys.cascade(&sections.response, &road).times(plant.damper);
    if reference.d != 0.0 || response.d != 0.0 {
        return None;
    }
    let phis = basis.push(&mut sys, &response);
    let x = sys.gramian()?;
    let rows: Vec<&Tap> = [&reference, &response]
        .into_iter()
        .chain(phis.iter())
        .collect();
    let n = rows.len();
    let mut m = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..=i {
            let v = quadratic(rows[i], &x, rows[j]) * plant.scale;
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
    Some(m)
}

/// Discs of `q = Q/c₀` with `γ = c₀·Re G` below this are replaced by the
/// disc of this `γ`: nested in theirs (both tangent to the imaginary axis
/// at 0), so still sufficient, and never so large against `|q|` that the
/// interior-point method cannot tell their interior from their boundary.
/// It bounds `|q|` by `1/GAMMA` only where `Re G` is that small.
const GAMMA: f64 = 1e-4;

/// `q(jω) = Q(jω)/c₀ = α + βᵀ x` at one frequency, with `γ = c₀ Re G(jω)`:
/// positive-real there is `Re q ≥ γ |q|²`.
#[derive(Clone, Debug)]
pub(crate) struct Sample {
    alpha: Complex64,
    beta: Vec<Complex64>,
    gamma: f64,
}

impl Sample {
    /// The affine map at `omega`.
    pub(crate) fn new(plant: &Plant, basis: &Basis, omega: f64) -> Sample {
        let (q0, n, g) = plant.at(omega);
        let beta = std::iter::once(n)
            .chain(basis.at(omega / plant.scale).into_iter().map(|p| p * n))
            .collect();
        Sample {
            alpha: q0 / plant.damper,
            beta,
            gamma: (g.re * plant.damper).max(0.0),
        }
    }

    /// `q(jω)` at `x`.
    pub(crate) fn q(&self, x: &[f64]) -> Complex64 {
        self.alpha
            + self
                .beta
                .iter()
                .zip(x)
                .map(|(b, x)| b * x)
                .sum::<Complex64>()
    }

    /// How far inside its disc `q(jω)` is: `(Re q − γ|q|²)/(1 + |q|)`
    /// (`< 0` outside).
    pub(crate) fn margin(&self, x: &[f64]) -> f64 {
        let q = self.q(x);
        (q.re - self.gamma * q.norm_sqr()) / (1.0 + q.norm())
    }
}

/// What the programme minimises and holds.
pub(crate) struct Programme<'a> {
    /// `Σ w zᵀ M z` minimised.
    pub objective: Vec<(&'a Mat<f64>, f64)>,
    /// `zᵀ M z ≤ bound`.
    pub constraints: Vec<(&'a Mat<f64>, f64)>,
}

/// Why Clarabel gave no solution.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Failure {
    /// The constraints cannot all be met (certificate from the solver).
    Infeasible,
    /// Any other solver status.
    Solver(String),
}

/// The programme's solution.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// `(d, c)`.
    pub x: Vec<f64>,
}

impl Programme<'_> {
    /// Solves with the passivity cones at `samples`.
    pub(crate) fn solve(&self, samples: &[Sample]) -> Result<Solution, Failure> {
        let n = self.objective[0].0.nrows() - 1;
        // Objective ½xᵀPx + qᵀx, normalised so that x = 0 gives 1.
        let at_zero: f64 = self.objective.iter().map(|(m, w)| w * m[(0, 0)]).sum();
        let norm = 1.0 / at_zero;
        let mut p = vec![vec![0.0; n]; n];
        let mut q = vec![0.0; n];
        for (m, w) in &self.objective {
            for i in 0..n {
                q[i] += 2.0 * w * norm * m[(i + 1, 0)];
                for j in 0..n {
                    p[i][j] += 2.0 * w * norm * m[(i + 1, j + 1)];
                }
            }
        }
        // A ridge of 10⁻⁹: the directions the measures barely see (basis
        // functions where the car does not respond) stay bounded.
        for (i, row) in p.iter_mut().enumerate() {
            row[i] += 2e-9;
        }
        let mut rows = Rows::new(n);
        let mut cones = Vec::new();
        let (linear, conic): (Vec<&Sample>, Vec<&Sample>) =
            samples.iter().partition(|s| s.gamma == 0.0);
        for s in &linear {
            let row: Vec<f64> = s.beta.iter().map(|b| -b.re).collect();
            rows.push(s.alpha.re, &row);
        }
        if !linear.is_empty() {
            cones.push(SupportedConeT::NonnegativeConeT(linear.len()));
        }
        for s in &conic {
            // |2γq − 1| ≤ 1
            let k = 2.0 * s.gamma.max(GAMMA);
            rows.push(1.0, &vec![0.0; n]);
            let re: Vec<f64> = s.beta.iter().map(|b| -k * b.re).collect();
            rows.push(k * s.alpha.re - 1.0, &re);
            let im: Vec<f64> = s.beta.iter().map(|b| -k * b.im).collect();
            rows.push(k * s.alpha.im, &im);
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
        for (m, bound) in &self.constraints {
            let f = factor(m);
            // held 10⁻⁶ inside, so that the solver's tolerance leaves the
            // verified design within the limit
            let scale = 1.0 / (bound.sqrt() * (1.0 - 1e-6));
            rows.push(1.0, &vec![0.0; n]);
            for r in &f {
                let a: Vec<f64> = r[1..].iter().map(|v| -v * scale).collect();
                rows.push(r[0] * scale, &a);
            }
            cones.push(SupportedConeT::SecondOrderConeT(f.len() + 1));
        }
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(400)
            .build()
            .map_err(|e| Failure::Solver(format!("{e:?}")))?;
        let pm = upper_csc(&p);
        let (am, b) = rows.finish();
        let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
            .map_err(|e| Failure::Solver(format!("{e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            // Stalled close to the optimum: a candidate all the same (every
            // answer is verified exactly afterwards).
            SolverStatus::InsufficientProgress | SolverStatus::MaxIterations
                if sol.r_prim < 1e-6 => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(Failure::Infeasible);
            }
            other => return Err(Failure::Solver(format!("{other:?}"))),
        }
        Ok(Solution { x: sol.x.clone() })
    }
}

/// `F` with `FᵀF = M` (rows of `F`), from the symmetric eigendecomposition
/// with eigenvalues below `10⁻¹⁴·max` dropped.
fn factor(m: &Mat<f64>) -> Vec<Vec<f64>> {
    let n = m.nrows();
    let Ok(eig) = m.self_adjoint_eigen(faer::Side::Lower) else {
        return Vec::new();
    };
    let (u, s) = (eig.U(), eig.S().column_vector());
    let top = (0..n).map(|i| s[i]).fold(0.0, f64::max);
    (0..n)
        .filter(|&i| s[i] > 1e-14 * top)
        .map(|i| {
            let r = s[i].sqrt();
            (0..n).map(|j| r * u[(j, i)]).collect()
        })
        .collect()
}

/// The rows of `A` and `b` of Clarabel's `A x + s = b`, collected as rows.
struct Rows {
    n: usize,
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
}

impl Rows {
    fn new(n: usize) -> Rows {
        Rows {
            n,
            a: Vec::new(),
            b: Vec::new(),
        }
    }

    fn push(&mut self, b: f64, a: &[f64]) {
        self.b.push(b);
        self.a.push(a.to_vec());
    }

    fn finish(self) -> (CscMatrix<f64>, Vec<f64>) {
        let m = self.a.len();
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..self.n {
            for i in 0..m {
                let v = self.a[i][j];
                if v != 0.0 {
                    rowval.push(i);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        (CscMatrix::new(m, self.n, colptr, rowval, nzval), self.b)
    }
}

/// The upper triangle of a dense symmetric matrix in CSC.
pub(crate) fn upper_csc(p: &[Vec<f64>]) -> CscMatrix<f64> {
    let n = p.len();
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, row) in p.iter().enumerate().take(j + 1) {
            let v = 0.5 * (row[j] + p[j][i]);
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// The squared norm `zᵀ M z` at `x` (`z = (1, x)`).
pub(crate) fn value(m: &Mat<f64>, x: &[f64]) -> f64 {
    let z: Vec<f64> = std::iter::once(1.0).chain(x.iter().copied()).collect();
    let n = z.len();
    (0..n)
        .map(|i| z[i] * (0..n).map(|j| m[(i, j)] * z[j]).sum::<f64>())
        .sum()
}
