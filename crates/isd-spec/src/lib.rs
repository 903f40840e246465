//! # isd-spec
//!
//! The spec file of `isd` (JSON, SI units): its types, its JSON Schema, and
//! its validation into the [`isd_tf`] model. Every error names the file and
//! the field by its path, e.g. `designs[1].inerter.pitch must be positive`.
//!
//! ```
//! let text = r#"{"name": "demo",
//!   "vehicle": {"sprung_mass": 118, "unsprung_mass": 30, "tyre_stiffness": 2e5},
//!   "designs": [{"name": "passive", "spring": 1e5, "damper": 1e3}]}"#;
//! let model = isd_spec::parse("demo.json", text).unwrap();
//! assert_eq!(model.designs[0].suspension.inertance(), 0.0);
//! assert_eq!(model.road.speed, 25.0);
//!
//! let bad = text.replace("damper", "dampr");
//! let err = isd_spec::parse("demo.json", &bad).unwrap_err();
//! assert!(err.to_string().contains("designs[0]") && err.to_string().contains("dampr"));
//! ```

#![deny(missing_docs)]

mod admittance;
mod derive;
mod model;
mod profile;
mod raw;
mod request;

pub use admittance::MAX_ADMITTANCE_DEGREE;
pub use derive::{Derived, append, derive};
pub use model::{
    AddedMass, Claim, Defaults, Design, Flywheel, InerterGeometry, Invalid, LAYOUT_BOUNDS,
    MAX_NETWORK_ELEMENTS, Model, Nominal, OptimiseBounds, Paper, PitchPenalty, RationalSuspension,
    Report, ReportLayouts, ReportLimit, ReportOptimise, Roles, Suspension,
};
pub use profile::{Profile, ProfileError, RoadPoint};
pub use raw::{
    AdmittanceSpec, ClaimSpec, DesignSpec, FlywheelShapeSpec, InerterLeaf, InerterSpec,
    NetworkSpec, NominalSpec, PaperSpec, PitchPenaltySpec, QuantitySpec, ReportLayoutsSpec,
    ReportLimitSpec, ReportOptimiseSpec, ReportSpec, RoadClassSpec, RoadSpec, Spec, StepSpec,
    VehicleSpec,
};
pub use request::{Limit, parse_constraint, parse_measure, parse_objective};

use std::fmt;
use std::path::Path;

/// A spec that cannot be used, with where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SpecError {
    /// The file the spec came from.
    pub file: String,
    /// Where in the file: a field path (`designs[1].inerter.pitch`) or a
    /// line and column for malformed JSON.
    pub location: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {} {}", self.file, self.location, self.message)
    }
}

/// Largest spec file read (bytes): a spec of 10⁶ designs is about 60 MB;
/// a path such as `/dev/zero` must not grow memory without bound.
pub const MAX_SPEC_BYTES: u64 = 256 << 20;

/// Reads and validates a spec file.
pub fn load(path: &Path) -> Result<Model, SpecError> {
    parse(&path.display().to_string(), &read(path)?)
}

/// Reads a spec file's text (bounded by [`MAX_SPEC_BYTES`], UTF-8), unvalidated.
pub fn read(path: &Path) -> Result<String, SpecError> {
    use std::io::Read;
    let file = path.display().to_string();
    let error = |message: String| SpecError {
        file: file.clone(),
        location: "(file)".into(),
        message,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SPEC_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| error(format!("cannot be read: {e}")))?;
    if bytes.len() as u64 > MAX_SPEC_BYTES {
        return Err(error(format!(
            "is larger than {} MiB: not a spec (or split it)",
            MAX_SPEC_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        error(format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Parses and validates spec text; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<Model, SpecError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let spec: Spec = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
        let inner = e.inner();
        let location = match inner.classify() {
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
                format!("line {} column {}:", inner.line(), inner.column())
            }
            _ => match e.path().to_string().as_str() {
                "." => "(top level):".to_string(),
                path => format!("{path}:"),
            },
        };
        // serde_json appends " at line L column C"; the path says where.
        let message = inner.to_string();
        let message = match message.rfind(" at line ") {
            Some(i) => message[..i].to_string(),
            None => message,
        };
        SpecError {
            file: file.to_string(),
            location,
            message,
        }
    })?;
    // Exactly one JSON value: `{…} garbage` and `{…}{…}` are errors.
    de.end().map_err(|e| SpecError {
        file: file.to_string(),
        location: format!("line {} column {}:", e.line(), e.column()),
        message: "unexpected characters after the spec's closing brace (a spec is one JSON object)"
            .into(),
    })?;
    spec.validate()
        .map_err(|Invalid { path, message }| SpecError {
            file: file.to_string(),
            location: path,
            message,
        })
}

/// The JSON Schema of the spec, for editors.
pub fn schema() -> serde_json::Value {
    serde_json::to_value(schemars::schema_for!(Spec)).expect("a schema serialises")
}
