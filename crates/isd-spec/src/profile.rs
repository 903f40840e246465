//! Road profiles for `isd simulate`: heights linear between their points,
//! read from a CSV file (`distance,height` or `time,height`) or generated
//! (an ISO 8608 class's random realisation, a half-sine bump).
//!
//! A profile is not held in memory: each pass over it reads the file
//! again (or generates the same points again, from the same seed), so a
//! road of 10⁷ points takes no more memory than one of ten. Only a stream
//! that cannot be read twice (a pipe, `<(…)` in a shell) is held.

use isd_tf::RoadClass;
use rand::{Rng, SeedableRng};
use std::fmt;
use std::io::{self, BufRead, Write};
use std::path::{Path, PathBuf};

/// One point of a road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadPoint {
    /// Time (s), strictly increasing along the road.
    pub time: f64,
    /// Distance (m): `speed · time`.
    pub distance: f64,
    /// Height (m).
    pub height: f64,
}

impl RoadPoint {
    /// The road's slope from `self` to `next` (m/s); 0 after the last point.
    #[inline]
    pub fn slope_to(&self, next: Option<&RoadPoint>) -> f64 {
        next.map_or(0.0, |n| (n.height - self.height) / (n.time - self.time))
    }
}

/// A road: heights (m) at increasing times (s) and distances (m), visited
/// point by point ([`Profile::each`]) as often as needed.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    source: Source,
    speed: f64,
    len: usize,
    /// From the first point to the last: time (s) and distance (m).
    duration: f64,
    length: f64,
}

/// Where a profile's points come from.
#[derive(Clone, Debug, PartialEq)]
enum Source {
    /// A CSV file, checked whole when opened and read again on each pass.
    Csv { path: PathBuf, by_time: bool },
    /// The points of a CSV stream that cannot be read twice (a pipe, a
    /// terminal), held in memory.
    Held {
        path: PathBuf,
        points: Vec<RoadPoint>,
    },
    /// A Brownian road: normal increments of standard deviation `sigma`.
    Iso8608 { sigma: f64, spacing: f64, seed: u64 },
    /// A half-sine bump after a flat run-up.
    Bump {
        height: f64,
        length: f64,
        run_up: f64,
        spacing: f64,
    },
}

/// A profile that cannot be used, with the line it is about (1-based; 0
/// for the whole file).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProfileError {
    /// The file.
    pub file: String,
    /// The line (1 is the header), 0 for the file as a whole.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(f, "{}: line {}: {}", self.file, self.line, self.message)
        }
    }
}

impl std::error::Error for ProfileError {}

/// Why a pass over a CSV profile stopped.
/// Longest line a road profile may have (bytes): two numbers and a comma
/// need under 60; a longer one is not a profile (or is a file of NULs).
const MAX_LINE: usize = 4096;

/// `s` quoted for a message, its first 60 characters at most (a line of a
/// file that is not a profile can be megabytes long).
fn shown(s: &str) -> String {
    match s.char_indices().nth(60) {
        Some((end, _)) => format!("{:?}…", &s[..end]),
        None => format!("{s:?}"),
    }
}

enum Stop {
    /// The file is not a profile (or is no longer the one checked).
    Bad(ProfileError),
    /// Reading it, or the visitor, failed.
    Io(io::Error),
}

impl From<io::Error> for Stop {
    fn from(e: io::Error) -> Self {
        Stop::Io(e)
    }
}

/// What a pass hands each point: its index, the point, and the next one
/// (`None` at the last).
type Visit<'v> = dyn FnMut(usize, &RoadPoint, Option<&RoadPoint>) -> io::Result<()> + 'v;

