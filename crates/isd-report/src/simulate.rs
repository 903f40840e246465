//! `isd simulate`: every design driven over a road profile, the response
//! at every point exact for the road linear between its points
//! ([`isd_tf::ForcedResponse`]), written as it is computed.

use crate::{Warning, number};
use isd_spec::{Model, Profile};
use isd_tf::{ForcedResponse, Output, QuarterCar, StepError, Tf};
use std::io::{self, Write};

/// One design's recurrence at rest (cloned for every pass over the road,
/// so its poles and weights are found once), or why it cannot be driven.
struct Design {
    name: String,
    start: Result<ForcedResponse, StepError>,
}

/// Summary of one output over the profile.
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

/// The responses of a spec's designs to one road profile.
pub struct Simulate {
    spec: String,
    profile: Profile,
    designs: Vec<Design>,
    /// The six outputs, and `tyre_force` where the vehicle has tyre damping.
    tyre_force: bool,
    summaries: Vec<Option<Vec<OutputSummary>>>,
}

/// The CSV header: `design,time,distance,road,` then the outputs.
fn header(tyre_force: bool) -> String {
    let mut s = String::from("design,time,distance,road");
    for o in Output::ALL {
        s.push(',');
        s.push_str(o.name());
    }
    if tyre_force {
        s.push_str(",tyre_force");
    }
    s + "\n"
}

impl Simulate {
    /// The designs of `model` on `profile`; each is driven once here for its
    /// summary, and again as its rows are written.
    pub fn new(model: &Model, profile: Profile) -> Self {
        let tyre_force = model.vehicle.tyre_damping > 0.0;
        let designs: Vec<Design> = model
            .quarter_cars()
            .map(|(d, car)| Design {
                name: d.name.clone(),
                start: car.forced_response(&tfs(&car, tyre_force)),
            })
            .collect();
        let mut s = Self {
            spec: model.name.clone(),
            profile,
            designs,
            tyre_force,
            summaries: Vec::new(),
        };
        s.summaries = (0..s.designs.len())
            .map(|j| {
                let width = s.width();
                // r.m.s. by the trapezoidal rule, point i weighted by half
                // its two intervals, accumulated scaled (as dnrm2 does) so
                // that heights near 1e300 do not overflow the squares.
                let mut scaled = vec![(0.0f64, 0.0f64); width];
                let mut peak = vec![(0.0f64, 0.0f64); width];
                let time = &s.profile.time;
                let ok = s.drive(j, |i, y| {
                    let t = time[i];
                    let weight = 0.5
                        * (time.get(i + 1).copied().unwrap_or(t)
                            - time.get(i.wrapping_sub(1)).copied().unwrap_or(t));
                    for (k, &v) in y.iter().enumerate() {
                        let a = v.abs();
                        if a > peak[k].0 {
                            peak[k] = (a, t);
                        }
                        let (scale, ssq) = &mut scaled[k];
                        if a > *scale {
                            *ssq = weight + *ssq * (*scale / a) * (*scale / a);
                            *scale = a;
                        } else if a > 0.0 {
                            *ssq += weight * (a / *scale) * (a / *scale);
                        }
                    }
                    Ok::<(), io::Error>(())
                });
                let span = s.profile.time[s.profile.len() - 1] - s.profile.time[0];
                matches!(ok, Some(Ok(()))).then(|| {
                    (0..width)
                        .map(|k| OutputSummary {
                            rms: scaled[k].0 * (scaled[k].1 / span).sqrt(),
                            peak: peak[k].0,
                            peak_time: peak[k].1,
                        })
                        .collect()
                })
            })
            .collect();
        s
    }

    fn width(&self) -> usize {
        Output::ALL.len() + usize::from(self.tyre_force)
    }

