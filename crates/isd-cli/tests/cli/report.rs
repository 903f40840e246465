//! `isd report`: the committed seed report and its spec section.

use crate::util::*;

/// `reports/paper-2022/` is the report of `specs/paper-2022.json`: regenerated
/// here and compared file by file (JSON numbers to 1e-9 relative, everything
/// else exactly), so that it never goes stale.
#[test]
fn the_committed_seed_report_is_current() {
    committed_report_is_current("paper-2022");
}

/// `reports/example-car/`: a car that is not the paper's (no tyre damping,
/// an ISO 8608 class C road, a network design, defaults left to the tool).
#[test]
fn the_committed_example_car_report_is_current() {
    committed_report_is_current("example-car");
}

/// `reports/layouts-smith-wang/`: Smith & Wang's layouts compared at equal
/// static stiffness (issue 18's committed example).
#[test]
fn the_committed_layouts_report_is_current() {
    committed_report_is_current("layouts-smith-wang");
}

fn committed_report_is_current(name: &str) {
    let out = std::env::temp_dir().join(format!("isd-report-{name}-{}", std::process::id()));
    let run = isd(&[
        "report",
        &spec(&format!("{name}.json")),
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
    let committed = root().join("reports").join(name);
    let names = |dir: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let stale = format!(
        "reports/{name} is stale: run `cargo run --release -- report specs/{name}.json --out reports/{name}` and commit"
    );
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
        (
            r#"{"layouts": {"static_stiffness": [0, 1e5]}}"#,
            "report.layouts.static_stiffness must be positive",
        ),
        (
            r#"{"layouts": {"static_stiffness": [1e4, 1e5], "points": 1}}"#,
            "report.layouts.points must be from 2 to 100",
        ),
        (
            r#"{"layouts": {"static_stiffness": [1e4, 1e5], "inerters": [600, 5]}}"#,
            "report.layouts.inerters must be [min, max]",
        ),
        (
            r#"{"layouts": {"static_stiffness": [1e4, 1e5], "dampers": [1, 2], "springz": [1, 2]}}"#,
            "report.layouts.springz: unknown field `springz`",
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

/// Every figure of the seed report has the CSV of its data beside it (a
/// header, then its points), and the pitch sweep's curves run along
/// increasing pitch.
#[test]
fn every_figure_has_its_data_beside_it() {
    let dir = root().join("reports/paper-2022");
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let plots = doc["plots"].as_array().unwrap();
    assert!(plots.len() >= 20);
    for p in plots {
        let text = std::fs::read_to_string(dir.join(p["data"].as_str().unwrap())).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("panel,x_label,y_label,series,x,y"));
        assert!(lines.count() > 10, "{}", p["data"]);
    }
    let sweep = std::fs::read_to_string(dir.join("pitch-sweep.csv")).unwrap();
    // x and y are the last two fields (labels may be quoted and hold commas)
    let xs: Vec<f64> = sweep
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(
        xs.windows(2).any(|w| w[1] > w[0]),
        "x increases along a curve"
    );
}

/// `report.optimise` takes the request `isd optimise` takes — a weighted
/// objective, the damper free too, a constraint against the reference,
/// a catalogue — and the report's optimum is the command's, constraint met.
#[test]
fn the_report_optimises_what_the_command_line_would() {
    let mut spec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(spec("example-car.json")).unwrap()).unwrap();
    spec["report"]["optimise"] = serde_json::json!({
        "design": "parallel-inerter",
        "objective": "comfort:1,tyre_load:0.5",
        "inertance": [0.0, 400.0],
        "damper": [300.0, 6000.0],
        "constraints": ["travel<=passive"],
        "reference": "passive"
    });
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("car.json");
    let out = dir.path().join("report");
    // The report of `spec`: its report.json and report.md.
    let report_of = |spec: &serde_json::Value| -> (serde_json::Value, String) {
        std::fs::write(&path, spec.to_string()).unwrap();
        let run = isd(&[
            "report",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
        (
            serde_json::from_str(&read("report.json")).unwrap(),
            read("report.md"),
        )
    };
    let (report, md) = report_of(&spec);
    let o = &report["optimum"];
    assert_eq!(o["free"], serde_json::json!(["inertance", "damper"]));
    let c = &o["constraints"][0];
    assert_eq!(c["measure"], "travel");
    assert!(c["value"].as_f64().unwrap() <= c["limit"].as_f64().unwrap());
    let command = json(&[
        "optimise",
        path.to_str().unwrap(),
        "--json",
        "--design",
        "parallel-inerter",
        "--objective",
        "comfort:1,tyre_load:0.5",
        "--inertance",
        "0:400",
        "--damper",
        "300:6000",
        "--constraint",
        "travel<=passive",
        "--reference",
        "passive",
    ]);
    for key in ["value", "lower_bound"] {
        assert_eq!(o[key], command[key], "{key}");
    }
    assert_eq!(o["design"], command["design"]);
    assert!(
        md.contains("the inertance within the spec's bounds, the damper within its bounds, the spring as designed")
            && md.contains("| travel ≤ limit |")
            && md.contains("damper N·s/m"),
        "{md}"
    );
    // a catalogue on the ball-screw design: each pitch's best flywheel
    spec["report"]["optimise"] = serde_json::json!({
        "design": "ball-screw",
        "objective": "comfort_iso2631",
        "pitch_catalogue": [0.01, 0.02, 0.04],
        "flywheel_mass": [0.1, 3.0]
    });
    let (report, md) = report_of(&spec);
    assert_eq!(report["optimum"]["catalogue"].as_array().unwrap().len(), 3);
    assert!(md.contains("| pitch mm | flywheel kg | inertance kg | value | lower bound |"));
    // a network's elements by path, as --element takes them
    spec["report"]["optimise"] = serde_json::json!({
        "design": "inerter-series-spring",
        "objective": "comfort",
        "damper": [500.0, 5000.0],
        "elements": {"parallel[2].series[1].inerter": [1.0, 300.0], "parallel[2].series[0].spring": [5000.0, 80000.0]}
    });
    let (report, md) = report_of(&spec);
    let o = &report["optimum"];
    let command = json(&[
        "optimise",
        path.to_str().unwrap(),
        "--json",
        "--design",
        "inerter-series-spring",
        "--damper",
        "500:5000",
        // the spec's elements in path order (the order of the variables
        // moves the last digits)
        "--element",
        "parallel[2].series[0].spring=5000:80000",
        "--element",
        "parallel[2].series[1].inerter=1:300",
    ]);
    assert_eq!(o["value"], command["value"]);
    assert_eq!(o["design"], command["design"]);
    assert!(md.contains("damper, `parallel[2].series[0].spring`, `parallel[2].series[1].inerter` within their bounds"), "{md}");
    // robust to payload, as --sprung-mass takes it
    spec["report"]["optimise"] = serde_json::json!({
        "design": "parallel-inerter",
        "objective": "comfort",
        "inertance": [0.0, 400.0],
        "damper": [500.0, 6000.0],
        "sprung_mass": [300.0, 600.0]
    });
    let (report, md) = report_of(&spec);
    let command = json(&[
        "optimise",
        path.to_str().unwrap(),
        "--json",
        "--design",
        "parallel-inerter",
        "--inertance",
        "0:400",
        "--damper",
        "500:6000",
        "--sprung-mass",
        "300:600",
    ]);
    assert_eq!(report["optimum"]["value"], command["value"]);
    assert_eq!(report["optimum"]["payload"], command["payload"]);
    assert!(
        md.contains("Robust to payload (sprung mass 300–600 kg)"),
        "{md}"
    );
    // bad requests name the field
    for (request, field) in [
        (
            serde_json::json!({"design": "inerter-series-spring", "objective": "comfort", "elements": {"parallel[9].spring": [1.0, 2.0]}}),
            "report.optimise.elements.parallel[9].spring",
        ),
        (
            serde_json::json!({"design": "inerter-series-spring", "objective": "comfort", "spring": [1.0, 2.0]}),
            "report.optimise.spring",
        ),
        (
            serde_json::json!({"design": "inerter-series-spring", "objective": "comfort"}),
            "report.optimise",
        ),
        (
            serde_json::json!({"design": "parallel-inerter", "objective": "comfort", "inertance": [0.0, 9.0], "elements": {"inerter": [0.0, 9.0]}}),
            "report.optimise.elements.inerter",
        ),
        (
            serde_json::json!({"design": "parallel-inerter", "objective": "comfort", "inertance": [0.0, 9.0], "sprung_mass": [0.0, 300.0]}),
            "report.optimise.sprung_mass",
        ),
    ] {
        spec["report"]["optimise"] = request;
        std::fs::write(&path, spec.to_string()).unwrap();
        let run = isd(&[
            "report",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.status.code(), Some(2));
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains(field), "{field}: {err}");
    }
}
