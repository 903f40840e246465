//! Validation of spec files: each error names the field by its path, and a
//! valid spec records what it left to defaults.

use isd_spec::parse;

const BASE: &str = r#"{"name": "t",
  "vehicle": {"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000},
  "designs": [{"name": "passive", "spring": 50000, "damper": 3000}]"#;

/// `BASE` closed, with `extra` top-level keys.
fn spec(extra: &str) -> String {
    format!("{BASE}{extra}}}")
}

/// The error of `text`, as `(location, message)`.
fn error(text: &str) -> (String, String) {
    let e = parse("t.json", text).expect_err(text);
    assert_eq!(e.file, "t.json");
    (e.location, e.message)
}

#[test]
fn each_bad_field_is_named_by_its_path() {
    for (text, location, needle) in [
        (
            BASE.replace("250", "-1") + "}",
            "vehicle.sprung_mass",
            "positive",
        ),
        (
            BASE.replace("3000", "-5") + "}",
            "designs[0].damper",
            "negative",
        ),
        (
            BASE.replace("\"damper\"", "\"dampr\"") + "}",
            "designs[0].dampr",
            "unknown field",
        ),
        (
            spec(r#", "step": {"height": 0}"#),
            "step.height",
            "non-zero",
        ),
        (
            spec(r#", "step": {"duration": 0}"#),
            "step.duration",
            "positive",
        ),
        (
            spec(r#", "road": {"class": "C", "roughness": 1e-6}"#),
            "road.class",
            "either",
        ),
        (
            spec(r#", "report": {"reference": "nope"}"#),
            "report.reference",
            "names no design",
        ),
        (
            spec(
                r#", "report": {"paper": {"title": "t", "claims": [], "pitch_penalty": {"between": [0.01, 0.02]}}}"#,
            ),
            "report.paper.pitch_penalty.between",
            "larger",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfrot", "inertance": [0, 1]}}"#,
            ),
            "report.optimise.objective",
            "not a measure",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "pitch": [0.01, 0.02]}}"#,
            ),
            "report.optimise",
            "without flywheel_mass",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "inertance": [0, 1], "pitch": [0.01, 0.02], "flywheel_mass": [1, 2]}}"#,
            ),
            "report.optimise.inertance",
            "cannot be given with pitch",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "pitch": [0.01, 0.02], "flywheel_mass": [1, 2]}}"#,
            ),
            "report.optimise.pitch",
            "flywheel_radius",
        ),
        (
            spec(r#", "report": {"optimise": {"design": "passive", "objective": "comfort"}}"#),
            "report.optimise",
            "must free something",
        ),
        (
            BASE.replace(
                r#"{"name": "passive", "spring": 50000, "damper": 3000}"#,
                r#"{"name": "passive", "spring": 50000, "damper": 3000, "inerter": {"pitch": 0.02, "flywheel_mass": 1, "flywheel_radius": 0.05}}"#,
            ) + r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "pitch": [0, 0.02], "flywheel_mass": [1, 2]}}}"#,
            "report.optimise.pitch",
            "0 < min",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort:1,tyre_load:-2", "inertance": [0, 1]}}"#,
            ),
            "report.optimise.objective",
            "not a positive number",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "inertance": [0, 1], "constraints": ["travel<=0.01", "tyre_load<passive"]}}"#,
            ),
            "report.optimise.constraints[1]",
            "MEASURE<=LIMIT",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "inertance": [0, 1], "damper": [5000, 300]}}"#,
            ),
            "report.optimise.damper",
            "0 ≤ min < max",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "inertance": [0, 1], "reference": "nobody"}}"#,
            ),
            "report.optimise.reference",
            "nobody",
        ),
        (
            BASE.replace(
                r#"{"name": "passive", "spring": 50000, "damper": 3000}"#,
                r#"{"name": "passive", "spring": 50000, "damper": 3000, "inerter": {"pitch": 0.02, "flywheel_mass": 1, "flywheel_radius": 0.05}}"#,
            ) + r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "pitch_catalogue": [0.01, -0.02], "flywheel_mass": [1, 2]}}}"#,
            "report.optimise.pitch_catalogue[1]",
            "positive pitch",
        ),
        (
            spec(
                r#", "report": {"optimise": {"design": "passive", "objective": "comfort", "pitch_catalogue": [0.01], "pitch": [0.01, 0.02], "flywheel_mass": [1, 2]}}"#,
            ),
            "report.optimise.pitch_catalogue",
            "cannot be given with pitch",
        ),
    ] {
        let (at, message) = error(&text);
        assert!(
            at.contains(location),
            "{text}: located at {at:?}, not {location:?}"
        );
        assert!(
            message.contains(needle),
            "{text}: {message:?} lacks {needle:?}"
        );
    }
}

