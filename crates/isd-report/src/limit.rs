//! `isd limit`: the passive limit at each static stiffness, its admittance
//! and certificate, against the best spring–damper and the spec's designs.

use crate::number;
use isd_opt::Objective;
use isd_opt::limit::{LimitLevel, Verified};
use isd_tf::Measure;
use serde::Serialize;

/// A rational admittance in pole–residue form:
/// `Y(s) = direct + inerter·s + Σ residue/(s − pole)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdmittanceDoc {
    /// Its degree: the order of the realisation.
    pub degree: usize,
    /// `Y(∞)` without the inerter (N·s/m).
    pub direct: f64,
    /// The coefficient of `s` (kg): 0, the limit's admittance is proper.
    pub inerter: f64,
    /// Poles `[re, im]` (1/s), conjugate pairs both listed.
    pub poles: Vec<[f64; 2]>,
    /// Residues `[re, im]` (N/m), matching `poles`.
    pub residues: Vec<[f64; 2]>,
    /// Numerator in descending powers of `s` where the degree is at most 8.
    pub num: Option<Vec<f64>>,
    /// Denominator likewise.
    pub den: Option<Vec<f64>>,
}

/// The reduced admittance and what it achieves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReducedDoc {
    /// The admittance.
    #[serde(flatten)]
    pub admittance: AdmittanceDoc,
    /// Its objective on the car (closed loop).
    pub value: f64,
    /// `100·(spring–damper − value)/(spring–damper − limit)`.
    pub captured_percent: Option<f64>,
    /// Whether it meets every constraint.
    pub meets_constraints: bool,
    /// Its measures.
    pub measures: MeasuresDoc,
    /// Its certificate.
    pub certificate: CertificateDoc,
}

/// Why the admittance is positive-real.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CertificateDoc {
    /// The largest real part of a pole (1/s): negative, stable.
    pub largest_pole_real: f64,
    /// Frequencies where `Re Y(jω) = 0` by the Hamiltonian test: 0.
    pub crossings: usize,
    /// The least `Re Y(jω)` of the programme's solution before the added
    /// damper (N·s/m).
    pub least_real_part: f64,
    /// The damper added in parallel so that the test holds strictly (N·s/m).
    pub added_damper: f64,
}

/// The four measures of the car with the limit's admittance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuresDoc {
    /// r.m.s. body acceleration (m/s²).
    pub comfort: Option<f64>,
    /// r.m.s. dynamic tyre load (N).
    pub tyre_load: Option<f64>,
    /// r.m.s. suspension travel (m).
    pub travel: Option<f64>,
    /// r.m.s. ISO 2631-1 weighted body acceleration (m/s²).
    pub comfort_iso2631: Option<f64>,
}

/// A design set against the limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitDesignDoc {
    /// Its name.
    pub name: String,
    /// Its objective.
    pub value: Option<f64>,
    /// `100·(spring–damper − value)/(spring–damper − limit)`: the share of
    /// the possible improvement it captures.
    pub captured_percent: Option<f64>,
    /// The constrained measures it exceeds.
    pub breaks: Vec<&'static str>,
}

/// The best spring–damper at a static stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassiveDoc {
    /// Its certified value.
    pub value: f64,
    /// Its damper (N·s/m).
    pub damper: f64,
}

/// How the value fell as the basis grew.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvergenceDoc {
    /// Functions in the basis.
    pub basis: usize,
    /// The programme's value with it.
    pub value: f64,
}

