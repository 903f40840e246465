//! `isd simulate`: a ramp-shaped road reproduces the ramped step, a long
//! ISO 8608 realisation reproduces `norms` within its statistical spread,
//! a saved road reads back, and bad profiles are refused by line.

use crate::util::*;

fn csv(out: &Output) -> Vec<Vec<String>> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn a_ramp_shaped_road_reproduces_step_samples() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("car.json");
    let text = std::fs::read_to_string(spec_path("example-car.json"))
        .unwrap()
        .replace(
            "\"road\": {",
            "\"step\": {\"height\": 0.05, \"duration\": 2.0, \"rise_time\": 0.02}, \"road\": {",
        );
    std::fs::write(&spec, text).unwrap();
    let spec = spec.display().to_string();
    let n = 201;
    // the road: 0 at t = 0, 0.05 m at the rise time, flat on the sample times after it
    let mut road = String::from("time,height\n0,0\n0.02,0.05\n");
    for i in 1..n {
        let t = 2.0 * i as f64 / (n - 1) as f64;
        if t > 0.02 + 1e-12 {
            road += &format!("{t},0.05\n");
        }
    }
    let road_file = dir.path().join("road.csv");
    std::fs::write(&road_file, road).unwrap();
    let sim = csv(&isd(&[
        "simulate",
        &spec,
        "--road",
        road_file.to_str().unwrap(),
        "--csv",
    ]));
    let step = csv(&isd(&["step", &spec, "--samples", &n.to_string(), "--csv"]));
    assert_eq!(&sim[0][..4], ["design", "time", "distance", "road"]);
    assert_eq!(sim[0][4..], step[0][2..]);
    let value = |s: &str| s.parse::<f64>().unwrap();
    let mut compared = 0;
    for design in ["passive", "ball-screw", "inerter-series-spring"] {
        // (time, the six outputs) of `design`, its outputs from column `first`
        let rows = |table: &[Vec<String>], first: usize| -> Vec<(f64, Vec<f64>)> {
            table[1..]
                .iter()
                .filter(|r| r[0] == design)
                .map(|r| (value(&r[1]), r[first..].iter().map(|v| value(v)).collect()))
                .collect()
        };
        let (s, p) = (rows(&sim, 4), rows(&step, 2));
        let scale: Vec<f64> = (0..6)
            .map(|k| p.iter().fold(0.0f64, |m, r| m.max(r.1[k].abs())))
            .collect();
        for (t, want) in &p {
            // the knot at the end of the ramp, where accelerations jump, is not a sample time
            let Some((_, got)) = s
                .iter()
                .find(|(ts, _)| (ts - t).abs() <= 1e-12 * t.max(1.0))
            else {
                continue;
            };
            for k in 0..6 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-9 * scale[k].max(1e-300),
                    "{design} {} at t = {t}: {} vs {}",
                    sim[0][4 + k],
                    got[k],
                    want[k]
                );
            }
            compared += 1;
        }
    }
    assert!(compared > 500, "{compared}");
}

fn spec_path(name: &str) -> PathBuf {
    root().join("specs").join(name)
}

/// The r.m.s. of a 40 km ISO 8608 class C realisation (seed 7) against the
/// exact r.m.s. of the white-velocity road of that class (`norms`): the
/// relative spread of an r.m.s. estimate over T seconds is about
/// √(τ/T) for a correlation time τ ≲ 1 s, under 1 % for T = 2000 s; the
/// test allows 5 %.
#[test]
fn an_iso8608_realisation_reproduces_norms() {
    let sim = json(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        "iso8608:C",
        "--length",
        "40000",
        "--spacing",
        "0.1",
        "--seed",
        "7",
        "--json",
    ]);
    let norms = json(&["norms", &spec("example-car.json"), "--json"]);
    for (d, n) in sim["designs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(norms["designs"].as_array().unwrap())
    {
        assert_eq!(d["name"], n["name"]);
        for (output, measure) in [
            ("sprung_acceleration", "comfort"),
            ("tyre_load", "tyre_load"),
            ("suspension_travel", "travel"),
        ] {
            let got = d["summary"][output]["rms"].as_f64().unwrap();
            let want = n[measure].as_f64().unwrap();
            assert!(
                (got / want - 1.0).abs() < 0.05,
                "{} {output}: {got} against {want}",
                d["name"]
            );
        }
        assert_eq!(d["samples"]["time"].as_array().unwrap().len(), 400_001);
    }
}

