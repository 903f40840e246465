//! A paper's step-response claims checked in the model, under the readings a
//! careful reader would try; the paper's nominal inertance checked for
//! consistency; and the pitch at which the body acceleration returns to the
//! passive value, found as the root of a polynomial in the inertance.

use isd_spec::{Design, Model, Paper};
use isd_tf::{
    MultiPoly, Output, PEAK_OUTPUTS, ParallelIsd, Poly, QuarterCar, StepInput, ball_screw_inertance,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// A claim counts as reproduced when the model's change has the paper's
/// sign and lies within this many percentage points of it, or within
/// [`RELATIVE`] of it, whichever is wider (papers round to 0.1 %, and
/// numbers read off a plot are good to about a point).
pub const POINTS: f64 = 1.0;
/// See [`POINTS`].
pub const RELATIVE: f64 = 0.1;

/// The ways the step response is read: the model as written and the
/// alternatives, each a percent change against the reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reading {
    /// Peak `sup |y|` over `(0, T]`, tyre damper fed by the road velocity (seed eq. 2 as written).
    Peak,
    /// Peak, with the road acting through the tyre spring only.
    PeakTyreSpringInput,
    /// Energy `∫_{0⁺}^∞ y² dt` (accelerations): the squared H2 norm of the strictly proper part.
    Energy,
    /// Energy, road through the tyre spring only.
    EnergyTyreSpringInput,
    /// r.m.s. over the simulated window `(0, T]`.
    WindowRms,
    /// Window r.m.s., road through the tyre spring only.
    WindowRmsTyreSpringInput,
}

impl Reading {
    /// Every reading, in table order.
    pub const ALL: [Reading; 6] = [
        Reading::Peak,
        Reading::PeakTyreSpringInput,
        Reading::Energy,
        Reading::EnergyTyreSpringInput,
        Reading::WindowRms,
        Reading::WindowRmsTyreSpringInput,
    ];

    /// Its JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Reading::Peak => "peak",
            Reading::PeakTyreSpringInput => "peak_tyre_spring_input",
            Reading::Energy => "energy",
            Reading::EnergyTyreSpringInput => "energy_tyre_spring_input",
            Reading::WindowRms => "window_rms",
            Reading::WindowRmsTyreSpringInput => "window_rms_tyre_spring_input",
        }
    }
}

/// Every reading of the four step-response outputs of one design, in
/// [`PEAK_OUTPUTS`] order; `None` where undefined (the energy of a
/// displacement, which settles at the step height) or not computable.
#[derive(Debug, Clone, PartialEq)]
pub struct Readings(pub BTreeMap<Reading, [Option<f64>; 4]>);

impl Readings {
    /// All readings of a quarter car under the step.
    pub fn of(car: &QuarterCar, step: &StepInput) -> Self {
        let cars = [car.clone(), car.clone().road_through_tyre_spring()];
        let mut map = BTreeMap::new();
        for (i, car) in cars.iter().enumerate() {
            let response = car.step_response(&PEAK_OUTPUTS, step);
            let peaks = response.as_ref().ok().and_then(|r| r.peaks().ok());
            let peak: [Option<f64>; 4] =
                std::array::from_fn(|k| peaks.as_ref().map(|p| p[k].value));
            let rms: [Option<f64>; 4] = std::array::from_fn(|k| {
                response
                    .as_ref()
                    .ok()
                    .map(|r| (r.integral_of_square(k) / r.duration()).max(0.0).sqrt())
            });
            let energy: [Option<f64>; 4] = std::array::from_fn(|k| {
                car.step_energy(PEAK_OUTPUTS[k])
                    .ok()
                    .map(|e| e * step.height * step.height)
            });
            let (p, e, w) = if i == 0 {
                (Reading::Peak, Reading::Energy, Reading::WindowRms)
            } else {
                (
                    Reading::PeakTyreSpringInput,
                    Reading::EnergyTyreSpringInput,
                    Reading::WindowRmsTyreSpringInput,
                )
            };
            map.insert(p, peak);
            map.insert(e, energy);
            map.insert(w, rms);
        }
        Readings(map)
    }
}