/// One static stiffness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitPointDoc {
    /// The static stiffness (N/m).
    pub static_stiffness: f64,
    /// The limit: the objective of the admittance below on the car
    /// (closed loop), an achievable value.
    pub value: Option<f64>,
    /// What no passive suspension beats (the dual bound); `null` where it
    /// could not be formed, with a warning.
    pub lower_bound: Option<f64>,
    /// `(value − lower_bound)/value`.
    pub gap: Option<f64>,
    /// The estimated discretisation error of the dual bound, already
    /// subtracted from `lower_bound` (same unit).
    pub lower_bound_error: Option<f64>,
    /// On a frontier: the second measure, its level and its value.
    pub frontier: Option<FrontierDoc>,
    /// The admittance in parallel with the static spring.
    pub admittance: Option<AdmittanceDoc>,
    /// The admittance reduced to a low degree (`--degree`) by balanced
    /// truncation, proven positive-real in turn.
    pub reduced: Option<ReducedDoc>,
    /// The admittance's Hankel singular values, largest first: how many
    /// states matter.
    pub hankel: Vec<f64>,
    /// The car's measures with it.
    pub measures: Option<MeasuresDoc>,
    /// The proof that it is positive-real.
    pub certificate: Option<CertificateDoc>,
    /// The programme's value per basis size.
    pub convergence: Vec<ConvergenceDoc>,
    /// The best spring–damper.
    pub passive: Option<PassiveDoc>,
    /// `100·(spring–damper − limit)/spring–damper`.
    pub improvement_percent: Option<f64>,
    /// The spec's designs with this static stiffness.
    pub designs: Vec<LimitDesignDoc>,
    /// Why there is no limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The `isd limit --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassiveLimitDoc {
    /// The spec's name.
    pub spec: String,
    /// The objective: a measure, or `w*measure+…`.
    pub objective: String,
    /// Its unit (`1` for a weighted sum: dimensionless).
    pub unit: &'static str,
    /// One per static stiffness, or per point of the frontier.
    pub points: Vec<LimitPointDoc>,
    /// The frontier's two measures (`--objectives`): the first minimised
    /// with the second held; `null` otherwise.
    pub objectives: Option<[&'static str; 2]>,
    /// What the numbers rest on, and what is missing.
    pub warnings: Vec<String>,
}

/// Where a point of the frontier is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontierDoc {
    /// The second measure.
    pub measure: &'static str,
    /// The level it is held to (`null` at the end where it is free).
    pub bound: Option<f64>,
    /// Its value at the point (the limit's admittance, closed loop).
    pub value: Option<f64>,
}

fn admittance(v: &Verified) -> AdmittanceDoc {
    let pair = |z: &num_complex::Complex64| [z.re, z.im];
    let y = &v.pole_residue;
    let descending = |p: &isd_tf::Poly| p.coeffs().iter().rev().copied().collect::<Vec<f64>>();
    // monic denominator
    let (num, den) = match y.admittance() {
        Ok(a) if y.degree() <= 8 => {
            let lead = a.den.coeff(a.den.degree().unwrap_or(0));
            let unit = |p: &isd_tf::Poly| descending(&p.scale(&(1.0 / lead)));
            (Some(unit(&a.num)), Some(unit(&a.den)))
        }
        _ => (None, None),
    };
    AdmittanceDoc {
        degree: y.degree(),
        direct: y.direct,
        inerter: y.inerter,
        poles: y.poles.iter().map(pair).collect(),
        residues: y.residues.iter().map(pair).collect(),
        num,
        den,
    }
}

fn measures(v: &Verified) -> MeasuresDoc {
    MeasuresDoc {
        comfort: v.measures[Measure::Comfort.index()],
        tyre_load: v.measures[Measure::TyreLoad.index()],
        travel: v.measures[Measure::Travel.index()],
        comfort_iso2631: v.measures[Measure::ComfortIso2631.index()],
    }
}

fn certificate(v: &Verified) -> CertificateDoc {
    let c = &v.certificate;
    CertificateDoc {
        largest_pole_real: c.largest_pole_real,
        crossings: c.crossings,
        least_real_part: c.least_real_part,
        added_damper: c.added_damper,
    }
}

