//! `isd psd`: spectra on the random road, against `norms --band`.

use crate::util::*;

/// The integral of each density over a band is the square of the r.m.s.
/// `norms --band` gives on that band (trapezoid rule on 20 001 log-spaced
/// points), for every design and the weighted comfort too; CSV and JSON
/// hold the same numbers.
#[test]
fn psd_integrates_to_the_band_limited_rms() {
    let sw = spec("smith-wang-2004.json");
    let doc = json(&[
        "psd", &sw, "--json", "--fmin", "0.5", "--fmax", "5", "--points", "20001",
    ]);
    let norms = json(&["norms", &sw, "--json", "--band", "0.5:5"]);
    assert_eq!(doc["units"]["tyre_load"], "N²/Hz");
    for (d, n) in doc["designs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(norms["designs"].as_array().unwrap())
    {
        let f: Vec<f64> = d["frequency_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        for (column, measure) in [
            ("sprung_acceleration", "comfort"),
            ("tyre_load", "tyre_load"),
            ("suspension_travel", "travel"),
            ("comfort_iso2631", "comfort_iso2631"),
        ] {
            let s: Vec<f64> = d[column]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let integral: f64 = (1..f.len())
                .map(|i| 0.5 * (s[i] + s[i - 1]) * (f[i] - f[i - 1]))
                .sum();
            let rms = n[measure].as_f64().unwrap();
            assert!(
                (integral - rms * rms).abs() <= 1e-6 * rms * rms,
                "{} {column}: {integral} vs {}",
                d["name"],
                rms * rms
            );
        }
    }
    let out = isd(&["psd", &sw, "--csv", "--frequencies", "1,10"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "design,frequency_hz,sprung_displacement,sprung_acceleration,unsprung_displacement,unsprung_acceleration,suspension_travel,tyre_load,comfort_iso2631"
        )
    );
    let doc = json(&["psd", &sw, "--json", "--frequencies", "1,10"]);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    let d = &doc["designs"][0];
    for (k, column) in [
        "sprung_displacement",
        "sprung_acceleration",
        "unsprung_displacement",
    ]
    .iter()
    .enumerate()
    {
        assert_eq!(first[k], d[column][0].as_f64().unwrap());
    }
}

/// The body acceleration density is |H(j2πf)|² of `bode` times the road
/// velocity's density 8π²κV.
#[test]
fn psd_is_the_bode_gain_squared_times_the_road() {
    let sw = spec("smith-wang-2004.json");
    let psd = json(&["psd", &sw, "--json", "--frequencies", "0.7,3,12"]);
    let bode = json(&["bode", &sw, "--json", "--frequencies", "0.7,3,12"]);
    let (kappa, speed) = (5e-7, 25.0);
    for (i, f) in [0.7f64, 3.0, 12.0].iter().enumerate() {
        let db = bode["designs"][1]["sprung_acceleration"]["magnitude_db"][i]
            .as_f64()
            .unwrap();
        // per road displacement → per road velocity: divide by ω
        let gain = 10f64.powf(db / 20.0) / (std::f64::consts::TAU * f);
        let want = 8.0 * std::f64::consts::PI.powi(2) * kappa * speed * gain * gain;
        let got = psd["designs"][1]["sprung_acceleration"][i]
            .as_f64()
            .unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "{f} Hz: {got} vs {want}"
        );
    }
}
