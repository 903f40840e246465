//! Validation: from the spec as written to the model isd-tf computes on.

use crate::raw::{
    DesignSpec, FlywheelShapeSpec, InerterLeaf, InerterSpec, NetworkSpec, QuantitySpec, ReportSpec,
    Spec, TerminalSpec,
};
use isd_tf::{
    Admittance, Element, FlywheelShape, Measure, Network, Output, ParallelIsd, PoleResidue,
    QuarterCar, Road, StepInput, Vehicle, ball_screw_inertance,
};

/// A validated spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Name of the study.
    pub name: String,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The designs, in spec order.
    pub designs: Vec<Design>,
    /// Random road.
    pub road: Road,
    /// Road step.
    pub step: StepInput,
    /// The ISO 8608 class the road was given as, if any.
    pub road_class: Option<isd_tf::RoadClass>,
    /// Which inputs the spec left to their defaults.
    pub defaults: Defaults,
    /// What the design-review report adds.
    pub report: Report,
}

/// Which inputs a spec left to their defaults (`true`: the default was used),
/// so that a report can say so.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Defaults {
    /// Road roughness κ = 5e-7 m³/cycle (Smith & Wang).
    pub road_roughness: bool,
    /// Road speed 25 m/s.
    pub road_speed: bool,
    /// Step height 0.11 m (the seed paper's).
    pub step_height: bool,
    /// Step window 3 s.
    pub step_duration: bool,
    /// Rise time 0 (an ideal step).
    pub step_rise_time: bool,
}

/// The report's extras, validated: designs by index into [`Model::designs`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The design changes are measured against; `None` when the spec has
    /// no design without an inerter and names none.
    pub reference: Option<usize>,
    /// A paper's claims.
    pub paper: Option<Paper>,
    /// A certified optimisation of one design's inertance.
    pub optimise: Option<ReportOptimise>,
    /// The layouts compared at equal static stiffness.
    pub layouts: Option<ReportLayouts>,
    /// The passive limit over static stiffness.
    pub limit: Option<ReportLimit>,
}

/// The passive limit for the report, at each level.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportLimit {
    /// The measure minimised.
    pub objective: Measure,
    /// The static stiffnesses (N/m), ascending.
    pub levels: Vec<f64>,
    /// The best spring–damper's damper bounds (N·s/m): the layouts' when given.
    pub dampers: (f64, f64),
    /// The most real poles of the basis.
    pub basis: usize,
}

/// Smith & Wang's layout comparison for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportLayouts {
    /// The measure minimised.
    pub objective: Measure,
    /// The static stiffnesses (N/m), ascending.
    pub levels: Vec<f64>,
    /// Bounds `(min, max)` of springs (N/m), dampers (N·s/m) and inerters (kg).
    pub springs: (f64, f64),
    /// Dampers (N·s/m).
    pub dampers: (f64, f64),
    /// Inerters (kg).
    pub inerters: (f64, f64),
}

/// Default bounds of `isd layouts` and the report's comparison, by kind:
/// springs (N/m), dampers (N·s/m), inerters (kg).
pub const LAYOUT_BOUNDS: [(f64, f64); 3] = [(2000.0, 200000.0), (300.0, 12000.0), (5.0, 600.0)];

/// A paper's claims.
#[derive(Debug, Clone, PartialEq)]
pub struct Paper {
    /// Citation.
    pub title: String,
    /// The stated ball screw and the inertance stated to follow.
    pub nominal: Option<Nominal>,
    /// The claims.
    pub claims: Vec<Claim>,
    /// Designs of the pitch sweep (same spring, damper and flywheel inertia).
    pub pitch_sweep: Vec<usize>,
    /// Designs of the flywheel-mass sweep (same spring, damper, pitch, radius and shape).
    pub mass_sweep: Vec<usize>,
    /// The claimed crossing along the pitch sweep, when the paper makes one.
    pub pitch_penalty: Option<PitchPenalty>,
}

/// A paper's claimed crossing along its pitch sweep: the body acceleration
/// is below the reference's at `below_at` and above it at `above_at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchPenalty {
    /// The larger pitch (m), where the paper says the inerter still helps.
    pub below_at: f64,
    /// The smaller pitch (m), where the paper says it hurts.
    pub above_at: f64,
}

/// A paper's stated ball screw and the inertance it says follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal {
    /// Screw pitch (m).
    pub pitch: f64,
    /// Flywheel mass (kg).
    pub flywheel_mass: f64,
    /// The flywheel's size as the paper states it (m): radius or diameter.
    pub flywheel_size: f64,
    /// The inertance the paper says follows (kg).
    pub inertance: f64,
}

/// A flywheel given by its mass, radius and shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flywheel {
    /// Mass (kg).
    pub mass: f64,
    /// Radius (m).
    pub radius: f64,
    /// Mass distribution.
    pub shape: FlywheelShape,
}

/// One claim of a paper.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Identifier.
    pub id: String,
    /// The design.
    pub design: usize,
    /// The step-response output.
    pub output: Output,
    /// The paper's change against the reference (%).
    pub percent: f64,
}

/// A certified optimisation for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptimise {
    /// The design.
    pub design: usize,
    /// The measures minimised and their weights (one of weight 1: that
    /// measure in its unit).
    pub objective: Vec<(Measure, f64)>,
    /// The design's inerter (its role's leaf) and its bounds, when given.
    pub bounds: Option<(usize, OptimiseBounds)>,
    /// Other free elements by leaf (depth-first index), `(min, max)` in
    /// their units: the spring and damper given by role, then the
    /// network's by path.
    pub elements: Vec<(usize, (f64, f64))>,
    /// What is free, for people: `inertance`, `pitch`, `flywheel_mass`,
    /// `pitch_catalogue`, `spring`, `damper`, or an element's path.
    pub free: Vec<String>,
    /// `measure ≤ limit`.
    pub constraints: Vec<(Measure, crate::Limit)>,
    /// The reference design (index), when not this design without its inerter.
    pub reference: Option<usize>,
    /// Robust to payload: sprung and unsprung mass intervals `(min, max)` (kg).
    pub payload: [Option<(f64, f64)>; 2],
}

