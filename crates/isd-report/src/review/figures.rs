//! The report's figures: what each plots, sampled from the analysis, drawn
//! by [`crate::plots`].

use super::*;

/// One curve per design, in the figure's colours: the reference (when
/// drawn) in grey and the design under review in blue where there are two,
/// the palette where there are more.
pub(super) fn series<'a>(
    curves: &'a [(&'a str, Curve)],
    reference: Option<usize>,
) -> Vec<Series<'a>> {
    let two = curves.len() == 2 && reference == Some(0);
    curves
        .iter()
        .enumerate()
        .map(|(k, (label, points))| Series {
            label,
            color: match (Some(k) == reference, two) {
                (true, _) => plots::REFERENCE,
                (false, true) => plots::DESIGN,
                (false, false) => plots::palette(k - usize::from(reference.is_some_and(|r| r < k))),
            },
            points,
        })
        .collect()
}

/// The report's frequencies: 0.1 to 100 Hz, 241 points log-spaced.
pub(super) fn frequencies() -> Vec<f64> {
    (0..241)
        .map(|i| 0.1 * 1000f64.powf(i as f64 / 240.0))
        .collect()
}

/// The outputs of the Bode figures.
pub(super) const BODE_OUTPUTS: [Output; 3] = [
    Output::BodyAcceleration,
    Output::SuspensionTravel,
    Output::TyreLoad,
];

/// The outputs of the step figures.
pub(super) const STEP_OUTPUTS: [Output; 4] = isd_tf::PEAK_OUTPUTS;

/// A design's body and wheel-hop modes as vertical markers in `color`,
/// labelled with the design's name `who`.
pub(super) fn mode_markers(
    who: &str,
    modes: Option<&ModesDoc>,
    color: plotters::style::RGBColor,
) -> Vec<Marker> {
    modes
        .map(|m| {
            [("body", &m.body), ("wheel hop", &m.wheel_hop)]
                .map(|(name, mode)| Marker {
                    x: mode.frequency_hz,
                    label: format!("{who}: {name} {:.2} Hz", mode.frequency_hz),
                    color,
                })
                .to_vec()
        })
        .unwrap_or_default()
}

/// Bode figure of `cars` (name, quarter car): per output of
/// [`BODE_OUTPUTS`] its magnitude and, with `phase`, its continuous phase.
pub(super) fn bode_figure(
    title: &str,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
    markers: &[Marker],
    phase: bool,
) -> Result<plots::Figure, String> {
    let f = frequencies();
    // curves[output][0 magnitude, 1 phase][design]
    let curves: Vec<[Vec<(&str, Curve)>; 2]> = BODE_OUTPUTS
        .iter()
        .map(|&o| {
            let (mut m, mut p) = (Vec::new(), Vec::new());
            for (name, car) in cars {
                let points = car.tf(o).bode(&f);
                m.push((
                    *name,
                    f.iter()
                        .zip(&points)
                        .map(|(&x, b)| (x, b.magnitude_db))
                        .collect(),
                ));
                p.push((
                    *name,
                    f.iter()
                        .zip(&points)
                        .map(|(&x, b)| (x, b.phase_deg))
                        .collect(),
                ));
            }
            [m, p]
        })
        .collect();
    let units: Vec<String> = BODE_OUTPUTS
        .iter()
        .map(|o| format!("dB ({} per m)", o.unit()))
        .collect();
    let titles: Vec<[String; 2]> = BODE_OUTPUTS
        .iter()
        .map(|o| {
            [
                format!("{}: magnitude", o.label()),
                format!("{}: phase", o.label()),
            ]
        })
        .collect();
    let kinds = if phase { 2 } else { 1 };
    let mut panels = Vec::new();
    for k in 0..BODE_OUTPUTS.len() {
        for j in 0..kinds {
            panels.push(Panel {
                title: &titles[k][j],
                x_label: "frequency (Hz)",
                y_label: if j == 0 { &units[k] } else { "degrees" },
                log_x: true,
                series: series(&curves[k][j], reference),
                markers: markers.to_vec(),
                points: None,
            });
        }
    }
    plots::figure(title, BODE_OUTPUTS.len(), kinds, &panels)
}

