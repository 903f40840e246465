//! `isd simulate`: every design driven over a road profile, the response
//! at every point exact for the road linear between its points
//! ([`isd_tf::ForcedResponse`]), written as it is computed.

use crate::{Warning, number, stream};
use isd_spec::{Model, Profile, RoadPoint};
use isd_tf::{ForcedResponse, Signal, StepError};
use rayon::prelude::*;
use std::io::{self, Write};

/// One design's recurrence at rest (cloned for every pass over the road,
/// so its poles and weights are found once), or why it cannot be driven.
struct Design {
    name: String,
    start: Result<ForcedResponse, StepError>,
}

/// Summary of one signal over the profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputSummary {
    /// r.m.s. over the profile's duration (trapezoidal in time, exact for
    /// the values at the points).
    pub rms: f64,
    /// Largest `|y|` at the points.
    pub peak: f64,
    /// Where (s).
    pub peak_time: f64,
}

/// The responses of a spec's designs to one road profile, computed as they
/// are written: the profile is visited once per design (and once for the
/// summaries), never held in memory.
pub struct Simulate {
    spec: String,
    profile: Profile,
    designs: Vec<Design>,
    /// The six outputs, and `tyre_force` where the vehicle has tyre damping.
    signals: Vec<Signal>,
}

/// A running summary of one signal: the peak, and the trapezoidal sum of
/// squares accumulated scaled by the largest value so far (as dnrm2 does),
/// so that heights near 1e300 do not overflow the squares.
#[derive(Clone, Copy)]
struct Running {
    peak: f64,
    peak_time: f64,
    inverse: f64,
    sum: f64,
    /// A value beyond the floating-point range (or not a number) was seen.
    beyond: bool,
}

impl Running {
    const START: Running = Running {
        peak: 0.0,
        peak_time: 0.0,
        inverse: 0.0,
        sum: 0.0,
        beyond: false,
    };

    #[inline]
    fn add(&mut self, v: f64, t: f64, weight: f64) {
        self.beyond |= !v.is_finite();
        let a = v.abs();
        if a > self.peak {
            // the sum so far, rescaled to the new peak
            let r = self.peak / a;
            self.sum = weight + self.sum * r * r;
            (self.peak, self.peak_time, self.inverse) = (a, t, 1.0 / a);
        } else {
            // 1/peak overflows for a subnormal peak (heights of 5e-324 m:
            // 0·∞ was taken for a value beyond the range)
            let r = if self.inverse.is_finite() {
                a * self.inverse
            } else {
                a / self.peak
            };
            self.sum += weight * r * r;
        }
    }

    /// `None` where the signal left the floating-point range.
    fn summary(&self, span: f64) -> Option<OutputSummary> {
        let rms = self.peak * (self.sum / span).sqrt();
        (!self.beyond && rms.is_finite()).then_some(OutputSummary {
            rms,
            peak: self.peak,
            peak_time: self.peak_time,
        })
    }
}

/// One of the road's columns of a point, in `samples`.
type RoadColumn = fn(&RoadPoint) -> f64;

/// Runs `forced` over a block of points (`after`: the point after the
/// block, for the last slope), `each(i, point, values)` at every point.
fn drive(
    forced: &mut ForcedResponse,
    points: &[RoadPoint],
    after: Option<&RoadPoint>,
    y: &mut [f64],
    mut each: impl FnMut(usize, &RoadPoint, &[f64]),
) {
    for (i, p) in points.iter().enumerate() {
        forced.next(p.time, p.height, p.slope_to(points.get(i + 1).or(after)), y);
        each(i, p, y);
    }
}

/// Why `signal` of `design` has no values (and no summary) somewhere.
fn overflow(design: &str, signal: Signal) -> Warning {
    Warning::about(
        design,
        format!(
            "{} leaves the floating-point range on this road: its values there, and its summary, are null (or empty in CSV)",
            signal.name()
        ),
    )
}

/// The CSV header: `design,time,distance,road,` then the signals.
fn header(signals: &[Signal]) -> String {
    let mut s = String::from("design,time,distance,road");
    for o in signals {
        s.push(',');
        s.push_str(o.name());
    }
    s + "\n"
}

impl Simulate {
    /// The designs of `model`, to be driven over `profile`.
    pub fn new(model: &Model, profile: Profile) -> Self {
        let signals = model.vehicle.time_signals();
        let designs: Vec<Design> = model
            .quarter_cars()
            .map(|(d, car)| {
                let tfs: Vec<_> = signals.iter().map(|&s| car.signal_tf(s)).collect();
                Design {
                    name: d.name.clone(),
                    start: car.forced_response(&tfs),
                }
            })
            .collect();
        Self {
            spec: model.name.clone(),
            profile,
            designs,
            signals,
        }
    }

