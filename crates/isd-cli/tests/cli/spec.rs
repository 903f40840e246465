//! Spec files: schema, validation by path, malformed input.

use crate::util::*;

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
