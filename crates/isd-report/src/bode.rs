//! `isd bode`: frequency response per unit road displacement.

use isd_spec::Model;
use isd_tf::{BodePoint, Output};
use serde::Serialize;
use std::f64::consts::TAU;

/// The frequencies to evaluate at (Hz).
#[derive(Debug, Clone, PartialEq)]
pub enum FrequencyGrid {
    /// Exactly these.
    List(Vec<f64>),
    /// `points` log-spaced from `fmin` to `fmax`, both included.
    Log {
        /// Lowest frequency (Hz).
        fmin: f64,
        /// Highest frequency (Hz).
        fmax: f64,
        /// Number of points (≥ 2).
        points: usize,
    },
}

impl FrequencyGrid {
    /// The frequencies (Hz).
    pub fn frequencies(&self) -> Vec<f64> {
        match self {
            FrequencyGrid::List(f) => f.clone(),
            FrequencyGrid::Log { fmin, fmax, points } => {
                let (a, b) = (fmin.ln(), fmax.ln());
                (0..*points)
                    .map(|i| (a + (b - a) * i as f64 / (*points - 1) as f64).exp())
                    .collect()
            }
        }
    }
}

/// Magnitude and phase of one output at every frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Response {
    /// 20 log₁₀ |H| (dB re 1 unit of output per metre of road).
    pub magnitude_db: Vec<Option<f64>>,
    /// arg H (degrees, in (−180, 180]).
    pub phase_deg: Vec<Option<f64>>,
}

/// The frequency response of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeDesign {
    /// Design name.
    pub name: String,
    /// Inertance (kg).
    pub inertance: f64,
    /// The frequencies (Hz).
    pub frequency_hz: Vec<f64>,
    /// Body acceleration per road displacement ((m/s²)/m).
    pub body_acceleration: Response,
    /// Suspension travel per road displacement (m/m).
    pub suspension_travel: Response,
    /// Dynamic tyre load per road displacement (N/m).
    pub tyre_load: Response,
}

/// The `isd bode --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeDoc {
    /// Spec name.
    pub spec: String,
    /// One entry per design, in spec order.
    pub designs: Vec<BodeDesign>,
    /// Where a value is `null` (a transmission zero exactly on a grid
    /// frequency: −∞ dB, undefined phase).
    pub warnings: Vec<crate::Warning>,
}

/// The outputs `bode` reports, in column order.
const OUTPUTS: [Output; 3] = [
    Output::BodyAcceleration,
    Output::SuspensionTravel,
    Output::TyreLoad,
];

/// Computes the `bode` document.
pub fn bode(model: &Model, grid: &FrequencyGrid) -> BodeDoc {
    let freqs = grid.frequencies();
    let mut warnings = Vec::new();
    let designs = model
        .quarter_cars()
        .map(|(d, car)| {
            let [body, travel, tyre] = OUTPUTS.map(|o| {
                let tf = car.tf(o);
                let mut r = Response {
                    magnitude_db: Vec::with_capacity(freqs.len()),
                    phase_deg: Vec::with_capacity(freqs.len()),
                };
                for &f in &freqs {
                    let p = BodePoint::from_gain(tf.eval_jw(TAU * f));
                    if !p.magnitude_db.is_finite() {
                        warnings.push(crate::Warning::about(&d.name, format!("{} has a transmission zero at {f} Hz: magnitude and phase are null there",
                            o.name()
                        )));
                    }
                    let finite = p.magnitude_db.is_finite();
                    r.magnitude_db.push(finite.then_some(p.magnitude_db));
                    r.phase_deg.push(finite.then_some(p.phase_deg));
                }
                r
            });
            BodeDesign {
                name: d.name.clone(),
                inertance: d.suspension.inertance(),
                frequency_hz: freqs.clone(),
                body_acceleration: body,
                suspension_travel: travel,
                tyre_load: tyre,
            }
        })
        .collect();
    BodeDoc {
        spec: model.name.clone(),
        designs,
        warnings,
    }
}

impl BodeDoc {
    /// One row per design and frequency.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "design,frequency_hz,body_acceleration_magnitude_db,body_acceleration_phase_deg,suspension_travel_magnitude_db,suspension_travel_phase_deg,tyre_load_magnitude_db,tyre_load_phase_deg\n",
        );
        for d in &self.designs {
            for (i, f) in d.frequency_hz.iter().enumerate() {
                let r = [&d.body_acceleration, &d.suspension_travel, &d.tyre_load];
                s += &format!("{},{f}", csv_field(&d.name));
                for x in r {
                    s += &format!(",{},{}", cell(x.magnitude_db[i]), cell(x.phase_deg[i]));
                }
                s.push('\n');
            }
        }
        s
    }

    /// A table for people.
    pub fn to_text(&self) -> String {
        let mut s = format!("{}: gain per unit road displacement\n", self.spec);
        for d in &self.designs {
            s += &format!(
                "\n{} (inertance {:.3} kg)\n{:>12} {:>22} {:>22} {:>22}\n",
                d.name,
                d.inertance,
                "f Hz",
                "body accel dB / deg",
                "travel dB / deg",
                "tyre load dB / deg"
            );
            for (i, f) in d.frequency_hz.iter().enumerate() {
                s += &format!("{f:>12.4}");
                for x in [&d.body_acceleration, &d.suspension_travel, &d.tyre_load] {
                    match (x.magnitude_db[i], x.phase_deg[i]) {
                        (Some(m), Some(p)) => s += &format!(" {m:>12.3} {p:>9.2}"),
                        _ => s += &format!(" {:>12} {:>9}", "-inf", "-"),
                    }
                }
                s.push('\n');
            }
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}\n");
        }
        s
    }
}

/// An empty CSV cell for a missing value.
fn cell(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// Quotes a CSV field when it needs it (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
