//! Numbers in data files: the shortest decimal that parses back to the same
//! f64 (zmij's Schubfach-based conversion, which serde_json itself uses; about
//! 5× faster than `{}` here), appended to a buffer without allocating.

/// Appends `v` as a CSV field: the shortest round-trip decimal, spelled as
/// `{}` spells integers (`1`, not `1.0`), with an exponent beyond 1e16 or
/// below 1e-5 (`1e-7`, `1e+16`) rather than hundreds of digits.
/// `None` or a non-finite value is an empty field (unbounded or undefined).
#[inline]
pub fn csv(out: &mut String, v: Option<f64>) {
    if let Some(v) = v.filter(|v| v.is_finite()) {
        let mut b = zmij::Buffer::new();
        let s = b.format_finite(v);
        out.push_str(s.strip_suffix(".0").unwrap_or(s));
    }
}

/// `v` as [`csv`] spells it, for messages (`1e+308`, not 309 digits);
/// `inf` and `NaN` as Rust spells them.
pub fn shortest(v: f64) -> String {
    let mut s = String::new();
    csv(&mut s, Some(v));
    if s.is_empty() { v.to_string() } else { s }
}

/// Appends `v` as a JSON number, spelled as serde_json spells it (`1.0`
/// stays a float), or `null` for `None` or a non-finite value.
#[inline]
pub fn json(out: &mut String, v: Option<f64>) {
    match v.filter(|v| v.is_finite()) {
        Some(v) => out.push_str(zmij::Buffer::new().format_finite(v)),
        None => out.push_str("null"),
    }
}

/// Appends a CSV field, quoted when it needs it (RFC 4180).
pub fn csv_text(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

/// Appends a JSON string literal.
pub fn json_text(out: &mut String, s: &str) {
    out.push_str(&serde_json::to_string(s).expect("a string serialises"));
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn csv_of(v: f64) -> String {
        let mut s = String::new();
        csv(&mut s, Some(v));
        s
    }

    #[test]
    fn spelling_keeps_integers_short_and_extremes_bounded() {
        for (v, want) in [
            (1.0, "1"),
            (-0.0, "-0"),
            (0.1, "0.1"),
            (250.0, "250"),
            (0.10000000000000002, "0.10000000000000002"),
            (1e-7, "1e-7"),
            (1e16, "1e+16"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e+308"),
        ] {
            assert_eq!(csv_of(v), want);
        }
        let mut s = String::new();
        csv(&mut s, Some(f64::NAN));
        csv(&mut s, Some(f64::INFINITY));
        csv(&mut s, None);
        assert_eq!(s, "");
        json(&mut s, Some(1.0));
        s.push(',');
        json(&mut s, Some(f64::NEG_INFINITY));
        assert_eq!(s, "1.0,null");
        let mut t = String::new();
        csv_text(&mut t, "a,\"b\"");
        json_text(&mut t, "q\"\n");
        assert_eq!(t, "\"a,\"\"b\"\"\"\"q\\\"\\n\"");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// Every finite f64, from subnormals to the largest, reads back as
        /// itself from both spellings, and to the same f64 as `{}` (the
        /// spelling before this formatter) reads back to.
        #[test]
        fn every_finite_number_round_trips(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            prop_assume!(v.is_finite());
            let ours: f64 = csv_of(v).parse().unwrap();
            let display: f64 = v.to_string().parse().unwrap();
            prop_assert_eq!(ours.to_bits(), v.to_bits());
            prop_assert_eq!(ours.to_bits(), display.to_bits());
            let mut j = String::new();
            json(&mut j, Some(v));
            // (std's parser: serde_json's default one may be 1 ulp off)
            let back: f64 = j.parse().unwrap();
            prop_assert_eq!(back.to_bits(), v.to_bits());
        }
    }
}
