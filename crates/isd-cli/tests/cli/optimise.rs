//! `isd optimise`: certified optima, catalogue, constraints, refusals.

use crate::util::*;

#[test]
fn optimise_gives_the_contract_keys_and_a_certified_bound() {
    let sw = spec("smith-wang-2004.json");
    let doc = json(&[
        "optimise",
        &sw,
        "--json",
        "--design",
        "passive",
        "--objective",
        "comfort",
        "--damper",
        "500:5000",
        "--inertance",
        "0:250",
    ]);
    for key in [
        "objective",
        "value",
        "lower_bound",
        "gap",
        "passive_value",
        "improvement_percent",
        "design",
    ] {
        assert!(doc.get(key).is_some(), "missing {key}: {doc}");
    }
    for key in ["spring", "damper", "inertance"] {
        assert!(doc["design"][key].is_number(), "design.{key}");
    }
    assert!(
        doc["design"].get("pitch").is_none(),
        "pitch only when it was a variable"
    );
    let (value, lb) = (
        doc["value"].as_f64().unwrap(),
        doc["lower_bound"].as_f64().unwrap(),
    );
    assert!(lb <= value && (value - lb) / value < 1e-3, "{doc}");
    assert!(doc["solver"]["certified"].as_bool().unwrap());
    // The inerter cannot do worse than the best passive design it contains.
    assert!(doc["improvement_percent"].as_f64().unwrap() > 0.0);
    // The design's own numbers agree with `isd norms` of the same design.
    let comfort = value;
    let d = &doc["design"];
    let text = format!(
        r#"{{"name": "o", "vehicle": {{"sprung_mass": 250.0, "unsprung_mass": 35.0, "tyre_stiffness": 150000.0, "tyre_damping": 0.0}},
           "designs": [{{"name": "best", "spring": {}, "damper": {}, "inerter": {{"inertance": {}}}}}],
           "road": {{"roughness": 5e-7, "speed": 25.0}}}}"#,
        d["spring"], d["damper"], d["inertance"]
    );
    let (out, _) = with_spec("norms", &text);
    let norms: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((norms["designs"][0]["comfort"].as_f64().unwrap() / comfort - 1.0).abs() < 1e-12);
}

#[test]
fn optimise_pitch_mass_catalogue_and_constraints() {
    let sw = spec("smith-wang-2004.json");
    let base = [
        "optimise",
        &sw,
        "--json",
        "--design",
        "ball-screw",
        "--damper",
        "500:5000",
        "--mass",
        "0.2:2",
    ];
    let doc = json(&[&base[..], &["--pitch", "0.01:0.04"]].concat());
    let (p, m) = (
        doc["design"]["pitch"].as_f64().unwrap(),
        doc["design"]["flywheel_mass"].as_f64().unwrap(),
    );
    assert!((0.01..=0.04).contains(&p) && (0.2..=2.0).contains(&m));
    assert!(
        doc["notes"][0]
            .as_str()
            .unwrap()
            .contains("lightest flywheel")
    );
    let cat = json(
        &[
            &base[..],
            &[
                "--pitch-catalogue",
                "0.005,0.01,0.016,0.02,0.025,0.032,0.04",
            ],
        ]
        .concat(),
    );
    assert_eq!(cat["catalogue"].as_array().unwrap().len(), 7);
    assert!(cat["value"].as_f64().unwrap() >= doc["lower_bound"].as_f64().unwrap() * (1.0 - 1e-9));
    let constrained = json(
        &[
            &base[..],
            &["--pitch", "0.01:0.04", "--constraint", "travel<=passive"],
        ]
        .concat(),
    );
    let c = &constrained["constraints"][0];
    assert_eq!(c["measure"], "travel");
    assert!(c["value"].as_f64().unwrap() <= c["limit"].as_f64().unwrap() * (1.0 + 1e-9));
}

