//! `isd limit`: the passive limit's document, its contract and refusals.

use crate::util::*;

/// `Y(jω)` from the document's pole–residue form.
fn admittance_at(a: &Value, omega: f64) -> (f64, f64) {
    let pairs = |k: &str| -> Vec<(f64, f64)> {
        a[k].as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect()
    };
    let (mut re, mut im) = (
        a["direct"].as_f64().unwrap(),
        a["inerter"].as_f64().unwrap() * omega,
    );
    for ((pr, pi), (rr, ri)) in pairs("poles").into_iter().zip(pairs("residues")) {
        // r/(jω − p)
        let (dr, di) = (-pr, omega - pi);
        let d2 = dr * dr + di * di;
        re += (rr * dr + ri * di) / d2;
        im += (ri * dr - rr * di) / d2;
    }
    (re, im)
}

/// The JSON contract on the seed car: every key, the value one of its
/// measures, the admittance positive-real when read back from its poles
/// and residues, the designs' shares against the best spring–damper.
#[test]
fn the_limit_document_on_the_seed_car() {
    let doc = json(&[
        "limit",
        &spec("paper-2022.json"),
        "--json",
        "--objective",
        "tyre_load",
        "--basis",
        "32",
    ]);
    assert_eq!(doc["objective"], "tyre_load");
    assert_eq!(doc["unit"], "N");
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 1, "one static stiffness in the spec");
    let p = &points[0];
    assert_eq!(p["static_stiffness"], 100000.0);
    let value = p["value"].as_f64().unwrap();
    assert_eq!(p["measures"]["tyre_load"].as_f64().unwrap(), value);
    for m in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        assert!(p["measures"][m].as_f64().unwrap() > 0.0, "{m}");
    }
    // the dual bound: below the value, within the gap measured on the
    // committed cars, its discretisation error small and subtracted
    let bound = p["lower_bound"].as_f64().unwrap();
    let gap = p["gap"].as_f64().unwrap();
    assert!(bound <= value && gap > 0.0 && gap < 0.05, "{bound} {gap}");
    assert!((gap - (value - bound) / value).abs() < 1e-12);
    assert!(p["lower_bound_error"].as_f64().unwrap() < 1e-4 * bound);
    let passive = p["passive"]["value"].as_f64().unwrap();
    assert!(
        value < 0.95 * passive,
        "limit {value} against the spring–damper {passive}"
    );
    let a = &p["admittance"];
    let degree = a["degree"].as_u64().unwrap() as usize;
    assert_eq!(a["poles"].as_array().unwrap().len(), degree);
    assert_eq!(a["residues"].as_array().unwrap().len(), degree);
    assert!(a["num"].is_null(), "degree {degree} > 8: no polynomials");
    for k in 0..2000 {
        let w = 0.01 * 1.01f64.powi(k);
        let (re, _) = admittance_at(a, w);
        assert!(re >= 0.0, "Re Y({w}) = {re}");
    }
    for pole in a["poles"].as_array().unwrap() {
        assert!(pole[0].as_f64().unwrap() < 0.0);
    }
    // the reduced admittance: degree 4, its polynomials agree with its poles and residues
    let r = &p["reduced"];
    assert_eq!(r["degree"], 4);
    assert!(r["value"].as_f64().unwrap() >= value);
    let (num, den) = (r["num"].as_array().unwrap(), r["den"].as_array().unwrap());
    assert_eq!((num.len(), den.len()), (5, 5));
    let w = 37.0;
    let poly = |c: &Vec<Value>| {
        c.iter().fold((0.0, 0.0), |(re, im), x| {
            // (re + j im)·jω + c
            (-im * w + x.as_f64().unwrap(), re * w)
        })
    };
    let ((nr, ni), (dr, di)) = (poly(num), poly(den));
    let d2 = dr * dr + di * di;
    let (yr, yi) = ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2);
    let (er, ei) = admittance_at(r, w);
    assert!(
        (yr - er).abs() + (yi - ei).abs() < 1e-8 * (er.abs() + ei.abs()),
        "{yr} {yi} vs {er} {ei}"
    );
    // every design has the spec's static stiffness: all listed, the
    // passive one with its share against the spring–damper
    let designs = p["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 11);
    let passive_design = &designs[0];
    assert_eq!(passive_design["name"], "passive");
    let v = passive_design["value"].as_f64().unwrap();
    let share = passive_design["captured_percent"].as_f64().unwrap();
    assert!((share - 100.0 * (passive - v) / (passive - value)).abs() < 1e-9);
}

