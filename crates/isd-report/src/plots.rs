//! SVG figures of the design-review report, drawn with plotters: Bode
//! magnitude and phase, step responses, and measures against pitch and
//! flywheel mass. Every figure is a pure function of its data, so the
//! files are reproducible byte for byte.
//!
//! plotters' SVG backend places everything on integer pixels, which makes
//! curves visibly stepped; figures are therefore drawn [`SUPERSAMPLE`] times
//! larger and shown at their nominal size through the SVG `viewBox`. The
//! legend sits in a strip beside each panel, never over the data; decade
//! axes are labelled at the decades (0.1, 1, 10, 100), every tick label in
//! its shortest form.

use plotters::coord::Shift;
use plotters::prelude::*;

/// One curve: a label, a colour and its points.
pub struct Series<'a> {
    /// Legend text.
    pub label: &'a str,
    /// Colour.
    pub color: RGBColor,
    /// `(x, y)` points.
    pub points: &'a [(f64, f64)],
}

/// One panel: a title, axis labels and the curves; vertical markers (with
/// their labels) and single points (the paper's, say) on top.
pub struct Panel<'a> {
    /// Title above the panel.
    pub title: &'a str,
    /// x-axis label.
    pub x_label: &'a str,
    /// y-axis label.
    pub y_label: &'a str,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// The curves.
    pub series: Vec<Series<'a>>,
    /// Vertical lines, labelled in the legend.
    pub markers: Vec<Marker>,
    /// Marked points `(x, y)` with a legend label.
    pub points: Option<(&'a str, Vec<(f64, f64)>)>,
}

/// A vertical line at `x`, named in the legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where.
    pub x: f64,
    /// What it marks: `passive: body 1.51 Hz`.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
}

/// Colour of the reference (passive) design.
pub const REFERENCE: RGBColor = RGBColor(120, 120, 120);
/// Colour of the design under review.
pub const DESIGN: RGBColor = RGBColor(31, 119, 180);
/// Further curves.
pub const OTHERS: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
/// The `k`-th colour of a figure with many curves (ten, then again; no
/// grey, which is the reference's).
pub fn palette(k: usize) -> RGBColor {
    const TEN: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(0, 0, 0),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    TEN[k % TEN.len()]
}

/// Colour of the markers of the design under review (the reference's are
/// drawn in [`REFERENCE`]).
pub const MARKER: RGBColor = RGBColor(230, 120, 20);
const PAPER: RGBColor = RGBColor(0, 0, 0);

type Failure = String;

fn bounds(panel: &Panel) -> Option<((f64, f64), (f64, f64))> {
    let all = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .chain(panel.points.iter().flat_map(|p| p.1.iter()))
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 >= x1 {
        return None;
    }
    let pad = 0.06 * (y1 - y0).max(1e-12 * y1.abs().max(1.0));
    Some(((x0, x1), (y0 - pad, y1 + pad)))
}

/// Drawing units per displayed pixel.
const SUPERSAMPLE: u32 = 4;

/// `n` displayed pixels in drawing units.
const fn px(n: u32) -> u32 {
    n * SUPERSAMPLE
}

/// Width of the legend strip right of each panel (displayed pixels).
const LEGEND_WIDTH: u32 = 190;

/// A tick label in its shortest form at ten significant digits: `0.1`,
/// `10`, `-50`, `2.5e-5` (never `10.0` or `0.30000000000000004`).
fn tick(v: f64) -> String {
    let v: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    crate::num(if v == 0.0 { 0.0 } else { v })
}

/// The powers of ten within `[lo, hi]`, as key points of a decade axis; a
/// range within one decade gets its ends.
fn decades(lo: f64, hi: f64) -> Vec<f64> {
    let (a, b) = (lo.log10().ceil() as i32, hi.log10().floor() as i32);
    if a > b {
        return vec![lo, hi];
    }
    (a..=b)
        .map(|k| format!("1e{k}").parse().unwrap_or(0.0))
        .collect()
}

