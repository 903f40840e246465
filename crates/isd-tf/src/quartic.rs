//! The seed layout's three r.m.s. measures straight from its parameters:
//! the quarter car with a parallel spring–damper–inerter has a quartic
//! `Δ(s)` whose coefficients are explicit, and the H2 norm over a quartic
//! has a closed form (Cramer's rule on the 4 × 4 system of [`crate::h2`]).
//! Straight-line arithmetic on the stack: the fast path for one design.

use crate::h2::{Road, Unbounded, pow2_root};
use crate::measures::RmsMeasures;
use crate::network::ParallelIsd;
use crate::quarter_car::{QuarterCar, Vehicle};

/// A stable quartic denominator `A`, as the weights that turn a numerator's
/// even products into its squared H2 norm: `‖B/A‖₂² = Σ Wᵢ eᵢ(B)` with
/// `e₀ = b₀²`, `e₁ = b₁² − 2b₀b₂`, `e₂ = b₂² − 2b₁b₃`, `e₃ = b₃²`.
///
/// The weights are formed on the frequency-scaled, monic `A` (`s = ω₀σ`,
/// ω₀ a power of two balancing `a₀` and `a₄`), where the products are of
/// order one; scaling the numerator the same way multiplies `eᵢ` by
/// `(ω₀ⁱ/lead)²`, which is folded into `Wᵢ` once.
struct Quartic {
    weights: [f64; 4],
}

impl Quartic {
    /// Checks `A` (ascending, `a₄ > 0`): no pole at the origin, and Hurwitz —
    /// for a quartic, all coefficients positive and the Hurwitz minor
    /// `H₃ = a₁a₂a₃ − a₀a₃² − a₁²a₄ > 0` (Liénard–Chipart).
    fn new(a: [f64; 5]) -> Result<Self, Unbounded> {
        if a[0] == 0.0 {
            return Err(Unbounded::PoleAtOrigin);
        }
        let w0 = pow2_root(a[0] / a[4], 4);
        let inv_lead = 1.0 / (a[4] * (w0 * w0) * (w0 * w0));
        // σᵢ = ω₀ⁱ / lead, exact up to the one rounding of the reciprocal.
        let sigma = [
            inv_lead,
            inv_lead * w0,
            inv_lead * (w0 * w0),
            inv_lead * (w0 * w0) * w0,
        ];
        let [a0, a1, a2, a3] = [0, 1, 2, 3].map(|i| a[i] * sigma[i]);
        let h3 = a1 * a2 * a3 - a0 * a3 * a3 - a1 * a1;
        if !(a0 > 0.0 && a1 > 0.0 && a2 > 0.0 && a3 > 0.0 && h3 > 0.0) {
            return Err(Unbounded::NotAsymptoticallyStable);
        }
        let d = 0.5 * w0 / (a0 * h3);
        let scaled = [a2 * a3 - a1, a0 * a3, a0 * a1, a0 * (a1 * a2 - a0 * a3)];
        Ok(Self {
            weights: [0, 1, 2, 3].map(|i| scaled[i] * d * sigma[i] * sigma[i]),
        })
    }

    /// `‖B/A‖₂²` for `B` of degree at most 3 (ascending); `None` when the
    /// arithmetic left the floating-point range or rounding made it
    /// negative (a pole pair at the edge of stability), for the general
    /// path to decide.
    fn norm_squared(&self, b: [f64; 4]) -> Option<f64> {
        let [b0, b1, b2, b3] = b;
        let e = [
            b0 * b0,
            b1 * b1 - 2.0 * b0 * b2,
            b2 * b2 - 2.0 * b1 * b3,
            b3 * b3,
        ];
        let h2 = (0..4).map(|i| self.weights[i] * e[i]).sum::<f64>();
        (h2.is_finite() && h2 >= 0.0).then_some(h2)
    }
}

impl ParallelIsd {
    /// Smith & Wang's three r.m.s. measures of this design on `vehicle` and
    /// `road` — the values of [`QuarterCar::rms_measures`](crate::QuarterCar::rms_measures)
    /// for [`ParallelIsd::admittance`], with the tyre damper fed by the road
    /// (seed eq. 2) — from explicit coefficients and the quartic H2 closed
    /// form: no polynomial algebra, no factorisation, nothing allocated.
    ///
    /// ```
    /// use isd_tf::{ParallelIsd, QuarterCar, Road, Vehicle};
    /// let v = Vehicle { sprung_mass: 250.0, unsprung_mass: 35.0, tyre_stiffness: 150e3, tyre_damping: 0.0 };
    /// let d = ParallelIsd { spring: 50e3, damper: 3e3, inertance: 100.0 };
    /// let fast = d.rms_measures(&v, &Road::SMITH_WANG);
    /// let general = QuarterCar::new(&v, &d.admittance()).rms_measures(&Road::SMITH_WANG);
    /// assert!((fast.comfort.unwrap() / general.comfort.unwrap() - 1.0).abs() < 1e-12);
    /// ```
    pub fn rms_measures(&self, vehicle: &Vehicle, road: &Road) -> RmsMeasures {
        let Vehicle {
            sprung_mass: ms,
            unsprung_mass: mu,
            tyre_stiffness: kt,
            tyre_damping: ct,
        } = *vehicle;
        let ParallelIsd {
            spring: k,
            damper: c,
            inertance: b,
        } = *self;
        let m = ms + mu;
        // Δ = m_s m_u s⁴ + (m_s + m_u) s² P + T·(m_s s² + P), P = k + cs + bs², T = k_t + c_t s.
        let delta = [
            kt * k,
            kt * c + ct * k,
            m * k + kt * (b + ms) + ct * c,
            m * c + ct * (b + ms),
            ms * mu + m * b,
        ];
        // Not a physical vehicle (a mass or inertance of the wrong sign),
        // or arithmetic out of range: the general path decides.
        let general = || QuarterCar::new(vehicle, &self.admittance()).rms_measures(road);
        if delta[4].is_nan() || delta[4] <= 0.0 {
            return general();
        }
        let quartic = match Quartic::new(delta) {
            Ok(q) => q,
            Err(e) => {
                return RmsMeasures {
                    comfort: Err(e),
                    tyre_load: Err(e),
                    travel: Err(e),
                };
            }
        };
        let factor = road.rms_factor();
        let rms = |num: [f64; 4]| quartic.norm_squared(num).map(|h2| Ok(factor * h2.sqrt()));
        // Per unit road velocity: s·T·P (of degree 4, direct feedthrough,
        // with both tyre damping and inerter), −k_t s (m_s m_u s² + (m_s + m_u) P)
        // and −m_s s·T.
        let comfort = if ct * b != 0.0 {
            Some(Err(Unbounded::DirectFeedthrough))
        } else {
            rms([0.0, kt * k, kt * c + ct * k, kt * b + ct * c])
        };
        let tyre_load = rms([0.0, -kt * m * k, -kt * m * c, -kt * (ms * mu + m * b)]);
        let travel = rms([0.0, -ms * kt, -ms * ct, 0.0]);
        match (comfort, tyre_load, travel) {
            (Some(comfort), Some(tyre_load), Some(travel)) => RmsMeasures {
                comfort,
                tyre_load,
                travel,
            },
            _ => general(),
        }
    }
}
