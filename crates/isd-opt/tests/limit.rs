//! The passive limit against what any passive network achieves: the best
//! spring–damper and every Smith & Wang layout (certified optima) on random
//! cars, tyre damping zero or not; the certificate and the reduced
//! admittance; an independent reference computed by another method.

use isd_opt::limit::{BASIS, DEGREE, LimitError, LimitProblem, PassiveLimit};
use isd_opt::{
    Comparison, Constraint, Interval, KindBounds, Layout, Objective, Options, Problem, Variable,
};
use isd_tf::{Measure, Network, ParallelIsd, QuarterCar, Road, Vehicle};
use proptest::prelude::*;

fn limit(
    v: Vehicle,
    ks: f64,
    objective: Objective,
    constraints: Vec<Constraint>,
) -> Result<PassiveLimit, LimitError> {
    let m = objective.measures()[0];
    let damper = best_damper(&v, ks, m, constraints.clone());
    from(v, ks, objective, constraints, damper)
}

/// The limit starting from the spring–damper with `damper`.
fn from(
    v: Vehicle,
    ks: f64,
    objective: Objective,
    constraints: Vec<Constraint>,
    damper: f64,
) -> Result<PassiveLimit, LimitError> {
    LimitProblem {
        vehicle: v,
        road: Road::SMITH_WANG,
        static_stiffness: ks,
        objective,
        constraints,
        basis: BASIS,
        degree: DEGREE,
        damper,
    }
    .solve()
}

/// The certified best spring–damper with static stiffness `ks`.
fn spring_damper(v: &Vehicle, ks: f64, m: Measure, constraints: Vec<Constraint>) -> f64 {
    best(v, ks, m, constraints).value
}

/// Its damper (or a stiff one where travel alone leaves it unbounded).
fn best_damper(v: &Vehicle, ks: f64, m: Measure, constraints: Vec<Constraint>) -> f64 {
    match m {
        Measure::Travel => 1e4,
        _ => best(v, ks, m, constraints).design.elements()[ParallelIsd::DAMPER].1,
    }
}

fn best(v: &Vehicle, ks: f64, m: Measure, constraints: Vec<Constraint>) -> isd_opt::Optimum {
    Problem {
        vehicle: *v,
        base: ParallelIsd {
            spring: ks,
            damper: 1.0,
            inertance: 0.0,
        }
        .network(),
        road: Road::SMITH_WANG,
        variables: vec![Variable {
            leaf: ParallelIsd::DAMPER,
            min: 1.0,
            max: 1e6,
        }],
        objective: Objective::Measure(m),
        constraints,
    }
    .solve(&Options::default())
    .unwrap()
}

/// The limit's own checks: stable, no crossing, finite measures that the
/// value is one of, the reduced admittance no better than the limit, a
/// lower bound below the value and within 10 % of it.
fn consistent(l: &PassiveLimit, m: Measure) {
    let b = l.lower_bound.expect("a lower bound");
    assert!(
        b.value <= l.value && b.value > 0.9 * l.value && b.error < 1e-3 * b.value,
        "{m}: bound {b:?} against the value {}",
        l.value
    );
    let c = &l.design.certificate;
    assert!(
        c.largest_pole_real < 0.0 && c.crossings == 0 && c.direct > 0.0,
        "{c:?}"
    );
    let v = l.design.measures[m.index()].unwrap();
    assert_eq!(v, l.value);
    assert!(
        l.design
            .measures
            .iter()
            .all(|x| x.is_some_and(|x| x.is_finite() && x > 0.0))
    );
    // the programme's value is the closed loop's, up to the added damper
    assert!(
        (l.value / l.programme_value - 1.0).abs() < 1e-3,
        "{} vs {}",
        l.value,
        l.programme_value
    );
    let r = l.reduced.as_ref().unwrap();
    assert!(
        r.value >= l.value * (1.0 - 1e-9),
        "reduced {} below the limit {}",
        r.value,
        l.value
    );
    assert!(r.certificate.crossings == 0 && r.certificate.largest_pole_real < 0.0);
    assert_eq!(r.admittance.order(), DEGREE);
    // convergence is monotone: each basis contains the last
    assert!(
        l.convergence
            .windows(2)
            .all(|w| w[1].1 <= w[0].1 * (1.0 + 1e-6)),
        "{:?}",
        l.convergence
    );
}

