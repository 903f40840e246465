//! A rational admittance written as poles and residues — the
//! well-conditioned form of a computed admittance (the passive limit's) —
//! its real state-space realisation, and the proof that it is
//! positive-real (what a passive network can realise).

use crate::network::Admittance;
use crate::poly::Poly;
use faer::Mat;
use num_complex::Complex64;

/// `Y(s) = direct + inerter·s + Σ residues[i]/(s − poles[i])`: force per
/// relative velocity. Complex poles come in conjugate pairs, both listed,
/// with conjugate residues.
#[derive(Clone, Debug, PartialEq)]
pub struct PoleResidue {
    /// `Y(∞)` less the inerter (N·s/m).
    pub direct: f64,
    /// The coefficient of `s` (kg).
    pub inerter: f64,
    /// Poles (1/s).
    pub poles: Vec<Complex64>,
    /// Residues (N/m), one per pole.
    pub residues: Vec<Complex64>,
}

/// Why a [`PoleResidue`] is not a passive admittance (or not one at all);
/// the index is into [`PoleResidue::poles`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NotPositiveReal {
    /// A number is NaN or infinite.
    #[error("is not finite")]
    NotFinite,
    /// Different numbers of poles and residues.
    #[error("has {poles} poles and {residues} residues: give one residue per pole")]
    Lengths {
        /// Poles given.
        poles: usize,
        /// Residues given.
        residues: usize,
    },
    /// `direct` or `inerter` below 0.
    #[error("{0} is negative: a passive admittance has none")]
    Negative(&'static str),
    /// A complex pole without its conjugate (with the conjugate residue),
    /// or a real pole with a complex residue.
    #[error(
        "pole {0} has no conjugate pole with the conjugate residue: a real network's admittance has real coefficients"
    )]
    Unpaired(usize),
    /// A pole listed twice (a repeated pole is not of this form).
    #[error("pole {0} is listed twice: a repeated pole cannot be written as one residue")]
    Repeated(usize),
    /// A pole at `s = 0`: a spring, which belongs in the static stiffness.
    #[error("pole {0} is at s = 0: that is a spring; add its residue to `spring`")]
    AtZero(usize),
    /// A pole in the right half-plane.
    #[error("pole {0} has real part {1:e} 1/s > 0: the admittance is unstable")]
    Unstable(usize, f64),
    /// A pole on the imaginary axis whose residue is not real and positive.
    #[error(
        "pole {0} is on the imaginary axis with residue {1}: a lossless pole needs a real, positive residue"
    )]
    AxisResidue(usize, Complex64),
    /// `Re Y(jω) < 0` somewhere.
    #[error(
        "Re Y(jω) = {value:e} N·s/m < 0 at ω = {omega:e} rad/s: the admittance is not positive-real (no passive network realises it)"
    )]
    NegativeRealPart {
        /// The frequency (rad/s).
        omega: f64,
        /// `Re Y(jω)` there (N·s/m).
        value: f64,
    },
    /// The eigenvalue problem of the test did not converge.
    #[error("the positive-real test did not converge")]
    Unconverged,
    /// `num/den` with a zero denominator.
    #[error("has a zero denominator")]
    ZeroDenominator,
    /// `num` of higher degree than `den` plus one: more than an inerter at
    /// high frequency.
    #[error(
        "has a numerator of degree {num} over a denominator of degree {den}: at most one more (an inerter)"
    )]
    Improper {
        /// Degree of the numerator.
        num: usize,
        /// Degree of the denominator.
        den: usize,
    },
    /// The denominator's roots could not be found.
    #[error("the denominator's roots could not be found")]
    Roots,
}

/// A real state-space realisation `D + C (sI − A)⁻¹ B`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// `A`, `n × n`.
    pub a: Mat<f64>,
    /// `B`.
    pub b: Vec<f64>,
    /// `C`.
    pub c: Vec<f64>,
    /// `D`.
    pub d: f64,
}

/// A first-order term or a conjugate pair, as a real section.
enum Term {
    /// `r/(s − p)`, `p` and `r` real.
    Real(f64, f64),
    /// `r/(s − p) + r̄/(s − p̄)`, `Im p > 0`.
    Pair(Complex64, Complex64),
}

impl PoleResidue {
    /// The number of poles, and one more for an inerter: the order of the
    /// admittance.
    pub fn degree(&self) -> usize {
        self.poles.len() + usize::from(self.inerter != 0.0)
    }

