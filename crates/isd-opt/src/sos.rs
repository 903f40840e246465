//! Global lower bounds of a rational function on the box `[-1, 1]ⁿ` (and
//! polynomial constraints) by Lasserre's moment/sum-of-squares hierarchy,
//! solved with Clarabel's semidefinite cone, and verified a posteriori.
//!
//! For `min p/d` with `d > 0` on `K = {t ∈ [-1,1]ⁿ : g_j(t) ≥ 0}`, order `r`
//! solves the moment problem
//! `min L(p)  s.t.  L(d) = 1,  M_r(y) ⪰ 0,  M_{r-⌈deg g/2⌉}(g·y) ⪰ 0`
//! for `g ∈ {1 − t_k²} ∪ {g_j}`. Its dual is the certificate
//! `p − γ·d = σ₀ + Σ_g g·σ_g` with sums of squares `σ = bᵀ Z b`, `Z ⪰ 0`,
//! whose `γ` bounds `p/d` from below on `K`. In one variable, order
//! `⌈deg/2⌉` is exact (Markov–Lukács).
//!
//! The solver's `γ` is not trusted as it stands: the Gram matrices are
//! projected onto the PSD cone and the identity's residual `ρ` is
//! recomputed, so that `p − γd − ρ ≥ 0` holds on the set exactly (up to
//! rounding); [`crate::bernstein::verify_ratio`] turns that into a bound.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use faer::Mat;
use isd_lapack as _;
use isd_tf::{Monomial, MultiPoly, Ring};
use std::collections::HashMap;

/// Most moments a relaxation may have: Clarabel factors each PSD block's
/// scaling densely, so time grows with the sixth power of the moment
/// matrix's side; 210 moments is order 4 in four variables.
pub const MAX_MOMENTS: usize = 210;

/// Clarabel's time limit per relaxation (seconds): a relaxation stopped by
/// it still yields a verified (looser) bound.
const TIME_LIMIT: f64 = 10.0;

/// Exponent vectors in `n` variables of total degree ≤ `degree`, graded,
/// trimmed as [`MultiPoly`] stores them.
fn monomials(n: usize, degree: usize) -> Vec<Monomial> {
    let mut out = vec![vec![0u8; n]];
    let mut last = vec![vec![0u8; n]];
    for _ in 0..degree {
        let mut next = Vec::new();
        for m in &last {
            // Raise a variable at or after the last raised one: each monomial once.
            let start = m.iter().rposition(|&e| e > 0).unwrap_or(0);
            for v in start..n {
                let mut e = m.clone();
                e[v] += 1;
                next.push(e);
            }
        }
        out.extend(next.iter().cloned());
        last = next;
    }
    out.into_iter().map(trim).collect()
}

fn trim(mut m: Monomial) -> Monomial {
    while m.last() == Some(&0) {
        m.pop();
    }
    m
}

/// Products in the Chebyshev basis, per variable
/// `T_a·T_b = (T_{a+b} + T_{|a−b|})/2`: the expansion of `T_α·T_β`.
fn chebyshev_product(a: &[u8], b: &[u8]) -> Vec<(Monomial, f64)> {
    let n = a.len().max(b.len());
    let mut out: Vec<(Monomial, f64)> = vec![(Vec::with_capacity(n), 1.0)];
    for k in 0..n {
        let (x, y) = (
            a.get(k).copied().unwrap_or(0),
            b.get(k).copied().unwrap_or(0),
        );
        if x == 0 || y == 0 {
            for (m, _) in &mut out {
                m.push(x + y);
            }
            continue;
        }
        let mut next = Vec::with_capacity(2 * out.len());
        for (m, c) in out {
            let mut high = m.clone();
            high.push(x + y);
            let mut low = m;
            low.push(x.abs_diff(y));
            next.push((high, 0.5 * c));
            next.push((low, 0.5 * c));
        }
        out = next;
    }
    out.into_iter().map(|(m, c)| (trim(m), c)).collect()
}

