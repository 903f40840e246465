//! The passive limit against independent references.

use isd_opt::limit::LimitProblem;
use isd_opt::{Objective, Options, Problem, Variable};
use isd_tf::{Measure, ParallelIsd, Road, Vehicle};

fn spring_damper(v: &Vehicle, ks: f64, m: Measure, road: &Road) -> f64 {
    Problem {
        vehicle: *v,
        base: ParallelIsd {
            spring: ks,
            damper: 1000.0,
            inertance: 0.0,
        }
        .network(),
        road: *road,
        variables: vec![Variable {
            leaf: ParallelIsd::DAMPER,
            min: 1.0,
            max: 1e6,
        }],
        objective: Objective::Measure(m),
        constraints: vec![],
    }
    .solve(&Options::default())
    .unwrap()
    .value
}

#[test]
fn one() {
    let v = if std::env::var("ISD_CT0").is_ok() {
        Vehicle::SMITH_WANG
    } else {
        Vehicle {
            sprung_mass: 118.0,
            unsprung_mass: 30.0,
            tyre_stiffness: 2e5,
            tyre_damping: 2000.0,
        }
    };
    let m: Measure = std::env::var("ISD_M")
        .unwrap_or("tyre_load".into())
        .parse()
        .unwrap();
    let ks = if v.tyre_damping == 0.0 { 5e4 } else { 1e5 };
    let lim = LimitProblem {
        vehicle: v,
        road: Road::SMITH_WANG,
        static_stiffness: ks,
        objective: Objective::Measure(m),
        constraints: vec![],
    }
    .solve();
    println!("{:?}", lim.map(|l| (l.value, l.convergence)));
}

#[test]
fn explore() {
    let cars = [
        (
            Vehicle {
                sprung_mass: 118.0,
                unsprung_mass: 30.0,
                tyre_stiffness: 2e5,
                tyre_damping: 2000.0,
            },
            1e5,
        ),
        (
            Vehicle {
                sprung_mass: 250.0,
                unsprung_mass: 35.0,
                tyre_stiffness: 1.5e5,
                tyre_damping: 1500.0,
            },
            5e4,
        ),
        (Vehicle::SMITH_WANG, 5e4),
    ];
    let road = Road::SMITH_WANG;
    for (v, ks) in cars {
        for m in [
            Measure::Comfort,
            Measure::TyreLoad,
            Measure::Travel,
            Measure::ComfortIso2631,
        ] {
            if m == Measure::Comfort && v.tyre_damping > 0.0 {}
            let t = std::time::Instant::now();
            let lim = LimitProblem {
                vehicle: v,
                road,
                static_stiffness: ks,
                objective: Objective::Measure(m),
                constraints: vec![],
            }
            .solve();
            let el = t.elapsed();
            let sd = spring_damper(&v, ks, m, &road);
            match lim {
                Ok(l) => println!(
                    "{m} ct={} sd={sd:.6} limit={:.6} prog={:.6} ({:.1}%) conv={:?} rounds={} cert={:?} order={} {:?}",
                    v.tyre_damping,
                    l.value,
                    l.programme_value,
                    100.0 * (1.0 - l.value / sd),
                    l.convergence,
                    l.rounds,
                    l.certificate,
                    l.admittance.order(),
                    el
                ),
                Err(e) => println!("{m} ct={} sd={sd:.6} error {e} {:?}", v.tyre_damping, el),
            }
        }
    }
}
