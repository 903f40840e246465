//! Any bytes as a spec file: parsing and validation never panic, an accepted
//! spec evaluates (the fast and general r.m.s. paths, the `norms` document
//! with its error bounds, ISO comfort and H∞ peaks, the modes) without
//! panicking, and oracles look for wrong answers: the straight-line closed
//! form agrees with the general H2 path wherever the latter's error bound
//! says it has the digits, and the modal step-response energy agrees with
//! the H2 step energy wherever the response settles within its window.
#![no_main]
use isd_tf::{Measure, Output, StepInput};
use libfuzzer_sys::fuzz_target;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut model) = isd_spec::parse("fuzz.json", text) else { return };
    model.designs.truncate(4);
    for (d, car) in model.quarter_cars() {
        let general = car.rms_measures(&model.road);
        if let Some(p) = isd_tf::ParallelIsd::from_network(&d.network()) {
            let fast = p.rms_measures(&model.vehicle, &model.road);
            for m in Measure::ALL {
                let trusted = car.rms_error_bound(m).is_some_and(|b| b < 1e-10);
                if let (Some(Ok(a)), Some(Ok(b)), true) = (fast.get(m), general.get(m), trusted) {
                    assert!(close(a, b, 1e-8), "{m:?}: closed form {a} vs general {b}");
                }
            }
        }
        // Modal window integral against the H2 step energy, where the
        // response has died out well inside the window.
        if let Some(poles) = car.characteristic().roots() {
            let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
            let damped = poles.iter().all(|p| -p.re >= 1e-2 * p.norm());
            if slowest > 0.1 && damped && slowest.is_finite() {
                let outputs = [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad];
                let input = StepInput { height: 1.0, duration: 40.0 / slowest, rise_time: 0.0 };
                if let Ok(r) = car.step_response(&outputs, &input) {
                    for (k, o) in outputs.iter().enumerate() {
                        if let Ok(e) = car.step_energy(*o) {
                            let modal = r.integral_of_square(k);
                            if e.is_finite() && e > 1e-200 && e < 1e200 {
                                assert!(close(modal, e, 1e-5), "{o:?}: modal {modal} vs H2 {e}");
                            }
                        }
                    }
                }
            }
        }
        let _ = car.modes();
    }
    let _ = isd_report::norms(&model, None);
});
