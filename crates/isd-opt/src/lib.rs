//! # isd-opt
//!
//! Search and certified optimisation over suspension designs:
//!
//! - [`Study`] — what `isd optimise` and `isd pareto` ask: a design's
//!   elements bounded (`--spring`, `--damper`, `--inertance`, `--element`, a
//!   ball screw's pitch and flywheel mass or a pitch catalogue), an objective
//!   (one measure or a weighted sum), constraints; [`Study::run`] gives the
//!   certified optimum, [`Study::pareto`] a certified front.
//! - [`Problem`] — the optimisation itself: the measures as exact rational
//!   functions of the free elements, bounded from below by branch and bound
//!   over sub-boxes with Bernstein enclosures (every rounding accounted
//!   for), the best design polished by Newton steps on the exact rational
//!   function. Every budget is a count, never a time.
//! - [`Sweep`] — the pitch × flywheel-mass grid: every point's inertance
//!   `b = (2π/p)²·I_f(m, r)` through the measures compiled as rational
//!   functions of `b` ([`isd_tf::RmsFunctions`]), one point at a time
//!   (isd-report formats and writes them in parallel blocks).
//! - [`Layout`] and [`Comparison`] — every layout of a spec, certified at
//!   each static stiffness against the best spring–damper.
//! - [`paper`] — a paper's claims checked in the model: the readings of a
//!   step response, the nominal inertance, the claims about one design
//!   against each other, and where along the pitch sweep a measure returns
//!   to the reference (roots of exact rationals, bisection of the peak).
//!   Numbers only; isd-report words them.
#![deny(missing_docs)]

use isd_tf::{
    CompileError, FlywheelShape, Measure, MeasureValues, Network, RmsFunctions, Road, Unbounded,
    Vehicle, ball_screw_inertance,
};
use std::str::FromStr;

mod bernstein;
mod branch;
mod layouts;
pub mod limit;
mod optimise;
pub mod paper;
mod study;

pub use layouts::{Comparison, KindBounds, Layout, LayoutResult, Level};
pub use optimise::{
    Constraint, Objective, OptError, Optimum, Options, Payload, Problem, RobustOptimum, Variable,
    WeightedTerm, WorstCase,
};
pub use study::{
    AtBound, BallScrew, CatalogueEntry, InerterBounds, Interval, IntervalError, Limit, ParetoPoint,
    RobustResult, Study, StudyResult,
};

/// `points` values evenly spaced from `min` to `max`, both included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (≥ 1; with 1 only `min`).
    pub points: usize,
}

impl Range {
    /// The `i`-th value.
    pub fn value(&self, i: usize) -> f64 {
        if self.points == 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.points - 1) as f64
        }
    }
}

/// Why a range cannot be parsed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RangeError {
    /// Not three fields `MIN:MAX:N`.
    #[error("expected MIN:MAX:N, e.g. 0.005:0.04:1000")]
    Form,
    /// A bound is not a positive number.
    #[error("{0:?} is not a positive number")]
    Bound(String),
    /// `max < min`.
    #[error("MAX must not be below MIN")]
    Order,
    /// `N` is not a whole number ≥ 1.
    #[error("N must be a whole number of at least 1 (got {0:?})")]
    Points(String),
}

impl FromStr for Range {
    type Err = RangeError;
    fn from_str(s: &str) -> Result<Self, RangeError> {
        let parts: Vec<&str> = s.split(':').collect();
        let [lo, hi, n] = parts[..] else {
            return Err(RangeError::Form);
        };
        let bound = |t: &str| match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(RangeError::Bound(t.to_string())),
        };
        let (min, max) = (bound(lo)?, bound(hi)?);
        if max < min {
            return Err(RangeError::Order);
        }
        let points = match n.trim().parse::<usize>() {
            Ok(p) if p >= 1 => p,
            _ => return Err(RangeError::Points(n.to_string())),
        };
        Ok(Range { min, max, points })
    }
}

/// One grid point of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// Screw pitch (m).
    pub pitch: f64,
    /// Flywheel mass (kg).
    pub flywheel_mass: f64,
    /// Inertance (kg).
    pub inertance: f64,
    /// The r.m.s. measures the sweep was built for.
    pub measures: MeasureValues,
}

/// A pitch × flywheel-mass sweep of one inerter of a design: the other
/// elements fixed, flywheel radius and shape fixed.
#[derive(Clone, Debug)]
pub struct Sweep {
    functions: RmsFunctions,
    radius: f64,
    shape: FlywheelShape,
    /// Pitches (m), one row each.
    pub pitch: Range,
    /// Flywheel masses (kg), the columns.
    pub mass: Range,
}

/// What a finished sweep found unbounded, per measure: how many grid
/// points, and why (the first reason met).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SweepSummary {
    /// Number of unbounded points per measure, by [`Measure::index`].
    pub unbounded: [usize; 4],
    /// Why, per measure.
    pub reason: [Option<Unbounded>; 4],
}

