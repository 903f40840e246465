//! Certified optima on the Smith & Wang quarter car: one variable
//! (inertance) and two (damper, inertance) on comfort and on ISO 2631-1
//! comfort (and its robust optimum over a payload), and a whole layout (the `isd` layout's inerter, second spring
//! and damper free, then the static spring too) on comfort and ISO comfort.

use criterion::{Criterion, criterion_group, criterion_main};
use isd_opt::{Interval, Objective, Options, Payload, Problem, Variable};
use isd_tf::{Measure, Network, ParallelIsd, Road, Vehicle};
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
    let iso = Problem {
        objective: Objective::Measure(Measure::ComfortIso2631),
        ..two.clone()
    };
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 450.0,
        }),
        unsprung: Some(Interval {
            min: 30.0,
            max: 40.0,
        }),
    };
    c.bench_function(
        "robust optimum, 2 variables, ISO comfort, 2 mass intervals",
        |bench| bench.iter(|| black_box(iso.solve_robust(&payload, &opts).unwrap())),
    );
    c.bench_function(
        "certified optimum, 2 variables, ISO 2631-1 comfort",
        |bench| bench.iter(|| black_box(iso.solve(&opts).unwrap())),
    );
    let layout = Problem {
        base: Network::Parallel(vec![
            Network::Spring(50e3),
            Network::Series(vec![
                Network::Inerter(100.0),
                Network::Parallel(vec![Network::Spring(20e3), Network::Damper(3e3)]),
            ]),
        ]),
        variables: [(1, 5.0, 600.0), (2, 2e3, 2e5), (3, 300.0, 12e3)]
            .map(|(leaf, min, max)| Variable { leaf, min, max })
            .to_vec(),
        ..two.clone()
    };
    assert!(layout.solve(&opts).unwrap().certified);
    c.bench_function("certified optimum, isd layout, 3 free elements", |bench| {
        bench.iter(|| black_box(layout.solve(&opts).unwrap()))
    });
    let mut four = layout.clone();
    four.variables.insert(
        0,
        Variable {
            leaf: 0,
            min: 1e4,
            max: 1.2e5,
        },
    );
    c.bench_function("certified optimum, isd layout, 4 free elements", |bench| {
        bench.iter(|| black_box(four.solve(&opts).unwrap()))
    });
    let layout_iso = Problem {
        objective: Objective::Measure(Measure::ComfortIso2631),
        ..layout
    };
    c.bench_function(
        "certified optimum, isd layout, 3 free elements, ISO 2631-1 comfort",
        |bench| bench.iter(|| black_box(layout_iso.solve(&opts).unwrap())),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = certified
}
criterion_main!(benches);