#[test]
fn optimise_refuses_what_it_cannot_answer() {
    let paper = spec("paper-2022.json");
    let sw = spec("smith-wang-2004.json");
    let cases: [(&[&str], &str); 5] = [
        // Comfort with tyre damping and an inerter: unbounded, with the alternative named.
        (
            &[
                "optimise",
                &paper,
                "--design",
                "isd",
                "--inertance",
                "10:300",
            ],
            "tyre_load or travel",
        ),
        (
            &[
                "optimise", &sw, "--design", "passive", "--damper", "5000:100",
            ],
            "--damper",
        ),
        (
            &["optimise", &sw, "--design", "passive", "--mass", "1:2"],
            "--mass needs --pitch",
        ),
        (
            &["optimise", &sw, "--design", "nope", "--damper", "100:200"],
            "no design \"nope\"",
        ),
        (
            &[
                "optimise",
                &sw,
                "--design",
                "passive",
                "--pitch",
                "0.01:0.02",
                "--mass",
                "1:2",
            ],
            "flywheel_radius",
        ),
    ];
    for (args, needle) in cases {
        let out = isd(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn optimise_iso2631_comfort_on_the_seed_vehicle() {
    let doc = json(&[
        "optimise",
        &spec("paper-2022.json"),
        "--json",
        "--design",
        "isd",
        "--objective",
        "comfort_iso2631",
        "--inertance",
        "0:500",
    ]);
    let (value, lb) = (
        doc["value"].as_f64().unwrap(),
        doc["lower_bound"].as_f64().unwrap(),
    );
    assert!(
        doc["solver"]["certified"].as_bool().unwrap() && lb <= value,
        "{doc}"
    );
    assert!(doc["improvement_percent"].as_f64().unwrap() > 0.0);
    // The value is the seed-vehicle measure at the design, as `isd norms` computes it.
    let b = doc["design"]["inertance"].as_f64().unwrap();
    let text = format!(
        r#"{{"name": "o", "vehicle": {{"sprung_mass": 118.0, "unsprung_mass": 30.0, "tyre_stiffness": 200000.0, "tyre_damping": 2000.0}},
           "designs": [{{"name": "best", "spring": 100000.0, "damper": 1000.0, "inerter": {{"inertance": {b}}}}}]}}"#
    );
    let (out, _) = with_spec("norms", &text);
    let norms: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((norms["designs"][0]["comfort_iso2631"].as_f64().unwrap() / value - 1.0).abs() < 1e-12);
}

#[test]
fn optimise_pareto_and_sweep_vary_network_elements() {
    let layouts = spec("layouts-smith-wang.json");
    // The only damper and inerter of the ISD layout, by role; a spring by path.
    let doc = json(&[
        "optimise",
        &layouts,
        "--json",
        "--design",
        "isd",
        "--damper",
        "500:8000",
        "--inertance",
        "20:300",
    ]);
    assert_eq!(doc["solver"]["certified"], true, "{doc}");
    assert!(doc["gap"].as_f64().unwrap() <= 1e-3, "{doc}");
    let design = &doc["design"];
    assert!(
        design["network"]
            .as_str()
            .unwrap()
            .starts_with("parallel(spring 50000, series(inerter")
    );
    let elements = design["elements"].as_object().unwrap();
    assert_eq!(elements.len(), 4);
    let c = elements["parallel[1].series[1].parallel[1].damper"]
        .as_f64()
        .unwrap();
    let b = elements["parallel[1].series[0].inerter"].as_f64().unwrap();
    assert!((500.0..=8000.0).contains(&c) && (20.0..=300.0).contains(&b));
    assert_eq!(design["inertance"].as_f64(), Some(b));
    // The passive limit of the ISD layout is the spring alone: undamped, so no comparison, said so.
    assert!(doc["passive_value"].is_null());
    let warnings = doc["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("no passive comparison")),
        "{doc}"
    );

    // The optimum is the value the analysis commands give for that network.
    let vehicle = r#""vehicle": {"sprung_mass": 250.0, "unsprung_mass": 35.0, "tyre_stiffness": 150000.0, "tyre_damping": 0.0}"#;
    let k = elements["parallel[1].series[1].parallel[0].spring"]
        .as_f64()
        .unwrap();
    let text = format!(
        r#"{{"name": "t", {vehicle}, "designs": [{{"name": "n", "network":
        {{"parallel": [{{"spring": 50000}}, {{"series": [{{"inerter": {b}}}, {{"parallel": [{{"spring": {k}}}, {{"damper": {c}}}]}}]}}]}}}}],
        "road": {{"roughness": 5e-7, "speed": 25.0}}}}"#
    );
    let (out, _) = with_spec("norms", &text);
    let norms: Value = serde_json::from_slice(&out.stdout).unwrap();
    let comfort = norms["designs"][0]["comfort"].as_f64().unwrap();
    assert!(
        (comfort / doc["value"].as_f64().unwrap() - 1.0).abs() < 1e-9,
        "{comfort} vs {doc}"
    );

    // An element by its path.
    let by_path = json(&[
        "optimise",
        &layouts,
        "--json",
        "--design",
        "isd",
        "--element",
        "parallel[1].series[1].parallel[0].spring=5000:60000",
    ]);
    assert_eq!(by_path["solver"]["certified"], true, "{by_path}");
    let k2 = by_path["design"]["elements"]["parallel[1].series[1].parallel[0].spring"]
        .as_f64()
        .unwrap();
    assert!((5000.0..=60000.0).contains(&k2));

    // Ambiguous roles and unknown paths say how to name an element.
    for (args, needle) in [
        (vec!["--spring", "1e4:1e5"], "has 2 springs"),
        (
            vec!["--element", "parallel[9].spring=1:2"],
            "has no element \"parallel[9].spring\"",
        ),
        (
            vec!["--element", "parallel[0].spring"],
            "expected PATH=MIN:MAX",
        ),
        (
            vec![
                "--damper",
                "1:2",
                "--element",
                "parallel[1].series[1].parallel[1].damper=1:2",
            ],
            "bounded twice",
        ),
    ] {
        let mut a = vec!["optimise", layouts.as_str(), "--design", "isd"];
        a.extend(args);
        let out = isd(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err:?} should contain {needle:?}");
    }

    // A Pareto front of the series damper–inerter layout, each point a network.
    let front = json(&[
        "pareto",
        &layouts,
        "--json",
        "--design",
        "series-damper-inerter",
        "--damper",
        "500:8000",
        "--objectives",
        "comfort,tyre_load",
        "--points",
        "4",
    ]);
    let points = front["points"].as_array().unwrap();
    assert!(points.len() >= 2, "{front}");
    assert!(
        points
            .iter()
            .all(|p| p["design"]["elements"].as_object().unwrap().len() == 3)
    );

    // A ball-screw inerter inside a network: the sweep varies it.
    let text = format!(
        r#"{{"name": "t", {vehicle}, "designs": [{{"name": "n", "network":
        {{"parallel": [{{"spring": 50000}}, {{"damper": 2000}}, {{"series": [{{"spring": 1e6}},
        {{"inerter": {{"pitch": 0.02, "flywheel_mass": 1.0, "flywheel_radius": 0.05}}}}]}}]}}}}]}}"#
    );
    let (_, file) = with_spec("norms", &text);
    let out_csv =
        std::env::temp_dir().join(format!("isd-network-sweep-{}.csv", std::process::id()));
    let out = isd(&[
        "sweep",
        &file,
        "--design",
        "n",
        "--pitch",
        "0.01:0.04:3",
        "--mass",
        "0.5:2:2",
        "--out",
        out_csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(&out_csv).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "{csv}");
    std::fs::remove_file(&out_csv).ok();
    // A flywheel carried by the wheel would change the masses with the flywheel mass: refused.
    let out = isd(&[
        "sweep",
        &layouts,
        "--design",
        "non-ideal-ball-screw",
        "--pitch",
        "0.01:0.04:3",
        "--mass",
        "0.5:2:2",
        "--out",
        "/tmp/isd-never-written.csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("flywheel_mass_on"));
}

/// An optimum on a bound of its box says which flag to widen; one inside
/// says nothing; a ball screw's flag names the pitch and mass together.
#[test]
fn an_optimum_on_a_bound_names_the_flag_to_widen() {
    let sw = spec("smith-wang-2004.json");
    let warnings = |extra: &[&str]| {
        let mut a = vec!["optimise", sw.as_str(), "--design", "passive", "--json"];
        a.extend_from_slice(extra);
        json(&a)["warnings"].to_string()
    };
    let w = warnings(&["--damper", "500:1500", "--inertance", "0:250"]);
    assert!(
        w.contains("upper bound of --damper") && !w.contains("--inertance"),
        "{w}"
    );
    let w = warnings(&["--damper", "500:5000", "--inertance", "0:10"]);
    assert!(
        w.contains("upper bound of --inertance") && !w.contains("--damper"),
        "{w}"
    );
    let w = warnings(&["--damper", "2500:5000", "--inertance", "0:250"]);
    assert!(w.contains("lower bound of --damper"), "{w}");
    assert_eq!(
        warnings(&["--damper", "500:5000", "--inertance", "0:250"]),
        "[]"
    );
    let seed = spec("paper-2022.json");
    let screw = |bounds: &[&str]| {
        let mut a = vec![
            "optimise",
            seed.as_str(),
            "--design",
            "ball-screw",
            "--objective",
            "comfort_iso2631",
            "--json",
        ];
        a.extend_from_slice(bounds);
        json(&a)["warnings"].to_string()
    };
    let w = screw(&["--pitch", "0.03:0.04", "--mass", "0.2:0.5"]);
    assert!(
        w.contains("largest inertance --pitch and --mass allow"),
        "{w}"
    );
    let w = screw(&["--pitch-catalogue", "0.03,0.04", "--mass", "0.2:0.5"]);
    assert!(w.contains("upper bound of --mass"), "{w}");
    assert_eq!(screw(&["--pitch", "0.01:0.04", "--mass", "0.2:3"]), "[]");
}

/// An element in series free from exactly 0 (the example car's spring–
/// inerter branch): the optimum is the design without the branch, said so,
/// its value that design's own (`isd norms`); a lower bound near but not at
/// 0, where double precision cannot resolve the model under a tyre damper,
/// is refused with exit 2 rather than answered with a design that breaks
/// its constraint.
#[test]
fn an_element_in_series_from_zero() {
    let car = spec("example-car.json");
    let inerter = |bounds: &str, extra: &[&str]| {
        let b = format!("parallel[2].series[1].inerter={bounds}");
        let mut a = vec![
            "optimise",
            car.as_str(),
            "--design",
            "inerter-series-spring",
            "--element",
            "parallel[1].damper=500:5000",
            "--element",
            b.as_str(),
        ];
        a.extend_from_slice(extra);
        isd(&a)
    };
    let out = inerter("0:300", &["--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        doc["design"]["elements"]["parallel[2].series[1].inerter"],
        0.0
    );
    assert!(
        doc["warnings"]
            .to_string()
            .contains("within these bounds the layout is better without it"),
        "{doc}"
    );
    // the value is that of the spring and damper alone, at the damper found
    let damper = doc["design"]["elements"]["parallel[1].damper"]
        .as_f64()
        .unwrap();
    let alone = format!(
        r#"{{"name": "alone", "vehicle": {{"sprung_mass": 400.0, "unsprung_mass": 45.0, "tyre_stiffness": 250000.0}},
        "designs": [{{"name": "d", "spring": 40000.0, "damper": {damper}}}], "road": {{"class": "C", "speed": 20.0}}}}"#
    );
    let (norms, _) = with_spec("norms", &alone);
    let norms: Value = serde_json::from_slice(&norms.stdout).unwrap();
    assert_eq!(doc["value"], norms["designs"][0]["comfort"]);
    assert!(doc["gap"].as_f64().unwrap() <= 1e-6);

    let damped = r#"{"name": "damped", "vehicle": {"sprung_mass": 50.0, "unsprung_mass": 10.0, "tyre_stiffness": 50000.0, "tyre_damping": 4396.0},
        "designs": [{"name": "d", "network": {"parallel": [{"spring": 5000.0}, {"damper": 200.0}, {"series": [{"spring": 1000.0}, {"inerter": 1.0}]}]}}],
        "road": {"class": "C", "speed": 20.0}}"#;
    let (_, file) = with_spec("norms", damped);
    let constrained = |inerter: &str, json: bool| {
        let b = format!("parallel[2].series[1].inerter={inerter}");
        let mut a = vec![
            "optimise",
            file.as_str(),
            "--design",
            "d",
            "--element",
            "parallel[1].damper=100:3000",
            "--element",
            b.as_str(),
            "--constraint",
            "tyre_load<=64.5",
        ];
        if json {
            a.push("--json");
        }
        isd(&a)
    };
    let near = constrained("0.000001:10", false);
    let err = String::from_utf8_lossy(&near.stderr);
    assert_eq!(near.status.code(), Some(2), "{err}");
    assert!(err.contains("start it at exactly 0"), "{err}");
    let at = constrained("0:10", true);
    assert!(
        at.status.success(),
        "{}",
        String::from_utf8_lossy(&at.stderr)
    );
    let doc: Value = serde_json::from_slice(&at.stdout).unwrap();
    assert!(
        doc["constraints"][0]["value"].as_f64().unwrap() <= 64.5,
        "{doc}"
    );
    assert_eq!(
        doc["design"]["elements"]["parallel[2].series[1].inerter"],
        0.0
    );
}

