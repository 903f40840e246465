//! The Takenaka–Malmquist basis: functions orthonormal in H2 for any
//! stable poles, so the programme stays well conditioned however many there
//! are. A real pole `−a` gives `√(2a)/(σ + a)`, a pair with denominator
//! `σ² + bσ + c` the two Kautz functions `√(2b)·σ/(σ² + bσ + c)` and
//! `√(2bc)/(σ² + bσ + c)`; each is multiplied by the all-pass factors of the
//! poles before it. Realised as a chain of all-pass sections:
//! `ẋ = −a x + v`, `v ← v − 2a x` (real) and `ẋ₁ = x₂`,
//! `ẋ₂ = −c x₁ − b x₂ + v`, `v ← v − 2b x₂` (pair).

use super::system::{Section, System, Tap};
use isd_tf::Poly;
use num_complex::Complex64;

/// A stable pole of the basis (scaled time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Pole {
    /// `−a`, `a > 0`.
    Real(f64),
    /// The roots of `σ² + bσ + c`, `b, c > 0`, `b² < 4c`.
    Pair(f64, f64),
}

impl Pole {
    /// How many basis functions (states) it gives.
    fn size(self) -> usize {
        match self {
            Pole::Real(_) => 1,
            Pole::Pair(..) => 2,
        }
    }
}

/// A basis's realisation: `A` (rows), `b`, and the state and weight each
/// function reads.
pub(crate) type Chain = (Vec<Vec<f64>>, Vec<f64>, Vec<(usize, f64)>);

/// The poles of the basis, in chain order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Basis {
    /// The poles.
    pub poles: Vec<Pole>,
}

impl Basis {
    /// `n` real poles spaced evenly in logarithm from `lo` to `hi`.
    pub(crate) fn logarithmic(n: usize, lo: f64, hi: f64) -> Basis {
        let poles = (0..n)
            .map(|k| {
                let t = if n == 1 {
                    0.5
                } else {
                    k as f64 / (n - 1) as f64
                };
                Pole::Real(lo * (hi / lo).powf(t))
            })
            .collect();
        Basis { poles }
    }

    /// `n` real poles spaced evenly in logarithm from a tenth of the car's
    /// lower undamped mode `w1` to five times its upper one `w2` (scaled
    /// time), and lightly to well damped pairs at both modes (damping
    /// ratios 0.05, 0.2, 0.5), where the optimum's features are.
    pub(crate) fn for_modes(n: usize, w1: f64, w2: f64) -> Basis {
        let mut basis = Basis::logarithmic(n, 0.1 * w1, 5.0 * w2);
        for zeta in [0.05, 0.2, 0.5] {
            for w in [w1, w2] {
                basis.poles.push(Pole::Pair(2.0 * zeta * w, w * w));
            }
        }
        basis
    }

    /// The number of functions.
    pub(crate) fn len(&self) -> usize {
        self.poles.iter().map(|p| p.size()).sum()
    }

    /// Appends the chain to `sys`, driven by `input`; the taps of the
    /// functions in order.
    pub(crate) fn push(&self, sys: &mut System, input: &Tap) -> Vec<Tap> {
        let mut v = input.clone();
        let mut taps = Vec::with_capacity(self.len());
        let state = |k: usize| {
            let mut t = Tap {
                c: vec![0.0; k + 1],
                d: 0.0,
            };
            t.c[k] = 1.0;
            t
        };
        for &pole in &self.poles {
            match pole {
                Pole::Real(a) => {
                    let x = state(sys.push_pole(a, &v));
                    v = v.plus(-2.0 * a, &x);
                    taps.push(x.times((2.0 * a).sqrt()));
                }
                Pole::Pair(b, c) => {
                    let k = sys.order();
                    sys.push(
                        &Section::new(&Poly::new([1.0]), &Poly::new([c, b, 1.0]), 1.0),
                        &v,
                    );
                    let (x1, x2) = (state(k), state(k + 1));
                    v = v.plus(-2.0 * b, &x2);
                    taps.push(x2.times((2.0 * b).sqrt()));
                    taps.push(x1.times((2.0 * b * c).sqrt()));
                }
            }
        }
        taps
    }

