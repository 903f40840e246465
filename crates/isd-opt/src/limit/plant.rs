//! The quarter car with its static spring, seen by the rest of the
//! suspension `Y₂`: the mobility `G` at `Y₂`'s terminals and the maps that
//! make every output affine in `Q = Y₂/(1 + G·Y₂)`.
//!
//! With `T = k_t + c_t s`, `Δ₀ = m_s m_u s⁴ + (m_s + m_u) k_s s² + T (m_s s² + k_s)`
//! and `u` the force of `Y₂` (on the body, its reaction on the wheel), per
//! unit road velocity `w`:
//! `v₀ = m_s s² T/Δ₀ · w` (relative velocity without `Y₂`),
//! `G = s((m_s + m_u) s² + T)/Δ₀`, and each output is `P_zw w + P_zu u` with
//! `P_zu` = `s²(m_u s² + T)/Δ₀` (body acceleration), `−k_t m_s s²/Δ₀` (tyre
//! load) or `((m_s + m_u) s² + T)/Δ₀` (travel).
//!
//! `Q` is parametrised as `Q₀ + N·R`, `R` any stable proper function:
//! `Q₀` is a damper `c₀`'s (`c₀ Δ₀/Δ_c`, `Δ_c = Δ₀ + c₀ s((m_s + m_u) s² + T)`,
//! the spring–damper car's characteristic polynomial; `c₀` the best
//! spring–damper's, so that `R = 0` is it); `N = 1` with a damped tyre,
//! and without one `N = (Δ₀/(m_s m_u B))²` with `B` a stable quartic:
//! `Q − Q₀` then vanishes to second order at the car's undamped modes,
//! which is exactly what internal stability asks of a lossless `G`
//! (`Q(s_p) = 0`, `Q′(s_p) = 1/Res(G, s_p)`, met by `Q₀`).

use super::system::Section;
use isd_tf::{Measure, ParallelIsd, Poly, QuarterCar, Tf, Vehicle, wk_sections};
use num_complex::Complex64;

/// The car, its static spring and the reference damper, with every
/// polynomial the programme and the admittance need.
#[derive(Clone, Debug)]
pub(crate) struct Plant {
    pub vehicle: Vehicle,
    /// Static stiffness `k_s` (N/m).
    pub static_stiffness: f64,
    /// The reference damper `c₀` (N·s/m): `R = 0` is the spring–damper.
    pub damper: f64,
    /// Time scale `ω_s` (rad/s): the geometric mean of the undamped modes.
    pub scale: f64,
    delta: Poly,
    damped: Poly,
    mobility: Poly,
    /// `m_s m_u B` (pinned) or `Δ₀`: the denominators of `N`'s factors.
    factor: Poly,
    /// No tyre damping: `Re G = 0` exactly.
    lossless: bool,
    /// `N ≠ 1`: `Q − Q₀` vanishes at the modes.
    pinned: bool,
}

impl Plant {
    /// The plant of `vehicle` on the static spring `k_s`, `R = 0` being the
    /// damper `damper` (N·s/m, > 0).
    pub(crate) fn new(vehicle: &Vehicle, static_stiffness: f64, damper: f64) -> Plant {
        let Vehicle {
            sprung_mass: ms,
            unsprung_mass: mu,
            tyre_stiffness: kt,
            tyre_damping: ct,
        } = *vehicle;
        let ks = static_stiffness;
        let tyre = Poly::new([kt, ct]);
        let delta = &(&Poly::new([0.0, 0.0, 0.0, 0.0, ms * mu])
            + &Poly::new([0.0, 0.0, (ms + mu) * ks]))
            + &(&tyre * &Poly::new([ks, 0.0, ms]));
        let mobility = (&Poly::new([0.0, 0.0, ms + mu]) + &tyre).shift(1);
        let scale = (kt * ks / (ms * mu)).powf(0.25);
        let damped = &delta + &mobility.scale(&damper);
        let lossless = ct == 0.0;
        let pinned = lossless || lightly_damped(&delta);
        let factor = if pinned {
            let (w1, w2) = modes(vehicle, ks);
            let z = std::f64::consts::FRAC_1_SQRT_2;
            let quad = |w: f64| Poly::new([w * w, 2.0 * z * w, 1.0]);
            (&quad(w1) * &quad(w2)).scale(&(ms * mu))
        } else {
            delta.clone()
        };
        Plant {
            vehicle: *vehicle,
            static_stiffness,
            damper,
            scale,
            delta,
            damped,
            mobility,
            factor,
            lossless,
            pinned,
        }
    }

