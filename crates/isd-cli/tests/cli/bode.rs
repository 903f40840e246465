//! `isd bode`: frequency response against the equations of motion.

use crate::util::*;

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
        let got = d["sprung_acceleration"]["magnitude_db"][i]
            .as_f64()
            .unwrap();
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
    assert!(lines[0].starts_with("design,frequency_hz,sprung_displacement_magnitude_db"));
    assert_eq!(lines.len(), 1 + 2 * 11);
    assert_eq!(lines[1].split(',').count(), 2 + 6 * 2);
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

/// The phase is continuous along frequency by default: equal to the
/// wrapped phase modulo 360° at every point, never jumping by 180° or more
/// between neighbours of a fine grid, the first value in (−180°, 180°];
/// `--complex` gives the gain whose magnitude and angle the other columns are.
#[test]
fn bode_phase_is_continuous_and_complex_agrees() {
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "bode", "", "--json", "--fmin", "0.1", "--fmax", "100", "--points", "20000",
        ];
        a.extend_from_slice(extra);
        a
    };
    let sw = spec("smith-wang-2004.json");
    let run = |extra: &[&'static str]| {
        let mut a = args(extra);
        a[1] = &sw;
        json(&a)
    };
    let (cont, wrapped, complex) = (run(&[]), run(&["--wrap-phase"]), run(&["--complex"]));
    assert_eq!(
        (cont["phase"].as_str(), wrapped["phase"].as_str()),
        (Some("unwrapped"), Some("wrapped"))
    );
    let col = |doc: &Value, d: usize, o: &str, k: &str| -> Vec<f64> {
        doc["designs"][d][o][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    for d in 0..3 {
        for o in [
            "sprung_displacement",
            "sprung_acceleration",
            "unsprung_displacement",
            "unsprung_acceleration",
            "suspension_travel",
            "tyre_load",
        ] {
            let (c, w) = (
                col(&cont, d, o, "phase_deg"),
                col(&wrapped, d, o, "phase_deg"),
            );
            assert!(c[0] > -180.0 && c[0] <= 180.0, "{o}: {}", c[0]);
            for i in 0..c.len() {
                let turns = (c[i] - w[i]) / 360.0;
                assert!(
                    (turns - turns.round()).abs() < 1e-9,
                    "{o} at {i}: {} vs {}",
                    c[i],
                    w[i]
                );
                if i > 0 {
                    assert!(
                        (c[i] - c[i - 1]).abs() < 30.0,
                        "{o} jumps at {i}: {} -> {}",
                        c[i - 1],
                        c[i]
                    );
                }
            }
            let (re, im, db, ph) = (
                col(&complex, d, o, "real"),
                col(&complex, d, o, "imag"),
                col(&complex, d, o, "magnitude_db"),
                col(&complex, d, o, "phase_deg"),
            );
            for i in (0..re.len()).step_by(97) {
                let g = num_complex::Complex64::new(re[i], im[i]);
                assert!((20.0 * g.norm().log10() - db[i]).abs() < 1e-9, "{o}");
                let turns = (g.arg().to_degrees() - ph[i]) / 360.0;
                assert!((turns - turns.round()).abs() < 1e-9, "{o}");
            }
        }
    }
}

/// `--outputs` chooses the columns and their order; names are checked.
#[test]
fn bode_outputs_choose_the_columns() {
    let sw = spec("smith-wang-2004.json");
    let out = isd(&[
        "bode",
        &sw,
        "--csv",
        "--frequencies",
        "2",
        "--outputs",
        "tyre_load,sprung_displacement",
        "--complex",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.lines().next(),
        Some(
            "design,frequency_hz,tyre_load_magnitude_db,tyre_load_phase_deg,tyre_load_real,tyre_load_imag,sprung_displacement_magnitude_db,sprung_displacement_phase_deg,sprung_displacement_real,sprung_displacement_imag"
        )
    );
    let all = json(&["bode", &sw, "--json", "--frequencies", "2"]);
    let row: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        row[0],
        all["designs"][0]["tyre_load"]["magnitude_db"][0]
            .as_f64()
            .unwrap()
    );
    assert_eq!(
        row[4],
        all["designs"][0]["sprung_displacement"]["magnitude_db"][0]
            .as_f64()
            .unwrap()
    );
    for bad in ["travel", "tyre_load,tyre_load"] {
        assert_eq!(
            isd(&["bode", &sw, "--outputs", bad]).status.code(),
            Some(2),
            "{bad}"
        );
    }
}

/// A logarithmic grid ends exactly where it was asked to, in bode and psd
/// (an exponential of a logarithm lands 2e-16 off: 0.10000000000000002).
#[test]
fn grid_ends_are_exactly_as_asked() {
    for command in ["bode", "psd"] {
        for (fmin, fmax) in [("0.1", "100"), ("0.3", "33.3"), ("1e-3", "7")] {
            let out = isd(&[
                command,
                &spec("smith-wang-2004.json"),
                "--fmin",
                fmin,
                "--fmax",
                fmax,
                "--points",
                "7",
                "--csv",
            ]);
            assert!(out.status.success());
            let text = String::from_utf8_lossy(&out.stdout).into_owned();
            let column: Vec<&str> = text
                .lines()
                .skip(1)
                .filter(|l| l.starts_with("passive,"))
                .map(|l| l.split(',').nth(1).unwrap())
                .collect();
            assert_eq!(column.len(), 7);
            assert_eq!(
                (column[0], column[6]),
                (
                    fmin.parse::<f64>().unwrap().to_string().as_str(),
                    fmax.parse::<f64>().unwrap().to_string().as_str()
                ),
                "{command}"
            );
        }
    }
}

/// At frequencies where the gain as it stands underflows or overflows
/// (1e-300 Hz, 1e308 Hz, where even ω = 2πf does) every magnitude and phase
/// is still given: the asymptotes' slopes are whole multiples of 20 dB per
/// decade, the first row's phase is in (−180°, 180°], and the text table
/// has neither `inf` nor hundreds of digits.
#[test]
fn bode_at_frequencies_beyond_the_range_of_the_gain_is_given() {
    let f = "1e-300,1e-299,1e299,1e300,1e308";
    let doc = json(&[
        "bode",
        &spec("paper-2022.json"),
        "--json",
        "--frequencies",
        f,
    ]);
    assert_eq!(doc["warnings"], serde_json::json!([]), "{doc}");
    for d in doc["designs"].as_array().unwrap() {
        for key in ["sprung_acceleration", "suspension_travel", "tyre_load"] {
            let db: Vec<f64> = d[key]["magnitude_db"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap_or_else(|| panic!("{key}: {v}")))
                .collect();
            for slope in [db[1] - db[0], db[3] - db[2]] {
                assert!(
                    ((slope / 20.0).round() * 20.0 - slope).abs() < 1e-6,
                    "{key}: {slope} dB per decade"
                );
            }
            let first = d[key]["phase_deg"][0].as_f64().unwrap();
            assert!(first > -180.0 && first <= 180.0, "{key}: {first}");
        }
    }
    let out = isd(&["bode", &spec("paper-2022.json"), "--frequencies", f]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    assert!(
        text.contains("1.000e308") && text.contains("1.000e-300"),
        "{text}"
    );
    assert!(text.lines().all(|l| l.len() < 200), "{text}");
}

/// An undamped design's phase steps by −180° at each mode, as the damped
/// designs' limit does (a root right of the axis by rounding stepped it
/// +180°); a gain that underflows to 0 on an ordinary frequency (elements
/// near 1e±300) is given, not called a transmission zero; `psd` at
/// frequencies where a density underflows gives 0, not null.
#[test]
fn undamped_modes_turn_the_phase_down_and_underflow_is_not_a_zero() {
    let text = r#"{"name":"zd","vehicle":{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000},
      "designs":[{"name":"undamped","spring":50000,"damper":0},
                 {"name":"extreme","network":{"parallel":[{"spring":1e300},{"damper":1e-300}]}}]}"#;
    let (_, path) = with_spec("bode", text);
    let doc = json(&[
        "bode",
        &path,
        "--json",
        "--frequencies",
        "1,3,11,13,1e308",
        "--outputs",
        "sprung_displacement",
    ]);
    let phase: Vec<f64> = doc["designs"][0]["sprung_displacement"]["phase_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(phase, [0.0, -180.0, -180.0, -360.0, -360.0], "{doc}");
    // its modes on the axis, ζ = 0 (not a pole 1e-61 right of it, ζ = −0)
    let tf = json(&["tf", &path, "--json"]);
    for mode in tf["designs"][0]["modes"]["all"].as_array().unwrap() {
        assert!(
            mode["pole_re"] == 0.0 && mode["damping_ratio"] == 0.0,
            "{mode}"
        );
        assert!(mode["damping_ratio"].as_f64().unwrap().is_sign_positive());
    }
    let doc = json(&[
        "bode",
        &path,
        "--json",
        "--frequencies",
        "1e-11,1e-10",
        "--outputs",
        "suspension_travel",
    ]);
    assert_eq!(doc["warnings"], serde_json::json!([]), "{doc}");
    let db = &doc["designs"][1]["suspension_travel"]["magnitude_db"];
    let slope = db[1].as_f64().unwrap() - db[0].as_f64().unwrap();
    assert!(
        (slope - 20.0 * (slope / 20.0).round()).abs() < 1e-6,
        "{doc}"
    );
    let psd = json(&[
        "psd",
        &spec("smith-wang-2004.json"),
        "--json",
        "--frequencies",
        "1,1e308",
    ]);
    assert_eq!(psd["designs"][0]["tyre_load"][1], 0.0, "{psd}");
    assert_eq!(psd["warnings"], serde_json::json!([]), "{psd}");
}
