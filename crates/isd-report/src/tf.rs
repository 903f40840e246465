//! `isd tf`: each design's transfer functions, poles and modes.

use crate::DesignInfo;
use isd_spec::Model;
use isd_tf::{Mode, Output, Poly, Tf};
use serde::Serialize;

/// Numerator and denominator, coefficients in descending powers of `s`
/// (python-control's `tf(num, den)` convention).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TfPair {
    /// Numerator, highest power first.
    pub num: Vec<f64>,
    /// Denominator, highest power first.
    pub den: Vec<f64>,
}

impl TfPair {
    fn of(tf: &Tf) -> Self {
        Self {
            num: descending(&tf.num),
            den: descending(&tf.den),
        }
    }
}

fn descending(p: &Poly) -> Vec<f64> {
    p.coeffs().iter().rev().copied().collect()
}

/// One mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeDoc {
    /// Undamped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Pole real part (1/s).
    pub pole_re: f64,
    /// Pole imaginary part (rad/s), ≥ 0.
    pub pole_im: f64,
    /// |z_s / z_u| in the mode shape.
    pub body_to_wheel_ratio: f64,
}

impl From<&Mode> for ModeDoc {
    fn from(m: &Mode) -> Self {
        Self {
            frequency_hz: m.natural_frequency_hz,
            damping_ratio: m.damping_ratio,
            pole_re: m.pole.re,
            pole_im: m.pole.im,
            body_to_wheel_ratio: m.body_to_wheel_ratio,
        }
    }
}

/// The modes of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesDoc {
    /// The body (heave) mode.
    pub body: ModeDoc,
    /// The wheel-hop mode.
    pub wheel_hop: ModeDoc,
    /// Every mode by increasing frequency.
    pub all: Vec<ModeDoc>,
}

/// One design's transfer functions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TfDesign {
    /// The design.
    #[serde(flatten)]
    pub design: DesignInfo,
    /// Characteristic polynomial Δ(s), highest power first.
    pub characteristic: Vec<f64>,
    /// From road displacement to each output.
    pub transfer_functions: std::collections::BTreeMap<&'static str, TfPair>,
    /// The modes; `null` when the poles could not be computed.
    pub modes: Option<ModesDoc>,
}

/// The `isd tf --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TfDoc {
    /// Spec name.
    pub spec: String,
    /// One entry per design.
    pub designs: Vec<TfDesign>,
    /// Why a value is `null`.
    pub warnings: Vec<crate::Warning>,
}

/// Computes the `tf` document.
pub fn tf(model: &Model) -> TfDoc {
    let mut warnings = Vec::new();
    let designs = model
        .quarter_cars()
        .map(|(d, car)| {
            let modes = car.modes();
            if modes.is_none() {
                let why = if !car.characteristic().overflows() {
                    "the eigenvalue iteration did not converge"
                } else {
                    "the characteristic polynomial's coefficients exceed the floating-point range"
                };
                warnings.push(crate::Warning::about(
                    &d.name,
                    format!("the poles could not be computed: {why}"),
                ));
            }
            TfDesign {
                design: DesignInfo::of(d),
                characteristic: descending(car.characteristic()),
                transfer_functions: Output::ALL
                    .iter()
                    .map(|&o| (o.name(), TfPair::of(&car.tf(o))))
                    .collect(),
                modes: modes.map(|m| ModesDoc {
                    body: m.body().into(),
                    wheel_hop: m.wheel_hop().into(),
                    all: m.all.iter().map(Into::into).collect(),
                }),
            }
        })
        .collect();
    TfDoc {
        spec: model.name.clone(),
        designs,
        warnings,
    }
}

fn poly_text(c: &[f64]) -> String {
    let n = c.len();
    let terms: Vec<String> = c
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(i, v)| {
            // A coefficient beyond the range is said so, never printed as `inf`.
            let v = if v.is_finite() {
                format!("{v:.6e}")
            } else {
                "(beyond the floating-point range)".into()
            };
            match n - 1 - i {
                0 => v,
                1 => format!("{v} s"),
                p => format!("{v} s^{p}"),
            }
        })
        .collect();
    if terms.is_empty() {
        "0".into()
    } else {
        terms.join(" + ").replace("+ -", "- ")
    }
}

impl TfDoc {
    /// For people: every transfer function and mode.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: transfer functions from road displacement z_r\n",
            self.spec
        );
        for d in &self.designs {
            let i = &d.design;
            s += &format!("\n== {} — {}\n", crate::printable(&i.name), i.summary());
            if let (Some(p), Some(j)) = (i.pitch, i.flywheel_inertia) {
                s += &format!(
                    "   ball screw: pitch {} mm, flywheel inertia {:.6e} kg·m²\n",
                    p * 1e3,
                    j
                );
            }
            s += &format!("   Δ(s) = {}\n", poly_text(&d.characteristic));
            for (name, pair) in &d.transfer_functions {
                s += &format!("   {name:<22} num = {}\n", poly_text(&pair.num));
            }
            let Some(modes) = &d.modes else {
                s += "   modes: the poles could not be computed (see the warnings)\n";
                continue;
            };
            s += "   modes:\n";
            // Every mode; the body and wheel-hop ones named, a network's others by their shape.
            for m in &modes.all {
                let label = if *m == modes.body {
                    "body"
                } else if *m == modes.wheel_hop {
                    "wheel hop"
                } else if m.pole_im == 0.0 {
                    "real pole"
                } else {
                    "network"
                };
                s += &format!(
                    "     {label:<10} {:>8.4} Hz  ζ = {:.4}  pole {:.4} ± {:.4}j\n",
                    m.frequency_hz, m.damping_ratio, m.pole_re, m.pole_im
                );
            }
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}");
        }
        s.trim_end().to_string() + "\n"
    }
}
