//! The pieces of an optimisation request that the command line and a spec's
//! `report.optimise` spell alike: weighted objectives and constraints.

use isd_tf::Measure;

/// A constraint's limit: a value, or the reference design's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// A value in the measure's SI unit.
    Value(f64),
    /// The value of the reference design (by default the design without
    /// its inerters).
    Passive,
}

/// A measure by name (`comfort`, `tyre_load`, `travel`, `comfort_iso2631`).
pub fn parse_measure(s: &str) -> Result<Measure, String> {
    s.trim()
        .parse()
        .map_err(|e: isd_tf::UnknownMeasure| e.to_string())
}

/// `MEASURE` or `MEASURE:WEIGHT,…` (a weight left out is 1): the measures
/// minimised and their weights.
pub fn parse_objective(s: &str) -> Result<Vec<(Measure, f64)>, String> {
    s.split(',')
        .map(|term| {
            let (name, weight) = term.split_once(':').unwrap_or((term, "1"));
            let w: f64 = weight
                .trim()
                .parse()
                .ok()
                .filter(|w: &f64| w.is_finite() && *w > 0.0)
                .ok_or_else(|| format!("weight {weight:?} of {name:?} is not a positive number"))?;
            Ok((parse_measure(name)?, w))
        })
        .collect()
}

/// `MEASURE<=LIMIT`: a positive value in the measure's SI unit, or
/// `passive` for the reference design's value.
pub fn parse_constraint(s: &str) -> Result<(Measure, Limit), String> {
    let (name, limit) = s.split_once("<=").ok_or_else(|| {
        format!("{s:?}: expected MEASURE<=LIMIT, e.g. tyre_load<=passive or travel<=0.01")
    })?;
    let limit = match limit.trim() {
        "passive" => Limit::Passive,
        v => Limit::Value(
            v.parse()
                .ok()
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("limit {v:?} is not a positive number or \"passive\""))?,
        ),
    };
    Ok((parse_measure(name)?, limit))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objectives_and_constraints_parse_as_on_the_command_line() {
        assert_eq!(
            parse_objective("comfort"),
            Ok(vec![(Measure::Comfort, 1.0)])
        );
        assert_eq!(
            parse_objective("comfort_iso2631:2, tyre_load:0.5"),
            Ok(vec![
                (Measure::ComfortIso2631, 2.0),
                (Measure::TyreLoad, 0.5)
            ])
        );
        assert!(
            parse_objective("comfort:0")
                .unwrap_err()
                .contains("not a positive number")
        );
        assert!(parse_objective("speed").is_err());
        assert_eq!(
            parse_constraint("travel<=0.01"),
            Ok((Measure::Travel, Limit::Value(0.01)))
        );
        assert_eq!(
            parse_constraint(" tyre_load <= passive"),
            Ok((Measure::TyreLoad, Limit::Passive))
        );
        assert!(
            parse_constraint("travel<0.01")
                .unwrap_err()
                .contains("MEASURE<=LIMIT")
        );
        assert!(
            parse_constraint("travel<=-1")
                .unwrap_err()
                .contains("not a positive number")
        );
    }
}
