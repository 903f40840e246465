//! Energy of a response to a road step after `t = 0⁺`: `∫_{0⁺}^∞ y(t)² dt`.
//!
//! For a unit step the response of an output that vanishes at DC
//! (accelerations, travel, tyre load) is the impulse response of its
//! transfer function per road *velocity*, `V(s)`. When `V` has a direct
//! feedthrough `D` (the seed's body acceleration with tyre damping and an
//! inerter), the response holds the impulse `D·δ(t)` at `t = 0`, outside
//! `t > 0`; what is left is the impulse response of the strictly proper
//! part `V − D`, whose energy is `‖V − D‖₂²`.

use crate::h2::{Unbounded, h2_squared, h2_squared_rational};
use crate::multipoly::{MultiPoly, Rational};
use crate::poly::Poly;
use crate::quarter_car::{Output, QuarterCar};
use crate::ring::Ring;
use crate::tf::Tf;

impl<R: Ring> QuarterCar<R> {
    /// `V − D` as `N'/(Δ_n·Δ)`: the numerator `N'` over `Δ` and the scalar
    /// `Δ_n` (the top coefficient of `Δ`, `1` without feedthrough). The
    /// cancelled top coefficient `N_n Δ_n − N_n Δ_n` is dropped exactly.
    fn strictly_proper_step(&self, output: Output) -> Result<(Tf<R>, R), Unbounded> {
        if matches!(
            output,
            Output::SprungDisplacement | Output::UnsprungDisplacement
        ) {
            // The displacements settle at the step height: infinite energy.
            return Err(Unbounded::PoleAtOrigin);
        }
        let v = self.velocity_tf(output);
        let n = v.den.coeffs().len() - 1;
        if v.num.coeffs().len() <= n {
            return Ok((v, R::constant(1.0)));
        }
        let (nn, dn) = (v.num.coeffs()[n].clone(), v.den.coeffs()[n].clone());
        let reduced =
            Poly::new((0..n).map(|k| v.num.coeff(k) * &dn - nn.clone() * &v.den.coeff(k)));
        Ok((Tf::new(reduced, v.den), dn))
    }
}

impl QuarterCar {
    /// `∫_{0⁺}^∞ y(t)² dt` of `output` after a unit road step (multiply by
    /// `h²` for a step of height `h`); infinite for the displacements.
    ///
    /// ```
    /// use isd_tf::{Output, ParallelIsd, QuarterCar, Vehicle};
    /// let v = Vehicle { sprung_mass: 118.0, unsprung_mass: 30.0, tyre_stiffness: 2e5, tyre_damping: 2000.0 };
    /// let car = QuarterCar::new(&v, &ParallelIsd { spring: 1e5, damper: 1e3, inertance: 250.0 }.admittance());
    /// // finite although the body acceleration jumps (an impulse at t = 0)
    /// assert!(car.step_energy(Output::BodyAcceleration).unwrap() > 0.0);
    /// ```
    pub fn step_energy(&self, output: Output) -> Result<f64, Unbounded> {
        let (tf, lead) = self.strictly_proper_step(output)?;
        Ok(h2_squared(&tf)? / (lead * lead))
    }
}

impl QuarterCar<MultiPoly> {
    /// [`QuarterCar::step_energy`] as an exact rational function of the
    /// symbolic parameters.
    pub fn step_energy_rational(&self, output: Output) -> Result<Rational, Unbounded> {
        let (tf, lead) = self.strictly_proper_step(output)?;
        let r = h2_squared_rational(&tf)?;
        Ok(Rational {
            num: r.num,
            den: r.den * &(lead.clone() * &lead),
        })
    }
}