/// The response spectra on the spec's road, in dB re one unit²/Hz: body
/// acceleration, its ISO 2631-1 weighting, suspension travel and tyre load.
pub(super) fn psd_figure(
    title: &str,
    road: &isd_tf::Road,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
) -> Result<plots::Figure, String> {
    let f = frequencies();
    let spectrum = |car: &QuarterCar, m: Option<Measure>, o: Output| -> Curve {
        let tf = match m {
            Some(m) => car.measure_tf(m),
            None => car.velocity_tf(o),
        };
        f.iter()
            .map(|&x| {
                let s = road.velocity_density() * tf.eval_jw(std::f64::consts::TAU * x).norm_sqr();
                (x, 10.0 * s.log10())
            })
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let spectra = [
        (
            Output::BodyAcceleration.label(),
            None,
            Output::BodyAcceleration,
        ),
        (
            "ISO 2631-1 Wk-weighted body acceleration",
            Some(Measure::ComfortIso2631),
            Output::BodyAcceleration,
        ),
        (
            Output::SuspensionTravel.label(),
            None,
            Output::SuspensionTravel,
        ),
        (Output::TyreLoad.label(), None, Output::TyreLoad),
    ];
    let units: Vec<String> = spectra
        .iter()
        .map(|(_, _, o)| format!("dB re 1 {}", o.density_unit()))
        .collect();
    let curves: Vec<Vec<(&str, Curve)>> = spectra
        .iter()
        .map(|&(_, m, o)| {
            cars.iter()
                .map(|(n, car)| (*n, spectrum(car, m, o)))
                .collect()
        })
        .collect();
    let panels: Vec<Panel> = spectra
        .iter()
        .zip(&curves)
        .zip(&units)
        .map(|(((t, _, _), c), y)| Panel {
            title: t,
            x_label: "frequency (Hz)",
            y_label: y,
            log_x: true,
            series: series(c, reference),
            markers: Vec::new(),
            points: None,
        })
        .collect();
    plots::figure(title, 2, 2, &panels)
}

/// The step response of `cars` (name, quarter car), each of
/// [`STEP_OUTPUTS`] at 401 times over the window.
pub(super) fn step_figure(
    title: &str,
    cars: &[(&str, &QuarterCar)],
    reference: Option<usize>,
    step: &StepInput,
) -> Result<plots::Figure, String> {
    let n = 400;
    // curves[output][design]
    let mut curves: Vec<Vec<(&str, Curve)>> = vec![Vec::new(); STEP_OUTPUTS.len()];
    for (name, car) in cars {
        let r = car
            .step_response(&STEP_OUTPUTS, step)
            .map_err(|e| e.to_string())?;
        let mut y = [0.0; STEP_OUTPUTS.len()];
        for c in curves.iter_mut() {
            c.push((*name, Vec::with_capacity(n + 1)));
        }
        for i in 0..=n {
            let t = step.duration * i as f64 / n as f64;
            r.eval_into(t, &mut y);
            for (c, &v) in curves.iter_mut().zip(&y) {
                if let Some(last) = c.last_mut() {
                    last.1.push((t, v));
                }
            }
        }
    }
    let panels: Vec<Panel> = STEP_OUTPUTS
        .iter()
        .zip(&curves)
        .map(|(o, c)| Panel {
            title: o.label(),
            x_label: "time (s)",
            y_label: o.unit(),
            log_x: false,
            series: series(c, reference),
            markers: Vec::new(),
            points: None,
        })
        .collect();
    plots::figure(title, 2, 2, &panels)
}

/// The paper's points of one quantity along a sweep: `(x, paper %)`.
pub(super) fn paper_points(
    claims: &[ClaimDoc],
    quantity: Output,
    x_of: &dyn Fn(&str) -> Option<f64>,
) -> Vec<(f64, f64)> {
    claims
        .iter()
        .filter(|c| c.check.quantity == quantity)
        .filter_map(|c| x_of(&c.check.design).map(|x| (x, c.check.paper_percent)))
        .collect()
}

/// The two panels of a sweep figure (body displacement; body acceleration
/// by three measures), with the paper's points of the designs `x_of` places.
pub(super) fn sweep_panels<'a>(
    x_label: &'a str,
    y_label: &'a str,
    curves: &'a SweepCurves,
    claims: &[ClaimDoc],
    x_of: &dyn Fn(&str) -> Option<f64>,
    markers: Vec<Marker>,
) -> Vec<Panel<'a>> {
    vec![
        Panel {
            title: "sprung displacement (step peak)",
            x_label,
            y_label,
            log_x: false,
            series: vec![Series {
                label: "model: peak",
                color: plots::DESIGN,
                points: &curves.displacement_peak,
            }],
            markers: Vec::new(),
            points: Some((
                "paper",
                paper_points(claims, Output::SprungDisplacement, x_of),
            )),
        },
        Panel {
            title: "sprung (body) acceleration",
            x_label,
            y_label,
            log_x: false,
            series: vec![
                Series {
                    label: "model: step peak",
                    color: plots::DESIGN,
                    points: &curves.acceleration_peak,
                },
                Series {
                    label: "model: step energy after 0+",
                    color: plots::OTHERS[0],
                    points: &curves.acceleration_energy,
                },
                Series {
                    label: "model: ISO 2631 Wk r.m.s.",
                    color: plots::OTHERS[1],
                    points: &curves.comfort_iso2631,
                },
            ],
            markers,
            points: Some((
                "paper",
                paper_points(claims, Output::BodyAcceleration, x_of),
            )),
        },
    ]
}