/// `T_α·T_β·T_γ` in the Chebyshev basis.
fn chebyshev_triple(a: &[u8], b: &[u8], c: &[u8]) -> Vec<(Monomial, f64)> {
    chebyshev_product(a, b)
        .into_iter()
        .flat_map(|(m, w)| {
            chebyshev_product(&m, c)
                .into_iter()
                .map(move |(k, v)| (k, v * w))
        })
        .collect()
}

/// Re-expresses a polynomial variable by variable: `table[k]` holds the
/// coefficients of basis element `k` of the source in the target basis.
fn change_basis(p: &MultiPoly, table: &[Vec<f64>]) -> MultiPoly {
    let mut terms = Vec::new();
    for (m, c) in p.terms() {
        let mut expanded: Vec<(Monomial, f64)> = vec![(Vec::new(), c)];
        for &e in m {
            let row = &table[e as usize];
            expanded = expanded
                .into_iter()
                .flat_map(|(mono, w)| {
                    row.iter()
                        .enumerate()
                        .filter(|(_, v)| **v != 0.0)
                        .map(move |(j, v)| {
                            let mut next = mono.clone();
                            next.push(j as u8);
                            (next, w * v)
                        })
                })
                .collect();
        }
        terms.extend(expanded.into_iter().map(|(mono, w)| (trim(mono), w)));
    }
    MultiPoly::from_terms(terms)
}

/// `tᵏ` in Chebyshev polynomials, `k ≤ degree` (from `t·T_j = (T_{j+1} + T_{|j−1|})/2`).
fn powers_in_chebyshev(degree: usize) -> Vec<Vec<f64>> {
    let mut table = vec![vec![1.0]];
    for k in 1..=degree {
        let prev = &table[k - 1];
        let mut row = vec![0.0; k + 1];
        for (j, &c) in prev.iter().enumerate() {
            row[j + 1] += 0.5 * c;
            row[j.abs_diff(1)] += 0.5 * c;
        }
        table.push(row);
    }
    table
}

/// `T_k` as powers of `t`, `k ≤ degree` (from `T_{k+1} = 2t·T_k − T_{k−1}`).
fn chebyshev_in_powers(degree: usize) -> Vec<Vec<f64>> {
    let mut table = vec![vec![1.0], vec![0.0, 1.0]];
    for k in 2..=degree.max(1) {
        let mut row = vec![0.0; k + 1];
        for (j, &c) in table[k - 1].iter().enumerate() {
            row[j + 1] += 2.0 * c;
        }
        for (j, &c) in table[k - 2].iter().enumerate() {
            row[j] -= c;
        }
        table.push(row);
    }
    table.truncate(degree + 1);
    table
}

/// `p(c + h·u)` as a polynomial in `u`: the restriction of `p` to the box
/// `[c − h, c + h]`, mapped to `[-1, 1]ⁿ`.
pub fn restrict(p: &MultiPoly, centre: &[f64], half: &[f64]) -> MultiPoly {
    let mut terms = Vec::new();
    for (m, c) in p.terms() {
        let mut expanded: Vec<(Monomial, f64)> = vec![(Vec::new(), c)];
        for (v, &e) in m.iter().enumerate() {
            let (a, h) = (centre[v], half[v]);
            // (a + h·u)^e = Σ_j C(e, j) a^(e−j) h^j u^j
            let row: Vec<f64> = (0..=e as usize)
                .map(|j| {
                    binomial(e as usize, j) as f64
                        * a.powi((e as usize - j) as i32)
                        * h.powi(j as i32)
                })
                .collect();
            expanded = expanded
                .into_iter()
                .flat_map(|(mono, w)| {
                    row.iter()
                        .enumerate()
                        .filter(|(_, x)| **x != 0.0)
                        .map(move |(j, x)| {
                            let mut next = mono.clone();
                            next.resize(v, 0);
                            next.push(j as u8);
                            (next, w * x)
                        })
                })
                .collect();
        }
        terms.extend(expanded.into_iter().map(|(mono, w)| (trim(mono), w)));
    }
    MultiPoly::from_terms(terms)
}

