//! `isd step`: exact peaks of the response to the spec's road step.

use crate::DesignInfo;
use isd_spec::Model;
use isd_tf::Peak;
use serde::Serialize;

/// The `isd step --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepDoc {
    /// Spec name.
    pub spec: String,
    /// Road step height (m).
    pub height: f64,
    /// Window over which peaks are taken (s).
    pub duration: f64,
    /// Road ramp rise time (s); 0 for an ideal step.
    pub rise_time: f64,
    /// One entry per design, in spec order.
    pub designs: Vec<StepDesign>,
    /// Why a value is `null`.
    pub warnings: Vec<crate::Warning>,
}

/// Peaks of one design: sup |·| over (0, T], with the time attained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepDesign {
    /// The design.
    #[serde(flatten)]
    pub design: DesignInfo,
    /// Peak |z_s| (m).
    pub peak_sprung_displacement: Option<f64>,
    /// Peak |z̈_s| (m/s²).
    pub peak_sprung_acceleration: Option<f64>,
    /// Peak |z_u| (m).
    pub peak_unsprung_displacement: Option<f64>,
    /// Peak |z̈_u| (m/s²).
    pub peak_unsprung_acceleration: Option<f64>,
    /// Time of the peak |z_s| (s).
    pub time_sprung_displacement: Option<f64>,
    /// Time of the peak |z̈_s| (s); 0 for the limit t → 0⁺.
    pub time_sprung_acceleration: Option<f64>,
    /// Time of the peak |z_u| (s).
    pub time_unsprung_displacement: Option<f64>,
    /// Time of the peak |z̈_u| (s); 0 for the limit t → 0⁺.
    pub time_unsprung_acceleration: Option<f64>,
}

/// Computes the `step` document.
pub fn step(model: &Model) -> StepDoc {
    let mut warnings = Vec::new();
    let designs = model
        .quarter_cars()
        .map(|(d, car)| {
            let peaks = match car.step_peaks(&model.step) {
                Ok(p) => Some(p),
                Err(e) => {
                    warnings.push(crate::Warning::about(
                        &d.name,
                        format!("step response not computed: {e}"),
                    ));
                    None
                }
            };
            let v = |f: fn(&isd_tf::StepPeaks) -> Peak| peaks.as_ref().map(|p| f(p).value);
            let t = |f: fn(&isd_tf::StepPeaks) -> Peak| peaks.as_ref().map(|p| f(p).time);
            StepDesign {
                design: DesignInfo::of(d),
                peak_sprung_displacement: v(|p| p.sprung_displacement),
                peak_sprung_acceleration: v(|p| p.sprung_acceleration),
                peak_unsprung_displacement: v(|p| p.unsprung_displacement),
                peak_unsprung_acceleration: v(|p| p.unsprung_acceleration),
                time_sprung_displacement: t(|p| p.sprung_displacement),
                time_sprung_acceleration: t(|p| p.sprung_acceleration),
                time_unsprung_displacement: t(|p| p.unsprung_displacement),
                time_unsprung_acceleration: t(|p| p.unsprung_acceleration),
            }
        })
        .collect();
    StepDoc {
        spec: model.name.clone(),
        height: model.step.height,
        duration: model.step.duration,
        rise_time: model.step.rise_time,
        designs,
        warnings,
    }
}

impl StepDoc {
    /// A table for people.
    pub fn to_text(&self) -> String {
        let ramp = if self.rise_time > 0.0 {
            format!(" ramped over {} s", crate::num(self.rise_time))
        } else {
            " (ideal step; the tyre damper sees the road velocity)".into()
        };
        let mut s = format!(
            "{}: peaks over (0, {}] s after a {} m road step{ramp}\n\n",
            self.spec,
            crate::num(self.duration),
            crate::num(self.height)
        );
        s += &format!(
            "{:<20} {:>12} {:>14} {:>12} {:>14}\n",
            "design", "|zs| mm", "|zs''| m/s²", "|zu| mm", "|zu''| m/s²"
        );
        let f = |v: Option<f64>, scale: f64| v.map_or("-".into(), |v| crate::fixed(v * scale, 4));
        for d in &self.designs {
            s += &format!(
                "{:<20} {:>12} {:>14} {:>12} {:>14}\n",
                d.design.name,
                f(d.peak_sprung_displacement, 1e3),
                f(d.peak_sprung_acceleration, 1.0),
                f(d.peak_unsprung_displacement, 1e3),
                f(d.peak_unsprung_acceleration, 1.0)
            );
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}");
        }
        s.trim_end().to_string() + "\n"
    }
}
