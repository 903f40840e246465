//! SVG figures of the design-review report, drawn with plotters: Bode
//! magnitude and phase, step responses, and measures against pitch and
//! flywheel mass. Every figure is a pure function of its data, so the
//! files are reproducible byte for byte.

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
    /// Vertical lines `(x, label)`.
    pub markers: Vec<(f64, String)>,
    /// Marked points `(x, y)` with a legend label.
    pub points: Option<(&'a str, Vec<(f64, f64)>)>,
    /// Where the legend goes (where the curves are not).
    pub legend: SeriesLabelPosition,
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
/// The `k`-th colour of a figure with many curves (ten, then again).
pub fn palette(k: usize) -> RGBColor {
    const TEN: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    TEN[k % TEN.len()]
}

const MARKER: RGBColor = RGBColor(230, 120, 20);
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

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, panel: &Panel) -> Result<(), Failure> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let Some(((x0, x1), (y0, y1))) = bounds(panel) else {
        return Ok(());
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(12)
        .caption(panel.title, ("sans-serif", 16))
        .x_label_area_size(38)
        .y_label_area_size(62);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(panel.x_label)
                .y_desc(panel.y_label)
                .light_line_style(RGBColor(240, 240, 240))
                .max_light_lines(1)
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(e)?;
            for (k, (x, label)) in panel.markers.iter().enumerate() {
                // Labels stacked down from the top, so that close markers stay legible.
                let at = y1 - (y1 - y0) * 0.055 * k as f64;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(*x, y0), (*x, y1)],
                        MARKER.stroke_width(1),
                    )))
                    .map_err(e)?;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!(" {label}"),
                        (*x, at),
                        ("sans-serif", 11).into_font().color(&MARKER),
                    )))
                    .map_err(e)?;
            }
            for s in &panel.series {
                let color = s.color;
                chart
                    .draw_series(LineSeries::new(
                        s.points
                            .iter()
                            .copied()
                            .filter(|(x, y)| x.is_finite() && y.is_finite()),
                        color.stroke_width(2),
                    ))
                    .map_err(e)?
                    .label(s.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
            }
            if let Some((label, pts)) = &panel.points {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, PAPER.filled())))
                    .map_err(e)?
                    .label(*label)
                    .legend(|(x, y)| Circle::new((x + 9, y), 4, PAPER.filled()));
            }
            chart
                .configure_series_labels()
                .position(panel.legend.clone())
                .background_style(WHITE.mix(0.6))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(e)?;
            // The marked points again, over the legend box, so none is hidden.
            if let Some((_, pts)) = &panel.points {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, PAPER.filled())))
                    .map_err(e)?;
            }
        }};
    }
    if panel.log_x {
        body!(
            builder
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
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
        for (x, label) in &p.markers {
            row(&format!("marker: {label}"), *x, None);
        }
    }
    s
}

/// A figure of `rows × cols` panels (row-major) under a title: its SVG and
/// the CSV of what it plots.
pub fn figure(title: &str, rows: usize, cols: usize, panels: &[Panel]) -> Result<Figure, Failure> {
    let mut svg = String::new();
    {
        let size = (520 * cols as u32, 330 * rows as u32 + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let body = root.titled(title, ("sans-serif", 20)).map_err(e)?;
        for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(e)?;
    }
    Ok(Figure {
        svg,
        csv: data(panels),
    })
}
