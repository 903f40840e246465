//! The spec as written in JSON: every key, unknown keys refused.

use schemars::JsonSchema;
use serde::Deserialize;

/// A spec file: a vehicle, the designs to compare, the road and the step.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct Spec {
    /// The JSON Schema the file follows (editors add it for completion); not used.
    #[serde(rename = "$schema", default)]
    pub schema: Option<String>,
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
    /// What `isd report` adds: the reference design, a paper's claims to
    /// check, a certified optimisation.
    #[serde(default)]
    pub report: Option<ReportSpec>,
}

/// The design-review report's extras.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct ReportSpec {
    /// The design changes are measured against (default: the first design without an inerter).
    #[serde(default)]
    pub reference: Option<String>,
    /// A published paper whose numbers are checked.
    #[serde(default)]
    pub paper: Option<PaperSpec>,
    /// A certified optimisation of one design's inertance.
    #[serde(default)]
    pub optimise: Option<ReportOptimiseSpec>,
    /// Smith & Wang's comparison of the spec's layouts over static stiffness (`isd layouts`).
    #[serde(default)]
    pub layouts: Option<ReportLayoutsSpec>,
    /// The passive limit over static stiffness (`isd limit`), beneath the layouts' optima.
    #[serde(default)]
    pub limit: Option<ReportLimitSpec>,
}

/// The passive limit at each static stiffness, as `isd limit
/// --static-stiffness MIN:MAX:N` gives it; by default at the layouts'
/// levels, for their objective.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct ReportLimitSpec {
    /// `comfort`, `tyre_load`, `travel` (not alone) or `comfort_iso2631`;
    /// default: `report.layouts`' objective, else `comfort`.
    #[serde(default)]
    pub objective: Option<String>,
    /// Static stiffness `[min, max]` (N/m), > 0; default: `report.layouts`' (required without it).
    #[serde(default)]
    pub static_stiffness: Option<[f64; 2]>,
    /// Levels from min to max, both included (2 to 50; default: `report.layouts`', else 12).
    #[serde(default)]
    pub points: Option<usize>,
    /// The most real poles of the basis (16 to 256; default 64, as `isd limit --basis`).
    #[serde(default)]
    pub basis: Option<usize>,
}

/// The layouts compared at equal static stiffness, as `isd layouts
/// --static-stiffness MIN:MAX:N` does.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct ReportLayoutsSpec {
    /// `comfort` (default), `tyre_load`, `travel` or `comfort_iso2631`.
    #[serde(default)]
    pub objective: Option<String>,
    /// Static stiffness `[min, max]` (N/m), > 0.
    pub static_stiffness: [f64; 2],
    /// Levels from min to max, both included (≥ 2; default 12).
    #[serde(default)]
    pub points: Option<usize>,
    /// Bounds `[min, max]` of every spring but the static one (N/m); default [2000, 200000].
    #[serde(default)]
    pub springs: Option<[f64; 2]>,
    /// Bounds of every damper, the reference's too (N·s/m); default [300, 12000].
    #[serde(default)]
    pub dampers: Option<[f64; 2]>,
    /// Bounds of every inerter (kg); default [5, 600].
    #[serde(default)]
    pub inerters: Option<[f64; 2]>,
}

/// A paper's stated numbers, checked claim by claim.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct PaperSpec {
    /// Citation.
    pub title: String,
    /// The ball screw the paper states, and the inertance it says follows.
    #[serde(default)]
    pub nominal: Option<NominalSpec>,
    /// Percent changes of step-response peaks against the reference.
    pub claims: Vec<ClaimSpec>,
    /// Designs of the paper's pitch sweep (fixed flywheel inertia), for the curves against pitch.
    #[serde(default)]
    pub pitch_sweep: Vec<String>,
    /// Designs of the paper's flywheel-mass sweep (fixed pitch and radius).
    #[serde(default)]
    pub mass_sweep: Vec<String>,
    /// The paper's claim about where, along the pitch sweep, the body
    /// acceleration crosses the reference: checked when given.
    #[serde(default)]
    pub pitch_penalty: Option<PitchPenaltySpec>,
}