/// Smith & Wang's six layouts at their spec's static stiffness, each
/// optimised (certified) over wide bounds: the limit is below every one.
#[test]
fn the_limit_is_below_every_layout() {
    let spec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../specs/layouts-smith-wang.json"
    );
    let model = isd_spec::load(std::path::Path::new(spec)).unwrap();
    let bounds = KindBounds {
        spring: Interval { min: 2e3, max: 2e5 },
        damper: Interval {
            min: 300.0,
            max: 12e3,
        },
        inerter: Interval {
            min: 5.0,
            max: 600.0,
        },
    };
    let (layouts, _) = Layout::of_model(&model, &bounds);
    for tyre_damping in [0.0, 1500.0] {
        let v = Vehicle {
            tyre_damping,
            ..model.vehicle
        };
        for m in [Measure::Comfort, Measure::TyreLoad, Measure::ComfortIso2631] {
            let levels = Comparison {
                vehicle: v,
                road: Road::SMITH_WANG,
                measure: m,
                constraints: vec![],
                damper: bounds.damper,
                levels: vec![5e4],
                options: Options::default(),
            }
            .run(&layouts);
            let l = limit(v, 5e4, Objective::Measure(m), vec![]).unwrap();
            consistent(&l, m);
            let level = &levels[0];
            let passive = level.passive.as_ref().unwrap().value;
            assert!(
                l.value < passive,
                "{m} c_t={tyre_damping}: limit {} not below the spring–damper {passive}",
                l.value
            );
            let bound = l.lower_bound.unwrap().value;
            assert!(bound < passive);
            // the gaps the refined dual points reach on the committed cars
            // (0.4–0.6 %, 0.6–1.8 %, 1.9–4.1 % measured), with room: a
            // looser bound is a regression
            let gap = match m {
                Measure::TyreLoad => 0.01,
                Measure::ComfortIso2631 => 0.05,
                _ => 0.025,
            };
            assert!(
                bound > (1.0 - gap) * l.value,
                "{m} c_t={tyre_damping}: bound {bound} against the value {}",
                l.value
            );
            for r in &level.layouts {
                if let Ok(o) = &r.optimum {
                    assert!(
                        bound <= o.value,
                        "{m} c_t={tyre_damping}: {} ({}) below the lower bound {bound}",
                        layouts[r.layout].name,
                        o.value
                    );
                    assert!(
                        l.value <= o.value * (1.0 + 1e-9),
                        "{m} c_t={tyre_damping}: {} ({}) beats the limit {}",
                        layouts[r.layout].name,
                        o.value,
                        l.value
                    );
                }
            }
        }
    }
}

/// Travel alone has no limit above 0: refused, not answered.
#[test]
fn travel_alone_is_refused() {
    let e = limit(
        Vehicle::SMITH_WANG,
        5e4,
        Objective::Measure(Measure::Travel),
        vec![],
    )
    .unwrap_err();
    assert_eq!(e, LimitError::Rigid);
}

/// A constraint the spring–damper meets with room: the limit meets it
/// too, is below the constrained spring–damper, and a constraint below any
/// passive suspension's reach is infeasible, said so.
#[test]
fn constraints_hold_and_impossible_ones_are_said() {
    let v = Vehicle {
        tyre_damping: 1000.0,
        ..Vehicle::SMITH_WANG
    };
    let ks = 5e4;
    let travel = Constraint {
        measure: Measure::Travel,
        limit: 0.005,
    };
    let l = limit(v, ks, Objective::Measure(Measure::Comfort), vec![travel]).unwrap();
    consistent(&l, Measure::Comfort);
    assert!(l.design.holds);
    assert!(l.design.measures[Measure::Travel.index()].unwrap() <= 0.005 * (1.0 + 1e-9));
    let sd = spring_damper(&v, ks, Measure::Comfort, vec![travel]);
    assert!(l.value < sd, "{} vs {sd}", l.value);
    let tight = Constraint {
        measure: Measure::TyreLoad,
        limit: 1.0,
    };
    let e = from(
        v,
        ks,
        Objective::Measure(Measure::Comfort),
        vec![tight],
        3000.0,
    )
    .unwrap_err();
    assert_eq!(e, LimitError::Infeasible);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// Random cars and static springs, tyre damping zero or not: the limit
    /// is below the best spring–damper and below a few other passive
    /// networks drawn at random (a brute-force sample of low-degree
    /// positive-real admittances), and its own checks hold.
    #[test]
    fn the_limit_is_below_random_passive_networks(
        sprung in 150.0..500.0f64, unsprung in 20.0..60.0f64, tyre in 1e5..3e5f64,
        damped in prop::bool::ANY, ct in 200.0..3000.0f64, ks in 2e4..1.2e5f64,
        m in prop::sample::select(vec![Measure::Comfort, Measure::TyreLoad, Measure::ComfortIso2631]),
        draws in prop::collection::vec((0.1..3.0f64, 0.0..2.0f64, 0.0..3.0f64, 0.1..1.0f64), 6),
    ) {
        let v = Vehicle { sprung_mass: sprung, unsprung_mass: unsprung, tyre_stiffness: tyre, tyre_damping: if damped { ct } else { 0.0 } };
        let l = limit(v, ks, Objective::Measure(m), vec![]).unwrap();
        consistent(&l, m);
        let sd = spring_damper(&v, ks, m, vec![]);
        prop_assert!(l.value < sd, "limit {} vs spring–damper {sd}", l.value);
        let c0 = 2.0 * (ks * sprung).sqrt();
        for (c, b, k2, split) in draws {
            // k_s ∥ c ∥ (k₂ — b) ∥ (c' — b'): passive by construction
            let network = Network::Parallel(vec![
                Network::Spring(ks),
                Network::Damper(c * c0 * split),
                Network::Series(vec![Network::Spring(k2 * ks + 1.0), Network::Inerter(b * sprung + 1e-3)]),
                Network::Series(vec![Network::Damper(c * c0 * (1.0 - split) + 1.0), Network::Inerter(b * sprung * 0.5 + 1e-3)]),
            ]);
            if let Ok(value) = QuarterCar::new(&v, &network.admittance()).rms(m, &Road::SMITH_WANG) {
                prop_assert!(l.value <= value * (1.0 + 1e-9), "{network} gives {value} below the limit {}", l.value);
                prop_assert!(l.lower_bound.unwrap().value <= value, "{network} gives {value} below the lower bound");
            }
        }
    }
}