/// The free inerter of a report's optimisation.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimiseBounds {
    /// Inertance within `(min, max)` (kg).
    Inertance(f64, f64),
    /// Pitch (m) and flywheel mass (kg) within their `(min, max)`, on the
    /// design's flywheel.
    BallScrew {
        /// Pitch bounds (m).
        pitch: (f64, f64),
        /// Flywheel mass bounds (kg).
        flywheel_mass: (f64, f64),
        /// The design's flywheel: its radius and shape hold, its mass varies.
        flywheel: Flywheel,
    },
    /// One of the listed pitches (m), the flywheel mass (kg) within `(min,
    /// max)`, on the design's flywheel.
    Catalogue {
        /// Available pitches (m).
        pitches: Vec<f64>,
        /// Flywheel mass bounds (kg).
        flywheel_mass: (f64, f64),
        /// The design's flywheel.
        flywheel: Flywheel,
    },
}

/// A validated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Unique name.
    pub name: String,
    /// The suspension between the masses.
    pub suspension: Suspension,
    /// The ball screw behind the inertance, when the spec gave one.
    pub geometry: Option<InerterGeometry>,
    /// Flywheel masses carried by the body and the wheel (kg), added to the
    /// vehicle's masses for this design (`flywheel_mass_on`).
    pub added_mass: AddedMass,
    /// The leaves of [`Design::network`] that "the spring", "the damper"
    /// and "the inerter" of the design are.
    pub roles: Roles,
    /// Where each leaf of [`Design::network`] is written in the spec's
    /// design object, in the syntax of validation messages: `spring`,
    /// `inerter` (a number or an inerter object), `inerter.series_stiffness`,
    /// `network.parallel[1].series[0].damper`. A tool that writes a design
    /// back (`--save-spec`) changes the values there.
    pub sources: Vec<String>,
}

/// Leaves (depth-first indices into [`Design::network`]) with a role: the
/// spring, damper and inerter of a design given by those keys, or the only
/// leaf of its kind in a network; `None` where a network has none or
/// several.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Roles {
    /// The spring.
    pub spring: Option<usize>,
    /// The damper.
    pub damper: Option<usize>,
    /// The inerter (the one `geometry` describes, when given).
    pub inerter: Option<usize>,
}

impl Design {
    /// The suspension as a network: what the optimiser and sweeps vary
    /// (a parallel layout as [`ParallelIsd::network`]); `None` for a
    /// rational admittance, which has no elements.
    pub fn network(&self) -> Option<Network> {
        match &self.suspension {
            Suspension::Parallel(p) => Some(p.network()),
            Suspension::Network(n) => Some(n.clone()),
            Suspension::Rational(_) => None,
        }
    }
}

/// The only leaf of each kind, where there is one.
fn unique_roles(network: &Network) -> Roles {
    let elements = network.elements();
    let only = |kind: Element| {
        let mut of_kind = (0..elements.len()).filter(|&i| elements[i].0 == kind);
        match (of_kind.next(), of_kind.next()) {
            (Some(i), None) => Some(i),
            _ => None,
        }
    };
    Roles {
        spring: only(Element::Spring),
        damper: only(Element::Damper),
        inerter: only(Element::Inerter),
    }
}

/// Masses a design adds to the vehicle's (kg).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AddedMass {
    /// Added to the sprung mass.
    pub sprung: f64,
    /// Added to the unsprung mass.
    pub unsprung: f64,
}

/// A validated suspension: the seed's parallel layout, or a general network
/// (also what a parallel design with inerter non-idealities becomes).
#[derive(Debug, Clone, PartialEq)]
pub enum Suspension {
    /// Spring, damper and inerter in parallel.
    Parallel(ParallelIsd),
    /// Any series–parallel network.
    Network(Network),
    /// A positive-real admittance beside a spring (`isd limit --save-spec`).
    Rational(Box<RationalSuspension>),
}

impl std::fmt::Display for RationalSuspension {
    /// `spring 50000 N/m ∥ admittance of degree 4 (direct 21.5 N·s/m, 4 poles)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let y = &self.admittance;
        write!(
            f,
            "spring {} N/m ∥ admittance of degree {} (direct {} N·s/m, inerter {} kg, {} pole{})",
            self.spring,
            y.degree(),
            y.direct,
            y.inerter,
            y.poles.len(),
            if y.poles.len() == 1 { "" } else { "s" }
        )
    }
}

/// A validated `"admittance"` design: a static spring in parallel with a
/// positive-real admittance of at most [`crate::MAX_ADMITTANCE_DEGREE`].
#[derive(Debug, Clone, PartialEq)]
pub struct RationalSuspension {
    /// The static spring (N/m).
    pub spring: f64,
    /// The admittance beside it, as written (conjugates paired exactly).
    pub admittance: PoleResidue,
    /// `spring/s + admittance` as polynomials.
    pub polynomial: Admittance,
}

impl Suspension {
    /// Its admittance `Y(s)`.
    pub fn admittance(&self) -> Admittance {
        match self {
            Suspension::Parallel(p) => p.admittance(),
            Suspension::Network(n) => n.admittance(),
            Suspension::Rational(r) => r.polynomial.clone(),
        }
    }

    /// The stiffness at rest (N/m): what carries the static load.
    pub fn static_stiffness(&self) -> f64 {
        match self {
            Suspension::Parallel(p) => p.spring,
            Suspension::Network(n) => n.static_stiffness(),
            Suspension::Rational(r) => r.spring,
        }
    }

    /// The parallel layout's parameters, when it is one.
    pub fn parallel(&self) -> Option<ParallelIsd> {
        match self {
            Suspension::Parallel(p) => Some(*p),
            Suspension::Network(_) | Suspension::Rational(_) => None,
        }
    }

    /// Inertance (kg): the parallel inerter's, a network's total, or a
    /// rational admittance's coefficient of s.
    pub fn inertance(&self) -> f64 {
        match self {
            Suspension::Parallel(p) => p.inertance,
            Suspension::Network(n) => n.total_inertance(),
            Suspension::Rational(r) => r.admittance.inerter,
        }
    }
}

/// A ball-screw inerter's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InerterGeometry {
    /// Screw pitch (m).
    pub pitch: f64,
    /// Flywheel moment of inertia (kg·m²).
    pub flywheel_inertia: f64,
    /// The flywheel's mass, radius and shape, when given (not only its inertia).
    pub flywheel: Option<Flywheel>,
}

