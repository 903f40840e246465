//! Suspension networks between the sprung and unsprung masses, described by
//! their admittance: force per relative velocity, rational in `s`.

use crate::multipoly::MultiPoly;
use crate::poly::Poly;
use crate::ring::Ring;
use std::f64::consts::PI;

/// How a flywheel's mass is distributed about its axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FlywheelShape {
    /// Uniform solid disc: `I = ½ m r²`.
    #[default]
    Disc,
    /// Thin ring, mass at the rim: `I = m r²`.
    Ring,
}

impl FlywheelShape {
    /// Moment of inertia (kg·m²) of a flywheel of `mass` (kg) and `radius` (m).
    pub fn inertia(self, mass: f64, radius: f64) -> f64 {
        match self {
            FlywheelShape::Disc => 0.5 * mass * radius * radius,
            FlywheelShape::Ring => mass * radius * radius,
        }
    }
}

/// Inertance (kg) of a ball-screw inerter, `b = (2π/p)²·I_f` (seed eq. 5).
///
/// ```
/// let b = isd_tf::ball_screw_inertance(0.02, isd_tf::FlywheelShape::Disc.inertia(1.5, 0.059));
/// assert!((b - 257.67).abs() < 0.01);
/// ```
pub fn ball_screw_inertance(pitch: f64, flywheel_inertia: f64) -> f64 {
    let g = 2.0 * PI / pitch;
    g * g * flywheel_inertia
}

/// A rational admittance `Y(s) = num(s) / den(s)`: force per relative velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct Admittance<R: Ring = f64> {
    /// Numerator of `Y(s)`.
    pub num: Poly<R>,
    /// Denominator of `Y(s)`.
    pub den: Poly<R>,
}

impl<R: Ring> Admittance<R> {
    /// The dynamic stiffness `s·Y(s) = P(s)/Q(s)` (force per relative
    /// displacement), with common factors of `s` cancelled exactly.
    pub fn dynamic_stiffness(&self) -> (Poly<R>, Poly<R>) {
        let p = self.num.shift(1);
        let zeros = p
            .coeffs()
            .iter()
            .zip(self.den.coeffs())
            .take_while(|(a, b)| a.is_zero() && b.is_zero())
            .count();
        (p.unshift(zeros), self.den.unshift(zeros))
    }
}

/// The seed's layout: spring `k`, damper `c` and inerter `b` in parallel,
/// `Y(s) = k/s + c + b·s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParallelIsd {
    /// Spring stiffness `k` (N/m).
    pub spring: f64,
    /// Damping coefficient `c` (N·s/m).
    pub damper: f64,
    /// Inertance `b` (kg); zero for a passive suspension.
    pub inertance: f64,
}

/// A design parameter that may be kept symbolic in the exact rational
/// functions (see [`ParallelIsd::symbolic_admittance`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Parameter {
    /// Spring stiffness `k`.
    Spring,
    /// Damping coefficient `c`.
    Damper,
    /// Inertance `b`.
    Inertance,
}

impl ParallelIsd {
    fn admittance_with<R: Ring>(k: R, c: R, b: R) -> Admittance<R> {
        Admittance {
            num: Poly::new([k, c, b]),
            den: Poly::new([R::zero(), R::constant(1.0)]),
        }
    }

    /// Sets one parameter's value.
    pub fn set(&mut self, parameter: Parameter, value: f64) {
        match parameter {
            Parameter::Spring => self.spring = value,
            Parameter::Damper => self.damper = value,
            Parameter::Inertance => self.inertance = value,
        }
    }

    /// The numeric admittance.
    pub fn admittance(&self) -> Admittance {
        Self::admittance_with(self.spring, self.damper, self.inertance)
    }

    /// The admittance with the listed parameters as variables (variable `i`
    /// is `variables[i]`) and the others fixed at this design's values.
    pub fn symbolic_admittance(&self, variables: &[Parameter]) -> Admittance<MultiPoly> {
        let unscaled: Vec<(Parameter, f64, f64)> =
            variables.iter().map(|&p| (p, 0.0, 1.0)).collect();
        self.affine_admittance(&unscaled)
    }

