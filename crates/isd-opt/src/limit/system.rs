//! Single-input state-space systems built as cascades of low-order sections
//! (each a companion form of degree ≤ 4 in scaled time), and their
//! controllability Gramian by a block-triangular Lyapunov solve: no
//! polynomial of high degree is ever formed, and each small Sylvester
//! equation is solved on its own.

use faer::Mat;
use faer::prelude::Solve;
use isd_tf::Poly;
use std::ops::Range;

/// A SISO transfer function `num/den` of low degree in controllable
/// companion form, in the scaled variable `σ = s/ω_s`.
#[derive(Clone, Debug)]
pub(crate) struct Section {
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

impl Section {
    /// `num(s)/den(s)` with `s = ω_s σ` (`deg num ≤ deg den`; `den` of
    /// degree ≥ 1 or a constant gain).
    pub(crate) fn new(num: &Poly, den: &Poly, scale: f64) -> Section {
        let scaled = |p: &Poly| -> Vec<f64> {
            p.coeffs()
                .iter()
                .enumerate()
                .map(|(i, c)| c * scale.powi(i as i32))
                .collect()
        };
        let (mut n, dn) = (scaled(num), scaled(den));
        let m = dn.len() - 1;
        let lead = dn[m];
        let den: Vec<f64> = dn.iter().map(|c| c / lead).collect();
        n.resize(m + 1, 0.0);
        n.iter_mut().for_each(|c| *c /= lead);
        let d = n[m];
        let c: Vec<f64> = (0..m).map(|i| n[i] - d * den[i]).collect();
        let a = (0..m)
            .map(|i| {
                (0..m)
                    .map(|j| {
                        if i + 1 == m {
                            -den[j]
                        } else if j == i + 1 {
                            1.0
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        let mut b = vec![0.0; m];
        if m > 0 {
            b[m - 1] = 1.0;
        }
        Section { a, b, c, d }
    }
}

/// A linear functional of a [`System`]'s state and input: `c·x + d·w`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tap {
    /// Weights of the states (shorter than the state: the rest are 0).
    pub c: Vec<f64>,
    /// Feedthrough of the input.
    pub d: f64,
}

impl Tap {
    /// The input itself.
    pub(crate) fn input() -> Tap {
        Tap {
            c: Vec::new(),
            d: 1.0,
        }
    }

    /// `self + k·other`.
    pub(crate) fn plus(&self, k: f64, other: &Tap) -> Tap {
        let n = self.c.len().max(other.c.len());
        let at = |t: &Tap, i: usize| t.c.get(i).copied().unwrap_or(0.0);
        Tap {
            c: (0..n).map(|i| at(self, i) + k * at(other, i)).collect(),
            d: self.d + k * other.d,
        }
    }

    /// `k·self`.
    pub(crate) fn times(&self, k: f64) -> Tap {
        Tap {
            c: self.c.iter().map(|c| k * c).collect(),
            d: k * self.d,
        }
    }

    /// The weight of state `i`.
    pub(crate) fn at(&self, i: usize) -> f64 {
        self.c.get(i).copied().unwrap_or(0.0)
    }
}

/// `ẋ = A x + b w`, `A` block lower triangular by construction: every new
/// block is driven by taps of the states before it.
#[derive(Clone, Debug, Default)]
pub(crate) struct System {
    /// Rows of `A` (each as long as the state when it was added).
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    blocks: Vec<Range<usize>>,
}

impl System {
    /// The number of states.
    pub(crate) fn order(&self) -> usize {
        self.b.len()
    }

    /// Appends `section` driven by `input`; returns its output.
    pub(crate) fn push(&mut self, section: &Section, input: &Tap) -> Tap {
        let start = self.order();
        let m = section.b.len();
        for i in 0..m {
            let mut row: Vec<f64> = (0..start).map(|j| section.b[i] * input.at(j)).collect();
            row.extend(section.a[i].iter().copied());
            self.rows.push(row);
            self.b.push(section.b[i] * input.d);
        }
        if m > 0 {
            self.blocks.push(start..start + m);
        }
        let mut out = input.times(section.d);
        out.c.resize(start + m, 0.0);
        for (i, c) in section.c.iter().enumerate() {
            out.c[start + i] += c;
        }
        out
    }

    /// Appends the sections in series, the first driven by `input`.
    pub(crate) fn cascade(&mut self, sections: &[Section], input: &Tap) -> Tap {
        sections
            .iter()
            .fold(input.clone(), |tap, s| self.push(s, &tap))
    }

    /// Appends the first-order state `ẋ = −a x + v` (a block of its own);
    /// returns its index.
    pub(crate) fn push_pole(&mut self, a: f64, v: &Tap) -> usize {
        let start = self.order();
        let mut row: Vec<f64> = (0..start).map(|j| v.at(j)).collect();
        row.push(-a);
        self.rows.push(row);
        self.b.push(v.d);
        self.blocks.push(start..start + 1);
        start
    }

    /// Starts the system with one dense block `ẋ = A x + b w` (not for
    /// [`System::gramian`], whose blocks must be small).
    pub(crate) fn load(&mut self, a: Vec<Vec<f64>>, b: Vec<f64>) {
        let n = b.len();
        self.rows = a;
        self.b = b;
        self.blocks = std::iter::once(0..n).collect();
    }

    /// `A` as a dense matrix.
    pub(crate) fn a(&self) -> Mat<f64> {
        let n = self.order();
        Mat::from_fn(n, n, |i, j| self.rows[i].get(j).copied().unwrap_or(0.0))
    }

    /// The input vector `b`.
    pub(crate) fn b(&self) -> &[f64] {
        &self.b
    }

    /// The controllability Gramian `X`: `A X + X Aᵀ + b bᵀ = 0`, block by
    /// block in the order the blocks were added (each block's Sylvester
    /// equation is at most 16 unknowns); `None` when a block is singular
    /// (a pole pair mirrored across the imaginary axis: not stable).
    pub(crate) fn gramian(&self) -> Option<Mat<f64>> {
        let n = self.order();
        let a = self.a();
        let mut x = Mat::<f64>::zeros(n, n);
        for (bi, ri) in self.blocks.iter().enumerate() {
            for rj in &self.blocks[..=bi] {
                // A_ii X_ij + X_ij A_jjᵀ = −(b_i b_jᵀ + Σ_{k<i} A_ik X_kj + Σ_{k<j} X_ik A_jkᵀ)
                let (ni, nj) = (ri.len(), rj.len());
                let mut rhs = vec![0.0; ni * nj];
                for (p, i) in ri.clone().enumerate() {
                    for (q, j) in rj.clone().enumerate() {
                        let mut s = self.b[i] * self.b[j];
                        for k in 0..ri.start {
                            s += a[(i, k)] * x[(k, j)];
                        }
                        for k in 0..rj.start {
                            s += x[(i, k)] * a[(j, k)];
                        }
                        rhs[p * nj + q] = -s;
                    }
                }
                // Kronecker form, unknown X_ij[p][q] at p·nj + q.
                let m = Mat::<f64>::from_fn(ni * nj, ni * nj, |r, c| {
                    let (p, q) = (r / nj, r % nj);
                    let (p2, q2) = (c / nj, c % nj);
                    let mut v = 0.0;
                    if q == q2 {
                        v += a[(ri.start + p, ri.start + p2)];
                    }
                    if p == p2 {
                        v += a[(rj.start + q, rj.start + q2)];
                    }
                    v
                });
                let rhs = Mat::<f64>::from_fn(ni * nj, 1, |r, _| rhs[r]);
                let sol = m.partial_piv_lu().solve(&rhs);
                if (0..ni * nj).any(|r| !sol[(r, 0)].is_finite()) {
                    return None;
                }
                for p in 0..ni {
                    for q in 0..nj {
                        let v = sol[(p * nj + q, 0)];
                        x[(ri.start + p, rj.start + q)] = v;
                        x[(rj.start + q, ri.start + p)] = v;
                    }
                }
            }
        }
        Some(x)
    }
}

/// `Σ_ij u_i X_ij v_j` for taps of the state (their feedthrough ignored).
pub(crate) fn quadratic(u: &Tap, x: &Mat<f64>, v: &Tap) -> f64 {
    let n = x.nrows();
    let mut s = 0.0;
    for i in 0..u.c.len().min(n) {
        if u.c[i] == 0.0 {
            continue;
        }
        let mut row = 0.0;
        for j in 0..v.c.len().min(n) {
            row += x[(i, j)] * v.c[j];
        }
        s += u.c[i] * row;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ‖1/(s+a)‖₂² = 1/(2a), and a cascade's Gramian against the
    /// closed form of `1/((s+1)(s+2))`: ‖·‖₂² = 1/12.
    #[test]
    fn gramians_of_small_cascades() {
        let mut sys = System::default();
        let first = Section::new(&Poly::new([1.0]), &Poly::new([1.0, 1.0]), 1.0);
        let second = Section::new(&Poly::new([1.0]), &Poly::new([2.0, 1.0]), 1.0);
        let out = sys.cascade(&[first, second], &Tap::input());
        let x = sys.gramian().unwrap();
        assert!((quadratic(&out, &x, &out) - 1.0 / 12.0).abs() < 1e-15);
        // the same in time scaled by 10: ‖H(10σ)‖² = ‖H‖²/10
        let mut sys = System::default();
        let h = Section::new(&Poly::new([1.0]), &Poly::new([2.0, 3.0, 1.0]), 10.0);
        let out = sys.push(&h, &Tap::input());
        let x = sys.gramian().unwrap();
        assert!((quadratic(&out, &x, &out) * 10.0 - 1.0 / 12.0).abs() < 1e-15);
    }
}