/// `100·(x/reference − 1)`.
pub fn change(x: f64, reference: f64) -> f64 {
    100.0 * (x / reference - 1.0)
}

/// Whether `model` reproduces `paper` (percent changes).
pub fn reproduces(model: f64, paper: f64) -> bool {
    model.signum() == paper.signum() && (model - paper).abs() <= POINTS.max(RELATIVE * paper.abs())
}

/// One claim checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimDoc {
    /// Identifier.
    pub id: String,
    /// The design.
    pub design: String,
    /// The quantity (`sprung_displacement`, `sprung_acceleration`, …).
    pub quantity: &'static str,
    /// The paper's change against the reference (%).
    pub paper_percent: f64,
    /// The model's change, as written (peak, tyre damper fed by the road velocity) (%).
    pub model_percent: Option<f64>,
    /// Whether the model as written reproduces it (same sign, within
    /// max(1 point, 10 %)).
    pub reproduced: bool,
    /// The change under every reading (%).
    pub readings: BTreeMap<&'static str, Option<f64>>,
    /// The readings that reproduce it.
    pub reproduced_by: Vec<&'static str>,
    /// What the numbers say.
    pub note: String,
}

/// The quantity names of [`PEAK_OUTPUTS`].
pub const QUANTITIES: [&str; 4] = [
    "sprung_displacement",
    "sprung_acceleration",
    "unsprung_displacement",
    "unsprung_acceleration",
];

fn quantity_index(o: Output) -> usize {
    PEAK_OUTPUTS
        .iter()
        .position(|p| *p == o)
        .expect("claims are about the four step outputs")
}

/// Checks every claim; `readings[i]` belongs to design `i`.
pub fn claims(
    model: &Model,
    paper: &Paper,
    reference: usize,
    readings: &[Readings],
) -> Vec<ClaimDoc> {
    paper
        .claims
        .iter()
        .map(|c| {
            let k = quantity_index(c.output);
            let percent = |r: Reading| -> Option<f64> {
                let x = readings[c.design].0.get(&r)?[k]?;
                let x0 = readings[reference].0.get(&r)?[k]?;
                (x0 > 0.0).then(|| change(x, x0))
            };
            let values: BTreeMap<&'static str, Option<f64>> = Reading::ALL
                .iter()
                .map(|&r| (r.name(), percent(r)))
                .collect();
            let model_percent = percent(Reading::Peak);
            let reproduced = model_percent.is_some_and(|m| reproduces(m, c.percent));
            let reproduced_by: Vec<&'static str> = Reading::ALL
                .iter()
                .filter(|r| percent(**r).is_some_and(|m| reproduces(m, c.percent)))
                .map(|r| r.name())
                .collect();
            let closest = Reading::ALL
                .iter()
                .filter_map(|&r| percent(r).map(|m| (r, m)))
                .min_by(|a, b| (a.1 - c.percent).abs().total_cmp(&(b.1 - c.percent).abs()));
            let fmt = |m: f64| format!("{m:+.1} %");
            let note = match (model_percent, reproduced, reproduced_by.as_slice(), closest) {
                (Some(m), true, _, _) => format!(
                    "reproduced: the model as written gives {} against the paper's {}",
                    fmt(m),
                    fmt(c.percent)
                ),
                (Some(m), false, [], Some((r, x))) => format!(
                    "not reproduced by any reading: as written {}, closest {} ({}), paper {}",
                    fmt(m),
                    fmt(x),
                    r.name(),
                    fmt(c.percent)
                ),
                (Some(m), false, by, _) => format!(
                    "not reproduced as written ({}, paper {}); reproduced by {}",
                    fmt(m),
                    fmt(c.percent),
                    by.join(", ")
                ),
                (None, ..) => "the model's step response could not be computed".into(),
            };
            ClaimDoc {
                id: c.id.clone(),
                design: model.designs[c.design].name.clone(),
                quantity: QUANTITIES[k],
                paper_percent: c.percent,
                model_percent,
                reproduced,
                readings: values,
                reproduced_by,
                note,
            }
        })
        .collect()
}

