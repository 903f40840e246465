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
