//! Hot paths of isd-tf: the three r.m.s. measures of one design, frequency
//! response per point, and the exact step peaks of one design.

use criterion::{Criterion, criterion_group, criterion_main};
use isd_tf::{Output, ParallelIsd, QuarterCar, RmsFunctions, Road, StepInput, Vehicle};
use std::hint::black_box;

/// Seed vehicle without tyre damping, so that comfort is finite.
const VEHICLE: Vehicle = Vehicle {
    sprung_mass: 118.0,
    unsprung_mass: 30.0,
    tyre_stiffness: 2e5,
    tyre_damping: 0.0,
};
const DESIGN: ParallelIsd = ParallelIsd {
    spring: 1e5,
    damper: 1e3,
    inertance: 250.0,
};

fn measures(c: &mut Criterion) {
    c.bench_function("rms_measures/one_design_from_parameters", |b| {
        b.iter(|| {
            let car = QuarterCar::new(&VEHICLE, &black_box(DESIGN).admittance());
            black_box(car.rms_measures(&Road::SMITH_WANG))
        })
    });
    c.bench_function("rms_measures/parallel_closed_form_from_parameters", |b| {
        b.iter(|| black_box(DESIGN).rms_measures(black_box(&VEHICLE), &Road::SMITH_WANG))
    });
    let car = QuarterCar::new(&VEHICLE, &DESIGN.admittance());
    c.bench_function("rms_measures/one_design_prebuilt", |b| {
        b.iter(|| black_box(&car).rms_measures(&Road::SMITH_WANG))
    });
    let vars = [
        ParallelIsd::SPRING,
        ParallelIsd::DAMPER,
        ParallelIsd::INERTER,
    ];
    let f = RmsFunctions::new(&VEHICLE, &DESIGN.network(), &vars, &Road::SMITH_WANG).unwrap();
    c.bench_function("rms_measures/compiled_rational_k_c_b", |b| {
        b.iter(|| black_box(&f).eval(black_box(&[1e5, 1e3, 250.0])))
    });
    let seed = Vehicle {
        tyre_damping: 2000.0,
        ..VEHICLE
    };
    let g = RmsFunctions::new(
        &seed,
        &DESIGN.network(),
        &[ParallelIsd::INERTER],
        &Road::SMITH_WANG,
    )
    .unwrap();
    c.bench_function("rms_measures/compiled_rational_b_tyre_damped", |b| {
        b.iter(|| black_box(&g).eval(black_box(&[250.0])))
    });
}

fn frequency_response(c: &mut Criterion) {
    let car = QuarterCar::new(&VEHICLE, &DESIGN.admittance());
    let tf = car.tf(Output::BodyAcceleration);
    let omegas: Vec<f64> = (0..1000).map(|i| 0.6 * 1.01f64.powi(i)).collect();
    let mut group = c.benchmark_group("frequency_response");
    group.throughput(criterion::Throughput::Elements(omegas.len() as u64));
    group.bench_function("complex_gain_per_point", |b| {
        b.iter(|| {
            omegas
                .iter()
                .map(|&w| tf.eval_jw(black_box(w)).re)
                .sum::<f64>()
        })
    });
    group.bench_function("bode_db_deg_per_point", |b| {
        b.iter(|| {
            omegas
                .iter()
                .map(|&w| isd_tf::BodePoint::from_gain(tf.eval_jw(black_box(w))).magnitude_db)
                .sum::<f64>()
        })
    });
    group.finish();
}

fn step(c: &mut Criterion) {
    let input = StepInput {
        height: 0.11,
        duration: 3.0,
        rise_time: 0.0,
    };
    let seed = Vehicle {
        tyre_damping: 2000.0,
        ..VEHICLE
    };
    c.bench_function("step_peaks/one_design_3s", |b| {
        b.iter(|| {
            let car = QuarterCar::new(&seed, &black_box(DESIGN).admittance());
            black_box(car.step_peaks(&input).unwrap())
        })
    });
    // `isd simulate`'s recurrence: one road point, the seven signals of a
    // tyre-damped car, points 2.5 ms apart (the exponentials reused).
    let car = QuarterCar::new(&seed, &DESIGN.admittance());
    let tfs: Vec<_> = seed
        .time_signals()
        .into_iter()
        .map(|s| car.signal_tf(s))
        .collect();
    let start = car.forced_response(&tfs).unwrap();
    let road: Vec<(f64, f64, f64)> = (0..1000)
        .map(|i| {
            let t = i as f64 * 2.5e-3;
            (t, (t * 7.0).sin() * 0.01, (t * 7.0).cos() * 0.07)
        })
        .collect();
    c.bench_function("forced_response/1000_points_7_signals", |b| {
        let mut y = [0.0; 7];
        b.iter(|| {
            let mut f = start.clone();
            let mut sum = 0.0;
            for &(t, h, slope) in &road {
                f.next(t, h, slope, &mut y);
                sum += y[6];
            }
            black_box(sum)
        })
    });
}

/// The network path: admittance of the ISD layout derived from its tree,
/// then the three measures and the ISO 2631-1 weighted comfort; and the
/// step energy of the body acceleration (strictly proper part, H2).
fn networks(c: &mut Criterion) {
    use isd_tf::{Measure, Network};
    let net = Network::Parallel(vec![
        Network::Spring(5e4),
        Network::Series(vec![
            Network::Inerter(100.0),
            Network::Parallel(vec![Network::Spring(2e4), Network::Damper(3e3)]),
        ]),
    ]);
    c.bench_function("rms_measures/network_isd_layout", |b| {
        b.iter(|| {
            let car = QuarterCar::new(&VEHICLE, &black_box(&net).admittance());
            black_box(car.rms_measures(&Road::SMITH_WANG))
        })
    });
    let car = QuarterCar::new(&VEHICLE, &DESIGN.admittance());
    c.bench_function("rms_measures/comfort_iso2631_one_design", |b| {
        b.iter(|| black_box(&car).rms(Measure::ComfortIso2631, &Road::SMITH_WANG))
    });
    c.bench_function("step_energy/body_acceleration", |b| {
        b.iter(|| black_box(&car).step_energy(Output::BodyAcceleration))
    });
}

criterion_group!(benches, measures, frequency_response, step, networks);
criterion_main!(benches, p);

fn parts(c: &mut Criterion) {
    let car = QuarterCar::new(&VEHICLE, &DESIGN.admittance());
    c.bench_function("parts/new", |b| {
        b.iter(|| QuarterCar::new(&VEHICLE, &black_box(DESIGN).admittance()))
    });
    c.bench_function("parts/velocity_tf", |b| {
        b.iter(|| black_box(&car).velocity_tf(Output::TyreLoad))
    });
    c.bench_function("parts/solver", |b| {
        b.iter(|| isd_tf::H2Solver::new(black_box(&car).characteristic()).unwrap())
    });
    let s = isd_tf::H2Solver::new(car.characteristic()).unwrap();
    let num = car.velocity_tf(Output::TyreLoad).num;
    c.bench_function("parts/norm_squared", |b| {
        b.iter(|| black_box(&s).norm_squared(black_box(&num)))
    });
}
criterion_group!(p, parts);
