//! The arithmetic the model is generic over: `f64` for numbers, [`MultiPoly`](crate::MultiPoly)
//! for coefficients that are exact polynomials in design parameters.

use std::ops::{Add, Mul, Neg, Sub};

/// A commutative ring with the constants the quarter-car assembly needs.
///
/// Implemented by `f64` (numeric evaluation) and [`MultiPoly`](crate::MultiPoly)
/// (coefficients as exact polynomials in the design parameters), so that one
/// piece of code derives both.
pub trait Ring:
    Clone
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + for<'a> Add<&'a Self, Output = Self>
    + for<'a> Mul<&'a Self, Output = Self>
{
    /// The additive identity.
    fn zero() -> Self;
    /// A real constant.
    fn constant(value: f64) -> Self;
    /// Exactly zero (not merely small): decides polynomial degrees.
    fn is_zero(&self) -> bool;
}

impl Ring for f64 {
    fn zero() -> Self {
        0.0
    }
    fn constant(value: f64) -> Self {
        value
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
}
