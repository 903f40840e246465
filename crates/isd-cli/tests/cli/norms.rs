//! `isd norms`: r.m.s. measures, ISO 2631 comfort, band limits, H∞ peaks.

use crate::util::*;

#[test]
fn norms_of_the_seed_vehicle() {
    let doc = json(&["norms", &spec("paper-2022.json"), "--json"]);
    let designs = doc["designs"].as_array().unwrap();
    let passive = &designs[0];
    assert_eq!(passive["name"], "passive");
    assert_eq!(passive["inertance"], 0.0);
    for key in ["comfort", "tyre_load", "travel"] {
        assert!(passive[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // tyre damping plus inerter: comfort is unbounded, reported as null with a reason
    let isd = &designs[1];
    assert_eq!(isd["name"], "isd");
    assert!(isd["comfort"].is_null());
    assert!(isd["tyre_load"].as_f64().unwrap() > passive["tyre_load"].as_f64().unwrap());
    let warnings: Vec<&str> = doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("\"isd\"") && w.contains("comfort") && w.contains("feedthrough"))
    );
    // the ball screw of the contract: 20 mm pitch, 1.5 kg disc of 59 mm radius
    let bs = &designs[2];
    assert!((bs["inertance"].as_f64().unwrap() - 257.6707).abs() < 1e-3);
    assert_eq!(bs["pitch"], 0.02);
    assert_eq!(bs["flywheel_mass"], 1.5);
}

#[test]
fn norms_without_tyre_damping_are_all_finite() {
    let (out, _) = with_spec("norms", GOOD);
    assert!(out.status.success());
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    for d in doc["designs"].as_array().unwrap() {
        for key in ["comfort", "tyre_load", "travel"] {
            assert!(d[key].as_f64().is_some(), "{key} of {}", d["name"]);
        }
    }
    assert!(doc["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn transmission_zero_and_undamped_design_are_reported_not_printed_as_numbers() {
    // c = 0: body acceleration vanishes where k = b ω², i.e. at √(k/b)/2π Hz;
    // with no damping anywhere the r.m.s. measures are unbounded
    let text = r#"{"name":"z","vehicle":{"sprung_mass":100,"unsprung_mass":25,"tyre_stiffness":1e5},
      "designs":[{"name":"undamped-isd","spring":10000,"damper":0,"inerter":{"inertance":100}}]}"#;
    let (_, path) = with_spec("tf", text);
    let f0 = (10000.0f64 / 100.0).sqrt() / std::f64::consts::TAU;
    let doc = json(&["bode", &path, "--json", "--frequencies", &format!("{f0},1")]);
    let body = &doc["designs"][0]["sprung_acceleration"];
    assert!(body["magnitude_db"][0].is_null() && body["phase_deg"][0].is_null());
    assert!(body["magnitude_db"][1].as_f64().is_some());
    assert!(
        doc["warnings"][0]
            .as_str()
            .unwrap()
            .contains("transmission zero")
    );
    let norms = json(&["norms", &path, "--json"]);
    for key in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        assert!(norms["designs"][0][key].is_null(), "{key}");
    }
    // One warning per r.m.s. measure and per H∞ peak (six outputs).
    let warnings = norms["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 4 + 6);
    assert!(
        warnings
            .iter()
            .all(|w| w.as_str().unwrap().contains("not asymptotically stable"))
    );
    assert!(
        norms["warnings"][0]
            .as_str()
            .unwrap()
            .contains("not asymptotically stable")
    );
}

#[test]
fn iso2631_comfort_on_an_iso8608_road() {
    let doc = json(&["norms", &spec("paper-2022-iso8608-b.json"), "--json"]);
    // Class B: κ = G_d(n₀)·n₀²/2 = 64e-6 · 0.01 / 2.
    assert!((doc["road_roughness"].as_f64().unwrap() - 3.2e-7).abs() < 1e-20);
    let designs = doc["designs"].as_array().unwrap();
    for d in designs {
        assert!(d["comfort_iso2631"].as_f64().unwrap() > 0.0, "{d}");
    }
    // Plain comfort is unbounded with tyre damping and an inerter; Wk comfort is not.
    assert!(designs[1]["comfort"].is_null());
    let bad = [
        (r#"{"roughness": 5e-7, "class": "B"}"#, "road.class"),
        (r#"{"class": "Z", "speed": 20}"#, "road.class"),
        (r#"{"class": "B", "speed": -1}"#, "road.speed"),
    ];
    for (road, field) in bad {
        let text = format!(
            r#"{{"name": "t", "vehicle": {{"sprung_mass": 118.0, "unsprung_mass": 30.0, "tyre_stiffness": 200000.0}},
               "designs": [{{"name": "p", "spring": 100000.0, "damper": 1000.0}}], "road": {road}}}"#
        );
        let (out, path) = with_spec("norms", &text);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{road}: {err}");
        assert!(err.contains(field) && err.contains(&path), "{road}: {err}");
    }
}

#[test]
fn band_limited_measures_and_hinf_peaks() {
    let paper = spec("paper-2022.json");
    let full = json(&["norms", &paper, "--json"]);
    let band = json(&["norms", &paper, "--json", "--band", "0.5:20"]);
    assert_eq!(band["band_hz"], serde_json::json!([0.5, 20.0]));
    let (f, b) = (&full["designs"][1], &band["designs"][1]);
    // Unbounded over all frequencies, finite within a band.
    assert!(f["comfort"].is_null() && b["comfort"].as_f64().unwrap() > 0.0);
    for key in ["tyre_load", "travel", "comfort_iso2631"] {
        assert!(
            b[key].as_f64().unwrap() < f[key].as_f64().unwrap(),
            "{key}: a band holds less power"
        );
    }
    let hinf = &f["hinf"];
    assert!(
        hinf["body_acceleration"]["gain"].is_null(),
        "improper with tyre damping and an inerter"
    );
    let travel = &hinf["suspension_travel"];
    assert!(
        travel["gain"].as_f64().unwrap() > 1.0 && travel["frequency_hz"].as_f64().unwrap() > 0.5
    );
    // Agrees with the Bode data near the peak.
    let fz = travel["frequency_hz"].as_f64().unwrap().to_string();
    let bode = json(&["bode", &paper, "--json", "--frequencies", &fz]);
    let db = bode["designs"][1]["suspension_travel"]["magnitude_db"][0]
        .as_f64()
        .unwrap();
    assert!((10f64.powf(db / 20.0) / travel["gain"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    let out = isd(&["norms", &paper, "--band", "20:1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--band"));
}

/// A design whose H2 system is beyond double precision (nearly undamped modes
/// six decades apart: a 3 µkg inerter between two dampers on a stiff
/// spring): no number is printed for it, each withheld measure says why,
/// and the well-conditioned design beside it is unaffected.
#[test]
fn measures_beyond_double_precision_are_withheld() {
    let path = std::env::temp_dir().join(format!("isd-ill-{}.json", std::process::id()));
    std::fs::write(
        &path,
        r#"{"name": "ill", "vehicle": {"sprung_mass": 6.17825655189319, "unsprung_mass": 846.3387768705734,
             "tyre_stiffness": 60278.30501494436, "tyre_damping": 0.0},
            "designs": [
              {"name": "far-apart", "network": {"parallel": [{"inerter": 123.6209429073928}, {"spring": 362236356.652359},
                {"series": [{"damper": 43.89915240119483}, {"inerter": 3.0435842609478515e-6}, {"damper": 157.94637393926314}]}]}},
              {"name": "passive", "spring": 50000.0, "damper": 3000.0}],
            "road": {"roughness": 5e-7, "speed": 25.0}}"#,
    )
    .unwrap();
    let doc = json(&["norms", path.to_str().unwrap(), "--json"]);
    std::fs::remove_file(&path).ok();
    let (far, passive) = (&doc["designs"][0], &doc["designs"][1]);
    let warnings: Vec<&str> = doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    for key in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        assert!(far[key].is_null(), "{key}: {}", far[key]);
        assert!(
            warnings.iter().any(|w| w.contains("\"far-apart\"")
                && w.contains(key)
                && w.contains("not computed")),
            "{key}: {warnings:?}"
        );
        assert!(passive[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("too ill-conditioned for double precision"))
    );
}

/// An undamped design (no damper, no tyre damping) has a finite r.m.s. over
/// a band that holds neither of its modes (1.94 and 12.08 Hz): each measure
/// the band's integral of `isd psd` on a fine grid (an independent route:
/// the gains, not the partial fractions); over a band holding a mode it is
/// unbounded, null with a warning.
#[test]
fn an_undamped_design_has_band_values_between_its_modes() {
    let text = r#"{"name":"u","vehicle":{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000},
      "designs":[{"name":"undamped","spring":50000,"damper":0}]}"#;
    let (_, path) = with_spec("norms", text);
    let n = 20001;
    let psd = json(&[
        "psd",
        &path,
        "--json",
        "--fmin",
        "0.5",
        "--fmax",
        "1.5",
        "--points",
        &n.to_string(),
    ]);
    let d = &psd["designs"][0];
    let f: Vec<f64> = d["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let norms = json(&["norms", &path, "--json", "--band", "0.5:1.5"]);
    for (key, column, scale) in [
        ("comfort", "sprung_acceleration", 1.0),
        ("tyre_load", "tyre_load", 1.0),
        ("travel", "suspension_travel", 1.0),
        ("comfort_iso2631", "comfort_iso2631", 1.0),
    ] {
        let p: Vec<f64> = d[column]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let integral: f64 = (1..n)
            .map(|i| 0.5 * (p[i] + p[i - 1]) * (f[i] - f[i - 1]))
            .sum();
        let want = scale * integral.sqrt();
        let got = norms["designs"][0][key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key}: {norms}"));
        assert!((got / want - 1.0).abs() < 1e-6, "{key}: {got} vs {want}");
    }
    let across = json(&["norms", &path, "--json", "--band", "1.5:3"]);
    assert!(across["designs"][0]["comfort"].is_null(), "{across}");
    assert!(
        across["warnings"]
            .to_string()
            .contains("comfort is unbounded"),
        "{across}"
    );
}
