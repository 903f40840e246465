//! Validation of a design's rational admittance (`"admittance": {…}`):
//! either form read, the two compared when both are given, and the
//! function proven positive-real — what a passive network could realise.

use crate::model::{Invalid, RationalSuspension, non_negative};
use crate::raw::AdmittanceSpec;
use isd_tf::{NotPositiveReal, PoleResidue, Poly};
use num_complex::Complex64;

/// The highest degree taken: isd's transfer functions are polynomials, and
/// the closed loop of a higher-degree admittance exceeds the H2 solver's
/// order and loses the digits of its roots.
pub const MAX_ADMITTANCE_DEGREE: usize = 12;

impl AdmittanceSpec {
    /// The admittance in parallel with the static spring `spring` (N/m,
    /// validated), checked positive-real; `at` is the design's path.
    pub(crate) fn validate(&self, at: &str, spring: f64) -> Result<RationalSuspension, Invalid> {
        let path = format!("{at}.admittance");
        let field = |key: &str| format!("{path}.{key}");
        let complex = |list: &[[f64; 2]]| -> Vec<Complex64> {
            list.iter().map(|z| Complex64::new(z[0], z[1])).collect()
        };
        let direct = || non_negative(&field("direct"), self.direct.unwrap_or(0.0));
        let inerter = || non_negative(&field("inerter"), self.inerter.unwrap_or(0.0));
        let from_poles = match (&self.poles, &self.residues) {
            (Some(p), Some(r)) => Some(
                PoleResidue {
                    direct: direct()?,
                    inerter: inerter()?,
                    poles: complex(p),
                    residues: complex(r),
                }
                .paired(1e-9),
            ),
            (Some(_), None) => {
                return Err(Invalid::new(
                    field("residues"),
                    "is required with poles".into(),
                ));
            }
            (None, Some(_)) => {
                return Err(Invalid::new(
                    field("poles"),
                    "is required with residues".into(),
                ));
            }
            (None, None) => None,
        };
        let from_polynomials = match (&self.num, &self.den) {
            (Some(n), Some(d)) => {
                let descending = |c: &[f64], key: &str| -> Result<Poly, Invalid> {
                    if c.iter().any(|v| !v.is_finite()) {
                        return Err(Invalid::new(field(key), "must be finite numbers".into()));
                    }
                    Ok(Poly::new(c.iter().rev().copied()))
                };
                let (num, den) = (descending(n, "num")?, descending(d, "den")?);
                Some(PoleResidue::from_polynomials(&num, &den).map_err(|e| {
                    let key = match e {
                        NotPositiveReal::Improper { .. } => "num",
                        _ => "den",
                    };
                    Invalid::new(field(key), e.to_string())
                })?)
            }
            (Some(_), None) => {
                return Err(Invalid::new(field("den"), "is required with num".into()));
            }
            (None, Some(_)) => {
                return Err(Invalid::new(field("num"), "is required with den".into()));
            }
            (None, None) => None,
        };
        let y = match (from_poles, from_polynomials) {
            (Some(y), Some(other)) => {
                agree(&y, &other).map_err(|w| {
                    Invalid::new(
                        path.clone(),
                        format!(
                            "num/den and poles/residues differ at ω = {w:e} rad/s: give one form, or both of the same function"
                        ),
                    )
                })?;
                y
            }
            (Some(y), None) | (None, Some(y)) => y,
            // a damper and an inerter alone: no poles
            (None, None) if self.direct.is_some() || self.inerter.is_some() => PoleResidue {
                direct: direct()?,
                inerter: inerter()?,
                poles: Vec::new(),
                residues: Vec::new(),
            },
            (None, None) => {
                return Err(Invalid::new(
                    path,
                    "needs poles and residues (with direct and inerter), direct and inerter alone, or num and den".into(),
                ));
            }
        };
        if y.direct < 0.0 || y.inerter < 0.0 {
            let key = if y.direct < 0.0 { "direct" } else { "inerter" };
            return Err(Invalid::new(
                field(key),
                "is negative: a passive admittance has none".into(),
            ));
        }
        let degree = y.degree();
        if let Some(given) = self.degree
            && given != degree
        {
            return Err(Invalid::new(
                field("degree"),
                format!(
                    "is {given}, but the admittance has degree {degree} (its poles, and one for an inerter)"
                ),
            ));
        }
        if degree > MAX_ADMITTANCE_DEGREE {
            return Err(Invalid::new(
                path,
                format!(
                    "has degree {degree}; at most {MAX_ADMITTANCE_DEGREE} is taken (isd's transfer functions are polynomials, \
                     which lose the digits of their roots beyond it): reduce it, e.g. isd limit --degree 8 --save-spec"
                ),
            ));
        }
        y.check().map_err(|e| match e {
            NotPositiveReal::Unpaired(i)
            | NotPositiveReal::Repeated(i)
            | NotPositiveReal::AtZero(i)
            | NotPositiveReal::Unstable(i, _)
            | NotPositiveReal::AxisResidue(i, _)
                if self.poles.is_some() =>
            {
                Invalid::new(format!("{}[{i}]", field("poles")), e.to_string())
            }
            // the poles are the roots of den (a common factor of num and
            // den shows here as a repeated or unstable root)
            NotPositiveReal::Repeated(_)
            | NotPositiveReal::AtZero(_)
            | NotPositiveReal::Unstable(..)
            | NotPositiveReal::AxisResidue(..) => Invalid::new(
                field("den"),
                format!("{e} (the poles are den's roots; cancel any factor num and den share)"),
            ),
            NotPositiveReal::Lengths { .. } => Invalid::new(field("residues"), e.to_string()),
            _ => Invalid::new(path.clone(), e.to_string()),
        })?;
        let polynomial = y
            .beside_spring(spring)
            .map_err(|e| Invalid::new(path.clone(), e.to_string()))?;
        if polynomial.num.overflows() || polynomial.den.overflows() {
            return Err(Invalid::new(
                path,
                "overflows as a polynomial: rescale its poles".into(),
            ));
        }
        Ok(RationalSuspension {
            spring,
            admittance: y,
            polynomial,
        })
    }
}

