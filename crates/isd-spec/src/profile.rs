//! Road profiles for `isd simulate`: heights linear between their points,
//! read from a CSV file (`distance,height` or `time,height`) or generated
//! (an ISO 8608 class's random realisation, a half-sine bump).

use isd_tf::RoadClass;
use rand::{Rng, SeedableRng};
use std::fmt;

/// A road: heights (m) at increasing times (s) and distances (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Time of each point (s), strictly increasing.
    pub time: Vec<f64>,
    /// Distance of each point (m): `speed · time`.
    pub distance: Vec<f64>,
    /// Height (m).
    pub height: Vec<f64>,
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

impl Profile {
    /// A profile from a CSV text with the header `distance,height` (m, m;
    /// driven at `speed` m/s) or `time,height` (s, m); blank lines and a
    /// final newline are allowed, nothing else.
    pub fn from_csv(file: &str, text: &str, speed: f64) -> Result<Self, ProfileError> {
        let error = |line: usize, message: String| ProfileError {
            file: file.to_string(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((h, header)) = lines.next() else {
            return Err(error(0, "is empty: a header `distance,height` or `time,height` and at least two points are needed".into()));
        };
        let by_time = match header.trim().trim_start_matches('\u{feff}') {
            "distance,height" => false,
            "time,height" => true,
            other => {
                return Err(error(
                    h + 1,
                    format!(
                        "the header is {other:?}: it must be `distance,height` (m, m) or `time,height` (s, m)"
                    ),
                ));
            }
        };
        let mut p = Profile {
            time: Vec::new(),
            distance: Vec::new(),
            height: Vec::new(),
        };
        for (i, line) in lines {
            let n = i + 1;
            let mut fields = line.split(',').map(str::trim);
            let (Some(x), Some(y), None) = (fields.next(), fields.next(), fields.next()) else {
                return Err(error(
                    n,
                    format!("{line:?} is not two numbers separated by a comma"),
                ));
            };
            let number = |s: &str, what: &str| -> Result<f64, ProfileError> {
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(error(n, format!("the {what} {s:?} is not a finite number"))),
                }
            };
            let (x, y) = (
                number(x, if by_time { "time" } else { "distance" })?,
                number(y, "height")?,
            );
            if let Some(&last) = if by_time {
                p.time.last()
            } else {
                p.distance.last()
            } {
                if x <= last {
                    return Err(error(
                        n,
                        format!(
                            "the {} {x} does not increase (the previous point's is {last})",
                            if by_time { "time" } else { "distance" }
                        ),
                    ));
                }
            }
            let (t, d) = if by_time {
                (x, x * speed)
            } else {
                (x / speed, x)
            };
            p.time.push(t);
            p.distance.push(d);
            p.height.push(y);
        }
        if p.time.len() < 2 {
            return Err(error(
                0,
                format!("has {} point(s): at least two are needed", p.time.len()),
            ));
        }
        Ok(p)
    }

    /// Points every `spacing` m over `length` m at `speed` m/s, heights `h(distance)`.
    fn sampled(length: f64, spacing: f64, speed: f64, mut h: impl FnMut(f64) -> f64) -> Self {
        let n = (length / spacing).round().max(1.0) as usize;
        let distance: Vec<f64> = (0..=n).map(|i| i as f64 * spacing).collect();
        Self {
            time: distance.iter().map(|d| d / speed).collect(),
            height: distance.iter().map(|&d| h(d)).collect(),
            distance,
        }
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
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut height = 0.0;
        let mut first = true;
        Self::sampled(length, spacing, speed, |_| {
            if !std::mem::take(&mut first) {
                // Box–Muller: one standard normal from two uniforms in (0, 1].
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random::<f64>();
                height += sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            }
            height
        })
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
        Self::sampled(total, spacing, speed, |d| {
            if d > run_up && d < run_up + length {
                height * (std::f64::consts::PI * (d - run_up) / length).sin()
            } else {
                0.0
            }
        })
    }

    /// The profile as CSV, `distance,height`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("distance,height\n");
        for (d, h) in self.distance.iter().zip(&self.height) {
            s += &format!("{d},{h}\n");
        }
        s
    }

    /// The slope after point `i` (m/s), 0 after the last.
    pub fn slope(&self, i: usize) -> f64 {
        match (self.time.get(i), self.time.get(i + 1)) {
            (Some(t0), Some(t1)) => (self.height[i + 1] - self.height[i]) / (t1 - t0),
            _ => 0.0,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}