/// A claimed crossing along the pitch sweep: the body acceleration is below
/// the reference's at the first pitch and above it at the second.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct PitchPenaltySpec {
    /// `[below_at, above_at]` pitches (m), the first larger: e.g. `[0.02, 0.01]`.
    pub between: [f64; 2],
}

/// The paper's nominal ball screw.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct NominalSpec {
    /// Screw pitch (m).
    pub pitch: f64,
    /// Flywheel mass (kg).
    pub flywheel_mass: f64,
    /// The flywheel size as the paper states it (m).
    pub flywheel_size: f64,
    /// The inertance the paper says follows (kg).
    pub inertance: f64,
}

/// One claim: the paper's percent change of a step-response quantity of a
/// design against the reference design.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct ClaimSpec {
    /// Identifier, e.g. `sprung_displacement_b250`.
    pub id: String,
    /// The design it is about.
    pub design: String,
    /// The quantity.
    pub quantity: QuantitySpec,
    /// The paper's change (%), negative for a reduction.
    pub percent: f64,
}

/// A step-response quantity the paper reports.
#[derive(Debug, Clone, Copy, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum QuantitySpec {
    /// Body displacement.
    SprungDisplacement,
    /// Body acceleration.
    SprungAcceleration,
    /// Wheel displacement.
    UnsprungDisplacement,
    /// Wheel acceleration.
    UnsprungAcceleration,
}

/// A certified optimisation of a design's inertance for the report: the
/// request `isd optimise` takes, in the same words.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct ReportOptimiseSpec {
    /// The design optimised (a parallel layout or a network).
    pub design: String,
    /// `comfort`, `tyre_load`, `travel` or `comfort_iso2631`; or weighted,
    /// `comfort_iso2631:1,tyre_load:0.5` (Σ w·(J/J_reference)²), as
    /// `--objective` takes it.
    pub objective: String,
    /// Spring bounds `[min, max]` (N/m): the spring free too.
    #[serde(default)]
    pub spring: Option<[f64; 2]>,
    /// Damper bounds `[min, max]` (N·s/m): the damper free too.
    #[serde(default)]
    pub damper: Option<[f64; 2]>,
    /// Constraints `MEASURE<=LIMIT` (SI units, or `passive` for the
    /// reference design's value), as `--constraint` takes them.
    #[serde(default)]
    pub constraints: Vec<String>,
    /// The design whose measures normalise a weighted objective and give
    /// `passive` limits (default: this design without its inerter).
    #[serde(default)]
    pub reference: Option<String>,
    /// Available pitches (m), with `flywheel_mass`: the best flywheel for
    /// each, and the best overall.
    #[serde(default)]
    pub pitch_catalogue: Option<Vec<f64>>,
    /// A network's elements free within `[min, max]` (N/m, N·s/m or kg), by
    /// path below the design's `network`, as `--element` takes them:
    /// `{"parallel[1].series[0].damper": [500, 5000]}`.
    #[serde(default)]
    pub elements: std::collections::BTreeMap<String, [f64; 2]>,
    /// Robust to payload: sprung mass bounds `[min, max]` (kg), as
    /// `--sprung-mass` takes them.
    #[serde(default)]
    pub sprung_mass: Option<[f64; 2]>,
    /// Robust to payload: unsprung mass bounds `[min, max]` (kg).
    #[serde(default)]
    pub unsprung_mass: Option<[f64; 2]>,
    /// Inertance bounds `[min, max]` (kg) of the design's inerter; or give
    /// `pitch` and `flywheel_mass`.
    #[serde(default)]
    pub inertance: Option<[f64; 2]>,
    /// Screw pitch bounds `[min, max]` (m), with `flywheel_mass`: the optimum
    /// is then a pitch and a flywheel mass on the design's flywheel (its
    /// radius and shape), the answer in the designer's terms.
    #[serde(default)]
    pub pitch: Option<[f64; 2]>,
    /// Flywheel mass bounds `[min, max]` (kg), with `pitch` or `pitch_catalogue`.
    #[serde(default)]
    pub flywheel_mass: Option<[f64; 2]>,
}