/// The paper's nominal inertance against its own ball screw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NominalDoc {
    /// Stated pitch (m).
    pub pitch: f64,
    /// Stated flywheel mass (kg).
    pub flywheel_mass: f64,
    /// Stated flywheel size (m), called a radius by the paper.
    pub flywheel_size: f64,
    /// The inertance the paper states (kg).
    pub stated_inertance: f64,
    /// `(2π/p)²·½mr²` with the size as the radius of a solid disc (kg).
    pub inertance_size_as_radius: f64,
    /// The same with the size as the diameter (kg).
    pub inertance_size_as_diameter: f64,
    /// `(2π/p)²·mr²` with the size as the radius of a thin ring (kg).
    pub inertance_ring_size_as_radius: f64,
    /// Whether any of these is within 5 % of the stated inertance.
    pub consistent: bool,
    /// What follows.
    pub note: String,
}

/// Checks the nominal numbers `[pitch, mass, size, inertance]`.
pub fn nominal(n: isd_spec::Nominal) -> NominalDoc {
    let (pitch, mass, size, stated) = (n.pitch, n.flywheel_mass, n.flywheel_size, n.inertance);
    let b = |inertia: f64| ball_screw_inertance(pitch, inertia);
    let radius = b(0.5 * mass * size * size);
    let diameter = b(0.5 * mass * 0.25 * size * size);
    let ring = b(mass * size * size);
    let off = |x: f64| change(x, stated);
    let within = |x: f64| off(x).abs() <= 5.0;
    let consistent = within(radius) || within(diameter) || within(ring);
    let note = format!(
        "with the stated {:.0} mm pitch and {} kg flywheel, a solid disc of radius {:.1} cm gives {radius:.1} kg \
         ({:+.0} % from the stated {stated} kg), a thin ring of that radius {ring:.1} kg ({:+.0} %), and a disc of \
         diameter {:.1} cm {diameter:.1} kg ({:+.1} %): {}",
        pitch * 1e3,
        mass,
        size * 100.0,
        off(radius),
        off(ring),
        size * 100.0,
        off(diameter),
        if within(diameter) && !within(radius) {
            "the stated inertance follows only if the stated radius is the diameter, and then to a few per cent"
        } else if consistent {
            "the stated inertance follows from the stated geometry"
        } else {
            "the stated inertance does not follow from the stated geometry under any of these readings"
        }
    );
    NominalDoc {
        pitch,
        flywheel_mass: mass,
        flywheel_size: size,
        stated_inertance: stated,
        inertance_size_as_radius: radius,
        inertance_size_as_diameter: diameter,
        inertance_ring_size_as_radius: ring,
        consistent,
        note,
    }
}

/// Where one body-acceleration measure comes back to the reference value
/// along the pitch sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossingDoc {
    /// Inertance at the crossing (kg); `null` when the measure never returns to the reference value.
    pub crossing_inertance: Option<f64>,
    /// Pitch at the crossing (m), `b·p²` held at the sweep's value.
    pub crossing_pitch: Option<f64>,
    /// The measure's change at the claim's smaller pitch (%): 10 mm in the
    /// seed paper, whence the key's name.
    pub value_at_10mm_percent: Option<f64>,
    /// Every positive inertance where the measure equals the reference value (kg), ascending.
    pub all_crossings_inertance: Vec<f64>,
    /// How the crossing was found.
    pub method: String,
    /// What it means for the paper's claim.
    pub note: String,
}

