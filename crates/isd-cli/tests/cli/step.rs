//! `isd step`: exact step-response peaks.

use crate::util::*;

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

/// `--samples`: the response at evenly spaced times; its largest value never
/// exceeds the exact peak (and comes within a sample's change of it), the
/// travel is z_s − z_u and the tyre load k_t(z_u − z_r) at every sample, and
/// CSV and JSON hold the same numbers.
#[test]
fn step_samples_agree_with_the_peaks_and_each_other() {
    let sw = spec("smith-wang-2004.json");
    let peaks = json(&["step", &sw, "--json"]);
    let doc = json(&["step", &sw, "--json", "--samples", "3001"]);
    let (kt, height, ramp) = (150000.0, 0.05, 0.02);
    for (p, d) in peaks["designs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(doc["designs"].as_array().unwrap())
    {
        let s = &d["samples"];
        let col = |k: &str| -> Vec<f64> {
            s[k].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let t = col("time");
        assert_eq!((t.len(), t[0], t[3000]), (3001, 0.0, 3.0));
        for name in [
            "sprung_displacement",
            "sprung_acceleration",
            "unsprung_displacement",
            "unsprung_acceleration",
            "suspension_travel",
            "tyre_load",
        ] {
            let peak = p[format!("peak_{name}")].as_f64().unwrap();
            let max = col(name).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(max <= peak * (1.0 + 1e-12), "{name}: {max} > {peak}");
            assert!(max >= peak * 0.98, "{name}: {max} far below {peak}");
        }
        let (zs, zu, travel, tyre) = (
            col("sprung_displacement"),
            col("unsprung_displacement"),
            col("suspension_travel"),
            col("tyre_load"),
        );
        for i in 0..t.len() {
            assert!(
                (travel[i] - (zs[i] - zu[i])).abs() <= 1e-12 * height,
                "travel at {}",
                t[i]
            );
            let road = height * (t[i] / ramp).min(1.0);
            assert!(
                (tyre[i] - kt * (zu[i] - road)).abs() <= 1e-9 * kt * height,
                "tyre load at {}",
                t[i]
            );
        }
    }
    let out = isd(&["step", &sw, "--samples", "3001", "--csv"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let row: Vec<f64> = text
        .lines()
        .nth(1 + 1000)
        .unwrap()
        .split(',')
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    let d = &doc["designs"][0]["samples"];
    assert_eq!(row[0], d["time"][1000].as_f64().unwrap());
    assert_eq!(row[6], d["tyre_load"][1000].as_f64().unwrap());
    for bad in [
        vec!["--samples", "1", "--csv"],
        vec!["--csv"],
        vec!["--samples", "x"],
    ] {
        let mut a = vec!["step", sw.as_str()];
        a.extend(bad.iter());
        assert_eq!(isd(&a).status.code(), Some(2), "{bad:?}");
    }
    // a table for people without --csv or --json
    let text = String::from_utf8(isd(&["step", &sw, "--samples", "5"]).stdout).unwrap();
    assert!(
        text.contains("tyre_load N") && text.lines().count() > 3 * 5,
        "{text}"
    );
}

/// On the seed's damped tyre `--samples` adds `tyre_force`, the whole
/// dynamic tyre force k_t(z_u − z_r) + c_t(ż_u − ż_r): just after the step
/// the road is still and the tyre damper's impulse c_t·h has given the
/// wheel the velocity c_t·h / (m_u + b·m_s/(m_s + b)) (the inerter b
/// shares it with the body), so the force is −k_t·h + c_t·ż_u(0⁺); later
/// it is the tyre load plus c_t·ż_u, ż_u from the wheel's samples.
#[test]
fn step_samples_add_the_tyre_force_on_a_damped_tyre() {
    let seed = spec("paper-2022.json");
    let doc = json(&["step", &seed, "--json", "--samples", "20001"]);
    assert_eq!(doc["units"]["tyre_force"], "N");
    let (ms, mu, kt, ct, h) = (118.0, 30.0, 2e5, 2000.0, 0.11);
    let dt = 3.0 / 20000.0;
    for (name, b) in [("passive", 0.0), ("isd", 250.0)] {
        let d = doc["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == name)
            .unwrap();
        let column = |k: &str| -> Vec<f64> {
            d["samples"][k]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let (force, load, wheel) = (
            column("tyre_force"),
            column("tyre_load"),
            column("unsprung_displacement"),
        );
        let velocity = ct * h / (mu + b * ms / (ms + b));
        let want = -kt * h + ct * velocity;
        assert!(
            (force[0] - want).abs() <= 1e-9 * want.abs(),
            "{name}: {} vs {want}",
            force[0]
        );
        for i in (1000..20000).step_by(997) {
            let rate = (wheel[i + 1] - wheel[i - 1]) / (2.0 * dt);
            let want = load[i] + ct * rate;
            assert!(
                (force[i] - want).abs() <= 1e-4 * kt * h,
                "{name} at {i}: {} vs {want}",
                force[i]
            );
        }
    }
    let csv = String::from_utf8(isd(&["step", &seed, "--samples", "3", "--csv"]).stdout).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",tyre_load,tyre_force"),
        "{csv}"
    );
    // without tyre damping, no seventh column
    let sw = String::from_utf8(
        isd(&[
            "step",
            &spec("smith-wang-2004.json"),
            "--samples",
            "3",
            "--csv",
        ])
        .stdout,
    )
    .unwrap();
    assert!(sw.lines().next().unwrap().ends_with(",tyre_load"), "{sw}");
}

/// The text tables of `norms`, `step` and `simulate` widen their name
/// column to the longest name (and `simulate` its output column to the
/// longest output), so that every row's numbers line up under the header:
/// with right-aligned numbers of fixed width, every row is as long as it.
#[test]
fn text_tables_line_up_under_long_names() {
    let text = r#"{"name": "long", "vehicle": {"sprung_mass": 250.0, "unsprung_mass": 35.0, "tyre_stiffness": 150000.0},
      "designs": [{"name": "passive", "spring": 50000.0, "damper": 3000.0},
        {"name": "a design with a very long name indeed, 48 chars", "spring": 50000.0, "damper": 2000.0}],
      "road": {"roughness": 5e-7, "speed": 25.0}}"#;
    let file = std::env::temp_dir().join(format!("isd-cli-long-names-{}.json", std::process::id()));
    std::fs::write(&file, text).unwrap();
    let path = file.display().to_string();
    for command in [
        "norms",
        "step",
        "simulate --road bump:height=0.05,length=0.5 --length 20",
    ] {
        let mut args: Vec<&str> = command.split(' ').collect();
        args.insert(1, &path);
        let out = isd(&args);
        assert!(out.status.success(), "{command}");
        let stdout = String::from_utf8(out.stdout).unwrap();
        let rows: Vec<usize> = stdout
            .lines()
            .skip_while(|l| !l.starts_with("design "))
            .take_while(|l| !l.is_empty())
            .map(|l| l.chars().count())
            .collect();
        assert!(rows.len() >= 3, "{command}: {stdout}");
        assert!(rows.iter().all(|&n| n == rows[0]), "{command}: {stdout}");
    }
}