fn point(level: &LimitLevel, warnings: &mut Vec<String>) -> LimitPointDoc {
    let ks = level.static_stiffness;
    let passive = level.passive.as_ref().ok().map(|o| PassiveDoc {
        value: o.value,
        damper: o.design.elements()[isd_tf::ParallelIsd::DAMPER].1,
    });
    if let Err(e) = &level.passive {
        warnings.push(format!(
            "no spring–damper reference at {} N/m within --dampers: {e}",
            crate::num(ks)
        ));
    }
    if let Err(e) = &level.limit {
        warnings.push(format!("no limit at {} N/m: {e}", crate::num(ks)));
    }
    if level.passive_at_bound {
        warnings.push(format!(
            "at {} N/m the best spring–damper's damper is at an end of --dampers: the limit starts from it, \
             and a wider interval may give a better start and a lower limit",
            crate::num(ks)
        ));
    }
    let limit_value = level.limit.as_ref().ok().map(|l| l.value);
    for d in &level.designs {
        match &d.value {
            Err(e) => warnings.push(format!("{} has no value at {} N/m: {e}", d.name, crate::num(ks))),
            Ok(v) if d.same_vehicle && d.breaks.is_empty() && limit_value.is_some_and(|l| *v < l) => {
                warnings.push(format!(
                    "{} ({v:.6}) is below the limit's value at {} N/m: the programme did not converge here, \
                     and the limit is at most {v:.6}",
                    d.name,
                    crate::num(ks)
                ))
            }
            Ok(_) => {}
        }
        if !d.same_vehicle {
            warnings.push(format!(
                "{} is on another car (its flywheel's mass carried by the body or the wheel): no share of this \
                 car's limit",
                d.name
            ));
        }
        if !d.breaks.is_empty() {
            let names: Vec<&str> = d.breaks.iter().map(|m| m.name()).collect();
            warnings.push(format!(
                "{} breaks the constraint on {}: no share of a limit that meets it",
                d.name,
                names.join(", ")
            ));
        }
    }
    let limit = level.limit.as_ref().ok();
    let value = limit.map(|l| l.value);
    let share = |v: f64| match (passive.as_ref(), value) {
        (Some(p), Some(l)) if p.value > l => Some(100.0 * (p.value - v) / (p.value - l)),
        _ => None,
    };
    // where the level is, on a frontier
    let at = match level.frontier {
        Some((m, Some(b))) => format!(
            "at {} N/m, {} <= {}",
            crate::num(ks),
            m.name(),
            crate::num(b)
        ),
        _ => format!("at {} N/m", crate::num(ks)),
    };
    if let Some(l) = limit {
        if !l.design.holds {
            warnings.push(format!(
                "{at} the limit's admittance, as verified (with its added damper), exceeds a constraint by more \
                 than 10⁻⁹ of it: the programme holds them on its own quadratic, and the verified measure differs"
            ));
        }
        if l.reduced_is_better {
            warnings.push(format!(
                "at {} N/m the reduced admittance did better than the programme's (which had not converged): \
                 the limit given is the reduced one's",
                crate::num(ks)
            ));
        }
        if let Ok(r) = &l.reduced {
            if !r.holds {
                warnings.push(format!(
                    "at {} N/m the reduced admittance breaks a constraint: no share",
                    crate::num(ks)
                ));
            }
            if r.certificate.added_damper > 0.0 {
                warnings.push(format!(
                    "at {} N/m the reduced admittance needed a damper of {:.3e} N·s/m in parallel to be \
                     positive-real (its value includes it)",
                    crate::num(ks),
                    r.certificate.added_damper
                ));
            }
        }
        if let Err(e) = &l.reduced {
            warnings.push(format!(
                "at {} N/m no reduced admittance: {e}",
                crate::num(ks)
            ));
        }
        if l.design.certificate.added_damper > 0.0 {
            warnings.push(format!(
                "at {} N/m the programme's solution had Re Y₂ down to {:.3e} N·s/m between its samples: a damper \
                 of {:.3e} N·s/m is added in parallel so that it is positive-real (its value includes it)",
                crate::num(ks),
                l.design.certificate.least_real_part,
                l.design.certificate.added_damper
            ));
        }
        if let [.., (_, a), (n, b)] = l.convergence.as_slice()
            && a - b > 1e-4 * a.abs()
        {
            warnings.push(format!(
                "at {} N/m the value still fell by {:.2} % at the last doubling of the basis (to {n} functions): \
                 the limit is lower than this value by about as much again; raise --basis",
                crate::num(ks),
                100.0 * (a - b) / a
            ));
        }
    }
    let bound = limit.and_then(|l| l.lower_bound);
    if limit.is_some() && bound.is_none() {
        warnings.push(format!(
            "{at} lower_bound is null: the dual bound could not be formed to a useful accuracy (its spectral \
             factor, its multipliers, or a discretisation error above 1 % of it); `value` is achieved by the \
             admittance given, so the limit lies at or below it"
        ));
    }
    let designs = level
        .designs
        .iter()
        .map(|d| LimitDesignDoc {
            name: d.name.clone(),
            value: d.value.ok(),
            captured_percent: d
                .value
                .ok()
                .filter(|_| d.same_vehicle && d.breaks.is_empty())
                .and_then(share),
            breaks: d.breaks.iter().map(|m| m.name()).collect(),
        })
        .collect();
    LimitPointDoc {
        static_stiffness: ks,
        value,
        lower_bound: bound.map(|b| b.value),
        gap: bound
            .zip(value)
            .filter(|(_, v)| *v > 0.0)
            .map(|(b, v)| (v - b.value) / v),
        lower_bound_error: bound.map(|b| b.error),
        frontier: level.frontier.map(|(m, bound)| FrontierDoc {
            measure: m.name(),
            bound,
            value: limit.and_then(|l| l.design.measures[m.index()]),
        }),
        admittance: limit.map(|l| admittance(&l.design)),
        reduced: limit
            .and_then(|l| l.reduced.as_ref().ok())
            .map(|r| ReducedDoc {
                admittance: admittance(r),
                value: r.value,
                captured_percent: Some(r.value).filter(|_| r.holds).and_then(share),
                meets_constraints: r.holds,
                measures: measures(r),
                certificate: certificate(r),
            }),
        hankel: limit.map(|l| l.hankel.clone()).unwrap_or_default(),
        measures: limit.map(|l| measures(&l.design)),
        certificate: limit.map(|l| certificate(&l.design)),
        convergence: limit
            .map(|l| {
                l.convergence
                    .iter()
                    .map(|&(basis, value)| ConvergenceDoc { basis, value })
                    .collect()
            })
            .unwrap_or_default(),
        improvement_percent: match (passive.as_ref(), value) {
            (Some(p), Some(l)) if p.value > 0.0 => Some(100.0 * (p.value - l) / p.value),
            _ => None,
        },
        passive,
        designs,
        error: level.limit.as_ref().err().map(|e| e.to_string()),
    }
}

