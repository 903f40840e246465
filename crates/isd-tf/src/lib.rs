//! # isd-tf
//!
//! Closed-form analysis of a two-mass quarter car with an inerter–spring–damper
//! suspension: exact transfer functions from the road, frequency response,
//! H2 (r.m.s.) measures for a random road, modes and the exact step response.
//!
//! The vocabulary follows python-control: [`Tf`] is `tf`, [`Tf::bode_at_hz`]
//! is `bode` at one point, [`h2_squared`] is `norm(sys, 2)**2`, and
//! [`QuarterCar::step_response`] is `step_response` — in closed form.
//!
//! ```
//! use isd_tf::{Output, ParallelIsd, QuarterCar, Road, Vehicle};
//! let vehicle = Vehicle { sprung_mass: 250.0, unsprung_mass: 35.0,
//!                         tyre_stiffness: 150e3, tyre_damping: 0.0 };
//! let design = ParallelIsd { spring: 50e3, damper: 3e3, inertance: 100.0 };
//! let car = QuarterCar::new(&vehicle, &design.admittance());
//! let comfort = Road::SMITH_WANG.rms(&car.velocity_tf(Output::BodyAcceleration)).unwrap();
//! assert!(comfort > 0.5 && comfort < 3.0); // m/s²
//! ```

#![deny(missing_docs)]

mod compiled;
mod energy;
mod forced;
mod frequency;
mod h2;
mod iso;
mod measures;
mod modes;
mod multipoly;
mod network;
mod pole_residue;
mod poly;
mod quarter_car;
mod quartic;
mod ring;
mod search;
mod step;
mod tf;

pub use compiled::{CompileError, MAX_VARS, RmsFunctions};
pub use forced::ForcedResponse;
pub use frequency::{HinfPeak, band_h2_squared, band_quadrature, hinf_peak};
pub use h2::{
    H2Solver, ILL_CONDITIONED, MAX_ORDER, Road, Unbounded, determinant, h2_squared,
    h2_squared_rational, is_hurwitz,
};
pub use iso::{ISO8608_N0, RoadClass, wk, wk_sections};
pub use measures::{Measure, MeasureValues, RmsMeasures, UnknownMeasure};
pub use modes::{Mode, Modes};
pub use multipoly::{Monomial, MultiPoly, Rational};
pub use network::{Admittance, Element, FlywheelShape, Network, ParallelIsd, ball_screw_inertance};
pub use pole_residue::{NotPositiveReal, PoleResidue, StateSpace, hamiltonian_crossings};
pub use poly::Poly;
pub use quarter_car::{Output, QuarterCar, Signal, UnknownOutput, Vehicle};
pub use ring::Ring;
pub use search::golden_section;
pub use step::{PEAK_OUTPUTS, Peak, StepError, StepInput, StepPeaks, StepResponse};
pub use tf::{BodePoint, ContinuousPhase, Tf, on_axis};
