//! A paper's claims checked in the model: its step-response changes under
//! the readings a careful reader would try, its nominal inertance against
//! its own ball screw, its claims about one design checked against each
//! other, and the pitch at which the body acceleration returns to the
//! passive value (roots of exact rationals in the inertance, and a
//! bisection where the measure is a supremum over time). Everything here is
//! numbers; the words a report says about them are isd-report's.

use isd_spec::{Design, Model, Paper};
use isd_tf::{
    Measure, MultiPoly, Output, PEAK_OUTPUTS, ParallelIsd, Poly, QuarterCar, StepInput,
    ball_screw_inertance,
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
pub struct ClaimCheck {
    /// Identifier.
    pub id: String,
    /// The design.
    pub design: String,
    /// The step-response output.
    pub quantity: Output,
    /// The paper's change against the reference (%).
    pub paper_percent: f64,
    /// The model's change, as written (peak, tyre damper fed by the road velocity) (%).
    pub model_percent: Option<f64>,
    /// Whether the model as written reproduces it (same sign, within
    /// max([`POINTS`], [`RELATIVE`]·|paper|)).
    pub reproduced: bool,
    /// The change under every reading (%).
    pub readings: BTreeMap<&'static str, Option<f64>>,
    /// The readings that reproduce it.
    pub reproduced_by: Vec<Reading>,
    /// The reading whose change is closest to the paper's, and that change (%).
    #[serde(skip)]
    pub closest: Option<(Reading, f64)>,
}

/// Checks every claim; `readings[i]` belongs to design `i`.
pub fn claims(
    model: &Model,
    paper: &Paper,
    reference: usize,
    readings: &[Readings],
) -> Vec<ClaimCheck> {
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
            let model_percent = percent(Reading::Peak);
            ClaimCheck {
                id: c.id.clone(),
                design: model.designs[c.design].name.clone(),
                quantity: c.output,
                paper_percent: c.percent,
                model_percent,
                reproduced: model_percent.is_some_and(|m| reproduces(m, c.percent)),
                readings: Reading::ALL
                    .iter()
                    .map(|&r| (r.name(), percent(r)))
                    .collect(),
                reproduced_by: Reading::ALL
                    .into_iter()
                    .filter(|&r| percent(r).is_some_and(|m| reproduces(m, c.percent)))
                    .collect(),
                closest: Reading::ALL
                    .iter()
                    .filter_map(|&r| percent(r).map(|m| (r, m)))
                    .min_by(|a, b| (a.1 - c.percent).abs().total_cmp(&(b.1 - c.percent).abs())),
            }
        })
        .collect()
}

fn quantity_index(o: Output) -> usize {
    PEAK_OUTPUTS
        .iter()
        .position(|p| *p == o)
        .expect("claims are about the four step outputs")
}

/// The paper's nominal inertance against its own ball screw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NominalCheck {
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
    /// Whether any of these is within [`NOMINAL_WITHIN`] % of the stated inertance.
    pub consistent: bool,
}

/// How close (%) a reading of the stated geometry must come to the stated inertance.
pub const NOMINAL_WITHIN: f64 = 5.0;

impl NominalCheck {
    /// Checks the paper's stated ball screw against its stated inertance.
    pub fn of(n: isd_spec::Nominal) -> Self {
        let b = |inertia: f64| ball_screw_inertance(n.pitch, inertia);
        let size = n.flywheel_size;
        let mut check = Self {
            pitch: n.pitch,
            flywheel_mass: n.flywheel_mass,
            flywheel_size: size,
            stated_inertance: n.inertance,
            inertance_size_as_radius: b(0.5 * n.flywheel_mass * size * size),
            inertance_size_as_diameter: b(0.5 * n.flywheel_mass * 0.25 * size * size),
            inertance_ring_size_as_radius: b(n.flywheel_mass * size * size),
            consistent: false,
        };
        check.consistent = check.within(check.inertance_size_as_radius)
            || check.within(check.inertance_size_as_diameter)
            || check.within(check.inertance_ring_size_as_radius);
        check
    }

    /// Change of `inertance` against the stated one (%).
    pub fn off(&self, inertance: f64) -> f64 {
        change(inertance, self.stated_inertance)
    }

    /// Whether `inertance` is within [`NOMINAL_WITHIN`] % of the stated one.
    pub fn within(&self, inertance: f64) -> bool {
        self.off(inertance).abs() <= NOMINAL_WITHIN
    }
}

/// Where one body-acceleration measure comes back to the reference value
/// along the pitch sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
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
    pub method: &'static str,
}

/// A paper's claimed pitch penalty checked by three measures; `C` is what
/// is said of each crossing ([`Crossing`] here, with words in a report).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PenaltyCheck<C = Crossing> {
    /// The pitch where the paper says the body acceleration is still below the reference (m).
    pub claimed_below_at_pitch: f64,
    /// The pitch where it says it is above (m).
    pub claimed_above_at_pitch: f64,
    /// `b·p²` of the sweep (kg·m²).
    pub inertance_times_pitch_squared: f64,
    /// Step-response energy of the body acceleration after `t = 0⁺`.
    pub step_energy: C,
    /// Peak body acceleration after the step.
    pub step_peak: C,
    /// ISO 2631-1 weighted r.m.s. body acceleration on the spec's road.
    pub comfort_iso2631: C,
}

