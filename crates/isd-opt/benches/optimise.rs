//! Certified optima: one variable (inertance) and two (damper, inertance)
//! on the Smith & Wang quarter car, comfort objective.

use criterion::{Criterion, criterion_group, criterion_main};
use isd_opt::{Objective, Options, Problem, Variable};
use isd_tf::{Measure, ParallelIsd, Road, Vehicle};
use std::hint::black_box;

fn problem(variables: Vec<Variable>) -> Problem {
    Problem {
        vehicle: Vehicle {
            sprung_mass: 250.0,
            unsprung_mass: 35.0,
            tyre_stiffness: 150e3,
            tyre_damping: 0.0,
        },
        base: ParallelIsd {
            spring: 50e3,
            damper: 2000.0,
            inertance: 0.0,
        }
        .network(),
        road: Road::SMITH_WANG,
        variables,
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    }
}

fn certified(c: &mut Criterion) {
    let b = Variable {
        leaf: ParallelIsd::INERTER,
        min: 0.0,
        max: 250.0,
    };
    let c_var = Variable {
        leaf: ParallelIsd::DAMPER,
        min: 500.0,
        max: 5000.0,
    };
    let one = problem(vec![b]);
    let two = problem(vec![c_var, b]);
    let opts = Options::default();
    assert!(two.solve(&opts).unwrap().certified);
    c.bench_function("certified optimum, 1 variable (inertance)", |bench| {
        bench.iter(|| black_box(one.solve(&opts).unwrap()))
    });
    c.bench_function(
        "certified optimum, 2 variables (damper, inertance)",
        |bench| bench.iter(|| black_box(two.solve(&opts).unwrap())),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = certified
}
criterion_main!(benches);
