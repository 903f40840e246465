//! `isd sweep` rows: CSV with a header line, or JSON lines.

use crate::{number, stream};
use isd_opt::{Sweep, SweepPoint, SweepSummary};
use isd_tf::Measure;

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

    /// The header line (CSV only): `pitch,flywheel_mass,inertance`, then
    /// the measures in column order.
    pub fn header(self, measures: &[Measure]) -> Option<String> {
        let names: Vec<&str> = measures.iter().map(|m| m.name()).collect();
        match self {
            SweepFormat::Csv => Some(format!(
                "pitch,flywheel_mass,inertance,{}\n",
                names.join(",")
            )),
            SweepFormat::JsonLines => None,
        }
    }

    /// Appends one row of `measures`; every number reads back as the f64
    /// computed, an unbounded measure is an empty field (CSV) or `null`.
    pub fn write_row(self, out: &mut String, p: &SweepPoint, measures: &[Measure]) {
        self.write_row_with(out, p, measures, [None, None]);
    }

    /// [`SweepFormat::write_row`], the pitch and the flywheel mass given
    /// already spelled (`axes`, as this format spells them) where known.
    fn write_row_with(
        self,
        out: &mut String,
        p: &SweepPoint,
        measures: &[Measure],
        axes: [Option<&str>; 2],
    ) {
        let value = |m: &Measure| p.measures.get(*m).and_then(Result::ok);
        let fixed = [
            ("pitch", p.pitch, axes[0]),
            ("flywheel_mass", p.flywheel_mass, axes[1]),
            ("inertance", p.inertance, None),
        ];
        match self {
            SweepFormat::Csv => {
                for (k, (_, v, spelled)) in fixed.into_iter().enumerate() {
                    if k > 0 {
                        out.push(',');
                    }
                    match spelled {
                        Some(t) => out.push_str(t),
                        None => number::csv(out, Some(v)),
                    }
                }
                for m in measures {
                    out.push(',');
                    number::csv(out, value(m));
                }
                out.push('\n');
            }
            SweepFormat::JsonLines => {
                let all = fixed
                    .into_iter()
                    .map(|(k, v, spelled)| (k, Some(v), spelled));
                let measured = measures.iter().map(|m| (m.name(), value(m), None));
                for (i, (k, v, spelled)) in all.chain(measured).enumerate() {
                    out.push_str(if i == 0 { "{\"" } else { ",\"" });
                    out.push_str(k);
                    out.push_str("\":");
                    match spelled {
                        Some(t) => out.push_str(t),
                        None => number::json(out, v),
                    }
                }
                out.push_str("}\n");
            }
        }
    }

    /// The values of an axis spelled once, for axes of up to [`SPELLED_AXIS`]
    /// points (every row repeats one of them).
    fn spelled(self, axis: &isd_opt::Range) -> Option<Vec<String>> {
        (axis.points <= SPELLED_AXIS).then(|| {
            (0..axis.points)
                .map(|i| {
                    let mut t = String::new();
                    match self {
                        SweepFormat::Csv => number::csv(&mut t, Some(axis.value(i))),
                        SweepFormat::JsonLines => number::json(&mut t, Some(axis.value(i))),
                    }
                    t
                })
                .collect()
        })
    }

    /// Writes the whole sweep to `w` (the header, then a row per grid point,
    /// pitch-major), formatted in parallel a block at a time; `progress` is
    /// told the points done after each block and may stop the run (a
    /// signal). Returns what was unbounded.
    pub fn write(
        self,
        sweep: &Sweep,
        w: &mut dyn std::io::Write,
        mut progress: impl FnMut(usize) -> std::io::Result<()>,
    ) -> std::io::Result<SweepSummary> {
        let measures: Vec<Measure> = sweep.measures().collect();
        if let Some(h) = self.header(&measures) {
            w.write_all(h.as_bytes())?;
        }
        let columns = sweep.mass.points;
        let (pitches, masses) = (self.spelled(&sweep.pitch), self.spelled(&sweep.mass));
        let found = stream::rows(
            sweep.len(),
            |k, s, found: &mut Unbounded| {
                let (i, j) = (k / columns, k % columns);
                let p = sweep.point(i, j);
                found.0.add(&p.measures);
                let axes = [
                    pitches.as_ref().map(|t| t[i].as_str()),
                    masses.as_ref().map(|t| t[j].as_str()),
                ];
                self.write_row_with(s, &p, &measures, axes);
            },
            |text, done| {
                progress(done)?;
                text.iter().try_for_each(|t| w.write_all(t.as_bytes()))
            },
        )?;
        Ok(found.0)
    }
}

