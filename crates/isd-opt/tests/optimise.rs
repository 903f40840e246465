//! The certified optimiser against independent searches on the numeric
//! closed form (dense scans refined by golden sections), and its refusals.

use isd_opt::{
    BallScrew, Constraint, InerterBounds, Interval, Limit, Objective, OptError, Options, Problem,
    Study, Variable, WeightedTerm,
};
use isd_tf::{FlywheelShape, Measure, Network, ParallelIsd, QuarterCar, Road, Unbounded, Vehicle};
use proptest::prelude::*;

const SMITH_WANG: Vehicle = Vehicle {
    sprung_mass: 250.0,
    unsprung_mass: 35.0,
    tyre_stiffness: 150e3,
    tyre_damping: 0.0,
};

fn rms(v: &Vehicle, d: &ParallelIsd, m: Measure) -> f64 {
    rms_of(v, &d.network(), m)
}

fn rms_of(v: &Vehicle, d: &Network, m: Measure) -> f64 {
    QuarterCar::new(v, &d.admittance())
        .rms(m, &Road::SMITH_WANG)
        .unwrap_or(f64::INFINITY)
}

/// Minimum of `f` on `[lo, hi]`: a scan of 4001 points, then golden sections
/// around the best.
fn scan_min(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let n = 4000;
    let x = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    let best = (0..=n)
        .min_by(|&a, &b| f(x(a)).total_cmp(&f(x(b))))
        .unwrap();
    let (mut a, mut b) = (x(best.saturating_sub(1)), x((best + 1).min(n)));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) { b = d } else { a = c }
    }
    let xm = 0.5 * (a + b);
    let (fm, fb) = (f(xm), f(x(best)));
    if fm < fb { (xm, fm) } else { (x(best), fb) }
}

