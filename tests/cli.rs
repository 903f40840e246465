//! End-to-end tests of the `isd` binary on the specs in `specs/`.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn spec(name: &str) -> String {
    root().join("specs").join(name).display().to_string()
}

fn isd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(args)
        .output()
        .expect("isd runs")
}

fn json(args: &[&str]) -> Value {
    let out = isd(args);
    assert!(
        out.status.success(),
        "isd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

/// Writes `text` to a temporary spec file and runs `isd <command> FILE --json`.
fn with_spec(command: &str, text: &str) -> (Output, String) {
    let dir = std::env::temp_dir().join(format!("isd-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let path = dir.join(format!("spec-{k}.json"));
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    (isd(&[command, &p, "--json"]), p)
}

const GOOD: &str = r#"{"name": "t",
  "vehicle": {"sprung_mass": 118.0, "unsprung_mass": 30.0, "tyre_stiffness": 200000.0},
  "designs": [
    {"name": "passive", "spring": 100000.0, "damper": 1000.0},
    {"name": "b", "spring": 100000.0, "damper": 1000.0, "inerter": {"pitch": 0.02, "flywheel_mass": 1.5, "flywheel_radius": 0.059}}]}"#;

fn expect_error(text: &str, needles: &[&str]) {
    for command in ["norms", "step", "bode", "tf"] {
        let (out, path) = with_spec(command, text);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{command}: exit status for {text}: {err}"
        );
        assert!(out.stdout.is_empty(), "nothing on stdout on error");
        assert!(err.contains(&path), "message names the file: {err}");
        for n in needles {
            assert!(err.contains(n), "message {err:?} should contain {n:?}");
        }
    }
}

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

/// |body acceleration / road| at f from the equations of motion, in dB;
/// `p` = (m_s, m_u, k_t, c_t, k, c, b).
fn body_db(p: [f64; 7], f: f64) -> f64 {
    let [ms, mu, kt, ct, k, c, b] = p;
    use num_complex::Complex64 as C;
    let s = C::new(0.0, std::f64::consts::TAU * f);
    let ks = k + c * s + b * s * s;
    let t = kt + ct * s;
    let a11 = ms * s * s + ks;
    let a22 = mu * s * s + ks + t;
    let zs = ks * t / (a11 * a22 - ks * ks);
    20.0 * (s * s * zs).norm().log10()
}

#[test]
fn bode_at_given_frequencies() {
    let doc = json(&[
        "bode",
        &spec("paper-2022.json"),
        "--json",
        "--frequencies",
        "0.5,1,2",
    ]);
    let d = &doc["designs"][1];
    assert_eq!(d["frequency_hz"], serde_json::json!([0.5, 1.0, 2.0]));
    for (i, f) in [0.5, 1.0, 2.0].iter().enumerate() {
        let got = d["body_acceleration"]["magnitude_db"][i].as_f64().unwrap();
        let want = body_db([118.0, 30.0, 2e5, 2000.0, 1e5, 1e3, 250.0], *f);
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
    for key in ["suspension_travel", "tyre_load"] {
        assert_eq!(d[key]["phase_deg"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn bode_log_grid_and_csv() {
    let doc = json(&[
        "bode",
        &spec("paper-2022.json"),
        "--json",
        "--fmin",
        "0.1",
        "--fmax",
        "10",
        "--points",
        "5",
    ]);
    let f: Vec<f64> = doc["designs"][0]["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 5);
    assert!(
        (f[0] - 0.1).abs() < 1e-15 && (f[2] - 1.0).abs() < 1e-12 && (f[4] - 10.0).abs() < 1e-12
    );
    let out = isd(&[
        "bode",
        &spec("paper-2022.json"),
        "--csv",
        "--frequencies",
        "1,2",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("design,frequency_hz,body_acceleration_magnitude_db"));
    assert_eq!(lines.len(), 1 + 2 * 11);
    assert_eq!(lines[1].split(',').count(), 8);
}

#[test]
fn bode_rejects_bad_frequencies() {
    for args in [
        vec!["--frequencies", "1,-2"],
        vec!["--frequencies", "0"],
        vec!["--fmin", "10", "--fmax", "1"],
        vec!["--points", "1"],
        vec!["--frequencies", "abc"],
    ] {
        let p = spec("paper-2022.json");
        let mut a = vec!["bode", p.as_str()];
        a.extend(args.iter());
        let out = isd(&a);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
}

#[test]
fn tf_prints_python_control_coefficients() {
    let doc = json(&["tf", &spec("paper-2022.json"), "--json"]);
    let passive = &doc["designs"][0];
    // Δ = m_s m_u s⁴ + … + k k_t, highest power first
    assert_eq!(passive["characteristic"][0], 118.0 * 30.0);
    assert_eq!(passive["characteristic"][4], 1e5 * 2e5);
    let body = passive["modes"]["body"]["frequency_hz"].as_f64().unwrap();
    let wheel = passive["modes"]["wheel_hop"]["frequency_hz"]
        .as_f64()
        .unwrap();
    assert!(body > 1.0 && body < 5.0 && wheel > 10.0 && wheel < 25.0);
    let tf = &passive["transfer_functions"]["sprung_displacement"];
    assert_eq!(tf["den"], passive["characteristic"]);
    let out = isd(&["tf", &spec("paper-2022.json")]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("wheel hop") && text.contains("Δ(s)"));
}

#[test]
fn schema_describes_the_spec() {
    let doc = json(&["schema"]);
    let text = doc.to_string();
    for key in [
        "sprung_mass",
        "tyre_damping",
        "flywheel_radius",
        "flywheel_shape",
        "roughness",
        "additionalProperties",
    ] {
        assert!(text.contains(key), "{key}");
    }
}

#[test]
fn unknown_key_is_an_error() {
    expect_error(
        &GOOD.replace("\"damper\": 1000.0}", "\"dampr\": 1000.0}"),
        &["designs[0]", "dampr"],
    );
    expect_error(
        &GOOD.replace("\"name\": \"t\",", "\"name\": \"t\", \"colour\": 1,"),
        &["colour"],
    );
}

#[test]
fn invalid_values_name_the_field() {
    expect_error(
        &GOOD.replace("\"pitch\": 0.02", "\"pitch\": -0.02"),
        &["designs[1].inerter.pitch must be positive"],
    );
    expect_error(
        &GOOD.replace("\"sprung_mass\": 118.0", "\"sprung_mass\": 0"),
        &["vehicle.sprung_mass must be positive"],
    );
    expect_error(
        &GOOD.replace("\"damper\": 1000.0}", "\"damper\": -1}"),
        &["designs[0].damper must not be negative"],
    );
    expect_error(
        &GOOD.replace("\"flywheel_radius\": 0.059", "\"flywheel_radius\": 0"),
        &["designs[1].inerter.flywheel_radius"],
    );
    expect_error(
        &GOOD.replace(
            "\"spring\": 100000.0, \"damper\": 1000.0}",
            "\"spring\": \"stiff\", \"damper\": 1000.0}",
        ),
        &["designs[0].spring", "invalid type"],
    );
    expect_error(
        &GOOD.replace(
            "\"tyre_stiffness\": 200000.0",
            "\"tyre_stiffnes\": 200000.0",
        ),
        &["vehicle", "tyre_stiffnes"],
    );
    expect_error(
        &GOOD.replace(", \"flywheel_radius\": 0.059", ""),
        &["designs[1].inerter.flywheel_radius", "required"],
    );
    expect_error(
        &GOOD.replace("\"pitch\": 0.02,", "\"inertance\": 100, \"pitch\": 0.02,"),
        &["designs[1].inerter.pitch", "not both"],
    );
    expect_error(
        &GOOD.replace("\"name\": \"b\"", "\"name\": \"passive\""),
        &["designs[1].name", "repeats"],
    );
    expect_error(
        &GOOD.replace(
            "\"flywheel_radius\": 0.059",
            "\"flywheel_radius\": 0.059, \"flywheel_shape\": \"cube\"",
        ),
        &["designs[1].inerter.flywheel_shape", "cube"],
    );
    expect_error(
        &GOOD.replace("1.5", "1e999"),
        &["line 5 column", "number out of range"],
    );
}

#[test]
fn missing_and_malformed_input() {
    expect_error(&GOOD.replace("\"designs\"", "\"design\""), &["design"]);
    expect_error(
        "{\"name\": \"t\",\n \"vehicle\": {\"sprung_mass\": 118.0,,}}",
        &["line 2 column"],
    );
    expect_error("", &["line 1 column 0"]);
    let out = isd(&["norms", "/nonexistent/spec.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/spec.json"));
}

#[test]
fn no_input_makes_it_panic() {
    let texts = [
        "null",
        "[]",
        "{}",
        "1",
        "\"x\"",
        "{\"name\": 1}",
        "{\"designs\": []}",
        &GOOD.replace("\"designs\": [", "\"designs\": [], \"x\": ["),
        &GOOD.replace("118.0", "1e-300"),
        &GOOD.replace("100000.0", "1e300"),
        &GOOD.replace("0.02", "1e-200"),
        &GOOD.replace("\"damper\": 1000.0}", "\"damper\": 0}"),
    ];
    for t in texts {
        for command in ["norms", "step", "bode", "tf"] {
            let (out, _) = with_spec(command, t);
            assert_ne!(
                out.status.code(),
                Some(101),
                "{command} panicked on {t}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(out.status.code().is_some());
        }
    }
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
    let body = &doc["designs"][0]["body_acceleration"];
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
fn sweep_writes_the_grid_and_agrees_with_norms() {
    let dir = std::env::temp_dir().join(format!("isd-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("grid.csv");
    let (_, path) = with_spec("tf", GOOD);
    let out = isd(&[
        "sweep",
        &path,
        "--design",
        "b",
        "--pitch",
        "0.01:0.04:4",
        "--mass",
        "0.5:2:3",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "pitch,flywheel_mass,inertance,comfort,tyre_load,travel"
    );
    assert_eq!(lines.len(), 1 + 4 * 3);
    // row (pitch 0.02, mass 1.25): the same numbers as `isd norms` of that design
    let row: Vec<f64> = lines[1 + 3 + 1]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!((row[0], row[1]), (0.02, 1.25));
    let at_row = GOOD.replace("\"flywheel_mass\": 1.5", "\"flywheel_mass\": 1.25");
    let (out, _) = with_spec("norms", &at_row);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = &doc["designs"][1];
    for (k, key) in ["inertance", "comfort", "tyre_load", "travel"]
        .iter()
        .enumerate()
    {
        let want = d[key].as_f64().unwrap();
        assert!(
            (row[2 + k] - want).abs() <= 1e-9 * want,
            "{key}: {} vs {want}",
            row[2 + k]
        );
    }
    // JSON lines, with the seed's tyre damping: comfort is null and a warning says why
    let jsonl = dir.join("grid.jsonl");
    let out = isd(&[
        "sweep",
        &spec("paper-2022.json"),
        "--design",
        "ball-screw",
        "--pitch",
        "0.01:0.02:2",
        "--mass",
        "1:1:1",
        "--out",
        jsonl.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("comfort is unbounded at 2 of 2"));
    let rows: Vec<Value> = std::fs::read_to_string(&jsonl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[0]["comfort"].is_null() && rows[0]["tyre_load"].as_f64().unwrap() > 0.0);
    assert!(!jsonl.with_extension("partial").exists());
}

#[test]
fn sweep_rejects_bad_requests() {
    let p = spec("paper-2022.json");
    for (args, needle) in [
        (
            vec![
                "--design",
                "nope",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "1:2:2",
            ],
            "no design",
        ),
        (
            vec![
                "--design",
                "isd",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "1:2:2",
            ],
            "designs[1].inerter must give flywheel_mass",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.02:0.01:2",
                "--mass",
                "1:2:2",
            ],
            "MAX must not be below MIN",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02",
                "--mass",
                "1:2:2",
            ],
            "MIN:MAX:N",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02:2",
                "--mass",
                "-1:2:2",
            ],
            "positive",
        ),
        (
            vec![
                "--design",
                "ball-screw",
                "--pitch",
                "0.01:0.02:0",
                "--mass",
                "1:2:2",
            ],
            "at least 1",
        ),
    ] {
        let mut a = vec!["sweep", p.as_str()];
        a.extend(args.iter());
        a.extend(["--out", "/tmp/isd-never-written.csv"]);
        let out = isd(&a);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{err:?} should contain {needle:?}");
    }
}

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
    let cases: [(&[&str], &str); 6] = [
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
        (
            &["optimise", &sw, "--design", "passive", "--damper", "0:3000"],
            "cannot be shown bounded",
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

/// `reports/paper-2022/` is the report of `specs/paper-2022.json`: regenerated
/// here and compared file by file (JSON numbers to 1e-9 relative, everything
/// else exactly), so that it never goes stale.
#[test]
fn the_committed_seed_report_is_current() {
    let out = std::env::temp_dir().join(format!("isd-report-{}", std::process::id()));
    let run = isd(&[
        "report",
        &spec("paper-2022.json"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        run.stderr.is_empty(),
        "no warnings: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let committed = root().join("reports/paper-2022");
    let names = |dir: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let stale = "reports/paper-2022 is stale: run `cargo run --release -- report specs/paper-2022.json --out reports/paper-2022` and commit";
    assert_eq!(names(&out), names(&committed), "{stale}");
    fn same(a: &Value, b: &Value) -> bool {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                (x - y).abs() <= 1e-9 * x.abs().max(y.abs())
            }
            (Value::Array(x), Value::Array(y)) => {
                x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b))
            }
            (Value::Object(x), Value::Object(y)) => {
                x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
            }
            _ => a == b,
        }
    }
    for name in names(&committed) {
        let (new, old) = (
            std::fs::read_to_string(out.join(&name)).unwrap(),
            std::fs::read_to_string(committed.join(&name)).unwrap(),
        );
        if name.ends_with(".json") {
            let (a, b): (Value, Value) = (
                serde_json::from_str(&new).unwrap(),
                serde_json::from_str(&old).unwrap(),
            );
            assert!(same(&a, &b), "{name}: {stale}");
        } else {
            assert!(new == old, "{name}: {stale}");
        }
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn report_rejects_bad_report_sections_by_path() {
    for (section, needle) in [
        (
            r#"{"reference": "nope"}"#,
            "report.reference names no design \"nope\"",
        ),
        (
            r#"{"paper": {"title": "t", "claims": [{"id": "a", "design": "c", "quantity": "sprung_displacement", "percent": 1}]}}"#,
            "report.paper.claims[0].design names no design \"c\"",
        ),
        (
            r#"{"paper": {"title": "t", "claims": [], "pitch_sweep": ["passive"]}}"#,
            "report.paper.pitch_sweep[0] \"passive\" must be a parallel design with a ball-screw inerter",
        ),
        (
            r#"{"optimise": {"design": "b", "objective": "comfort", "inertance": [5, 1]}}"#,
            "report.optimise.inertance must be [min, max]",
        ),
        (
            r#"{"optimise": {"design": "b", "objective": "comfy", "inertance": [0, 1]}}"#,
            "report.optimise.objective \"comfy\" is not",
        ),
        (r#"{"colour": 1}"#, "report.colour: unknown field `colour`"),
    ] {
        let text = GOOD.trim_end().trim_end_matches('}').to_string()
            + &format!(r#", "report": {section}}}"#);
        let (out, file) = with_spec("norms", &text);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{section}: {err}");
        assert!(
            err.contains(needle) && err.contains(&file),
            "{err:?} should contain {needle:?}"
        );
    }
}

/// Ctrl-C during a long sweep: exit status 130, and neither the output file
/// nor the partial file is left behind.
#[test]
fn an_interrupted_sweep_leaves_no_file() {
    let out = std::env::temp_dir().join(format!("isd-interrupted-{}.csv", std::process::id()));
    let child = Command::new(env!("CARGO_BIN_EXE_isd"))
        .args(["sweep", &spec("paper-2022.json"), "--design", "ball-screw"])
        .args([
            "--pitch",
            "0.005:0.04:10000",
            "--mass",
            "0.1:3:10000",
            "--out",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("isd starts");
    std::thread::sleep(std::time::Duration::from_millis(700));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let result = child.wait_with_output().unwrap();
    assert_eq!(
        result.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    assert!(String::from_utf8_lossy(&result.stderr).contains("was not written"));
    assert!(!out.exists() && !out.with_extension("partial").exists());
}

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