/// A paper's claimed pitch penalty checked by three measures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchPenaltyDoc {
    /// The pitch where the paper says the body acceleration is still below the reference (m).
    pub claimed_below_at_pitch: f64,
    /// The pitch where it says it is above (m).
    pub claimed_above_at_pitch: f64,
    /// `b·p²` of the sweep (kg·m²).
    pub inertance_times_pitch_squared: f64,
    /// Step-response energy of the body acceleration after `t = 0⁺`.
    pub step_energy: CrossingDoc,
    /// Peak body acceleration after the step.
    pub step_peak: CrossingDoc,
    /// ISO 2631-1 weighted r.m.s. body acceleration on the spec's road.
    pub comfort_iso2631: CrossingDoc,
    /// The verdict on the paper's claim.
    pub verdict: String,
}

/// The pitch sweep's common design: its parallel layout with the inerter
/// free, and `K = b·p²`.
pub struct PitchSweep<'m> {
    model: &'m Model,
    design: &'m Design,
    base: ParallelIsd,
    /// `b·p²` (kg·m²).
    pub k: f64,
}

impl<'m> PitchSweep<'m> {
    /// From the paper's pitch sweep (validated: parallel ball-screw designs
    /// with one flywheel inertia); `None` without one.
    pub fn new(model: &'m Model, paper: &Paper) -> Option<Self> {
        let design = &model.designs[*paper.pitch_sweep.first()?];
        let base = design.suspension.parallel()?;
        let g = design.geometry?;
        Some(Self {
            model,
            design,
            base,
            k: 4.0 * PI * PI * g.flywheel_inertia,
        })
    }

    /// The quarter car at inertance `b`.
    pub fn car(&self, b: f64) -> QuarterCar {
        let d = ParallelIsd {
            inertance: b,
            ..self.base
        };
        QuarterCar::new(&self.model.vehicle_for(self.design), &d.admittance())
    }

    /// Inertance at pitch `p`.
    pub fn inertance(&self, pitch: f64) -> f64 {
        self.k / (pitch * pitch)
    }

    /// Pitch at inertance `b`.
    pub fn pitch(&self, b: f64) -> f64 {
        (self.k / b).sqrt()
    }

    /// The quarter car with `b = scale·x` symbolic in `x`.
    fn symbolic(&self, scale: f64) -> QuarterCar<MultiPoly> {
        let net = self.base.network();
        QuarterCar::with_ring(
            &self.model.vehicle_for(self.design),
            &net.symbolic_admittance(&[(ParallelIsd::INERTER, 0.0, scale)]),
        )
    }
}

/// The coefficients of a one-variable polynomial, ascending.
fn univariate(p: &MultiPoly) -> Vec<f64> {
    let mut c = Vec::new();
    for (m, v) in p.terms() {
        let e = m.first().copied().unwrap_or(0) as usize;
        if c.len() <= e {
            c.resize(e + 1, 0.0);
        }
        c[e] += v;
    }
    c
}