    /// As [`ParallelIsd::symbolic_admittance`], with parameter `i` equal to
    /// `offset + scale·tᵢ`: the optimiser's scaled variables, where a box
    /// `[lo, hi]` becomes `t ∈ [-1, 1]` before anything is expanded.
    pub fn affine_admittance(&self, variables: &[(Parameter, f64, f64)]) -> Admittance<MultiPoly> {
        let value = |p: Parameter, v: f64| match variables.iter().position(|q| q.0 == p) {
            Some(i) => {
                let (_, offset, scale) = variables[i];
                MultiPoly::constant(offset) + MultiPoly::var(i) * &MultiPoly::constant(scale)
            }
            None => MultiPoly::constant(v),
        };
        Self::admittance_with(
            value(Parameter::Spring, self.spring),
            value(Parameter::Damper, self.damper),
            value(Parameter::Inertance, self.inertance),
        )
    }
}

/// A spring–damper–inerter network between the sprung and unsprung
/// masses: leaves and series/parallel combinations of subnetworks.
#[derive(Clone, Debug, PartialEq)]
pub enum Network {
    /// Spring of stiffness `k` (N/m): `Y = k/s`.
    Spring(f64),
    /// Damper `c` (N·s/m): `Y = c`.
    Damper(f64),
    /// Inerter `b` (kg): `Y = b·s`.
    Inerter(f64),
    /// Branches side by side: admittances add.
    Parallel(Vec<Network>),
    /// Branches end to end: impedances (1/Y) add.
    Series(Vec<Network>),
}

impl<R: Ring> Admittance<R> {
    /// Cancels common powers of `s` from numerator and denominator.
    fn reduced(self) -> Self {
        let zeros = self
            .num
            .coeffs()
            .iter()
            .zip(self.den.coeffs())
            .take_while(|(a, b)| a.is_zero() && b.is_zero())
            .count();
        Admittance {
            num: self.num.unshift(zeros),
            den: self.den.unshift(zeros),
        }
    }

    /// `a/b + c/d`, over the shared denominator when `b = d` exactly.
    fn sum(x: &Self, y: &Self) -> Self {
        if x.den == y.den {
            Admittance {
                num: &x.num + &y.num,
                den: x.den.clone(),
            }
            .reduced()
        } else {
            Admittance {
                num: &(&x.num * &y.den) + &(&y.num * &x.den),
                den: &x.den * &y.den,
            }
            .reduced()
        }
    }

    fn inverse(&self) -> Self {
        Admittance {
            num: self.den.clone(),
            den: self.num.clone(),
        }
    }
}

impl Network {
    /// The admittance `Y(s)`, derived exactly: parallel branches add
    /// admittances, series branches add impedances. Common factors are
    /// cancelled exactly where they arise structurally: powers of `s` (a
    /// spring in parallel with a spring, a series damper–inerter beside a
    /// spring) and identical denominators of parallel branches (repeated
    /// identical branches); no numerical root matching is attempted.
    ///
    /// ```
    /// use isd_tf::{Network, ParallelIsd};
    /// // Spring, damper and inerter in parallel: the seed's layout.
    /// let n = Network::Parallel(vec![Network::Spring(5e4), Network::Damper(3e3), Network::Inerter(100.0)]);
    /// let (p, q) = n.admittance().dynamic_stiffness();
    /// let (pp, qp) = ParallelIsd { spring: 5e4, damper: 3e3, inertance: 100.0 }.admittance().dynamic_stiffness();
    /// assert_eq!((p.coeffs(), q.coeffs()), (pp.coeffs(), qp.coeffs()));
    /// ```
    pub fn admittance(&self) -> Admittance {
        self.admittance_in(&mut |_, v| v)
    }

    /// The admittance with leaf `i` (depth-first, from 0) equal to
    /// `offset + scale·tⱼ` for each listed `(i, offset, scale)` (variable
    /// `j` is the position in the list) and the other leaves fixed: the
    /// optimiser's exact rational functions of chosen element values.
    pub fn symbolic_admittance(&self, variables: &[(usize, f64, f64)]) -> Admittance<MultiPoly> {
        self.admittance_in(&mut |i, v| match variables.iter().position(|q| q.0 == i) {
            Some(j) => {
                let (_, offset, scale) = variables[j];
                MultiPoly::constant(offset) + MultiPoly::var(j) * &MultiPoly::constant(scale)
            }
            None => MultiPoly::constant(v),
        })
    }