/// An independent programme (`bench/limit/reference.py`: Q in a Laguerre
/// basis of up to 80 terms, the objective by frequency quadrature, 3 000
/// sampled cones, cvxpy with Clarabel, its answer rebuilt and checked by its
/// own closed loop): the best spring–damper agrees to 10⁻⁸ (the measures are
/// the same); the limit is never worse than the reference's by more than
/// 0.1 %, and where the reference converged (its last two basis sizes within
/// 0.05 %) it agrees to 0.1 % at the default basis and to 0.02 % at twice
/// it, from either side.
#[test]
fn agrees_with_an_independent_programme() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../bench/limit/reference.jsonl"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut checked = 0;
    for line in text.lines() {
        let r: serde_json::Value = serde_json::from_str(line).unwrap();
        let m: Measure = r["measure"].as_str().unwrap().parse().unwrap();
        if m == Measure::Travel {
            continue; // no limit above 0
        }
        let f = |k: &str| r[k].as_f64().unwrap();
        let v = Vehicle {
            sprung_mass: f("ms"),
            unsprung_mass: f("mu"),
            tyre_stiffness: f("kt"),
            tyre_damping: f("ct"),
        };
        let road = Road {
            roughness: f("kappa"),
            speed: f("V"),
        };
        let ks = f("ks");
        let sd = r["spring_damper"]["rms"].as_f64().unwrap();
        let damper = r["spring_damper"]["c"].as_f64().unwrap();
        let ours = ParallelIsd {
            spring: ks,
            damper,
            inertance: 0.0,
        };
        let value = QuarterCar::new(&v, &ours.admittance())
            .rms(m, &road)
            .unwrap();
        assert!(
            (value / sd - 1.0).abs() < 1e-8,
            "{m}: spring–damper {value} vs {sd}"
        );
        let reference = f("limit_rms");
        let sizes = r["convergence"].as_object().unwrap();
        let by_size: Vec<f64> = ["60", "80"]
            .iter()
            .map(|k| sizes[*k]["rms"].as_f64().unwrap())
            .collect();
        let converged = (by_size[0] / by_size[1] - 1.0).abs() < 5e-4;
        for (basis, tolerance) in [(BASIS, 1e-3), (2 * BASIS, 2e-4)] {
            let l = LimitProblem {
                vehicle: v,
                road,
                static_stiffness: ks,
                objective: Objective::Measure(m),
                constraints: vec![],
                basis,
                degree: DEGREE,
                damper,
            }
            .solve()
            .unwrap();
            let bound = l.lower_bound.unwrap().value;
            assert!(
                bound <= reference && bound > 0.95 * reference,
                "{} {m}: the lower bound {bound} against the independent programme's value {reference}",
                r["case"]
            );
            let ratio = l.value / reference;
            assert!(
                ratio < 1.0 + 1e-3,
                "{} {m} basis {basis}: {} above the reference {reference}",
                r["case"],
                l.value
            );
            assert!(
                !converged || (ratio - 1.0).abs() < tolerance,
                "{} {m} basis {basis}: {} vs the converged reference {reference}",
                r["case"],
                l.value
            );
        }
        checked += 1;
    }
    assert!(checked >= 4, "{checked} cases");
}