impl Model {
    /// Each design with its quarter car, in spec order.
    pub fn quarter_cars(&self) -> impl Iterator<Item = (&Design, QuarterCar)> + '_ {
        self.designs.iter().map(|d| {
            (
                d,
                QuarterCar::new(&self.vehicle_for(d), &d.suspension.admittance()),
            )
        })
    }

    /// The vehicle as `design` sees it: with the flywheel masses it carries.
    pub fn vehicle_for(&self, design: &Design) -> Vehicle {
        Vehicle {
            sprung_mass: self.vehicle.sprung_mass + design.added_mass.sprung,
            unsprung_mass: self.vehicle.unsprung_mass + design.added_mass.unsprung,
            ..self.vehicle
        }
    }

    /// The design called `name`.
    pub fn design(&self, name: &str) -> Option<&Design> {
        self.designs.iter().find(|d| d.name == name)
    }
}

/// A field that fails validation: where it is and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    /// The field's path in the spec: `designs[1].inerter.pitch`.
    pub path: String,
    /// What is wrong: `must be positive (got -1)`.
    pub message: String,
}

impl Invalid {
    pub(crate) fn new(path: String, message: String) -> Self {
        Self { path, message }
    }
}

fn positive(path: &str, v: f64) -> Result<f64, Invalid> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Invalid::new(
            path.to_string(),
            format!("must be positive (got {v})"),
        ))
    }
}

pub(crate) fn non_negative(path: &str, v: f64) -> Result<f64, Invalid> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Invalid::new(
            path.to_string(),
            format!("must not be negative (got {v})"),
        ))
    }
}

impl Spec {
    /// Checks every field; the error names the field by its path.
    pub fn validate(&self) -> Result<Model, Invalid> {
        let v = &self.vehicle;
        let vehicle = Vehicle {
            sprung_mass: positive("vehicle.sprung_mass", v.sprung_mass)?,
            unsprung_mass: positive("vehicle.unsprung_mass", v.unsprung_mass)?,
            tyre_stiffness: positive("vehicle.tyre_stiffness", v.tyre_stiffness)?,
            tyre_damping: non_negative("vehicle.tyre_damping", v.tyre_damping)?,
        };
        if self.designs.is_empty() {
            return Err(Invalid::new(
                "designs".into(),
                "must list at least one design".into(),
            ));
        }
        let mut designs = Vec::with_capacity(self.designs.len());
        // Names seen so far and where: the check is O(n) expected, not O(n²).
        let mut seen: std::collections::HashMap<&str, usize> =
            std::collections::HashMap::with_capacity(self.designs.len());
        for (i, d) in self.designs.iter().enumerate() {
            let design = d.validate(&format!("designs[{i}]"))?;
            if let Some(j) = seen.insert(d.name.as_str(), i) {
                return Err(Invalid::new(
                    format!("designs[{i}].name"),
                    format!("repeats the name {:?} of designs[{j}]", d.name),
                ));
            }
            designs.push(design);
        }
        let r = self.road.clone().unwrap_or_default();
        let s = self.step.clone().unwrap_or_default();
        let defaults = Defaults {
            road_roughness: r.roughness.is_none() && r.class.is_none(),
            road_speed: r.speed.is_none(),
            step_height: s.height.is_none(),
            step_duration: s.duration.is_none(),
            step_rise_time: s.rise_time.is_none(),
        };
        let speed = positive("road.speed", r.speed.unwrap_or(25.0))?;
        let mut road_class = None;
        let road = match (r.roughness, r.class) {
            (Some(_), Some(_)) => {
                return Err(Invalid::new(
                    "road.class".into(),
                    "give either roughness or an ISO 8608 class, not both".into(),
                ));
            }
            (None, Some(c)) => {
                use crate::raw::RoadClassSpec as S;
                use isd_tf::RoadClass as C;
                let class = match c {
                    S::A => C::A,
                    S::B => C::B,
                    S::C => C::C,
                    S::D => C::D,
                    S::E => C::E,
                    S::F => C::F,
                    S::G => C::G,
                    S::H => C::H,
                };
                road_class = Some(class);
                class.road(speed)
            }
            (roughness, None) => Road {
                roughness: positive("road.roughness", roughness.unwrap_or(5e-7))?,
                speed,
            },
        };
        let height = s.height.unwrap_or(0.11);
        if !(height.is_finite() && height != 0.0) {
            return Err(Invalid::new(
                "step.height".into(),
                format!("must be a non-zero number (got {height})"),
            ));
        }
        let step = StepInput {
            height,
            duration: positive("step.duration", s.duration.unwrap_or(3.0))?,
            rise_time: non_negative("step.rise_time", s.rise_time.unwrap_or(0.0))?,
        };
        let mut report = self
            .report
            .as_ref()
            .map_or_else(|| Ok(Report::default()), |r| r.validate(&designs))?;
        if report.reference.is_none() {
            // a rational admittance may behave as an inerter without one
            report.reference = designs.iter().position(|d| {
                d.suspension.inertance() == 0.0 && !matches!(d.suspension, Suspension::Rational(_))
            });
        }
        Ok(Model {
            name: self.name.clone(),
            vehicle,
            designs,
            road,
            step,
            road_class,
            defaults,
            report,
        })
    }
}

