//! Natural frequencies and damping ratios of the quarter car's modes.

use crate::quarter_car::QuarterCar;
use num_complex::Complex64;
use std::f64::consts::PI;

/// One mode: a complex-conjugate pole pair, or a real pole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// The pole (upper half-plane member of a pair) in rad/s.
    pub pole: Complex64,
    /// Undamped natural frequency `|p|/2π` (Hz).
    pub natural_frequency_hz: f64,
    /// Damped natural frequency `Im p / 2π` (Hz); zero for a real pole.
    pub damped_frequency_hz: f64,
    /// Damping ratio `−Re p / |p|` (1 for a real pole).
    pub damping_ratio: f64,
    /// `|z_s / z_u|` in the mode shape: large for the body mode, small for
    /// the wheel-hop mode.
    pub body_to_wheel_ratio: f64,
}

/// The modes of a quarter car, with the body and wheel-hop modes picked out.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// Every mode, by increasing natural frequency.
    pub all: Vec<Mode>,
    /// Index in `all` of the mode with the largest body motion relative to
    /// the wheel.
    pub body: usize,
    /// Index in `all` of the mode with the smallest body motion relative to
    /// the wheel.
    pub wheel_hop: usize,
}

impl Modes {
    /// The body (heave) mode.
    pub fn body(&self) -> &Mode {
        &self.all[self.body]
    }

    /// The wheel-hop mode.
    pub fn wheel_hop(&self) -> &Mode {
        &self.all[self.wheel_hop]
    }
}

impl QuarterCar {
    /// Modes from the poles of `Δ(s)`; `None` when they cannot be found.
    pub fn modes(&self) -> Option<Modes> {
        self.modes_from_poles(&self.characteristic().roots()?)
    }

    /// Modes from poles already computed (one pair member per mode kept).
    pub fn modes_from_poles(&self, poles: &[Complex64]) -> Option<Modes> {
        let (p, a) = self.body_polys();
        let mut all: Vec<Mode> = poles
            .iter()
            .filter(|z| z.im >= 0.0)
            .map(|&z| {
                // an undamped mode's pole on the axis, not 1e-61 right of it
                let z = crate::tf::on_axis(z);
                let w = z.norm();
                let ratio = p.eval_complex(z).norm() / a.eval_complex(z).norm();
                Mode {
                    pole: z,
                    natural_frequency_hz: w / (2.0 * PI),
                    damped_frequency_hz: z.im / (2.0 * PI),
                    // (+ 0.0: an undamped mode's ζ is 0, not −0)
                    damping_ratio: if w > 0.0 { -z.re / w + 0.0 } else { 1.0 },
                    body_to_wheel_ratio: ratio,
                }
            })
            .collect();
        if all.is_empty() {
            return None;
        }
        all.sort_by(|x, y| x.natural_frequency_hz.total_cmp(&y.natural_frequency_hz));
        let by_ratio =
            |x: &&Mode, y: &&Mode| x.body_to_wheel_ratio.total_cmp(&y.body_to_wheel_ratio);
        let index = |m: &Mode| all.iter().position(|x| x == m).unwrap_or(0);
        // Body and wheel hop are vibrations: among the oscillatory modes when
        // there are any (a network adds real poles, which are not).
        let oscillatory: Vec<&Mode> = all.iter().filter(|m| m.pole.im > 0.0).collect();
        let candidates: Vec<&Mode> = if oscillatory.is_empty() {
            all.iter().collect()
        } else {
            oscillatory
        };
        let body = index(candidates.iter().copied().max_by(by_ratio)?);
        let wheel_hop = index(candidates.iter().copied().min_by(by_ratio)?);
        Some(Modes {
            all,
            body,
            wheel_hop,
        })
    }
}
