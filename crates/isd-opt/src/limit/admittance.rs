//! The admittance `Y₂ = (c₀ + K₁R)/(1 − K₂R)` of a solution as a real
//! state-space realisation (never a polynomial of high degree), its poles
//! and residues, the proof that it is positive-real, and the measures of
//! the car that carries it, computed afresh from the closed loop.

use super::basis::Basis;
use super::plant::Plant;
use super::system::{Section, System, Tap};
use faer::Mat;
use faer::prelude::Solve;
use isd_tf::{Measure, Road, Vehicle, wk_sections};
use num_complex::Complex64;

/// `Y₂(s) = D + C (sI − A)⁻¹ B` in physical time (s).
#[derive(Clone, Debug, PartialEq)]
pub struct Realisation {
    /// `A` (row-major, `n × n`).
    pub a: Vec<Vec<f64>>,
    /// `B`.
    pub b: Vec<f64>,
    /// `C`.
    pub c: Vec<f64>,
    /// `D` (N·s/m).
    pub d: f64,
}

impl Realisation {
    /// The admittance of the solution `x = (d, c)` of the programme.
    pub(crate) fn of_solution(plant: &Plant, basis: &Basis, x: &[f64]) -> Realisation {
        let c0 = plant.damper;
        let (dhat, chat) = (x[0], &x[1..]);
        let n = basis.len();
        // K₁ and K₂ driven by r (the output of R).
        let (first, one, mobility) = plant.admittance_sections();
        let mut k = System::default();
        let f = k.push(&first, &Tap::input());
        let k1 = match &one {
            Some(s) => k.push(s, &f),
            None => f.clone(),
        };
        let k2 = k.push(&mobility, &f);
        let nk = k.order();
        let (ak, bk) = (k.a(), k.b().to_vec());
        let (aq, bq, reads) = basis.realisation();
        let mut cphi = vec![0.0; n];
        for ((i, w), c) in reads.iter().zip(chat) {
            cphi[*i] += w * c;
        }
        let at = |t: &Tap, i: usize| t.at(i);
        let dim = n + nk;
        let mut a = vec![vec![0.0; dim]; dim];
        // e = u + k2·x_K;  r = c₀(cφ·x_r + d̂ e);  ẋ_r = A_q x_r + b_q e;  ẋ_K = A_K x_K + B_K r
        for i in 0..n {
            a[i][..n].copy_from_slice(&aq[i]);
            for j in 0..nk {
                a[i][n + j] = bq[i] * at(&k2, j);
            }
        }
        for i in 0..nk {
            for j in 0..n {
                a[n + i][j] = bk[i] * c0 * cphi[j];
            }
            for j in 0..nk {
                a[n + i][n + j] = ak[(i, j)] + bk[i] * c0 * dhat * at(&k2, j);
            }
        }
        let mut b = bq;
        b.extend(bk.iter().map(|v| v * c0 * dhat));
        // y = c₀ e + k1·x_K + D₁ r
        let d1 = k1.d;
        let mut c: Vec<f64> = cphi.iter().map(|v| d1 * c0 * v).collect();
        c.extend((0..nk).map(|j| c0 * at(&k2, j) + at(&k1, j) + d1 * c0 * dhat * at(&k2, j)));
        let d = c0 + d1 * c0 * dhat;
        // scaled σ = s/ω_s to physical time: A, B times ω_s
        let w = plant.scale;
        for row in &mut a {
            row.iter_mut().for_each(|v| *v *= w);
        }
        b.iter_mut().for_each(|v| *v *= w);
        Realisation { a, b, c, d }
    }

    /// The order of the realisation.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// `Y₂(jω)`.
    pub fn at(&self, omega: f64) -> Complex64 {
        let n = self.order();
        let m = Mat::<Complex64>::from_fn(n, n, |i, j| {
            let diag = if i == j {
                Complex64::new(0.0, omega)
            } else {
                Complex64::new(0.0, 0.0)
            };
            diag - self.a[i][j]
        });
        let rhs = Mat::<Complex64>::from_fn(n, 1, |i, _| Complex64::new(self.b[i], 0.0));
        let x = m.partial_piv_lu().solve(&rhs);
        (0..n).map(|i| x[(i, 0)] * self.c[i]).sum::<Complex64>() + self.d
    }