    /// The number of leaves (elements).
    pub fn leaves(&self) -> usize {
        match self {
            Network::Parallel(b) | Network::Series(b) => b.iter().map(Network::leaves).sum(),
            _ => 1,
        }
    }

    /// The admittance over any [`Ring`], each leaf's value given by
    /// `value(depth-first index, numeric value)`.
    fn admittance_in<R: Ring>(&self, value: &mut impl FnMut(usize, f64) -> R) -> Admittance<R> {
        let mut next = 0;
        self.admittance_from(value, &mut next)
    }

    fn admittance_from<R: Ring>(
        &self,
        value: &mut impl FnMut(usize, f64) -> R,
        next: &mut usize,
    ) -> Admittance<R> {
        let mut leaf = |x: f64, num: fn(R) -> Vec<R>, den: Vec<R>| {
            let v = value(*next, x);
            *next += 1;
            Admittance {
                num: Poly::new(num(v)),
                den: Poly::new(den),
            }
        };
        let (zero, one) = (R::zero(), R::constant(1.0));
        match self {
            Network::Spring(k) => leaf(*k, |v| vec![v], vec![zero, one]),
            Network::Damper(c) => leaf(*c, |v| vec![v], vec![one]),
            Network::Inerter(b) => leaf(*b, |v| vec![R::zero(), v], vec![one]),
            Network::Parallel(branches) | Network::Series(branches) => {
                let series = matches!(self, Network::Series(_));
                let mut total: Option<Admittance<R>> = None;
                for b in branches {
                    let y = b.admittance_from(value, next);
                    let y = if series { y.inverse() } else { y };
                    total = Some(match total {
                        None => y,
                        Some(acc) => Admittance::sum(&acc, &y),
                    });
                }
                let total = total.unwrap_or(Admittance {
                    num: Poly::zero(),
                    den: Poly::new([one]),
                });
                if series { total.inverse() } else { total }
            }
        }
    }

    /// Static stiffness `lim_{s→0} s·Y(s)` (N/m): positive exactly when a
    /// path of springs joins the two masses, so that the network carries
    /// the static load.
    pub fn static_stiffness(&self) -> f64 {
        match self {
            Network::Spring(k) => *k,
            Network::Damper(_) | Network::Inerter(_) => 0.0,
            Network::Parallel(b) => b.iter().map(Network::static_stiffness).sum(),
            Network::Series(b) => {
                let k: Vec<f64> = b.iter().map(Network::static_stiffness).collect();
                if k.contains(&0.0) {
                    0.0
                } else {
                    1.0 / k.iter().map(|k| 1.0 / k).sum::<f64>()
                }
            }
        }
    }

    /// Total inertance of its inerters (kg), for tables.
    pub fn total_inertance(&self) -> f64 {
        match self {
            Network::Inerter(b) => *b,
            Network::Spring(_) | Network::Damper(_) => 0.0,
            Network::Parallel(b) | Network::Series(b) => {
                b.iter().map(Network::total_inertance).sum()
            }
        }
    }
}

impl std::fmt::Display for Network {
    /// `parallel(spring 36000, series(damper 2400, inerter 120))`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |f: &mut std::fmt::Formatter<'_>, name: &str, b: &[Network]| {
            write!(f, "{name}(")?;
            for (i, n) in b.iter().enumerate() {
                if i > 0 {
                    f.write_str(", ")?;
                }
                write!(f, "{n}")?;
            }
            f.write_str(")")
        };
        match self {
            Network::Spring(k) => write!(f, "spring {k}"),
            Network::Damper(c) => write!(f, "damper {c}"),
            Network::Inerter(b) => write!(f, "inerter {b}"),
            Network::Parallel(b) => list(f, "parallel", b),
            Network::Series(b) => list(f, "series", b),
        }
    }
}
