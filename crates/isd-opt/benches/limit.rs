//! The passive limit: one static stiffness of the seed car (tyre damped)
//! for tyre load and ISO 2631-1 comfort, and of Smith & Wang's car (no tyre
//! damping) for comfort, at the default basis and the smallest.

use criterion::{Criterion, criterion_group, criterion_main};
use isd_opt::Objective;
use isd_opt::limit::{BASIS, DEGREE, LimitProblem};
use isd_tf::{Measure, Road, Vehicle};
use std::hint::black_box;

fn limit(vehicle: Vehicle, ks: f64, damper: f64, m: Measure, basis: usize) -> LimitProblem {
    LimitProblem {
        vehicle,
        road: Road::SMITH_WANG,
        static_stiffness: ks,
        objective: Objective::Measure(m),
        constraints: vec![],
        basis,
        degree: DEGREE,
        damper,
    }
}

fn passive_limit(c: &mut Criterion) {
    let seed = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 2000.0,
    };
    // the best spring–dampers' dampers (isd limit starts from them)
    for (name, problem) in [
        (
            "passive limit, seed car, tyre load, basis 64",
            limit(seed, 1e5, 2553.67, Measure::TyreLoad, BASIS),
        ),
        (
            "passive limit, seed car, tyre load, basis 16",
            limit(seed, 1e5, 2553.67, Measure::TyreLoad, 16),
        ),
        (
            "passive limit, seed car, ISO 2631-1 comfort, basis 64",
            limit(seed, 1e5, 2556.90, Measure::ComfortIso2631, BASIS),
        ),
        (
            "passive limit, Smith & Wang car (no tyre damping), comfort, basis 64",
            limit(Vehicle::SMITH_WANG, 5e4, 2179.45, Measure::Comfort, BASIS),
        ),
    ] {
        c.bench_function(name, |bench| {
            bench.iter(|| black_box(problem.solve().unwrap()))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = passive_limit
}
criterion_main!(benches);
