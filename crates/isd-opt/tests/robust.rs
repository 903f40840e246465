//! Robust optima over a payload against a brute-force min–max: a grid of
//! designs, each design's worst case over a fine grid of masses, all from
//! the numeric closed form.

use isd_opt::{Constraint, Interval, Objective, OptError, Options, Payload, Problem, Variable};
use isd_tf::{Measure, Network, ParallelIsd, QuarterCar, Road, Vehicle};

const SMITH_WANG: Vehicle = Vehicle {
    sprung_mass: 250.0,
    unsprung_mass: 35.0,
    tyre_stiffness: 150e3,
    tyre_damping: 0.0,
};

fn rms(v: &Vehicle, d: &Network, m: Measure) -> f64 {
    QuarterCar::new(v, &d.admittance())
        .rms(m, &Road::SMITH_WANG)
        .unwrap_or(f64::INFINITY)
}

/// The damper and inertance free on Smith & Wang's car, the spring fixed.
fn problem(objective: Measure, constraints: Vec<Constraint>) -> Problem {
    Problem {
        vehicle: SMITH_WANG,
        base: ParallelIsd {
            spring: 60e3,
            damper: 2000.0,
            inertance: 0.0,
        }
        .network(),
        road: Road::SMITH_WANG,
        variables: vec![
            Variable {
                leaf: ParallelIsd::DAMPER,
                min: 500.0,
                max: 6000.0,
            },
            Variable {
                leaf: ParallelIsd::INERTER,
                min: 0.0,
                max: 300.0,
            },
        ],
        objective: Objective::Measure(objective),
        constraints,
    }
}

fn design(c: f64, b: f64) -> Network {
    ParallelIsd {
        spring: 60e3,
        damper: c,
        inertance: b,
    }
    .network()
}

/// A design's worst case of `m` over `points` masses of `[lo, hi]`.
fn sampled_worst(d: &Network, m: Measure, (lo, hi): (f64, f64), points: usize) -> (f64, f64) {
    (0..points)
        .map(|i| {
            let ms = lo + (hi - lo) * i as f64 / (points - 1) as f64;
            (
                rms(
                    &Vehicle {
                        sprung_mass: ms,
                        ..SMITH_WANG
                    },
                    d,
                    m,
                ),
                ms,
            )
        })
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

/// Certified: the lower bound is below the brute-force min–max, the value
/// bounds the design's worst case over a fine mass grid from above and
/// closes on it, and the design is as good as the best of the grid; the
/// worst-case mass is where the grid finds it; the nominal design's own
/// worst case is larger.
#[test]
fn the_robust_optimum_is_the_brute_force_min_max() {
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 450.0,
        }),
        unsprung: None,
    };
    let masses = (200.0, 450.0);
    for objective in [Measure::Comfort, Measure::TyreLoad, Measure::ComfortIso2631] {
        let p = problem(objective, Vec::new());
        let r = p.solve_robust(&payload, &Options::default()).unwrap();
        let o = &r.optimum;
        assert!(o.certified && o.converged, "{objective:?}: {o:?}");
        let (worst, at) = sampled_worst(&o.design, objective, masses, 401);
        assert!(
            o.value >= worst * (1.0 - 1e-12),
            "{objective:?}: {} < sampled {worst}",
            o.value
        );
        assert!(
            o.value <= worst * (1.0 + 1e-5),
            "{objective:?}: {} ≫ sampled {worst}",
            o.value
        );
        assert!(
            (r.optimum.worst_case.unwrap().sprung_mass - at).abs() <= 0.01 * (masses.1 - masses.0),
            "{objective:?}: {:?} vs {at}",
            r.optimum.worst_case
        );
        // brute force: 41 × 41 designs, 41 masses each
        let mut brute = f64::INFINITY;
        for i in 0..=40 {
            for j in 0..=40 {
                let d = design(500.0 + 5500.0 * i as f64 / 40.0, 300.0 * j as f64 / 40.0);
                brute = brute.min(sampled_worst(&d, objective, masses, 41).0);
            }
        }
        let lb = o.lower_bound.unwrap();
        assert!(
            lb <= o.value && lb <= brute * (1.0 + 1e-9),
            "{objective:?}: bound {lb} vs brute {brute}"
        );
        assert!(
            o.value <= brute * (1.0 + 1e-6),
            "{objective:?}: {} worse than the grid's {brute}",
            o.value
        );
        let nominal = p
            .worst_case(&p.base, &payload, None, &Options::default())
            .unwrap();
        assert!(nominal.value >= o.value, "{objective:?}");
    }
}

