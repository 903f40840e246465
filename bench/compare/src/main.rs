//! Reads one comparison job (JSON on stdin), computes every quantity with the
//! isd libraries and times it, and writes the values and the median time per
//! item (JSON on stdout). `compare.py` runs the same job with python-control
//! and scipy and puts the two side by side.

use isd_opt::{Objective, Options, Problem, Variable};
use isd_tf::{
    FlywheelShape, Measure, Network, Output, ParallelIsd, QuarterCar, Road, StepInput, Vehicle,
};
use serde::Deserialize;
use serde_json::{Value, json};
use std::hint::black_box;
use std::io::Read;
use std::time::Instant;

#[derive(Deserialize)]
struct Job {
    vehicle: [f64; 4],
    road: [f64; 2],
    /// `[spring, damper, inertance]` per design.
    designs: Vec<[f64; 3]>,
    /// Frequencies (Hz) of the frequency response of the first design.
    frequencies: Vec<f64>,
    /// Step height (m) and window (s).
    step: [f64; 2],
    /// Pitches (m) and flywheel masses (kg) of the sweep, flywheel radius (m), on the first design.
    sweep: (Vec<f64>, Vec<f64>, f64),
    /// Damper and inertance bounds of the optimisation on the first design.
    optimise: ([f64; 2], [f64; 2]),
    /// Bounds of the isd layout's inerter, second spring and damper.
    layout: ([f64; 2], [f64; 2], [f64; 2]),
    /// Bounds of its static spring when that is free too.
    layout_static: [f64; 2],
    /// The magnitude-and-phase grid of the first three designs: lowest and
    /// highest frequency (Hz), points, and every how many points a value is
    /// reported for the agreement check.
    bode: (f64, f64, usize, usize),
}

/// Median seconds per item of `f` over `items` (each result kept from the
/// optimiser by `black_box`), over enough repetitions for 0.2 s.
fn per_item<I, T>(items: &[I], f: impl Fn(&I) -> T) -> f64 {
    median_time(|| {
        for x in items {
            black_box(f(black_box(x)));
        }
    }) / items.len() as f64
}

/// Median seconds of one run of `f`, over enough repetitions for 0.2 s.
fn median_time<T>(mut f: impl FnMut() -> T) -> f64 {
    let t0 = Instant::now();
    black_box(f());
    let once = t0.elapsed().as_secs_f64().max(1e-9);
    let reps = ((0.2 / once) as usize).clamp(3, 1001);
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[reps / 2]
}