    /// Per design (`None` where it cannot be driven), per signal (`None`
    /// where it leaves the floating-point range): r.m.s., peak and its time, the designs driven side by side (in parallel) over
    /// one pass of the road, a block of points at a time.
    pub fn summaries(&self) -> io::Result<Vec<Option<Vec<Option<OutputSummary>>>>> {
        let width = self.signals.len();
        let mut states: Vec<Option<(ForcedResponse, Vec<Running>)>> = self
            .designs
            .iter()
            .map(|d| {
                d.start
                    .clone()
                    .ok()
                    .map(|f| (f, vec![Running::START; width]))
            })
            .collect();
        let mut previous = f64::NAN;
        self.profile.each_block(BLOCK, |points, after| {
            states
                .par_iter_mut()
                .flatten()
                .for_each(|(forced, running)| {
                    let mut y = vec![0.0; width];
                    drive(forced, points, after, &mut y, |i, p, y| {
                        // trapezoidal weight: half of the intervals on either side
                        let before = if i > 0 { points[i - 1].time } else { previous };
                        let next = points.get(i + 1).or(after);
                        let weight = 0.5
                            * (next.map_or(p.time, |n| n.time)
                                - if before.is_nan() { p.time } else { before });
                        for (r, &v) in running.iter_mut().zip(y) {
                            r.add(v, p.time, weight);
                        }
                    });
                });
            previous = points.last().map_or(previous, |p| p.time);
            Ok(())
        })?;
        let span = self.profile.duration();
        Ok(states
            .into_iter()
            .map(|s| s.map(|(_, running)| running.iter().map(|r| r.summary(span)).collect()))
            .collect())
    }

    /// Drives design `j` over the profile, a block of points at a time,
    /// `each(points, values)` on each block (the values point after point);
    /// `None` when the design cannot be driven.
    fn drive_design(
        &self,
        j: usize,
        mut each: impl FnMut(&[RoadPoint], &[f64]) -> io::Result<()>,
    ) -> Option<io::Result<()>> {
        let mut forced = self.designs[j].start.as_ref().ok()?.clone();
        let width = self.signals.len();
        let (mut y, mut values) = (vec![0.0; width], Vec::with_capacity(BLOCK * width));
        Some(self.profile.each_block(BLOCK, |points, after| {
            values.clear();
            drive(&mut forced, points, after, &mut y, |_, _, y| {
                values.extend_from_slice(y)
            });
            each(points, &values)
        }))
    }

    /// A warning per signal whose values leave the floating-point range on
    /// this road (they are null in JSON, empty in CSV).
    fn overflows(&self, summaries: &[Option<Vec<Option<OutputSummary>>>]) -> Vec<Warning> {
        let mut out = Vec::new();
        for (d, summary) in self.designs.iter().zip(summaries) {
            for (n, o) in self.signals.iter().zip(summary.iter().flatten()) {
                if o.is_none() {
                    out.push(overflow(&d.name, *n));
                }
            }
        }
        out
    }

    fn warnings(&self) -> Vec<Warning> {
        self.designs
            .iter()
            .filter_map(|d| {
                d.start
                    .as_ref()
                    .err()
                    .map(|e| Warning::about(&d.name, format!("not simulated: {e}")))
            })
            .collect()
    }
}

/// JSON numbers are handed to the writer in pieces of about this many bytes.
const CHUNK: usize = 1 << 16;
/// Road points driven (and CSV rows formatted) at a time.
const BLOCK: usize = 1 << 14;

/// The inside of a JSON array of numbers, written in pieces of about
/// [`CHUNK`] bytes as the numbers come.
struct Numbers<'w> {
    w: &'w mut dyn Write,
    s: String,
    first: bool,
}

impl<'w> Numbers<'w> {
    fn new(w: &'w mut dyn Write) -> Self {
        Self {
            w,
            s: String::with_capacity(2 * CHUNK),
            first: true,
        }
    }

    fn push(&mut self, v: f64) -> io::Result<()> {
        if !std::mem::take(&mut self.first) {
            self.s.push_str(", ");
        }
        number::json(&mut self.s, Some(v));
        if self.s.len() >= CHUNK {
            self.w.write_all(self.s.as_bytes())?;
            self.s.clear();
        }
        Ok(())
    }

    fn finish(self) -> io::Result<()> {
        self.w.write_all(self.s.as_bytes())
    }
}

