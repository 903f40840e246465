//! The two-mass quarter car (seed eqs. 1–4) on a general suspension
//! admittance, and its closed-form transfer functions from the road.

use crate::network::Admittance;
use crate::poly::Poly;
use crate::ring::Ring;
use crate::tf::Tf;

/// The vehicle: masses and tyre (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle {
    /// Quarter of the body mass `m_s` (kg).
    pub sprung_mass: f64,
    /// Wheel, tyre and hub mass `m_u` (kg).
    pub unsprung_mass: f64,
    /// Tyre vertical stiffness `k_t` (N/m).
    pub tyre_stiffness: f64,
    /// Tyre damping `c_t` (N·s/m); fed by the road velocity, as in seed eq. 2.
    pub tyre_damping: f64,
}

impl Vehicle {
    /// Smith & Wang's (2004) quarter car: 250 kg, 35 kg, 150 kN/m, no tyre damping.
    pub const SMITH_WANG: Vehicle = Vehicle {
        sprung_mass: 250.0,
        unsprung_mass: 35.0,
        tyre_stiffness: 150e3,
        tyre_damping: 0.0,
    };
}

/// A response of the quarter car to the road displacement `z_r`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Output {
    /// Body (sprung-mass) displacement `z_s`.
    SprungDisplacement,
    /// Body acceleration `s² z_s`.
    BodyAcceleration,
    /// Wheel (unsprung-mass) displacement `z_u`.
    UnsprungDisplacement,
    /// Wheel acceleration `s² z_u`.
    UnsprungAcceleration,
    /// Suspension travel `z_s − z_u`.
    SuspensionTravel,
    /// Dynamic tyre load `k_t (z_u − z_r)`.
    TyreLoad,
}

impl Output {
    /// Every output, in the order of the columns of `bode`, `psd` and `step --samples`.
    pub const ALL: [Output; 6] = [
        Output::SprungDisplacement,
        Output::BodyAcceleration,
        Output::UnsprungDisplacement,
        Output::UnsprungAcceleration,
        Output::SuspensionTravel,
        Output::TyreLoad,
    ];

    /// Snake-case name used in JSON keys, CSV columns and command-line flags.
    pub const fn name(self) -> &'static str {
        match self {
            Output::SprungDisplacement => "sprung_displacement",
            Output::UnsprungDisplacement => "unsprung_displacement",
            Output::BodyAcceleration => "sprung_acceleration",
            Output::UnsprungAcceleration => "unsprung_acceleration",
            Output::SuspensionTravel => "suspension_travel",
            Output::TyreLoad => "tyre_load",
        }
    }

    /// The output for people: `sprung acceleration`.
    pub const fn label(self) -> &'static str {
        match self {
            Output::SprungDisplacement => "sprung displacement",
            Output::UnsprungDisplacement => "unsprung displacement",
            Output::BodyAcceleration => "sprung acceleration",
            Output::UnsprungAcceleration => "unsprung acceleration",
            Output::SuspensionTravel => "suspension travel",
            Output::TyreLoad => "tyre load",
        }
    }

    /// SI unit of the output in the time domain: `m`, `m/s²` or `N`.
    pub const fn unit(self) -> &'static str {
        match self {
            Output::SprungDisplacement
            | Output::UnsprungDisplacement
            | Output::SuspensionTravel => "m",
            Output::BodyAcceleration | Output::UnsprungAcceleration => "m/s²",
            Output::TyreLoad => "N",
        }
    }

    /// The unit of the output's power spectral density per hertz: `m²/Hz`, `(m/s²)²/Hz`.
    pub const fn density_unit(self) -> &'static str {
        match self {
            Output::SprungDisplacement
            | Output::UnsprungDisplacement
            | Output::SuspensionTravel => "m²/Hz",
            Output::BodyAcceleration | Output::UnsprungAcceleration => "(m/s²)²/Hz",
            Output::TyreLoad => "N²/Hz",
        }
    }
}

impl std::fmt::Display for Output {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not an [`Output`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{0:?} is not an output (sprung_displacement, sprung_acceleration, unsprung_displacement, unsprung_acceleration, suspension_travel or tyre_load)"
)]
pub struct UnknownOutput(pub String);

impl std::str::FromStr for Output {
    type Err = UnknownOutput;
    fn from_str(s: &str) -> Result<Self, UnknownOutput> {
        Output::ALL
            .into_iter()
            .find(|o| o.name() == s)
            .ok_or_else(|| UnknownOutput(s.to_string()))
    }
}

/// A signal of the time-domain commands (`step --samples`, `simulate`): one
/// of the six outputs, or the whole dynamic tyre force
/// `k_t(z_u − z_r) + c_t(ż_u − ż_r)` ([`QuarterCar::tyre_force_tf`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// One of the six outputs.
    Output(Output),
    /// The whole dynamic tyre force (N), damper included.
    TyreForce,
}