    /// The functions at `jν` (`ν` in scaled units; `ν = ∞` gives zeros).
    pub(crate) fn at(&self, nu: f64) -> Vec<Complex64> {
        if nu.is_infinite() {
            return vec![Complex64::new(0.0, 0.0); self.len()];
        }
        self.at_point(Complex64::new(0.0, nu))
    }

    /// The functions at the point `s` (scaled units) of the closed right
    /// half-plane.
    pub(crate) fn at_point(&self, s: Complex64) -> Vec<Complex64> {
        let mut allpass = Complex64::new(1.0, 0.0);
        let mut out = Vec::with_capacity(self.len());
        for &pole in &self.poles {
            match pole {
                Pole::Real(a) => {
                    out.push(allpass * (2.0 * a).sqrt() / (s + a));
                    allpass *= (s - a) / (s + a);
                }
                Pole::Pair(b, c) => {
                    let den = s * s + s * b + c;
                    out.push(allpass * s * (2.0 * b).sqrt() / den);
                    out.push(allpass * (2.0 * b * c).sqrt() / den);
                    allpass *= (s * s - s * b + c) / den;
                }
            }
        }
        out
    }

    /// The chain as `(A, b, reads)`: `ẋ = A x + b u`, function `k` is
    /// `w·x_i` with `(i, w) = reads[k]`.
    pub(crate) fn realisation(&self) -> Chain {
        let mut sys = System::default();
        let taps = self.push(&mut sys, &Tap::input());
        let n = sys.order();
        let a = sys.a();
        let a = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)]).collect())
            .collect();
        let reads = taps
            .iter()
            .map(|t| {
                let i =
                    t.c.iter()
                        .position(|w| *w != 0.0)
                        .expect("a function reads a state");
                (i, t.c[i])
            })
            .collect();
        (a, sys.b().to_vec(), reads)
    }
}

#[cfg(test)]
mod tests {
    use super::super::system::quadratic;
    use super::*;

    /// Orthonormal: the Gramian of the chain driven by white noise, read
    /// through the taps, is the identity; the realisation gives the
    /// functions' values.
    #[test]
    fn the_basis_is_orthonormal() {
        let mut basis = Basis::logarithmic(8, 0.01, 100.0);
        basis.poles.insert(3, Pole::Pair(0.1, 4.0));
        basis.poles.push(Pole::Pair(1.5, 1.0));
        let mut sys = System::default();
        let taps = basis.push(&mut sys, &Tap::input());
        let x = sys.gramian().unwrap();
        for (i, u) in taps.iter().enumerate() {
            for (j, v) in taps.iter().enumerate() {
                let g = quadratic(u, &x, v);
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-12, "{i} {j}: {g}");
            }
        }
        // c (jν − A)⁻¹ b e_k against `at`
        let (a, b, reads) = basis.realisation();
        let nu = 0.7;
        let n = b.len();
        let m = faer::Mat::<Complex64>::from_fn(n, n, |i, j| {
            Complex64::new(0.0, if i == j { nu } else { 0.0 }) - a[i][j]
        });
        let rhs = faer::Mat::<Complex64>::from_fn(n, 1, |i, _| Complex64::new(b[i], 0.0));
        use faer::prelude::Solve;
        let xs = m.partial_piv_lu().solve(&rhs);
        let values = basis.at(nu);
        assert_eq!(reads.len(), basis.len());
        for (k, (i, w)) in reads.iter().enumerate() {
            let got = xs[(*i, 0)] * w;
            assert!(
                (got - values[k]).norm() < 1e-12,
                "{k}: {got} vs {}",
                values[k]
            );
        }
    }
}
