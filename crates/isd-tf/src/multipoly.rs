//! Exact polynomials in the design parameters, so that transfer-function
//! coefficients and squared H2 measures are available as explicit rational
//! functions for the optimiser.

use crate::ring::Ring;
use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// Exponents of one monomial, variable `i` at position `i`, trailing zeros removed.
pub type Monomial = Vec<u8>;

/// A sparse polynomial `Σ c·x₀^e₀·x₁^e₁…` in design parameters with real coefficients.
///
/// Variables are numbered; which number means which parameter is decided by
/// the caller (see [`crate::Network::symbolic_admittance`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MultiPoly {
    terms: BTreeMap<Monomial, f64>,
}

fn trim(mut m: Monomial) -> Monomial {
    while m.last() == Some(&0) {
        m.pop();
    }
    m
}

impl MultiPoly {
    /// The variable `x_index`.
    pub fn var(index: usize) -> Self {
        let mut m = vec![0u8; index + 1];
        m[index] = 1;
        Self::from_terms([(m, 1.0)])
    }

    /// From `(exponents, coefficient)` pairs; like terms are added.
    pub fn from_terms(terms: impl IntoIterator<Item = (Monomial, f64)>) -> Self {
        let mut p = Self::default();
        for (m, c) in terms {
            p.add_term(trim(m), c);
        }
        p
    }

    fn add_term(&mut self, m: Monomial, c: f64) {
        use std::collections::btree_map::Entry;
        match self.terms.entry(m) {
            Entry::Occupied(mut e) => {
                *e.get_mut() += c;
                if *e.get() == 0.0 {
                    e.remove();
                }
            }
            Entry::Vacant(e) => {
                if c != 0.0 {
                    e.insert(c);
                }
            }
        }
    }

    /// The terms, in a fixed (lexicographic) order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, f64)> {
        self.terms.iter().map(|(m, &c)| (m, c))
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// `true` for the zero polynomial.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Highest power of variable `index`.
    pub fn degree_in(&self, index: usize) -> u32 {
        self.terms
            .keys()
            .map(|m| m.get(index).copied().unwrap_or(0) as u32)
            .max()
            .unwrap_or(0)
    }

    /// The polynomial in variable `index` alone, every other variable set
    /// to one (`None` when another variable occurs with a coefficient that
    /// would then be summed in: the caller asked about a different polynomial).
    pub fn univariate(&self, index: usize) -> Option<crate::Poly> {
        let mut c = vec![0.0; self.degree_in(index) as usize + 1];
        for (m, &v) in &self.terms {
            if m.iter().enumerate().any(|(i, &e)| i != index && e != 0) {
                return None;
            }
            c[m.get(index).copied().unwrap_or(0) as usize] += v;
        }
        Some(crate::Poly::new(c))
    }

    /// Partial derivative in variable `index`.
    pub fn partial(&self, index: usize) -> Self {
        Self::from_terms(self.terms.iter().filter_map(|(m, &c)| {
            let e = *m.get(index)?;
            (e > 0).then(|| {
                let mut d = m.clone();
                d[index] = e - 1;
                (d, c * e as f64)
            })
        }))
    }

    /// The constant term: the value where every variable is zero.
    pub fn constant_term(&self) -> f64 {
        self.terms.get(&Vec::new()).copied().unwrap_or(0.0)
    }

    /// Largest coefficient magnitude (`0` for the zero polynomial).
    pub fn max_abs_coeff(&self) -> f64 {
        self.terms.values().fold(0.0, |m, c| m.max(c.abs()))
    }

    /// The largest monomial dividing every term of `self` and of `other`
    /// (per variable, the least exponent): the common factor of a ratio
    /// that [`MultiPoly::div_monomial`] cancels exactly.
    pub fn monomial_gcd(&self, other: &MultiPoly) -> Monomial {
        let mut terms = self.terms.keys().chain(other.terms.keys());
        let Some(first) = terms.next() else {
            return Vec::new();
        };
        let gcd = terms.fold(first.clone(), |mut g, m| {
            g.truncate(m.len());
            for (e, &f) in g.iter_mut().zip(m) {
                *e = (*e).min(f);
            }
            g
        });
        trim(gcd)
    }

    /// `self / xᵐ` for a monomial `m` dividing every term (exact: only
    /// exponents change).
    pub fn div_monomial(&self, m: &[u8]) -> MultiPoly {
        Self::from_terms(self.terms.iter().map(|(k, &c)| {
            let mut k = k.clone();
            for (e, &f) in k.iter_mut().zip(m) {
                debug_assert!(*e >= f, "the monomial does not divide every term");
                *e -= f;
            }
            (k, c)
        }))
    }

    /// Every coefficient replaced by its magnitude.
    pub fn abs(&self) -> MultiPoly {
        Self {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (m.clone(), c.abs()))
                .collect(),
        }
    }

    /// The least power of variable `index` among the terms (`None` for the
    /// zero polynomial).
    pub fn order_in(&self, index: usize) -> Option<u8> {
        self.terms
            .keys()
            .map(|m| m.get(index).copied().unwrap_or(0))
            .min()
    }

    /// `true` when every term with power `order` of variable `index` has a
    /// coefficient no larger than `relative` times the same term of `sums`
    /// (the magnitudes it was computed from, [`MultiPoly::abs`] of the
    /// inputs carried through the same expansion): below their own
    /// rounding, those terms are indistinguishable from zero.
    pub fn is_rounding_at(&self, index: usize, order: u8, sums: &MultiPoly, relative: f64) -> bool {
        self.terms
            .iter()
            .filter(|(m, _)| m.get(index).copied().unwrap_or(0) == order)
            .all(|(m, c)| c.abs() <= relative * sums.terms.get(m).copied().unwrap_or(0.0))
    }

    /// `self` without its terms of power `order` in variable `index`.
    pub fn without_order(&self, index: usize, order: u8) -> MultiPoly {
        Self {
            terms: self
                .terms
                .iter()
                .filter(|(m, _)| m.get(index).copied().unwrap_or(0) != order)
                .map(|(m, &c)| (m.clone(), c))
                .collect(),
        }
    }

    /// Value at `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(m, &c)| {
                m.iter()
                    .zip(x)
                    .fold(c, |acc, (&e, &xi)| acc * xi.powi(e as i32))
            })
            .sum()
    }
}