/// Total degree of a polynomial.
pub fn total_degree(p: &MultiPoly) -> usize {
    p.terms()
        .map(|(m, _)| m.iter().map(|&e| e as usize).sum())
        .max()
        .unwrap_or(0)
}

/// Clarabel's verdict on one relaxation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Solved to the requested accuracy.
    Solved,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// Stopped early (numerical trouble, no progress, iteration or time
    /// limit) with a finite iterate: its certificate is still verified, and
    /// usually looser.
    Inaccurate,
    /// The constraints cannot be met on the box (certificate of infeasibility).
    Infeasible,
    /// No usable iterate.
    Failed,
}

impl Status {
    fn from_clarabel(s: SolverStatus) -> Status {
        match s {
            SolverStatus::Solved => Status::Solved,
            SolverStatus::AlmostSolved => Status::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Status::Infeasible
            }
            SolverStatus::NumericalError
            | SolverStatus::InsufficientProgress
            | SolverStatus::MaxIterations
            | SolverStatus::MaxTime => Status::Inaccurate,
            _ => Status::Failed,
        }
    }

    /// Snake-case name for JSON.
    pub fn name(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::AlmostSolved => "almost_solved",
            Status::Inaccurate => "inaccurate",
            Status::Infeasible => "infeasible",
            Status::Failed => "failed",
        }
    }
}

/// One relaxation's result.
#[derive(Clone, Debug)]
pub struct Bound {
    /// Clarabel's status.
    pub status: Status,
    /// The solver's bound `γ` (not yet verified).
    pub gamma: f64,
    /// The certificate's residual `ρ = p − γd − Σ g·σ_g` in powers of `t`,
    /// its Gram matrices projected onto the PSD cone: `p − γd − ρ ≥ 0` on
    /// the set.
    pub residual: MultiPoly,
    /// Estimate of a minimiser: first-order moments `y_{e_k} / y_0`.
    pub point: Vec<f64>,
    /// The relaxation order.
    pub order: usize,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// The relaxation of `min p/d` on `{t ∈ [-1,1]ⁿ : g_j(t) ≥ 0}` at one order.
pub struct Relaxation<'a> {
    /// Number of variables.
    pub vars: usize,
    /// Numerator.
    pub p: &'a MultiPoly,
    /// Denominator, positive on the set.
    pub d: &'a MultiPoly,
    /// Constraints `g_j ≥ 0`.
    pub constraints: &'a [MultiPoly],
}