/// The legend of `panel` in the strip `area`: one entry per curve, then
/// the marked points; entries past the strip's height are counted, not drawn.
fn draw_legend(area: &DrawingArea<SVGBackend, Shift>, panel: &Panel) -> Result<(), Failure> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let font = ("sans-serif", px(12)).into_font();
    let top = px(44) as i32;
    let step = px(18) as i32;
    let room = ((area.dim_in_pixel().1 as i32 - top) / step).max(1) as usize;
    /// How an entry is shown beside its label.
    enum Key {
        Line(RGBColor),
        Point,
        Marker(RGBColor),
        None,
    }
    let mut entries: Vec<(String, Key)> = panel
        .series
        .iter()
        .map(|s| (s.label.to_string(), Key::Line(s.color)))
        .chain(panel.points.iter().map(|p| (p.0.to_string(), Key::Point)))
        .chain(
            panel
                .markers
                .iter()
                .map(|m| (m.label.clone(), Key::Marker(m.color))),
        )
        .collect();
    if entries.len() > room {
        let more = entries.len() - (room - 1);
        entries.truncate(room - 1);
        entries.push((format!("… and {more} more"), Key::None));
    }
    for (k, (label, key)) in entries.iter().enumerate() {
        let y = top + step * k as i32;
        let x = px(4) as i32;
        match key {
            Key::Line(c) => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + px(18) as i32, y)],
                    c.stroke_width(px(2)),
                ))
                .map_err(e)?,
            Key::Point => area
                .draw(&Circle::new((x + px(9) as i32, y), px(4), PAPER.filled()))
                .map_err(e)?,
            Key::Marker(c) => area
                .draw(&PathElement::new(
                    vec![
                        (x + px(9) as i32, y - px(7) as i32),
                        (x + px(9) as i32, y + px(7) as i32),
                    ],
                    c.stroke_width(SUPERSAMPLE),
                ))
                .map_err(e)?,
            Key::None => {}
        }
        let shown: String = if label.chars().count() > 29 {
            label.chars().take(28).chain(['…']).collect()
        } else {
            label.clone()
        };
        area.draw(&Text::new(
            shown,
            (x + px(24) as i32, y - px(6) as i32),
            font.clone(),
        ))
        .map_err(e)?;
    }
    Ok(())
}

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, panel: &Panel) -> Result<(), Failure> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let Some(((x0, x1), (y0, y1))) = bounds(panel) else {
        return Ok(());
    };
    let width = area.dim_in_pixel().0;
    let (plot, legend) = area.split_horizontally(width.saturating_sub(px(LEGEND_WIDTH)));
    draw_legend(&legend, panel)?;
    let mut builder = ChartBuilder::on(&plot);
    builder
        .margin(px(12))
        .caption(panel.title, ("sans-serif", px(16)))
        .x_label_area_size(px(38))
        .y_label_area_size(px(62));
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(panel.x_label)
                .y_desc(panel.y_label)
                .light_line_style(RGBColor(240, 240, 240))
                .bold_line_style(RGBColor(215, 215, 215).stroke_width(SUPERSAMPLE))
                .axis_style(BLACK.stroke_width(SUPERSAMPLE))
                .set_all_tick_mark_size(px(5))
                .max_light_lines(1)
                .x_label_formatter(&|x| tick(*x))
                .y_label_formatter(&|y| tick(*y))
                .label_style(("sans-serif", px(12)))
                .draw()
                .map_err(e)?;
            for m in &panel.markers {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(m.x, y0), (m.x, y1)],
                        m.color.stroke_width(SUPERSAMPLE),
                    )))
                    .map_err(e)?;
            }
            for s in &panel.series {
                chart
                    .draw_series(LineSeries::new(
                        s.points
                            .iter()
                            .copied()
                            .filter(|(x, y)| x.is_finite() && y.is_finite()),
                        s.color.stroke_width(px(2)),
                    ))
                    .map_err(e)?;
            }
            if let Some((_, pts)) = &panel.points {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, px(4), PAPER.filled())))
                    .map_err(e)?;
            }
        }};
    }
    if panel.log_x {
        body!(
            builder
                .build_cartesian_2d(
                    (x0..x1).log_scale().with_key_points(decades(x0, x1)),
                    y0..y1
                )
                .map_err(e)?
        );
    } else {
        body!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?);
    }
    Ok(())
}

/// A drawn figure and the data it plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The SVG text.
    pub svg: String,
    /// Every plotted number, long form: `panel,x_label,y_label,series,x,y`
    /// (a vertical marker has its x and an empty y).
    pub csv: String,
}

/// The data of `panels` as CSV, one row per point.
fn data(panels: &[Panel]) -> String {
    let mut s = String::from("panel,x_label,y_label,series,x,y\n");
    for p in panels {
        let mut row = |series: &str, x: f64, y: Option<f64>| {
            for (k, text) in [p.title, p.x_label, p.y_label, series].iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                crate::number::csv_text(&mut s, text);
            }
            s.push(',');
            crate::number::csv(&mut s, Some(x));
            s.push(',');
            crate::number::csv(&mut s, y);
            s.push('\n');
        };
        for series in &p.series {
            for &(x, y) in series.points {
                row(series.label, x, Some(y));
            }
        }
        if let Some((label, points)) = &p.points {
            for &(x, y) in points {
                row(label, x, Some(y));
            }
        }
        for m in &p.markers {
            row(&format!("marker: {}", m.label), m.x, None);
        }
    }
    s
}

/// A figure of `rows × cols` panels (row-major) under a title: its SVG and
/// the CSV of what it plots.
pub fn figure(title: &str, rows: usize, cols: usize, panels: &[Panel]) -> Result<Figure, Failure> {
    let mut svg = String::new();
    let size = ((520 + LEGEND_WIDTH) * cols as u32, 330 * rows as u32 + 40);
    {
        let root = SVGBackend::with_string(&mut svg, (px(size.0), px(size.1))).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let body = root.titled(title, ("sans-serif", px(20))).map_err(e)?;
        for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(e)?;
    }
    // Shown at the nominal size: the drawing's viewBox stays as drawn.
    let drawn = format!("width=\"{}\" height=\"{}\"", px(size.0), px(size.1));
    let shown = format!("width=\"{}\" height=\"{}\"", size.0, size.1);
    let svg = svg.replacen(&drawn, &shown, 1);
    Ok(Figure {
        svg,
        csv: data(panels),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        for (v, shown) in [
            (0.1, "0.1"),
            (1.0, "1"),
            (10.0, "10"),
            (100.0, "100"),
            (-50.0, "-50"),
            (0.1 + 0.2, "0.3"),
            (-0.0, "0"),
            (2.5e-5, "2.5e-5"),
        ] {
            assert_eq!(tick(v), shown);
        }
    }

    #[test]
    fn decade_axes_are_labelled_at_every_decade() {
        assert_eq!(decades(0.1, 100.0), vec![0.1, 1.0, 10.0, 100.0]);
        assert_eq!(decades(0.1 * (1.0 + 1e-15), 99.0), vec![1.0, 10.0]);
        assert_eq!(decades(2.0, 5.0), vec![2.0, 5.0]);
    }
}
