//! `isd norms`: r.m.s. comfort, tyre load and travel on the spec's road
//! (optionally within a frequency band), ISO 2631-1 comfort, and the H∞
//! peak of every output.

use crate::DesignInfo;
use isd_spec::Model;
use isd_tf::{ILL_CONDITIONED, Measure, Output, Unbounded, hinf_peak};
use serde::Serialize;
use std::collections::BTreeMap;

/// The `isd norms --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormsDoc {
    /// Spec name.
    pub spec: String,
    /// Road roughness κ (m³/cycle).
    pub road_roughness: f64,
    /// Road speed V (m/s).
    pub road_speed: f64,
    /// `[fmin, fmax]` (Hz) when the r.m.s. measures count only that band.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<[f64; 2]>,
    /// One entry per design, in spec order.
    pub designs: Vec<NormsDesign>,
    /// Why a measure is `null`, or how few of its digits are right, one
    /// line per case.
    pub warnings: Vec<crate::Warning>,
}

/// The measures of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormsDesign {
    /// The design.
    #[serde(flatten)]
    pub design: DesignInfo,
    /// r.m.s. body acceleration (m/s²); `null` when unbounded, or when no
    /// digit of it can be computed in double precision (a warning says which).
    pub comfort: Option<f64>,
    /// r.m.s. dynamic tyre load k_t(z_u − z_r) (N); `null` as for comfort.
    pub tyre_load: Option<f64>,
    /// r.m.s. suspension travel (m); `null` as for comfort.
    pub travel: Option<f64>,
    /// r.m.s. of the ISO 2631-1 Wk-weighted body acceleration (m/s²), same
    /// road as comfort; finite where comfort is not (tyre damping and an
    /// inerter); `null` for an unstable design (or as for comfort).
    pub comfort_iso2631: Option<f64>,
    /// H∞ peak of each output per unit road displacement, by output name.
    pub hinf: BTreeMap<&'static str, HinfDoc>,
    /// The measures that are `null` because they are infinite (not merely
    /// not computed), for documents built on this one.
    #[serde(skip)]
    pub unbounded: Vec<Measure>,
}

/// The largest gain of one output over frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HinfDoc {
    /// `sup |T(jω)|` per metre of road (m/m, m/s² per m, N/m); `null` when unbounded.
    pub gain: Option<f64>,
    /// Where (Hz); `null` when unbounded or approached only as f → ∞.
    pub frequency_hz: Option<f64>,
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

/// Computes the `norms` document; with `band = Some((fmin, fmax))` (Hz)
/// the r.m.s. measures count only that band (and are then finite for a
/// biproper transfer function too).
pub fn norms(model: &Model, band: Option<(f64, f64)>) -> NormsDoc {
    let mut warnings = Vec::new();
    let road = model.road;
    let designs = model
        .quarter_cars()
        .map(|(d, car)| {
            let mut unbounded = Vec::new();
            let mut measure = |m: Measure| {
                // The full measures come with the closed form's own error
                // bound, from the same solve; band-limited ones without.
                let value = match band {
                    None => car.rms_with_error_bound(m, &road).map(|(v, bound)| Some((v, Some(bound)))),
                    Some((lo, hi)) => road.band_rms(&car.measure_tf(m), lo, hi).map(|v| v.map(|v| (v, None))),
                };
                // No `inf` or NaN is ever a value: beyond the range is said so.
                let value = value.and_then(|v| match v {
                    Some((x, b)) => Unbounded::check(x).map(|x| Some((x, b))),
                    None => Ok(None),
                });
                let (value, bound) = match value {
                    Ok(Some(v)) => v,
                    Ok(None) => {
                        warnings.push(crate::Warning::about(&d.name, format!("band-limited {} not computed: its integrand leaves the floating-point range",
                            m.name()
                        )));
                        return None;
                    }
                    Err(why) => {
                        let status = if why.is_infinite() {
                            unbounded.push(m);
                            "is unbounded"
                        } else {
                            "not computed"
                        };
                        warnings.push(crate::Warning::about(&d.name, format!("{} {status}: {why}{}", m.name(), advice(m, why))));
                        return None;
                    }
                };
                // A number with fewer than eight right digits is flagged, one
                // with none is withheld.
                match bound {
                    Some(bound) if bound >= 1.0 => {
                        warnings.push(crate::Warning::about(&d.name, format!("{} not computed: its H2 system is too ill-conditioned for double precision \
                             (relative error bound {bound:.1e}; modes decades apart in frequency, some nearly undamped)",
                            m.name()
                        )));
                        None
                    }
                    Some(bound) if bound > ILL_CONDITIONED => {
                        warnings.push(crate::Warning::about(&d.name, format!("{} is ill-conditioned: expect a relative error up to {bound:.0e}",
                            m.name()
                        )));
                        Some(value)
                    }
                    _ => Some(value),
                }
            };
            let comfort = measure(Measure::Comfort);
            let tyre_load = measure(Measure::TyreLoad);
            let travel = measure(Measure::Travel);
            let comfort_iso2631 = measure(Measure::ComfortIso2631);
            let hinf = Output::ALL
                .into_iter()
                .map(|o| {
                    let doc = match hinf_peak(&car.tf(o)) {
                        Ok(p) => HinfDoc { gain: Some(p.gain), frequency_hz: p.frequency_hz },
                        Err(why) => {
                            let status = if why.is_infinite() { "is unbounded" } else { "not computed" };
                            let why = match why {
                                Unbounded::Improper => "its gain per road displacement grows without bound with frequency \
                                    (tyre damping fed by the road velocity, and an inerter for the body)"
                                    .to_string(),
                                other => other.to_string(),
                            };
                            warnings.push(crate::Warning::about(&d.name, format!("H∞ peak of {} {status}: {why}", o.name())));
                            HinfDoc { gain: None, frequency_hz: None }
                        }
                    };
                    (o.name(), doc)
                })
                .collect();
            NormsDesign { design: DesignInfo::of(d), comfort, tyre_load, travel, comfort_iso2631, hinf, unbounded }
        })
        .collect();
    NormsDoc {
        spec: model.name.clone(),
        road_roughness: road.roughness,
        road_speed: road.speed,
        band_hz: band.map(|(lo, hi)| [lo, hi]),
        designs,
        warnings,
    }
}

impl NormsDoc {
    /// A table for people.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: r.m.s. responses on a white-velocity road, κ = {:e} m³/cycle, V = {} m/s{}\n\n",
            self.spec,
            self.road_roughness,
            crate::num(self.road_speed),
            self.band_hz.map_or(String::new(), |[lo, hi]| format!(
                ", band {}–{} Hz",
                crate::num(lo),
                crate::num(hi)
            ))
        );
        // the name column as wide as the longest name
        let width = crate::name_width(self.designs.iter().map(|d| d.design.name.as_str()), 20);
        s += &format!(
            "{:<width$} {:>14} {:>16} {:>14} {:>12} {:>18}\n",
            "design",
            "inertance kg",
            "comfort m/s²",
            "tyre_load N",
            "travel mm",
            "ISO 2631 Wk m/s²"
        );
        let f = |v: Option<f64>, scale: f64, prec: usize| match v {
            Some(v) => crate::fixed(v * scale, prec),
            None => "—".into(),
        };
        for d in &self.designs {
            s += &format!(
                "{:<width$} {:>14} {:>16} {:>14} {:>12} {:>18}\n",
                crate::printable(&d.design.name),
                crate::fixed(d.design.inertance, 3),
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