impl<C> PenaltyCheck<C> {
    /// The three crossings with their names, in table order.
    pub fn measures(&self) -> [(&'static str, &C); 3] {
        [
            ("step energy", &self.step_energy),
            ("step peak", &self.step_peak),
            (Measure::ComfortIso2631.name(), &self.comfort_iso2631),
        ]
    }

    /// The same check with `f` applied to each crossing.
    pub fn map<D>(self, mut f: impl FnMut(C) -> D) -> PenaltyCheck<D> {
        PenaltyCheck {
            claimed_below_at_pitch: self.claimed_below_at_pitch,
            claimed_above_at_pitch: self.claimed_above_at_pitch,
            inertance_times_pitch_squared: self.inertance_times_pitch_squared,
            step_energy: f(self.step_energy),
            step_peak: f(self.step_peak),
            comfort_iso2631: f(self.comfort_iso2631),
        }
    }
}

/// The pitch sweep's common design: its parallel layout with the inerter
/// free, and `K = b·p²`.
pub struct PitchSweep<'m> {
    model: &'m Model,
    /// The first design of the sweep.
    pub design: &'m Design,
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

/// Positive real roots (in `x`) of `num − level·den`, ascending; with
/// `structural_zero` the root `x = 0` (the reference is the same design
/// without inerter, where the two sides agree identically) is removed
/// exactly first.
fn crossings(num: &MultiPoly, den: &MultiPoly, level: f64, structural_zero: bool) -> Vec<f64> {
    let (Some(n), Some(d)) = (num.univariate(0), den.univariate(0)) else {
        return Vec::new();
    };
    let mut c = (&n - &d.scale(&level)).coeffs().to_vec();
    let big = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if structural_zero && c.first().is_some_and(|c0| c0.abs() <= 1e-9 * big) {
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
) -> Option<PenaltyCheck> {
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
    let crossing = |roots: Vec<f64>, at: Option<f64>, method: &'static str| Crossing {
        crossing_inertance: roots.first().copied(),
        crossing_pitch: roots.first().map(|&b| sweep.pitch(b)),
        value_at_10mm_percent: at,
        all_crossings_inertance: roots,
        method,
    };

    // Step energy: exact rational in b.
    let energy_ref = reference_car.step_energy(body).ok()?;
    let energy = sym.step_energy_rational(body).ok()?;
    let roots = crossings(&energy.num, &energy.den, energy_ref, structural);
    let step_energy = crossing(
        roots.iter().map(|x| x * scale).collect(),
        sweep
            .car(b10)
            .step_energy(body)
            .ok()
            .map(|e| change(e, energy_ref)),
        "positive real roots of N(b) − E_passive·D(b) = 0, with E(b) = N(b)/D(b) the exact step energy of the body \
         acceleration after t = 0⁺ (companion-matrix eigenvalues, Newton-polished)",
    );

    // ISO 2631-1 comfort: exact rational in b, squared.
    let road = model.road;
    let iso = Measure::ComfortIso2631;
    let iso_ref = reference_car.rms(iso, &road).ok()?;
    let iso_sym = sym.squared_rms_rational(iso, &road).ok()?;
    let roots = crossings(&iso_sym.num, &iso_sym.den, iso_ref * iso_ref, structural);
    let comfort_iso2631 = crossing(
        roots.iter().map(|x| x * scale).collect(),
        sweep
            .car(b10)
            .rms(iso, &road)
            .ok()
            .map(|j| change(j, iso_ref)),
        "positive real roots of N(b) − J_passive²·D(b) = 0, with J(b)² = N(b)/D(b) the exact squared Wk-weighted \
         r.m.s. body acceleration on the spec's road",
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
    let step_peak = crossing(
        roots,
        peak(&sweep.car(b10)).map(|v| change(v, peak_ref)),
        "the peak is a supremum over time, not a rational function of b: root of peak(b) − peak_passive by \
         bisection to 1e-12 relative, bracketed by sign changes at pitches from the claim's smaller one to 32 times it \
         (each value the exact modal peak)",
    );
    Some(PenaltyCheck {
        claimed_below_at_pitch: claim.below_at,
        claimed_above_at_pitch: claim.above_at,
        inertance_times_pitch_squared: sweep.k,
        step_energy,
        step_peak,
        comfort_iso2631,
    })
}

/// Points of a curve against pitch or flywheel mass: `(x, percent change)`.
pub type Curve = Vec<(f64, f64)>;

/// Changes against the reference along a sweep (%), one curve per measure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepCurves {
    /// Peak body displacement after the step.
    pub displacement_peak: Curve,
    /// Peak body acceleration after the step.
    pub acceleration_peak: Curve,
    /// Step-response energy of the body acceleration after `t = 0⁺`.
    pub acceleration_energy: Curve,
    /// ISO 2631-1 weighted r.m.s. body acceleration on the spec's road.
    pub comfort_iso2631: Curve,
}

impl SweepCurves {
    /// The four curves against anything that sets the quarter car.
    pub fn along(
        reference: &QuarterCar,
        model: &Model,
        xs: &[f64],
        car_at: impl Fn(f64) -> QuarterCar,
    ) -> Self {
        let step = model.step;
        let iso = Measure::ComfortIso2631;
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
            return Self::default();
        };
        let e0 = reference.step_energy(Output::BodyAcceleration).ok();
        let j0 = reference.rms(iso, &model.road).ok();
        let mut out = Self::default();
        for &x in xs {
            let car = car_at(x);
            if let Some(p) = peaks(&car) {
                out.displacement_peak.push((x, change(p[0], p0[0])));
                out.acceleration_peak.push((x, change(p[1], p0[1])));
            }
            if let (Some(e0), Ok(e)) = (e0, car.step_energy(Output::BodyAcceleration)) {
                out.acceleration_energy.push((x, change(e, e0)));
            }
            if let (Some(j0), Ok(j)) = (j0, car.rms(iso, &model.road)) {
                out.comfort_iso2631.push((x, change(j, j0)));
            }
        }
        out
    }