impl Relaxation<'_> {
    /// The lowest order at which every polynomial fits.
    pub fn min_order(&self) -> usize {
        let deg = [self.p, self.d]
            .into_iter()
            .chain(self.constraints)
            .map(total_degree)
            .max()
            .unwrap_or(0)
            .max(2);
        deg.div_ceil(2)
    }

    /// Number of moments at `order`.
    pub fn moments(&self, order: usize) -> usize {
        binomial(self.vars + 2 * order, self.vars)
    }

    /// Solves the relaxation at `order` and verifies its certificate.
    ///
    /// Everything is expressed in the Chebyshev basis `T_α(t) = Π T_{α_k}(t_k)`
    /// (moments `y_α = L(T_α)`), which is well conditioned on `[-1, 1]ⁿ`
    /// where monomial moment matrices of high degree are not; the residual
    /// is returned in powers of `t`.
    pub fn solve(&self, order: usize) -> Bound {
        let n = self.vars;
        let all = monomials(n, 2 * order);
        let index: HashMap<&Monomial, usize> =
            all.iter().enumerate().map(|(i, m)| (m, i)).collect();
        let to_chebyshev = powers_in_chebyshev(2 * order);
        let cheb = |p: &MultiPoly| change_basis(p, &to_chebyshev);
        let (p_cheb, d_cheb) = (cheb(self.p), cheb(self.d));
        // Localising multipliers: 1 (the moment matrix), the box, the constraints.
        let mut multipliers: Vec<MultiPoly> = vec![MultiPoly::constant(1.0)];
        for k in 0..n {
            let t = MultiPoly::var(k);
            multipliers.push(cheb(&(MultiPoly::constant(1.0) - t.clone() * &t)));
        }
        multipliers.extend(self.constraints.iter().map(cheb));
        let blocks: Vec<(Vec<Monomial>, &MultiPoly)> = multipliers
            .iter()
            .filter_map(|g| {
                let half = total_degree(g).div_ceil(2);
                (half <= order).then(|| (monomials(n, order - half), g))
            })
            .collect();

        // Rows: L(d) = 1, then each block's upper triangle, column by column.
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (m, c) in d_cheb.terms() {
            rows.push(0);
            cols.push(index[m]);
            vals.push(c);
        }
        let mut row = 1;
        let mut cones = vec![SupportedConeT::ZeroConeT(1)];
        for (basis, g) in &blocks {
            for j in 0..basis.len() {
                for i in 0..=j {
                    let scale = if i == j {
                        1.0
                    } else {
                        std::f64::consts::SQRT_2
                    };
                    for (m, c) in g.terms() {
                        for (k, w) in chebyshev_triple(&basis[i], &basis[j], m) {
                            rows.push(row);
                            cols.push(index[&k]);
                            vals.push(-scale * c * w);
                        }
                    }
                    row += 1;
                }
            }
            cones.push(SupportedConeT::PSDTriangleConeT(basis.len()));
        }
        let a = CscMatrix::new_from_triplets(row, all.len(), rows, cols, vals);
        let mut b = vec![0.0; row];
        b[0] = 1.0;
        let mut q = vec![0.0; all.len()];
        for (m, c) in p_cheb.terms() {
            q[index[m]] = c;
        }
        let p = CscMatrix::zeros((all.len(), all.len()));
        let settings = DefaultSettings {
            verbose: false,
            chordal_decomposition_enable: false,
            time_limit: TIME_LIMIT,
            max_iter: 400,
            direct_solve_method: "faer".to_string(),
            ..DefaultSettings::default()
        };
        let failed = |order| Bound {
            status: Status::Failed,
            gamma: f64::NEG_INFINITY,
            residual: MultiPoly::zero(),
            point: vec![0.0; n],
            order,
            iterations: 0,
        };
        let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &b, &cones, settings) else {
            return failed(order);
        };
        solver.solve();
        let sol = &solver.solution;
        let status = Status::from_clarabel(sol.status);
        let usable = sol.z.iter().chain(&sol.x).all(|v| v.is_finite()) && sol.x[0] > 0.0;
        if !matches!(
            status,
            Status::Solved | Status::AlmostSolved | Status::Inaccurate
        ) || !usable
        {
            return Bound {
                status: if status == Status::Infeasible {
                    status
                } else {
                    Status::Failed
                },
                ..failed(order)
            };
        }
        let gamma = -sol.z[0];
        let residual = change_basis(
            &residual(&p_cheb, &d_cheb, gamma, &blocks, &sol.z[1..]),
            &chebyshev_in_powers(2 * order),
        );
        let y0 = sol.x[0];
        let point = (0..n)
            .map(|k| {
                let mut e = vec![0u8; k + 1];
                e[k] = 1;
                (sol.x[index[&e]] / y0).clamp(-1.0, 1.0)
            })
            .collect();
        Bound {
            status,
            gamma,
            residual,
            point,
            order,
            iterations: sol.iterations,
        }
    }
}

/// `ρ = p − γd − Σ g·bᵀZ̃b` in the Chebyshev basis, with `Z̃` the PSD
/// projection of each block's dual (Clarabel's scaled upper triangle).
fn residual(
    p: &MultiPoly,
    d: &MultiPoly,
    gamma: f64,
    blocks: &[(Vec<Monomial>, &MultiPoly)],
    z: &[f64],
) -> MultiPoly {
    {
        let mut r = p.clone() - d.clone() * &MultiPoly::constant(gamma);
        let mut offset = 0;
        for (basis, g) in blocks {
            let s = basis.len();
            let mut gram = Mat::<f64>::zeros(s, s);
            let mut k = offset;
            for j in 0..s {
                for i in 0..=j {
                    let v = if i == j {
                        z[k]
                    } else {
                        z[k] / std::f64::consts::SQRT_2
                    };
                    gram[(i, j)] = v;
                    gram[(j, i)] = v;
                    k += 1;
                }
            }
            offset = k;
            let gram = psd_projection(gram);
            // Σ_ij Z̃_ij·g·T_{β_i}·T_{β_j}, expanded in the Chebyshev basis.
            let mut sos = Vec::with_capacity(s * s);
            for j in 0..s {
                for i in 0..s {
                    if gram[(i, j)] != 0.0 {
                        for (m, c) in g.terms() {
                            for (k, w) in chebyshev_triple(&basis[i], &basis[j], m) {
                                sos.push((k, gram[(i, j)] * c * w));
                            }
                        }
                    }
                }
            }
            r = r - MultiPoly::from_terms(sos);
        }
        r
    }
}