impl DesignSpec {
    fn validate(&self, at: &str) -> Result<Design, Invalid> {
        if self.name.trim().is_empty() {
            return Err(Invalid::new(
                format!("{at}.name"),
                "must not be empty".into(),
            ));
        }
        if let Some(admittance) = &self.admittance {
            for (key, given) in [
                ("damper", self.damper.is_some()),
                ("inerter", self.inerter.is_some()),
                ("network", self.network.is_some()),
            ] {
                if given {
                    return Err(Invalid::new(
                        format!("{at}.{key}"),
                        "cannot be given together with admittance: put it in the admittance".into(),
                    ));
                }
            }
            let Some(spring) = self.spring else {
                return Err(Invalid::new(
                    format!("{at}.spring"),
                    "is required beside admittance: the static stiffness, which the admittance has none of".into(),
                ));
            };
            let spring = positive(&format!("{at}.spring"), spring)?;
            return Ok(Design {
                name: self.name.clone(),
                suspension: Suspension::Rational(Box::new(admittance.validate(at, spring)?)),
                geometry: None,
                added_mass: AddedMass::default(),
                roles: Roles::default(),
                sources: vec!["spring".into()],
            });
        }
        if let Some(network) = &self.network {
            for (key, given) in [
                ("spring", self.spring.is_some()),
                ("damper", self.damper.is_some()),
                ("inerter", self.inerter.is_some()),
            ] {
                if given {
                    return Err(Invalid::new(
                        format!("{at}.{key}"),
                        "cannot be given together with network: put it in the network".into(),
                    ));
                }
            }
            let path = format!("{at}.network");
            let elements = network.elements();
            if elements > MAX_NETWORK_ELEMENTS {
                return Err(Invalid::new(
                    path,
                    format!(
                        "has {elements} elements; at most {MAX_NETWORK_ELEMENTS} are supported (the model's order, \
                         and its cost, grow with every element)"
                    ),
                ));
            }
            let mut added_mass = AddedMass::default();
            let mut screws = Vec::new();
            let mut sources = Vec::new();
            let network = network.validate(&path, &mut added_mass, &mut screws)?;
            // The closed forms all start from the network's admittance as one
            // polynomial ratio: refused where that has lost its digits.
            let (error, omega) = network.polynomial_error(
                &network.admittance(),
                (0..=140).map(|i| 10f64.powf(-2.0 + i as f64 / 20.0)),
            );
            if error > POLYNOMIAL_TOLERANCE {
                return Err(Invalid::new(
                    path,
                    format!(
                        "cannot be held in double precision: its admittance as one polynomial ratio is wrong \
                         by {error:.1e} of itself at {:.4} Hz (against the network evaluated branch by branch), \
                         so every response computed from it would be; merge near-identical branches or use \
                         fewer elements",
                        omega / std::f64::consts::TAU
                    ),
                ));
            }
            network_sources(
                self.network.as_ref().expect("given"),
                "network",
                &mut sources,
            );
            if network.static_stiffness() <= 0.0 {
                return Err(Invalid::new(
                    path,
                    "cannot carry the static load: no path of springs joins the two masses".into(),
                ));
            }
            let roles = unique_roles(&network);
            // The ball screw of the network's only inerter.
            let geometry = match (roles.inerter, &screws[..]) {
                (Some(_), [one]) => Some(*one),
                _ => None,
            };
            return Ok(Design {
                name: self.name.clone(),
                suspension: Suspension::Network(network),
                geometry,
                added_mass,
                roles,
                sources,
            });
        }
        let (Some(spring), Some(damper)) = (self.spring, self.damper) else {
            let missing = if self.spring.is_none() {
                "spring"
            } else {
                "damper"
            };
            return Err(Invalid::new(
                format!("{at}.{missing}"),
                "is required (or give a network)".into(),
            ));
        };
        let spring = positive(&format!("{at}.spring"), spring)?;
        let damper = non_negative(&format!("{at}.damper"), damper)?;
        let Some(inerter) = &self.inerter else {
            let suspension = Suspension::Parallel(ParallelIsd {
                spring,
                damper,
                inertance: 0.0,
            });
            return Ok(Design {
                name: self.name.clone(),
                suspension,
                geometry: None,
                added_mass: AddedMass::default(),
                roles: Roles {
                    spring: Some(ParallelIsd::SPRING),
                    damper: Some(ParallelIsd::DAMPER),
                    inerter: Some(ParallelIsd::INERTER),
                },
                sources: ["spring", "damper", "inerter"].map(String::from).to_vec(),
            });
        };
        let path = format!("{at}.inerter");
        let (inertance, geometry) = inerter.validate(&path)?;
        let mut added_mass = AddedMass::default();
        inerter.carried_mass(&path, &mut added_mass)?;
        let suspension = match inerter.non_ideal(&path, inertance)? {
            // Non-idealities make the layout a network: spring ∥ damper ∥ (non-ideal inerter).
            Some(branch) => Suspension::Network(Network::Parallel(vec![
                Network::Spring(spring),
                Network::Damper(damper),
                branch,
            ])),
            None => Suspension::Parallel(ParallelIsd {
                spring,
                damper,
                inertance,
            }),
        };
        let inerter = match &suspension {
            // spring, damper, then the inerter's branch, whose only inerter it is
            Suspension::Network(n) => n
                .elements()
                .iter()
                .position(|e| e.0 == Element::Inerter)
                .expect("the branch holds the inerter"),
            _ => ParallelIsd::INERTER,
        };
        Ok(Design {
            name: self.name.clone(),
            suspension,
            geometry,
            added_mass,
            roles: Roles {
                spring: Some(ParallelIsd::SPRING),
                damper: Some(ParallelIsd::DAMPER),
                inerter: Some(inerter),
            },
            sources: ["spring".to_string(), "damper".to_string()]
                .into_iter()
                .chain(inerter_sources(
                    self.inerter.as_ref().expect("given"),
                    "inerter",
                ))
                .collect(),
        })
    }
}

/// The sources of a network's leaves, depth first (as [`Network::elements`]).
fn network_sources(n: &NetworkSpec, at: &str, out: &mut Vec<String>) {
    match n {
        NetworkSpec::Parallel(list) | NetworkSpec::Series(list) => {
            let name = if matches!(n, NetworkSpec::Parallel(_)) {
                "parallel"
            } else {
                "series"
            };
            for (i, branch) in list.iter().enumerate() {
                network_sources(branch, &format!("{at}.{name}[{i}]"), out);
            }
        }
        NetworkSpec::Spring(_) => out.push(format!("{at}.spring")),
        NetworkSpec::Damper(_) => out.push(format!("{at}.damper")),
        NetworkSpec::Inerter(InerterLeaf::Inertance(_)) => out.push(format!("{at}.inerter")),
        NetworkSpec::Inerter(InerterLeaf::Inerter(spec)) => {
            out.extend(inerter_sources(spec, &format!("{at}.inerter")))
        }
    }
}

/// The sources of an inerter's leaves in the order [`InerterSpec::non_ideal`]
/// builds them: series stiffness, the inerter itself, parallel damping.
fn inerter_sources(spec: &InerterSpec, at: &str) -> Vec<String> {
    let mut out = Vec::new();
    if spec.series_stiffness.is_some() {
        out.push(format!("{at}.series_stiffness"));
    }
    out.push(at.to_string());
    if spec.parallel_damping.is_some() {
        out.push(format!("{at}.parallel_damping"));
    }
    out
}

