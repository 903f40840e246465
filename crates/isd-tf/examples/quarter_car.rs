//! The README's "Using the crates": one quarter car through isd-tf's API.
//! `cargo run --release -p isd-tf --example quarter_car`

use isd_tf::{
    Measure, Network, Output, ParallelIsd, QuarterCar, RmsFunctions, Road, StepInput, Vehicle,
};

fn main() {
    let vehicle = Vehicle {
        sprung_mass: 250.0,
        unsprung_mass: 35.0,
        tyre_stiffness: 150e3,
        tyre_damping: 0.0,
    };
    let design = ParallelIsd {
        spring: 50e3,
        damper: 3e3,
        inertance: 100.0,
    };
    let car = QuarterCar::new(&vehicle, &design.admittance());
    let tf = car.tf(Output::BodyAcceleration); // exact polynomials (python-control: tf)
    let point = tf.bode_at_hz(2.0); // dB and degrees (bode)
    let curve = tf.bode(&[0.5, 1.0, 2.0, 5.0]); // the phase continuous along frequency
    let comfort = car.rms(Measure::Comfort, &Road::SMITH_WANG); // Ok(m/s²) or Err(Unbounded::…)
    let digits = car.rms_error_bound(Measure::Comfort); // its relative error bound
    let all3 = design.rms_measures(&vehicle, &Road::SMITH_WANG); // the three measures, straight-line closed form (~70 ns)
    let peaks = car.step_peaks(&StepInput {
        height: 0.05,
        duration: 3.0,
        rise_time: 0.0,
    });
    let modes = car.modes(); // body and wheel-hop frequency, damping ratio
    // squared r.m.s. as an exact rational function of chosen elements (leaves, depth-first),
    // here (c, b) of the parallel layout, and compiled for sweeps:
    let net: Network = design.network(); // parallel(spring, damper, inerter)
    let leaves = [ParallelIsd::DAMPER, ParallelIsd::INERTER];
    let sym = QuarterCar::with_ring(
        &vehicle,
        &net.symbolic_admittance(&leaves.map(|i| (i, 0.0, 1.0))),
    );
    let rational = sym.squared_rms_rational(Measure::Comfort, &Road::SMITH_WANG);
    let fast = RmsFunctions::new(&vehicle, &net, &leaves, &Road::SMITH_WANG);
    println!(
        "{point:?}\n{curve:?}\n{comfort:?} (relative error ≤ {digits:?})\n{all3:?}\n{peaks:?}\n{modes:?}"
    );
    println!(
        "comfort² as a rational in (c, b): {} / {} terms; compiled at (3000, 100): {:?}",
        rational.as_ref().map_or(0, |r| r.num.len()),
        rational.as_ref().map_or(0, |r| r.den.len()),
        fast.map(|f| f.eval(&[3e3, 100.0]).get(Measure::Comfort))
    );
}