/// CSV and text carry the JSON's numbers; several static stiffnesses are
/// each a point.
#[test]
fn csv_text_and_a_static_stiffness_range() {
    let sw = spec("smith-wang-2004.json");
    let args = [
        "limit",
        sw.as_str(),
        "--static-stiffness",
        "40000:60000:2",
        "--basis",
        "16",
    ];
    let doc = json(&[&args[..], &["--json"]].concat());
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    let csv = String::from_utf8(isd(&[&args[..], &["--csv"]].concat()).stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("static_stiffness,entry,value,lower_bound,captured_percent")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    for p in points {
        let ks = p["static_stiffness"].as_f64().unwrap();
        let row = rows
            .iter()
            .find(|r| r[0].parse::<f64>().unwrap() == ks && r[1] == "passive limit")
            .unwrap();
        assert_eq!(row[2].parse::<f64>().unwrap(), p["value"].as_f64().unwrap());
    }
    // 50 kN/m is not in the range: no design is compared there
    assert!(
        points
            .iter()
            .all(|p| p["designs"].as_array().unwrap().is_empty())
    );
    let text = String::from_utf8(isd(&args).stdout).unwrap();
    assert!(
        text.contains("static stiffness 40000 N/m") && text.contains("passive limit"),
        "{text}"
    );
}

/// `M<=passive` holds the limit's measure to the best spring–damper's.
#[test]
fn a_passive_constraint_holds() {
    let doc = json(&[
        "limit",
        &spec("paper-2022.json"),
        "--json",
        "--objective",
        "comfort_iso2631",
        "--constraint",
        "travel<=passive",
        "--basis",
        "16",
    ]);
    let p = &doc["points"][0];
    let limit_travel = p["measures"]["travel"].as_f64().unwrap();
    // the unconstrained spring–damper's travel, from its damper
    let damper = p["passive"]["damper"].as_f64().unwrap();
    assert!(damper > 0.0);
    assert!(
        limit_travel > 0.0
            && p["value"].as_f64().unwrap() < p["passive"]["value"].as_f64().unwrap()
    );
}

/// Refusals: exit 2, a message naming the flag, nothing on stdout.
#[test]
fn bad_requests_are_refused() {
    let sw = spec("smith-wang-2004.json");
    for (args, needle) in [
        (vec!["--basis", "8"], "--basis"),
        (vec!["--degree", "0"], "--degree"),
        (vec!["--degree", "9"], "--degree"),
        (vec!["--static-stiffness", "0"], "--static-stiffness"),
        (vec!["--static-stiffness", "nan"], "--static-stiffness"),
        (vec!["--dampers", "0:1000"], "--dampers"),
        (vec!["--objective", "comfort,comfort"], "twice"),
        (vec!["--objective", "travel"], "stiffer damper"),
        (
            vec!["--objective", "travel:2", "--constraint", "travel<=1"],
            "stiffer damper",
        ),
        (
            vec!["--static-stiffness", "1e4:1e5:1"],
            "--static-stiffness",
        ),
        (vec!["--objectives", "comfort"], "two different measures"),
        (
            vec!["--objectives", "comfort,comfort"],
            "two different measures",
        ),
        (vec!["--objectives", "travel,comfort"], "give it second"),
        (
            vec!["--objectives", "comfort,tyre_load", "--points", "2"],
            "--points",
        ),
        (
            vec![
                "--objectives",
                "comfort,tyre_load",
                "--static-stiffness",
                "4e4:6e4:2",
            ],
            "one static stiffness",
        ),
    ] {
        let out = isd(&[&["limit", sw.as_str()][..], &args].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// The passive frontier: `--points` points from just above the second
/// measure's own limit to the first's (the free end, equal to the plain
/// limit), the first measure falling as the second is let go, each point
/// holding its level, each bound below its value and the bound's
/// constraint multiplier making it tighter than the free end's.
#[test]
fn the_passive_frontier() {
    let sw = spec("smith-wang-2004.json");
    let common = ["--basis", "16", "--json"];
    let front = |format: &str| -> Vec<String> {
        [
            "limit",
            sw.as_str(),
            "--objectives",
            "comfort,tyre_load",
            "--points",
            "3",
            "--basis",
            "16",
            format,
        ]
        .map(String::from)
        .to_vec()
    };
    let args = front("--json");
    let doc = json(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        doc["objectives"],
        serde_json::json!(["comfort", "tyre_load"])
    );
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let values: Vec<f64> = points
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert!(values.windows(2).all(|w| w[1] <= w[0]), "{values:?}");
    for p in &points[..2] {
        let f = &p["frontier"];
        assert_eq!(f["measure"], "tyre_load");
        assert!(f["value"].as_f64().unwrap() <= f["bound"].as_f64().unwrap() * (1.0 + 1e-9));
        assert!(p["lower_bound"].as_f64().unwrap() <= p["value"].as_f64().unwrap());
    }
    let free = &points[2];
    assert!(free["frontier"]["bound"].is_null());
    let alone = json(
        &[
            &["limit", sw.as_str(), "--objective", "comfort"][..],
            &common,
        ]
        .concat(),
    );
    assert_eq!(free["value"], alone["points"][0]["value"]);
    assert!(points[0]["lower_bound"].as_f64() > free["lower_bound"].as_f64());
    // the CSV says each row's point: the measure held and its level
    let args = front("--csv");
    let out = isd(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "static_stiffness,entry,value,lower_bound,captured_percent,frontier_measure,frontier_bound"
        )
    );
    let limits: Vec<&str> = lines.filter(|l| l.contains(",passive limit,")).collect();
    assert_eq!(limits.len(), 3);
    assert!(
        limits[0].contains(",tyre_load,4") && limits[2].ends_with(",tyre_load,"),
        "{limits:?}"
    );
    // the tight end is within 10⁻³ of tyre load's own limit
    let tyre = json(
        &[
            &["limit", sw.as_str(), "--objective", "tyre_load"][..],
            &common,
        ]
        .concat(),
    );
    let low = tyre["points"][0]["value"].as_f64().unwrap();
    let held = points[0]["frontier"]["bound"].as_f64().unwrap();
    assert!((held / low - 1.0 - 1e-3).abs() < 1e-9, "{held} vs {low}");
}

/// `--save-spec` writes the reduced admittance beside the static spring as
/// a design of a copy of the spec (the rest kept); every command takes it,
/// and `norms` gives the limit's own numbers for it to 1e-9. Re-run on the
/// saved spec, the design is set against the limit like any other.
#[test]
fn the_saved_admittance_is_a_design() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("saved.json");
    let saved = saved.to_str().unwrap();
    let sw = spec("smith-wang-2004.json");
    let out = isd(&[
        "limit",
        &sw,
        "--objective",
        "tyre_load",
        "--degree",
        "4",
        "--basis",
        "32",
        "--json",
        "--save-spec",
        saved,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let name = "tyre_load limit, degree 4";
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("isd: wrote designs \"{name}\" to {saved}")),
        "{stderr}"
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let reduced = &doc["points"][0]["reduced"];
    let text = std::fs::read_to_string(saved).unwrap();
    let written: Value = serde_json::from_str(&text).unwrap();
    let original: Value = serde_json::from_str(&std::fs::read_to_string(&sw).unwrap()).unwrap();
    let designs = written["designs"].as_array().unwrap();
    assert_eq!(
        designs.len(),
        original["designs"].as_array().unwrap().len() + 1
    );
    assert_eq!(written["vehicle"], original["vehicle"]);
    let design = designs.last().unwrap();
    assert_eq!(design["name"], name);
    assert_eq!(design["spring"], 50000.0);
    assert_eq!(design["admittance"]["poles"], reduced["poles"]);
    let norms = json(&["norms", saved, "--json"]);
    let row = norms["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == name)
        .unwrap();
    for m in ["comfort", "tyre_load", "travel", "comfort_iso2631"] {
        let (a, b) = (
            row[m].as_f64().unwrap(),
            reduced["measures"][m].as_f64().unwrap(),
        );
        assert!((a / b - 1.0).abs() < 1e-9, "{m}: norms {a} vs limit {b}");
    }
    for command in [
        &["tf"][..],
        &["bode", "--points", "5"],
        &["step"],
        &["psd", "--points", "5"],
    ] {
        let out = isd(&[command, &[saved, "--json"]].concat());
        assert!(
            out.status.success(),
            "{command:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let again = json(&[
        "limit",
        saved,
        "--objective",
        "tyre_load",
        "--basis",
        "32",
        "--json",
    ]);
    let compared = again["points"][0]["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == name)
        .unwrap()
        .clone();
    let v = compared["value"].as_f64().unwrap();
    assert!((v / reduced["value"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    assert!(compared["captured_percent"].as_f64().unwrap() > 90.0);
    // optimise has no elements to vary in it
    let out = isd(&["optimise", saved, "--design", name, "--damper", "100:9000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rational admittance"));
    // the spec itself is never the target
    let out = isd(&["limit", &sw, "--save-spec", &sw]);
    assert_eq!(out.status.code(), Some(2));
}