    /// Poles and residues: `Y₂(s) = D + Σ r_i/(s − p_i)` (simple poles).
    pub fn poles_residues(&self) -> Option<(Vec<Complex64>, Vec<Complex64>)> {
        let n = self.order();
        let a = Mat::<f64>::from_fn(n, n, |i, j| self.a[i][j]);
        let eig = a.eigen().ok()?;
        let (u, s) = (eig.U(), eig.S().column_vector());
        let b = Mat::<Complex64>::from_fn(n, 1, |i, _| Complex64::new(self.b[i], 0.0));
        let ub = u.partial_piv_lu().solve(&b);
        let poles: Vec<Complex64> = (0..n).map(|i| s[i]).collect();
        let residues = (0..n)
            .map(|i| {
                let cu: Complex64 = (0..n).map(|j| u[(j, i)] * self.c[j]).sum();
                cu * ub[(i, 0)]
            })
            .collect::<Vec<_>>();
        (poles.iter().chain(&residues).all(|z| z.is_finite())).then_some((poles, residues))
    }

    /// The frequencies (rad/s) where `Re Y₂(jω) = 0`
    /// ([`isd_tf::hamiltonian_crossings`]). `None` when `D ≤ 0`.
    pub fn crossings(&self, tol: f64) -> Option<Vec<f64>> {
        let n = self.order();
        isd_tf::hamiltonian_crossings(
            &isd_tf::StateSpace {
                a: Mat::<f64>::from_fn(n, n, |i, j| self.a[i][j]),
                b: self.b.clone(),
                c: self.c.clone(),
                d: self.d,
            },
            tol,
        )
    }

    /// `Y₂ + δ`: a damper `δ` in parallel.
    pub fn with_damper(&self, delta: f64) -> Realisation {
        Realisation {
            d: self.d + delta,
            ..self.clone()
        }
    }
}

/// r.m.s. of `measure` on `road` for the car with `k_s` and `Y₂` in
/// parallel: the closed loop's Gramian by the squared Smith iteration
/// (shift `scale`, rad/s). `None` when the closed loop is not
/// asymptotically stable.
pub(crate) fn closed_loop_rms(
    vehicle: &Vehicle,
    static_stiffness: f64,
    y: &Realisation,
    measure: Measure,
    road: &Road,
    scale: f64,
) -> Option<f64> {
    let Vehicle {
        sprung_mass: ms,
        unsprung_mass: mu,
        tyre_stiffness: kt,
        tyre_damping: ct,
    } = *vehicle;
    let ks = static_stiffness;
    let ny = y.order();
    // states: q1 = z_s − z_r, q2 = z_u − z_r, v_s, v_u, x_Y
    let mut sys = System::default();
    let dim = 4 + ny;
    let mut a = vec![vec![0.0; dim]; dim];
    let mut b = vec![0.0; dim];
    a[0][2] = 1.0;
    b[0] = -1.0;
    a[1][3] = 1.0;
    b[1] = -1.0;
    // F₂ = C x_Y + D (v_u − v_s)
    let force = |row: &mut Vec<f64>, k: f64| {
        row[2] -= k * y.d;
        row[3] += k * y.d;
        for j in 0..ny {
            row[4 + j] += k * y.c[j];
        }
    };
    // m_s v̇_s = k_s(q2 − q1) + F₂
    a[2][0] = -ks / ms;
    a[2][1] = ks / ms;
    force(&mut a[2], 1.0 / ms);
    // m_u v̇_u = −k_s(q2 − q1) − F₂ − k_t q2 − c_t(v_u − w)
    a[3][0] = ks / mu;
    a[3][1] = -(ks + kt) / mu;
    a[3][3] -= ct / mu;
    force(&mut a[3], -1.0 / mu);
    b[3] = ct / mu;
    for i in 0..ny {
        a[4 + i][2] = -y.b[i];
        a[4 + i][3] = y.b[i];
        for j in 0..ny {
            a[4 + i][4 + j] = y.a[i][j];
        }
    }
    let output = match measure {
        Measure::Comfort | Measure::ComfortIso2631 => a[2].clone(),
        Measure::TyreLoad => {
            let mut r = vec![0.0; dim];
            r[1] = kt;
            r
        }
        Measure::Travel => {
            let mut r = vec![0.0; dim];
            r[0] = 1.0;
            r[1] = -1.0;
            r
        }
    };
    sys.load(a, b);
    let mut out = Tap { c: output, d: 0.0 };
    if measure == Measure::ComfortIso2631 {
        for t in wk_sections() {
            out = sys.push(&Section::new(&t.num, &t.den, 1.0), &out);
        }
    }
    if out.d != 0.0 {
        return None;
    }
    smith_h2_squared(&sys.a(), sys.b(), &out.c, scale).map(|h2| road.rms_factor() * h2.sqrt())
}