    /// `P_zu`'s numerator over `Δ₀` for the output of `measure`.
    fn force_numerator(&self, measure: Measure) -> Poly {
        let Vehicle {
            sprung_mass: ms,
            unsprung_mass: mu,
            tyre_stiffness: kt,
            tyre_damping: ct,
        } = self.vehicle;
        match measure {
            Measure::Comfort | Measure::ComfortIso2631 => Poly::new([0.0, 0.0, kt, ct, mu]),
            Measure::TyreLoad => Poly::new([0.0, 0.0, -kt * ms]),
            Measure::Travel => Poly::new([kt, ct, ms + mu]),
        }
    }

    /// `v₀`'s numerator over `Δ₀` per road velocity: `m_s s² T`.
    fn road_numerator(&self) -> Poly {
        let v = &self.vehicle;
        Poly::new([
            0.0,
            0.0,
            v.sprung_mass * v.tyre_stiffness,
            v.sprung_mass * v.tyre_damping,
        ])
    }

    /// The spring–damper car's transfer function of `measure`'s output from
    /// road velocity (isd's own closed form, unweighted).
    fn reference_tf(&self, measure: Measure) -> Tf {
        let design = ParallelIsd {
            spring: self.static_stiffness,
            damper: self.damper,
            inertance: 0.0,
        };
        QuarterCar::new(&self.vehicle, &design.admittance()).velocity_tf(measure.output())
    }

    /// The sections of `measure` in scaled time: its weighting (applied to
    /// the road, which commutes), the spring–damper's output `T₀`, and
    /// `P_zu·P_yw·N` (the map from `R` to the output), as two cascades.
    pub(crate) fn measure_sections(&self, measure: Measure) -> MeasureSections {
        let s = self.scale;
        let weighting = match measure {
            Measure::ComfortIso2631 => wk_sections()
                .iter()
                .map(|t| Section::new(&t.num, &t.den, s))
                .collect(),
            _ => Vec::new(),
        };
        let reference = self.reference_tf(measure);
        MeasureSections {
            weighting,
            reference: vec![Section::new(&reference.num, &reference.den, s)],
            response: vec![
                Section::new(&self.force_numerator(measure), &self.factor, s),
                Section::new(&self.road_numerator(), &self.factor, s),
            ],
        }
    }

    /// The sections giving `K₁ = N Δ_c/Δ₀` and `K₂ = G K₁` from `R`'s output:
    /// `K₁ = F·S₁`, `K₂ = F·S₂` with `F = Δ_c/D` first (`Y₂ = (c₀ + K₁ R)/(1 − K₂ R)`).
    /// `S₁` is `None` where it is 1 (not pinned).
    pub(crate) fn admittance_sections(&self) -> (Section, Option<Section>, Section) {
        let s = self.scale;
        let first = Section::new(&self.damped, &self.factor, s);
        let one = self
            .pinned
            .then(|| Section::new(&self.delta, &self.factor, s));
        (first, one, Section::new(&self.mobility, &self.factor, s))
    }

    /// `Q₀(jω)`, `N(jω)` and `G(jω)` at `ω` (rad/s); `ω = ∞` gives the
    /// limits (`c₀`, 1, 0).
    pub(crate) fn at(&self, omega: f64) -> (Complex64, Complex64, Complex64) {
        if omega.is_infinite() {
            return (
                Complex64::new(self.damper, 0.0),
                Complex64::new(1.0, 0.0),
                Complex64::new(0.0, 0.0),
            );
        }
        let delta = self.delta.eval_jw(omega);
        let damped = self.damped.eval_jw(omega);
        let q0 = delta * self.damper / damped;
        let n = if self.pinned {
            let r = delta / self.factor.eval_jw(omega);
            r * r
        } else {
            Complex64::new(1.0, 0.0)
        };
        let mut g = self.mobility.eval_jw(omega) / delta;
        if self.lossless {
            // Δ₀(jω) is real and the numerator imaginary: Re G = 0 exactly.
            g.re = 0.0;
        }
        (q0, n, g)
    }

