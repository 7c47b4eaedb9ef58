//! Line/scatter chart with several series, axis labels, a legend and optional marked points.

use super::{font, padded_range, write_svg_and_png, Picture, ReportError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesKind {
    /// A polyline through the points.
    Line,
    /// Unjoined markers.
    Points,
    /// A dashed polyline (code envelopes, fits).
    Dashed,
}

/// One named data series.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub kind: SeriesKind,
    /// Palette index; `None` = the series' position. Lets a fit share its data's colour.
    pub colour: Option<usize>,
}

impl Series {
    pub fn new(name: &str, x: Vec<f64>, y: Vec<f64>, kind: SeriesKind) -> Self {
        Self {
            name: name.to_string(),
            x,
            y,
            kind,
            colour: None,
        }
    }
    pub fn with_colour(mut self, index: usize) -> Self {
        self.colour = Some(index);
        self
    }
}

/// Legend corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendCorner {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}

/// Tick label for `v` on an axis spanning `span`: scientific for very small or large
/// magnitudes, else as many decimals as the tick spacing needs.
pub fn tick_label(v: f64, span: f64, max_abs: f64) -> String {
    if max_abs > 0.0 && !(1e-3..1e5).contains(&max_abs) {
        return format!("{v:.2e}");
    }
    let step = span / 8.0;
    let decimals = if step > 0.0 {
        (-step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    format!("{v:.decimals$}")
}

/// A point to highlight, drawn as a ring with its label beside it.
#[derive(Clone, Debug)]
pub struct MarkedPoint {
    pub x: f64,
    pub y: f64,
    pub label: String,
}

/// Chart description; ranges default to the data padded by 5 %.
#[derive(Clone, Debug)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub marks: Vec<MarkedPoint>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Pixel size of both outputs.
    pub size: (u32, u32),
    pub legend: LegendCorner,
}

impl LineChart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            marks: Vec::new(),
            x_range: None,
            y_range: None,
            size: (900, 600),
            legend: LegendCorner::UpperLeft,
        }
    }
}

/// Distinguishable series colours (Okabe-Ito, colour-blind safe), cycled.
pub(crate) const SERIES_COLOURS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// The SVG stroke/fill colour (`#RRGGBB`) of palette entry `i`, so a reader can find its elements.
pub fn series_colour_hex(i: usize) -> String {
    let c = SERIES_COLOURS[i % SERIES_COLOURS.len()];
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Write `stem.svg` and `stem.png`.
///
/// SVG structure (tests rely on it): a `Line` series is one `<polyline>` in its colour plus one
/// legend `<polyline>`; a `Dashed` series is one `<polyline>` per dash plus the legend one; a
/// `Points` series is one `<circle>` per point plus one legend circle. Marks are red rings.
pub fn write_line_chart(chart: &LineChart, stem: &Path) -> Result<Written, ReportError> {
    validate(chart)?;
    write_svg_and_png(chart, chart.size, stem)
}

fn validate(chart: &LineChart) -> Result<(), ReportError> {
    for s in &chart.series {
        if s.x.len() != s.y.len() {
            return Err(ReportError::Input {
                what: chart.title.clone(),
                message: format!(
                    "series '{}' has {} x values and {} y values",
                    s.name,
                    s.x.len(),
                    s.y.len()
                ),
            });
        }
    }
    Ok(())
}

fn ranges(chart: &LineChart) -> ((f64, f64), (f64, f64)) {
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.x.iter().copied())
        .chain(chart.marks.iter().map(|m| m.x));
    let ys = chart
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .chain(chart.marks.iter().map(|m| m.y));
    let xr = chart
        .x_range
        .or_else(|| padded_range(xs, 0.02))
        .unwrap_or((0.0, 1.0));
    let yr = chart
        .y_range
        .or_else(|| padded_range(ys, 0.08))
        .unwrap_or((0.0, 1.0));
    (xr, yr)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &LineChart,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let ((x0, x1), (y0, y1)) = ranges(chart);
    let mut cc = ChartBuilder::on(root)
        .caption(&chart.title, (font::FAMILY, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let xfmt = |v: &f64| tick_label(*v, x1 - x0, x0.abs().max(x1.abs()));
    let yfmt = |v: &f64| tick_label(*v, y1 - y0, y0.abs().max(y1.abs()));
    cc.configure_mesh()
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((font::FAMILY, 15))
        .axis_desc_style((font::FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;

    for (i, s) in chart.series.iter().enumerate() {
        let colour = SERIES_COLOURS[s.colour.unwrap_or(i) % SERIES_COLOURS.len()];
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y))
                .collect();
        match s.kind {
            SeriesKind::Line => {
                cc.draw_series(std::iter::once(PathElement::new(
                    pts,
                    colour.stroke_width(2),
                )))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                });
            }
            SeriesKind::Dashed => {
                cc.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                    pts,
                    8,
                    5,
                    colour.stroke_width(2),
                )))?
                .label(&s.name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                });
            }
            SeriesKind::Points => {
                cc.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, colour.filled())))?
                    .label(&s.name)
                    .legend(move |(x, y)| Circle::new((x + 12, y), 4, colour.filled()));
            }
        }
    }

    for m in &chart.marks {
        let red = RGBColor(200, 0, 0);
        cc.draw_series(std::iter::once(Circle::new(
            (m.x, m.y),
            8,
            red.stroke_width(2),
        )))?;
        // Right of the ring in the left half of the plot, left of it in the right half
        // (about 8 px per character at 15 px DejaVu Sans).
        let dx = if m.x > 0.5 * (x0 + x1) {
            -(10 + 8 * m.label.chars().count() as i32)
        } else {
            10
        };
        cc.draw_series(std::iter::once(
            EmptyElement::at((m.x, m.y))
                + Text::new(
                    m.label.clone(),
                    (dx, -22),
                    (font::FAMILY, 15).into_font().color(&red),
                ),
        ))?;
    }

    if !chart.series.is_empty() {
        cc.configure_series_labels()
            .label_font((font::FAMILY, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(match chart.legend {
                LegendCorner::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
                LegendCorner::LowerLeft => SeriesLabelPosition::LowerLeft,
                LegendCorner::LowerRight => SeriesLabelPosition::LowerRight,
            })
            .draw()?;
    }
    Ok(())
}

impl Picture for LineChart {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self)
    }
}
