//! `isd sweep` rows: CSV with a header line, or JSON lines.

use isd_opt::SweepPoint;
use isd_tf::Measure;
use std::fmt::Write;

/// How sweep rows are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweepFormat {
    /// Comma-separated values; an unbounded measure is an empty field.
    Csv,
    /// One JSON object a line; an unbounded measure is `null`.
    JsonLines,
}

impl SweepFormat {
    /// From the output file name: `.jsonl` gives JSON lines, anything else CSV.
    pub fn for_path(path: &std::path::Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some("jsonl") => SweepFormat::JsonLines,
            _ => SweepFormat::Csv,
        }
    }

    /// The header line (CSV only).
    pub fn header(self) -> Option<String> {
        let names: Vec<&str> = Measure::ALL.iter().map(|m| m.name()).collect();
        match self {
            SweepFormat::Csv => Some(format!(
                "pitch,flywheel_mass,inertance,{}\n",
                names.join(",")
            )),
            SweepFormat::JsonLines => None,
        }
    }

    /// Appends one row.
    pub fn write_row(self, out: &mut String, p: &SweepPoint) {
        let m = &p.measures;
        let vals = [m.comfort.ok(), m.tyre_load.ok(), m.travel.ok()];
        // `write!` into a String cannot fail
        match self {
            SweepFormat::Csv => {
                let _ = write!(out, "{},{},{}", p.pitch, p.flywheel_mass, p.inertance);
                for v in vals {
                    out.push(',');
                    if let Some(v) = v {
                        let _ = write!(out, "{v}");
                    }
                }
                out.push('\n');
            }
            SweepFormat::JsonLines => {
                let _ = write!(
                    out,
                    "{{\"pitch\":{},\"flywheel_mass\":{},\"inertance\":{}",
                    p.pitch, p.flywheel_mass, p.inertance
                );
                for (k, v) in Measure::ALL.iter().zip(vals) {
                    match v {
                        Some(v) => {
                            let _ = write!(out, ",\"{k}\":{v:?}");
                        }
                        None => {
                            let _ = write!(out, ",\"{k}\":null");
                        }
                    }
                }
                out.push_str("}\n");
            }
        }
    }
}