    /// `Y(s)`.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(p, r)| r / (s - p))
            .sum::<Complex64>()
            + self.direct
            + s * self.inerter
    }

    /// `num/den` (ascending powers) in pole–residue form: the poles are the
    /// denominator's roots, each residue `num(p)/den′(p)`, `direct` and
    /// `inerter` from the quotient. A pole listed twice when the roots are
    /// repeated (refused by [`PoleResidue::check`]).
    pub fn from_polynomials(num: &Poly, den: &Poly) -> Result<PoleResidue, NotPositiveReal> {
        let dd = den.degree().ok_or(NotPositiveReal::ZeroDenominator)?;
        let dn = num.degree().unwrap_or(0);
        if dn > dd + 1 {
            return Err(NotPositiveReal::Improper { num: dn, den: dd });
        }
        // both divided by den's leading coefficient: coefficients of any
        // magnitude (1e-300, 1e300) give the same function
        let lead = den.coeff(dd);
        let (num, den) = (&num.map(|c| c / lead), &den.map(|c| c / lead));
        // num = (q₀ + q₁ s)·den + rem
        let q1 = if dn == dd + 1 { num.coeff(dn) } else { 0.0 };
        let rest = num - &den.shift(1).scale(&q1);
        let mut q0 = rest.coeff(dd);
        // what the subtraction above cancelled: a direct term within its
        // rounding is 0 (a network with an inerter and no damper at ∞
        // gives −2e-12 N·s/m, which would read as not passive)
        let cancelled = num.coeff(dd).abs() + (q1 * den.coeff(dd.saturating_sub(1))).abs();
        if q0.abs() <= 64.0 * f64::EPSILON * cancelled {
            q0 = 0.0;
        }
        let rem = &rest - &den.scale(&q0);
        // a root within rounding of the imaginary axis is on it (a lossless pole)
        let poles: Vec<Complex64> = den
            .roots()
            .ok_or(NotPositiveReal::Roots)?
            .into_iter()
            .map(|p| {
                if p.re.abs() <= 1e-12 * p.norm() {
                    Complex64::new(0.0, p.im)
                } else {
                    p
                }
            })
            .collect();
        let slope = den.derivative();
        let residues = poles
            .iter()
            .map(|&p| rem.eval_complex(p) / slope.eval_complex(p))
            .collect();
        Ok(PoleResidue {
            direct: q0,
            inerter: q1,
            poles,
            residues,
        }
        .paired(1e-9))
    }

    /// The same with conjugates made exact: a pole within `tol` (relative)
    /// of the real axis made real, with a real residue; each complex pole's
    /// nearest partner within `tol` made its exact conjugate, the residues
    /// too (their means). What floating-point eigenvalues and roots need
    /// before [`PoleResidue::check`] pairs them exactly.
    pub fn paired(mut self, tol: f64) -> PoleResidue {
        let n = self.poles.len().min(self.residues.len());
        let mut done = vec![false; n];
        for i in 0..n {
            let (p, r) = (self.poles[i], self.residues[i]);
            if done[i] || p.im == 0.0 && r.im == 0.0 {
                continue;
            }
            if p.im.abs() <= tol * p.norm() && r.im.abs() <= tol * r.norm() {
                self.poles[i].im = 0.0;
                self.residues[i].im = 0.0;
                continue;
            }
            let near = |j: &usize| (self.poles[*j] - p.conj()).norm();
            let partner = (i + 1..n)
                .filter(|j| !done[*j] && near(j) <= tol * p.norm())
                .min_by(|a, b| near(a).total_cmp(&near(b)));
            if let Some(j) = partner {
                let rj = self.residues[j];
                if (rj - r.conj()).norm() <= tol * r.norm().max(rj.norm()) {
                    let pm = (p + self.poles[j].conj()) * 0.5;
                    let mut rm = (r + rj.conj()) * 0.5;
                    // a lossless pole's residue is real but for rounding
                    if pm.re == 0.0 && rm.im.abs() <= tol * rm.norm() {
                        rm.im = 0.0;
                    }
                    (self.poles[i], self.poles[j]) = (pm, pm.conj());
                    (self.residues[i], self.residues[j]) = (rm, rm.conj());
                    done[j] = true;
                }
            }
        }
        self
    }

    /// The poles as real terms: each real pole, and each conjugate pair once.
    fn terms(&self) -> Result<Vec<Term>, NotPositiveReal> {
        if self.poles.len() != self.residues.len() {
            return Err(NotPositiveReal::Lengths {
                poles: self.poles.len(),
                residues: self.residues.len(),
            });
        }
        let finite = |z: &Complex64| z.re.is_finite() && z.im.is_finite();
        if !(self.direct.is_finite()
            && self.inerter.is_finite()
            && self.poles.iter().chain(&self.residues).all(finite))
        {
            return Err(NotPositiveReal::NotFinite);
        }
        let mut used = vec![false; self.poles.len()];
        let mut terms = Vec::new();
        for (i, (&p, &r)) in self.poles.iter().zip(&self.residues).enumerate() {
            if self.poles[..i].contains(&p) {
                return Err(NotPositiveReal::Repeated(i));
            }
            if p == Complex64::new(0.0, 0.0) {
                return Err(NotPositiveReal::AtZero(i));
            }
            if used[i] {
                continue;
            }
            if p.im == 0.0 {
                if r.im != 0.0 {
                    return Err(NotPositiveReal::Unpaired(i));
                }
                terms.push(Term::Real(p.re, r.re));
                continue;
            }
            let partner = (i + 1..self.poles.len())
                .find(|&j| !used[j] && self.poles[j] == p.conj() && self.residues[j] == r.conj())
                .ok_or(NotPositiveReal::Unpaired(i))?;
            used[partner] = true;
            terms.push(if p.im > 0.0 {
                Term::Pair(p, r)
            } else {
                Term::Pair(p.conj(), r.conj())
            });
        }
        Ok(terms)
    }

    /// `num/den` as polynomials (ascending powers): exact for low degrees,
    /// and what isd's polynomial routes take; a high degree loses the
    /// digits of its roots (the caller bounds the degree).
    pub fn admittance(&self) -> Result<Admittance, NotPositiveReal> {
        let terms = self.terms()?;
        let factor = |t: &Term| match *t {
            Term::Real(p, _) => Poly::new([-p, 1.0]),
            Term::Pair(p, _) => Poly::new([p.norm_sqr(), -2.0 * p.re, 1.0]),
        };
        let partial = |t: &Term| match *t {
            Term::Real(_, r) => Poly::new([r]),
            // r(s − p̄) + r̄(s − p)
            Term::Pair(p, r) => Poly::new([-2.0 * (r * p.conj()).re, 2.0 * r.re]),
        };
        let den = terms
            .iter()
            .fold(Poly::constant(1.0), |d, t| &d * &factor(t));
        let mut num = &den * &Poly::new([self.direct, self.inerter]);
        for (i, t) in terms.iter().enumerate() {
            let others = terms
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .fold(partial(t), |n, (_, u)| &n * &factor(u));
            num = &num + &others;
        }
        Ok(Admittance { num, den })
    }

    /// `spring/s + Y(s)` as polynomials: the admittance beside a static
    /// spring (N/m).
    pub fn beside_spring(&self, spring: f64) -> Result<Admittance, NotPositiveReal> {
        let Admittance { num, den } = self.admittance()?;
        // k/s + num/den = (k·den + s·num)/(s·den)
        Ok(Admittance {
            num: &den.scale(&spring) + &num.shift(1),
            den: den.shift(1),
        })
    }

    /// The admittance less its inerter as a real state space, one block per
    /// term, each balanced (`|B| = |C|`); poles on the imaginary axis are
    /// left out when `lossless` is false.
    fn state_space(terms: &[Term], direct: f64, lossless: bool) -> StateSpace {
        let kept: Vec<&Term> = terms
            .iter()
            .filter(|t| {
                lossless
                    || match t {
                        Term::Real(p, _) => *p != 0.0,
                        Term::Pair(p, _) => p.re != 0.0,
                    }
            })
            .collect();
        let n: usize = kept
            .iter()
            .map(|t| match t {
                Term::Real(..) => 1,
                Term::Pair(..) => 2,
            })
            .sum();
        let mut a = Mat::<f64>::zeros(n, n);
        let (mut b, mut c) = (vec![0.0; n], vec![0.0; n]);
        let mut k = 0;
        for t in kept {
            match *t {
                Term::Real(p, r) => {
                    let g = r.abs().sqrt().max(f64::MIN_POSITIVE);
                    a[(k, k)] = p;
                    (b[k], c[k]) = (g, r / g);
                    k += 1;
                }
                Term::Pair(p, r) => {
                    // z = x₁ + j x₂, ż = p z + g u, y = 2 Re(r z)/g
                    let g = (2.0 * r.norm()).sqrt().max(f64::MIN_POSITIVE);
                    a[(k, k)] = p.re;
                    a[(k, k + 1)] = -p.im;
                    a[(k + 1, k)] = p.im;
                    a[(k + 1, k + 1)] = p.re;
                    b[k] = g;
                    c[k] = 2.0 * r.re / g;
                    c[k + 1] = -2.0 * r.im / g;
                    k += 2;
                }
            }
        }
        StateSpace { a, b, c, d: direct }
    }

    /// The admittance less its inerter (`Y(s) − inerter·s`) as a real,
    /// block-diagonal state space.
    pub fn realisation(&self) -> Result<StateSpace, NotPositiveReal> {
        Ok(Self::state_space(&self.terms()?, self.direct, true))
    }

    /// Proves the admittance positive-real: `direct`, `inerter` ≥ 0, poles
    /// in the open left half-plane or simple on the imaginary axis with real
    /// positive residues, and `Re Y(jω) ≥ 0` at every frequency — by the
    /// Hamiltonian test on `Y + δ`, `δ = 10⁻¹⁰` of `|Y|`'s largest value
    /// on a grid over every pole's frequency: no crossing of
    /// `Re Y = −δ` means `Re Y > −δ` everywhere, positive-real to
    /// rounding.
    pub fn check(&self) -> Result<(), NotPositiveReal> {
        let terms = self.terms()?;
        for (name, v) in [("direct", self.direct), ("inerter", self.inerter)] {
            if v < 0.0 {
                return Err(NotPositiveReal::Negative(name));
            }
        }
        for (i, (p, r)) in self.poles.iter().zip(&self.residues).enumerate() {
            if p.re > 0.0 {
                return Err(NotPositiveReal::Unstable(i, p.re));
            }
            if p.re == 0.0 && !(r.im == 0.0 && r.re > 0.0) {
                return Err(NotPositiveReal::AxisResidue(i, *r));
            }
        }
        let lossy = Self::state_space(&terms, self.direct, false);
        let n = lossy.b.len();
        if n == 0 {
            return Ok(());
        }
        let (lo, hi) = self
            .poles
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
                (lo.min(p.norm()), hi.max(p.norm()))
            });
        let real_at = |w: f64| {
            let s = Complex64::new(0.0, w);
            self.eval(s).re
        };
        let grid: Vec<f64> = (0..=400)
            .map(|k| lo * 1e-2 * (hi / lo * 1e4).powf(k as f64 / 400.0))
            .chain(self.poles.iter().map(|p| p.im.abs()))
            .filter(|w| *w > 0.0 && w.is_finite())
            .collect();
        let size = grid
            .iter()
            .map(|&w| {
                (self.eval(Complex64::new(0.0, w)) - Complex64::new(0.0, w * self.inerter)).norm()
            })
            .fold(self.direct, f64::max);
        if let Some((w, v)) = grid
            .iter()
            .map(|&w| (w, real_at(w)))
            .find(|&(_, v)| v < -1e-10 * size)
        {
            return Err(NotPositiveReal::NegativeRealPart { omega: w, value: v });
        }
        if size == 0.0 {
            // Y = 0: no force at all, passive
            return Ok(());
        }
        let delta = 1e-10 * size;
        // Re Y ≥ 0 is the same for Y/size: the test on numbers of order 1
        // whatever the admittance's magnitude
        let root = size.sqrt();
        let crossings = hamiltonian_crossings(
            &StateSpace {
                b: lossy.b.iter().map(|b| b / root).collect(),
                c: lossy.c.iter().map(|c| c / root).collect(),
                d: lossy.d / size + 1e-10,
                a: lossy.a,
            },
            1e-8,
        )
        .ok_or(NotPositiveReal::Unconverged)?;
        // A crossing is an eigenvalue within rounding of the axis: near a
        // tangency of Re Y to −δ it may be none. Each is confirmed by the
        // least Re Y about it (golden section in log ω); none below −δ
        // means positive-real to δ.
        for &w in &crossings {
            let (lo, hi) = ((w * 0.9).max(f64::MIN_POSITIVE).ln(), (w * 1.1).ln());
            let (t, v) = crate::golden_section(lo, hi, &|t: f64| real_at(t.exp()));
            let (omega, value) = if real_at(w) < v {
                (w, real_at(w))
            } else {
                (t.exp(), v)
            };
            if value < -delta {
                return Err(NotPositiveReal::NegativeRealPart { omega, value });
            }
        }
        Ok(())
    }
}