impl Signal {
    /// Column name and JSON key: the output's, or `tyre_force`.
    pub const fn name(self) -> &'static str {
        match self {
            Signal::Output(o) => o.name(),
            Signal::TyreForce => "tyre_force",
        }
    }

    /// SI unit in the time domain.
    pub const fn unit(self) -> &'static str {
        match self {
            Signal::Output(o) => o.unit(),
            Signal::TyreForce => "N",
        }
    }
}

impl From<Output> for Signal {
    fn from(o: Output) -> Self {
        Signal::Output(o)
    }
}

impl Vehicle {
    /// The time-domain commands' signals, in column order: the six outputs,
    /// then `tyre_force` where the tyre is damped (without damping it is
    /// the tyre load).
    pub fn time_signals(&self) -> Vec<Signal> {
        let mut s: Vec<Signal> = Output::ALL.map(Signal::Output).to_vec();
        if self.tyre_damping > 0.0 {
            s.push(Signal::TyreForce);
        }
        s
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Output {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The quarter car: vehicle plus suspension dynamic stiffness `s·Y(s) = P/Q`.
///
/// Generic over the coefficient ring, so that the same derivation gives
/// numbers (`f64`) and exact polynomials in design parameters
/// ([`MultiPoly`](crate::MultiPoly)).
///
/// With `T = k_t + c_t s` and `A = m_s s² Q + P`, eliminating the body from
/// seed eqs. 3–4 gives the characteristic polynomial
/// `Δ = m_s m_u s⁴ Q + (m_s + m_u) s² P + T·A` and, per unit road displacement,
/// `z_s = T P / Δ`, `z_u = T A / Δ`, `z_s − z_u = −m_s s² T Q / Δ`,
/// `k_t (z_u − z_r) = −k_t s² (m_s m_u s² Q + (m_s + m_u) P) / Δ`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuarterCar<R: Ring = f64> {
    sprung_mass: R,
    unsprung_mass: R,
    tyre_stiffness: R,
    /// `T = k_t + c_t s`.
    tyre: Poly<R>,
    /// How the road enters: `T` (seed eq. 2, the tyre damper fed by the
    /// road velocity) or `k_t` alone ([`QuarterCar::road_through_tyre_spring`]).
    road: Poly<R>,
    /// Numerator of the suspension dynamic stiffness.
    p: Poly<R>,
    /// Denominator of the suspension dynamic stiffness.
    q: Poly<R>,
    /// `A = m_s s² Q + P`.
    a: Poly<R>,
    /// Characteristic polynomial `Δ`.
    delta: Poly<R>,
}

impl<R: Ring> QuarterCar<R> {
    /// Builds the quarter car from the vehicle (converted into the ring) and
    /// the suspension admittance.
    pub fn with_ring(vehicle: &Vehicle, suspension: &Admittance<R>) -> Self {
        Self::with_masses(
            R::constant(vehicle.sprung_mass),
            R::constant(vehicle.unsprung_mass),
            vehicle,
            suspension,
        )
    }

    /// The same with the masses `ms`, `mu` given in the ring (a payload
    /// interval's mass as a variable), the tyre from `vehicle`.
    pub fn with_masses(ms: R, mu: R, vehicle: &Vehicle, suspension: &Admittance<R>) -> Self {
        let (p, q) = suspension.dynamic_stiffness();
        let kt = R::constant(vehicle.tyre_stiffness);
        let tyre = Poly::new([kt.clone(), R::constant(vehicle.tyre_damping)]);
        let a = &q.scale(&ms).shift(2) + &p;
        let delta = &(&q.scale(&(ms.clone() * &mu)).shift(4)
            + &p.scale(&(ms.clone() + &mu)).shift(2))
            + &(&tyre * &a);
        Self {
            sprung_mass: ms,
            unsprung_mass: mu,
            tyre_stiffness: kt,
            road: tyre.clone(),
            tyre,
            p,
            q,
            a,
            delta,
        }
    }

    /// The other reading of the tyre: its damper acts on the wheel velocity
    /// alone (`c_t ż_u`), so the road enters through the tyre spring only
    /// (`k_t z_r` instead of `(k_t + c_t s) z_r`). `Δ` is unchanged; every
    /// numerator has `k_t` in place of `T(s)`.
    pub fn road_through_tyre_spring(mut self) -> Self {
        self.road = Poly::new([self.tyre_stiffness.clone()]);
        self
    }

    /// The characteristic polynomial `Δ(s)`.
    pub fn characteristic(&self) -> &Poly<R> {
        &self.delta
    }

    /// Transfer function from road displacement to `output`.
    pub fn tf(&self, output: Output) -> Tf<R> {
        Tf::new(self.numerator(output, 0), self.delta.clone())
    }

    /// Transfer function from road displacement to the whole dynamic tyre
    /// force `k_t(z_u − z_r) + c_t(ż_u − ż_r)` (with the road through the
    /// tyre spring only, `c_t ż_u` in place of `c_t(ż_u − ż_r)`): what the
    /// time-domain commands report as `tyre_force` where `c_t > 0`.
    pub fn tyre_force_tf(&self) -> Tf<R> {
        // T z_u − road·z_r = road (T A − Δ)/Δ = −road · s² inner / Δ, with
        // s² inner = m_s m_u s⁴ Q + (m_s + m_u) s² P: the factor s² exact.
        let ms = self.sprung_mass.clone();
        let mu = self.unsprung_mass.clone();
        let inner = &self.q.scale(&(ms.clone() * &mu)).shift(2) + &self.p.scale(&(ms + &mu));
        Tf::new((-&(&self.road * &inner)).shift(2), self.delta.clone())
    }

    /// Transfer function from road displacement to `signal`.
    pub fn signal_tf(&self, signal: Signal) -> Tf<R> {
        match signal {
            Signal::Output(o) => self.tf(o),
            Signal::TyreForce => self.tyre_force_tf(),
        }
    }

    /// Transfer function from road *velocity* to `output` (the white-noise
    /// road model): the displacement transfer function divided by `s`, with
    /// the factor `s` cancelled exactly where the output vanishes at DC.
    pub fn velocity_tf(&self, output: Output) -> Tf<R> {
        match output {
            Output::SprungDisplacement | Output::UnsprungDisplacement => {
                Tf::new(self.numerator(output, 0), self.delta.shift(1))
            }
            _ => Tf::new(self.velocity_numerator(output), self.delta.clone()),
        }
    }

    /// Numerator over `Δ(s)` of `output` per unit road velocity, for the
    /// outputs that vanish at DC (accelerations, travel, tyre load).
    ///
    /// # Panics
    /// For the displacements, whose velocity transfer function has the
    /// extra pole `s = 0` (use [`QuarterCar::velocity_tf`]).
    pub fn velocity_numerator(&self, output: Output) -> Poly<R> {
        assert!(
            !matches!(
                output,
                Output::SprungDisplacement | Output::UnsprungDisplacement
            ),
            "displacements per road velocity have a pole at s = 0"
        );
        self.numerator(output, 1)
    }

    /// Numerator of `output / z_r`, divided by `s^drop` (only for outputs
    /// that carry the explicit factor `s²`: accelerations, travel, tyre load).
    fn numerator(&self, output: Output, drop: usize) -> Poly<R> {
        let s2 = 2 - drop;
        match output {
            Output::SprungDisplacement => &self.road * &self.p,
            Output::UnsprungDisplacement => &self.road * &self.a,
            Output::BodyAcceleration => (&self.road * &self.p).shift(s2),
            Output::UnsprungAcceleration => (&self.road * &self.a).shift(s2),
            Output::SuspensionTravel => (-&(&self.road * &self.q))
                .scale(&self.sprung_mass)
                .shift(s2),
            Output::TyreLoad => {
                // k_t (z_u − z_r) = k_t (road·A − Δ)/Δ = −k_t (s² inner + (T − road) A)/Δ;
                // T − road is 0 or c_t s, so the numerator keeps the factor s^drop.
                let ms = self.sprung_mass.clone();
                let mu = self.unsprung_mass.clone();
                let inner =
                    &self.q.scale(&(ms.clone() * &mu)).shift(2) + &self.p.scale(&(ms + &mu));
                let unexcited = &(&self.tyre - &self.road) * &self.a;
                let total = &inner.shift(2) + &unexcited;
                (-&total).scale(&self.tyre_stiffness).unshift(drop)
            }
        }
    }

    /// `A = m_s s² Q + P`: the wheel-to-body amplitude ratio at a pole `p` is
    /// `P(p)/A(p)` (from the body's equation of motion).
    pub(crate) fn body_polys(&self) -> (&Poly<R>, &Poly<R>) {
        (&self.p, &self.a)
    }
}

impl QuarterCar<f64> {
    /// The numeric quarter car.
    ///
    /// ```
    /// use isd_tf::{ParallelIsd, QuarterCar, Vehicle, Output};
    /// let vehicle = Vehicle { sprung_mass: 118.0, unsprung_mass: 30.0,
    ///                         tyre_stiffness: 2e5, tyre_damping: 0.0 };
    /// let design = ParallelIsd { spring: 1e5, damper: 1e3, inertance: 250.0 };
    /// let car = QuarterCar::new(&vehicle, &design.admittance());
    /// // a static road offset moves the body by the same amount
    /// assert!((car.tf(Output::SprungDisplacement).dc_gain() - 1.0).abs() < 1e-12);
    /// ```
    pub fn new(vehicle: &Vehicle, suspension: &Admittance) -> Self {
        Self::with_ring(vehicle, suspension)
    }
}
