//! `isd pareto`: certified fronts.

use crate::util::*;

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
