//! `isd step`: exact step-response peaks.

use crate::util::*;

#[test]
fn step_peaks_of_the_seed_vehicle() {
    let doc = json(&["step", &spec("paper-2022.json"), "--json"]);
    assert_eq!(doc["height"], 0.11);
    for d in doc["designs"].as_array().unwrap() {
        for key in [
            "peak_sprung_displacement",
            "peak_sprung_acceleration",
            "peak_unsprung_displacement",
            "peak_unsprung_acceleration",
        ] {
            assert!(d[key].as_f64().unwrap() > 0.0, "{key}");
        }
        // a step of 0.11 m overshoots
        assert!(d["peak_sprung_displacement"].as_f64().unwrap() > 0.11);
    }
}