fn main() {
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).expect("stdin");
    let job: Job = serde_json::from_str(&text).expect("a comparison job");
    let [ms, mu, kt, ct] = job.vehicle;
    let vehicle = Vehicle {
        sprung_mass: ms,
        unsprung_mass: mu,
        tyre_stiffness: kt,
        tyre_damping: ct,
    };
    let road = Road {
        roughness: job.road[0],
        speed: job.road[1],
    };
    let designs: Vec<ParallelIsd> = job
        .designs
        .iter()
        .map(|&[spring, damper, inertance]| ParallelIsd {
            spring,
            damper,
            inertance,
        })
        .collect();

    // H2: the three r.m.s. measures per design, from the parameters — by the
    // seed layout's closed form, and by the general path every network takes
    // (the quarter car's polynomial algebra and the H2 solver).
    // Smith & Wang's three, from either kind of result.
    let values = |get: &dyn Fn(Measure) -> Option<Result<f64, isd_tf::Unbounded>>| {
        json!(Measure::ALL.map(|m| get(m).and_then(Result::ok)))
    };
    let closed_form = |d: &ParallelIsd| d.rms_measures(&vehicle, &road);
    let h2: Vec<Value> = designs
        .iter()
        .map(|d| values(&|m| closed_form(d).get(m)))
        .collect();
    let h2_time = per_item(&designs, closed_form);
    let general = |d: &ParallelIsd| QuarterCar::new(&vehicle, &d.admittance()).rms_measures(&road);
    let h2_general: Vec<Value> = designs
        .iter()
        .map(|d| values(&|m| general(d).get(m)))
        .collect();
    let h2_general_time = per_item(&designs, general);
    // The same measures for a family of designs on one vehicle: compiled once
    // as exact rational functions of (k, c, b), then evaluated per design.
    let leaves = [
        ParallelIsd::SPRING,
        ParallelIsd::DAMPER,
        ParallelIsd::INERTER,
    ];
    let compiled = isd_tf::RmsFunctions::new(&vehicle, &designs[0].network(), &leaves, &road)
        .expect("three variables compile");
    let h2_compiled: Vec<Value> = job
        .designs
        .iter()
        .map(|x| values(&|m| compiled.eval(x).get(m)))
        .collect();
    let h2_compiled_time = per_item(&job.designs, |x| compiled.eval(x));

    // Frequency response of body acceleration per road displacement.
    let car = QuarterCar::new(&vehicle, &designs[0].admittance());
    let tf = car.tf(Output::BodyAcceleration);
    let omegas: Vec<f64> = job
        .frequencies
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let response: Vec<[f64; 2]> = omegas
        .iter()
        .map(|&w| {
            let h = tf.eval_jw(w);
            [h.re, h.im]
        })
        .collect();
    let freq_time = per_item(&omegas, |&w| tf.eval_jw(w));

    // Magnitude (dB) and phase (deg) of three outputs of three designs on a
    // log grid, as `isd bode` computes them (one core: the peer's is too).
    let (fmin, fmax, points, every) = job.bode;
    let log_grid = isd_report::FrequencyGrid::Log { fmin, fmax, points };
    let grid = log_grid.points();
    let outputs = [
        Output::BodyAcceleration,
        Output::SuspensionTravel,
        Output::TyreLoad,
    ];
    let tfs: Vec<_> = designs[..3]
        .iter()
        .map(|d| {
            let car = QuarterCar::new(&vehicle, &d.admittance());
            outputs.map(|o| car.tf(o))
        })
        .collect();
    let bode_values: Vec<Vec<Vec<[f64; 2]>>> = tfs
        .iter()
        .map(|t| {
            t.iter()
                .map(|tf| {
                    (0..points)
                        .step_by(every)
                        .map(|i| {
                            let p = tf.bode_at_hz(grid.at(i));
                            [p.magnitude_db, p.phase_deg]
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    let bode_time = median_time(|| {
        let mut sum = 0.0;
        for t in &tfs {
            for tf in t {
                for i in 0..points {
                    let p = tf.bode_at_hz(grid.at(i));
                    sum += p.magnitude_db + p.phase_deg;
                }
            }
        }
        sum
    }) / (points * 9) as f64;

    // Step response peaks, exact.
    let step = StepInput {
        height: job.step[0],
        duration: job.step[1],
        rise_time: 0.0,
    };
    let peaks: Vec<Value> = designs
        .iter()
        .take(20)
        .map(|d| {
            let p = QuarterCar::new(&vehicle, &d.admittance())
                .step_peaks(&step)
                .ok();
            json!(p.map(|p| [
                p.sprung_displacement.value,
                p.sprung_acceleration.value,
                p.unsprung_displacement.value,
                p.unsprung_acceleration.value
            ]))
        })
        .collect();
    let step_time = per_item(&designs[..20], |d| {
        QuarterCar::new(&vehicle, &d.admittance()).step_peaks(&step)
    });

    // Pitch × mass sweep of the first design (compiled rational functions in b).
    let (pitches, masses, radius) = &job.sweep;
    let sweep = isd_opt::Sweep::new(
        &vehicle,
        &designs[0].network(),
        ParallelIsd::INERTER,
        (*radius, FlywheelShape::Disc),
        &road,
        (
            isd_opt::Range {
                min: pitches[0],
                max: *pitches.last().unwrap(),
                points: pitches.len(),
            },
            isd_opt::Range {
                min: masses[0],
                max: *masses.last().unwrap(),
                points: masses.len(),
            },
        ),
        &Measure::ALL,
    )
    .expect("one variable compiles");
    let grid: Vec<Value> = (0..pitches.len())
        .flat_map(|i| (0..masses.len()).map(move |j| (i, j)))
        .map(|(i, j)| {
            let p = sweep.point(i, j);
            json!([
                p.inertance,
                p.measures.get(Measure::Comfort).and_then(Result::ok),
                p.measures.get(Measure::TyreLoad).and_then(Result::ok),
                p.measures.get(Measure::Travel).and_then(Result::ok)
            ])
        })
        .collect();
    let cells: Vec<(usize, usize)> = (0..pitches.len())
        .flat_map(|i| (0..masses.len()).map(move |j| (i, j)))
        .collect();
    let sweep_time = per_item(&cells, |&(i, j)| sweep.point(i, j));

    // Certified optimum of comfort over (damper, inertance).
    let (c, b) = job.optimise;
    let problem = Problem {
        vehicle,
        base: designs[0].network(),
        road,
        variables: vec![
            Variable {
                leaf: ParallelIsd::DAMPER,
                min: c[0],
                max: c[1],
            },
            Variable {
                leaf: ParallelIsd::INERTER,
                min: b[0],
                max: b[1],
            },
        ],
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let optimum = problem
        .solve(&Options::default())
        .expect("the comparison problem solves");
    let opt_time = median_time(|| problem.solve(&Options::default()).is_ok());
    let e = optimum.design.elements();
    // The same over ISO 2631-1 weighted comfort.
    let iso = Problem {
        objective: Objective::Measure(Measure::ComfortIso2631),
        ..problem.clone()
    };
    let iso_optimum = iso
        .solve(&Options::default())
        .expect("the ISO problem solves");
    let iso_time = median_time(|| iso.solve(&Options::default()).is_ok());
    let iso_e = iso_optimum.design.elements();

    // The isd layout (spring ∥ inerter in series with spring ∥ damper), its
    // three elements besides the static spring free: Smith & Wang's layout
    // comparison, one problem.
    let layout = Network::Parallel(vec![
        Network::Spring(designs[0].spring),
        Network::Series(vec![
            Network::Inerter(100.0),
            Network::Parallel(vec![Network::Spring(20e3), Network::Damper(3e3)]),
        ]),
    ]);
    let (b3, k3, c3) = job.layout;
    let layout_problem = Problem {
        vehicle,
        base: layout,
        road,
        variables: [(1, b3), (2, k3), (3, c3)]
            .map(|(leaf, [min, max])| Variable { leaf, min, max })
            .to_vec(),
        objective: Objective::Measure(Measure::Comfort),
        constraints: vec![],
    };
    let layout_optimum = layout_problem
        .solve(&Options::default())
        .expect("the layout problem solves");
    // ... and with its static spring free too: four elements.
    let mut four = layout_problem.clone();
    four.variables.insert(
        0,
        Variable {
            leaf: 0,
            min: job.layout_static[0],
            max: job.layout_static[1],
        },
    );
    let four_optimum = four
        .solve(&Options::default())
        .expect("the four-element problem solves");
    let four_time = median_time(|| four.solve(&Options::default()).is_ok());
    let fe = four_optimum.design.elements();
    let layout_time = median_time(|| layout_problem.solve(&Options::default()).is_ok());
    let le = layout_optimum.design.elements();

    // Operation counts of the compiled evaluations, for BENCHMARKS.md: the
    // terms are grouped by the exponents of all variables but the last, so
    // each term is a coefficient times a power-table entry and an add (2
    // flops) and each group its prefix's three products and an add (4),
    // plus the power table, Routh's test, three divisions and roots.
    let flops = |leaves: &[usize]| {
        let vars: Vec<(usize, f64, f64)> = leaves.iter().map(|&i| (i, 0.0, 1.0)).collect();
        let sym = QuarterCar::with_ring(&vehicle, &designs[0].network().symbolic_admittance(&vars));
        let last = leaves.len().max(1) - 1;
        let cost = |p: &isd_tf::MultiPoly| {
            let groups: std::collections::BTreeSet<[u8; 4]> = p
                .terms()
                .map(|(m, _)| {
                    let mut prefix = [0u8; 4];
                    for (v, &e) in m.iter().enumerate().filter(|&(v, _)| v != last) {
                        prefix[v] = e;
                    }
                    prefix
                })
                .collect();
            2 * p.len() + 4 * groups.len()
        };
        let mut total: usize = sym.characteristic().coeffs().iter().map(&cost).sum();
        let mut den = 0;
        for m in Measure::ALL {
            if let Ok(r) = sym.squared_rms_rational(m, &road) {
                total += cost(&r.num);
                den = cost(&r.den);
            }
        }
        total + den + 7 * leaves.len() + 40
    };

    println!(
        "{}",
        json!({
            "compiled_flops": {"k_c_b": flops(&leaves), "b": flops(&[ParallelIsd::INERTER])},
            "h2": {"values": h2, "seconds_per_design": h2_time},
            "h2_general": {"values": h2_general, "seconds_per_design": h2_general_time},
            "h2_compiled": {"values": h2_compiled, "seconds_per_design": h2_compiled_time},
            "frequency_response": {"values": response, "seconds_per_point": freq_time},
            "bode": {"values": bode_values, "seconds_per_point_output": bode_time},
            "step": {"values": peaks, "seconds_per_design": step_time},
            "sweep": {"values": grid, "seconds_per_design": sweep_time},
            "optimise": {
                "value": optimum.value,
                "lower_bound": optimum.lower_bound,
                "damper": e[ParallelIsd::DAMPER].1,
                "inertance": e[ParallelIsd::INERTER].1,
                "seconds": opt_time,
                "converged": optimum.converged
            },
            "optimise_layout": {
                "value": layout_optimum.value,
                "lower_bound": layout_optimum.lower_bound,
                "inertance": le[1].1,
                "spring": le[2].1,
                "damper": le[3].1,
                "seconds": layout_time,
                "converged": layout_optimum.converged
            },
            "optimise_layout4": {
                "value": four_optimum.value,
                "lower_bound": four_optimum.lower_bound,
                "static": fe[0].1,
                "inertance": fe[1].1,
                "spring": fe[2].1,
                "damper": fe[3].1,
                "seconds": four_time,
                "converged": four_optimum.converged
            },
            "optimise_iso": {
                "value": iso_optimum.value,
                "lower_bound": iso_optimum.lower_bound,
                "damper": iso_e[ParallelIsd::DAMPER].1,
                "inertance": iso_e[ParallelIsd::INERTER].1,
                "seconds": iso_time,
                "converged": iso_optimum.converged
            }
        })
    );
}