impl Profile {
    /// The profile in the CSV file at `path`, with the header
    /// `distance,height` (m, m; driven at `speed` m/s) or `time,height` (s,
    /// m); blank lines and a final newline are allowed, nothing else. The
    /// file is read through once here, line by line, to check every point.
    pub fn open_csv(path: &Path, speed: f64) -> Result<Self, ProfileError> {
        let mut p = Profile {
            source: Source::Csv {
                path: path.to_path_buf(),
                by_time: false,
            },
            speed,
            len: 0,
            duration: 0.0,
            length: 0.0,
        };
        let (mut first, mut last) = (None, None);
        // Only a regular file can be read again; anything else is read once.
        let again = std::fs::metadata(path).is_ok_and(|m| m.is_file());
        let mut held = Vec::new();
        let (n, by_time) = p
            .csv_pass(None, &mut |_, point, next| {
                first.get_or_insert(*point);
                last = Some(*next.unwrap_or(point));
                if !again {
                    held.push(*point);
                }
                Ok(())
            })
            .map_err(|stop| match stop {
                Stop::Bad(e) => e,
                Stop::Io(e) => p.error(0, format!("cannot be read: {e}")),
            })?;
        if n < 2 {
            return Err(p.error(0, format!("has {n} point(s): at least two are needed")));
        }
        p.source = if again {
            Source::Csv {
                path: path.to_path_buf(),
                by_time,
            }
        } else {
            Source::Held {
                path: path.to_path_buf(),
                points: held,
            }
        };
        let (first, last): (RoadPoint, RoadPoint) = (
            first.expect("two points were read"),
            last.expect("two points were read"),
        );
        p.len = n;
        p.duration = last.time - first.time;
        p.length = last.distance - first.distance;
        Ok(p)
    }

    /// A random realisation of ISO 8608 class `class` over `length` m at
    /// points `spacing` m apart: the class's displacement spectrum
    /// `G_d(n) = G_d(n₀)(n/n₀)⁻²` is that of a Brownian road (white slope),
    /// so the heights are its exact samples, a random walk whose independent
    /// normal increments have the variance `4π²κ·spacing` (κ as
    /// [`RoadClass::road`] gives it), starting at 0; the stream of
    /// increments is ChaCha8 from `seed`, the same on every machine.
    pub fn iso8608(class: RoadClass, length: f64, spacing: f64, speed: f64, seed: u64) -> Self {
        let kappa = class.road(speed).roughness;
        let sigma = 2.0 * std::f64::consts::PI * (kappa * spacing).sqrt();
        Self::sampled(
            Source::Iso8608 {
                sigma,
                spacing,
                seed,
            },
            length,
            spacing,
            speed,
        )
    }

    /// A half-sine bump of `height` m over `length` m, after a flat run-up
    /// of `run_up` m, the road flat again to `total` m.
    pub fn bump(
        height: f64,
        length: f64,
        run_up: f64,
        total: f64,
        spacing: f64,
        speed: f64,
    ) -> Self {
        Self::sampled(
            Source::Bump {
                height,
                length,
                run_up,
                spacing,
            },
            total,
            spacing,
            speed,
        )
    }

    /// A generated profile: points every `spacing` m over `length` m, from
    /// 0 (its span known without generating it).
    fn sampled(source: Source, length: f64, spacing: f64, speed: f64) -> Self {
        let n = (length / spacing).round().max(1.0) as usize + 1;
        let length = (n - 1) as f64 * spacing;
        Self {
            source,
            speed,
            len: n,
            duration: length / speed,
            length,
        }
    }

    /// Visits every point in order, with the next one: the file read again
    /// (an error if it is no longer a valid profile of as many points as
    /// when it was opened) or the points generated again. Stops at the
    /// first error of `visit`.
    pub fn each(
        &self,
        mut visit: impl FnMut(usize, &RoadPoint, Option<&RoadPoint>) -> io::Result<()>,
    ) -> io::Result<()> {
        match &self.source {
            Source::Csv { .. } => {
                let (n, _) =
                    self.csv_pass(Some(self.len), &mut visit)
                        .map_err(|stop| match stop {
                            Stop::Bad(e) => io::Error::other(format!(
                                "{e} (the road file changed while it was read)"
                            )),
                            Stop::Io(e) => e,
                        })?;
                if n != self.len {
                    return Err(io::Error::other(format!(
                        "{}: the road file changed while it was read ({} points, then {n})",
                        self.name(),
                        self.len
                    )));
                }
                Ok(())
            }
            Source::Held { points, .. } => points
                .iter()
                .enumerate()
                .try_for_each(|(i, p)| visit(i, p, points.get(i + 1))),
            _ => self.generate(&mut visit),
        }
    }