/// No design meets the constraints: exit status 2 and the reason on
/// stderr, and with --json still a document that says so.
#[test]
fn an_infeasible_request_still_gives_a_json_document() {
    let sw = spec("smith-wang-2004.json");
    for command in ["optimise", "pareto"] {
        let mut a = vec![
            command,
            sw.as_str(),
            "--design",
            "passive",
            "--damper",
            "500:5000",
            "--inertance",
            "0:250",
        ];
        a.extend_from_slice(&["--constraint", "tyre_load<=10", "--json"]);
        if command == "pareto" {
            a.extend_from_slice(&["--objectives", "comfort,travel"]);
        }
        let out = isd(&a);
        assert_eq!(out.status.code(), Some(2), "{command}");
        assert!(
            String::from_utf8_lossy(&out.stderr)
                .contains("no design within the bounds meets the constraints")
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["feasible"], false, "{doc}");
        assert!(doc["warnings"][0].as_str().unwrap().contains("certified"));
        if command == "optimise" {
            assert!(doc["value"].is_null() && doc["design"].is_null());
            assert_eq!(doc["constraints"][0]["limit"], 10.0);
        } else {
            assert_eq!(doc["points"], serde_json::json!([]));
        }
    }
}

/// `--save-spec` writes the optimum (or every Pareto point) into a copy of
/// the spec that every command takes: its measure there is the optimum's
/// value; the ball screw is written as its pitch and flywheel; the input is
/// never replaced.
#[test]
fn save_spec_writes_designs_that_the_other_commands_take() {
    let dir = tempfile::tempdir().unwrap();
    let seed = spec("paper-2022.json");
    let saved = dir.path().join("with-optimum.json").display().to_string();
    let doc = json(&[
        "optimise",
        &seed,
        "--design",
        "ball-screw",
        "--pitch",
        "0.01:0.04",
        "--mass",
        "0.2:3",
        "--damper",
        "200:5000",
        "--objective",
        "comfort_iso2631",
        "--json",
        "--save-spec",
        &saved,
    ]);
    let norms = json(&["norms", &saved, "--json"]);
    let d = norms["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == "ball-screw-optimum")
        .unwrap();
    let (got, want) = (
        d["comfort_iso2631"].as_f64().unwrap(),
        doc["value"].as_f64().unwrap(),
    );
    assert!((got - want).abs() <= 1e-9 * want, "{got} vs {want}");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let inerter = &written["designs"].as_array().unwrap().last().unwrap()["inerter"];
    assert_eq!(inerter["pitch"], doc["design"]["pitch"]);
    assert_eq!(inerter["flywheel_mass"], doc["design"]["flywheel_mass"]);
    // the original designs are all still there, first
    let original: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&seed).unwrap()).unwrap();
    let n = original["designs"].as_array().unwrap().len();
    assert_eq!(
        written["designs"].as_array().unwrap()[..n],
        original["designs"].as_array().unwrap()[..]
    );
    // a front: one design per point, each with the point's values
    let sw = spec("smith-wang-2004.json");
    let front = dir.path().join("front.json").display().to_string();
    let doc = json(&[
        "pareto",
        &sw,
        "--design",
        "passive",
        "--objectives",
        "comfort,tyre_load",
        "--damper",
        "500:5000",
        "--inertance",
        "0:250",
        "--points",
        "4",
        "--json",
        "--save-spec",
        &front,
    ]);
    let norms = json(&["norms", &front, "--json"]);
    for (k, p) in doc["points"].as_array().unwrap().iter().enumerate() {
        let name = format!("passive-pareto-{}", k + 1);
        let d = norms["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == name.as_str())
            .unwrap();
        for m in ["comfort", "tyre_load"] {
            let (got, want) = (d[m].as_f64().unwrap(), p[m].as_f64().unwrap());
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{name} {m}: {got} vs {want}"
            );
        }
    }
    // the spec itself is refused before anything is computed
    let before = std::fs::read_to_string(&sw).unwrap();
    let run = isd(&[
        "optimise",
        &sw,
        "--design",
        "passive",
        "--inertance",
        "0:250",
        "--save-spec",
        &sw,
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&sw).unwrap(), before);
}