impl Ring for MultiPoly {
    fn zero() -> Self {
        Self::default()
    }
    fn constant(value: f64) -> Self {
        Self::from_terms([(Vec::new(), value)])
    }
    fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
}

impl Add<&MultiPoly> for MultiPoly {
    type Output = MultiPoly;
    fn add(mut self, rhs: &MultiPoly) -> MultiPoly {
        for (m, &c) in &rhs.terms {
            self.add_term(m.clone(), c);
        }
        self
    }
}

impl Add for MultiPoly {
    type Output = MultiPoly;
    fn add(self, rhs: MultiPoly) -> MultiPoly {
        self + &rhs
    }
}

impl Sub for MultiPoly {
    type Output = MultiPoly;
    fn sub(self, rhs: MultiPoly) -> MultiPoly {
        self + &(-rhs)
    }
}

impl Neg for MultiPoly {
    type Output = MultiPoly;
    fn neg(mut self) -> MultiPoly {
        for c in self.terms.values_mut() {
            *c = -*c;
        }
        self
    }
}

impl Mul<&MultiPoly> for MultiPoly {
    type Output = MultiPoly;
    // multiplying monomials adds their exponents
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, rhs: &MultiPoly) -> MultiPoly {
        if let (Some(a), Some(b)) = (Packed::of(&self), Packed::of(rhs)) {
            return Packed::product(&a, &b);
        }
        let mut out = MultiPoly::default();
        for (a, &ca) in &self.terms {
            for (b, &cb) in &rhs.terms {
                let n = a.len().max(b.len());
                let m: Monomial = (0..n)
                    .map(|i| a.get(i).copied().unwrap_or(0) + b.get(i).copied().unwrap_or(0))
                    .collect();
                out.add_term(m, ca * cb);
            }
        }
        out
    }
}

/// Monomials packed into one integer, a byte per variable (variable `i` in
/// byte `i`), so that multiplying monomials is adding integers: the
/// products the H2 determinants need, without allocating a key per term.
struct Packed(Vec<(u128, f64)>);

impl Packed {
    /// Variables a packed monomial holds.
    const VARS: usize = 16;
    /// Largest exponent a byte holds with room for a sum of two.
    const MAX_EXPONENT: u8 = 127;

    /// `None` when some monomial has too many variables or too high an
    /// exponent to pack.
    fn of(p: &MultiPoly) -> Option<Packed> {
        p.terms
            .iter()
            .map(|(m, &c)| {
                (m.len() <= Self::VARS && m.iter().all(|&e| e <= Self::MAX_EXPONENT)).then(|| {
                    let key = m
                        .iter()
                        .enumerate()
                        .fold(0u128, |k, (i, &e)| k | (e as u128) << (8 * i));
                    (key, c)
                })
            })
            .collect::<Option<Vec<_>>>()
            .map(Packed)
    }

    fn product(a: &Packed, b: &Packed) -> MultiPoly {
        // Terms are accumulated in the order of the operands' terms, so the
        // rounding, and the result, are the same on every run.
        let mut sums: std::collections::HashMap<u128, f64> =
            std::collections::HashMap::with_capacity(a.0.len() * b.0.len());
        for &(ka, ca) in &a.0 {
            for &(kb, cb) in &b.0 {
                *sums.entry(ka + kb).or_insert(0.0) += ca * cb;
            }
        }
        MultiPoly {
            terms: sums
                .into_iter()
                .filter(|&(_, c)| c != 0.0)
                .map(|(k, c)| {
                    let m: Monomial = (0..Self::VARS).map(|i| (k >> (8 * i)) as u8).collect();
                    (trim(m), c)
                })
                .collect(),
        }
    }
}

impl Mul for MultiPoly {
    type Output = MultiPoly;
    fn mul(self, rhs: MultiPoly) -> MultiPoly {
        self * &rhs
    }
}

impl fmt::Display for MultiPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        for (k, (m, c)) in self.terms.iter().rev().enumerate() {
            if k > 0 {
                f.write_str(if *c < 0.0 { " - " } else { " + " })?;
            } else if *c < 0.0 {
                f.write_str("-")?;
            }
            write!(f, "{}", c.abs())?;
            for (i, &e) in m.iter().enumerate() {
                match e {
                    0 => {}
                    1 => write!(f, "·x{i}")?,
                    _ => write!(f, "·x{i}^{e}")?,
                }
            }
        }
        Ok(())
    }
}

/// A ratio of two parameter polynomials, `num / den`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rational {
    /// Numerator.
    pub num: MultiPoly,
    /// Denominator.
    pub den: MultiPoly,
}

impl Rational {
    /// Value at `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.num.eval(x) / self.den.eval(x)
    }
}
