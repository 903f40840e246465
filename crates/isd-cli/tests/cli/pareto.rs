//! `isd pareto`: certified fronts.

use crate::util::*;

#[test]
fn pareto_front_of_comfort_and_tyre_load() {
    let sw = spec("smith-wang-2004.json");
    let doc = json(&[
        "pareto",
        &sw,
        "--json",
        "--design",
        "passive",
        "--objectives",
        "comfort,tyre_load",
        "--damper",
        "500:5000",
        "--inertance",
        "0:250",
        "--points",
        "5",
    ]);
    let points = doc["points"].as_array().unwrap();
    assert!(points.len() >= 3, "{doc}");
    for w in points.windows(2) {
        assert!(w[0]["tyre_load"].as_f64() <= w[1]["tyre_load"].as_f64());
        assert!(w[0]["comfort"].as_f64() > w[1]["comfort"].as_f64());
    }
}

/// A front over a pitch catalogue, in the designer's terms: every point names
/// a catalogue pitch and the lightest flywheel in the mass bounds, which give
/// back its inertance; the CSV has the same points as the JSON, number for
/// number; the text gives the units.
#[test]
fn pareto_over_a_pitch_catalogue_in_csv_json_and_text() {
    let seed = spec("paper-2022.json");
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "pareto",
            seed.as_str(),
            "--design",
            "ball-screw",
            "--objectives",
            "comfort_iso2631,tyre_load",
            "--pitch-catalogue",
            "0.005,0.01,0.02,0.04",
            "--mass",
            "0.2:3",
            "--points",
            "4",
        ];
        a.extend_from_slice(extra);
        a
    };
    let doc = json(&args(&["--json"]));
    let points = doc["points"].as_array().unwrap();
    assert!(points.len() >= 2, "{doc}");
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&seed).unwrap()).unwrap();
    let design = model["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == "ball-screw")
        .unwrap();
    let radius = design["inerter"]["flywheel_radius"].as_f64().unwrap();
    for p in points {
        let d = &p["design"];
        let (pitch, m, b) = (
            d["pitch"].as_f64().unwrap(),
            d["flywheel_mass"].as_f64().unwrap(),
            d["inertance"].as_f64().unwrap(),
        );
        assert!([0.005, 0.01, 0.02, 0.04].contains(&pitch), "{p}");
        assert!((0.2..=3.0).contains(&m), "{p}");
        // a disc flywheel: I = m r²/2, b = (2π/p)² I
        let want = (std::f64::consts::TAU / pitch).powi(2) * 0.5 * m * radius * radius;
        assert!((want - b).abs() <= 1e-9 * b.max(1.0), "{want} vs {b}");
        assert!(p["lower_bound"].as_f64().unwrap() <= p["comfort_iso2631"].as_f64().unwrap());
    }
    let out = isd(&args(&["--csv"]));
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "comfort_iso2631,tyre_load,lower_bound,certified,spring,damper,inertance,pitch,flywheel_mass"
        )
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| match v {
                    "true" => 1.0,
                    "false" => 0.0,
                    v => v.parse().unwrap(),
                })
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), points.len());
    for (row, p) in rows.iter().zip(points) {
        let d = &p["design"];
        let want = [
            p["comfort_iso2631"].as_f64(),
            p["tyre_load"].as_f64(),
            p["lower_bound"].as_f64(),
            Some(if p["certified"] == true { 1.0 } else { 0.0 }),
            d["spring"].as_f64(),
            d["damper"].as_f64(),
            d["inertance"].as_f64(),
            d["pitch"].as_f64(),
            d["flywheel_mass"].as_f64(),
        ];
        assert_eq!(row.iter().map(|v| Some(*v)).collect::<Vec<_>>(), want);
    }
    let text = String::from_utf8(isd(&args(&[])).stdout).unwrap();
    let units = text.lines().nth(1).unwrap();
    for unit in ["m/s²", "N/m", "N·s/m", "kg", "mm"] {
        assert!(units.contains(unit), "{text}");
    }
}

/// `--sprung-mass` makes every point robust: the JSON says over which
/// masses, each point's comfort is the robust optimum's worst case at its
/// tyre-load level, the last point is `isd optimise --sprung-mass`'s
/// optimum, and the text says so; a bad interval exits 2.
#[test]
fn a_pareto_front_robust_to_payload() {
    let sw = spec("smith-wang-2004.json");
    // `command` with the bounds, the payload `masses` and `extra`
    let run = |command: &'static str, masses: &'static str, extra: &[&'static str]| {
        let mut a = vec![
            command,
            sw.as_str(),
            "--design",
            "passive",
            "--damper",
            "500:5000",
            "--inertance",
            "0:300",
            "--sprung-mass",
            masses,
        ];
        if command == "pareto" {
            a.extend(["--objectives", "comfort,tyre_load"]);
        }
        a.extend_from_slice(extra);
        isd(&a)
    };
    let doc: Value =
        serde_json::from_slice(&run("pareto", "200:350", &["--json", "--points", "4"]).stdout)
            .unwrap();
    assert_eq!(
        doc["payload"]["sprung_mass"],
        serde_json::json!([200.0, 350.0])
    );
    assert_eq!(doc["payload"]["unsprung_mass"], Value::Null);
    let points = doc["points"].as_array().unwrap();
    assert!(points.len() >= 2, "{doc}");
    let alone: Value =
        serde_json::from_slice(&run("optimise", "200:350", &["--json"]).stdout).unwrap();
    assert_eq!(points.last().unwrap()["comfort"], alone["value"]);
    let text = run("pareto", "200:350", &["--points", "2"]);
    assert!(String::from_utf8_lossy(&text.stdout).starts_with("payload sprung mass 200–350 kg"));
    let bad = run("pareto", "350:200", &[]);
    assert_eq!(
        bad.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&bad.stderr)
    );
}

/// A front's two ends are the single-objective optima, certified: here the
/// least tyre load has the inertance on its lower bound, where the level held
/// just above that minimum used to find no feasible design and the end was
/// dropped; over a pitch catalogue the first point is the catalogue's least
/// tyre load.
#[test]
fn a_front_keeps_both_certified_ends() {
    let seed = spec("paper-2022.json");
    let run = |args: &[&'static str]| {
        let mut a = vec![seed.as_str(), "--json"];
        a.extend_from_slice(args);
        a
    };
    for bounds in [
        &[
            "--design",
            "isd",
            "--inertance",
            "20:500",
            "--damper",
            "100:10000",
        ][..],
        &[
            "--design",
            "ball-screw",
            "--pitch-catalogue",
            "0.005,0.01,0.02,0.04",
            "--mass",
            "0.2:3",
        ][..],
    ] {
        let front = json(
            &[
                &["pareto"][..],
                &run(bounds),
                &["--objectives", "comfort_iso2631,tyre_load", "--points", "3"],
            ]
            .concat(),
        );
        let points = front["points"].as_array().unwrap();
        for (objective, end) in [
            ("tyre_load", &points[0]),
            ("comfort_iso2631", points.last().unwrap()),
        ] {
            let alone =
                json(&[&["optimise"][..], &run(bounds), &["--objective", objective]].concat());
            let (want, got) = (
                alone["value"].as_f64().unwrap(),
                end[objective].as_f64().unwrap(),
            );
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{objective}: {got} vs {want}\n{front}"
            );
            assert_eq!(end["certified"], true, "{end}");
        }
    }
}