fn problem(vehicle: Vehicle, base: ParallelIsd, variables: Vec<Variable>, m: Measure) -> Problem {
    Problem {
        vehicle,
        base: base.network(),
        road: Road::SMITH_WANG,
        variables,
        objective: Objective::Measure(m),
        constraints: vec![],
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// One variable (the inertance): the bound is exact (Markov–Lukács).
    #[test]
    fn inertance_alone_matches_a_dense_scan(
        sprung in 150.0..600.0f64, unsprung in 20.0..80.0f64, tyre in 1e5..4e5f64,
        spring in 1e4..1.2e5f64, damping_ratio in 0.1..0.6f64, bmax in 50.0..600.0f64,
        m in prop::sample::select(Measure::ALL.to_vec()),
    ) {
        let v = Vehicle { sprung_mass: sprung, unsprung_mass: unsprung, tyre_stiffness: tyre, tyre_damping: 0.0 };
        let damper = 2.0 * damping_ratio * (spring * sprung).sqrt();
        let base = ParallelIsd { spring, damper, inertance: 0.0 };
        let p = problem(v, base, vec![Variable { leaf: ParallelIsd::INERTER, min: 0.0, max: bmax }], m);
        let opt = p.solve(&Options::default()).unwrap();
        let (_, best) = scan_min(0.0, bmax, |b| rms(&v, &ParallelIsd { inertance: b, ..base }, m));
        let lb = opt.lower_bound.unwrap();
        prop_assert!(opt.certified);
        prop_assert!(lb <= best * (1.0 + 1e-9), "bound {lb} above the scanned minimum {best}");
        prop_assert!(opt.value <= best * (1.0 + 1e-9), "value {} worse than the scan {best}", opt.value);
        prop_assert!(opt.gap.unwrap() < 1e-5, "gap {:?}", opt.gap);
        prop_assert!((rms_of(&v, &opt.design, m) / opt.value - 1.0).abs() < 1e-12);
    }
}

#[test]
fn damper_and_inertance_against_a_grid() {
    let base = ParallelIsd {
        spring: 50e3,
        damper: 0.0,
        inertance: 0.0,
    };
    let vars = vec![
        Variable {
            leaf: ParallelIsd::DAMPER,
            min: 500.0,
            max: 5000.0,
        },
        Variable {
            leaf: ParallelIsd::INERTER,
            min: 0.0,
            max: 250.0,
        },
    ];
    let opt = problem(SMITH_WANG, base, vars, Measure::Comfort)
        .solve(&Options::default())
        .unwrap();
    // Independent: for each of 400 inertances, the best damper by scan.
    let best = (0..=400)
        .map(|i| {
            let b = 250.0 * i as f64 / 400.0;
            scan_min(500.0, 5000.0, |c| {
                rms(
                    &SMITH_WANG,
                    &ParallelIsd {
                        damper: c,
                        inertance: b,
                        ..base
                    },
                    Measure::Comfort,
                )
            })
            .1
        })
        .fold(f64::INFINITY, f64::min);
    let lb = opt.lower_bound.unwrap();
    assert!(
        opt.certified && lb <= best && opt.value <= best * (1.0 + 1e-9),
        "{opt:?} vs {best}"
    );
    assert!(opt.gap.unwrap() < 1e-5);
}

#[test]
fn a_constraint_holds_at_the_optimum_and_bounds_the_feasible_scan() {
    let base = ParallelIsd {
        spring: 80e3,
        damper: 2500.0,
        inertance: 0.0,
    };
    let at = |b: f64| ParallelIsd {
        inertance: b,
        ..base
    };
    let designs: Vec<ParallelIsd> = (0..=20_000)
        .map(|i| at(400.0 * i as f64 / 20_000.0))
        .collect();
    // Halfway between the least tyre load and the tyre load at the comfort optimum: active.
    let comfort_best = designs
        .iter()
        .min_by(|a, b| {
            rms(&SMITH_WANG, a, Measure::Comfort).total_cmp(&rms(&SMITH_WANG, b, Measure::Comfort))
        })
        .unwrap();
    let least = designs
        .iter()
        .map(|d| rms(&SMITH_WANG, d, Measure::TyreLoad))
        .fold(f64::INFINITY, f64::min);
    let limit = 0.5 * (least + rms(&SMITH_WANG, comfort_best, Measure::TyreLoad));
    let mut p = problem(
        SMITH_WANG,
        base,
        vec![Variable {
            leaf: ParallelIsd::INERTER,
            min: 0.0,
            max: 400.0,
        }],
        Measure::Comfort,
    );
    p.constraints = vec![Constraint {
        measure: Measure::TyreLoad,
        limit,
    }];
    let opt = p.solve(&Options::default()).unwrap();
    assert!(
        opt.constraint_values[0] <= limit * (1.0 + 1e-9),
        "{} vs {limit}",
        opt.constraint_values[0]
    );
    let feasible_best = designs
        .iter()
        .filter(|d| rms(&SMITH_WANG, d, Measure::TyreLoad) <= limit)
        .map(|d| rms(&SMITH_WANG, d, Measure::Comfort))
        .fold(f64::INFINITY, f64::min);
    assert!(
        opt.lower_bound.unwrap() <= feasible_best,
        "{opt:?} vs {feasible_best}"
    );
    assert!(
        opt.value <= feasible_best * (1.0 + 1e-6),
        "{opt:?} vs {feasible_best}"
    );
}

#[test]
fn impossible_constraints_are_certified_infeasible() {
    let base = ParallelIsd {
        spring: 50e3,
        damper: 2000.0,
        inertance: 0.0,
    };
    let mut p = problem(
        SMITH_WANG,
        base,
        vec![Variable {
            leaf: ParallelIsd::INERTER,
            min: 0.0,
            max: 100.0,
        }],
        Measure::Comfort,
    );
    p.constraints = vec![Constraint {
        measure: Measure::Travel,
        limit: 1e-4,
    }];
    assert_eq!(p.solve(&Options::default()), Err(OptError::Infeasible));
}

#[test]
fn comfort_with_tyre_damping_and_an_inerter_is_refused() {
    let v = Vehicle {
        tyre_damping: 150.0,
        ..SMITH_WANG
    };
    let base = ParallelIsd {
        spring: 50e3,
        damper: 2000.0,
        inertance: 0.0,
    };
    let p = problem(
        v,
        base,
        vec![Variable {
            leaf: ParallelIsd::INERTER,
            min: 10.0,
            max: 100.0,
        }],
        Measure::Comfort,
    );
    let err = p.solve(&Options::default()).unwrap_err();
    assert_eq!(
        err,
        OptError::Unbounded {
            measure: Measure::Comfort,
            reason: Unbounded::DirectFeedthrough
        }
    );
    assert!(err.to_string().contains("tyre_load or travel"));
    // The finite alternative works on the same vehicle.
    let q = problem(
        v,
        base,
        vec![Variable {
            leaf: ParallelIsd::INERTER,
            min: 10.0,
            max: 100.0,
        }],
        Measure::TyreLoad,
    );
    assert!(q.solve(&Options::default()).unwrap().certified);
}

/// A box whose corner has no damper at all (the body undamped, comfort
/// infinite there) still has a well-defined optimum, and it is certified:
/// the Bernstein bound of a box where the denominator is not certified
/// positive still holds wherever the numerator is.
#[test]
fn an_undamped_corner_does_not_stop_the_search() {
    let base = ParallelIsd {
        spring: 50e3,
        damper: 0.0,
        inertance: 0.0,
    };
    let p = problem(
        SMITH_WANG,
        base,
        vec![Variable {
            leaf: ParallelIsd::DAMPER,
            min: 0.0,
            max: 3000.0,
        }],
        Measure::Comfort,
    );
    let opt = p.solve(&Options::default()).unwrap();
    let (_, best) = scan_min(1e-3, 3000.0, |c| {
        rms(
            &SMITH_WANG,
            &ParallelIsd { damper: c, ..base },
            Measure::Comfort,
        )
    });
    assert!(opt.certified && opt.converged, "{opt:?}");
    assert!(opt.lower_bound.unwrap() <= best * (1.0 + 1e-9));
    assert!(opt.value <= best * (1.0 + 1e-9) && opt.gap.unwrap() <= 1e-6);
}

/// spring ∥ damper ∥ series(spring k₁, inerter b) has an undamped mode at
/// b = k₁(m_s + m_u)/k_t (the branch resonating where the two masses move
/// together on the tyre), 38 kg here: comfort is infinite at that one
/// design and finite around it, and the optimum over a box containing it
/// is certified, equal to a scan's.
#[test]
fn a_box_with_an_undamped_design_is_searched_around_it() {
    let base = Network::Parallel(vec![
        Network::Spring(50e3),
        Network::Damper(3000.0),
        Network::Series(vec![Network::Spring(20e3), Network::Inerter(100.0)]),
    ]);
    let p = Problem {
        vehicle: SMITH_WANG,
        base: base.clone(),
        road: Road::SMITH_WANG,
        variables: vec![Variable {
            leaf: 3,
            min: 10.0,
            max: 250.0,
        }],
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let undamped =
        20e3 * (SMITH_WANG.sprung_mass + SMITH_WANG.unsprung_mass) / SMITH_WANG.tyre_stiffness;
    let at = |b: f64| {
        let mut d = base.clone();
        d.set_leaf(3, b);
        rms_of(&SMITH_WANG, &d, Measure::Comfort)
    };
    assert!(at(undamped).is_infinite() || at(undamped) > 1e3 * at(10.0));
    let opt = p.solve(&Options::default()).unwrap();
    let (_, best) = scan_min(10.0, 250.0, at);
    assert!(opt.certified && opt.converged, "{opt:?}");
    assert!(opt.lower_bound.unwrap() <= best * (1.0 + 1e-9));
    assert!(opt.value <= best * (1.0 + 1e-9) && opt.gap.unwrap() <= 1e-6);
}

fn seed_study(inerter: InerterBounds) -> Study {
    Study {
        vehicle: SMITH_WANG,
        base: ParallelIsd {
            spring: 50e3,
            damper: 2000.0,
            inertance: 0.0,
        }
        .network(),
        road: Road::SMITH_WANG,
        objective: vec![(Measure::Comfort, 1.0)],
        elements: vec![(
            ParallelIsd::DAMPER,
            Interval {
                min: 500.0,
                max: 5000.0,
            },
        )],
        inerter: Some((ParallelIsd::INERTER, inerter)),
        constraints: vec![],
        reference: None,
        options: Options::default(),
        payload: None,
    }
}

#[test]
fn pitch_and_mass_give_the_lightest_flywheel_and_the_catalogue_its_best_pitch() {
    let screw = BallScrew {
        radius: 0.059,
        shape: FlywheelShape::Disc,
    };
    let (pitch, mass) = (
        Interval {
            min: 0.01,
            max: 0.04,
        },
        Interval { min: 0.2, max: 2.0 },
    );
    let r = seed_study(InerterBounds::BallScrew { screw, pitch, mass })
        .run()
        .unwrap();
    let (p, m) = (r.pitch.unwrap(), r.flywheel_mass.unwrap());
    assert!((screw.inertance(p, m) / r.inertance.unwrap() - 1.0).abs() < 1e-9);
    // No lighter flywheel reaches that inertance within the pitch bound.
    assert!(
        m <= mass.min + 1e-12
            || screw.inertance(pitch.min, m * (1.0 - 1e-6)) < r.inertance.unwrap()
    );
    let passive = r.passive.unwrap();
    assert!(r.optimum.value <= passive.value);

    let catalogue = vec![0.005, 0.01, 0.016, 0.02, 0.025, 0.032, 0.04];
    let c = seed_study(InerterBounds::Catalogue {
        screw,
        pitches: catalogue.clone(),
        mass,
    })
    .run()
    .unwrap();
    assert_eq!(c.catalogue.len(), catalogue.len());
    let best = c
        .catalogue
        .iter()
        .filter_map(|e| e.result.as_ref().ok())
        .map(|(o, _)| o.value)
        .fold(f64::INFINITY, f64::min);
    // The best value, or a tie within 1e-9 with a lighter flywheel.
    assert!(c.optimum.value <= best * (1.0 + 1e-9));
    assert!(
        c.optimum.value >= r.optimum.lower_bound.unwrap() * (1.0 - 1e-9),
        "a catalogue cannot beat the continuous optimum"
    );
}

#[test]
fn pareto_points_are_non_dominated() {
    let mut study = seed_study(InerterBounds::Inertance(Interval {
        min: 0.0,
        max: 300.0,
    }));
    study.constraints = vec![(Measure::Travel, Limit::Passive)];
    let front = study
        .pareto(Measure::Comfort, Measure::TyreLoad, 7)
        .unwrap();
    assert!(front.len() >= 3);
    for w in front.windows(2) {
        assert!(w[0].second <= w[1].second && w[0].first > w[1].first);
    }
    for p in &front {
        assert!(p.optimum.lower_bound.unwrap() <= p.first * (1.0 + 1e-12));
    }
}

#[test]
fn iso2631_comfort_on_the_seed_vehicle_against_a_scan() {
    // The seed's vehicle has tyre damping: plain comfort is unbounded with an
    // inerter, the Wk-weighted one is not; its rational function has degree
    // 11–12 in b, which the first relaxations do not bound tightly and the
    // subdivision does.
    let v = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 2000.0,
    };
    let base = ParallelIsd {
        spring: 1e5,
        damper: 1000.0,
        inertance: 0.0,
    };
    let p = Problem {
        objective: Objective::Measure(Measure::ComfortIso2631),
        ..problem(
            v,
            base,
            vec![Variable {
                leaf: ParallelIsd::INERTER,
                min: 0.0,
                max: 500.0,
            }],
            Measure::Comfort,
        )
    };
    let opt = p.solve(&Options::default()).unwrap();
    let (_, best) = scan_min(0.0, 500.0, |b| {
        QuarterCar::new(
            &v,
            &ParallelIsd {
                inertance: b,
                ..base
            }
            .admittance(),
        )
        .rms(Measure::ComfortIso2631, &Road::SMITH_WANG)
        .unwrap()
    });
    let lb = opt.lower_bound.unwrap();
    assert!(
        lb <= best * (1.0 + 1e-12) && opt.value <= best * (1.0 + 1e-9),
        "{opt:?} vs {best}"
    );
    assert!(opt.gap.unwrap() < 1e-5, "{opt:?}");
}

/// `parallel(spring, damper, series(damper, inerter))` on Smith & Wang's car.
fn network_design() -> Network {
    Network::Parallel(vec![
        Network::Spring(50e3),
        Network::Damper(1500.0),
        Network::Series(vec![Network::Damper(3000.0), Network::Inerter(100.0)]),
    ])
}

#[test]
fn network_elements_against_a_grid() {
    let base = network_design();
    let vars = vec![
        Variable {
            leaf: 2,
            min: 500.0,
            max: 8000.0,
        },
        Variable {
            leaf: 3,
            min: 1.0,
            max: 300.0,
        },
    ];
    let p = Problem {
        vehicle: SMITH_WANG,
        base: base.clone(),
        road: Road::SMITH_WANG,
        variables: vars,
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let opt = p.solve(&Options::default()).unwrap();
    let at = |c: f64, b: f64| {
        let mut n = base.clone();
        n.set_leaf(2, c);
        n.set_leaf(3, b);
        rms_of(&SMITH_WANG, &n, Measure::Comfort)
    };
    let best = (0..=150)
        .map(|i| {
            let b = 1.0 + 299.0 * i as f64 / 150.0;
            scan_min(500.0, 8000.0, |c| at(c, b)).1
        })
        .fold(f64::INFINITY, f64::min);
    let lb = opt.lower_bound.unwrap();
    assert!(opt.certified && lb <= best, "{opt:?} vs {best}");
    assert!(opt.value <= best * (1.0 + 1e-9), "{opt:?} vs {best}");
    assert!((rms_of(&SMITH_WANG, &opt.design, Measure::Comfort) / opt.value - 1.0).abs() < 1e-12);
}

/// An element of a series branch free from 0, where the branch opens and
/// the model's order drops (the inerter of a spring–inerter branch: both
/// determinants of the H2 rational vanish there, to the third power) or
/// does not (the spring): the certified optimum against a grid of the
/// numeric closed form that includes 0, for comfort, ISO 2631-1 comfort and
/// tyre load, without and with a tyre damper (with one, comfort jumps at
/// 0: the branch's resonance keeps what white road velocity gives it as it
/// runs off to infinity, and the best design is the one without the
/// branch, below every design with it). At the bound the design is the one
/// without the branch.
#[test]
fn series_elements_free_from_zero_against_a_grid() {
    for tyre_damping in [0.0, 1500.0] {
        series_elements_from_zero(Vehicle {
            sprung_mass: 400.0,
            unsprung_mass: 45.0,
            tyre_stiffness: 250e3,
            tyre_damping,
        });
    }
}

fn series_elements_from_zero(car: Vehicle) {
    let base = Network::Parallel(vec![
        Network::Spring(40e3),
        Network::Damper(2500.0),
        Network::Series(vec![Network::Spring(30e3), Network::Inerter(40.0)]),
    ]);
    for (leaf, max, measure) in [
        (3, 300.0, Measure::Comfort),
        (3, 300.0, Measure::ComfortIso2631),
        (3, 300.0, Measure::TyreLoad),
        (2, 1e5, Measure::Comfort),
    ] {
        let p = Problem {
            vehicle: car,
            base: base.clone(),
            road: Road::SMITH_WANG,
            variables: vec![
                Variable {
                    leaf: 1,
                    min: 500.0,
                    max: 5000.0,
                },
                Variable {
                    leaf,
                    min: 0.0,
                    max,
                },
            ],
            objective: Objective::Measure(measure),
            constraints: vec![],
        };
        let opt = p.solve(&Options::default()).unwrap();
        let at = |c: f64, x: f64| {
            let mut n = base.clone();
            n.set_leaf(1, c);
            n.set_leaf(leaf, x);
            rms_of(&car, &n, measure)
        };
        let best = (0..=40)
            .map(|i| scan_min(500.0, 5000.0, |c| at(c, max * i as f64 / 40.0)).1)
            .fold(f64::INFINITY, f64::min);
        let lb = opt.lower_bound.unwrap();
        assert!(
            opt.certified && lb <= best,
            "{measure:?}: {opt:?} vs {best}"
        );
        assert!(
            opt.value <= best * (1.0 + 1e-9),
            "{measure:?}: {opt:?} vs {best}"
        );
        let numeric = rms_of(&car, &opt.design, measure);
        assert!(
            (numeric / opt.value - 1.0).abs() < 1e-9,
            "{measure:?}: {numeric} vs {opt:?}"
        );
    }
    // The branch without force at 0: exactly the design without it.
    let mut open = base.clone();
    open.set_leaf(3, 0.0);
    let without = Network::Parallel(vec![Network::Spring(40e3), Network::Damper(2500.0)]);
    for m in [Measure::Comfort, Measure::TyreLoad, Measure::Travel] {
        assert_eq!(rms_of(&car, &open, m), rms_of(&car, &without, m), "{m:?}");
    }
}

/// A spring and an inerter of one series chain both free from 0 are
/// refused, naming both: at their common corner the measures have no limit.
/// A damper and an inerter of one chain both from 0 are answered (the
/// damper bounds the branch's admittance), against a grid.
#[test]
fn two_elements_of_one_chain_from_zero() {
    let series = |a: Network, b: Network| {
        Network::Parallel(vec![Network::Spring(50e3), Network::Series(vec![a, b])])
    };
    let free = |leaf: usize, max: f64| Variable {
        leaf,
        min: 0.0,
        max,
    };
    let problem = |base: Network| Problem {
        vehicle: SMITH_WANG,
        base,
        road: Road::SMITH_WANG,
        variables: vec![free(1, 5000.0), free(2, 400.0)],
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let resonant = problem(series(Network::Spring(2e4), Network::Inerter(100.0)));
    match resonant.solve(&Options::default()) {
        Err(OptError::Variables(m)) => assert!(
            m.contains("parallel[1].series[0].spring and parallel[1].series[1].inerter"),
            "{m}"
        ),
        r => panic!("{r:?}"),
    }
    let damped = problem(series(Network::Damper(2000.0), Network::Inerter(100.0)));
    let o = damped.solve(&Options::default()).unwrap();
    let at = |c: f64, b: f64| {
        rms_of(
            &SMITH_WANG,
            &series(Network::Damper(c), Network::Inerter(b)),
            Measure::Comfort,
        )
    };
    let best = (1..=40)
        .flat_map(|i| (1..=40).map(move |j| (5000.0 * i as f64 / 40.0, 400.0 * j as f64 / 40.0)))
        .map(|(c, b)| at(c, b))
        .fold(f64::INFINITY, f64::min);
    assert!(
        o.converged && o.lower_bound.unwrap() <= best && o.value <= best * (1.0 + 1e-9),
        "{o:?} vs {best}"
    );
}

#[test]
fn a_network_study_compares_with_its_passive_limit() {
    let study = Study {
        vehicle: SMITH_WANG,
        base: network_design(),
        road: Road::SMITH_WANG,
        objective: vec![(Measure::Comfort, 1.0)],
        elements: vec![(
            1,
            Interval {
                min: 500.0,
                max: 5000.0,
            },
        )],
        inerter: Some((
            3,
            InerterBounds::Inertance(Interval {
                min: 1.0,
                max: 300.0,
            }),
        )),
        constraints: vec![(Measure::TyreLoad, Limit::Passive)],
        reference: None,
        options: Options::default(),
        payload: None,
    };
    let r = study.run().unwrap();
    // The passive limit is parallel(spring, damper) with the same damper bounds.
    let passive = r.passive.unwrap();
    let Network::Parallel(b) = &passive.design else {
        panic!("{:?}", passive.design)
    };
    assert!(matches!(b[..], [Network::Spring(k), Network::Damper(_)] if k == 50e3));
    let (_, best_passive) = scan_min(500.0, 5000.0, |c| {
        rms(
            &SMITH_WANG,
            &ParallelIsd {
                spring: 50e3,
                damper: c,
                inertance: 0.0,
            },
            Measure::Comfort,
        )
    });
    assert!(
        passive.lower_bound.unwrap() <= best_passive
            && passive.value <= best_passive * (1.0 + 1e-9)
    );
    assert!(r.optimum.value <= passive.value);
    assert!(r.optimum.constraint_values[0] <= r.constraints[0].limit * (1.0 + 1e-9));
    assert_eq!(r.inertance, Some(r.optimum.design.elements()[3].1));
}

const SEED_VEHICLE: Vehicle = Vehicle {
    sprung_mass: 118.0,
    unsprung_mass: 30.0,
    tyre_stiffness: 2e5,
    tyre_damping: 2000.0,
};

/// `f` over a `side × side` grid of (damper, inertance) in the box, with the
/// points where `feasible` holds: the least value (an upper bound of the
/// true minimum, so a certified lower bound must not exceed it).
fn grid_min(
    side: usize,
    (c0, c1): (f64, f64),
    (b0, b1): (f64, f64),
    f: impl Fn(&Network) -> f64,
    feasible: impl Fn(&Network) -> bool,
) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..side {
        for j in 0..side {
            let d = ParallelIsd {
                spring: 1e5,
                damper: c0 + (c1 - c0) * i as f64 / (side - 1) as f64,
                inertance: b0 + (b1 - b0) * j as f64 / (side - 1) as f64,
            }
            .network();
            if feasible(&d) {
                best = best.min(f(&d));
            }
        }
    }
    best
}

/// The Wk-weighted comfort has an H2 denominator of its own: with the plain
/// measures it is brought to their product. Every role — objective beside
/// a plain constraint, constraint beside a plain objective, weighted sum —
/// against a 161² grid of the numeric closed form, on the seed's vehicle.
#[test]
fn iso_comfort_with_plain_measures_in_every_role_against_a_grid() {
    let rms = |d: &Network, m: Measure| {
        QuarterCar::new(&SEED_VEHICLE, &d.admittance())
            .rms(m, &Road::SMITH_WANG)
            .unwrap_or(f64::INFINITY)
    };
    let base = ParallelIsd {
        spring: 1e5,
        damper: 1000.0,
        inertance: 0.0,
    };
    let (cs, bs) = ((200.0, 5000.0), (0.0, 500.0));
    let vars = vec![
        Variable {
            leaf: ParallelIsd::DAMPER,
            min: cs.0,
            max: cs.1,
        },
        Variable {
            leaf: ParallelIsd::INERTER,
            min: bs.0,
            max: bs.1,
        },
    ];
    let (iso, tyre) = (Measure::ComfortIso2631, Measure::TyreLoad);
    let weighted = Objective::Weighted(vec![
        WeightedTerm {
            measure: iso,
            weight: 1.0,
            reference: 3.0,
        },
        WeightedTerm {
            measure: tyre,
            weight: 0.5,
            reference: 480.0,
        },
    ]);
    let cases: Vec<(Objective, Vec<Constraint>)> = vec![
        (
            Objective::Measure(iso),
            vec![Constraint {
                measure: tyre,
                limit: 490.0,
            }],
        ),
        (
            Objective::Measure(tyre),
            vec![Constraint {
                measure: iso,
                limit: 2.9,
            }],
        ),
        (weighted, vec![]),
    ];
    for (objective, constraints) in cases {
        let p = Problem {
            objective: objective.clone(),
            constraints: constraints.clone(),
            ..problem(SEED_VEHICLE, base, vars.clone(), iso)
        };
        let opt = p.solve(&Options::default()).unwrap();
        let value = |d: &Network| objective.value(&|m| Ok(rms(d, m))).unwrap();
        let feasible = |d: &Network| constraints.iter().all(|c| rms(d, c.measure) <= c.limit);
        let best = grid_min(161, cs, bs, value, feasible);
        let lb = opt.lower_bound.unwrap();
        assert!(opt.certified && opt.converged, "{objective:?}: {opt:?}");
        assert!(
            lb <= best,
            "{objective:?}: bound {lb} above the grid's {best}"
        );
        assert!(
            opt.value <= best * (1.0 + 1e-9),
            "{objective:?}: {} vs {best}",
            opt.value
        );
        assert!(opt.gap.unwrap() <= 1e-6);
        assert!((value(&opt.design) / opt.value - 1.0).abs() < 1e-9);
        for (c, v) in constraints.iter().zip(&opt.constraint_values) {
            assert!(
                *v <= c.limit * (1.0 + 1e-12),
                "{objective:?}: {v} > {}",
                c.limit
            );
        }
    }
}

/// An ISO-comfort–tyre-load Pareto front: non-dominated, each point's bound
/// at most its value, every point converged but the first.
#[test]
fn an_iso_comfort_pareto_front_is_non_dominated() {
    let study = Study {
        vehicle: SEED_VEHICLE,
        base: ParallelIsd {
            spring: 1e5,
            damper: 1000.0,
            inertance: 0.0,
        }
        .network(),
        road: Road::SMITH_WANG,
        objective: vec![(Measure::ComfortIso2631, 1.0)],
        elements: vec![(
            ParallelIsd::DAMPER,
            Interval {
                min: 200.0,
                max: 5000.0,
            },
        )],
        inerter: Some((
            ParallelIsd::INERTER,
            InerterBounds::Inertance(Interval {
                min: 0.0,
                max: 500.0,
            }),
        )),
        constraints: vec![],
        reference: None,
        options: Options::default(),
        payload: None,
    };
    let front = study
        .pareto(Measure::ComfortIso2631, Measure::TyreLoad, 8)
        .unwrap();
    assert!(front.len() >= 6, "{}", front.len());
    for w in front.windows(2) {
        assert!(w[0].second <= w[1].second && w[0].first > w[1].first);
    }
    // (The first level, just above the tyre load's certified minimum, is
    // nearly tangent to its constraint: there the box budget may run out
    // before the gap closes, its bound still holding.)
    for (k, p) in front.iter().enumerate() {
        assert!(
            p.optimum.certified && (k == 0 || p.optimum.converged),
            "point {k}: {p:?}"
        );
        assert!(p.optimum.lower_bound.unwrap() <= p.first * (1.0 + 1e-12));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// Three free elements of Smith & Wang's `isd` layout (inerter in
    /// series with spring ∥ damper) on random vehicles: the certified bound
    /// never above a 21³ scan's best, the value at most that best, the gap
    /// closed.
    #[test]
    fn three_free_layout_elements_against_a_scan(
        sprung in 200.0..450.0f64, unsprung in 25.0..60.0f64, tyre in 1e5..3e5f64,
        m in prop::sample::select(vec![Measure::Comfort, Measure::TyreLoad, Measure::Travel]),
    ) {
        let v = Vehicle { sprung_mass: sprung, unsprung_mass: unsprung, tyre_stiffness: tyre, tyre_damping: 0.0 };
        let opt = isd_layout_against_a_scan(&v, m, &[(1, 5.0, 600.0), (2, 2e3, 2e5), (3, 300.0, 12e3)], 21)?;
        prop_assert!(opt.converged && opt.gap.unwrap() <= 1e-6, "{opt:?}");
    }

    /// All four elements of the `isd` layout free (the static spring too)
    /// on random vehicles, against an 11⁴ scan.
    #[test]
    fn four_free_layout_elements_against_a_scan(
        sprung in 200.0..450.0f64, unsprung in 25.0..60.0f64, tyre in 1e5..3e5f64,
        m in prop::sample::select(vec![Measure::Comfort, Measure::TyreLoad]),
    ) {
        let v = Vehicle { sprung_mass: sprung, unsprung_mass: unsprung, tyre_stiffness: tyre, tyre_damping: 0.0 };
        isd_layout_against_a_scan(&v, m, &[(0, 2e4, 1.2e5), (1, 5.0, 600.0), (2, 2e3, 2e5), (3, 300.0, 12e3)], 11)?;
    }
}

/// The certified optimum of `m` over the `isd` layout's leaves `bounds`
/// (leaf, min, max): certified, its bound never above a `side`ⁿ scan's
/// best, its value at most that best and the exact measure of its design.
fn isd_layout_against_a_scan(
    v: &Vehicle,
    m: Measure,
    bounds: &[(usize, f64, f64)],
    side: usize,
) -> Result<isd_opt::Optimum, TestCaseError> {
    let base = Network::Parallel(vec![
        Network::Spring(50e3),
        Network::Series(vec![
            Network::Inerter(100.0),
            Network::Parallel(vec![Network::Spring(2e4), Network::Damper(3000.0)]),
        ]),
    ]);
    let p = Problem {
        vehicle: *v,
        base: base.clone(),
        road: Road::SMITH_WANG,
        variables: bounds
            .iter()
            .map(|&(leaf, min, max)| Variable { leaf, min, max })
            .collect(),
        objective: Objective::Measure(m),
        constraints: vec![],
    };
    let opt = p.solve(&Options::default()).unwrap();
    let mut best = f64::INFINITY;
    for k in 0..side.pow(bounds.len() as u32) {
        let mut d = base.clone();
        let mut rest = k;
        for &(leaf, min, max) in bounds {
            d.set_leaf(
                leaf,
                min + (max - min) * (rest % side) as f64 / (side - 1) as f64,
            );
            rest /= side;
        }
        best = best.min(rms_of(v, &d, m));
    }
    let lb = opt.lower_bound.unwrap();
    prop_assert!(opt.certified, "{opt:?}");
    prop_assert!(lb <= best, "bound {lb} above the scan's {best}");
    prop_assert!(opt.value <= best * (1.0 + 1e-9), "{} vs {best}", opt.value);
    prop_assert!((rms_of(v, &opt.design, m) / opt.value - 1.0).abs() < 1e-9);
    Ok(opt)
}

/// The optimum on an active constraint is its KKT point: comfort over
/// damper and inertance with the travel held (Smith & Wang's car, spring
/// 60 kN/m, and the seed car's damped tyre) against an independent
/// search along the constraint — for each inertance the damper that puts
/// the travel on its limit by bisection, then golden sections over the
/// inertance — to 1e-10 in value (the certified search used to stop where
/// its first blocked step did: 1.825754303 where 1.825754127 is exact).
#[test]
fn an_optimum_on_an_active_constraint_is_its_kkt_point() {
    let seed = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 2000.0,
    };
    for (car, objective) in [(SMITH_WANG, Measure::Comfort), (seed, Measure::TyreLoad)] {
        let at = |c: f64, b: f64| ParallelIsd {
            spring: 60e3,
            damper: c,
            inertance: b,
        };
        // travel falls as the damper grows: the damper on the limit
        let on_limit = |b: f64, limit: f64| {
            let (mut lo, mut hi) = (100.0, 20_000.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if rms(&car, &at(mid, b), Measure::Travel) > limit {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            hi
        };
        let mut p = problem(
            car,
            at(1000.0, 0.0),
            vec![
                Variable {
                    leaf: ParallelIsd::DAMPER,
                    min: 100.0,
                    max: 20_000.0,
                },
                Variable {
                    leaf: ParallelIsd::INERTER,
                    min: 0.0,
                    max: 500.0,
                },
            ],
            objective,
        );
        // nine tenths of the travel at the free optimum: active
        let free = p.solve(&Options::default()).unwrap();
        let limit = 0.9 * rms_of(&car, &free.design, Measure::Travel);
        let (b, exact) = scan_min(0.0, 500.0, |b| {
            rms(&car, &at(on_limit(b, limit), b), objective)
        });
        p.constraints = vec![Constraint {
            measure: Measure::Travel,
            limit,
        }];
        let opt = p.solve(&Options::default()).unwrap();
        assert!(opt.constraint_values[0] <= limit, "{limit}: {opt:?}");
        assert!(
            opt.constraint_values[0] >= limit * (1.0 - 1e-9),
            "not on the constraint: {opt:?}"
        );
        assert!(
            (opt.value - exact).abs() <= 1e-10 * exact,
            "{} vs {exact} (inertance {b})",
            opt.value
        );
    }
}

/// Two constraints active at once stay met by the closed form, not only by
/// the rational functions (travel and tyre load were 4e-12 and 7e-12 over
/// their limits where a polish step used the starts' slack).
#[test]
fn two_active_constraints_are_both_met() {
    let mut p = problem(
        SMITH_WANG,
        ParallelIsd {
            spring: 50e3,
            damper: 1000.0,
            inertance: 0.0,
        },
        vec![
            Variable {
                leaf: ParallelIsd::SPRING,
                min: 20e3,
                max: 80e3,
            },
            Variable {
                leaf: ParallelIsd::DAMPER,
                min: 500.0,
                max: 10_000.0,
            },
            Variable {
                leaf: ParallelIsd::INERTER,
                min: 0.0,
                max: 500.0,
            },
        ],
        Measure::Comfort,
    );
    p.constraints = vec![
        Constraint {
            measure: Measure::Travel,
            limit: 0.0045,
        },
        Constraint {
            measure: Measure::TyreLoad,
            limit: 472.0,
        },
    ];
    let opt = p.solve(&Options::default()).unwrap();
    for (c, &x) in p.constraints.iter().zip(&opt.constraint_values) {
        assert!(x <= c.limit && x >= c.limit * (1.0 - 1e-9), "{c:?}: {x}");
        assert_eq!(x, rms_of(&SMITH_WANG, &opt.design, c.measure));
    }
}