    /// `Q₀(s)`, `N(s)` and `G(s)` at a point `s` of the open right
    /// half-plane.
    pub(crate) fn at_point(&self, s: Complex64) -> (Complex64, Complex64, Complex64) {
        let delta = self.delta.eval_complex(s);
        let q0 = delta * self.damper / self.damped.eval_complex(s);
        let n = if self.pinned {
            let r = delta / self.factor.eval_complex(s);
            r * r
        } else {
            Complex64::new(1.0, 0.0)
        };
        (q0, n, self.mobility.eval_complex(s) / delta)
    }

    /// `measure`'s output as `A + B·R` at `ω` (rad/s, either sign): `A` the
    /// spring–damper's, `B = P_zu·P_yw·N`, both weighted (Wk for ISO 2631
    /// comfort), unscaled. Its polynomials are built once, here.
    pub(crate) fn affine(&self, measure: Measure) -> impl Fn(f64) -> (Complex64, Complex64) + '_ {
        let weight: Vec<Tf> = match measure {
            Measure::ComfortIso2631 => wk_sections().to_vec(),
            _ => Vec::new(),
        };
        let reference = self.reference_tf(measure);
        let (force, road) = (self.force_numerator(measure), self.road_numerator());
        move |omega| {
            let w: Complex64 = weight.iter().map(|t| t.eval_jw(omega)).product();
            let factor = self.factor.eval_jw(omega);
            let b = force.eval_jw(omega) * road.eval_jw(omega) / (factor * factor);
            (w * reference.eval_jw(omega), w * b)
        }
    }

    /// The factor of `B` (of [`Plant::affine`]) with zeros off `s = 0` on or
    /// near the imaginary axis when the tyre is undamped or all but: the
    /// wheel's `m_u s² + c_t s + k_t` in body acceleration, the car's
    /// `(m_s + m_u) s² + c_t s + k_t` in travel; 1 otherwise.
    pub(crate) fn axis_factor(&self, measure: Measure) -> Poly {
        let v = &self.vehicle;
        match (self.pinned, measure) {
            (false, _) | (true, Measure::TyreLoad) => Poly::new([1.0]),
            (true, Measure::Comfort | Measure::ComfortIso2631) => {
                Poly::new([v.tyre_stiffness, v.tyre_damping, v.unsprung_mass])
            }
            (true, Measure::Travel) => Poly::new([
                v.tyre_stiffness,
                v.tyre_damping,
                v.sprung_mass + v.unsprung_mass,
            ]),
        }
    }

    /// The undamped natural frequencies of the car on its static spring
    /// (rad/s), low and high.
    pub(crate) fn modes(&self) -> (f64, f64) {
        modes(&self.vehicle, self.static_stiffness)
    }
}

/// Whether a mode of `Δ₀` has a damping ratio below 10⁻³: the tyre's
/// damping alone, too light for `Q` to be left free at the modes (the
/// programme cannot tell its cones from the interpolation the modes all but
/// ask). `Q − Q₀` is then made to vanish there as without tyre damping: a
/// restriction, so what is found is still achievable.
fn lightly_damped(delta: &Poly) -> bool {
    delta
        .roots()
        .is_none_or(|roots| roots.iter().any(|r| -r.re < 1e-3 * r.norm()))
}

/// The undamped natural frequencies (rad/s) of `vehicle` on the spring
/// `ks`: `Δ₀/(m_s m_u) = s⁴ + p s² + q` has the roots `±jω₁, ±jω₂`.
fn modes(vehicle: &Vehicle, ks: f64) -> (f64, f64) {
    let (ms, mu, kt) = (
        vehicle.sprung_mass,
        vehicle.unsprung_mass,
        vehicle.tyre_stiffness,
    );
    let (p, q) = (((ms + mu) * ks + kt * ms) / (ms * mu), kt * ks / (ms * mu));
    let root = (p * p - 4.0 * q).max(0.0).sqrt();
    (((p - root) / 2.0).sqrt(), ((p + root) / 2.0).sqrt())
}

/// One measure's cascades ([`Plant::measure_sections`]).
pub(crate) struct MeasureSections {
    /// Applied to the road first (Wk for ISO 2631 comfort).
    pub weighting: Vec<Section>,
    /// The spring–damper's output.
    pub reference: Vec<Section>,
    /// `P_zu·P_yw·N`.
    pub response: Vec<Section>,
}