#[test]
fn repeated_names_point_at_both_designs() {
    let text = BASE.replace(
        r#"[{"name": "passive", "spring": 50000, "damper": 3000}]"#,
        r#"[{"name": "a", "spring": 1, "damper": 1}, {"name": "b", "spring": 1, "damper": 1}, {"name": "a", "spring": 1, "damper": 1}]"#,
    ) + "}";
    let (at, message) = error(&text);
    assert_eq!(at, "designs[2].name");
    assert!(message.contains("designs[0]"), "{message}");
}

#[test]
fn a_spec_is_one_object_with_named_fields() {
    let (at, message) = error(&format!("{} trailing", spec("")));
    assert!(at.starts_with("line 3 column"), "{at}");
    assert!(message.contains("one JSON object"), "{message}");
    let (at, _) = error(&spec("").replace(
        r#"{"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000}"#,
        "[250, 35, 150000]",
    ));
    assert_eq!(at, "vehicle:");
    let (at, _) = error(r#"["t", [250, 35, 150000], []]"#);
    assert_eq!(at, "(top level):");
}

#[test]
fn defaults_and_the_road_class_are_recorded() {
    let m = parse("t.json", &spec("")).unwrap();
    assert!(m.defaults.road_roughness && m.defaults.road_speed && m.defaults.step_height);
    assert_eq!(m.road_class, None);
    let m = parse(
        "t.json",
        &spec(r#", "$schema": "x", "road": {"class": "C", "speed": 20}, "step": {"height": 0.05}"#),
    )
    .unwrap();
    assert!(!m.defaults.road_roughness && !m.defaults.road_speed && !m.defaults.step_height);
    assert!(m.defaults.step_duration && m.defaults.step_rise_time);
    assert_eq!(m.road_class.map(|c| c.letter()), Some("C"));
    assert_eq!(
        (m.step.height, m.step.duration, m.road.speed),
        (0.05, 3.0, 20.0)
    );
}

#[test]
fn networks_beyond_any_layout_are_refused_before_they_are_built() {
    let branches = vec![r#"{"series": [{"spring": 1000}, {"damper": 10}]}"#; 40].join(", ");
    let text = BASE.replace(
        r#"{"name": "passive", "spring": 50000, "damper": 3000}"#,
        &format!(r#"{{"name": "n", "network": {{"parallel": [{branches}]}}}}"#),
    ) + "}";
    let (at, message) = error(&text);
    assert_eq!(at, "designs[0].network");
    assert!(
        message.contains("80 elements") && message.contains("at most 64"),
        "{message}"
    );
}

/// Every leaf of every design's network names where its value is written,
/// and that place holds exactly that value: parallel layouts, non-ideal
/// inerters (which add leaves), nested networks, inerter objects.
#[test]
fn every_leaf_has_its_source_in_the_spec() {
    let text = r#"{"name": "t",
      "vehicle": {"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000},
      "designs": [
        {"name": "passive", "spring": 50000, "damper": 3000},
        {"name": "ideal", "spring": 50000, "damper": 3000, "inerter": {"inertance": 40}},
        {"name": "non-ideal", "spring": 50000, "damper": 3000,
         "inerter": {"inertance": 30, "series_stiffness": 200000, "parallel_damping": 50}},
        {"name": "net", "network": {"parallel": [{"spring": 40000},
          {"series": [{"damper": 2000}, {"inerter": 60}, {"inerter": {"inertance": 5, "parallel_damping": 9}}]}]}}
      ]}"#;
    let model = parse("t.json", text).unwrap();
    let raw: serde_json::Value = serde_json::from_str(text).unwrap();
    for (i, d) in model.designs.iter().enumerate() {
        let elements = d.network().unwrap().elements();
        assert_eq!(d.sources.len(), elements.len(), "{}", d.name);
        for (source, (_, value)) in d.sources.iter().zip(elements) {
            let mut at = &raw["designs"][i];
            for part in source.split('.') {
                at = match part.split_once('[') {
                    Some((key, index)) => {
                        &at[key][index.trim_end_matches(']').parse::<usize>().unwrap()]
                    }
                    None => &at[part],
                };
            }
            let written = at.as_f64().or(at["inertance"].as_f64());
            // a parallel layout's missing inerter is an inertance of 0
            assert_eq!(written.unwrap_or(0.0), value, "{}: {source}", d.name);
        }
    }
}

/// Every number of a spec is read as the f64 its text names, correctly
/// rounded: `0.010499999999999999` (as isd itself prints it) is not read as
/// `0.0105`, the neighbouring f64, as a fast approximate parse would.
#[test]
fn numbers_are_read_exactly() {
    let text = "0.010499999999999999";
    let exact: f64 = text.parse().unwrap();
    assert_ne!(exact, 0.0105);
    let m = parse(
        "t.json",
        &spec(&format!(
            r#", "step": {{"height": {text}, "duration": 3.0000000000000004}}"#
        )),
    )
    .unwrap();
    assert_eq!(m.step.height, exact);
    assert_eq!(m.step.duration, 3.0000000000000004);
}