impl SweepSummary {
    /// Counts the unbounded measures of one grid point.
    pub fn add(&mut self, m: &MeasureValues) {
        for measure in Measure::EVERY {
            if let Some(Err(why)) = m.get(measure) {
                self.unbounded[measure.index()] += 1;
                self.reason[measure.index()].get_or_insert(why);
            }
        }
    }

    /// Adds what another part of the grid found (its reasons after ours).
    pub fn merge(&mut self, other: &SweepSummary) {
        for k in 0..Measure::EVERY.len() {
            self.unbounded[k] += other.unbounded[k];
            self.reason[k] = self.reason[k].or(other.reason[k]);
        }
    }
}

impl Sweep {
    /// Compiles `measures` of `design` as functions of the inertance of its
    /// leaf `inerter`; fails only for a network whose measures are of too
    /// high a degree in it to compile.
    pub fn new(
        vehicle: &Vehicle,
        design: &Network,
        inerter: usize,
        flywheel: (f64, FlywheelShape),
        road: &Road,
        (pitch, mass): (Range, Range),
        measures: &[Measure],
    ) -> Result<Self, CompileError> {
        let functions = RmsFunctions::with_measures(vehicle, design, &[inerter], road, measures)?;
        Ok(Self {
            functions,
            radius: flywheel.0,
            shape: flywheel.1,
            pitch,
            mass,
        })
    }

    /// The measures of each point, in column order.
    pub fn measures(&self) -> impl Iterator<Item = Measure> + '_ {
        self.functions.measures()
    }

    /// Number of grid points (saturating: callers check that the product fits).
    pub fn len(&self) -> usize {
        self.pitch.points.saturating_mul(self.mass.points)
    }

    /// `true` for an empty grid (never: ranges have at least one point).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid point (pitch `i`, mass `j`).
    pub fn point(&self, i: usize, j: usize) -> SweepPoint {
        let pitch = self.pitch.value(i);
        let flywheel_mass = self.mass.value(j);
        let inertance = ball_screw_inertance(pitch, self.shape.inertia(flywheel_mass, self.radius));
        SweepPoint {
            pitch,
            flywheel_mass,
            inertance,
            measures: self.functions.eval(&[inertance]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use isd_tf::{ParallelIsd, QuarterCar};

    #[test]
    fn ranges_parse_and_include_both_ends() {
        let r: Range = "0.005:0.04:8".parse().unwrap();
        assert_eq!((r.value(0), r.value(7)), (0.005, 0.04));
        assert_eq!("2:2:1".parse::<Range>().unwrap().value(0), 2.0);
        assert_eq!("1:2".parse::<Range>(), Err(RangeError::Form));
        assert_eq!("2:1:3".parse::<Range>(), Err(RangeError::Order));
        assert!(matches!(
            "0:1:3".parse::<Range>(),
            Err(RangeError::Bound(_))
        ));
        assert!(matches!(
            "1:2:2.5".parse::<Range>(),
            Err(RangeError::Points(_))
        ));
    }

    #[test]
    fn sweep_points_equal_the_numeric_closed_form() {
        for ct in [0.0, 1500.0] {
            let v = Vehicle {
                sprung_mass: 118.0,
                unsprung_mass: 30.0,
                tyre_stiffness: 2e5,
                tyre_damping: ct,
            };
            let d = ParallelIsd {
                spring: 1e5,
                damper: 1e3,
                inertance: 0.0,
            };
            let pitch = Range {
                min: 0.005,
                max: 0.04,
                points: 7,
            };
            let mass = Range {
                min: 0.2,
                max: 3.0,
                points: 5,
            };
            let s = Sweep::new(
                &v,
                &d.network(),
                ParallelIsd::INERTER,
                (0.05, FlywheelShape::Ring),
                &Road::SMITH_WANG,
                (pitch, mass),
                &Measure::EVERY,
            )
            .unwrap();
            let mut expected = SweepSummary::default();
            for i in 0..7 {
                for j in 0..5 {
                    let p = s.point(i, j);
                    let b = ball_screw_inertance(
                        pitch.value(i),
                        FlywheelShape::Ring.inertia(mass.value(j), 0.05),
                    );
                    assert_eq!(p.inertance, b);
                    let car = QuarterCar::new(&v, &ParallelIsd { inertance: b, ..d }.admittance());
                    let mut want = MeasureValues::default();
                    for m in Measure::EVERY {
                        want.set(m, car.rms(m, &Road::SMITH_WANG));
                    }
                    expected.add(&want);
                    for m in Measure::EVERY {
                        match (p.measures.get(m).unwrap(), want.get(m).unwrap()) {
                            (Ok(a), Ok(b)) => {
                                assert!((a - b).abs() <= 1e-10 * b, "{m:?}: {a} vs {b}")
                            }
                            (a, b) => assert_eq!(a, b),
                        }
                    }
                }
            }
            assert_eq!(expected.unbounded[0], if ct > 0.0 { 35 } else { 0 });
        }
    }
}
