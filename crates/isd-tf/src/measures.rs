//! The r.m.s. performance measures of Smith & Wang (2004) for a random road.

use crate::h2::{H2Solver, Road, Unbounded, h2_squared, h2_squared_rational, stability};
use crate::iso::wk;
use crate::multipoly::{MultiPoly, Rational};
use crate::quarter_car::{Output, QuarterCar};
use crate::tf::Tf;

/// A named r.m.s. measure: its name (as in specs, flags and JSON), unit and
/// parsing live here and nowhere else.
///
/// ```
/// use isd_tf::Measure;
/// let m: Measure = "comfort_iso2631".parse().unwrap();
/// assert_eq!((m.to_string(), m.unit()), ("comfort_iso2631".to_string(), "m/s²"));
/// assert!("comfrot".parse::<Measure>().unwrap_err().to_string().contains("tyre_load"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Measure {
    /// r.m.s. body acceleration (m/s²).
    Comfort,
    /// r.m.s. dynamic tyre load `k_t (z_u − z_r)` (N).
    TyreLoad,
    /// r.m.s. suspension travel `z_s − z_u` (m).
    Travel,
    /// r.m.s. of the ISO 2631-1 Wk-weighted body acceleration (m/s²):
    /// finite for every stable design, tyre damping and inerter included.
    ComfortIso2631,
}

impl Measure {
    /// Its position in [`Measure::EVERY`].
    pub fn index(self) -> usize {
        match self {
            Measure::Comfort => 0,
            Measure::TyreLoad => 1,
            Measure::Travel => 2,
            Measure::ComfortIso2631 => 3,
        }
    }

    /// Smith & Wang's three measures, in a fixed order (the columns of a sweep).
    pub const ALL: [Measure; 3] = [Measure::Comfort, Measure::TyreLoad, Measure::Travel];

    /// Every measure, the weighted comfort last.
    pub const EVERY: [Measure; 4] = [
        Measure::Comfort,
        Measure::TyreLoad,
        Measure::Travel,
        Measure::ComfortIso2631,
    ];

    /// The output whose r.m.s. this is.
    pub fn output(self) -> Output {
        match self {
            Measure::Comfort | Measure::ComfortIso2631 => Output::BodyAcceleration,
            Measure::TyreLoad => Output::TyreLoad,
            Measure::Travel => Output::SuspensionTravel,
        }
    }

    /// The frequency weighting applied to the output, if any.
    pub fn weighting(self) -> Option<Tf> {
        match self {
            Measure::ComfortIso2631 => Some(wk()),
            _ => None,
        }
    }

    /// Snake-case name used in specs, flags and JSON.
    pub const fn name(self) -> &'static str {
        match self {
            Measure::Comfort => "comfort",
            Measure::TyreLoad => "tyre_load",
            Measure::Travel => "travel",
            Measure::ComfortIso2631 => "comfort_iso2631",
        }
    }

    /// SI unit of the measure's value.
    pub fn unit(self) -> &'static str {
        match self {
            Measure::Comfort | Measure::ComfortIso2631 => "m/s²",
            Measure::TyreLoad => "N",
            Measure::Travel => "m",
        }
    }
}

impl std::fmt::Display for Measure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a [`Measure`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0:?} is not a measure (comfort, tyre_load, travel or comfort_iso2631)")]
pub struct UnknownMeasure(pub String);