/// Masses and tyre (SI units).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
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
#[serde(remote = "Self", deny_unknown_fields)]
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
    /// Any positive-real admittance in parallel with `spring` (not with
    /// `damper`, `inerter` or `network`): what `isd limit --save-spec` writes.
    #[serde(default)]
    pub admittance: Option<AdmittanceSpec>,
}

/// A rational admittance `Y(s)` (force per relative velocity): poles and
/// residues, `Y(s) = direct + inerter·s + Σ residue/(s − pole)`, or `num`
/// and `den` in descending powers of s. Both forms may be given (as `isd
/// limit --json` prints them): they must then agree.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct AdmittanceSpec {
    /// The number of poles, plus one for an inerter; checked when given.
    #[serde(default)]
    pub degree: Option<usize>,
    /// `Y(∞)` less the inerter (N·s/m), ≥ 0; default 0.
    #[serde(default)]
    pub direct: Option<f64>,
    /// The coefficient of s (kg), ≥ 0; default 0.
    #[serde(default)]
    pub inerter: Option<f64>,
    /// Poles `[re, im]` (1/s): in the left half-plane, or simple on the
    /// imaginary axis; complex ones in conjugate pairs, both listed.
    #[serde(default)]
    pub poles: Option<Vec<[f64; 2]>>,
    /// Residues `[re, im]` (N/m), one per pole, conjugate for conjugate poles.
    #[serde(default)]
    pub residues: Option<Vec<[f64; 2]>>,
    /// Numerator coefficients, highest power of s first.
    #[serde(default)]
    pub num: Option<Vec<f64>>,
    /// Denominator coefficients, highest power of s first.
    #[serde(default)]
    pub den: Option<Vec<f64>>,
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
#[serde(remote = "Self", deny_unknown_fields)]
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
#[serde(remote = "Self", deny_unknown_fields)]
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
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct StepSpec {
    /// Step height (m), ≠ 0; default 0.11.
    #[serde(default)]
    pub height: Option<f64>,
    /// Window over which peaks are taken (s), > 0; default 3.
    #[serde(default)]
    pub duration: Option<f64>,
    /// Rise time of a road ramp (s), ≥ 0; default 0 (ideal step).
    #[serde(default)]
    pub rise_time: Option<f64>,
}

/// Reads a spec struct from its fields: what serde's derive generates, kept
/// (with `remote = "Self"`) as an inherent function so that [`Deserialize`]
/// can insist on a JSON object.
trait FromFields: Sized {
    fn from_fields<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
}

/// Visits a JSON object, and only an object, into `T`.
struct Object<T>(std::marker::PhantomData<T>);

impl<'de, T: FromFields> serde::de::Visitor<'de> for Object<T> {
    type Value = T;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON object with named fields")
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        T::from_fields(serde::de::value::MapAccessDeserializer::new(map))
    }
}

/// Spec structs are objects with named fields: serde's derive would also
/// take a struct's fields by position from an array (`["m", [250, 35, …]]`),
/// which a spec must never be.
macro_rules! objects_only {
    ($($t:ident),* $(,)?) => {$(
        impl FromFields for $t {
            fn from_fields<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $t::deserialize(d)
            }
        }
        impl<'de> Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                d.deserialize_map(Object::<$t>(std::marker::PhantomData))
            }
        }
    )*};
}

objects_only!(
    Spec,
    ReportSpec,
    PaperSpec,
    PitchPenaltySpec,
    NominalSpec,
    ClaimSpec,
    ReportOptimiseSpec,
    ReportLayoutsSpec,
    ReportLimitSpec,
    VehicleSpec,
    DesignSpec,
    AdmittanceSpec,
    InerterSpec,
    RoadSpec,
    StepSpec
);