/// `‖c (sI − A)⁻¹ b‖₂²` from the controllability Gramian ([`gramian`]).
fn smith_h2_squared(a: &Mat<f64>, b: &[f64], c: &[f64], mu: f64) -> Option<f64> {
    let n = a.nrows();
    let x = gramian(a, b, mu)?;
    let cm = Mat::<f64>::from_fn(n, 1, |i, _| c.get(i).copied().unwrap_or(0.0));
    let h2 = (cm.transpose() * &x * &cm)[(0, 0)];
    (h2.is_finite() && h2 >= 0.0).then_some(h2)
}

/// The controllability Gramian `X`, `A X + X Aᵀ + b bᵀ = 0`, by the
/// squared Smith iteration: the Cayley transform `A_d = (A − μI)⁻¹(A + μI)`
/// turns it into `X = A_d X A_dᵀ + b_d b_dᵀ`, whose solution
/// `Σ A_dᵏ b_d b_dᵀ A_dᵀᵏ` is summed two powers at a time — a sum of positive
/// semidefinite terms, so no digits cancel however non-normal `A` is.
/// `None` when it does not converge (`A` not asymptotically stable).
fn gramian(a: &Mat<f64>, b: &[f64], mu: f64) -> Option<Mat<f64>> {
    let n = a.nrows();
    let shifted = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)] - if i == j { mu } else { 0.0 });
    let lu = shifted.partial_piv_lu();
    let plus = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)] + if i == j { mu } else { 0.0 });
    let mut m = lu.solve(&plus);
    let bm = Mat::<f64>::from_fn(n, 1, |i, _| b[i] * (2.0 * mu).sqrt());
    let bd = lu.solve(&bm);
    let mut x = &bd * bd.transpose();
    for _ in 0..64 {
        let step = &m * &x * m.transpose();
        x = &x + &step;
        m = &m * &m;
        let size = m.norm_l2();
        if !size.is_finite() || size > 1e150 {
            return None;
        }
        if size < 1e-17 {
            return Some(x);
        }
    }
    None
}

/// A symmetric positive semidefinite `X` as `L Lᵀ` (eigenvalues below 0
/// taken as 0).
fn square_root(x: &Mat<f64>) -> Option<Mat<f64>> {
    let n = x.nrows();
    let eig = x.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let (u, s) = (eig.U(), eig.S().column_vector());
    Some(Mat::<f64>::from_fn(n, n, |i, j| {
        u[(i, j)] * s[j].max(0.0).sqrt()
    }))
}

impl Realisation {
    /// Balanced truncation to `order` states (square-root method, both
    /// Gramians by the Smith iteration with shift `mu`): the states that
    /// are hardest to reach and to see are dropped. Not positive-real by
    /// construction: the caller proves it. Also the Hankel singular values.
    pub fn truncated(&self, order: usize, mu: f64) -> Option<(Realisation, Vec<f64>)> {
        let n = self.order();
        let a = Mat::<f64>::from_fn(n, n, |i, j| self.a[i][j]);
        let at = a.transpose().to_owned();
        let lp = square_root(&gramian(&a, &self.b, mu)?)?;
        let lq = square_root(&gramian(&at, &self.c, mu)?)?;
        let svd = (lq.transpose() * &lp).svd().ok()?;
        let (u, sigma, v) = (svd.U(), svd.S().column_vector(), svd.V());
        let hankel: Vec<f64> = (0..n).map(|i| sigma[i]).collect();
        let r = order.min(hankel.iter().filter(|&&h| h > 1e-14 * hankel[0]).count());
        if r == 0 {
            return None;
        }
        let tr = Mat::<f64>::from_fn(n, r, |i, j| {
            (0..n).map(|k| lp[(i, k)] * v[(k, j)]).sum::<f64>() / sigma[j].sqrt()
        });
        let tl = Mat::<f64>::from_fn(r, n, |i, j| {
            (0..n).map(|k| u[(k, i)] * lq[(j, k)]).sum::<f64>() / sigma[i].sqrt()
        });
        let ar = &tl * &a * &tr;
        let b = Mat::<f64>::from_fn(n, 1, |i, _| self.b[i]);
        let br = &tl * &b;
        let c = Mat::<f64>::from_fn(1, n, |_, j| self.c[j]);
        let cr = &c * &tr;
        Some((
            Realisation {
                a: (0..r)
                    .map(|i| (0..r).map(|j| ar[(i, j)]).collect())
                    .collect(),
                b: (0..r).map(|i| br[(i, 0)]).collect(),
                c: (0..r).map(|j| cr[(0, j)]).collect(),
                d: self.d,
            },
            hankel,
        ))
    }
}