/// Most elements (leaves) of one network: far beyond any suspension layout,
/// and a bound on the polynomial algebra a spec can ask for.
pub const MAX_NETWORK_ELEMENTS: usize = 64;

/// Largest relative error of a network's admittance as one polynomial ratio
/// (against its branch-by-branch evaluation, 0.01–10⁵ rad/s) that a spec may
/// have (the six digits every table prints): everyday networks keep 1e-14,
/// eight series spring–inerter branches side by side 2e-8, twelve 7e-4.
const POLYNOMIAL_TOLERANCE: f64 = 1e-6;

impl NetworkSpec {
    /// Number of leaves (springs, dampers, inerters).
    fn elements(&self) -> usize {
        match self {
            NetworkSpec::Parallel(list) | NetworkSpec::Series(list) => {
                list.iter().map(NetworkSpec::elements).sum()
            }
            _ => 1,
        }
    }

    /// The network, every node checked; errors name the node by its path.
    /// `screws` receives the geometry of each ball-screw inerter.
    fn validate(
        &self,
        at: &str,
        added: &mut AddedMass,
        screws: &mut Vec<InerterGeometry>,
    ) -> Result<Network, Invalid> {
        let mut branches = |name: &str, list: &[NetworkSpec]| -> Result<Vec<Network>, Invalid> {
            if list.len() < 2 {
                return Err(Invalid::new(
                    format!("{at}.{name}"),
                    format!(
                        "is degenerate: a {name} node needs at least two branches (got {})",
                        list.len()
                    ),
                ));
            }
            list.iter()
                .enumerate()
                .map(|(i, n)| n.validate(&format!("{at}.{name}[{i}]"), added, screws))
                .collect()
        };
        Ok(match self {
            NetworkSpec::Parallel(list) => Network::Parallel(branches("parallel", list)?),
            NetworkSpec::Series(list) => Network::Series(branches("series", list)?),
            NetworkSpec::Spring(k) => Network::Spring(positive(&format!("{at}.spring"), *k)?),
            NetworkSpec::Damper(c) => Network::Damper(positive(&format!("{at}.damper"), *c)?),
            NetworkSpec::Inerter(InerterLeaf::Inertance(b)) => {
                Network::Inerter(positive(&format!("{at}.inerter"), *b)?)
            }
            NetworkSpec::Inerter(InerterLeaf::Inerter(spec)) => {
                let path = format!("{at}.inerter");
                let (b, geometry) = spec.validate(&path)?;
                let b = positive(&format!("{path}.inertance"), b)?;
                screws.extend(geometry);
                spec.carried_mass(&path, added)?;
                spec.non_ideal(&path, b)?.unwrap_or(Network::Inerter(b))
            }
        })
    }
}

impl InerterSpec {
    /// Adds the flywheel's mass to the mass that carries it, when
    /// `flywheel_mass_on` says which.
    fn carried_mass(&self, at: &str, added: &mut AddedMass) -> Result<(), Invalid> {
        let Some(terminal) = self.flywheel_mass_on else {
            return Ok(());
        };
        let Some(m) = self.flywheel_mass else {
            return Err(Invalid::new(
                format!("{at}.flywheel_mass_on"),
                "needs flywheel_mass (a ball screw with flywheel_mass and flywheel_radius)".into(),
            ));
        };
        match terminal {
            TerminalSpec::Sprung => added.sprung += m,
            TerminalSpec::Unsprung => added.unsprung += m,
        }
        Ok(())
    }

    /// The inerter with its non-idealities as a network (Papageorgiou,
    /// Houghton & Smith 2009): `series(k_s, parallel(b, c_p))`, either part
    /// optional; `None` for an ideal inerter.
    fn non_ideal(&self, at: &str, inertance: f64) -> Result<Option<Network>, Invalid> {
        let ks = self
            .series_stiffness
            .map(|k| positive(&format!("{at}.series_stiffness"), k))
            .transpose()?;
        let cp = self
            .parallel_damping
            .map(|c| positive(&format!("{at}.parallel_damping"), c))
            .transpose()?;
        if (ks.is_some() || cp.is_some()) && inertance <= 0.0 {
            return Err(Invalid::new(
                at.to_string(),
                "non-idealities need a positive inertance".into(),
            ));
        }
        let core = match cp {
            Some(c) => Network::Parallel(vec![Network::Inerter(inertance), Network::Damper(c)]),
            None => Network::Inerter(inertance),
        };
        Ok(match (ks, cp) {
            (None, None) => None,
            (Some(k), _) => Some(Network::Series(vec![Network::Spring(k), core])),
            (None, Some(_)) => Some(core),
        })
    }

    fn validate(&self, at: &str) -> Result<(f64, Option<InerterGeometry>), Invalid> {
        let field = |name: &str| format!("{at}.{name}");
        let geometric = [
            ("pitch", self.pitch),
            ("flywheel_mass", self.flywheel_mass),
            ("flywheel_radius", self.flywheel_radius),
            ("flywheel_inertia", self.flywheel_inertia),
        ];
        if let Some(b) = self.inertance {
            if let Some((name, _)) = geometric.iter().find(|(_, v)| v.is_some()) {
                return Err(Invalid::new(
                    field(name),
                    "cannot be given together with inertance: give the inertance or the ball screw, not both".into(),
                ));
            }
            if self.flywheel_shape.is_some() {
                return Err(Invalid::new(
                    field("flywheel_shape"),
                    "applies only to a ball screw, not to a given inertance".into(),
                ));
            }
            return Ok((non_negative(&field("inertance"), b)?, None));
        }
        let Some(pitch) = self.pitch else {
            return Err(Invalid::new(
                at.to_string(),
                "needs inertance, or pitch with flywheel_mass and flywheel_radius, or pitch with flywheel_inertia".into(),
            ));
        };
        let pitch = positive(&field("pitch"), pitch)?;
        let (inertia, flywheel) = match (
            self.flywheel_inertia,
            self.flywheel_mass,
            self.flywheel_radius,
        ) {
            (Some(i), None, None) => {
                if self.flywheel_shape.is_some() {
                    return Err(Invalid::new(
                        field("flywheel_shape"),
                        "applies only with flywheel_mass and flywheel_radius".into(),
                    ));
                }
                (positive(&field("flywheel_inertia"), i)?, None)
            }
            (Some(_), _, _) => {
                return Err(Invalid::new(
                    field("flywheel_inertia"),
                    "cannot be given together with flywheel_mass or flywheel_radius".into(),
                ));
            }
            (None, Some(m), Some(r)) => {
                let m = positive(&field("flywheel_mass"), m)?;
                let r = positive(&field("flywheel_radius"), r)?;
                let shape = match self.flywheel_shape.unwrap_or(FlywheelShapeSpec::Disc) {
                    FlywheelShapeSpec::Disc => FlywheelShape::Disc,
                    FlywheelShapeSpec::Ring => FlywheelShape::Ring,
                };
                (
                    shape.inertia(m, r),
                    Some(Flywheel {
                        mass: m,
                        radius: r,
                        shape,
                    }),
                )
            }
            (None, None, _) => {
                return Err(Invalid::new(
                    field("flywheel_mass"),
                    "is required with pitch (or give flywheel_inertia)".into(),
                ));
            }
            (None, Some(_), None) => {
                return Err(Invalid::new(
                    field("flywheel_radius"),
                    "is required with flywheel_mass".into(),
                ));
            }
        };
        let geometry = InerterGeometry {
            pitch,
            flywheel_inertia: inertia,
            flywheel,
        };
        Ok((ball_screw_inertance(pitch, inertia), Some(geometry)))
    }
}