#[test]
fn a_saved_road_reads_back_to_the_same_response() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("road.csv");
    let first = isd(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        "bump:height=0.05,length=0.5",
        "--length",
        "20",
        "--spacing",
        "0.01",
        "--csv",
        "--save-road",
        saved.to_str().unwrap(),
    ]);
    let again = isd(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        saved.to_str().unwrap(),
        "--csv",
    ]);
    assert_eq!(csv(&first), csv(&again));
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.starts_with("distance,height\n"));
    assert_eq!(text.lines().count(), 2002);
    // the road file is an input: --save-road onto it is refused, untouched
    let out = isd(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        saved.to_str().unwrap(),
        "--save-road",
        saved.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is the input"));
    assert_eq!(std::fs::read_to_string(&saved).unwrap(), text);
    // JSON and CSV hold the same numbers
    let doc = json(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        saved.to_str().unwrap(),
        "--json",
    ]);
    let rows = csv(&again);
    let first_design = &doc["designs"][0];
    let name = first_design["name"].as_str().unwrap();
    let ours: Vec<&Vec<String>> = rows.iter().skip(1).filter(|r| r[0] == name).collect();
    for (k, key) in rows[0].iter().enumerate().skip(1) {
        let values = first_design["samples"][key].as_array().unwrap();
        assert_eq!(values.len(), ours.len(), "{key}");
        for (v, r) in values.iter().zip(&ours) {
            assert_eq!(v.as_f64().unwrap(), r[k].parse::<f64>().unwrap(), "{key}");
        }
    }
}

/// A road file is read again on every pass; a stream that cannot be (a
/// pipe on stdin) is read once and held: both give the same document.
#[test]
fn a_road_on_a_pipe_is_read_once() {
    let dir = tempfile::tempdir().unwrap();
    let road = dir.path().join("road.csv");
    let mut text = String::from("time,height\n");
    for i in 0..=400 {
        let t = i as f64 * 0.0025;
        text += &format!("{t},{}\n", 0.02 * (7.0 * t).sin());
    }
    std::fs::write(&road, &text).unwrap();
    let example = spec("example-car.json");
    let from_file = isd(&[
        "simulate",
        &example,
        "--road",
        road.to_str().unwrap(),
        "--json",
    ]);
    assert!(from_file.status.success());
    let from_pipe = isd_fed(
        &["simulate", &example, "--road", "/dev/stdin", "--json"],
        text.as_bytes(),
    );
    assert!(from_pipe.status.success());
    assert_eq!(from_pipe.stdout, from_file.stdout);
}