/// Positive real roots (in `x`) of `num − level·den`, ascending; the root
/// `x = 0` (the reference is the same design without inerter, where the
/// two sides agree identically) is removed exactly first.
fn crossings(num: &MultiPoly, den: &MultiPoly, level: f64, structural_zero: bool) -> Vec<f64> {
    let (n, d) = (univariate(num), univariate(den));
    let len = n.len().max(d.len());
    let mut c: Vec<f64> = (0..len)
        .map(|i| n.get(i).copied().unwrap_or(0.0) - level * d.get(i).copied().unwrap_or(0.0))
        .collect();
    let big = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if structural_zero && c[0].abs() <= 1e-9 * big {
        c[0] = 0.0;
    }
    let Some(roots) = Poly::new(c).roots() else {
        return Vec::new();
    };
    let mut out: Vec<f64> = roots
        .iter()
        .filter(|z| z.re > 1e-9 && z.im.abs() <= 1e-7 * z.norm())
        .map(|z| z.re)
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// The three crossings along the sweep; `reference` is the reference design.
pub fn pitch_penalty(
    sweep: &PitchSweep,
    reference: &Design,
    claim: isd_spec::PitchPenalty,
) -> Option<PitchPenaltyDoc> {
    let model = sweep.model;
    let reference_car = QuarterCar::new(
        &model.vehicle_for(reference),
        &reference.suspension.admittance(),
    );
    let structural = reference.suspension.parallel()
        == Some(ParallelIsd {
            inertance: 0.0,
            ..sweep.base
        })
        && model.vehicle_for(reference) == model.vehicle_for(sweep.design);
    // b is expanded as b10·x, x of unit size across the sweep; b10 is the
    // inertance at the claim's smaller pitch.
    let b10 = sweep.inertance(claim.above_at);
    let scale = b10;
    let sym = sweep.symbolic(scale);
    let body = Output::BodyAcceleration;
    let pitch_of = |b: f64| sweep.pitch(b);

    // Step energy: exact rational in b.
    let energy_ref = reference_car.step_energy(body).ok()?;
    let energy = sym.step_energy_rational(body).ok()?;
    let roots = crossings(&energy.num, &energy.den, energy_ref, structural);
    let step_energy = crossing_doc(
        roots.iter().map(|x| x * scale).collect(),
        sweep
            .car(b10)
            .step_energy(body)
            .ok()
            .map(|e| change(e, energy_ref)),
        "positive real roots of N(b) − E_passive·D(b) = 0, with E(b) = N(b)/D(b) the exact step energy of the body \
         acceleration after t = 0⁺ (companion-matrix eigenvalues, Newton-polished)",
        pitch_of,
        claim,
    );

    // ISO 2631-1 comfort: exact rational in b, squared.
    let road = model.road;
    let iso = isd_tf::Measure::ComfortIso2631;
    let iso_ref = reference_car.rms(iso, &road).ok()?;
    let iso_sym = sym.squared_rms_rational(iso, &road).ok()?;
    let roots = crossings(&iso_sym.num, &iso_sym.den, iso_ref * iso_ref, structural);
    let comfort_iso2631 = crossing_doc(
        roots.iter().map(|x| x * scale).collect(),
        sweep
            .car(b10)
            .rms(iso, &road)
            .ok()
            .map(|j| change(j, iso_ref)),
        "positive real roots of N(b) − J_passive²·D(b) = 0, with J(b)² = N(b)/D(b) the exact squared Wk-weighted \
         r.m.s. body acceleration on the spec's road",
        pitch_of,
        claim,
    );

    // Step peak: a supremum over time, not rational in b.
    let step = model.step;
    let peak = |car: &QuarterCar| {
        car.step_response(&[body], &step)
            .ok()
            .and_then(|r| r.peaks().ok())
            .map(|p| p[0].value)
    };
    let peak_ref = peak(&reference_car)?;
    let f = |b: f64| peak(&sweep.car(b)).map(|v| v - peak_ref);
    let mut sweep_b: Vec<f64> = (1..=10).rev().map(|k| b10 * 0.5f64.powi(k)).collect();
    sweep_b.extend([0.0625, 0.111, 0.25, 1.0].map(|x| b10 * x));
    sweep_b.sort_by(f64::total_cmp);
    let values: Vec<Option<f64>> = sweep_b.iter().map(|&b| f(b)).collect();
    let mut roots = Vec::new();
    for i in 1..sweep_b.len() {
        if let (Some(lo), Some(hi)) = (values[i - 1], values[i]) {
            if lo.signum() != hi.signum() {
                let (mut a, mut c, mut fa) = (sweep_b[i - 1], sweep_b[i], lo);
                for _ in 0..200 {
                    let m = 0.5 * (a + c);
                    let Some(fm) = f(m) else { break };
                    if fm.signum() == fa.signum() {
                        a = m;
                        fa = fm;
                    } else {
                        c = m;
                    }
                    if c - a <= 1e-12 * c {
                        break;
                    }
                }
                roots.push(0.5 * (a + c));
            }
        }
    }
    let step_peak = crossing_doc(
        roots,
        peak(&sweep.car(b10)).map(|v| change(v, peak_ref)),
        "the peak is a supremum over time, not a rational function of b: root of peak(b) − peak_passive by \
         bisection to 1e-12 relative, bracketed by sign changes at pitches from the claim's smaller one to 32 times it \
         (each value the exact modal peak)",
        pitch_of,
        claim,
    );
    let verdict = penalty_verdict(
        &[
            ("step energy", &step_energy),
            ("step peak", &step_peak),
            (isd_tf::Measure::ComfortIso2631.name(), &comfort_iso2631),
        ],
        claim,
    );
    Some(PitchPenaltyDoc {
        claimed_below_at_pitch: claim.below_at,
        claimed_above_at_pitch: claim.above_at,
        inertance_times_pitch_squared: sweep.k,
        step_energy,
        step_peak,
        comfort_iso2631,
        verdict,
    })
}

fn crossing_doc(
    roots: Vec<f64>,
    at_10mm: Option<f64>,
    method: &str,
    pitch_of: impl Fn(f64) -> f64,
    claim: isd_spec::PitchPenalty,
) -> CrossingDoc {
    let first = roots.first().copied();
    let (hi, lo) = (mm(claim.below_at), mm(claim.above_at));
    let note = match first {
        Some(b) => {
            let p = pitch_of(b) * 1e3;
            let place = if p > claim.below_at * 1e3 {
                format!(
                    "above {hi} mm: the measure is already above the passive value at the paper's {hi} mm"
                )
            } else if p > claim.above_at * 1e3 {
                format!("between {hi} and {lo} mm, where the paper places the penalty")
            } else {
                format!("below {lo} mm: the measure is still below the passive value at {lo} mm")
            };
            format!("returns to the passive value at b = {b:.2} kg, pitch {p:.2} mm, {place}")
        }
        None => "never returns to the passive value for any positive inertance".into(),
    };
    CrossingDoc {
        crossing_inertance: first,
        crossing_pitch: first.map(&pitch_of),
        value_at_10mm_percent: at_10mm,
        all_crossings_inertance: roots,
        method: method.into(),
        note,
    }
}

/// A pitch in millimetres for text: `20`, `12.5`.
fn mm(pitch: f64) -> String {
    crate::num(
        format!("{:.6e}", pitch * 1e3)
            .parse()
            .unwrap_or(pitch * 1e3),
    )
}

fn penalty_verdict(measures: &[(&str, &CrossingDoc)], claim: isd_spec::PitchPenalty) -> String {
    let agree: Vec<&str> = measures
        .iter()
        .filter(|(_, c)| {
            c.crossing_pitch
                .is_some_and(|p| p < claim.below_at && p > claim.above_at)
        })
        .map(|(n, _)| *n)
        .collect();
    let parts: Vec<String> = measures
        .iter()
        .map(|(n, c)| match c.crossing_pitch {
            Some(p) => format!("{n} crosses at {:.2} mm", p * 1e3),
            None => format!("{n} never crosses"),
        })
        .collect();
    let (hi, lo) = (mm(claim.below_at), mm(claim.above_at));
    let said = format!(
        "The paper's claim (acceleration below passive down to {hi} mm, above it at {lo} mm)"
    );
    let head = if agree.is_empty() {
        format!("{said} holds under none of the three measures")
    } else {
        format!("{said} holds under {}", agree.join(" and "))
    };
    format!("{head}: {}.", parts.join("; "))
}

/// Points of a curve against pitch or flywheel mass: `(x, percent change)`.
pub type Curve = Vec<(f64, f64)>;

/// Changes against `reference` along the pitch sweep, pitches log-spaced
/// over `[lo, hi]` (m): body displacement and acceleration peaks, step
/// energy and ISO 2631 comfort.
pub fn pitch_curves(
    sweep: &PitchSweep,
    reference: &Design,
    lo: f64,
    hi: f64,
    n: usize,
) -> [Curve; 4] {
    let model = sweep.model;
    let reference_car = QuarterCar::new(
        &model.vehicle_for(reference),
        &reference.suspension.admittance(),
    );
    let pitches: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    curves(&reference_car, model, &pitches, |p| {
        sweep.car(sweep.inertance(p))
    })
}

/// The same four curves against anything that sets the quarter car.
pub fn curves(
    reference: &QuarterCar,
    model: &Model,
    xs: &[f64],
    car_at: impl Fn(f64) -> QuarterCar,
) -> [Curve; 4] {
    let step = model.step;
    let iso = isd_tf::Measure::ComfortIso2631;
    let peaks = |car: &QuarterCar| {
        car.step_response(
            &[Output::SprungDisplacement, Output::BodyAcceleration],
            &step,
        )
        .ok()
        .and_then(|r| r.peaks().ok())
        .map(|p| [p[0].value, p[1].value])
    };
    let Some(p0) = peaks(reference) else {
        return Default::default();
    };
    let e0 = reference.step_energy(Output::BodyAcceleration).ok();
    let j0 = reference.rms(iso, &model.road).ok();
    let mut out: [Curve; 4] = Default::default();
    for &x in xs {
        let car = car_at(x);
        if let Some(p) = peaks(&car) {
            out[0].push((x, change(p[0], p0[0])));
            out[1].push((x, change(p[1], p0[1])));
        }
        if let (Some(e0), Ok(e)) = (e0, car.step_energy(Output::BodyAcceleration)) {
            out[2].push((x, change(e, e0)));
        }
        if let (Some(j0), Ok(j)) = (j0, car.rms(iso, &model.road)) {
            out[3].push((x, change(j, j0)));
        }
    }
    out
}

/// Claims about designs with the same dynamics (same vehicle, spring,
/// damper and inertance), which must agree with one another.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConsistencyDoc {
    /// The quantity.
    pub quantity: &'static str,
    /// The shared inertance (kg).
    pub inertance: f64,
    /// The claims, by id.
    pub claims: Vec<String>,
    /// Their paper values (%).
    pub paper_percents: Vec<f64>,
    /// The model's one value (%), as written.
    pub model_percent: Option<f64>,
    /// Whether the paper's values agree within 2·[`POINTS`].
    pub consistent: bool,
}

