//! `isd bode`: frequency response per unit road displacement, written as it
//! is computed (CSV rows, JSON arrays, text tables), a block at a time.

use crate::number;
use crate::stream::{self, Findings};
use isd_spec::Model;
use isd_tf::{BodePoint, ContinuousPhase, Output, Poly, Tf};
use num_complex::Complex64;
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
                    ends: (*fmin, *fmax),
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
    /// `exp(ln_min + ln_span·i/intervals)`, the ends exactly as asked.
    Log {
        /// fmin and fmax.
        ends: (f64, f64),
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
            Points::Log { ends, .. } if i == 0 => ends.0,
            Points::Log {
                ends, intervals, ..
            } if i as f64 == intervals => ends.1,
            Points::Log {
                ln_min,
                ln_span,
                intervals,
                ..
            } => (ln_min + ln_span * i as f64 / intervals).exp(),
        }
    }
}

/// What `bode` reports: which outputs, and how the phase and the gain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BodeOptions {
    /// The outputs, in column order (by default all six, [`Output::ALL`]).
    pub outputs: Vec<Output>,
    /// Phase in (−180°, 180°] at every frequency, as `atan2` gives it,
    /// instead of continuous along frequency.
    pub wrap_phase: bool,
    /// The complex gain's real and imaginary parts too.
    pub complex: bool,
}

impl Default for BodeOptions {
    fn default() -> Self {
        Self {
            outputs: Output::ALL.to_vec(),
            wrap_phase: false,
            complex: false,
        }
    }
}

/// One design's transfer functions and continuous phases, in column order.
struct Design {
    name: String,
    inertance: f64,
    tfs: Vec<Tf<f64>>,
    /// The denominator all `tfs` share (every output's is the quarter
    /// car's characteristic polynomial), evaluated once per frequency.
    den: Option<Poly>,
    /// `None` where the phase stays wrapped (asked, or roots not found).
    phases: Vec<Option<ContinuousPhase>>,
}

/// One frequency of one design: `f` Hz, `ω = 2πf` and the shared
/// denominator there.
#[derive(Clone, Copy)]
struct At {
    f: f64,
    w: f64,
    den: Option<Complex64>,
}

impl Design {
    fn at(&self, f: f64) -> At {
        let w = TAU * f;
        At {
            f,
            w,
            den: self.den.as_ref().map(|d| d.eval_jw(w)),
        }
    }
}

/// The frequency response of every design of a spec on a grid, evaluated as
/// it is written: memory is one block of rows whatever the grid's size.
pub struct Bode {
    spec: String,
    designs: Vec<Design>,
    grid: FrequencyGrid,
    options: BodeOptions,
    /// The names of the columns' outputs.
    names: Vec<&'static str>,
    /// Outputs whose phase could not be made continuous (roots not found).
    wrapped: Vec<crate::Warning>,
}

/// What a scan of the grid carries from row to row: where each output has
/// no magnitude or phase in one design (`|H| = 0`, a transmission zero
/// exactly on a grid frequency or a gain below the floating-point range:
/// −∞ dB, no phase; or a gain beyond it), and each output's last
/// continuous phase `(ω, degrees)`, the anchor of the next
/// ([`ContinuousPhase::deg_after`]; not merged: each parallel task starts
/// from the roots).
#[derive(Default, Clone, Copy)]
struct Zeros {
    zero: stream::Gaps,
    beyond: stream::Gaps,
    /// Where the complex gain alone is beyond the range (its dB are not).
    complex: stream::Gaps,
    phase: [Option<(f64, f64)>; stream::GAP_COLUMNS],
}

impl Findings for Zeros {
    fn merge(&mut self, later: Self) {
        self.zero.merge(later.zero);
        self.beyond.merge(later.beyond);
        self.complex.merge(later.complex);
    }
}

impl Zeros {
    /// The warnings on one design's columns; `complex` when the real and
    /// imaginary parts are shown.
    fn warnings(&self, design: &str, names: &[&str], complex: bool, out: &mut Vec<crate::Warning>) {
        let then = "magnitude and phase are null there";
        self.zero.warnings(
            design,
            names,
            "has |H| = 0 (a transmission zero)",
            then,
            out,
        );
        self.beyond.warnings(
            design,
            names,
            "has a gain beyond the floating-point range",
            then,
            out,
        );
        if complex {
            self.complex.warnings(
                design,
                names,
                "has a complex gain beyond the floating-point range",
                "its real and imaginary parts are null there (magnitude and phase are given)",
                out,
            );
        }
    }
}

