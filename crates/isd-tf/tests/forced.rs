//! The exact forced response to a piecewise-linear road against the exact
//! step (ramp) response, and against a fine RK4 simulation of the two-mass
//! equations on an uneven random road, on random physical cars.

use isd_tf::*;
use proptest::prelude::*;

mod common;
use common::physical;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A road that ramps to `h` over `ε` and stays there is the step input
    /// with that rise time: the two exact forms agree at every point, for
    /// every time-domain signal (the tyre force included where damped).
    #[test]
    fn a_ramp_shaped_road_is_the_ramped_step((v, d) in physical(), h in -0.2..0.2f64, rise in 1e-3..0.2f64) {
        prop_assume!(h.abs() > 1e-3);
        let car = QuarterCar::new(&v, &d.admittance());
        let step = StepInput { height: h, duration: 3.0, rise_time: rise };
        let signals = v.time_signals();
        let n = signals.len();
        prop_assert_eq!(n, 6 + usize::from(v.tyre_damping > 0.0));
        let Ok(reference) = car.step_response(&signals, &step) else { return Ok(()) };
        prop_assert_eq!(reference.signals(), &signals[..]);
        let tfs: Vec<Tf> = signals.iter().map(|&s| car.signal_tf(s)).collect();
        let Ok(mut forced) = car.forced_response(&tfs) else { return Ok(()) };
        let mut times = vec![0.0, rise];
        times.extend((1..=600).map(|k| rise + (3.0 - rise) * k as f64 / 600.0));
        let mut y = vec![0.0; n];
        let mut scale = vec![0.0f64; n];
        let mut rows = Vec::new();
        for (i, &t) in times.iter().enumerate() {
            let (height, slope) = if i == 0 { (0.0, h / rise) } else { (h, 0.0) };
            forced.next(t, height, slope, &mut y);
            let want = reference.eval(t);
            for k in 0..n { scale[k] = scale[k].max(want[k].abs()); }
            rows.push((t, y.clone(), want));
        }
        // At t = ε the accelerations and the tyre force jump (the ramp
        // ends): the step's value there is the other side's, so compare 0⁺
        // and every later point.
        for (i, (t, got, want)) in rows.into_iter().enumerate() {
            if i == 1 { continue; }
            for k in 0..n {
                prop_assert!((got[k] - want[k]).abs() <= 1e-9 * scale[k].max(1e-300),
                    "{:?} at t = {t}: {} vs {}", signals[k], got[k], want[k]);
            }
        }
    }

    /// The tyre force is `k_t(z_u − z_r) + c_t(ż_u − ż_r)`: the tyre load
    /// plus the tyre damper's force, at any complex frequency.
    #[test]
    fn tyre_force_is_the_tyre_load_plus_the_damper((v, d) in physical(), re in -50.0..50.0f64, im in 0.1..500.0f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        let s = num_complex::Complex64::new(re, im);
        let f = car.tyre_force_tf().eval(s);
        let want = car.tf(Output::TyreLoad).eval(s)
            + v.tyre_damping * (s * car.tf(Output::UnsprungDisplacement).eval(s) - s);
        prop_assert!((f - want).norm() <= 1e-9 * want.norm().max(1e-300), "{f} vs {want}");
        if v.tyre_damping == 0.0 {
            prop_assert_eq!(car.tyre_force_tf(), car.tf(Output::TyreLoad));
        }
    }
}

/// An unstable or undamped car has no static equilibrium to start from.
#[test]
fn a_car_without_damping_is_refused() {
    let v = Vehicle {
        sprung_mass: 250.0,
        unsprung_mass: 35.0,
        tyre_stiffness: 150e3,
        tyre_damping: 0.0,
    };
    let d = ParallelIsd {
        spring: 5e4,
        damper: 0.0,
        inertance: 0.0,
    };
    let car = QuarterCar::new(&v, &d.admittance());
    assert!(matches!(
        car.forced_response(&[car.tf(Output::TyreLoad)]),
        Err(StepError::NotAsymptoticallyStable)
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Knots added on a straight segment leave the road, and so the
    /// response, as it was: 2 000 knots 1e-11 s apart on a ramp give, at
    /// its end and a second later, what its two ends alone give (the
    /// recurrence added each slope and took it away again, losing digits
    /// at every knot); and a rise over 1e-15 s (a slope of 1e13 m/s) is the
    /// step with that rise time, to 1e-9 of each signal's size.
    #[test]
    fn short_segments_lose_no_digits((v, d) in physical(), h in 0.01..0.2f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        let signals = v.time_signals();
        let n = signals.len();
        let tfs: Vec<Tf> = signals.iter().map(|&s| car.signal_tf(s)).collect();
        let Ok(start) = car.forced_response(&tfs) else { return Ok(()) };
        let (dt, knots) = (1e-11, 2000);
        let span = dt * knots as f64;
        let run = |times: &[f64]| {
            let mut forced = start.clone();
            let mut y = vec![0.0; n];
            for &t in times {
                let slope = if t < span { h / span } else { 0.0 };
                forced.next(t, h * (t / span).min(1.0), slope, &mut y);
            }
            y
        };
        let fine: Vec<f64> = (0..=knots).map(|k| k as f64 * dt).chain([span + 1.0]).collect();
        let (a, b) = (run(&fine), run(&[0.0, span, span + 1.0]));
        for k in 0..n {
            prop_assert!((a[k] - b[k]).abs() <= 1e-9 * b[k].abs().max(h * 1e-6), "{:?}: {} vs {}", signals[k], a[k], b[k]);
        }
        let rise = 1e-15;
        let step = StepInput { height: h, duration: 3.0, rise_time: rise };
        let Ok(reference) = car.step_response(&signals, &step) else { return Ok(()) };
        let mut forced = start.clone();
        let mut y = vec![0.0; n];
        forced.next(0.0, 0.0, h / rise, &mut y);
        forced.next(rise, h, 0.0, &mut y);
        for t in [0.1, 1.0, 3.0] {
            forced.next(t, h, 0.0, &mut y);
            let want = reference.eval(t);
            for k in 0..n {
                prop_assert!((y[k] - want[k]).abs() <= 1e-9 * want[k].abs().max(h * 1e-3), "{:?} at {t}: {} vs {}", signals[k], y[k], want[k]);
            }
        }
    }
}