/// The document of `levels`.
pub fn limit(spec: &str, levels: &[LimitLevel]) -> PassiveLimitDoc {
    let mut warnings = Vec::new();
    let points = levels.iter().map(|l| point(l, &mut warnings)).collect();
    // a frontier repeats a design's warnings at every point: once each
    let mut seen = std::collections::HashSet::new();
    warnings.retain(|w| seen.insert(w.clone()));
    let objective = levels.first().map(|l| &l.objective);
    let (name, unit) = match objective {
        Some(Objective::Measure(m)) => (m.name().to_string(), m.unit()),
        Some(o) => (o.name(), "1"),
        None => (String::new(), "1"),
    };
    let objectives = levels.first().and_then(|l| {
        let second = l.frontier?.0;
        match &l.objective {
            Objective::Measure(m) => Some([m.name(), second.name()]),
            _ => None,
        }
    });
    if let (Some([first, second]), 1) = (objectives, levels.len()) {
        warnings.push(format!(
            "the frontier has one point, {first}'s own limit: {second}'s limit could not be found (travel alone has \
             none: it falls towards 0 with an ever stiffer damper), or is no lower than its value there, or \
             {first}'s limit failed"
        ));
    }
    PassiveLimitDoc {
        spec: spec.to_string(),
        objective: name,
        unit,
        points,
        objectives,
        warnings,
    }
}

