//! Any bytes as the `network` of a design on a fixed vehicle: the network
//! parser and validator never panic, and an accepted network's admittance,
//! measures and leaf paths are computed without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(network) = std::str::from_utf8(data) else { return };
    let text = format!(
        r#"{{"name": "f", "vehicle": {{"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000}},
            "designs": [{{"name": "n", "network": {network}}}]}}"#
    );
    if let Ok(model) = isd_spec::parse("fuzz.json", &text) {
        let design = &model.designs[0];
        let net = design.network();
        let _ = net.leaf_paths();
        let _ = net.without_inerters();
        for (_, car) in model.quarter_cars() {
            let _ = car.rms_measures(&model.road);
        }
    }
});
