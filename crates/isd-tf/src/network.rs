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
