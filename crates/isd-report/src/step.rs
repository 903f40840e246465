//! `isd step`: exact peaks of the response to the spec's road step, and
//! the response itself sampled (`--samples`).

use crate::{DesignInfo, number, stream};
use isd_spec::Model;
use isd_tf::{Output, Signal, StepResponse};
use serde::Serialize;
use std::io::{self, Write};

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
    /// Peak |z_s − z_u| (m).
    pub peak_suspension_travel: Option<f64>,
    /// Time of the peak travel (s).
    pub time_suspension_travel: Option<f64>,
    /// Peak |k_t (z_u − z_r)| (N): the tyre spring's dynamic load.
    pub peak_tyre_load: Option<f64>,
    /// Time of the peak tyre load (s); 0 for the limit t → 0⁺.
    pub time_tyre_load: Option<f64>,
}

/// Every design's exact response to the spec's road input, in spec order
/// (`Err` with the reason where it cannot be computed).
fn responses(model: &Model) -> Vec<(String, Result<StepResponse, isd_tf::StepError>)> {
    let outputs = Output::ALL;
    model
        .quarter_cars()
        .map(|(d, car)| (d.name.clone(), car.step_response(&outputs, &model.step)))
        .collect()
}

/// Computes the `step` document.
pub fn step(model: &Model) -> StepDoc {
    let mut warnings = Vec::new();
    let designs = model
        .designs
        .iter()
        .zip(responses(model))
        .map(|(d, (_, response))| {
            let peaks = match response.and_then(|r| r.peaks()) {
                Ok(p) => Some(p),
                Err(e) => {
                    warnings.push(crate::Warning::about(
                        &d.name,
                        format!("step response not computed: {e}"),
                    ));
                    None
                }
            };
            let v = |k: usize| peaks.as_ref().map(|p| p[k].value);
            let t = |k: usize| peaks.as_ref().map(|p| p[k].time);
            StepDesign {
                design: DesignInfo::of(d),
                peak_sprung_displacement: v(0),
                peak_sprung_acceleration: v(1),
                peak_unsprung_displacement: v(2),
                peak_unsprung_acceleration: v(3),
                time_sprung_displacement: t(0),
                time_sprung_acceleration: t(1),
                time_unsprung_displacement: t(2),
                time_unsprung_acceleration: t(3),
                peak_suspension_travel: v(4),
                time_suspension_travel: t(4),
                peak_tyre_load: v(5),
                time_tyre_load: t(5),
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
        let width = crate::name_width(self.designs.iter().map(|d| d.design.name.as_str()), 20);
        s += &format!(
            "{:<width$} {:>12} {:>14} {:>12} {:>14}\n",
            "design", "|zs| mm", "|zs''| m/s²", "|zu| mm", "|zu''| m/s²"
        );
        let f = |v: Option<f64>, scale: f64| v.map_or("-".into(), |v| crate::fixed(v * scale, 4));
        for d in &self.designs {
            s += &format!(
                "{:<width$} {:>12} {:>14} {:>12} {:>14}\n",
                crate::printable(&d.design.name),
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

/// The exact response of every design at `n` times `t_i = i·T/(n−1)` over
/// the spec's window `T` (`t = 0` meaning 0⁺), from the modal closed form,
/// written as it is computed: the six outputs, and `tyre_force` where the
/// tyre is damped.
pub struct StepSamples {
    spec: String,
    signals: Vec<Signal>,
    designs: Vec<(String, Result<StepResponse, isd_tf::StepError>)>,
    duration: f64,
    n: usize,
}

/// The CSV header of [`StepSamples::write_csv`] for these signals.
pub fn step_samples_header(signals: &[Signal]) -> String {
    let names: Vec<&str> = signals.iter().map(|o| o.name()).collect();
    format!("design,time,{}\n", names.join(","))
}

/// Most signals a sample row holds (the six outputs and the tyre force).
const MOST_SIGNALS: usize = Output::ALL.len() + 1;

impl StepSamples {
    /// The responses of `model`'s designs, to be sampled at `n ≥ 2` times.
    pub fn new(model: &Model, n: usize) -> Self {
        let signals = model.vehicle.time_signals();
        Self {
            spec: model.name.clone(),
            designs: model
                .quarter_cars()
                .map(|(d, car)| (d.name.clone(), car.step_response(&signals, &model.step)))
                .collect(),
            signals,
            duration: model.step.duration,
            n,
        }
    }

    fn time(&self, i: usize) -> f64 {
        self.duration * i as f64 / (self.n - 1) as f64
    }

    fn warnings(&self) -> Vec<crate::Warning> {
        self.designs
            .iter()
            .filter_map(|(name, r)| {
                r.as_ref().err().map(|e| {
                    crate::Warning::about(
                        name,
                        format!("step response not computed ({e}): no samples"),
                    )
                })
            })
            .collect()
    }
}

impl stream::Streamed for StepSamples {
    /// One row per design and time under [`step_samples_header`]; a design
    /// whose response cannot be computed has no rows. Returns why.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<crate::Warning>> {
        w.write_all(step_samples_header(&self.signals).as_bytes())?;
        for (name, response) in &self.designs {
            let Ok(r) = response else { continue };
            let mut quoted = String::new();
            number::csv_text(&mut quoted, name);
            stream::rows(
                self.n,
                |i, s, _: &mut ()| {
                    let t = self.time(i);
                    s.push_str(&quoted);
                    s.push(',');
                    number::csv(s, Some(t));
                    let mut y = [0.0; MOST_SIGNALS];
                    let y = &mut y[..self.signals.len()];
                    r.eval_into(t, y);
                    for &mut v in y {
                        s.push(',');
                        number::csv(s, Some(v));
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
        }
        Ok(self.warnings())
    }

    /// `{"spec", "duration", "units", "designs": [{"name", "samples":
    /// {"time": [...], "<output>": [...]}}], "warnings"}`, written array by
    /// array (`samples` is `null` where the response cannot be computed).
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let mut s = String::from("{\n  \"spec\": ");
        number::json_text(&mut s, &self.spec);
        s.push_str(",\n  \"duration\": ");
        number::json(&mut s, Some(self.duration));
        s.push_str(",\n  \"units\": {\"time\": \"s\"");
        for o in &self.signals {
            s.push_str(", \"");
            s.push_str(o.name());
            s.push_str("\": ");
            number::json_text(&mut s, o.unit());
        }
        s.push_str("},\n  \"designs\": [");
        w.write_all(s.as_bytes())?;
        for (j, (name, response)) in self.designs.iter().enumerate() {
            let mut head = String::from(if j == 0 {
                "\n    {\"name\": "
            } else {
                ",\n    {\"name\": "
            });
            number::json_text(&mut head, name);
            head.push_str(", \"samples\": ");
            w.write_all(head.as_bytes())?;
            let Ok(r) = response else {
                w.write_all(b"null}")?;
                continue;
            };
            w.write_all(b"{\n     \"time\": [")?;
            stream::json_numbers(w, self.n, |i, _: &mut ()| Some(self.time(i)))?;
            for (k, o) in self.signals.iter().enumerate() {
                write!(w, "],\n     \"{}\": [", o.name())?;
                stream::json_numbers(w, self.n, |i, _: &mut ()| {
                    let mut y = [0.0; MOST_SIGNALS];
                    let y = &mut y[..self.signals.len()];
                    r.eval_into(self.time(i), y);
                    Some(y[k])
                })?;
            }
            w.write_all(b"]}}")?;
        }
        stream::json_tail(w, self.designs.is_empty(), &self.warnings())
    }

    /// A table per design for people (SI units, five significant digits).
    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        use std::fmt::Write as _;
        writeln!(
            w,
            "{}: the response over (0, {}] s at {} times",
            self.spec,
            crate::num(self.duration),
            self.n
        )?;
        for (name, response) in &self.designs {
            write!(w, "\n{name}\n{:>10}", "t s")?;
            for o in &self.signals {
                write!(w, " {:>22}", format!("{} {}", o.name(), o.unit()))?;
            }
            writeln!(w)?;
            let Ok(r) = response else {
                writeln!(w, "(not computed)")?;
                continue;
            };
            stream::rows(
                self.n,
                |i, s, _: &mut ()| {
                    let t = self.time(i);
                    let mut y = [0.0; MOST_SIGNALS];
                    let y = &mut y[..self.signals.len()];
                    r.eval_into(t, y);
                    let _ = write!(s, "{t:>10.5}");
                    for &mut v in y {
                        let _ = write!(s, " {v:>22.5e}");
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
        }
        for warning in self.warnings() {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