/// A weighted objective on a layout whose inerter removal leaves the body
/// undamped is refused without a reference, and with `--reference passive`
/// is Σ w·(J/J_passive)² with the passive design's measures, certified.
#[test]
fn weighted_objectives_take_a_reference_design() {
    let dir = tempfile::tempdir().unwrap();
    let layouts = spec("layouts-smith-wang.json");
    let saved = dir.path().join("s.json").display().to_string();
    let mut a = vec![
        "optimise",
        layouts.as_str(),
        "--design",
        "isd",
        "--objective",
        "comfort:1,tyre_load:2",
        "--json",
        "--element",
        "parallel[1].series[0].inerter=5:600",
        "--element",
        "parallel[1].series[1].parallel[1].damper=300:12000",
        "--element",
        "parallel[1].series[1].parallel[0].spring=2000:200000",
    ];
    let refused = isd(&a);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--reference"));
    a.extend_from_slice(&["--reference", "passive", "--save-spec", &saved]);
    let doc = json(&a);
    assert_eq!(doc["solver"]["certified"], true);
    let norms = json(&["norms", &saved, "--json"]);
    let by = |n: &str| {
        norms["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == n)
            .unwrap()
            .clone()
    };
    let (opt, passive) = (by("isd-optimum"), by("passive"));
    let ratio = |m: &str| opt[m].as_f64().unwrap() / passive[m].as_f64().unwrap();
    let want = ratio("comfort").powi(2) + 2.0 * ratio("tyre_load").powi(2);
    let got = doc["value"].as_f64().unwrap();
    assert!((got - want).abs() <= 1e-9 * want, "{got} vs {want}");
}

/// `--sprung-mass`/`--unsprung-mass`: the worst case over the payload,
/// minimised and certified; the document names the worst-case masses and
/// the design as given's own worst case (larger); bad intervals are
/// refused; an impossible robust constraint is a failure with a JSON
/// document saying so.
#[test]
fn optimise_robust_to_payload() {
    let sw = spec("smith-wang-2004.json");
    let base = [
        "optimise",
        sw.as_str(),
        "--json",
        "--design",
        "parallel-inerter",
        "--inertance",
        "0:400",
        "--damper",
        "500:6000",
    ];
    let mut args = base.to_vec();
    args.extend([
        "--sprung-mass",
        "200:450",
        "--unsprung-mass",
        "30:40",
        "--constraint",
        "travel<=0.0075",
    ]);
    let doc = json(&args);
    let p = &doc["payload"];
    assert_eq!(p["sprung_mass"], serde_json::json!([200.0, 450.0]));
    assert_eq!(p["unsprung_mass"], serde_json::json!([30.0, 40.0]));
    let (value, bound) = (
        doc["value"].as_f64().unwrap(),
        doc["lower_bound"].as_f64().unwrap(),
    );
    assert!(bound <= value && (value - bound) <= 1e-6 * value, "{doc}");
    assert_eq!(p["worst_case"]["value"], doc["value"]);
    let ms = p["worst_case"]["sprung_mass"].as_f64().unwrap();
    assert!((200.0..=450.0).contains(&ms));
    assert!(p["nominal_worst_case"]["value"].as_f64().unwrap() >= value);
    let c = &doc["constraints"][0];
    assert!(c["value"].as_f64().unwrap() <= c["limit"].as_f64().unwrap());
    // travel no larger than the passive design's at the nominal masses
    // holds over the whole payload at a design the search finds (the box's
    // centre breaks it: the search once stopped there, reporting none)
    let mut passive = base.to_vec();
    passive.extend([
        "--sprung-mass",
        "200:450",
        "--constraint",
        "travel<=passive",
    ]);
    let doc = json(&passive);
    let c = &doc["constraints"][0];
    assert!(
        c["value"].as_f64().unwrap() <= c["limit"].as_f64().unwrap(),
        "{doc}"
    );
    // 4 mm cannot be had over it: refused, saying so
    let mut tight = base.to_vec();
    tight.extend(["--sprung-mass", "200:450", "--constraint", "travel<=0.004"]);
    let out = isd(&tight);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("meets the constraints"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["feasible"], false, "{doc}");
    // the optimum at the nominal masses alone is better there
    let mut nominal = base.to_vec();
    nominal.extend(["--constraint", "travel<=0.0075"]);
    assert!(json(&nominal)["value"].as_f64().unwrap() <= value);
    for bad in [
        ["--sprung-mass", "0:300"],
        ["--sprung-mass", "300:200"],
        ["--unsprung-mass", "x"],
    ] {
        let mut a = base.to_vec();
        a.extend(bad);
        let out = isd(&a);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
    let mut impossible = base.to_vec();
    impossible.extend(["--sprung-mass", "200:450", "--constraint", "travel<=1e-7"]);
    let out = isd(&impossible);
    assert_ne!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["feasible"], false, "{doc}");
}

/// The spec is read once: read from a pipe (which cannot be read twice),
/// `--save-spec` still writes the copy with the optimum, the vehicle the one
/// that was optimised. (It used to read the spec again after optimising:
/// "EOF while parsing" from a pipe, a newer vehicle beside the old optimum
/// from a file edited meanwhile.)
#[test]
#[cfg(unix)]
fn save_spec_copies_the_spec_that_was_optimised_even_from_a_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("saved.json");
    let text = std::fs::read_to_string(spec("paper-2022.json")).unwrap();
    let out = isd_fed(
        &[
            "optimise",
            "/dev/stdin",
            "--design",
            "isd",
            "--objective",
            "tyre_load",
            "--inertance",
            "1:100",
            "--json",
            "--save-spec",
            saved.to_str().unwrap(),
        ],
        text.as_bytes(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let copy: Value = serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let original: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(copy["vehicle"], original["vehicle"]);
    let optimum = copy["designs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["name"] == "isd-optimum")
        .expect("the optimum is saved");
    let inertance = doc["design"]["inertance"].as_f64().unwrap();
    assert!(
        optimum.to_string().contains(&format!("{inertance}")),
        "{optimum}"
    );
}

/// A damper free from exactly 0 in a car with no other damping (the example
/// car has no tyre damping): at 0 the car is lossless and every measure
/// infinite, a factor of the H2 determinant that rounding used to hide, so
/// the search either refused the box ("an element in series near 0") or
/// ended with lower bound 0 and gap 1. Now it is searched like any other:
/// the same certified optimum as from 100 N·s/m, for every measure, with and
/// without an inerter from 0 beside it.
#[test]
fn a_damper_free_from_zero_in_an_undamped_car_is_searched_like_any_other() {
    let car = spec("example-car.json");
    for objective in ["comfort_iso2631", "comfort", "tyre_load", "travel"] {
        for inertance in [None, Some("0:250")] {
            let run = |damper: &str| {
                let mut a = vec![
                    "optimise",
                    car.as_str(),
                    "--design",
                    "passive",
                    "--objective",
                    objective,
                    "--damper",
                    damper,
                    "--json",
                ];
                a.extend(inertance.iter().flat_map(|b| ["--inertance", b]));
                json(&a)
            };
            let (zero, away) = (run("0:8000"), run("100:8000"));
            let value = |d: &Value| d["value"].as_f64().unwrap();
            assert!(
                (value(&zero) - value(&away)).abs() <= 2e-6 * value(&away),
                "{objective} {inertance:?}: {zero} vs {away}"
            );
            assert_eq!(zero["solver"]["certified"], true, "{zero}");
            assert!(
                zero["gap"].as_f64().unwrap() <= 1e-6,
                "{objective} {inertance:?}: {zero}"
            );
        }
    }
}

/// A weight of 1e-300 is named in exponent form, not with 300 digits.
#[test]
fn a_tiny_weight_is_named_in_exponent_form() {
    let out = isd(&[
        "optimise",
        &spec("smith-wang-2004.json"),
        "--design",
        "parallel-inerter",
        "--objective",
        "comfort:1e-300,tyre_load:0.5",
        "--inertance",
        "0:500",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.starts_with("objective 1e-300*comfort+0.5*tyre_load"),
        "{text}"
    );
}