/// The nearest PSD matrix (negative eigenvalues set to zero); a matrix
/// whose eigendecomposition fails is returned as zero, which only loosens
/// the verified bound.
fn psd_projection(a: Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let Ok(evd) = a.self_adjoint_eigen(faer::Side::Lower) else {
        return Mat::zeros(n, n);
    };
    let (u, s) = (evd.U(), evd.S());
    let mut out = Mat::<f64>::zeros(n, n);
    for k in 0..n {
        let lambda = s[k];
        if lambda > 0.0 {
            for j in 0..n {
                for i in 0..n {
                    out[(i, j)] += lambda * u[(i, k)] * u[(j, k)];
                }
            }
        }
    }
    out
}

fn binomial(n: usize, k: usize) -> usize {
    (0..k).fold(1usize, |acc, i| acc * (n - i) / (i + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly1(coeffs: &[f64]) -> MultiPoly {
        MultiPoly::from_terms(coeffs.iter().enumerate().map(|(e, &c)| (vec![e as u8], c)))
    }

    #[test]
    fn monomial_counts_are_binomial() {
        for n in 1..4 {
            for d in 0..6 {
                let m = monomials(n, d);
                assert_eq!(m.len(), binomial(n + d, n));
                let mut sorted = m.clone();
                sorted.sort();
                sorted.dedup();
                assert_eq!(sorted.len(), m.len());
            }
        }
    }

    #[test]
    fn one_variable_bound_is_exact() {
        // (t - 0.3)² (t + 0.8)² + 0.5 t on [-1, 1] over 1 + t²: compare
        // with a fine scan.
        let q = poly1(&[-0.3, 1.0]) * poly1(&[0.8, 1.0]);
        let p = q.clone() * &q + &poly1(&[0.0, 0.5]);
        let d = poly1(&[1.0, 0.0, 1.0]);
        let relax = Relaxation {
            vars: 1,
            p: &p,
            d: &d,
            constraints: &[],
        };
        let b = relax.solve(relax.min_order());
        assert_eq!(b.status, Status::Solved);
        let scan = (0..=200_000)
            .map(|i| -1.0 + 2.0 * i as f64 / 200_000.0)
            .map(|t| p.eval(&[t]) / d.eval(&[t]))
            .fold(f64::INFINITY, f64::min);
        let dense = |q: &MultiPoly| crate::bernstein::Dense::new(q, 1);
        let lb = crate::bernstein::verify_ratio(
            1,
            b.gamma,
            &dense(&p),
            &dense(&d),
            &dense(&b.residual),
            b.gamma - 1e-9,
            1000,
        );
        assert!(lb <= scan + 1e-12, "bound {lb} above the minimum {scan}");
        assert!(scan - lb < 1e-6, "bound {lb} not tight against {scan}");
    }

    #[test]
    fn infeasible_constraints_are_detected() {
        // t ≥ 0.5 and -t ≥ 0.5 cannot both hold.
        let p = poly1(&[0.0, 1.0]);
        let d = poly1(&[1.0]);
        let g = [poly1(&[-0.5, 1.0]), poly1(&[-0.5, -1.0])];
        let relax = Relaxation {
            vars: 1,
            p: &p,
            d: &d,
            constraints: &g,
        };
        assert_eq!(relax.solve(1).status, Status::Infeasible);
    }
}