/// `Ok` when the two agree to 10⁻⁶ of their size at every pole's frequency
/// and a decade either side; else the first frequency where they differ.
fn agree(a: &PoleResidue, b: &PoleResidue) -> Result<(), f64> {
    let frequencies = a
        .poles
        .iter()
        .chain(&b.poles)
        .flat_map(|p| [0.1, 1.0, 10.0].map(|k| k * p.norm()))
        .chain([1.0]);
    for w in frequencies.filter(|w| *w > 0.0) {
        let s = Complex64::new(0.0, w);
        let (x, y) = (a.eval(s), b.eval(s));
        if (x - y).norm() > 1e-6 * x.norm().max(y.norm()) {
            return Err(w);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::parse;

    fn spec(design: &str) -> String {
        format!(
            r#"{{"name": "t", "vehicle": {{"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150000}},
              "designs": [{{"name": "y", {design}}}]}}"#
        )
    }

    fn error(design: &str) -> (String, String) {
        let e = parse("t.json", &spec(design)).unwrap_err();
        (e.location, e.message)
    }

    /// A Maxwell branch (damper 3000 N·s/m in series with a spring
    /// 30 kN/m) beside the spring, in either form: the network's car.
    #[test]
    fn either_form_is_the_network() {
        let network = parse(
            "t.json",
            &spec(r#""network": {"parallel": [{"spring": 50000}, {"series": [{"damper": 3000}, {"spring": 30000}]}]}"#),
        )
        .unwrap();
        // c k/(c s + k) = 30000/(s + 10)
        for form in [
            r#""spring": 50000, "admittance": {"poles": [[-10, 0]], "residues": [[30000, 0]]}"#,
            r#""spring": 50000, "admittance": {"num": [30000], "den": [1, 10]}"#,
            r#""spring": 50000, "admittance": {"degree": 1, "direct": 0, "inerter": 0, "poles": [[-10, 0]], "residues": [[30000, 0]], "num": [30000], "den": [1, 10]}"#,
        ] {
            let m = parse("t.json", &spec(form)).unwrap();
            let road = isd_tf::Road::SMITH_WANG;
            let (_, a) = m.quarter_cars().next().unwrap();
            let (_, b) = network.quarter_cars().next().unwrap();
            for measure in isd_tf::Measure::EVERY {
                let (x, y) = (
                    a.rms(measure, &road).unwrap(),
                    b.rms(measure, &road).unwrap(),
                );
                assert!((x / y - 1.0).abs() < 1e-12, "{form}: {measure}: {x} vs {y}");
            }
            assert_eq!(m.designs[0].suspension.static_stiffness(), 50000.0);
            assert!(m.designs[0].network().is_none());
        }
    }

    /// Every refusal names the field.
    #[test]
    fn refusals_name_the_field() {
        let at = "designs[0]";
        for (design, location, words) in [
            (
                r#""admittance": {"poles": [], "residues": []}"#,
                format!("{at}.spring"),
                "required",
            ),
            (
                r#""spring": 1, "damper": 2, "admittance": {"poles": [], "residues": []}"#,
                format!("{at}.damper"),
                "together with admittance",
            ),
            (
                r#""spring": 1, "admittance": {}"#,
                format!("{at}.admittance"),
                "needs poles",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[-1, 0]]}"#,
                format!("{at}.admittance.residues"),
                "required",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[-1, 2]], "residues": [[1, 0]]}"#,
                format!("{at}.admittance.poles[0]"),
                "conjugate",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[1, 0]], "residues": [[1, 0]]}"#,
                format!("{at}.admittance.poles[0]"),
                "unstable",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[0, 0]], "residues": [[1, 0]]}"#,
                format!("{at}.admittance.poles[0]"),
                "spring",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[0, 3], [0, -3]], "residues": [[-1, 0], [-1, 0]]}"#,
                format!("{at}.admittance.poles[0]"),
                "lossless",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[-1, 0]], "residues": [[1, 0], [2, 0]]}"#,
                format!("{at}.admittance.residues"),
                "one residue per pole",
            ),
            (
                r#""spring": 1, "admittance": {"direct": 1, "poles": [[-1, 0]], "residues": [[-2, 0]]}"#,
                format!("{at}.admittance"),
                "not positive-real",
            ),
            (
                r#""spring": 1, "admittance": {"direct": -1, "poles": [], "residues": []}"#,
                format!("{at}.admittance.direct"),
                "negative",
            ),
            (
                r#""spring": 1, "admittance": {"degree": 2, "poles": [[-1, 0]], "residues": [[2, 0]]}"#,
                format!("{at}.admittance.degree"),
                "degree 1",
            ),
            (
                r#""spring": 1, "admittance": {"poles": [[-1, 0]], "residues": [[2, 0]], "num": [3], "den": [1, 1]}"#,
                format!("{at}.admittance"),
                "differ",
            ),
            (
                r#""spring": 1, "admittance": {"num": [1, 0, 0], "den": [1]}"#,
                format!("{at}.admittance.num"),
                "degree 2",
            ),
            (
                r#""spring": 1, "admittance": {"num": [1], "den": [1, -1]}"#,
                format!("{at}.admittance.den"),
                "unstable",
            ),
            (
                r#""spring": 1, "admittance": {"num": [1, 1], "den": [1, 2, 1]}"#,
                format!("{at}.admittance.den"),
                "share",
            ),
            (
                r#""spring": 1, "admittance": {"num": [1], "den": [0]}"#,
                format!("{at}.admittance.den"),
                "zero denominator",
            ),
        ] {
            let (l, m) = error(design);
            assert_eq!(l, location, "{design}: {m}");
            assert!(m.contains(words), "{design}: {m}");
        }
        // beyond the polynomial routes' degree
        let poles: Vec<String> = (1..=13).map(|k| format!("[-{k}, 0]")).collect();
        let residues = vec!["[1, 0]"; 13];
        let (l, m) = error(&format!(
            r#""spring": 1, "admittance": {{"poles": [{}], "residues": [{}]}}"#,
            poles.join(","),
            residues.join(",")
        ));
        assert_eq!(l, format!("{at}.admittance"));
        assert!(m.contains("degree 13"), "{m}");
    }
}
