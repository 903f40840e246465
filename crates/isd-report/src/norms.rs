//! `isd norms`: r.m.s. comfort, tyre load and travel on the spec's road.

use crate::DesignInfo;
use isd_spec::Model;
use isd_tf::{ILL_CONDITIONED, Measure, Unbounded};
use serde::Serialize;

/// The `isd norms --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormsDoc {
    /// Spec name.
    pub spec: String,
    /// Road roughness κ (m³/cycle).
    pub road_roughness: f64,
    /// Road speed V (m/s).
    pub road_speed: f64,
    /// One entry per design, in spec order.
    pub designs: Vec<NormsDesign>,
    /// Why a measure is `null`, one line per case.
    pub warnings: Vec<String>,
}

/// The measures of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormsDesign {
    /// The design.
    #[serde(flatten)]
    pub design: DesignInfo,
    /// r.m.s. body acceleration (m/s²); `null` when unbounded.
    pub comfort: Option<f64>,
    /// r.m.s. dynamic tyre load k_t(z_u − z_r) (N); `null` when unbounded.
    pub tyre_load: Option<f64>,
    /// r.m.s. suspension travel (m); `null` when unbounded.
    pub travel: Option<f64>,
    /// r.m.s. of the ISO 2631-1 Wk-weighted body acceleration (m/s²), same
    /// road as comfort; finite where comfort is not (tyre damping and an
    /// inerter); `null` only for an unstable design.
    pub comfort_iso2631: Option<f64>,
}

/// What to do about an unbounded measure.
fn advice(measure: Measure, why: Unbounded) -> &'static str {
    match (measure, why) {
        (Measure::Comfort, Unbounded::DirectFeedthrough) => {
            " (tyre damping fed by the road velocity and an inerter together pass white road velocity straight to the body acceleration; with tyre_damping = 0 the measure is finite)"
        }
        _ => "",
    }
}

/// Computes the `norms` document.
pub fn norms(model: &Model) -> NormsDoc {
    let mut warnings = Vec::new();
    let designs = model
        .quarter_cars()
        .map(|(d, car)| {
            let m = car.rms_measures(&model.road);
            if let Some(k) = car.h2_condition_number().filter(|k| k * f64::EPSILON > ILL_CONDITIONED) {
                warnings.push(format!(
                    "design {:?}: the r.m.s. measures are ill-conditioned (condition number {k:.1e}): expect a relative error up to {:.0e}",
                    d.name,
                    k * f64::EPSILON
                ));
            }
            let mut value = |measure: Measure| match m.get(measure) {
                Ok(v) => Some(v),
                Err(why) => {
                    warnings.push(format!(
                        "design {:?}: {} is unbounded: {why}{}",
                        d.name,
                        measure.name(),
                        advice(measure, why)
                    ));
                    None
                }
            };
            let (comfort, tyre_load, travel) =
                (value(Measure::Comfort), value(Measure::TyreLoad), value(Measure::Travel));
            let comfort_iso2631 = match car.comfort_iso2631(&model.road) {
                Ok(v) => Some(v),
                Err(why) => {
                    warnings.push(format!("design {:?}: comfort_iso2631 is unbounded: {why}", d.name));
                    None
                }
            };
            NormsDesign {
                design: DesignInfo::of(d),
                comfort,
                tyre_load,
                travel,
                comfort_iso2631,
            }
        })
        .collect();
    NormsDoc {
        spec: model.name.clone(),
        road_roughness: model.road.roughness,
        road_speed: model.road.speed,
        designs,
        warnings,
    }
}

impl NormsDoc {
    /// A table for people.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: r.m.s. responses on a white-velocity road, κ = {:e} m³/cycle, V = {} m/s\n\n",
            self.spec, self.road_roughness, self.road_speed
        );
        s += &format!(
            "{:<20} {:>14} {:>16} {:>14} {:>12} {:>18}\n",
            "design",
            "inertance kg",
            "comfort m/s²",
            "tyre_load N",
            "travel mm",
            "ISO 2631 Wk m/s²"
        );
        let f = |v: Option<f64>, scale: f64, prec: usize| match v {
            Some(v) => format!("{:.*}", prec, v * scale),
            None => "unbounded".into(),
        };
        for d in &self.designs {
            s += &format!(
                "{:<20} {:>14.3} {:>16} {:>14} {:>12} {:>18}\n",
                d.design.name,
                d.design.inertance,
                f(d.comfort, 1.0, 5),
                f(d.tyre_load, 1.0, 3),
                f(d.travel, 1e3, 4),
                f(d.comfort_iso2631, 1.0, 5)
            );
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}");
        }
        s.trim_end().to_string() + "\n"
    }
}
