//! Any bytes as a spec file: parsing and validation never panic, and an
//! accepted spec evaluates (the fast and general r.m.s. paths, the `norms`
//! document with its error bounds, ISO comfort and H∞ peaks, and the modes)
//! without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(mut model) = isd_spec::parse("fuzz.json", text) {
        model.designs.truncate(4);
        for (d, car) in model.quarter_cars() {
            let _ = car.rms_measures(&model.road);
            if let Some(p) = isd_tf::ParallelIsd::from_network(&d.network()) {
                let _ = p.rms_measures(&model.vehicle, &model.road);
            }
            let _ = car.modes();
        }
        let _ = isd_report::norms(&model, None);
    }
});