impl std::str::FromStr for Measure {
    type Err = UnknownMeasure;
    fn from_str(s: &str) -> Result<Self, UnknownMeasure> {
        Measure::EVERY
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMeasure(s.to_string()))
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Measure {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The three measures of one design; each is finite or says why not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RmsMeasures {
    /// r.m.s. body acceleration (m/s²).
    pub comfort: Result<f64, Unbounded>,
    /// r.m.s. dynamic tyre load (N).
    pub tyre_load: Result<f64, Unbounded>,
    /// r.m.s. suspension travel (m).
    pub travel: Result<f64, Unbounded>,
}

/// Values of some of the four measures, by measure: what compiled rational
/// functions ([`crate::RmsFunctions`]) give for the measures they were built
/// for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeasureValues([Option<Result<f64, Unbounded>>; 4]);

impl MeasureValues {
    /// The value of `measure`; `None` when it was not asked for.
    pub fn get(&self, measure: Measure) -> Option<Result<f64, Unbounded>> {
        self.0[measure.index()]
    }

    /// Records the value of `measure`.
    pub fn set(&mut self, measure: Measure, value: Result<f64, Unbounded>) {
        self.0[measure.index()] = Some(value);
    }
}

impl RmsMeasures {
    /// The value of one of the three measures; `None` for the weighted
    /// comfort, which is not among them.
    pub fn get(&self, measure: Measure) -> Option<Result<f64, Unbounded>> {
        match measure {
            Measure::Comfort => Some(self.comfort),
            Measure::TyreLoad => Some(self.tyre_load),
            Measure::Travel => Some(self.travel),
            Measure::ComfortIso2631 => None,
        }
    }
}

impl QuarterCar {
    /// The transfer function from road velocity whose H2 norm a measure is
    /// (the output's, weighted when the measure is).
    pub fn measure_tf(&self, measure: Measure) -> Tf {
        let tf = self.velocity_tf(measure.output());
        match measure.weighting() {
            Some(w) => tf.series(&w),
            None => tf,
        }
    }

    /// The H2 solver of a measure's denominator, with its transfer
    /// function. Stability is decided on Δ itself: a marginal pole pair of
    /// Δ can pass Routh's test in floating point once Δ is multiplied by a
    /// weighting filter's denominator — and since the filter is stable, a
    /// failure of the product is numerical.
    fn measure_system(&self, measure: Measure) -> Result<(H2Solver, Tf), Unbounded> {
        let tf = self.measure_tf(measure);
        if measure.weighting().is_none() {
            return Ok((H2Solver::new(&tf.den)?, tf));
        }
        if self.characteristic().overflows() {
            return Err(Unbounded::Overflow);
        }
        stability(self.characteristic().coeffs())?;
        let solver = H2Solver::new(&tf.den).map_err(|e| match e {
            Unbounded::NotAsymptoticallyStable => Unbounded::NumericallySingular,
            e => e,
        })?;
        Ok((solver, tf))
    }

    /// r.m.s. of one measure on `road`.
    pub fn rms(&self, measure: Measure, road: &Road) -> Result<f64, Unbounded> {
        let (solver, tf) = self.measure_system(measure)?;
        Unbounded::check(road.rms_factor() * solver.norm_squared(&tf.num)?.sqrt())
    }

    /// r.m.s. of one measure on `road` and the first-order bound on the
    /// relative error of its square ([`H2Solver::norm_squared_with_bound`]),
    /// from one solve. Above [`ILL_CONDITIONED`](crate::ILL_CONDITIONED)
    /// fewer than eight digits are right; at or above 1 none is.
    pub fn rms_with_error_bound(
        &self,
        measure: Measure,
        road: &Road,
    ) -> Result<(f64, f64), Unbounded> {
        let (solver, tf) = self.measure_system(measure)?;
        let (h2, bound) = solver.norm_squared_with_bound(&tf.num)?;
        Ok((Unbounded::check(road.rms_factor() * h2.sqrt())?, bound))
    }

    /// All three measures on `road`, in closed form; the shared
    /// denominator `Δ(s)` is checked and factored once.
    pub fn rms_measures(&self, road: &Road) -> RmsMeasures {
        let solver = H2Solver::new(self.characteristic());
        let rms = |m: Measure| {
            let solver = solver.as_ref().map_err(|e| *e)?;
            let h2 = solver.norm_squared(&self.velocity_numerator(m.output()))?;
            Unbounded::check(road.rms_factor() * h2.sqrt())
        };
        RmsMeasures {
            comfort: rms(Measure::Comfort),
            tyre_load: rms(Measure::TyreLoad),
            travel: rms(Measure::Travel),
        }
    }

    /// The error bound of [`QuarterCar::rms_with_error_bound`] alone (it
    /// does not depend on the road); `None` when the measure is not finite.
    pub fn rms_error_bound(&self, measure: Measure) -> Option<f64> {
        let (solver, tf) = self.measure_system(measure).ok()?;
        solver
            .norm_squared_with_bound(&tf.num)
            .ok()
            .map(|(_, bound)| bound)
    }

    /// Squared H2 norm of an output from road velocity (no road factor).
    pub fn h2_squared(&self, output: Output) -> Result<f64, Unbounded> {
        h2_squared(&self.velocity_tf(output))
    }
}

impl QuarterCar<MultiPoly> {
    /// The squared r.m.s. measure on `road` as an exact rational function of
    /// the symbolic parameters.
    ///
    /// ```
    /// use isd_tf::{Measure, ParallelIsd, QuarterCar, Road, Vehicle};
    /// let v = Vehicle { sprung_mass: 250.0, unsprung_mass: 35.0, tyre_stiffness: 150e3, tyre_damping: 0.0 };
    /// let d = ParallelIsd { spring: 50e3, damper: 3e3, inertance: 100.0 };
    /// let vars = [(ParallelIsd::DAMPER, 0.0, 1.0), (ParallelIsd::INERTER, 0.0, 1.0)];
    /// let sym = QuarterCar::with_ring(&v, &d.network().symbolic_admittance(&vars));
    /// let f = sym.squared_rms_rational(Measure::Comfort, &Road::SMITH_WANG).unwrap();
    /// let exact = QuarterCar::new(&v, &d.admittance()).rms(Measure::Comfort, &Road::SMITH_WANG).unwrap();
    /// assert!((f.eval(&[3e3, 100.0]).sqrt() / exact - 1.0).abs() < 1e-10);
    /// ```
    pub fn squared_rms_rational(
        &self,
        measure: Measure,
        road: &Road,
    ) -> Result<Rational, Unbounded> {
        let mut tf = self.velocity_tf(measure.output());
        if let Some(w) = measure.weighting() {
            let constant = |c: &f64| <MultiPoly as crate::Ring>::constant(*c);
            tf = Tf::new(
                &tf.num * &w.num.map(constant),
                &tf.den * &w.den.map(constant),
            );
        }
        let mut r = h2_squared_rational(&tf)?;
        let f = road.rms_factor();
        r.num = r.num * &<MultiPoly as crate::Ring>::constant(f * f);
        Ok(r)
    }
}