    fn names(&self) -> Vec<&'static str> {
        let mut n: Vec<&'static str> = Output::ALL.iter().map(|o| o.name()).collect();
        if self.tyre_force {
            n.push("tyre_force");
        }
        n
    }

    fn units(&self) -> Vec<&'static str> {
        let mut u: Vec<&'static str> = Output::ALL.iter().map(|o| o.unit()).collect();
        if self.tyre_force {
            u.push("N");
        }
        u
    }

    /// Drives design `j` over the profile, `each(point, outputs)` at every
    /// point; `None` when the design cannot be driven.
    fn drive<E>(
        &self,
        j: usize,
        mut each: impl FnMut(usize, &[f64]) -> Result<(), E>,
    ) -> Option<Result<(), E>> {
        let mut forced = self.designs[j].start.as_ref().ok()?.clone();
        let mut y = vec![0.0; self.width()];
        let p = &self.profile;
        Some((0..p.len()).try_for_each(|i| {
            forced.next(p.time[i], p.height[i], p.slope(i), &mut y);
            each(i, &y)
        }))
    }

    /// The summaries: per design, per output (r.m.s., peak, its time).
    pub fn summaries(&self) -> &[Option<Vec<OutputSummary>>] {
        &self.summaries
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

/// The transfer functions driven: the six outputs, then the tyre force.
fn tfs(car: &QuarterCar, tyre_force: bool) -> Vec<Tf> {
    let mut t: Vec<Tf> = Output::ALL.iter().map(|&o| car.tf(o)).collect();
    if tyre_force {
        t.push(car.tyre_force_tf());
    }
    t
}

/// Rows are handed to the writer in pieces of about this many bytes.
const CHUNK: usize = 1 << 16;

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
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<Warning>> {
        w.write_all(header(self.tyre_force).as_bytes())?;
        let p = &self.profile;
        let mut s = String::with_capacity(2 * CHUNK);
        for (j, d) in self.designs.iter().enumerate() {
            let mut name = String::new();
            number::csv_text(&mut name, &d.name);
            if let Some(done) = self.drive(j, |i, y| {
                s.push_str(&name);
                for v in [p.time[i], p.distance[i], p.height[i]].iter().chain(y) {
                    s.push(',');
                    number::csv(&mut s, Some(*v));
                }
                s.push('\n');
                if s.len() >= CHUNK {
                    w.write_all(s.as_bytes())?;
                    s.clear();
                }
                Ok::<(), io::Error>(())
            }) {
                done?;
            }
        }
        w.write_all(s.as_bytes())?;
        Ok(self.warnings())
    }

    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let p = &self.profile;
        let mut s = String::from("{\n  \"spec\": ");
        number::json_text(&mut s, &self.spec);
        s.push_str(",\n  \"units\": {\"time\": \"s\", \"distance\": \"m\", \"road\": \"m\"");
        for (n, u) in self.names().iter().zip(self.units()) {
            s.push_str(&format!(", \"{n}\": \"{u}\""));
        }
        s.push_str("},\n  \"points\": ");
        number::json(&mut s, Some(p.len() as f64));
        s.push_str(",\n  \"designs\": [");
        w.write_all(s.as_bytes())?;
        for (j, d) in self.designs.iter().enumerate() {
            let mut head = String::from(if j == 0 {
                "\n    {\"name\": "
            } else {
                ",\n    {\"name\": "
            });
            number::json_text(&mut head, &d.name);
            w.write_all(head.as_bytes())?;
            let Some(summary) = &self.summaries[j] else {
                w.write_all(b", \"summary\": null, \"samples\": null}")?;
                continue;
            };
            let mut s = String::from(", \"summary\": {");
            for (k, (n, o)) in self.names().iter().zip(summary).enumerate() {
                if k > 0 {
                    s.push_str(", ");
                }
                s.push_str(&format!("\"{n}\": {{\"rms\": "));
                number::json(&mut s, Some(o.rms));
                s.push_str(", \"peak\": ");
                number::json(&mut s, Some(o.peak));
                s.push_str(", \"peak_time\": ");
                number::json(&mut s, Some(o.peak_time));
                s.push('}');
            }
            s.push_str("},\n     \"samples\": {\"time\": [");
            w.write_all(s.as_bytes())?;
            for (key, column) in [
                ("time", &p.time),
                ("distance", &p.distance),
                ("road", &p.height),
            ] {
                if key != "time" {
                    write!(w, "],\n     \"{key}\": [")?;
                }
                let mut a = Numbers::new(w);
                column.iter().try_for_each(|&v| a.push(v))?;
                a.finish()?;
            }
            for (k, n) in self.names().iter().enumerate() {
                write!(w, "],\n     \"{n}\": [")?;
                let mut a = Numbers::new(w);
                self.drive(j, |_, y| a.push(y[k])).unwrap_or(Ok(()))?;
                a.finish()?;
            }
            w.write_all(b"]}}")?;
        }
        crate::stream::json_tail(w, self.designs.is_empty(), &self.warnings())
    }

    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        let p = &self.profile;
        writeln!(
            w,
            "{}: {} road points over {} m ({} s)\n",
            self.spec,
            p.len(),
            crate::num(p.distance[p.len() - 1] - p.distance[0]),
            crate::num(p.time[p.len() - 1] - p.time[0])
        )?;
        writeln!(
            w,
            "{:<24} {:<24} {:>14} {:>14} {:>10}",
            "design", "output", "r.m.s.", "peak", "at s"
        )?;
        for (d, summary) in self.designs.iter().zip(&self.summaries) {
            let Some(summary) = summary else {
                writeln!(w, "{:<24} (not simulated)", d.name)?;
                continue;
            };
            for ((n, u), o) in self.names().iter().zip(self.units()).zip(summary) {
                writeln!(
                    w,
                    "{:<24} {:<24} {:>14.5e} {:>14.5e} {:>10.4}",
                    d.name,
                    format!("{n} {u}"),
                    o.rms,
                    o.peak,
                    o.peak_time
                )?;
            }
        }
        for warning in self.warnings() {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
