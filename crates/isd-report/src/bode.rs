//! `isd bode`: frequency response per unit road displacement, written as it
//! is computed (CSV rows, JSON arrays, text tables), a block at a time.

use crate::number;
use crate::stream::{self, Findings};
use isd_spec::Model;
use isd_tf::{BodePoint, Output, Tf};
use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::io::{self, Write};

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
    /// Number of frequencies.
    pub fn len(&self) -> usize {
        match self {
            FrequencyGrid::List(f) => f.len(),
            FrequencyGrid::Log { points, .. } => *points,
        }
    }

    /// `true` for an empty list.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The frequencies (Hz), computed one at a time: `at(i)` is the `i`-th.
    pub fn points(&self) -> Points<'_> {
        match self {
            FrequencyGrid::List(f) => Points::List(f),
            FrequencyGrid::Log { fmin, fmax, points } => {
                let (a, b) = (fmin.ln(), fmax.ln());
                Points::Log {
                    ln_min: a,
                    ln_span: b - a,
                    intervals: (*points - 1) as f64,
                }
            }
        }
    }
}

/// A [`FrequencyGrid`] ready to give its `i`-th frequency, never stored.
#[derive(Clone, Copy, Debug)]
pub enum Points<'g> {
    /// Exactly these.
    List(&'g [f64]),
    /// `exp(ln_min + ln_span·i/intervals)`.
    Log {
        /// ln fmin.
        ln_min: f64,
        /// ln fmax − ln fmin.
        ln_span: f64,
        /// points − 1.
        intervals: f64,
    },
}

impl Points<'_> {
    /// The `i`-th frequency (Hz).
    #[inline]
    pub fn at(self, i: usize) -> f64 {
        match self {
            Points::List(f) => f[i],
            Points::Log {
                ln_min,
                ln_span,
                intervals,
            } => (ln_min + ln_span * i as f64 / intervals).exp(),
        }
    }
}

/// The outputs `bode` reports, in column order.
const OUTPUTS: [Output; 3] = [
    Output::BodyAcceleration,
    Output::SuspensionTravel,
    Output::TyreLoad,
];

/// The CSV header.
pub const BODE_CSV_HEADER: &str = "design,frequency_hz,body_acceleration_magnitude_db,body_acceleration_phase_deg,\
suspension_travel_magnitude_db,suspension_travel_phase_deg,tyre_load_magnitude_db,tyre_load_phase_deg\n";

/// One design's transfer functions, in [`OUTPUTS`] order.
struct Design {
    name: String,
    inertance: f64,
    tfs: [Tf<f64>; 3],
}

/// The frequency response of every design of a spec on a grid, evaluated as
/// it is written: memory is one block of rows whatever the grid's size.
pub struct Bode {
    spec: String,
    designs: Vec<Design>,
    grid: FrequencyGrid,
}

/// Where each output has no magnitude or phase in one design (a
/// transmission zero exactly on a grid frequency: −∞ dB, no phase).
#[derive(Default, Clone, Copy)]
struct Zeros {
    count: [usize; 3],
    first: [Option<f64>; 3],
}

impl Findings for Zeros {
    fn merge(&mut self, later: Self) {
        for k in 0..3 {
            self.count[k] += later.count[k];
            self.first[k] = self.first[k].or(later.first[k]);
        }
    }
}

impl Zeros {
    fn warnings(&self, design: &str, out: &mut Vec<crate::Warning>) {
        for (k, o) in OUTPUTS.iter().enumerate() {
            let (n, Some(f)) = (self.count[k], self.first[k]) else {
                continue;
            };
            let at = match n {
                1 => format!("a transmission zero at {f} Hz"),
                n => format!("transmission zeros at {n} grid frequencies, the first at {f} Hz"),
            };
            out.push(crate::Warning::about(
                design,
                format!("{} has {at}: magnitude and phase are null there", o.name()),
            ));
        }
    }
}

impl Bode {
    /// The transfer functions of every design, on `grid`.
    pub fn new(model: &Model, grid: FrequencyGrid) -> Self {
        let designs = model
            .quarter_cars()
            .map(|(d, car)| Design {
                name: d.name.clone(),
                inertance: d.suspension.inertance(),
                tfs: OUTPUTS.map(|o| car.tf(o)),
            })
            .collect();
        Self {
            spec: model.name.clone(),
            designs,
            grid,
        }
    }