    /// Visits the points in blocks of at most `block` (≥ 1), in order, each
    /// with the point after it (`None` after the last block): for work that
    /// goes faster on many points at once, in bounded memory.
    pub fn each_block(
        &self,
        block: usize,
        mut visit: impl FnMut(&[RoadPoint], Option<&RoadPoint>) -> io::Result<()>,
    ) -> io::Result<()> {
        let mut points = Vec::with_capacity(block.max(1));
        self.each(|_, p, next| {
            points.push(*p);
            if points.len() >= block || next.is_none() {
                visit(&points, next)?;
                points.clear();
            }
            Ok(())
        })
    }

    /// The points of a generated profile.
    fn generate(&self, visit: &mut Visit<'_>) -> io::Result<()> {
        let point = |d: f64, h: f64| RoadPoint {
            time: d / self.speed,
            distance: d,
            height: h,
        };
        let spacing = match self.source {
            Source::Iso8608 { spacing, .. } | Source::Bump { spacing, .. } => spacing,
            Source::Csv { .. } | Source::Held { .. } => {
                unreachable!("a CSV profile is read, not generated")
            }
        };
        let mut height = match self.source {
            Source::Iso8608 { sigma, seed, .. } => {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                let mut h = 0.0;
                Box::new(move |i: usize, _: f64| {
                    if i > 0 {
                        // Box–Muller: one standard normal from two uniforms in (0, 1].
                        let u1: f64 = 1.0 - rng.random::<f64>();
                        let u2: f64 = rng.random::<f64>();
                        h += sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                    }
                    h
                }) as Box<dyn FnMut(usize, f64) -> f64>
            }
            Source::Bump {
                height,
                length,
                run_up,
                ..
            } => Box::new(move |_, d: f64| {
                if d > run_up && d < run_up + length {
                    height * (std::f64::consts::PI * (d - run_up) / length).sin()
                } else {
                    0.0
                }
            }),
            Source::Csv { .. } | Source::Held { .. } => {
                unreachable!("a CSV profile is read, not generated")
            }
        };
        let mut now = point(0.0, height(0, 0.0));
        for i in 0..self.len {
            let next = (i + 1 < self.len).then(|| {
                let d = (i + 1) as f64 * spacing;
                point(d, height(i + 1, d))
            });
            visit(i, &now, next.as_ref())?;
            if let Some(n) = next {
                now = n;
            }
        }
        Ok(())
    }