impl crate::stream::Streamed for Simulate {
    /// Per design, a block of points at a time: the recurrence run over the
    /// block, its rows formatted in parallel and written in order.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<Warning>> {
        w.write_all(header(&self.signals).as_bytes())?;
        let width = self.signals.len();
        let mut warnings = self.warnings();
        for (j, d) in self.designs.iter().enumerate() {
            let mut name = String::new();
            number::csv_text(&mut name, &d.name);
            let mut beyond = vec![false; width];
            let done = self.drive_design(j, |points, values| {
                for y in values.chunks_exact(width) {
                    for (b, v) in beyond.iter_mut().zip(y) {
                        *b |= !v.is_finite();
                    }
                }
                stream::rows(
                    points.len(),
                    |i, s, _: &mut ()| {
                        let p = &points[i];
                        s.push_str(&name);
                        for v in [p.time, p.distance, p.height]
                            .iter()
                            .chain(&values[i * width..(i + 1) * width])
                        {
                            s.push(',');
                            number::csv(s, Some(*v));
                        }
                        s.push('\n');
                    },
                    stream::to(w),
                )
            });
            if let Some(done) = done {
                done?;
            }
            warnings.extend(
                self.signals
                    .iter()
                    .zip(&beyond)
                    .filter(|(_, b)| **b)
                    .map(|(n, _)| overflow(&d.name, *n)),
            );
        }
        Ok(warnings)
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let summaries = self.summaries()?;
        let mut s = String::from("{\n  \"spec\": ");
        number::json_text(&mut s, &self.spec);
        s.push_str(",\n  \"units\": {\"time\": \"s\", \"distance\": \"m\", \"road\": \"m\"");
        for o in &self.signals {
            s.push_str(&format!(", \"{}\": \"{}\"", o.name(), o.unit()));
        }
        // a count, spelled as one (`3`, not `3.0`)
        s.push_str(&format!("}},\n  \"points\": {}", self.profile.len()));
        s.push_str(",\n  \"designs\": [");
        w.write_all(s.as_bytes())?;
        for (j, (d, summary)) in self.designs.iter().zip(&summaries).enumerate() {
            let mut head = String::from(if j == 0 {
                "\n    {\"name\": "
            } else {
                ",\n    {\"name\": "
            });
            number::json_text(&mut head, &d.name);
            w.write_all(head.as_bytes())?;
            let Some(summary) = summary else {
                w.write_all(b", \"summary\": null, \"samples\": null}")?;
                continue;
            };
            let mut s = String::from(", \"summary\": {");
            for (k, (n, o)) in self.signals.iter().zip(summary).enumerate() {
                if k > 0 {
                    s.push_str(", ");
                }
                s.push_str(&format!("\"{}\": ", n.name()));
                let Some(o) = o else {
                    s.push_str("null");
                    continue;
                };
                s.push_str("{\"rms\": ");
                number::json(&mut s, Some(o.rms));
                s.push_str(", \"peak\": ");
                number::json(&mut s, Some(o.peak));
                s.push_str(", \"peak_time\": ");
                number::json(&mut s, Some(o.peak_time));
                s.push('}');
            }
            s.push_str("},\n     \"samples\": {\"time\": [");
            w.write_all(s.as_bytes())?;
            let road: [(&str, RoadColumn); 3] = [
                ("time", |p| p.time),
                ("distance", |p| p.distance),
                ("road", |p| p.height),
            ];
            for (key, part) in road {
                if key != "time" {
                    write!(w, "],\n     \"{key}\": [")?;
                }
                let mut a = Numbers::new(w);
                self.profile.each(|_, p, _| a.push(part(p)))?;
                a.finish()?;
            }
            for (k, n) in self.signals.iter().enumerate() {
                write!(w, "],\n     \"{}\": [", n.name())?;
                let mut a = Numbers::new(w);
                let width = self.signals.len();
                self.drive_design(j, |_, values| {
                    values.chunks_exact(width).try_for_each(|y| a.push(y[k]))
                })
                .unwrap_or(Ok(()))?;
                a.finish()?;
            }
            w.write_all(b"]}}")?;
        }
        let mut warnings = self.warnings();
        warnings.extend(self.overflows(&summaries));
        crate::stream::json_tail(w, self.designs.is_empty(), &warnings)
    }

    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        let summaries = self.summaries()?;
        writeln!(
            w,
            "{}: {} road points over {} m ({} s)\n",
            self.spec,
            self.profile.len(),
            crate::num(self.profile.length()),
            crate::num(self.profile.duration())
        )?;
        let width = crate::name_width(self.designs.iter().map(|d| d.name.as_str()), 24);
        let labels: Vec<String> = self
            .signals
            .iter()
            .map(|n| format!("{} {}", n.name(), n.unit()))
            .collect();
        let output = crate::name_width(labels.iter().map(String::as_str), 24);
        writeln!(
            w,
            "{:<width$} {:<output$} {:>14} {:>14} {:>10}",
            "design", "output", "r.m.s.", "peak", "at s"
        )?;
        for (d, summary) in self.designs.iter().zip(&summaries) {
            let Some(summary) = summary else {
                writeln!(w, "{:<width$} (not simulated)", crate::printable(&d.name))?;
                continue;
            };
            for (signal, o) in labels.iter().zip(summary) {
                match o {
                    Some(o) => writeln!(
                        w,
                        "{:<width$} {:<output$} {:>14.5e} {:>14.5e} {:>10.4}",
                        crate::printable(&d.name),
                        signal,
                        o.rms,
                        o.peak,
                        o.peak_time
                    )?,
                    None => writeln!(
                        w,
                        "{:<width$} {:<output$} (beyond the floating-point range)",
                        crate::printable(&d.name),
                        signal
                    )?,
                }
            }
        }
        let mut warnings = self.warnings();
        warnings.extend(self.overflows(&summaries));
        for warning in warnings {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