impl PassiveLimitDoc {
    /// A table per static stiffness, then the warnings.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{}: passive limit of {} ({}): the best of any spring–damper–inerter network in parallel with the \
             static spring\n",
            self.spec, self.objective, self.unit
        );
        if let Some([first, second]) = self.objectives {
            let f = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.6}"));
            s += &format!(
                "\npassive frontier: {first} with {second} held\n{:>14} {:>12} {:>12} {:>12}\n",
                format!("{second} <="),
                first,
                "lower bound",
                second
            );
            for p in &self.points {
                let fr = p.frontier.as_ref();
                s += &format!(
                    "{:>14} {:>12} {:>12} {:>12}\n",
                    fr.and_then(|f| f.bound)
                        .map_or("free".into(), |b| format!("{b:.6}")),
                    f(p.value),
                    f(p.lower_bound),
                    f(fr.and_then(|f| f.value))
                );
            }
        }
        for p in &self.points {
            s += &format!(
                "\nstatic stiffness {} N/m{}\n",
                crate::num(p.static_stiffness),
                p.frontier
                    .as_ref()
                    .map_or(String::new(), |f| match f.bound {
                        Some(b) => format!(", {} <= {}", f.measure, crate::num(b)),
                        None => format!(", {} free", f.measure),
                    })
            );
            if let Some(e) = &p.error {
                s += &format!("  no limit: {e}\n");
            }
            s += &format!("{:<28} {:>12} {:>10}\n", "", self.objective, "captured");
            if let Some(b) = &p.passive {
                s += &format!(
                    "{:<28} {:>12.6} {:>10}  damper {:.3} N·s/m\n",
                    "best spring–damper", b.value, "0 %", b.damper
                );
            }
            for d in &p.designs {
                let v = d.value.map_or("-".into(), |v| format!("{v:.6}"));
                let c = d
                    .captured_percent
                    .map_or("-".into(), |c| format!("{c:.1} %"));
                s += &format!("{:<28} {v:>12} {c:>10}\n", crate::printable(&d.name));
            }
            if let (Some(v), Some(a)) = (p.value, &p.admittance) {
                let better = p.improvement_percent.map_or(String::new(), |i| {
                    format!("  {i:.2} % below the spring–damper")
                });
                s += &format!(
                    "{:<28} {v:>12.6} {:>10}{better}\n",
                    "passive limit", "100 %"
                );
                if let (Some(b), Some(g)) = (p.lower_bound, p.gap) {
                    s += &format!(
                        "{:<28} {b:>12.6} {:>10}  gap {:.2} %: no passive suspension does better (the dual bound)\n",
                        "lower bound",
                        "",
                        100.0 * g
                    );
                }
                s += &format!(
                    "  admittance of degree {} (direct {} N·s/m), positive-real: poles to {:.3e} 1/s, no crossing of Re Y = 0\n",
                    a.degree,
                    crate::fixed(a.direct, 3),
                    p.certificate
                        .as_ref()
                        .map_or(f64::NAN, |c| c.largest_pole_real)
                );
                if let Some(m) = &p.measures {
                    let f = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.6}"));
                    s += &format!(
                        "  its measures: comfort {} m/s², tyre_load {} N, travel {} m, comfort_iso2631 {} m/s²\n",
                        f(m.comfort),
                        f(m.tyre_load),
                        f(m.travel),
                        f(m.comfort_iso2631)
                    );
                }
                let conv: Vec<String> = p
                    .convergence
                    .iter()
                    .map(|c| format!("{}: {:.6}", c.basis, c.value))
                    .collect();
                s += &format!("  by basis size: {}\n", conv.join(", "));
                if let Some(r) = &p.reduced {
                    let c = r
                        .captured_percent
                        .map_or("-".into(), |c| format!("{c:.1} %"));
                    s += &format!(
                        "{:<28} {:>12.6} {c:>10}  balanced truncation, positive-real\n",
                        format!("reduced to degree {}", r.admittance.degree),
                        r.value
                    );
                }
            }
        }
        for w in &self.warnings {
            s += &format!("\nwarning: {w}\n");
        }
        s
    }

    /// One row per static stiffness and entry (the limit, the best
    /// spring–damper, each design):
    /// `static_stiffness,entry,value,lower_bound,captured_percent`, and on a
    /// frontier `frontier_measure,frontier_bound`.
    pub fn to_csv(&self) -> String {
        // a frontier's rows say its point: the measure held and its level
        let frontier = self.objectives.is_some();
        let mut s = String::from("static_stiffness,entry,value,lower_bound,captured_percent");
        s += if frontier {
            ",frontier_measure,frontier_bound\n"
        } else {
            "\n"
        };
        for p in &self.points {
            let mut row =
                |ks: f64, entry: &str, v: Option<f64>, lb: Option<f64>, c: Option<f64>| {
                    number::csv(&mut s, Some(ks));
                    s.push(',');
                    number::csv_text(&mut s, entry);
                    for x in [v, lb, c] {
                        s.push(',');
                        number::csv(&mut s, x);
                    }
                    if let (true, Some(f)) = (frontier, &p.frontier) {
                        s.push(',');
                        number::csv_text(&mut s, f.measure);
                        s.push(',');
                        number::csv(&mut s, f.bound);
                    }
                    s.push('\n');
                };
            row(
                p.static_stiffness,
                "passive limit",
                p.value,
                p.lower_bound,
                p.value.map(|_| 100.0),
            );
            if let Some(r) = &p.reduced {
                let entry = format!("reduced to degree {}", r.admittance.degree);
                row(
                    p.static_stiffness,
                    &entry,
                    Some(r.value),
                    None,
                    r.captured_percent,
                );
            }
            if let Some(b) = &p.passive {
                row(
                    p.static_stiffness,
                    "best spring-damper",
                    Some(b.value),
                    None,
                    Some(0.0),
                );
            }
            for d in &p.designs {
                row(
                    p.static_stiffness,
                    &d.name,
                    d.value,
                    None,
                    d.captured_percent,
                );
            }
        }
        s
    }
}
