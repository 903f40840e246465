//! Network designs and inerter non-idealities across the commands.

use crate::util::*;

#[test]
fn networks_and_their_presets() {
    let layouts = json(&["norms", &spec("layouts-smith-wang.json"), "--json"]);
    let sw = json(&["norms", &spec("smith-wang-2004.json"), "--json"]);
    let by_name = |doc: &Value, name: &str| {
        doc["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == name)
            .unwrap()
            .clone()
    };
    // The parallel layout written as a network gives the parallel design's numbers.
    let (net, par) = (
        by_name(&layouts, "parallel"),
        by_name(&sw, "parallel-inerter"),
    );
    for key in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        assert!(
            (net[key].as_f64().unwrap() / par[key].as_f64().unwrap() - 1.0).abs() < 1e-12,
            "{key}"
        );
    }
    assert_eq!(
        net["network"],
        "parallel(spring 50000, damper 3000, inerter 50)"
    );
    assert_eq!(net["static_stiffness"], 50000.0);
    assert!(net.get("spring").is_none());
    for name in [
        "series-damper-inerter",
        "inerter-series-spring",
        "isd",
        "ids",
        "non-ideal-ball-screw",
    ] {
        let d = by_name(&layouts, name);
        assert!(
            d["comfort"].as_f64().unwrap() > 0.0 && d["tyre_load"].as_f64().unwrap() > 0.0,
            "{name}"
        );
    }
    // Every command takes networks.
    for command in ["step", "bode", "tf"] {
        let out = isd(&[command, &spec("layouts-smith-wang.json"), "--json"]);
        assert!(
            out.status.success(),
            "{command}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let vehicle =
        r#""vehicle": {"sprung_mass": 250.0, "unsprung_mass": 35.0, "tyre_stiffness": 150000.0}"#;
    let bad = [
        (
            r#"{"parallel": [{"spring": 1e4}]}"#,
            "designs[0].network.parallel",
            "at least two branches",
        ),
        (
            r#"{"series": [{"spring": 1e4}, {"damper": 100}]}"#,
            "designs[0].network",
            "static load",
        ),
        (
            r#"{"parallel": [{"spring": 1e4}, {"series": [{"damper": -5}, {"inerter": 10}]}]}"#,
            "designs[0].network.parallel[1].series[0].damper",
            "positive",
        ),
        (
            r#"{"parallel": [{"spring": 1e4}, {"mass": 3}]}"#,
            "designs[0].network.parallel[1]",
            "unknown variant",
        ),
        (
            r#"{"parallel": [{"spring": 1e4}, {"inerter": {"inertance": 10, "series_stiffness": 0}}]}"#,
            "series_stiffness",
            "positive",
        ),
    ];
    for (network, path, needle) in bad {
        let text = format!(
            r#"{{"name": "t", {vehicle}, "designs": [{{"name": "n", "network": {network}}}]}}"#
        );
        let (out, file) = with_spec("norms", &text);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{network}: {err}");
        assert!(
            err.contains(path) && err.contains(needle) && err.contains(&file),
            "{network}: {err}"
        );
    }
    let both = format!(
        r#"{{"name": "t", {vehicle}, "designs": [{{"name": "n", "spring": 1e4, "network": {{"spring": 1e4}}}}]}}"#
    );
    let (out, _) = with_spec("norms", &both);
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("designs[0].spring cannot be given together with network")
    );
}

#[test]
fn flywheel_mass_carried_by_a_terminal() {
    // A 2 kg flywheel on the wheel side is the same as a 2 kg heavier wheel.
    let carried = r#"{"name": "t", "vehicle": {"sprung_mass": 250.0, "unsprung_mass": 35.0, "tyre_stiffness": 150000.0},
      "designs": [{"name": "n", "spring": 5e4, "damper": 3e3,
                   "inerter": {"pitch": 0.04, "flywheel_mass": 2.0, "flywheel_radius": 0.05, "flywheel_mass_on": "unsprung"}}]}"#;
    let heavier = r#"{"name": "t", "vehicle": {"sprung_mass": 250.0, "unsprung_mass": 37.0, "tyre_stiffness": 150000.0},
      "designs": [{"name": "n", "spring": 5e4, "damper": 3e3,
                   "inerter": {"pitch": 0.04, "flywheel_mass": 2.0, "flywheel_radius": 0.05}}]}"#;
    let (a, _) = with_spec("norms", carried);
    let (b, _) = with_spec("norms", heavier);
    let (a, b): (Value, Value) = (
        serde_json::from_slice(&a.stdout).unwrap(),
        serde_json::from_slice(&b.stdout).unwrap(),
    );
    assert_eq!(a["designs"][0]["added_unsprung_mass"], 2.0);
    for key in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        assert_eq!(a["designs"][0][key], b["designs"][0][key], "{key}");
    }
    let bad = carried.replace(
        r#""flywheel_mass": 2.0, "flywheel_radius": 0.05,"#,
        r#""flywheel_inertia": 0.0025,"#,
    );
    let (out, _) = with_spec("norms", &bad);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("designs[0].inerter.flywheel_mass_on"));
}

/// A network whose admittance, as one polynomial ratio, has lost its digits
/// (sixteen or thirty-one distinct series spring–inerter branches beside a
/// damper: `tf` listed right-half-plane poles of this passive network and
/// `step` a body peak of 10¹² mm) is refused with exit 2, naming the network
/// and how wrong its polynomial form is; four such branches still answer,
/// stable.
#[test]
fn a_network_whose_polynomial_form_loses_its_digits_is_refused() {
    let spec_of = |n: usize| {
        let branches: Vec<String> = (0..n)
            .map(|i| {
                format!(
                    r#"{{"series":[{{"spring":{}}},{{"inerter":{}}}]}}"#,
                    1e4 * (1.0 + 0.03 * i as f64),
                    10.0 * (1.0 + 0.05 * i as f64)
                )
            })
            .collect();
        format!(
            r#"{{"name":"big","vehicle":{{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000}},
            "designs":[{{"name":"big","network":{{"parallel":[{{"spring":50000}},{{"damper":3000}},{}]}}}}]}}"#,
            branches.join(",")
        )
    };
    for n in [16, 31] {
        for command in ["step", "tf", "norms", "bode"] {
            let (out, _file) = with_spec(command, &spec_of(n));
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{n} {command}: {err}");
            assert!(
                err.contains("designs[0].network cannot be held in double precision"),
                "{err}"
            );
        }
    }
    let (out, file) = with_spec("norms", &spec_of(4));
    assert!(out.status.success());
    let out = isd(&["tf", &file]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ζ = ") && !text.contains("ζ = -"), "{text}");
}