    /// Output `k` of `d` at `f` Hz: `None` at a transmission zero.
    #[inline]
    fn point(d: &Design, k: usize, f: f64, zeros: &mut Zeros) -> Option<BodePoint> {
        let p = BodePoint::from_gain(d.tfs[k].eval_jw(TAU * f));
        if p.magnitude_db.is_finite() {
            Some(p)
        } else {
            zeros.count[k] += 1;
            zeros.first[k].get_or_insert(f);
            None
        }
    }
}

impl stream::Streamed for Bode {
    /// One CSV row per design and frequency under [`BODE_CSV_HEADER`]; a
    /// missing value is an empty field. Returns the warnings on them.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<crate::Warning>> {
        w.write_all(BODE_CSV_HEADER.as_bytes())?;
        let at = self.grid.points();
        let mut warnings = Vec::new();
        for d in &self.designs {
            let mut name = String::new();
            number::csv_text(&mut name, &d.name);
            let zeros = stream::rows(
                self.grid.len(),
                |i, s, z| {
                    let f = at.at(i);
                    s.push_str(&name);
                    s.push(',');
                    number::csv(s, Some(f));
                    for k in 0..3 {
                        let p = Self::point(d, k, f, z);
                        s.push(',');
                        number::csv(s, p.map(|p| p.magnitude_db));
                        s.push(',');
                        number::csv(s, p.map(|p| p.phase_deg));
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            zeros.warnings(&d.name, &mut warnings);
        }
        Ok(warnings)
    }

    /// The JSON document `{"spec", "designs": [{"name", "inertance",
    /// "frequency_hz", "body_acceleration": {"magnitude_db", "phase_deg"},
    /// "suspension_travel", "tyre_load"}], "warnings"}`, written array by
    /// array; a missing value is `null`, with a warning.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let at = self.grid.points();
        let mut warnings = Vec::new();
        let mut head = String::from("{\n  \"spec\": ");
        number::json_text(&mut head, &self.spec);
        head.push_str(",\n  \"designs\": [");
        w.write_all(head.as_bytes())?;
        let n = self.grid.len();
        for (j, d) in self.designs.iter().enumerate() {
            let mut s = String::from(if j == 0 { "\n    {\n" } else { ",\n    {\n" });
            s.push_str("      \"name\": ");
            number::json_text(&mut s, &d.name);
            s.push_str(",\n      \"inertance\": ");
            number::json(&mut s, Some(d.inertance));
            s.push_str(",\n      \"frequency_hz\": [");
            w.write_all(s.as_bytes())?;
            stream::json_numbers(w, n, |i, _: &mut ()| Some(at.at(i)))?;
            let mut zeros = Zeros::default();
            w.write_all(b"]")?;
            for (k, o) in OUTPUTS.iter().enumerate() {
                write!(
                    w,
                    ",\n      \"{}\": {{\n        \"magnitude_db\": [",
                    o.name()
                )?;
                zeros.merge(stream::json_numbers(w, n, |i, z| {
                    Self::point(d, k, at.at(i), z).map(|p| p.magnitude_db)
                })?);
                w.write_all(b"],\n        \"phase_deg\": [")?;
                stream::json_numbers(w, n, |i, _: &mut ()| {
                    Self::point(d, k, at.at(i), &mut Zeros::default()).map(|p| p.phase_deg)
                })?;
                w.write_all(b"]\n      }")?;
            }
            zeros.warnings(&d.name, &mut warnings);
            w.write_all(b"\n    }")?;
        }
        stream::json_tail(w, self.designs.is_empty(), &warnings)
    }

    /// A table per design for people (magnitudes to 0.001 dB, phases to
    /// 0.01°), then the warnings.
    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(w, "{}: gain per unit road displacement", self.spec)?;
        let at = self.grid.points();
        let mut warnings = Vec::new();
        for d in &self.designs {
            write!(
                w,
                "\n{} (inertance {:.3} kg)\n{:>12} {:>22} {:>22} {:>22}\n",
                d.name,
                d.inertance,
                "f Hz",
                "body accel dB / deg",
                "travel dB / deg",
                "tyre load dB / deg"
            )?;
            let zeros = stream::rows(
                self.grid.len(),
                |i, s, z| {
                    // `write!` into a String cannot fail
                    let f = at.at(i);
                    let _ = write!(s, "{f:>12.4}");
                    for k in 0..3 {
                        let _ = match Self::point(d, k, f, z) {
                            Some(p) => write!(s, " {:>12.3} {:>9.2}", p.magnitude_db, p.phase_deg),
                            None => write!(s, " {:>12} {:>9}", "-inf", "-"),
                        };
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            zeros.warnings(&d.name, &mut warnings);
        }
        for warning in &warnings {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
