//! The seed paper's claims checked against independent evaluations: each
//! crossing of the pitch penalty is where the measure, evaluated
//! numerically at that inertance, equals the passive value; the claims'
//! readings against the step peaks and energies computed directly.

use isd_opt::paper::{self, NominalCheck, PitchSweep, Readings};
use isd_tf::{Measure, Output, ParallelIsd, QuarterCar};
use std::path::PathBuf;

fn seed() -> isd_spec::Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../specs/paper-2022.json");
    isd_spec::load(&path).expect("the seed spec loads")
}

/// The paper the seed spec checks.
fn paper_of(model: &isd_spec::Model) -> &isd_spec::Paper {
    model
        .report
        .paper
        .as_ref()
        .expect("the seed spec checks a paper")
}

#[test]
fn pitch_penalty_crossings_are_where_the_measures_equal_passive() {
    let model = seed();
    let paper = paper_of(&model);
    let passive = model.design("passive").unwrap();
    let sweep = PitchSweep::new(&model, paper).expect("the seed spec has a pitch sweep");
    let p = paper::pitch_penalty(&sweep, passive, paper.pitch_penalty.unwrap())
        .expect("the crossings are computed");
    let vehicle = model.vehicle_for(passive);
    let reference = QuarterCar::new(&vehicle, &passive.suspension.admittance());
    let base = passive.suspension.parallel().unwrap();
    let car = |b: f64| {
        QuarterCar::new(
            &vehicle,
            &ParallelIsd {
                inertance: b,
                ..base
            }
            .admittance(),
        )
    };
    // b·p² = 250 kg × (20 mm)²
    assert!((p.inertance_times_pitch_squared / (250.0 * 0.02 * 0.02) - 1.0).abs() < 1e-12);

    let e0 = reference.step_energy(Output::BodyAcceleration).unwrap();
    let bs = &p.step_energy.all_crossings_inertance;
    assert!(!bs.is_empty());
    for &b in bs {
        let e = car(b).step_energy(Output::BodyAcceleration).unwrap();
        assert!(
            (e / e0 - 1.0).abs() < 1e-8,
            "step energy at b = {b}: {e} vs {e0}"
        );
    }
    let j0 = reference.rms(Measure::ComfortIso2631, &model.road).unwrap();
    for &b in &p.comfort_iso2631.all_crossings_inertance {
        let j = car(b).rms(Measure::ComfortIso2631, &model.road).unwrap();
        assert!(
            (j / j0 - 1.0).abs() < 1e-8,
            "Wk comfort at b = {b}: {j} vs {j0}"
        );
    }
    let peak = |c: &QuarterCar| c.step_peaks(&model.step).unwrap().sprung_acceleration.value;
    let b = p.step_peak.crossing_inertance.unwrap();
    assert!((peak(&car(b)) / peak(&reference) - 1.0).abs() < 1e-9);
    // Between the crossings' neighbours the measure changes side: a true crossing.
    for (name, c) in [("energy", &p.step_energy), ("iso", &p.comfort_iso2631)] {
        let b = c.crossing_inertance.unwrap();
        let f = |b: f64| match name {
            "energy" => car(b).step_energy(Output::BodyAcceleration).unwrap() / e0 - 1.0,
            _ => car(b).rms(Measure::ComfortIso2631, &model.road).unwrap() / j0 - 1.0,
        };
        assert!(
            f(0.99 * b) * f(1.01 * b) < 0.0,
            "{name} does not change sign at {b}"
        );
        assert!(
            f(0.5 * b) < 0.0,
            "{name}: below passive before the first crossing"
        );
        assert!(
            (c.crossing_pitch.unwrap() - (p.inertance_times_pitch_squared / b).sqrt()).abs()
                < 1e-15
        );
    }
}

#[test]
fn claims_readings_agree_with_direct_computations() {
    let model = seed();
    let paper = paper_of(&model);
    let readings: Vec<Readings> = model
        .quarter_cars()
        .map(|(_, car)| Readings::of(&car, &model.step))
        .collect();
    let reference = model
        .report
        .reference
        .expect("the seed spec has a reference");
    let claims = paper::claims(&model, paper, reference, &readings);
    let passive = model.design("passive").unwrap();
    let isd = model.design("isd").unwrap();
    let car =
        |d: &isd_spec::Design| QuarterCar::new(&model.vehicle_for(d), &d.suspension.admittance());
    let claim = |id: &str| claims.iter().find(|c| c.id == id).unwrap();
    let (p0, p1) = (
        car(passive).step_peaks(&model.step).unwrap(),
        car(isd).step_peaks(&model.step).unwrap(),
    );
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let c = claim("sprung_displacement_b250");
    assert_eq!(c.paper_percent, -20.4);
    assert!(
        (c.model_percent.unwrap()
            - pct(p1.sprung_displacement.value, p0.sprung_displacement.value))
        .abs()
            < 1e-12
    );
    assert!(c.reproduced);
    let c = claim("sprung_acceleration_b250");
    let e = |d| car(d).step_energy(Output::BodyAcceleration).unwrap();
    assert!((c.readings["energy"].unwrap() - pct(e(isd), e(passive))).abs() < 1e-9);
    let spring = |d| {
        car(d)
            .road_through_tyre_spring()
            .step_peaks(&model.step)
            .unwrap()
            .sprung_acceleration
            .value
    };
    assert!(
        (c.readings["peak_tyre_spring_input"].unwrap() - pct(spring(isd), spring(passive))).abs()
            < 1e-9
    );
    assert!(!c.reproduced);
    // Displacements have no finite energy: null, not a number.
    assert!(claim("sprung_displacement_b250").readings["energy"].is_none());
    // The paper's three numbers for the one b = 250 kg design disagree.
    assert!(
        paper::consistency(&model, paper, &claims)
            .iter()
            .any(|g| g.quantity == Output::BodyAcceleration && !g.consistent)
    );
    // The nominal inertance: 257.67 kg only if the stated radius is a diameter.
    let n = NominalCheck::of(paper.nominal.unwrap());
    assert!((n.inertance_size_as_diameter - 257.67).abs() < 0.01 && n.consistent);
    assert!((n.inertance_size_as_radius / n.inertance_size_as_diameter - 4.0).abs() < 1e-12);
}