impl ReportSpec {
    fn validate(&self, designs: &[Design]) -> Result<Report, Invalid> {
        let index: std::collections::HashMap<&str, usize> = designs
            .iter()
            .enumerate()
            .map(|(i, d)| (d.name.as_str(), i))
            .collect();
        let find = |path: &str, name: &str| {
            index.get(name).copied().ok_or_else(|| {
                let names: Vec<&str> = designs.iter().take(12).map(|d| d.name.as_str()).collect();
                let more = match designs.len().saturating_sub(names.len()) {
                    0 => String::new(),
                    n => format!(" and {n} more"),
                };
                Invalid::new(
                    path.to_string(),
                    format!("names no design {name:?} (the designs are {names:?}{more})"),
                )
            })
        };
        let reference = self
            .reference
            .as_ref()
            .map(|r| find("report.reference", r))
            .transpose()?;
        let paper = match &self.paper {
            None => None,
            Some(p) => {
                let nominal = match &p.nominal {
                    None => None,
                    Some(n) => Some(Nominal {
                        pitch: positive("report.paper.nominal.pitch", n.pitch)?,
                        flywheel_mass: positive(
                            "report.paper.nominal.flywheel_mass",
                            n.flywheel_mass,
                        )?,
                        flywheel_size: positive(
                            "report.paper.nominal.flywheel_size",
                            n.flywheel_size,
                        )?,
                        inertance: positive("report.paper.nominal.inertance", n.inertance)?,
                    }),
                };
                let mut claims = Vec::with_capacity(p.claims.len());
                let mut ids = std::collections::HashSet::with_capacity(p.claims.len());
                for (i, c) in p.claims.iter().enumerate() {
                    let at = format!("report.paper.claims[{i}]");
                    if !ids.insert(c.id.as_str()) {
                        return Err(Invalid::new(
                            format!("{at}.id"),
                            format!("repeats the id {:?}", c.id),
                        ));
                    }
                    if !c.percent.is_finite() {
                        return Err(Invalid::new(
                            format!("{at}.percent"),
                            "must be a number".into(),
                        ));
                    }
                    claims.push(Claim {
                        id: c.id.clone(),
                        design: find(&format!("{at}.design"), &c.design)?,
                        output: match c.quantity {
                            QuantitySpec::SprungDisplacement => Output::SprungDisplacement,
                            QuantitySpec::SprungAcceleration => Output::BodyAcceleration,
                            QuantitySpec::UnsprungDisplacement => Output::UnsprungDisplacement,
                            QuantitySpec::UnsprungAcceleration => Output::UnsprungAcceleration,
                        },
                        percent: c.percent,
                    });
                }
                let sweep = |key: &str,
                             names: &[String],
                             same: &dyn Fn(&Design, &Design) -> bool| {
                    let mut out: Vec<usize> = Vec::with_capacity(names.len());
                    for (i, n) in names.iter().enumerate() {
                        let at = format!("report.paper.{key}[{i}]");
                        let k = find(&at, n)?;
                        let d = &designs[k];
                        if d.suspension.parallel().is_none() || d.geometry.is_none() {
                            return Err(Invalid::new(
                                at,
                                format!(
                                    "{n:?} must be a parallel design with a ball-screw inerter"
                                ),
                            ));
                        }
                        if let Some(&first) = out.first() {
                            if !same(&designs[first], d) {
                                return Err(Invalid::new(
                                    at,
                                    format!(
                                        "{n:?} must differ from {:?} only in what the sweep varies",
                                        designs[first].name
                                    ),
                                ));
                            }
                        }
                        out.push(k);
                    }
                    Ok::<_, Invalid>(out)
                };
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
                let parallel_same = |a: &Design, b: &Design| {
                    let (pa, pb) = (a.suspension.parallel(), b.suspension.parallel());
                    matches!((pa, pb), (Some(x), Some(y)) if x.spring == y.spring && x.damper == y.damper)
                        && a.added_mass == b.added_mass
                };
                let pitch_sweep = sweep("pitch_sweep", &p.pitch_sweep, &|a, b| {
                    parallel_same(a, b)
                        && matches!((a.geometry, b.geometry), (Some(x), Some(y)) if close(x.flywheel_inertia, y.flywheel_inertia))
                })?;
                let mass_sweep = sweep("mass_sweep", &p.mass_sweep, &|a, b| {
                    parallel_same(a, b)
                        && matches!((a.geometry, b.geometry), (Some(x), Some(y))
                            if x.pitch == y.pitch && matches!((x.flywheel, y.flywheel), (Some(f), Some(g)) if f.radius == g.radius && f.shape == g.shape))
                })?;
                if let Some(&k) = mass_sweep.first() {
                    if designs[k].geometry.and_then(|g| g.flywheel).is_none() {
                        return Err(Invalid::new(
                            "report.paper.mass_sweep[0]".into(),
                            "needs flywheel_mass and flywheel_radius".into(),
                        ));
                    }
                }
                let pitch_penalty = match &p.pitch_penalty {
                    None => None,
                    Some(pp) => {
                        let at = "report.paper.pitch_penalty.between";
                        let [below_at, above_at] = pp.between;
                        positive(&format!("{at}[0]"), below_at)?;
                        positive(&format!("{at}[1]"), above_at)?;
                        if below_at <= above_at {
                            return Err(Invalid::new(
                                at.into(),
                                format!(
                                    "the first pitch must be the larger (got {below_at} ≤ {above_at})"
                                ),
                            ));
                        }
                        if pitch_sweep.is_empty() {
                            return Err(Invalid::new(
                                at.into(),
                                "needs the pitch sweep (report.paper.pitch_sweep) it is about"
                                    .into(),
                            ));
                        }
                        Some(PitchPenalty { below_at, above_at })
                    }
                };
                Some(Paper {
                    title: p.title.clone(),
                    nominal,
                    claims,
                    pitch_sweep,
                    mass_sweep,
                    pitch_penalty,
                })
            }
        };
        let optimise = match &self.optimise {
            None => None,
            Some(o) => {
                let design = find("report.optimise.design", &o.design)?;
                let roles = designs[design].roles;
                let paths = designs[design]
                    .network()
                    .ok_or_else(|| {
                        Invalid::new(
                            "report.optimise.design".to_string(),
                            format!(
                                "{:?} is a rational admittance: it has no elements to optimise",
                                designs[design].name
                            ),
                        )
                    })?
                    .leaf_paths();
                let objective = crate::parse_objective(&o.objective)
                    .map_err(|e| Invalid::new("report.optimise.objective".to_string(), e))?;
                let interval = |field: &str, [lo, hi]: [f64; 2], least: f64| {
                    if lo.is_finite() && hi.is_finite() && lo >= least && hi > lo {
                        Ok((lo, hi))
                    } else {
                        let bound = if least > 0.0 { "0 < min" } else { "0 ≤ min" };
                        Err(Invalid::new(
                            format!("report.optimise.{field}"),
                            format!("must be [min, max] with {bound} < max (got [{lo}, {hi}])"),
                        ))
                    }
                };
                let flywheel = |field: &str| {
                    designs[design].geometry.and_then(|g| g.flywheel).ok_or_else(|| {
                        Invalid::new(
                            format!("report.optimise.{field}"),
                            format!(
                                "needs a design with a ball screw and flywheel_mass and flywheel_radius \
                                 ({:?} has none); or give inertance",
                                designs[design].name
                            ),
                        )
                    })
                };
                let bounds = match (o.inertance, o.pitch, &o.pitch_catalogue, o.flywheel_mass) {
                    (None, None, None, None) => None,
                    (Some(b), None, None, None) => {
                        let (lo, hi) = interval("inertance", b, 0.0)?;
                        Some(OptimiseBounds::Inertance(lo, hi))
                    }
                    (None, Some(p), None, Some(m)) => Some(OptimiseBounds::BallScrew {
                        flywheel: flywheel("pitch")?,
                        pitch: interval("pitch", p, f64::MIN_POSITIVE)?,
                        flywheel_mass: interval("flywheel_mass", m, f64::MIN_POSITIVE)?,
                    }),
                    (None, None, Some(pitches), Some(m)) => {
                        if let Some((k, p)) = pitches
                            .iter()
                            .enumerate()
                            .find(|(_, p)| !(p.is_finite() && **p > 0.0))
                        {
                            return Err(Invalid::new(
                                format!("report.optimise.pitch_catalogue[{k}]"),
                                format!("must be a positive pitch in metres (got {p})"),
                            ));
                        }
                        if pitches.is_empty() {
                            return Err(Invalid::new(
                                "report.optimise.pitch_catalogue".into(),
                                "must list at least one pitch".into(),
                            ));
                        }
                        Some(OptimiseBounds::Catalogue {
                            flywheel: flywheel("pitch_catalogue")?,
                            pitches: pitches.clone(),
                            flywheel_mass: interval("flywheel_mass", m, f64::MIN_POSITIVE)?,
                        })
                    }
                    (None, Some(_), Some(_), _) => {
                        return Err(Invalid::new(
                            "report.optimise.pitch_catalogue".into(),
                            "cannot be given with pitch (give one or the other)".into(),
                        ));
                    }
                    (None, Some(_), None, None) | (None, None, Some(_), None) => {
                        return Err(Invalid::new(
                            "report.optimise".into(),
                            format!(
                                "gives {} without flywheel_mass (give both, or inertance)",
                                if o.pitch.is_some() {
                                    "pitch"
                                } else {
                                    "pitch_catalogue"
                                }
                            ),
                        ));
                    }
                    (None, None, None, Some(_)) => {
                        return Err(Invalid::new(
                            "report.optimise".into(),
                            "gives flywheel_mass without pitch (give both, or inertance)".into(),
                        ));
                    }
                    (Some(_), ..) => {
                        return Err(Invalid::new(
                            "report.optimise.inertance".into(),
                            "cannot be given with pitch, pitch_catalogue or flywheel_mass (give one or the other)"
                                .into(),
                        ));
                    }
                };
                let missing = |field: &str, what: &str| {
                    Invalid::new(
                        format!("report.optimise.{field}"),
                        format!(
                            "{:?} has no single {what} to bound (bound a network's elements by path in \
                             `elements`; its elements: {paths:?})",
                            designs[design].name
                        ),
                    )
                };
                let mut free: Vec<String> = Vec::new();
                let bounds = match bounds {
                    None => None,
                    Some(b) => {
                        let names: &[&str] = match b {
                            OptimiseBounds::Inertance(..) => &["inertance"],
                            OptimiseBounds::BallScrew { .. } => &["pitch", "flywheel_mass"],
                            OptimiseBounds::Catalogue { .. } => {
                                &["pitch_catalogue", "flywheel_mass"]
                            }
                        };
                        free.extend(names.iter().map(|n| n.to_string()));
                        Some((
                            roles.inerter.ok_or_else(|| missing(names[0], "inerter"))?,
                            b,
                        ))
                    }
                };
                let mut elements: Vec<(usize, (f64, f64))> = Vec::new();
                for (field, leaf, least, bound) in [
                    ("spring", roles.spring, f64::MIN_POSITIVE, o.spring),
                    ("damper", roles.damper, 0.0, o.damper),
                ] {
                    if let Some(b) = bound {
                        let leaf = leaf.ok_or_else(|| missing(field, field))?;
                        elements.push((leaf, interval(field, b, least)?));
                        free.push(field.into());
                    }
                }
                for (path, &b) in &o.elements {
                    let field = format!("elements.{path}");
                    let Some(leaf) = paths.iter().position(|p| p == path) else {
                        return Err(Invalid::new(
                            format!("report.optimise.{field}"),
                            format!(
                                "{:?} has no element {path:?} (its elements: {paths:?})",
                                designs[design].name
                            ),
                        ));
                    };
                    let taken = elements.iter().any(|e| e.0 == leaf)
                        || bounds.as_ref().is_some_and(|(l, _)| *l == leaf);
                    if taken {
                        return Err(Invalid::new(
                            format!("report.optimise.{field}"),
                            "is bounded twice (also as spring, damper or the inerter)".into(),
                        ));
                    }
                    elements.push((leaf, interval(&field, b, 0.0)?));
                    free.push(path.clone());
                }
                if free.is_empty() {
                    return Err(Invalid::new(
                        "report.optimise".into(),
                        "must free something: inertance (or pitch and flywheel_mass), spring, damper or elements"
                            .into(),
                    ));
                }
                let constraints = o
                    .constraints
                    .iter()
                    .enumerate()
                    .map(|(k, c)| {
                        crate::parse_constraint(c).map_err(|e| {
                            Invalid::new(format!("report.optimise.constraints[{k}]"), e)
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let reference = o
                    .reference
                    .as_ref()
                    .map(|r| find("report.optimise.reference", r))
                    .transpose()?;
                let mass = |field: &str, b: Option<[f64; 2]>| {
                    b.map(|b| interval(field, b, f64::MIN_POSITIVE)).transpose()
                };
                let payload = [
                    mass("sprung_mass", o.sprung_mass)?,
                    mass("unsprung_mass", o.unsprung_mass)?,
                ];
                Some(ReportOptimise {
                    design,
                    objective,
                    bounds,
                    elements,
                    free,
                    constraints,
                    reference,
                    payload,
                })
            }
        };
        let layouts = match &self.layouts {
            None => None,
            Some(l) => {
                let objective: Measure = l
                    .objective
                    .as_deref()
                    .unwrap_or(Measure::Comfort.name())
                    .parse()
                    .map_err(|e: isd_tf::UnknownMeasure| {
                        Invalid::new("report.layouts.objective".to_string(), e.to_string())
                    })?;
                let range = |key: &str,
                             v: Option<[f64; 2]>,
                             default: (f64, f64)|
                 -> Result<(f64, f64), Invalid> {
                    let [lo, hi] = v.unwrap_or([default.0, default.1]);
                    if lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo {
                        Ok((lo, hi))
                    } else {
                        Err(Invalid::new(
                            format!("report.layouts.{key}"),
                            format!("must be [min, max] with 0 ≤ min < max (got [{lo}, {hi}])"),
                        ))
                    }
                };
                let (lo, hi) = range("static_stiffness", Some(l.static_stiffness), (0.0, 0.0))?;
                if lo <= 0.0 {
                    return Err(Invalid::new(
                        "report.layouts.static_stiffness".into(),
                        "must be positive".into(),
                    ));
                }
                let n = l.points.unwrap_or(12);
                if !(2..=100).contains(&n) {
                    return Err(Invalid::new(
                        "report.layouts.points".into(),
                        format!("must be from 2 to 100 (got {n})"),
                    ));
                }
                Some(ReportLayouts {
                    objective,
                    levels: (0..n)
                        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                        .collect(),
                    springs: range("springs", l.springs, LAYOUT_BOUNDS[0])?,
                    dampers: range("dampers", l.dampers, LAYOUT_BOUNDS[1])?,
                    inerters: range("inerters", l.inerters, LAYOUT_BOUNDS[2])?,
                })
            }
        };
        let limit = match &self.limit {
            None => None,
            Some(l) => {
                let at = |key: &str| format!("report.limit.{key}");
                let objective: Measure = match &l.objective {
                    Some(o) => o.parse().map_err(|e: isd_tf::UnknownMeasure| {
                        Invalid::new(at("objective"), e.to_string())
                    })?,
                    None => layouts.as_ref().map_or(Measure::Comfort, |l| l.objective),
                };
                if objective == Measure::Travel {
                    return Err(Invalid::new(
                        at("objective"),
                        "travel alone has no passive limit above 0: choose another measure".into(),
                    ));
                }
                let levels = match (l.static_stiffness, &layouts) {
                    (Some([lo, hi]), _) => {
                        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                            return Err(Invalid::new(
                                at("static_stiffness"),
                                format!("must be [min, max] with 0 < min < max (got [{lo}, {hi}])"),
                            ));
                        }
                        let n = l.points.unwrap_or(12);
                        if !(2..=50).contains(&n) {
                            return Err(Invalid::new(
                                at("points"),
                                format!("must be from 2 to 50 (got {n})"),
                            ));
                        }
                        (0..n)
                            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                            .collect()
                    }
                    (None, Some(layouts)) if l.points.is_none() => layouts.levels.clone(),
                    (None, Some(_)) => {
                        return Err(Invalid::new(
                            at("points"),
                            "needs static_stiffness beside it (without, the layouts' levels are taken)".into(),
                        ));
                    }
                    (None, None) => {
                        return Err(Invalid::new(
                            at("static_stiffness"),
                            "is required without report.layouts, whose levels it takes otherwise"
                                .into(),
                        ));
                    }
                };
                let basis = l.basis.unwrap_or(64);
                if !(16..=256).contains(&basis) {
                    return Err(Invalid::new(
                        at("basis"),
                        format!("must be from 16 to 256 (got {basis})"),
                    ));
                }
                Some(ReportLimit {
                    objective,
                    levels,
                    dampers: layouts.as_ref().map_or(LAYOUT_BOUNDS[1], |l| l.dampers),
                    basis,
                })
            }
        };
        Ok(Report {
            reference,
            paper,
            optimise,
            layouts,
            limit,
        })
    }
}