/// One number of a [`Point`], by its JSON key.
type Part = fn(&Point) -> f64;

/// One output at one frequency.
#[derive(Clone, Copy)]
struct Point {
    magnitude_db: f64,
    phase_deg: f64,
    gain: Complex64,
}

/// The CSV header for these options.
pub fn bode_csv_header(options: &BodeOptions) -> String {
    let mut s = String::from("design,frequency_hz");
    for name in options.outputs.iter().map(|&o| o.name()) {
        s += &format!(",{name}_magnitude_db,{name}_phase_deg");
        if options.complex {
            s += &format!(",{name}_real,{name}_imag");
        }
    }
    s + "\n"
}

impl Bode {
    /// The transfer functions of every design, on `grid`.
    pub fn new(model: &Model, grid: FrequencyGrid, options: BodeOptions) -> Self {
        let first = (!grid.is_empty()).then(|| grid.points().at(0));
        let mut wrapped = Vec::new();
        let designs = model
            .quarter_cars()
            .map(|(d, car)| {
                let tfs: Vec<Tf<f64>> = options.outputs.iter().map(|&o| car.tf(o)).collect();
                let phases = tfs
                    .iter()
                    .zip(&options.outputs)
                    .map(|(tf, &o)| {
                        let name = o.name();
                        let f0 = first.filter(|_| !options.wrap_phase)?;
                        let phase = tf.phase_from(f0);
                        if phase.is_none() {
                            wrapped.push(crate::Warning::about(
                                &d.name,
                                format!("the phase of {name} is left wrapped to (−180°, 180°]: its zeros and poles were not found"),
                            ));
                        }
                        phase
                    })
                    .collect();
                let den = tfs
                    .iter()
                    .all(|t| t.den == tfs[0].den)
                    .then(|| tfs.first().map(|t| t.den.clone()))
                    .flatten();
                Design {
                    name: d.name.clone(),
                    inertance: d.suspension.inertance(),
                    tfs,
                    den,
                    phases,
                }
            })
            .collect();
        Self {
            spec: model.name.clone(),
            designs,
            grid,
            names: options.outputs.iter().map(|&o| o.name()).collect(),
            options,
            wrapped,
        }
    }

    /// Output `k` of `d` at `at`: `None` where `|H|` is 0 or not finite.
    /// (The gain is `Tf::eval_jw`'s to the bit, numerator over denominator,
    /// where that keeps its digits; elsewhere `Tf::rescued`'s.)
    #[inline]
    fn point(d: &Design, k: usize, at: &At, zeros: &mut Zeros) -> Option<Point> {
        let (f, w) = (at.f, at.w);
        let tf = &d.tfs[k];
        let gain = match at.den {
            Some(den) => tf.num.eval_jw(w) / den,
            None => tf.eval_jw(w),
        };
        let plain = BodePoint::from_gain(gain);
        // the scaled value's gain may itself be beyond the range
        let (p, gain) = match tf.rescued(f, plain) {
            Some(p) => (p, p.gain()),
            None => (plain, gain),
        };
        if p.magnitude_db.is_finite() {
            if !(gain.re.is_finite() && gain.im.is_finite()) {
                zeros.complex.add(k, f);
            }
            let phase_deg = d.phases[k].as_ref().map_or(p.phase_deg, |c| {
                let deg = c.deg_after(w, p.phase_deg, zeros.phase[k]);
                zeros.phase[k] = Some((w, deg));
                deg
            });
            Some(Point {
                magnitude_db: p.magnitude_db,
                phase_deg,
                gain,
            })
        } else {
            if gain.norm_sqr() == 0.0 {
                zeros.zero.add(k, f);
            } else {
                zeros.beyond.add(k, f);
            }
            None
        }
    }

    fn phase_name(&self) -> &'static str {
        if self.options.wrap_phase {
            "wrapped"
        } else {
            "unwrapped"
        }
    }
}

