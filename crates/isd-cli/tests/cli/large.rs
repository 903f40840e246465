//! Large inputs: many designs through every command.

use crate::util::*;

/// A spec with 10 000 designs: every command that reads them all answers,
/// one entry per design, each design's numbers the same as alone.
#[test]
fn ten_thousand_designs() {
    let designs: Vec<String> = (0..10_000)
        .map(|i| {
            let k = 2e4 + 10.0 * i as f64;
            let b = (i % 100) as f64 * 3.0;
            format!(r#"{{"name": "d{i}", "spring": {k}, "damper": 1500.0, "inerter": {{"inertance": {b}}}}}"#)
        })
        .collect();
    let text = format!(
        r#"{{"name": "many", "vehicle": {{"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000}},
        "designs": [{}]}}"#,
        designs.join(",")
    );
    let (out, file) = with_spec("norms", &text);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let all = doc["designs"].as_array().unwrap();
    assert_eq!(all.len(), 10_000);
    // Design 4321 alone gives the same numbers.
    let one = format!(
        r#"{{"name": "one", "vehicle": {{"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000}},
        "designs": [{}]}}"#,
        designs[4321]
    );
    let (alone, _) = with_spec("norms", &one);
    let alone: Value = serde_json::from_slice(&alone.stdout).unwrap();
    assert_eq!(all[4321]["comfort"], alone["designs"][0]["comfort"]);
    for command in ["step", "tf"] {
        let out = isd(&[command, &file, "--json"]);
        assert!(out.status.success());
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(
            doc["designs"].as_array().unwrap().len(),
            10_000,
            "{command}"
        );
    }
}