/// Nothing free: the design's own worst case, bounded above by the oracle
/// and below by the value attained at the worst mass.
#[test]
fn a_fixed_design_has_its_worst_case() {
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 450.0,
        }),
        unsprung: None,
    };
    let fixed = Problem {
        variables: Vec::new(),
        ..problem(Measure::TyreLoad, Vec::new())
    };
    let r = fixed.solve_robust(&payload, &Options::default()).unwrap();
    let (worst, _) = sampled_worst(&fixed.base, Measure::TyreLoad, (200.0, 450.0), 401);
    let o = &r.optimum;
    assert!(o.lower_bound.unwrap() <= o.value && o.value >= worst * (1.0 - 1e-12));
    assert!(o.value <= worst * (1.0 + 1e-6), "{} vs {worst}", o.value);
}

/// A constraint holds over the whole payload at the robust design (its
/// worst case, certified, within the limit), not only at the masses the
/// master used; an impossible one is refused.
#[test]
fn constraints_hold_over_the_whole_payload() {
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 450.0,
        }),
        unsprung: Some(Interval {
            min: 30.0,
            max: 45.0,
        }),
    };
    let free = problem(Measure::Comfort, Vec::new())
        .solve_robust(&payload, &Options::default())
        .unwrap();
    let travel = |d: &Network| {
        let mut worst: f64 = 0.0;
        for i in 0..=30 {
            for j in 0..=10 {
                let v = Vehicle {
                    sprung_mass: 200.0 + 250.0 * i as f64 / 30.0,
                    unsprung_mass: 30.0 + 15.0 * j as f64 / 10.0,
                    ..SMITH_WANG
                };
                worst = worst.max(rms(&v, d, Measure::Travel));
            }
        }
        worst
    };
    let limit = 0.9 * travel(&free.optimum.design);
    let p = problem(
        Measure::Comfort,
        vec![Constraint {
            measure: Measure::Travel,
            limit,
        }],
    );
    let r = p.solve_robust(&payload, &Options::default()).unwrap();
    assert!(
        r.optimum.constraint_values[0] <= limit,
        "{:?}",
        r.optimum.constraint_values
    );
    assert!(travel(&r.optimum.design) <= limit * (1.0 + 1e-12));
    assert!(r.optimum.value >= free.optimum.value * (1.0 - 1e-9));
    let impossible = problem(
        Measure::Comfort,
        vec![Constraint {
            measure: Measure::Travel,
            limit: 1e-6,
        }],
    );
    assert!(matches!(
        impossible.solve_robust(&payload, &Options::default()),
        Err(OptError::Infeasible | OptError::NoFeasibleDesign(_) | OptError::NotRobust(_))
    ));
    for bad in [
        Payload {
            sprung: Some(Interval {
                min: 0.0,
                max: 300.0,
            }),
            unsprung: None,
        },
        Payload {
            sprung: Some(Interval {
                min: 300.0,
                max: 200.0,
            }),
            unsprung: None,
        },
        Payload {
            sprung: None,
            unsprung: None,
        },
    ] {
        assert!(
            matches!(
                p.solve_robust(&bad, &Options::default()),
                Err(OptError::Variables(_))
            ),
            "{bad:?}"
        );
    }
}