/// Most points of an axis spelled once ([`SweepFormat::spelled`]).
const SPELLED_AXIS: usize = 1 << 16;

/// What a block of the sweep found unbounded.
#[derive(Default)]
struct Unbounded(SweepSummary);

impl stream::Findings for Unbounded {
    fn merge(&mut self, later: Self) {
        self.0.merge(&later.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use isd_opt::Range;
    use isd_tf::{FlywheelShape, ParallelIsd, Road, Vehicle};

    /// The file holds a header and a row per grid point, pitch-major, whose
    /// numbers read back as exactly the points' values; the summary counts
    /// the unbounded measures of every point; JSON lines say `null`.
    #[test]
    fn a_written_sweep_reads_back_exactly() {
        let v = Vehicle {
            tyre_damping: 1500.0,
            ..Vehicle::SMITH_WANG
        };
        let d = ParallelIsd {
            spring: 1e5,
            damper: 1e3,
            inertance: 0.0,
        };
        let (pitch, mass) = (
            Range {
                min: 0.005,
                max: 0.04,
                points: 301,
            },
            Range {
                min: 0.2,
                max: 3.0,
                points: 250,
            },
        );
        let s = Sweep::new(
            &v,
            &d.network(),
            ParallelIsd::INERTER,
            (0.05, FlywheelShape::Ring),
            &Road::SMITH_WANG,
            (pitch, mass),
            &Measure::EVERY,
        )
        .unwrap();
        let mut out = Vec::new();
        let mut progress = Vec::new();
        let summary = SweepFormat::Csv
            .write(&s, &mut out, |done| {
                progress.push(done);
                Ok(())
            })
            .unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("pitch,flywheel_mass,inertance,comfort,tyre_load,travel,comfort_iso2631")
        );
        let mut expected = SweepSummary::default();
        let mut n = 0;
        for (k, line) in lines.enumerate() {
            let p = s.point(k / 250, k % 250);
            expected.add(&p.measures);
            let f: Vec<&str> = line.split(',').collect();
            let m = |x: Measure| p.measures.get(x).unwrap().ok();
            let want = [
                Some(p.pitch),
                Some(p.flywheel_mass),
                Some(p.inertance),
                m(Measure::Comfort),
                m(Measure::TyreLoad),
                m(Measure::Travel),
                m(Measure::ComfortIso2631),
            ];
            assert_eq!(f.len(), want.len());
            for (got, want) in f.iter().zip(want) {
                assert_eq!(
                    got.parse::<f64>().ok().map(f64::to_bits),
                    want.map(f64::to_bits),
                    "{line}"
                );
            }
            n += 1;
        }
        assert_eq!(n, 301 * 250);
        assert_eq!(summary, expected);
        assert_eq!(
            summary.unbounded[0], n,
            "tyre damping: comfort unbounded everywhere"
        );
        assert_eq!(progress, [32768, 65536, 75250]);
        let mut jsonl = Vec::new();
        SweepFormat::JsonLines
            .write(&s, &mut jsonl, |_| Ok(()))
            .unwrap();
        let first: serde_json::Value =
            serde_json::from_str(std::str::from_utf8(&jsonl).unwrap().lines().next().unwrap())
                .unwrap();
        assert!(
            first["comfort"].is_null()
                && first["pitch"] == 0.005
                && first["tyre_load"].as_f64().is_some()
        );
        assert!(
            first["comfort_iso2631"].as_f64().is_some(),
            "finite with tyre damping"
        );
    }
}
