//! `isd layouts`: Smith & Wang's layout comparison at equal static stiffness.

use crate::util::*;

fn layouts(extra: &[&str]) -> Value {
    let sw = spec("layouts-smith-wang.json");
    let mut a = vec!["layouts", sw.as_str(), "--json"];
    a.extend_from_slice(extra);
    json(&a)
}

/// Each layout's certified optimum is what `optimise` finds for the same
/// design, bounds and static spring; the plain spring–damper layout is the
/// reference itself; every lower bound is below its value.
#[test]
fn layouts_agree_with_optimise_and_the_reference() {
    let doc = layouts(&[]);
    let level = &doc["levels"][0];
    assert_eq!(level["static_stiffness"], 50000.0);
    let by_name = |n: &str| {
        level["layouts"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["design"] == n)
            .unwrap()
            .clone()
    };
    let passive = by_name("passive");
    let reference = level["passive_value"].as_f64().unwrap();
    assert!((passive["value"].as_f64().unwrap() - reference).abs() <= 1e-6 * reference);
    for d in level["layouts"].as_array().unwrap() {
        assert!(d["lower_bound"].as_f64() <= d["value"].as_f64(), "{d}");
        assert_eq!(d["certified"], true, "{d}");
    }
    let sw = spec("layouts-smith-wang.json");
    for (design, bounds) in [
        (
            "parallel",
            vec![
                "--element",
                "parallel[1].damper=300:12000",
                "--element",
                "parallel[2].inerter=5:600",
            ],
        ),
        (
            "isd",
            vec![
                "--element",
                "parallel[1].series[0].inerter=5:600",
                "--element",
                "parallel[1].series[1].parallel[0].spring=2000:200000",
                "--element",
                "parallel[1].series[1].parallel[1].damper=300:12000",
            ],
        ),
    ] {
        let mut a = vec!["optimise", sw.as_str(), "--design", design, "--json"];
        a.extend(bounds);
        let want = json(&a)["value"].as_f64().unwrap();
        let got = by_name(design)["value"].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "{design}: {got} vs {want}"
        );
    }
    // the inerter-series-spring layout is best with its branch as weak as allowed
    let at = by_name("inerter-series-spring")["at_bounds"].to_string();
    assert!(
        at.contains("spring (upper)") && at.contains("inerter (lower)"),
        "{at}"
    );
}

/// Over static stiffness: a row per level and layout; on this car the
/// parallel inerter's comfort gain grows with the static stiffness (Smith &
/// Wang 2004's trend), and the series damper–inerter's too.
#[test]
fn layouts_over_static_stiffness() {
    let doc = layouts(&["--static-stiffness", "10000:120000:4"]);
    let levels = doc["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 4);
    for name in ["parallel", "series-damper-inerter"] {
        let gains: Vec<f64> = levels
            .iter()
            .map(|l| {
                l["layouts"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|d| d["design"] == name)
                    .unwrap()["improvement_percent"]
                    .as_f64()
                    .unwrap()
            })
            .collect();
        assert!(gains.windows(2).all(|w| w[0] < w[1]), "{name}: {gains:?}");
    }
    // and the isd layout gains most at every static stiffness
    for l in levels {
        let best = l["layouts"]
            .as_array()
            .unwrap()
            .iter()
            .max_by(|a, b| {
                a["value"]
                    .as_f64()
                    .unwrap()
                    .total_cmp(&b["value"].as_f64().unwrap())
                    .reverse()
            })
            .unwrap();
        assert_eq!(best["design"], "isd", "{l}");
    }
    let sw = spec("layouts-smith-wang.json");
    let out = isd(&[
        "layouts",
        &sw,
        "--csv",
        "--static-stiffness",
        "10000:120000:4",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("static_stiffness,design,value,lower_bound,certified,converged,passive_value,improvement_percent,network,at_bounds\n"));
    assert_eq!(text.lines().count(), 1 + 4 * 7);
}

#[test]
fn layouts_refuse_bad_bounds_and_specs_without_a_static_spring() {
    let sw = spec("layouts-smith-wang.json");
    for args in [
        vec!["--springs", "5:1"],
        vec!["--inerters", "-1:5"],
        vec!["--constraint", "travel<=passive"],
    ] {
        let mut a = vec!["layouts", sw.as_str()];
        a.extend(args.iter());
        let out = isd(&a);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
    let text = r#"{"name":"s","vehicle":{"sprung_mass":250,"unsprung_mass":35,"tyre_stiffness":150000},
      "designs":[{"name":"two-springs","network":{"series":[{"spring":50000},{"parallel":[{"spring":1e5},{"damper":3000}]}]}}]}"#;
    let (out, _) = with_spec("layouts", text);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("static stiffness"));
}