    /// One pass over the CSV file, line by line: checks every line (and,
    /// with `expect`, that there are no more points than that) and visits
    /// every point; returns the number of points and whether the file is
    /// `time,height`.
    fn csv_pass(
        &self,
        expect: Option<usize>,
        visit: &mut Visit<'_>,
    ) -> Result<(usize, bool), Stop> {
        let Source::Csv { path, .. } = &self.source else {
            unreachable!("a generated profile is not read")
        };
        let mut reader = io::BufReader::with_capacity(1 << 16, std::fs::File::open(path)?);
        let mut line = String::new();
        let mut number = 0usize;
        // The next non-blank line, trimmed, with its 1-based number.
        let mut next_line = |line: &mut String| -> Result<Option<usize>, Stop> {
            loop {
                line.clear();
                let limit = (MAX_LINE + 1) as u64;
                if io::Read::take(&mut reader, limit)
                    .read_line(line)
                    .map_err(|e| match e.kind() {
                        io::ErrorKind::InvalidData => {
                            Stop::Bad(self.error(number + 1, "is not UTF-8 text".into()))
                        }
                        _ => Stop::Io(e),
                    })?
                    == 0
                {
                    return Ok(None);
                }
                number += 1;
                if line.len() > MAX_LINE {
                    return Err(Stop::Bad(self.error(
                        number,
                        format!(
                            "is longer than {MAX_LINE} bytes ({}): not a line of a road profile",
                            shown(line)
                        ),
                    )));
                }
                if !line.trim().is_empty() {
                    return Ok(Some(number));
                }
            }
        };
        let Some(h) = next_line(&mut line)? else {
            return Err(Stop::Bad(self.error(
                0,
                "is empty: a header `distance,height` or `time,height` and at least two points are needed".into(),
            )));
        };
        let by_time = match line.trim().trim_start_matches('\u{feff}') {
            "distance,height" => false,
            "time,height" => true,
            other => {
                return Err(Stop::Bad(self.error(
                    h,
                    format!(
                        "the header is {}: it must be `distance,height` (m, m) or `time,height` (s, m)",
                        shown(other)
                    ),
                )));
            }
        };
        let mut now: Option<RoadPoint> = None;
        let mut count = 0usize;
        while let Some(n) = next_line(&mut line)? {
            let point = self.csv_point(&line, n, by_time, now.as_ref())?;
            if let Some(p) = now {
                visit(count - 1, &p, Some(&point))?;
            }
            count += 1;
            if expect.is_some_and(|e| count > e) {
                return Ok((count, by_time));
            }
            now = Some(point);
        }
        if let Some(p) = now {
            visit(count - 1, &p, None)?;
        }
        Ok((count, by_time))
    }