/// Each layout's improvement over the best spring–damper against static
/// stiffness (kN/m).
pub(super) fn layouts_figure(doc: &crate::LayoutsDoc) -> Result<plots::Figure, String> {
    let names: Vec<&str> = doc
        .levels
        .first()
        .map(|l| l.layouts.iter().map(|d| d.design.as_str()).collect())
        .unwrap_or_default();
    let curves: Vec<Curve> = (0..names.len())
        .map(|k| {
            doc.levels
                .iter()
                .filter_map(|l| {
                    l.layouts[k]
                        .improvement_percent
                        .map(|p| (l.static_stiffness / 1e3, p))
                })
                .collect()
        })
        .collect();
    let series = names
        .iter()
        .zip(&curves)
        .enumerate()
        .map(|(k, (name, points))| plots::Series {
            label: name,
            color: plots::palette(k),
            points,
        })
        .collect();
    let panel = plots::Panel {
        title: "improvement over the best spring–damper",
        x_label: "static stiffness (kN/m)",
        y_label: "improvement (%)",
        log_x: false,
        series,
        markers: Vec::new(),
        points: None,
    };
    plots::figure(
        &format!(
            "{}: {} of each layout at equal static stiffness",
            doc.spec, doc.objective
        ),
        1,
        1,
        &[panel],
    )
}

/// The limit, its lower bound and the best spring–damper against static
/// stiffness, with each layout's certified optimum above them where the
/// layouts were compared for the same objective: Smith & Wang's comparison
/// with its floor drawn in.
pub(super) fn limit_figure(
    doc: &crate::PassiveLimitDoc,
    layouts: Option<&crate::LayoutsDoc>,
) -> Result<plots::Figure, String> {
    let along = |f: &dyn Fn(&crate::LimitPointDoc) -> Option<f64>| -> Vec<(f64, f64)> {
        doc.points
            .iter()
            .filter_map(|p| f(p).map(|v| (p.static_stiffness / 1e3, v)))
            .collect()
    };
    let passive = along(&|p| p.passive.as_ref().map(|x| x.value));
    let limit = along(&|p| p.value);
    let bound = along(&|p| p.lower_bound);
    let same = layouts.filter(|l| l.objective == doc.objective);
    let names: Vec<&str> = same
        .and_then(|l| l.levels.first())
        .map(|l| l.layouts.iter().map(|d| d.design.as_str()).collect())
        .unwrap_or_default();
    let curves: Vec<Vec<(f64, f64)>> = (0..names.len())
        .map(|k| {
            same.map(|l| {
                l.levels
                    .iter()
                    .filter_map(|x| x.layouts[k].value.map(|v| (x.static_stiffness / 1e3, v)))
                    .collect()
            })
            .unwrap_or_default()
        })
        .collect();
    let mut series: Vec<plots::Series> = names
        .iter()
        .zip(&curves)
        .enumerate()
        .map(|(k, (name, points))| plots::Series {
            label: name,
            color: plots::palette(k + 3),
            points,
        })
        .collect();
    series.extend([
        plots::Series {
            label: "best spring–damper",
            color: plots::palette(0),
            points: &passive,
        },
        plots::Series {
            label: "passive limit (achieved)",
            color: plots::palette(1),
            points: &limit,
        },
        plots::Series {
            label: "lower bound (no passive suspension below)",
            color: plots::palette(2),
            points: &bound,
        },
    ]);
    let y_label = format!("{} ({})", doc.objective, doc.unit);
    let panel = plots::Panel {
        title: "the passive limit",
        x_label: "static stiffness (kN/m)",
        y_label: &y_label,
        log_x: false,
        series,
        markers: Vec::new(),
        points: None,
    };
    plots::figure(
        &format!("{}: the passive limit of {}", doc.spec, doc.objective),
        1,
        1,
        &[panel],
    )
}

