//! `isd tf`: transfer functions, poles and modes.

use crate::util::*;

#[test]
fn tf_prints_python_control_coefficients() {
    let doc = json(&["tf", &spec("paper-2022.json"), "--json"]);
    let passive = &doc["designs"][0];
    // Δ = m_s m_u s⁴ + … + k k_t, highest power first
    assert_eq!(passive["characteristic"][0], 118.0 * 30.0);
    assert_eq!(passive["characteristic"][4], 1e5 * 2e5);
    let body = passive["modes"]["body"]["frequency_hz"].as_f64().unwrap();
    let wheel = passive["modes"]["wheel_hop"]["frequency_hz"]
        .as_f64()
        .unwrap();
    assert!(body > 1.0 && body < 5.0 && wheel > 10.0 && wheel < 25.0);
    let tf = &passive["transfer_functions"]["sprung_displacement"];
    assert_eq!(tf["den"], passive["characteristic"]);
    let out = isd(&["tf", &spec("paper-2022.json")]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("wheel hop") && text.contains("Δ(s)"));
}