impl stream::Streamed for Bode {
    /// One CSV row per design and frequency under [`bode_csv_header`]; a
    /// missing value is an empty field. Returns the warnings on them.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<crate::Warning>> {
        w.write_all(bode_csv_header(&self.options).as_bytes())?;
        let at = self.grid.points();
        let mut warnings = self.wrapped.clone();
        for d in &self.designs {
            let mut name = String::new();
            number::csv_text(&mut name, &d.name);
            let zeros = stream::rows(
                self.grid.len(),
                |i, s, z| {
                    let f = d.at(at.at(i));
                    s.push_str(&name);
                    s.push(',');
                    number::csv(s, Some(f.f));
                    for k in 0..self.names.len() {
                        let p = Self::point(d, k, &f, z);
                        let mut field = |v: Option<f64>| {
                            s.push(',');
                            number::csv(s, v);
                        };
                        field(p.map(|p| p.magnitude_db));
                        field(p.map(|p| p.phase_deg));
                        if self.options.complex {
                            field(p.map(|p| p.gain.re));
                            field(p.map(|p| p.gain.im));
                        }
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            zeros.warnings(&d.name, &self.names, self.options.complex, &mut warnings);
        }
        Ok(warnings)
    }

    /// The JSON document `{"spec", "phase", "designs": [{"name", "inertance",
    /// "frequency_hz", "<output>": {"magnitude_db", "phase_deg"[, "real",
    /// "imag"]}}], "warnings"}`, written array by array; a missing value is
    /// `null`, with a warning.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let at = self.grid.points();
        let mut warnings = self.wrapped.clone();
        let mut head = String::from("{\n  \"spec\": ");
        number::json_text(&mut head, &self.spec);
        head.push_str(",\n  \"phase\": ");
        number::json_text(&mut head, self.phase_name());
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
            for (k, name) in self.names.iter().enumerate() {
                write!(w, ",\n      \"{name}\": {{\n        \"magnitude_db\": [")?;
                zeros.merge(stream::json_numbers(w, n, |i, z| {
                    Self::point(d, k, &d.at(at.at(i)), z).map(|p| p.magnitude_db)
                })?);
                let parts: [(&str, Part); 3] = [
                    ("phase_deg", |p| p.phase_deg),
                    ("real", |p| p.gain.re),
                    ("imag", |p| p.gain.im),
                ];
                for (key, part) in parts.iter().take(if self.options.complex { 3 } else { 1 }) {
                    write!(w, "],\n        \"{key}\": [")?;
                    stream::json_numbers(w, n, |i, z: &mut Zeros| {
                        Self::point(d, k, &d.at(at.at(i)), z).map(|p| part(&p))
                    })?;
                }
                w.write_all(b"]\n      }")?;
            }
            zeros.warnings(&d.name, &self.names, self.options.complex, &mut warnings);
            w.write_all(b"\n    }")?;
        }
        stream::json_tail(w, self.designs.is_empty(), &warnings)
    }

    /// A table per design for people (magnitudes to 0.001 dB, phases to
    /// 0.01°), then the warnings.
    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(
            w,
            "{}: gain per unit road displacement, dB / degrees ({} phase)",
            self.spec,
            self.phase_name()
        )?;
        let at = self.grid.points();
        let mut warnings = self.wrapped.clone();
        for d in &self.designs {
            write!(
                w,
                "\n{} (inertance {} kg)\n{:>12}",
                crate::printable(&d.name),
                crate::Fixed(d.inertance, 3),
                "f Hz"
            )?;
            for name in &self.names {
                write!(w, " {name:>23}")?;
            }
            writeln!(w)?;
            let zeros = stream::rows(
                self.grid.len(),
                |i, s, z| {
                    let f = d.at(at.at(i));
                    // `write!` into a String cannot fail
                    let _ = write!(s, "{:>12}", crate::Fixed(f.f, 4));
                    for k in 0..self.names.len() {
                        let _ = match Self::point(d, k, &f, z) {
                            Some(p) => write!(
                                s,
                                " {:>12} {:>10}",
                                crate::Absolute(p.magnitude_db, 3),
                                crate::Absolute(p.phase_deg, 2)
                            ),
                            // null, with a warning saying why
                            None => write!(s, " {:>12} {:>10}", "-", "-"),
                        };
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            zeros.warnings(&d.name, &self.names, self.options.complex, &mut warnings);
        }
        for warning in &warnings {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