/// The frequencies (rad/s, ≥ 0, ascending) where `Re G(jω) = 0` for
/// `G = D + C (sI − A)⁻¹ B`, `D > 0`: the imaginary eigenvalues of the
/// Hamiltonian `[[A − BR⁻¹C, −BR⁻¹Bᵀ], [CᵀR⁻¹C, −Aᵀ + CᵀR⁻¹Bᵀ]]`,
/// `R = 2D` — the zeros of `G(s) + G(−s)`. An eigenvalue within `tol·|λ|`
/// of the axis (`|λ|` at least 10⁻⁶ of the largest) counts as on it.
/// `None` when `D ≤ 0` (the test needs `R > 0`) or the eigenvalues do not
/// converge.
pub fn hamiltonian_crossings(g: &StateSpace, tol: f64) -> Option<Vec<f64>> {
    if g.d <= 0.0 || g.d.is_nan() {
        return None;
    }
    let n = g.b.len();
    let r = 1.0 / (2.0 * g.d);
    let (a, b, c) = (&g.a, &g.b, &g.c);
    let h = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)] - b[i] * r * c[j],
        (true, false) => -b[i] * r * b[j - n],
        (false, true) => c[i - n] * r * c[j],
        (false, false) => -a[(j - n, i - n)] + c[i - n] * r * b[j - n],
    });
    let eig = h.eigenvalues().ok()?;
    // the rounding of a small eigenvalue scales with the largest
    let top = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut w: Vec<f64> = eig
        .iter()
        .filter(|z| z.re.abs() <= tol * z.norm().max(1e-6 * top).max(1e-300) && z.im >= 0.0)
        .map(|z| z.im)
        .collect();
    w.sort_by(f64::total_cmp);
    Some(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// A real pole, a complex pair, a damper and an inerter.
    fn example() -> PoleResidue {
        PoleResidue {
            direct: 1.0,
            inerter: 2.0,
            poles: vec![c(-3.0, 0.0), c(-1.0, 4.0), c(-1.0, -4.0)],
            residues: vec![c(5.0, 0.0), c(0.5, 0.25), c(0.5, -0.25)],
        }
    }

    /// A damper in series with a spring, beside a damper and an inerter:
    /// `Y = 1 + 2s + (k c/(c s + k))`, as poles and residues and as
    /// polynomials, agrees with the network's admittance.
    #[test]
    fn the_polynomials_are_the_sum() {
        let y = example();
        let a = y.admittance().unwrap();
        for w in [0.1, 1.0, 3.0, 40.0] {
            let s = c(0.0, w);
            let poly = a.num.eval_complex(s) / a.den.eval_complex(s);
            assert!((poly - y.eval(s)).norm() < 1e-12 * y.eval(s).norm(), "{w}");
            let ss = y.realisation().unwrap();
            let n = ss.b.len();
            let m = Mat::<Complex64>::from_fn(n, n, |i, j| {
                (if i == j { s } else { c(0.0, 0.0) }) - ss.a[(i, j)]
            });
            let rhs = Mat::<Complex64>::from_fn(n, 1, |i, _| c(ss.b[i], 0.0));
            let x = faer::prelude::Solve::solve(&m.partial_piv_lu(), &rhs);
            let v: Complex64 =
                (0..n).map(|i| x[(i, 0)] * ss.c[i]).sum::<Complex64>() + ss.d + s * 2.0;
            assert!(
                (v - y.eval(s)).norm() < 1e-12 * v.norm(),
                "{w}: {v} vs {}",
                y.eval(s)
            );
        }
        assert_eq!(y.degree(), 4);
    }

    /// Polynomials to poles and residues and back: the same function.
    #[test]
    fn polynomials_round_trip() {
        let y = example();
        let a = y.admittance().unwrap();
        let back = PoleResidue::from_polynomials(&a.num, &a.den).unwrap();
        assert!((back.direct - 1.0).abs() < 1e-12 && (back.inerter - 2.0).abs() < 1e-12);
        for w in [0.1, 2.0, 50.0] {
            let s = c(0.0, w);
            assert!((back.eval(s) - y.eval(s)).norm() < 1e-11 * y.eval(s).norm());
        }
        assert_eq!(back.check(), Ok(()));
        assert!(back.terms().is_ok(), "conjugates paired exactly");
        // a proper function: no inerter
        let p =
            PoleResidue::from_polynomials(&Poly::new([2.0, 1.0]), &Poly::new([1.0, 1.0])).unwrap();
        assert_eq!((p.inerter, p.poles.len()), (0.0, 1));
        assert!((p.direct - 1.0).abs() < 1e-15 && (p.residues[0].re - 1.0).abs() < 1e-15);
        assert!(matches!(
            PoleResidue::from_polynomials(&Poly::new([0.0, 0.0, 0.0, 1.0]), &Poly::new([1.0, 1.0])),
            Err(NotPositiveReal::Improper { num: 3, den: 1 })
        ));
    }

    /// Positive-real: a damper–spring branch, a lossless pair; not: a
    /// negative residue, an unpaired pole, an all-pass-like dip.
    #[test]
    fn the_check_tells_passive_from_not() {
        let maxwell = PoleResidue {
            direct: 0.0,
            inerter: 0.0,
            poles: vec![c(-10.0, 0.0)],
            residues: vec![c(1e4, 0.0)],
        };
        assert_eq!(maxwell.check(), Ok(()));
        let lossless = PoleResidue {
            poles: vec![c(0.0, 3.0), c(0.0, -3.0)],
            residues: vec![c(2.0, 0.0), c(2.0, 0.0)],
            ..maxwell.clone()
        };
        assert_eq!(lossless.check(), Ok(()));
        let negative = PoleResidue {
            direct: 1.0,
            residues: vec![c(-20.0, 0.0)],
            ..maxwell.clone()
        };
        assert!(matches!(
            negative.check(),
            Err(NotPositiveReal::NegativeRealPart { .. })
        ));
        let unpaired = PoleResidue {
            poles: vec![c(-1.0, 2.0)],
            residues: vec![c(1.0, 0.0)],
            ..maxwell.clone()
        };
        assert_eq!(unpaired.check(), Err(NotPositiveReal::Unpaired(0)));
        // (s − 1)/(s + 1) = 1 − 2/(s + 1): Re < 0 below ω = 1, found
        // between grid points by the Hamiltonian
        let all_pass = PoleResidue {
            direct: 1.0,
            inerter: 0.0,
            poles: vec![c(-1.0, 0.0)],
            residues: vec![c(-2.0, 0.0)],
        };
        assert!(matches!(
            all_pass.check(),
            Err(NotPositiveReal::NegativeRealPart { .. })
        ));
        // a pair whose real part dips to −1e-3 of its size in a narrow band
        // far from every grid point: Re(r/(jω − p) + c.c.) for r = 1 + 30j
        let dip = PoleResidue {
            direct: 0.0,
            inerter: 0.0,
            poles: vec![c(-0.01, 1.0), c(-0.01, -1.0)],
            residues: vec![c(1.0, 30.0), c(1.0, -30.0)],
        };
        assert!(dip.check().is_err());
        // a pair whose real part comes down to −(50 + 1/600) N·s/m: a
        // direct just above it touches 0 (positive-real, a tangency the
        // Hamiltonian's rounding may call a crossing), just below it does not
        let touching = |direct: f64| PoleResidue {
            direct,
            inerter: 0.0,
            poles: vec![c(-0.001, 30.0), c(-0.001, -30.0)],
            residues: vec![c(0.0, 0.1), c(0.0, -0.1)],
        };
        for d in [50.001667, 50.00167, 50.01] {
            assert_eq!(touching(d).check(), Ok(()), "{d}");
        }
        // the test is on Y/|Y|: any magnitude, and Y = 0
        for r in [1e-300, 5e-324, 1e300] {
            let y = PoleResidue {
                residues: vec![c(r, 0.0)],
                ..maxwell.clone()
            };
            assert_eq!(y.check(), Ok(()), "{r}");
        }
        let zero = PoleResidue {
            residues: vec![c(0.0, 0.0)],
            ..maxwell.clone()
        };
        assert_eq!(zero.check(), Ok(()));
        // k/(s + 10) written with coefficients of any size
        for scale in [1e-300, 1.0, 1e300] {
            let y = PoleResidue::from_polynomials(
                &Poly::new([3e4 * scale]),
                &Poly::new([10.0 * scale, scale]),
            )
            .unwrap();
            assert!(
                (y.residues[0].re / 3e4 - 1.0).abs() < 1e-15 && y.poles[0].re == -10.0,
                "{y:?}"
            );
        }
        match touching(50.0016).check() {
            Err(NotPositiveReal::NegativeRealPart { value, .. }) => assert!(value < 0.0, "{value}"),
            other => panic!("{other:?}"),
        }
    }
}