    /// The point on line `n`, after `previous`.
    fn csv_point(
        &self,
        line: &str,
        n: usize,
        by_time: bool,
        previous: Option<&RoadPoint>,
    ) -> Result<RoadPoint, Stop> {
        let bad = |message: String| Stop::Bad(self.error(n, message));
        let line = line.trim_end_matches(['\n', '\r']);
        let mut fields = line.split(',').map(str::trim);
        let (Some(x), Some(y), None) = (fields.next(), fields.next(), fields.next()) else {
            return Err(bad(format!(
                "{} is not two numbers separated by a comma",
                shown(line)
            )));
        };
        let number = |s: &str, what: &str| match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(format!(
                "the {what} {} is not a finite number",
                shown(s)
            ))),
        };
        let along = if by_time { "time" } else { "distance" };
        let (x, height) = (number(x, along)?, number(y, "height")?);
        if let Some(p) = previous {
            let last = if by_time { p.time } else { p.distance };
            if x <= last {
                return Err(bad(format!(
                    "the {along} {x} does not increase (the previous point's is {last})"
                )));
            }
        }
        let (time, distance) = if by_time {
            (x, x * self.speed)
        } else {
            (x / self.speed, x)
        };
        Ok(RoadPoint {
            time,
            distance,
            height,
        })
    }

    fn name(&self) -> String {
        match &self.source {
            Source::Csv { path, .. } | Source::Held { path, .. } => path.display().to_string(),
            _ => "(generated road)".into(),
        }
    }

    fn error(&self, line: usize, message: String) -> ProfileError {
        ProfileError {
            file: self.name(),
            line,
            message,
        }
    }

    /// Writes the profile as CSV, `distance,height`, as it is visited.
    pub fn write_csv(&self, w: &mut dyn Write) -> io::Result<()> {
        w.write_all(b"distance,height\n")?;
        let mut s = String::with_capacity(1 << 17);
        self.each(|_, p, _| {
            use std::fmt::Write as _;
            let _ = writeln!(s, "{},{}", p.distance, p.height);
            if s.len() >= 1 << 16 {
                w.write_all(s.as_bytes())?;
                s.clear();
            }
            Ok(())
        })?;
        w.write_all(s.as_bytes())
    }

    /// Number of points (at least 2).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never: a profile has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time from the first point to the last (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Distance from the first point to the last (m).
    pub fn length(&self) -> f64 {
        self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(p: &Profile) -> Vec<(RoadPoint, f64)> {
        let mut v = Vec::new();
        p.each(|i, now, next| {
            assert_eq!(i, v.len());
            v.push((*now, now.slope_to(next)));
            Ok(())
        })
        .unwrap();
        v
    }

    /// A file is checked whole when opened, read again alike on every pass,
    /// and a pass over a file that changed since fails rather than driving
    /// another road.
    #[test]
    fn a_csv_profile_is_read_again_on_each_pass() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("road.csv");
        std::fs::write(&path, "\u{feff}time,height\n0,0\n\n0.5, 0.01\r\n1,0.03\n").unwrap();
        let p = Profile::open_csv(&path, 10.0).unwrap();
        assert_eq!(p.len(), 3);
        let v = points(&p);
        assert_eq!(v, points(&p));
        assert_eq!(
            v[1].0,
            RoadPoint {
                time: 0.5,
                distance: 5.0,
                height: 0.01
            }
        );
        assert!((v[1].1 - 0.04).abs() < 1e-15 && v[2].1 == 0.0);
        assert_eq!(
            (p.duration(), p.length()),
            (v[2].0.time - v[0].0.time, v[2].0.distance - v[0].0.distance)
        );
        for changed in [
            "time,height\n0,0\n0.5,0.01\n",
            "time,height\n0,0\n0.5,0.01\n1,0\n2,0\n",
            "time,height\n0,0\n0.5,x\n1,0\n",
        ] {
            std::fs::write(&path, changed).unwrap();
            let e = p.each(|_, _, _| Ok(())).unwrap_err().to_string();
            assert!(e.contains("changed while it was read"), "{e}");
        }
    }

    #[test]
    fn bad_files_name_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("road.csv");
        for (text, line, says) in [
            ("", 0, "is empty"),
            ("x,y\n0,0\n", 1, "the header"),
            ("distance,height\n0,0\n", 0, "has 1 point(s)"),
            ("distance,height\n0,0\n1\n", 3, "not two numbers"),
            ("distance,height\n0,0\n1,NaN\n", 3, "not a finite number"),
            ("distance,height\n0,0\n\n0,1\n", 4, "does not increase"),
            ("distance,height\n0,0\n1,0,2\n", 3, "not two numbers"),
        ] {
            std::fs::write(&path, text).unwrap();
            let e = Profile::open_csv(&path, 10.0).unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.message.contains(says), "{text:?}: {e}");
        }
        std::fs::write(&path, b"distance,height\n0,0\n1,\xff\n").unwrap();
        assert_eq!(Profile::open_csv(&path, 10.0).unwrap_err().line, 3);
        let missing = Profile::open_csv(&dir.path().join("none.csv"), 10.0).unwrap_err();
        assert!(missing.message.contains("cannot be read"), "{missing}");
    }

    /// Generated profiles give the same points on every pass.
    #[test]
    fn generated_profiles_repeat() {
        let road = Profile::iso8608(RoadClass::C, 10.0, 0.05, 20.0, 7);
        assert_eq!(road.len(), 201);
        let v = points(&road);
        assert_eq!(v, points(&road));
        assert_eq!(v[0].0.height, 0.0);
        assert_eq!(
            (road.duration(), road.length()),
            (
                v[200].0.time - v[0].0.time,
                v[200].0.distance - v[0].0.distance
            )
        );
        assert!((v[200].0.distance - 10.0).abs() < 1e-12 && (v[200].0.time - 0.5).abs() < 1e-12);
        let mut blocks = Vec::new();
        road.each_block(64, |b, after| {
            blocks.extend(
                b.iter()
                    .enumerate()
                    .map(|(i, p)| (*p, p.slope_to(b.get(i + 1).or(after)))),
            );
            Ok(())
        })
        .unwrap();
        assert_eq!(blocks, v);
        let bump = Profile::bump(0.1, 1.0, 5.0, 10.0, 0.25, 10.0);
        let peak = points(&bump)
            .iter()
            .map(|(p, _)| p.height)
            .fold(0.0, f64::max);
        assert!((peak - 0.1).abs() < 1e-15);
    }
}