    /// Every x scaled by `factor` (metres to millimetres).
    pub fn scale_x(mut self, factor: f64) -> Self {
        for c in [
            &mut self.displacement_peak,
            &mut self.acceleration_peak,
            &mut self.acceleration_energy,
            &mut self.comfort_iso2631,
        ] {
            for p in c.iter_mut() {
                p.0 *= factor;
            }
        }
        self
    }
}

/// `n ≥ 2` points from half the least to 1.25 times the greatest of `xs`,
/// log-spaced or evenly: the range a sweep figure shows around its designs.
fn around(xs: &[f64], n: usize, log: bool) -> Vec<f64> {
    let lo = 0.5 * xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = 1.25 * xs.iter().copied().fold(0.0, f64::max);
    (0..n)
        .map(|i| {
            if log {
                lo * (hi / lo).powf(i as f64 / (n - 1) as f64)
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// A design's quarter car.
fn car_of(model: &Model, design: &Design) -> QuarterCar {
    QuarterCar::new(&model.vehicle_for(design), &design.suspension.admittance())
}

/// The changes along the paper's pitch sweep at `b·p²` fixed, from half its
/// least pitch to 1.25 times its greatest (181 pitches, log-spaced), in m.
pub fn pitch_curves(sweep: &PitchSweep, paper: &Paper, reference: &Design) -> SweepCurves {
    let model = sweep.model;
    let pitches: Vec<f64> = paper
        .pitch_sweep
        .iter()
        .filter_map(|&i| model.designs[i].geometry.map(|g| g.pitch))
        .collect();
    SweepCurves::along(
        &car_of(model, reference),
        model,
        &around(&pitches, 181, true),
        |p| sweep.car(sweep.inertance(p)),
    )
}

/// The paper's flywheel-mass sweep: its common ball screw and the changes
/// along it.
#[derive(Debug, Clone, PartialEq)]
pub struct MassSweep {
    /// Screw pitch (m).
    pub pitch: f64,
    /// Flywheel radius (m).
    pub radius: f64,
    /// Changes from half the least flywheel mass to 1.25 times the greatest
    /// (121 masses, evenly spaced), in kg.
    pub curves: SweepCurves,
}

impl MassSweep {
    /// From the paper's mass sweep (validated: parallel ball-screw designs
    /// with one pitch, radius and shape); `None` without one.
    pub fn new(model: &Model, paper: &Paper, reference: &Design) -> Option<Self> {
        let design = &model.designs[*paper.mass_sweep.first()?];
        let base = design.suspension.parallel()?;
        let g = design.geometry?;
        let isd_spec::Flywheel { radius, shape, .. } = g.flywheel?;
        let vehicle = model.vehicle_for(design);
        let masses: Vec<f64> = paper
            .mass_sweep
            .iter()
            .filter_map(|&i| Some(model.designs[i].geometry?.flywheel?.mass))
            .collect();
        let curves = SweepCurves::along(
            &car_of(model, reference),
            model,
            &around(&masses, 121, false),
            |m| {
                let b = ball_screw_inertance(g.pitch, shape.inertia(m, radius));
                QuarterCar::new(
                    &vehicle,
                    &ParallelIsd {
                        inertance: b,
                        ..base
                    }
                    .admittance(),
                )
            },
        );
        Some(Self {
            pitch: g.pitch,
            radius,
            curves,
        })
    }
}

/// Claims about designs with the same dynamics (same vehicle, spring,
/// damper and inertance), which must agree with one another.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Consistency {
    /// The quantity.
    pub quantity: Output,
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
pub fn consistency(model: &Model, paper: &Paper, checked: &[ClaimCheck]) -> Vec<Consistency> {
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
            Consistency {
                quantity: first.output,
                inertance: model.designs[first.design].suspension.inertance(),
                claims: g.iter().map(|&i| paper.claims[i].id.clone()).collect(),
                paper_percents: values,
                model_percent: checked[g[0]].model_percent,
                consistent: spread <= 2.0 * POINTS,
            }
        })
        .collect()
}
