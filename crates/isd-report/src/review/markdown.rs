//! The words of the report: report.md, and the summary's verdicts.

use super::*;

/// Text from the spec (names, and messages that quote them) made safe for
/// markdown: no table cell, line, link or HTML tag can be opened by it, and
/// no bidirectional override can reorder what follows.
pub(super) fn md(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' | '|' | '[' | ']' | '`' | '*' => {
                out.push('\\');
                out.push(c);
            }
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\n' | '\r' => out.push(' '),
            c if c.is_control() => out.push(' '),
            // a bidi override would reverse the rest of the line: shown
            // as its escape (a backslash before a letter is literal)
            c if crate::unprintable(c) => out.push_str(&crate::escaped(c)),
            c => out.push(c),
        }
    }
    out
}

impl ReviewedDoc {
    /// The "What was reviewed" section of report.md.
    fn to_markdown(&self) -> String {
        let default = |path: &str| {
            if self.defaults.contains(&path) {
                " (default)"
            } else {
                ""
            }
        };
        let n = crate::num;
        let mut s = String::from(
            "## What was reviewed

",
        );
        s += &format!(
            "- **Vehicle** (quarter car): sprung mass {} kg, unsprung mass {} kg, tyre stiffness {} N/m, {}.
",
            n(self.sprung_mass),
            n(self.unsprung_mass),
            n(self.tyre_stiffness),
            if self.tyre_damping > 0.0 {
                format!("tyre damping {} N·s/m (fed by the road velocity)", n(self.tyre_damping))
            } else {
                "no tyre damping".into()
            }
        );
        let road = match self.road_class {
            Some(c) => format!(
                "ISO 8608 class {c} (κ = {:e} m³/cycle)",
                self.road_roughness
            ),
            None => format!(
                "roughness κ = {:e} m³/cycle{}",
                self.road_roughness,
                default("road.roughness")
            ),
        };
        s += &format!(
            "- **Random road** (r.m.s. measures): white road velocity, {road}, at V = {} m/s{}.
",
            n(self.road_speed),
            default("road.speed")
        );
        s += &format!(
            "- **Road step** (step peaks): height {} m{}, peaks over (0, {}] s{}, {}.
",
            n(self.step_height),
            default("step.height"),
            n(self.step_duration),
            default("step.duration"),
            if self.step_rise_time > 0.0 {
                format!("ramped over {} s", n(self.step_rise_time))
            } else {
                format!("an ideal step{}", default("step.rise_time"))
            }
        );
        s += "
| design | suspension | static stiffness N/m | ball screw |
|---|---|---:|---|
";
        for d in &self.suspensions {
            s += &format!(
                "| {} | {} | {} | {} |
",
                md(&d.design),
                md(&d.elements),
                n(d.static_stiffness),
                md(d.ball_screw.as_deref().unwrap_or("—"))
            );
        }
        s + "
"
    }
}

pub(super) fn summary(
    designs: &[ReviewDesign],
    reference: Option<&str>,
    claims: &[ClaimDoc],
    nominal: Option<&NominalDoc>,
    penalty: Option<&PitchPenaltyDoc>,
    optimum: Option<&OptimiseDoc>,
) -> SummaryDoc {
    let best: BTreeMap<Measure, Option<String>> = Measure::EVERY
        .into_iter()
        .map(|m| {
            let b = designs
                .iter()
                .filter_map(|d| d.rms[&m].value.map(|v| (v, &d.design.name)))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, n)| n.clone());
            (m, b)
        })
        .collect();
    let mut verdicts = Vec::new();
    if let Some(name) = &best[&Measure::ComfortIso2631] {
        let d = designs
            .iter()
            .find(|d| &d.design.name == name)
            .expect("named");
        let v = &d.rms[&Measure::ComfortIso2631];
        verdicts.push(format!(
            "Best ride comfort (ISO 2631-1 Wk-weighted r.m.s. body acceleration on the spec's road): {name}, {} m/s²{}.",
            num(v.value, 4),
            match (v.change_percent, reference) {
                (Some(c), Some(r)) if r != name => format!(" ({} against {r})", signed(Some(c))),
                (_, Some(r)) if r == name => " (the reference itself: no other design does better)".to_string(),
                _ => String::new(),
            }
        ));
    }
    if let Some(o) = optimum {
        verdicts.push(format!(
            "Certified optimum of {}: {} {} at {}, lower bound {} (gap {}), {} the design without its inerter.",
            o.objective,
            num(Some(o.value), 4),
            o.unit,
            match o.design.pitch.zip(o.design.flywheel_mass) {
                Some((p, m)) => format!(
                    "pitch {} mm and flywheel mass {} kg (inertance {} kg)",
                    num(Some(p * 1e3), 2),
                    num(Some(m), 3),
                    num(o.design.inertance, 2)
                ),
                None => format!("inertance {} kg", num(o.design.inertance, 2)),
            },
            num(o.lower_bound, 4),
            o.gap.map_or("-".into(), |g| format!("{g:.1e}")),
            o.improvement_percent.map_or("no comparison".into(), |p| if p >= 0.0 {
                format!("{p:.1} % better than")
            } else {
                format!("{:.1} % worse than", -p)
            })
        ));
    }
    if !claims.is_empty() {
        let written = claims.iter().filter(|c| c.check.reproduced).count();
        let other: Vec<&str> = claims
            .iter()
            .filter(|c| !c.check.reproduced && !c.check.reproduced_by.is_empty())
            .map(|c| c.check.id.as_str())
            .collect();
        let none = claims
            .iter()
            .filter(|c| c.check.reproduced_by.is_empty())
            .count();
        verdicts.push(format!(
            "The paper's claims: {written} of {} reproduced by the model as written (same sign, within max({} point, {} %)); \
             {} more only under another reading{}; {none} under no reading.",
            claims.len(),
            check::POINTS,
            check::RELATIVE * 100.0,
            other.len(),
            if other.is_empty() { String::new() } else { format!(" ({})", other.join(", ")) },
        ));
    }
    if let Some(n) = nominal {
        verdicts.push(format!("Nominal inertance: {}.", n.note));
    }
    if let Some(p) = penalty {
        verdicts.push(p.verdict.clone());
    }
    SummaryDoc { best, verdicts }
}

/// Something with a value and its change against the reference.
pub(super) trait Changed {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>);
    /// The value is infinite (shown as such, not as "not computed").
    fn unbounded(&self) -> bool {
        false
    }
}

impl Changed for Valued {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>) {
        (self.value, self.change_percent)
    }
    fn unbounded(&self) -> bool {
        self.unbounded
    }
}

impl Changed for PeakValued {
    fn value_and_change(&self) -> (Option<f64>, Option<f64>) {
        (self.value, self.change_percent)
    }
}

/// One markdown row per design: each column `(key, scale, decimals)` as
/// "value (change)".
pub(super) fn change_rows<'d, K: Copy, C: Changed + 'd>(
    designs: &'d [ReviewDesign],
    get: impl Fn(&'d ReviewDesign, K) -> &'d C,
    columns: &[(K, f64, usize)],
) -> String {
    let mut s = String::new();
    for d in designs {
        s += &format!("| {} |", md(&d.design.name));
        for &(key, scale, digits) in columns {
            let cell = get(d, key);
            let (value, change) = cell.value_and_change();
            let shown = match value {
                None if cell.unbounded() => "unbounded".to_string(),
                v => num(v.map(|x| x * scale), digits),
            };
            s += &format!(" {shown} ({}) |", signed(change));
        }
        s.push('\n');
    }
    s
}

/// The sentence with its first letter in capitals.
pub(super) fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A number with `digits` decimals, or "unbounded".
pub(super) fn num(v: Option<f64>, digits: usize) -> String {
    // `None` is unbounded or not computed: the Warnings section says which.
    v.map_or("—".into(), |v| crate::fixed(v, digits))
}

/// A percent change with its sign, or "—"; exponent form beyond ±10⁶ %.
pub(super) fn signed(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| {
        // no "-0.0 %": a change that rounds to zero is shown as +0.0 %
        let v = if v.abs() < 0.05 { 0.0 } else { v };
        if v.abs() < 1e6 {
            format!("{v:+.1} %")
        } else {
            format!("{v:+.2e} %")
        }
    })
}

/// The layout comparison's section: improvement over the best
/// spring–damper per layout and static stiffness, every value certified.
pub(super) fn layouts_markdown(l: &crate::LayoutsDoc) -> String {
    let b = &l.bounds;
    let mut s = format!(
        "\n## Layouts at equal static stiffness\n\nEach layout's {} ({}) minimised, certified, with its static spring \
         held at the static stiffness and its other elements free (springs {}–{} N/m, dampers {}–{} N·s/m, inerters \
         {}–{} kg), against the best spring–damper with the same static stiffness (its damper within the same \
         bounds): improvement in percent (negative: worse). Every element value is in report.json.\n\n",
        l.objective,
        l.unit,
        b.spring[0],
        b.spring[1],
        b.damper[0],
        b.damper[1],
        b.inerter[0],
        b.inerter[1]
    );
    s += "| layout |";
    for level in &l.levels {
        s += &format!(" {} kN/m |", num(Some(level.static_stiffness / 1e3), 1));
    }
    s += "\n|---|";
    s += &"---:|".repeat(l.levels.len());
    s += "\n| best spring–damper |";
    for level in &l.levels {
        s += &format!(" {} |", num(level.passive_value, 4));
    }
    s += "\n";
    let names: Vec<&str> = l
        .levels
        .first()
        .map(|x| x.layouts.iter().map(|d| d.design.as_str()).collect())
        .unwrap_or_default();
    for (k, name) in names.iter().enumerate() {
        s += &format!("| {name} |");
        for level in &l.levels {
            let d = &level.layouts[k];
            let mark = if d.at_bounds.is_empty() { "" } else { "\\*" };
            s += &format!(" {}{mark} |", signed(d.improvement_percent));
        }
        s += "\n";
    }
    s += "\n\\* some element at a bound of its interval (listed in report.json as `at_bounds`): widening it may do better.\n";
    for w in &l.warnings {
        s += &format!("\n{}\n", md(w));
    }
    s
}

pub(super) fn limit_markdown(
    l: &crate::PassiveLimitDoc,
    layouts: Option<&crate::LayoutsDoc>,
) -> String {
    // the layouts' best certified optimum at the same static stiffness, for the same objective
    let best_layout = |ks: f64| -> Option<(String, f64)> {
        let doc = layouts.filter(|d| d.objective == l.objective)?;
        let level = doc
            .levels
            .iter()
            .find(|x| isd_opt::limit::same_stiffness(x.static_stiffness, ks))?;
        level
            .layouts
            .iter()
            .filter_map(|d| d.value.map(|v| (d.design.clone(), v)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    };
    let mut s = format!(
        "\n## The passive limit\n\nThe least {} ({}) any passive suspension — any network of springs, dampers and \
         inerters, of any layout and size — in parallel with the static spring could give this car on this road \
         (`isd limit`: a convex programme solved by Clarabel, its answer rebuilt as an admittance, proven \
         positive-real and its value computed from the closed loop), and the lower bound no passive suspension \
         beats (the Lagrangian dual); the share is how much of the possible gain over the best spring–damper the \
         best layout captures. The admittances, their poles and certificates are in report.json.\n\n",
        l.objective, l.unit
    );
    s += "| static stiffness kN/m | best spring–damper | best layout | layout's value | passive limit | lower bound | gap | captured |\n";
    s += "|---:|---:|---|---:|---:|---:|---:|---:|\n";
    for p in &l.points {
        let passive = p.passive.as_ref().map(|x| x.value);
        let layout = best_layout(p.static_stiffness);
        let captured = match (passive, &layout, p.value) {
            (Some(a), Some((_, v)), Some(limit)) if a > limit => {
                Some(100.0 * (a - v) / (a - limit))
            }
            _ => None,
        };
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            num(Some(p.static_stiffness / 1e3), 1),
            num(passive, 4),
            layout.as_ref().map_or("—".to_string(), |(n, _)| md(n)),
            num(layout.map(|(_, v)| v), 4),
            num(p.value, 4),
            num(p.lower_bound, 4),
            p.gap
                .map_or("—".to_string(), |g| format!("{:.2} %", 100.0 * g)),
            captured.map_or("—".to_string(), |c| format!("{c:.0} %")),
        );
    }
    for w in &l.warnings {
        s += &format!("\n{}\n", md(w));
    }
    s
}

impl ReviewDoc {
    /// report.md.
    pub fn to_markdown(&self) -> String {
        let mut s = format!("# Design review: {}\n\n", md(&self.spec));
        s += &match &self.reference {
            Some(r) => format!("Changes are against **{}**.\n\n", md(r)),
            None => "No design serves as the reference (none is without an inerter, and report.reference names none): \
                     values are given without changes.\n\n"
                .to_string(),
        };
        s += &self.reviewed.to_markdown();
        s += "## Summary\n\n";
        for v in &self.summary.verdicts {
            s += &format!("- {}\n", md(v));
        }
        s += "\n| measure | best design |\n|---|---|\n";
        for (m, d) in &self.summary.best {
            // Best only among the designs where the measure is finite: say so.
            let bounded = self
                .designs
                .iter()
                .filter(|x| x.rms[m].value.is_some())
                .count();
            let unbounded = self.designs.iter().filter(|x| x.rms[m].unbounded).count();
            let note = match (bounded, unbounded) {
                (_, 0) => String::new(),
                (1, u) => format!(" (the only design where it is bounded; {u} unbounded)"),
                (b, u) => format!(" (best of the {b} where it is bounded; {u} unbounded)"),
            };
            s += &format!(
                "| {m} | {}{note} |\n",
                md(d.as_deref().unwrap_or("none bounded"))
            );
        }

        s += "\n## Designs\n\n| design | inertance kg | pitch mm | flywheel kg | body mode Hz | ζ | wheel hop Hz | ζ |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
        for d in &self.designs {
            let (b, w) = match &d.modes {
                Some(m) => (
                    (
                        crate::fixed(m.body.frequency_hz, 3),
                        crate::fixed(m.body.damping_ratio, 3),
                    ),
                    (
                        crate::fixed(m.wheel_hop.frequency_hz, 3),
                        crate::fixed(m.wheel_hop.damping_ratio, 3),
                    ),
                ),
                None => (("—".into(), "—".into()), ("—".into(), "—".into())),
            };
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                md(&d.design.name),
                crate::fixed(d.design.inertance, 2),
                d.design
                    .pitch
                    .map_or("—".into(), |p| format!("{:.1}", p * 1e3)),
                d.design
                    .flywheel_mass
                    .map_or("—".into(), |m| format!("{m:.2}")),
                b.0,
                b.1,
                w.0,
                w.1
            );
        }

        s += "\n## r.m.s. on the random road\n\nValue, and change against the reference.\n\n| design | comfort m/s² | tyre load N | travel mm | ISO 2631 Wk m/s² |\n|---|---:|---:|---:|---:|\n";
        s += &change_rows(
            &self.designs,
            |d, m| &d.rms[&m],
            &[
                (Measure::Comfort, 1.0, 4),
                (Measure::TyreLoad, 1.0, 2),
                (Measure::Travel, 1e3, 3),
                (Measure::ComfortIso2631, 1.0, 4),
            ],
        );
        // A measure equal across the designs, said and, where known, explained.
        for m in Measure::EVERY {
            let values: Vec<f64> = self
                .designs
                .iter()
                .filter_map(|d| d.rms[&m].value)
                .collect();
            let equal = values.len() == self.designs.len()
                && values.len() > 1
                && values
                    .iter()
                    .all(|v| (v - values[0]).abs() <= 1e-9 * values[0].abs());
            if !equal {
                continue;
            }
            let dampers: Vec<Option<f64>> = self.designs.iter().map(|d| d.design.damper).collect();
            let why = if m == Measure::Travel
                && self.reviewed.tyre_damping == 0.0
                && dampers.iter().all(|c| c.is_some() && *c == dampers[0])
            {
                ": with no tyre damping, r.m.s. travel under white road velocity depends on neither the spring nor \
                 the inerter of the parallel layout (its square is inversely proportional to the damping), and every \
                 design here has the same damper"
            } else {
                ""
            };
            s += &format!(
                "\n{} is the same for every design{why}.\n",
                capitalised(m.name())
            );
        }
        // Only where it applies: some design's plain comfort is infinite.
        if self
            .designs
            .iter()
            .any(|d| d.rms[&Measure::Comfort].unbounded)
        {
            s += "\nComfort (unweighted) is unbounded wherever the tyre damper, fed by the road velocity, and an inerter pass white road velocity straight to the body acceleration; the ISO 2631-1 weighted measure stays finite.\n";
        }

        s += "\n## Step-response peaks\n\nsup |y| over the window (the model as written), and change against the reference.\n\n| design | sprung displacement mm | sprung acceleration m/s² | unsprung displacement mm | unsprung acceleration m/s² |\n|---|---:|---:|---:|---:|\n";
        s += &change_rows(
            &self.designs,
            |d, o| &d.step[&o],
            &[
                (Output::SprungDisplacement, 1e3, 2),
                (Output::BodyAcceleration, 1.0, 2),
                (Output::UnsprungDisplacement, 1e3, 2),
                (Output::UnsprungAcceleration, 1.0, 2),
            ],
        );

        s += "\n## H∞ peaks\n\nLargest gain per metre of road and its frequency.\n\n| design | body acceleration (m/s²)/m | suspension travel m/m | tyre load N/m |\n|---|---:|---:|---:|\n";
        for d in &self.designs {
            let cell = |o: &str| {
                let h = &d.hinf[o];
                match (h.gain, h.frequency_hz) {
                    (Some(g), Some(f)) => format!("{g:.4e} at {f:.3} Hz"),
                    (Some(g), None) => format!("{g:.4e} as f → ∞"),
                    _ => "unbounded".into(),
                }
            };
            s += &format!(
                "| {} | {} | {} | {} |\n",
                md(&d.design.name),
                cell(Output::BodyAcceleration.name()),
                cell(Output::SuspensionTravel.name()),
                cell(Output::TyreLoad.name())
            );
        }

        if let Some(opt) = &self.optimum {
            s += &optimum_markdown(opt);
        }

        if let Some(l) = &self.layouts {
            s += &layouts_markdown(l);
        }

        if let Some(l) = &self.limit {
            s += &limit_markdown(l, self.layouts.as_ref());
        }

        if let Some(p) = &self.paper {
            s += &format!("\n## The paper's claims\n\n{p}.\n\n");
            s += &format!(
                "Each claim is a percent change of a step-response quantity against the reference. **Model** is the model as \
                 written (peak over the window, tyre damper fed by the road velocity); the other columns are the readings a \
                 careful reader would try: the road through the tyre spring only (*spring in*), the energy of the response after \
                 t = 0⁺ (accelerations), and the r.m.s. over the window. Reproduced: same sign and within max({} point, {} %).\n\n",
                self.reproduced_within
                    .as_ref()
                    .map_or(check::POINTS, |c| c.points),
                self.reproduced_within
                    .as_ref()
                    .map_or(check::RELATIVE, |c| c.relative)
                    * 100.0
            );
            s += "| claim | paper | model | reproduced | peak, spring in | energy | energy, spring in | window r.m.s. | window r.m.s., spring in |\n|---|---:|---:|---|---:|---:|---:|---:|---:|\n";
            for ClaimDoc { check: c, .. } in &self.claims {
                let r = |k: &str| signed(c.readings.get(k).copied().flatten());
                s += &format!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                    c.id,
                    signed(Some(c.paper_percent)),
                    signed(c.model_percent),
                    if c.reproduced {
                        "yes"
                    } else if c.reproduced_by.is_empty() {
                        "no"
                    } else {
                        "other reading"
                    },
                    r("peak_tyre_spring_input"),
                    r("energy"),
                    r("energy_tyre_spring_input"),
                    r("window_rms"),
                    r("window_rms_tyre_spring_input")
                );
            }
            s += "\n";
            for c in &self.claims {
                s += &format!("- `{}`: {}.\n", c.check.id, c.note);
            }
            if !self.paper_consistency.is_empty() {
                s += "\nClaims about designs with the same dynamics (same vehicle, spring, damper and inertance) must agree:\n\n\
                      | quantity | inertance kg | claims | paper | model | paper consistent |\n|---|---:|---|---|---:|---|\n";
                for c in &self.paper_consistency {
                    s += &format!(
                        "| {} | {:.1} | {} | {} | {} | {} |\n",
                        c.quantity,
                        c.inertance,
                        c.claims.join(", "),
                        c.paper_percents
                            .iter()
                            .map(|p| signed(Some(*p)))
                            .collect::<Vec<_>>()
                            .join(", "),
                        signed(c.model_percent),
                        if c.consistent { "yes" } else { "no" }
                    );
                }
            }
        }
        if let Some(NominalDoc { check: n, note }) = &self.nominal {
            s += &format!(
                "\n## Nominal inertance\n\n| reading of the stated flywheel | inertance kg |\n|---|---:|\n| stated by the paper | {:.1} |\n\
                 | solid disc, size as radius | {:.1} |\n| thin ring, size as radius | {:.1} |\n| solid disc, size as diameter | {:.1} |\n\n{}.\n",
                n.stated_inertance,
                n.inertance_size_as_radius,
                n.inertance_ring_size_as_radius,
                n.inertance_size_as_diameter,
                capitalised(note)
            );
        }
        if let Some(PitchPenaltyDoc { check: p, verdict }) = &self.pitch_penalty {
            let lo = crate::num(p.claimed_above_at_pitch * 1e3);
            let reference = md(self.reference.as_deref().unwrap_or("reference"));
            s += &format!(
                "\n## The {lo} mm acceleration penalty\n\nAlong the pitch sweep b = {:.4} kg·m² / p², where does the body acceleration return to the {reference} value?\n\n\
                 | measure | crossing inertance kg | crossing pitch mm | change at {lo} mm |\n|---|---:|---:|---:|\n",
                p.inertance_times_pitch_squared
            );
            for (name, c) in [
                ("step energy after 0⁺", &p.step_energy),
                ("step peak", &p.step_peak),
                ("ISO 2631 Wk r.m.s.", &p.comfort_iso2631),
            ] {
                let c = &c.crossing;
                s += &format!(
                    "| {name} | {} | {} | {} |\n",
                    c.crossing_inertance
                        .map_or("never".into(), |b| format!("{b:.3}")),
                    c.crossing_pitch
                        .map_or("never".into(), |x| format!("{:.3}", x * 1e3)),
                    signed(c.value_at_10mm_percent)
                );
            }
            s += "\n";
            for (name, c) in [
                ("Step energy", &p.step_energy),
                ("Step peak", &p.step_peak),
                ("ISO 2631", &p.comfort_iso2631),
            ] {
                s += &format!("- {name}: {}; {}.\n", c.note, c.crossing.method);
            }
            s += &format!("\n**Verdict.** {verdict}\n");
        }
        if !self.plots.is_empty() {
            s += "\n## Figures\n\n";
            for p in &self.plots {
                let title = md(&p.title);
                s += &format!(
                    "### {title}\n\n![{title}]({})\n\nThe data: [{}]({}).\n\n",
                    p.file, p.data, p.data
                );
            }
        }
        if !self.warnings.is_empty() {
            s += "\n## Warnings\n\n";
            for w in &self.warnings {
                s += &format!("- {}\n", md(&w.to_string()));
            }
        }
        s
    }
}

/// The report's certified-optimum section: what was free, the optimum
/// against the best design without inerter, its constraints and, for a
/// catalogue, each pitch's best flywheel.
fn optimum_markdown(opt: &super::ReportOptimum) -> String {
    let o = &opt.result;
    let is_free = |name: &str| opt.free.iter().any(|f| f == name);
    let inerter = if is_free("pitch") {
        "the pitch and flywheel mass within the spec's bounds (on the design's flywheel)"
    } else if is_free("pitch_catalogue") {
        "a pitch of the spec's catalogue and the flywheel mass within its bounds (on the design's flywheel)"
    } else if is_free("inertance") {
        "the inertance within the spec's bounds"
    } else {
        "the inerter as designed"
    };
    let paths: Vec<&str> = opt
        .free
        .iter()
        .map(String::as_str)
        .filter(|f| {
            ![
                "inertance",
                "pitch",
                "flywheel_mass",
                "pitch_catalogue",
                "spring",
                "damper",
            ]
            .contains(f)
        })
        .collect();
    let held = match (is_free("spring"), is_free("damper"), paths.is_empty()) {
        (false, false, true) => ", spring and damper as designed".to_string(),
        (true, false, true) => ", the spring within its bounds, the damper as designed".to_string(),
        (false, true, true) => ", the damper within its bounds, the spring as designed".to_string(),
        (true, true, true) => ", the spring and damper within their bounds".to_string(),
        (spring, damper, false) => {
            let mut named: Vec<String> = [("spring", spring), ("damper", damper)]
                .into_iter()
                .filter(|x| x.1)
                .map(|x| x.0.to_string())
                .collect();
            named.extend(paths.iter().map(|p| format!("`{p}`")));
            format!(
                ", {} within their bounds, the rest as designed",
                named.join(", ")
            )
        }
    };
    // Columns of the design: header, the optimum's value, the value without inerter.
    let mut columns: Vec<(&str, String, String)> = Vec::new();
    let passive = o.passive_design.as_ref();
    if is_free("spring") {
        columns.push((
            "spring N/m",
            num(o.design.spring, 6),
            num(passive.and_then(|p| p.spring), 6),
        ));
    }
    if is_free("damper") {
        columns.push((
            "damper N·s/m",
            num(o.design.damper, 6),
            num(passive.and_then(|p| p.damper), 6),
        ));
    }
    if o.design.pitch.is_some() {
        columns.push((
            "pitch mm",
            num(o.design.pitch.map(|p| p * 1e3), 3),
            String::new(),
        ));
        columns.push(("flywheel kg", num(o.design.flywheel_mass, 3), String::new()));
    }
    columns.push(("inertance kg", num(o.design.inertance, 3), "0".into()));
    let cells = |texts: Vec<&str>| -> String {
        texts
            .into_iter()
            .map(|t| match t {
                "" => " |".to_string(),
                t => format!(" {t} |"),
            })
            .collect()
    };
    let head = cells(columns.iter().map(|c| c.0).collect());
    let optimum = cells(columns.iter().map(|c| c.1.as_str()).collect());
    let without = cells(columns.iter().map(|c| c.2.as_str()).collect());
    let mut s = format!(
        "\n## Certified optimum\n\nObjective {} ({}), {inerter}{held}.\n\n\
         | | value | lower bound | gap |{head} certified | boxes |\n|---|---:|---:|---:|{}---|---:|\n\
         | optimum | {} | {} | {} |{optimum} {} | {} |\n| without inerter | {} | | |{without} | |\n",
        o.objective,
        o.unit,
        "---:|".repeat(columns.len()),
        num(Some(o.value), 6),
        num(o.lower_bound, 6),
        o.gap.map_or("—".into(), |g| format!("{g:.1e}")),
        o.solver.certified,
        o.solver.boxes,
        num(o.passive_value, 6),
    );
    if !o.constraints.is_empty() {
        s += "\n| constraint | limit | at the optimum |\n|---|---:|---:|\n";
        for c in &o.constraints {
            s += &format!(
                "| {} ≤ limit | {} | {} |\n",
                c.measure,
                num(Some(c.limit), 6),
                num(Some(c.value), 6)
            );
        }
    }
    if !o.catalogue.is_empty() {
        s += "\n| pitch mm | flywheel kg | inertance kg | value | lower bound |\n|---:|---:|---:|---:|---:|\n";
        for c in &o.catalogue {
            s += &format!(
                "| {} | {} | {} | {} | {} |\n",
                num(Some(c.pitch * 1e3), 3),
                num(c.flywheel_mass, 3),
                num(c.inertance, 3),
                c.value
                    .map_or_else(|| c.error.clone().unwrap_or_default(), |v| num(Some(v), 6)),
                num(c.lower_bound, 6)
            );
        }
    }
    if !o.design.elements.is_empty() {
        s += &format!("\nThe optimum: {}.\n", md(&o.design.describe()));
    }
    if let Some(p) = &o.payload {
        let at = |w: &crate::WorstCaseDoc| {
            format!(
                "{} at sprung mass {} kg, unsprung mass {} kg",
                num(Some(w.value), 6),
                crate::num(w.sprung_mass),
                crate::num(w.unsprung_mass)
            )
        };
        s += &format!(
            "\nRobust to payload ({}): the value is a certified upper bound of the optimum's worst case over it, {}; \
             the lower bound is the min–max's, the constraints' values their worst cases{}.\n",
            p.masses.describe(),
            at(&p.worst_case),
            p.nominal_worst_case
                .as_ref()
                .map_or(String::new(), |n| format!(
                    "; the design as given: {}",
                    at(n)
                ))
        );
    }
    for n in o.notes.iter().chain(&o.warnings) {
        s += &format!("\n{}\n", md(n));
    }
    s
}
