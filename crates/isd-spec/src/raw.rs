//! The spec as written in JSON: every key, unknown keys refused.

use schemars::JsonSchema;
use serde::Deserialize;

/// A spec file: a vehicle, the designs to compare, the road and the step.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Name of the study.
    pub name: String,
    /// The quarter-car vehicle.
    pub vehicle: VehicleSpec,
    /// Suspension designs, compared against each other.
    pub designs: Vec<DesignSpec>,
    /// Random road for the r.m.s. measures (default κ = 5e-7 m³/cycle, V = 25 m/s).
    #[serde(default)]
    pub road: Option<RoadSpec>,
    /// Road step for the step response (default 0.11 m over 3 s).
    #[serde(default)]
    pub step: Option<StepSpec>,
}

/// Masses and tyre (SI units).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Quarter body mass (kg), > 0.
    pub sprung_mass: f64,
    /// Wheel mass (kg), > 0.
    pub unsprung_mass: f64,
    /// Tyre stiffness (N/m), > 0.
    pub tyre_stiffness: f64,
    /// Tyre damping (N·s/m), ≥ 0; default 0.
    #[serde(default)]
    pub tyre_damping: f64,
}

/// One design: spring and damper in parallel, optionally an inerter too;
/// or any spring–damper–inerter `network`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Unique name.
    pub name: String,
    /// Suspension spring stiffness (N/m), > 0 (not with `network`).
    #[serde(default)]
    pub spring: Option<f64>,
    /// Suspension damping (N·s/m), ≥ 0 (not with `network`).
    #[serde(default)]
    pub damper: Option<f64>,
    /// Inerter in parallel with spring and damper (not with `network`).
    #[serde(default)]
    pub inerter: Option<InerterSpec>,
    /// A network of springs, dampers and inerters instead of spring, damper and inerter.
    #[serde(default)]
    pub network: Option<NetworkSpec>,
}

/// A network node: `{"parallel": [...]}`, `{"series": [...]}`, or a leaf
/// `{"spring": N/m}`, `{"damper": N·s/m}`, `{"inerter": kg or {...}}`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum NetworkSpec {
    /// Branches side by side (at least two).
    Parallel(Vec<NetworkSpec>),
    /// Branches end to end (at least two).
    Series(Vec<NetworkSpec>),
    /// Spring stiffness (N/m), > 0.
    Spring(f64),
    /// Damping (N·s/m), > 0.
    Damper(f64),
    /// Inertance (kg), or an inerter as at the top level (ball screw, non-idealities).
    Inerter(InerterLeaf),
}

/// An inerter leaf: a number (kg) or an inerter object.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum InerterLeaf {
    /// Inertance (kg), > 0.
    Inertance(f64),
    /// As a top-level `inerter`.
    Inerter(InerterSpec),
}

/// An inerter: `inertance`, or `pitch` with `flywheel_mass` + `flywheel_radius`
/// (optional `flywheel_shape`), or `pitch` with `flywheel_inertia`.
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InerterSpec {
    /// Inertance b (kg), ≥ 0.
    pub inertance: Option<f64>,
    /// Ball-screw pitch (m of travel per revolution), > 0.
    pub pitch: Option<f64>,
    /// Flywheel mass (kg), > 0.
    pub flywheel_mass: Option<f64>,
    /// Flywheel radius (m), > 0.
    pub flywheel_radius: Option<f64>,
    /// Mass distribution of the flywheel; default "disc".
    pub flywheel_shape: Option<FlywheelShapeSpec>,
    /// Flywheel moment of inertia (kg·m²), > 0, instead of mass and radius.
    pub flywheel_inertia: Option<f64>,
    /// Non-ideality: stiffness of the screw and mounts in series with the inerter (N/m), > 0.
    pub series_stiffness: Option<f64>,
    /// Non-ideality: friction-like damping in parallel with the inerter (N·s/m), > 0.
    pub parallel_damping: Option<f64>,
    /// Non-ideality: the mass that carries the flywheel's own mass
    /// (`flywheel_mass` is then added to it), "sprung" or "unsprung".
    pub flywheel_mass_on: Option<TerminalSpec>,
}

/// One of the two masses an inerter joins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum TerminalSpec {
    /// The body.
    Sprung,
    /// The wheel.
    Unsprung,
}

/// Flywheel mass distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum FlywheelShapeSpec {
    /// Solid disc, I = ½ m r².
    Disc,
    /// Thin ring, I = m r².
    Ring,
}

/// White-velocity random road: a roughness, or an ISO 8608 class.
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Roughness κ (m³/cycle) of the two-sided displacement spectrum κ/n², > 0;
    /// default 5e-7 (Smith & Wang). Not with `class`.
    #[serde(default)]
    pub roughness: Option<f64>,
    /// ISO 8608 class "A" (best) … "H": κ = G_d(n₀)·n₀²/2 with n₀ = 0.1 cycle/m
    /// and the class's geometric-mean G_d(n₀). Not with `roughness`.
    #[serde(default)]
    pub class: Option<RoadClassSpec>,
    /// Vehicle speed (m/s), > 0; default 25.
    #[serde(default)]
    pub speed: Option<f64>,
}

/// ISO 8608 road class.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[allow(missing_docs)]
pub enum RoadClassSpec {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

/// Road step input.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Step height (m), ≠ 0; default 0.11.
    #[serde(default = "default_height")]
    pub height: f64,
    /// Window over which peaks are taken (s), > 0; default 3.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Rise time of a road ramp (s), ≥ 0; default 0 (ideal step).
    #[serde(default)]
    pub rise_time: f64,
}

fn default_height() -> f64 {
    0.11
}
fn default_duration() -> f64 {
    3.0
}

impl Default for StepSpec {
    fn default() -> Self {
        Self {
            height: default_height(),
            duration: default_duration(),
            rise_time: 0.0,
        }
    }
}
