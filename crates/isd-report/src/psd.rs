//! `isd psd`: one-sided power spectral densities per hertz of every output
//! on the spec's random road, from the exact frequency response, written as
//! they are computed.

use crate::bode::FrequencyGrid;
use crate::number;
use crate::stream::{self, Findings};
use isd_spec::Model;
use isd_tf::{Measure, Output, Tf};
use std::io::{self, Write};

/// The spectra, in column order: the six outputs ([`Output::ALL`]) and the
/// Wk-weighted body acceleration, with the unit of each density.
const COLUMNS: [(&str, &str); 7] = [
    (Output::ALL[0].name(), Output::ALL[0].density_unit()),
    (Output::ALL[1].name(), Output::ALL[1].density_unit()),
    (Output::ALL[2].name(), Output::ALL[2].density_unit()),
    (Output::ALL[3].name(), Output::ALL[3].density_unit()),
    (Output::ALL[4].name(), Output::ALL[4].density_unit()),
    (Output::ALL[5].name(), Output::ALL[5].density_unit()),
    (Measure::ComfortIso2631.name(), "(m/s²)²/Hz"),
];

/// One design's transfer functions from road velocity, in column order.
struct Design {
    name: String,
    tfs: Vec<Tf>,
}

/// The spectra of every design of a spec on a frequency grid.
pub struct Psd {
    spec: String,
    designs: Vec<Design>,
    grid: FrequencyGrid,
    /// `8π²κV`: the road velocity's one-sided density per hertz times
    /// `|T(j2πf)|²` gives the output's.
    factor: f64,
    roughness: f64,
    speed: f64,
}

/// The CSV header.
pub fn psd_csv_header() -> String {
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    format!("design,frequency_hz,{}\n", names.join(","))
}

impl Psd {
    /// The transfer functions of every design from road velocity, on `grid`.
    pub fn new(model: &Model, grid: FrequencyGrid) -> Self {
        let designs = model
            .quarter_cars()
            .map(|(d, car)| {
                let mut tfs: Vec<Tf> = Output::ALL.iter().map(|&o| car.velocity_tf(o)).collect();
                tfs.push(car.measure_tf(Measure::ComfortIso2631));
                Design {
                    name: d.name.clone(),
                    tfs,
                }
            })
            .collect();
        let road = model.road;
        Self {
            spec: model.name.clone(),
            designs,
            grid,
            factor: road.velocity_density(),
            roughness: road.roughness,
            speed: road.speed,
        }
    }

    /// Column `k` of `d` at `f` Hz: `None` where it is not a finite number.
    #[inline]
    fn density(&self, d: &Design, k: usize, f: f64, over: &mut stream::Gaps) -> Option<f64> {
        let v = self.factor * d.tfs[k].gain_at_hz(f).norm_sqr();
        if v.is_finite() {
            Some(v)
        } else {
            over.add(k, f);
            None
        }
    }

    fn warn(&self, d: &Design, over: stream::Gaps, out: &mut Vec<crate::Warning>) {
        let names = COLUMNS.map(|c| c.0);
        let what = "is not finite (a pole on the grid, or beyond the floating-point range)";
        over.warnings(&d.name, &names, what, "it is empty or null there", out);
    }
}

impl stream::Streamed for Psd {
    /// One CSV row per design and frequency under [`psd_csv_header`].
    /// Returns the warnings on missing values.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<Vec<crate::Warning>> {
        w.write_all(psd_csv_header().as_bytes())?;
        let at = self.grid.points();
        let mut warnings = Vec::new();
        for d in &self.designs {
            let mut name = String::new();
            number::csv_text(&mut name, &d.name);
            let over = stream::rows(
                self.grid.len(),
                |i, s, over| {
                    let f = at.at(i);
                    s.push_str(&name);
                    s.push(',');
                    number::csv(s, Some(f));
                    for k in 0..COLUMNS.len() {
                        s.push(',');
                        number::csv(s, self.density(d, k, f, over));
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            self.warn(d, over, &mut warnings);
        }
        Ok(warnings)
    }

    /// The JSON document `{"spec", "road": {"roughness", "speed"}, "units":
    /// {column: unit}, "designs": [{"name", "frequency_hz", column: [...]}],
    /// "warnings"}`, written array by array.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()> {
        let at = self.grid.points();
        let mut s = String::from("{\n  \"spec\": ");
        number::json_text(&mut s, &self.spec);
        s.push_str(",\n  \"road\": {\"roughness\": ");
        number::json(&mut s, Some(self.roughness));
        s.push_str(", \"speed\": ");
        number::json(&mut s, Some(self.speed));
        s.push_str("},\n  \"units\": {");
        for (k, (name, unit)) in COLUMNS.iter().enumerate() {
            s.push_str(if k == 0 { "\"" } else { ", \"" });
            s.push_str(name);
            s.push_str("\": ");
            number::json_text(&mut s, unit);
        }
        s.push_str("},\n  \"designs\": [");
        w.write_all(s.as_bytes())?;
        let mut warnings = Vec::new();
        for (j, d) in self.designs.iter().enumerate() {
            let mut head = String::from(if j == 0 {
                "\n    {\"name\": "
            } else {
                ",\n    {\"name\": "
            });
            number::json_text(&mut head, &d.name);
            head.push_str(",\n     \"frequency_hz\": [");
            w.write_all(head.as_bytes())?;
            stream::json_numbers(w, self.grid.len(), |i, _: &mut ()| Some(at.at(i)))?;
            let mut over = stream::Gaps::default();
            for (k, (name, _)) in COLUMNS.iter().enumerate() {
                write!(w, "],\n     \"{name}\": [")?;
                over.merge(stream::json_numbers(w, self.grid.len(), |i, over| {
                    self.density(d, k, at.at(i), over)
                })?);
            }
            w.write_all(b"]}")?;
            self.warn(d, over, &mut warnings);
        }
        stream::json_tail(w, self.designs.is_empty(), &warnings)
    }

    /// A table per design for people (densities to four significant
    /// digits), then the warnings.
    fn write_text(&self, w: &mut dyn Write) -> io::Result<()> {
        use std::fmt::Write as _;
        writeln!(
            w,
            "{}: one-sided power spectral densities per Hz on the random road (κ = {} m³/cycle, V = {} m/s)",
            self.spec,
            crate::num(self.roughness),
            crate::num(self.speed)
        )?;
        let at = self.grid.points();
        let mut warnings = Vec::new();
        for d in &self.designs {
            write!(w, "\n{}\n{:>12}", crate::printable(&d.name), "f Hz")?;
            for (name, _) in COLUMNS {
                write!(w, " {name:>22}")?;
            }
            write!(w, "\n{:>12}", "")?;
            for (_, unit) in COLUMNS {
                write!(w, " {unit:>22}")?;
            }
            writeln!(w)?;
            let over = stream::rows(
                self.grid.len(),
                |i, s, over| {
                    let f = at.at(i);
                    let _ = write!(s, "{:>12}", crate::Fixed(f, 4));
                    for k in 0..COLUMNS.len() {
                        let _ = match self.density(d, k, f, over) {
                            Some(v) => write!(s, " {v:>22.4e}"),
                            None => write!(s, " {:>22}", "-"),
                        };
                    }
                    s.push('\n');
                },
                stream::to(w),
            )?;
            self.warn(d, over, &mut warnings);
        }
        for warning in &warnings {
            write!(w, "\nwarning: {warning}\n")?;
        }
        Ok(())
    }
}
