//! Any bytes as a spec file: parsing and validation never panic, and an
//! accepted spec evaluates (norms, step peaks, modes) without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(model) = isd_spec::parse("fuzz.json", text) {
        for (_, car) in model.quarter_cars().take(4) {
            let _ = car.rms_measures(&model.road);
            let _ = car.modes();
        }
    }
});
