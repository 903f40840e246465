//! The standards a ride engineer rates with: the ISO 2631-1 frequency
//! weighting Wk for vertical whole-body vibration, as an exact rational
//! filter, and the ISO 8608 road classes, converted to the white-velocity
//! road of [`Road`].

use crate::h2::Road;
use crate::poly::Poly;
use crate::tf::Tf;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// ISO 2631-1 (parameters of ISO 8041) weighting Wk as `H_h·H_l·H_t·H_s`:
///
/// - band limiting, 2nd-order Butterworth high pass at `f₁ = 0.4 Hz` and low
///   pass at `f₂ = 100 Hz` (`Q = 1/√2`);
/// - acceleration–velocity transition
///   `H_t = (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²)`, `f₃ = f₄ = 12.5 Hz`, `Q₄ = 0.63`;
/// - upward step `H_s = (s² + sω₅/Q₅ + ω₅²) / (s² + sω₆/Q₆ + ω₆²)`,
///   `f₅ = 2.37 Hz`, `f₆ = 3.35 Hz`, `Q₅ = Q₆ = 0.91`.
///
/// Numerator degree 5, denominator degree 8: the weighted body
/// acceleration falls as `s⁻³`, so its r.m.s. on a white-velocity road is
/// finite even where the unweighted one is not.
///
/// ```
/// let wk = isd_tf::wk();
/// let gain_1hz = wk.eval_jw(2.0 * std::f64::consts::PI).norm();
/// assert!((gain_1hz - 0.482).abs() < 1e-3); // ISO 2631-1, Table 3
/// ```
pub fn wk() -> Tf {
    let [high, low, transition, step] = wk_sections();
    [low, transition, step]
        .into_iter()
        .fold(high, |acc, h| acc.series(&h))
}

/// The four sections of [`wk`], each of degree 2: high pass, low pass,
/// transition and step, whose product is `wk()` (a cascade of them is a
/// well-conditioned realisation).
pub fn wk_sections() -> [Tf; 4] {
    let w = |f: f64| 2.0 * PI * f;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let (q1, q4, q5, q6) = (FRAC_1_SQRT_2, 0.63, 0.91, 0.91);
    // Ascending coefficients.
    let quadratic = |w: f64, q: f64| Poly::new([w * w, w / q, 1.0]);
    let high = Tf::new(Poly::new([0.0, 0.0, 1.0]), quadratic(w1, q1));
    let low = Tf::new(Poly::new([w2 * w2]), quadratic(w2, q1));
    let transition = Tf::new(
        Poly::new([1.0, 1.0 / w3]),
        Poly::new([1.0, 1.0 / (q4 * w4), 1.0 / (w4 * w4)]),
    );
    let step = Tf::new(quadratic(w5, q5), quadratic(w6, q6));
    [high, low, transition, step]
}

impl Tf {
    /// `self·other`: the two in series (python-control's `series`).
    pub fn series(&self, other: &Tf) -> Tf {
        Tf::new(&self.num * &other.num, &self.den * &other.den)
    }
}

/// An ISO 8608 road class, A (best) to H.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadClass {
    /// `G_d(n₀) = 16·10⁻⁶ m³`.
    A,
    /// `64·10⁻⁶ m³`.
    B,
    /// `256·10⁻⁶ m³`.
    C,
    /// `1024·10⁻⁶ m³`.
    D,
    /// `4096·10⁻⁶ m³`.
    E,
    /// `16384·10⁻⁶ m³`.
    F,
    /// `65536·10⁻⁶ m³`.
    G,
    /// `262144·10⁻⁶ m³`.
    H,
}

/// ISO 8608's reference spatial frequency `n₀` (cycle/m).
pub const ISO8608_N0: f64 = 0.1;

impl RoadClass {
    /// Every class, best first.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// The class's letter, "A" … "H".
    pub fn letter(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }

    /// The class's geometric-mean displacement PSD at `n₀`, `G_d(n₀)`
    /// (m³ = m²/(cycle/m)), one-sided: `16·4ᵏ·10⁻⁶` for class `k = 0 (A) … 7 (H)`.
    pub fn displacement_psd(self) -> f64 {
        let k = RoadClass::ALL
            .iter()
            .position(|c| *c == self)
            .expect("listed") as i32;
        16e-6 * 4f64.powi(k)
    }

    /// The white-velocity road of this class at `speed` (m/s).
    ///
    /// ISO 8608 gives the one-sided displacement PSD
    /// `G_d(n) = G_d(n₀)·(n/n₀)⁻²`; [`Road`]'s roughness `κ` is that of the
    /// two-sided spectrum `κ/n²` (Smith & Wang's convention, so that
    /// r.m.s. = `2π√(κV)·‖T‖₂`). Equating the one-sided spectra,
    /// `2κ/n² = G_d(n₀)·n₀²/n²`, gives `κ = G_d(n₀)·n₀²/2`.
    pub fn road(self, speed: f64) -> Road {
        Road {
            roughness: self.displacement_psd() * ISO8608_N0 * ISO8608_N0 / 2.0,
            speed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1:1997 Table 3, Wk (×1000) at the nominal one-third-octave
    /// band frequencies 0.1–100 Hz (the table's values are at the nominal
    /// frequencies: at 0.16 Hz it gives 79.0, the exact filter 79.0; at
    /// 10^(-0.8) = 0.158 Hz the filter gives 77.6).
    const TABLE3: [(f64, f64); 31] = [
        (0.1, 31.2),
        (0.125, 48.6),
        (0.16, 79.0),
        (0.2, 121.0),
        (0.25, 182.0),
        (0.315, 263.0),
        (0.4, 352.0),
        (0.5, 418.0),
        (0.63, 459.0),
        (0.8, 477.0),
        (1.0, 482.0),
        (1.25, 484.0),
        (1.6, 494.0),
        (2.0, 531.0),
        (2.5, 631.0),
        (3.15, 804.0),
        (4.0, 967.0),
        (5.0, 1039.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (10.0, 988.0),
        (12.5, 902.0),
        (16.0, 768.0),
        (20.0, 636.0),
        (25.0, 513.0),
        (31.5, 405.0),
        (40.0, 314.0),
        (50.0, 246.0),
        (63.0, 186.0),
        (80.0, 132.0),
        (100.0, 88.7),
    ];

    #[test]
    fn wk_reproduces_the_standard_table() {
        let wk = wk();
        for (f, table) in TABLE3 {
            let gain = wk.eval_jw(2.0 * PI * f).norm();
            assert!(
                (gain - table / 1000.0).abs() <= 1e-3,
                "{f} Hz: {gain} against {}",
                table / 1000.0
            );
        }
        assert_eq!(wk.num.degree(), Some(5));
        assert_eq!(wk.den.degree(), Some(8));
    }

    #[test]
    fn iso8608_conversion_preserves_the_velocity_spectrum() {
        // A first-order filter 1/(τs + 1) on road velocity: the r.m.s. from
        // the white-velocity model equals the integral of ISO's one-sided
        // velocity PSD G_v(f) = (2πf)²·G_d(f/V)/V = 4π²·G_d(n₀)·n₀²·V times |H|².
        let (tau, speed) = (0.05, 20.0);
        for class in RoadClass::ALL {
            let road = class.road(speed);
            let model = road
                .rms(&Tf::new(Poly::new([1.0]), Poly::new([1.0, tau])))
                .unwrap();
            let gv = 4.0 * PI * PI * class.displacement_psd() * ISO8608_N0 * ISO8608_N0 * speed;
            // ∫₀^∞ df / (1 + (2πfτ)²) = 1/(4τ)
            let iso = (gv / (4.0 * tau)).sqrt();
            assert!(
                (model / iso - 1.0).abs() < 1e-12,
                "{class:?}: {model} vs {iso}"
            );
        }
        assert!((RoadClass::B.road(25.0).roughness - 3.2e-7).abs() < 1e-20);
    }
}