/// Groups the claims by dynamics and quantity; only groups of two or more.
pub fn consistency(model: &Model, paper: &Paper, checked: &[ClaimDoc]) -> Vec<ConsistencyDoc> {
    let same = |a: usize, b: usize| {
        let (da, db) = (&model.designs[a], &model.designs[b]);
        match (da.suspension.parallel(), db.suspension.parallel()) {
            (Some(x), Some(y)) => {
                x.spring == y.spring
                    && x.damper == y.damper
                    && (x.inertance - y.inertance).abs()
                        <= 1e-9 * x.inertance.abs().max(y.inertance.abs())
                    && model.vehicle_for(da) == model.vehicle_for(db)
            }
            _ => a == b,
        }
    };
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, c) in paper.claims.iter().enumerate() {
        match groups.iter_mut().find(|g| {
            let first = &paper.claims[g[0]];
            first.output == c.output && same(first.design, c.design)
        }) {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
        .into_iter()
        .filter(|g| g.len() > 1)
        .map(|g| {
            let values: Vec<f64> = g.iter().map(|&i| paper.claims[i].percent).collect();
            let spread = values.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
                - values.iter().fold(f64::INFINITY, |m, v| m.min(*v));
            let first = &paper.claims[g[0]];
            ConsistencyDoc {
                quantity: QUANTITIES[quantity_index(first.output)],
                inertance: model.designs[first.design].suspension.inertance(),
                claims: g.iter().map(|&i| paper.claims[i].id.clone()).collect(),
                paper_percents: values,
                model_percent: checked[g[0]].model_percent,
                consistent: spread <= 2.0 * POINTS,
            }
        })
        .collect()
}