#[test]
fn bad_profiles_are_refused_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    for (text, needle) in [
        ("", "is empty"),
        ("x,y\n0,0\n1,0\n", "line 1: the header is \"x,y\""),
        ("distance,height\n0,0\n", "has 1 point(s)"),
        (
            "distance,height\n0,0\n2,0\n1,0\n",
            "line 4: the distance 1 does not increase",
        ),
        (
            "time,height\n0,0\n1,NaN\n",
            "line 3: the height \"NaN\" is not a finite number",
        ),
        (
            "time,height\n0,0\n1;0\n",
            "line 3: \"1;0\" is not two numbers",
        ),
        ("time,height\n0,0\n1,0,2\n", "line 3"),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_string(), n))
    // a file of NULs, a header of 10⁵ characters: refused at 4096 bytes a
    // line, quoted to 60 characters (the message quoted megabytes)
    .chain([
        (
            format!("time,height\n{}\n", "\0".repeat(100_000)),
            "line 2: is longer than 4096 bytes",
        ),
        (
            format!("{}\n0,0\n1,0\n", "x".repeat(100_000)),
            "line 1: is longer than 4096 bytes",
        ),
        (
            format!("{}\n0,0\n1,0\n", "x".repeat(100)),
            "the header is \"xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx\"…",
        ),
    ]) {
        let text = text.as_str();
        let road = dir.path().join("road.csv");
        std::fs::write(&road, text).unwrap();
        let out = isd(&[
            "simulate",
            &spec("example-car.json"),
            "--road",
            road.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{text:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle) && err.contains("road.csv") && err.len() < 400,
            "{text:?}: {err}"
        );
    }
    for (road, needle) in [
        ("iso8608:Z", "not an ISO 8608 class"),
        ("bump:height=0.1", "needs height=H,length=L"),
        ("bump:height=0.1,length=-1", "length must be positive"),
        ("bump:width=1", "unknown key"),
        // shorter than the spacing: it would vanish from the road
        (
            "bump:height=0.05,length=0.04",
            "spans fewer than 4 spacings",
        ),
        // the bump's own length counts against the cap on points
        ("bump:height=0.05,length=1e8", "at most 10⁸"),
        ("bump:height=0.05,length=1e308", "at most 10⁸"),
        ("missing.csv", "missing.csv"),
    ] {
        let out = isd(&["simulate", &spec("example-car.json"), "--road", road]);
        assert_eq!(out.status.code(), Some(2), "{road}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{road}"
        );
    }
    let out = isd(&[
        "simulate",
        &spec("example-car.json"),
        "--road",
        "iso8608:C",
        "--spacing",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

/// A road whose slope leaves the floating-point range (heights ±1e306 a
/// hundredth of a second apart): no NaN and no made-up peak anywhere, every
/// summary null with a warning saying why, the text saying so; an extreme
/// but representable road (±1e300 a second apart) is summarised.
#[test]
fn a_road_beyond_the_floating_point_range_is_reported_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let road = dir.path().join("road.csv");
    std::fs::write(&road, "time,height\n0,1e306\n0.01,-1e306\n0.02,1e306\n").unwrap();
    let seed = spec("paper-2022.json");
    let doc = json(&[
        "simulate",
        &seed,
        "--road",
        road.to_str().unwrap(),
        "--json",
    ]);
    for d in doc["designs"].as_array().unwrap() {
        for (name, s) in d["summary"].as_object().unwrap() {
            assert!(s.is_null(), "{name}: {s}");
        }
    }
    let warnings = doc["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| {
        w.as_str()
            .unwrap()
            .contains("tyre_force leaves the floating-point range")
    }));
    let text = isd(&["simulate", &seed, "--road", road.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        !text.contains("NaN")
            && !text.contains("inf")
            && text.contains("(beyond the floating-point range)"),
        "{text}"
    );
    let csv = isd(&["simulate", &seed, "--road", road.to_str().unwrap(), "--csv"]);
    assert!(String::from_utf8_lossy(&csv.stderr).contains("leaves the floating-point range"));
    assert!(!String::from_utf8_lossy(&csv.stdout).contains("NaN"));
    std::fs::write(&road, "time,height\n0,1e300\n1,-1e300\n2,1e300\n").unwrap();
    let doc = json(&[
        "simulate",
        &seed,
        "--road",
        road.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        doc["warnings"].as_array().unwrap().len(),
        0,
        "{}",
        doc["warnings"]
    );
    let peak = doc["designs"][0]["summary"]["sprung_displacement"]["peak"]
        .as_f64()
        .unwrap();
    assert!(peak > 1e299 && peak.is_finite());
}

/// Heights at the bottom of the range (5e-324 m, subnormal) give values,
/// not "beyond the floating-point range" (the running r.m.s. divided by its
/// peak as 1/peak overflowed); heights of 1e-300 m give 1e-300 times the
/// response to 1 m, the simulation being linear.
#[test]
fn a_road_at_the_bottom_of_the_range_is_driven_like_any_other() {
    let dir = tempfile::tempdir().unwrap();
    let road = dir.path().join("road.csv");
    let seed = spec("paper-2022.json");
    let summary = |height: &str| {
        std::fs::write(
            &road,
            format!("time,height\n0,0\n0.01,{height}\n0.02,0\n0.03,{height}\n"),
        )
        .unwrap();
        json(&[
            "simulate",
            &seed,
            "--road",
            road.to_str().unwrap(),
            "--json",
        ])
    };
    let tiny = summary("5e-324");
    assert_eq!(tiny["warnings"], serde_json::json!([]), "{tiny}");
    for d in tiny["designs"].as_array().unwrap() {
        for (name, s) in d["summary"].as_object().unwrap() {
            assert!(s["rms"].as_f64().is_some(), "{name}: {s}");
        }
    }
    let (small, unit) = (summary("1e-300"), summary("1"));
    for (a, b) in small["designs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(unit["designs"].as_array().unwrap())
    {
        for (name, s) in a["summary"].as_object().unwrap() {
            let (x, y) = (
                s["rms"].as_f64().unwrap(),
                b["summary"][name]["rms"].as_f64().unwrap(),
            );
            assert!((x / (1e-300 * y) - 1.0).abs() < 1e-12, "{name}: {x} vs {y}");
        }
    }
}
