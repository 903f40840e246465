//! Robust optima over a payload against a brute-force min–max: a grid of
//! designs, each design's worst case over a fine grid of masses, all from
//! the numeric closed form.

use isd_opt::{
    Constraint, InerterBounds, Interval, Objective, OptError, Options, Payload, Problem, Study,
    Variable,
};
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

/// A spring–inerter branch in series, its inerter free from 0, under a tyre
/// damper: comfort jumps where the inerter is 0 (the branch's resonance
/// keeps what white road velocity gives it as it runs off to infinity), so
/// the robust optimum is the design without the branch — against a
/// brute-force min–max over a grid of dampers and inertances, 0 included.
#[test]
fn a_series_inerter_from_zero_under_a_tyre_damper() {
    let car = Vehicle {
        sprung_mass: 50.0,
        unsprung_mass: 10.0,
        tyre_stiffness: 5e4,
        tyre_damping: 4000.0,
    };
    let network = |c: f64, b: f64| {
        Network::Parallel(vec![
            Network::Spring(5000.0),
            Network::Damper(c),
            Network::Series(vec![Network::Spring(1000.0), Network::Inerter(b)]),
        ])
    };
    let p = Problem {
        vehicle: car,
        base: network(200.0, 1.0),
        road: Road::SMITH_WANG,
        variables: vec![
            Variable {
                leaf: 1,
                min: 100.0,
                max: 3000.0,
            },
            Variable {
                leaf: 3,
                min: 0.0,
                max: 10.0,
            },
        ],
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let payload = Payload {
        sprung: Some(Interval {
            min: 40.0,
            max: 60.0,
        }),
        unsprung: None,
    };
    let r = p
        .solve_robust(&payload, &Options::default())
        .unwrap()
        .optimum;
    let worst = |d: &Network| {
        (0..21)
            .map(|i| {
                let v = Vehicle {
                    sprung_mass: 40.0 + i as f64,
                    ..car
                };
                QuarterCar::new(&v, &d.admittance())
                    .rms(Measure::Comfort, &Road::SMITH_WANG)
                    .unwrap_or(f64::INFINITY)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let best = (0..=29)
        .flat_map(|i| (0..=20).map(move |j| (100.0 + 100.0 * i as f64, 0.5 * j as f64)))
        .map(|(c, b)| worst(&network(c, b)))
        .fold(f64::INFINITY, f64::min);
    let lb = r.lower_bound.unwrap();
    assert!(
        lb <= best && r.value <= best * (1.0 + 1e-6),
        "{r:?} vs {best}"
    );
    assert_eq!(r.design.elements()[3].1, 0.0, "{r:?}");
    assert!((worst(&r.design) / r.value - 1.0).abs() < 1e-9);
}

/// A constraint the centre of the box breaks (tyre load ≤ 600 N, where the
/// centre's is 790 N): the search goes on until a design meeting it is
/// found — it used to stop at once, without an incumbent, and report none —
/// and the robust optimum is the brute-force min–max of the designs whose
/// worst tyre load is within the limit.
#[test]
fn a_constraint_the_centre_breaks() {
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 350.0,
        }),
        unsprung: None,
    };
    let limit = 600.0;
    let p = problem(
        Measure::Comfort,
        vec![Constraint {
            measure: Measure::TyreLoad,
            limit,
        }],
    );
    let centre = design(3250.0, 150.0);
    assert!(sampled_worst(&centre, Measure::TyreLoad, (200.0, 350.0), 41).0 > limit);
    let o = p
        .solve_robust(&payload, &Options::default())
        .unwrap()
        .optimum;
    assert!(o.certified && o.converged, "{o:?}");
    assert!(o.constraint_values[0] <= limit);
    let mut brute = f64::INFINITY;
    for i in 0..=40 {
        for j in 0..=40 {
            let d = design(500.0 + 5500.0 * i as f64 / 40.0, 300.0 * j as f64 / 40.0);
            if sampled_worst(&d, Measure::TyreLoad, (200.0, 350.0), 21).0 <= limit {
                brute = brute.min(sampled_worst(&d, Measure::Comfort, (200.0, 350.0), 21).0);
            }
        }
    }
    let lb = o.lower_bound.unwrap();
    assert!(
        lb <= brute * (1.0 + 1e-9) && o.value <= brute * (1.0 + 1e-6),
        "{o:?} vs {brute}"
    );
}

/// A Pareto front robust to payload: each point's measures are its design's
/// worst cases over the masses (certified upper bounds that close on a fine
/// grid of masses), the points are non-dominated, and the last is the
/// robust optimum of the first measure alone.
#[test]
fn a_robust_pareto_front() {
    let payload = Payload {
        sprung: Some(Interval {
            min: 200.0,
            max: 350.0,
        }),
        unsprung: None,
    };
    let study = Study {
        vehicle: SMITH_WANG,
        base: design(2000.0, 0.0),
        road: Road::SMITH_WANG,
        objective: vec![(Measure::Comfort, 1.0)],
        elements: vec![(
            ParallelIsd::DAMPER,
            Interval {
                min: 500.0,
                max: 6000.0,
            },
        )],
        inerter: Some((
            ParallelIsd::INERTER,
            InerterBounds::Inertance(Interval {
                min: 0.0,
                max: 300.0,
            }),
        )),
        constraints: vec![],
        reference: None,
        options: Options::default(),
        payload: Some(payload),
    };
    let front = study
        .pareto(Measure::Comfort, Measure::TyreLoad, 5)
        .unwrap();
    assert!(front.len() >= 3, "{front:?}");
    for w in front.windows(2) {
        assert!(
            w[0].second < w[1].second && w[0].first > w[1].first,
            "{w:?}"
        );
    }
    for p in &front {
        for (m, v) in [(Measure::Comfort, p.first), (Measure::TyreLoad, p.second)] {
            let (worst, _) = sampled_worst(&p.optimum.design, m, (200.0, 350.0), 301);
            assert!(
                v >= worst * (1.0 - 1e-12) && v <= worst * (1.0 + 1e-5),
                "{m:?}: {v} vs {worst}"
            );
        }
        assert!(p.second <= p.level * (1.0 + 1e-6), "{p:?}");
    }
    let alone = problem(Measure::Comfort, Vec::new())
        .solve_robust(&payload, &Options::default())
        .unwrap()
        .optimum;
    let last = front.last().unwrap();
    assert!(
        (last.first / alone.value - 1.0).abs() < 1e-9,
        "{} vs {}",
        last.first,
        alone.value
    );
}
