//! What a report says about a paper's claims: the words beside the numbers
//! that [`isd_opt::paper`] checks.

use isd_opt::paper::{ClaimCheck, Crossing, NominalCheck, PenaltyCheck};
use serde::Serialize;

/// One claim checked, and what the numbers say.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimDoc {
    /// The numbers.
    #[serde(flatten)]
    pub check: ClaimCheck,
    /// What the numbers say.
    pub note: String,
}

impl ClaimDoc {
    /// The claim with its note.
    pub fn of(check: ClaimCheck) -> Self {
        let fmt = |m: f64| format!("{m:+.1} %");
        let paper = check.paper_percent;
        let note = match (
            check.model_percent,
            check.reproduced,
            check.reproduced_by.as_slice(),
            check.closest,
        ) {
            (Some(m), true, _, _) => format!(
                "reproduced: the model as written gives {} against the paper's {}",
                fmt(m),
                fmt(paper)
            ),
            (Some(m), false, [], Some((r, x))) => format!(
                "not reproduced by any reading: as written {}, closest {} ({}), paper {}",
                fmt(m),
                fmt(x),
                r.name(),
                fmt(paper)
            ),
            (Some(m), false, by, _) => format!(
                "not reproduced as written ({}, paper {}); reproduced by {}",
                fmt(m),
                fmt(paper),
                by.iter().map(|r| r.name()).collect::<Vec<_>>().join(", ")
            ),
            (None, ..) => "the model's step response could not be computed".into(),
        };
        Self { check, note }
    }
}

/// The paper's nominal inertance against its own ball screw, and what follows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NominalDoc {
    /// The numbers.
    #[serde(flatten)]
    pub check: NominalCheck,
    /// What follows.
    pub note: String,
}

impl NominalDoc {
    /// The check with its note.
    pub fn of(check: NominalCheck) -> Self {
        let c = &check;
        let (radius, diameter, ring) = (
            c.inertance_size_as_radius,
            c.inertance_size_as_diameter,
            c.inertance_ring_size_as_radius,
        );
        let note = format!(
            "with the stated {:.0} mm pitch and {} kg flywheel, a solid disc of radius {:.1} cm gives {radius:.1} kg \
             ({:+.0} % from the stated {} kg), a thin ring of that radius {ring:.1} kg ({:+.0} %), and a disc of \
             diameter {:.1} cm {diameter:.1} kg ({:+.1} %): {}",
            c.pitch * 1e3,
            c.flywheel_mass,
            c.flywheel_size * 100.0,
            c.off(radius),
            c.stated_inertance,
            c.off(ring),
            c.flywheel_size * 100.0,
            c.off(diameter),
            if c.within(diameter) && !c.within(radius) {
                "the stated inertance follows only if the stated radius is the diameter, and then to a few per cent"
            } else if c.consistent {
                "the stated inertance follows from the stated geometry"
            } else {
                "the stated inertance does not follow from the stated geometry under any of these readings"
            }
        );
        Self { check, note }
    }
}

/// Where one body-acceleration measure comes back to the reference value
/// along the pitch sweep, and what that means for the claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossingDoc {
    /// The numbers.
    #[serde(flatten)]
    pub crossing: Crossing,
    /// What it means for the paper's claim.
    pub note: String,
}

/// A paper's claimed pitch penalty checked by three measures, with the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchPenaltyDoc {
    /// The numbers, each crossing with its note.
    #[serde(flatten)]
    pub check: PenaltyCheck<CrossingDoc>,
    /// The verdict on the paper's claim.
    pub verdict: String,
}

impl PitchPenaltyDoc {
    /// The check with its notes and verdict, the crossings against the
    /// design named `reference`.
    pub fn of(check: PenaltyCheck, reference: &str) -> Self {
        let (below, above) = (check.claimed_below_at_pitch, check.claimed_above_at_pitch);
        let (hi, lo) = (mm(below), mm(above));
        let check = check.map(|crossing| {
            let note = match crossing.crossing_inertance.zip(crossing.crossing_pitch) {
                Some((b, p)) => {
                    let place = if p > below {
                        format!(
                            "above {hi} mm: the measure is already above the {reference} value at the paper's {hi} mm"
                        )
                    } else if p > above {
                        format!("between {hi} and {lo} mm, where the paper places the penalty")
                    } else {
                        format!("below {lo} mm: the measure is still below the {reference} value at {lo} mm")
                    };
                    format!(
                        "returns to the {reference} value at b = {b:.2} kg, pitch {:.2} mm, {place}",
                        p * 1e3
                    )
                }
                None => format!("never returns to the {reference} value for any positive inertance"),
            };
            CrossingDoc { crossing, note }
        });
        let measures = check.measures();
        let agree: Vec<&str> = measures
            .iter()
            .filter(|(_, c)| {
                c.crossing
                    .crossing_pitch
                    .is_some_and(|p| p < below && p > above)
            })
            .map(|(n, _)| *n)
            .collect();
        let parts: Vec<String> = measures
            .iter()
            .map(|(n, c)| match c.crossing.crossing_pitch {
                Some(p) => format!("{n} crosses at {:.2} mm", p * 1e3),
                None => format!("{n} never crosses"),
            })
            .collect();
        let said = format!(
            "The paper's claim (acceleration below {reference} down to {hi} mm, above it at {lo} mm)"
        );
        let head = if agree.is_empty() {
            format!("{said} holds under none of the three measures")
        } else {
            format!("{said} holds under {}", agree.join(" and "))
        };
        let verdict = format!("{head}: {}.", parts.join("; "));
        Self { check, verdict }
    }
}

/// A pitch in millimetres for text: `20`, `12.5`.
fn mm(pitch: f64) -> String {
    crate::num(
        format!("{:.6e}", pitch * 1e3)
            .parse()
            .unwrap_or(pitch * 1e3),
    )
}