/// The limit's admittance `Y₂(jω)` at each static stiffness, magnitude
/// (dB re 1 N·s/m) and phase: what a network realising it must do.
pub(super) fn limit_admittance_figure(
    doc: &crate::PassiveLimitDoc,
) -> Result<plots::Figure, String> {
    let f = frequencies();
    let complex = |z: &[f64; 2]| num_complex::Complex64::new(z[0], z[1]);
    let (mut magnitude, mut phase) = (Vec::new(), Vec::new());
    let labels: Vec<String> = doc
        .points
        .iter()
        .map(|p| format!("{} kN/m", crate::num(p.static_stiffness / 1e3)))
        .collect();
    for (p, label) in doc.points.iter().zip(&labels) {
        let Some(a) = &p.admittance else { continue };
        let y = isd_tf::PoleResidue {
            direct: a.direct,
            inerter: a.inerter,
            poles: a.poles.iter().map(complex).collect(),
            residues: a.residues.iter().map(complex).collect(),
        };
        let values: Vec<num_complex::Complex64> = f
            .iter()
            .map(|&x| {
                y.eval(num_complex::Complex64::new(
                    0.0,
                    2.0 * std::f64::consts::PI * x,
                ))
            })
            .collect();
        magnitude.push((
            label.as_str(),
            f.iter()
                .zip(&values)
                .map(|(&x, v)| (x, 20.0 * v.norm().log10()))
                .collect(),
        ));
        phase.push((
            label.as_str(),
            f.iter()
                .zip(&values)
                .map(|(&x, v)| (x, v.arg().to_degrees()))
                .collect(),
        ));
    }
    let panels = [
        Panel {
            title: "limit admittance: magnitude",
            x_label: "frequency (Hz)",
            y_label: "dB re 1 N·s/m",
            log_x: true,
            series: series(&magnitude, None),
            markers: Vec::new(),
            points: None,
        },
        Panel {
            title: "limit admittance: phase",
            x_label: "frequency (Hz)",
            y_label: "degrees",
            log_x: true,
            series: series(&phase, None),
            markers: Vec::new(),
            points: None,
        },
    ];
    plots::figure(
        &format!(
            "{}: the admittance beside the static spring at the limit of {}",
            doc.spec, doc.objective
        ),
        1,
        2,
        &panels,
    )
}

pub(super) fn pitch_figure(
    model: &Model,
    paper: &Paper,
    reference: &Design,
    claims: &[ClaimDoc],
    penalty: Option<&PitchPenaltyDoc>,
) -> Option<Result<plots::Figure, String>> {
    let sweep = PitchSweep::new(model, paper)?;
    let curves = check::pitch_curves(&sweep, paper, reference).scale_x(1e3);
    let pitch_of = |name: &str| -> Option<f64> {
        let d = model.design(name)?;
        paper
            .pitch_sweep
            .iter()
            .any(|&i| model.designs[i].name == name)
            .then(|| d.geometry.map(|g| g.pitch * 1e3))?
    };
    let markers: Vec<Marker> = penalty
        .map(|p| {
            [
                ("energy", &p.check.step_energy),
                ("peak", &p.check.step_peak),
                ("Wk", &p.check.comfort_iso2631),
            ]
            .into_iter()
            .filter_map(|(n, c)| {
                c.crossing.crossing_pitch.map(|x| Marker {
                    x: x * 1e3,
                    label: format!("{n} = {}, {:.1} mm", reference.name, x * 1e3),
                    color: plots::MARKER,
                })
            })
            .collect()
        })
        .unwrap_or_default();
    let y_label = format!("change against {} (%)", reference.name);
    let panels = sweep_panels(
        "screw pitch (mm)",
        &y_label,
        &curves,
        claims,
        &pitch_of,
        markers,
    );
    Some(plots::figure(
        &format!(
            "Pitch sweep at b·p² = {:.4} kg·m² against {}",
            sweep.k, reference.name
        ),
        1,
        2,
        &panels,
    ))
}

pub(super) fn mass_figure(
    model: &Model,
    paper: &Paper,
    reference: &Design,
    claims: &[ClaimDoc],
) -> Option<Result<plots::Figure, String>> {
    let sweep = MassSweep::new(model, paper, reference)?;
    let mass_of = |name: &str| -> Option<f64> {
        paper
            .mass_sweep
            .iter()
            .find(|&&i| model.designs[i].name == name)
            .and_then(|&i| model.designs[i].geometry?.flywheel.map(|f| f.mass))
    };
    let y_label = format!("change against {} (%)", reference.name);
    let panels = sweep_panels(
        "flywheel mass (kg)",
        &y_label,
        &sweep.curves,
        claims,
        &mass_of,
        Vec::new(),
    );
    Some(plots::figure(
        &format!(
            "Flywheel-mass sweep at pitch {} mm, radius {:.4} m, against {}",
            sweep.pitch * 1e3,
            sweep.radius,
            reference.name
        ),
        1,
        2,
        &panels,
    ))
}
