//! The speed-accuracy chart: wall time against depth-profile L2 error, both on log axes, each
//! point labelled, the Pareto front joined and ringed. The reference run (error 0 by definition)
//! sits on the bottom edge as a triangle, with any point whose profile equals it.

use crate::report::line_chart::SERIES_COLOURS;
use crate::report::{font, write_svg_and_png, Picture, ReportError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One point of the chart (`wall_s` is the cost on the x axis: wall or CPU time).
#[derive(Clone, Debug)]
pub struct ChartPoint {
    pub label: String,
    /// Knob group (same colour per knob).
    pub knob: String,
    pub wall_s: f64,
    pub l2: f64,
    pub on_front: bool,
    pub reference: bool,
}

/// Write `stem.svg` and `stem.png`.
/// `noise`: the run-to-run L2 error of the measure, drawn as a dashed line when given.
pub fn write_pareto_chart(
    points: &[ChartPoint],
    title: &str,
    x_label: &str,
    noise: Option<f64>,
    stem: &Path,
) -> Result<Written, ReportError> {
    let usable: Vec<&ChartPoint> = points
        .iter()
        .filter(|p| {
            p.wall_s.is_finite()
                && p.wall_s > 0.0
                && (p.reference || (p.l2.is_finite() && p.l2 >= 0.0))
        })
        .collect();
    if !usable.iter().any(|p| !p.reference && p.l2 > 0.0) {
        return Err(ReportError::Input {
            what: title.into(),
            message: "no point with a finite wall time and a positive error".into(),
        });
    }
    let picture = ParetoPicture {
        pts: &usable,
        title,
        x_label,
        noise,
    };
    write_svg_and_png(&picture, (1000, 680), stem)
}

struct ParetoPicture<'a> {
    pts: &'a [&'a ChartPoint],
    title: &'a str,
    x_label: &'a str,
    noise: Option<f64>,
}

impl Picture for ParetoPicture<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self.pts, self.title, self.x_label, self.noise)
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pts: &[&ChartPoint],
    title: &str,
    x_label: &str,
    noise: Option<f64>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let walls = pts.iter().map(|p| p.wall_s);
    let (wmin, wmax) = walls.fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(w), b.max(w)));
    let errs = pts
        .iter()
        .filter(|p| !p.reference && p.l2 > 0.0)
        .map(|p| p.l2)
        .chain(noise.filter(|n| n.is_finite() && *n > 0.0));
    let (emin, emax) = errs.fold((f64::INFINITY, 0.0f64), |(a, b), e| (a.min(e), b.max(e)));
    let (x0, x1) = (wmin / 1.4, wmax * 1.4);
    // room below the smallest error for the reference's row
    let (y0, y1) = (emin / 3.0, emax * 1.6);
    let mut cc = ChartBuilder::on(root)
        .caption(title, (font::FAMILY, 20))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
    cc.configure_mesh()
        .x_desc(x_label)
        .y_desc("depth-profile L2 error vs the reference [S_d] (log)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.3}"))
        .label_style((font::FAMILY, 14))
        .axis_desc_style((font::FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    if let Some(n) = noise.filter(|n| n.is_finite() && *n > 0.0) {
        let grey = RGBColor(110, 110, 110);
        cc.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
            vec![(x0, n), (x1, n)],
            8,
            5,
            grey.stroke_width(2),
        )))?
        .label(format!("run-to-run noise (another random bed), L2 {n:.3}"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey.stroke_width(2)));
    }
    let mut knobs: Vec<&str> = vec![];
    for p in pts {
        if !p.reference && !knobs.contains(&p.knob.as_str()) {
            knobs.push(&p.knob);
        }
    }
    // error 0 (the reference, or a point with the reference's very profile) on the bottom row
    let y_of = |p: &ChartPoint| {
        if p.reference || p.l2 <= 0.0 {
            y0 * 1.25
        } else {
            p.l2
        }
    };
    // the front, by cost
    let mut front: Vec<(f64, f64)> = pts
        .iter()
        .filter(|p| p.on_front)
        .map(|p| (p.wall_s, y_of(p)))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    if front.len() > 1 {
        let red = RGBColor(200, 0, 0);
        cc.draw_series(std::iter::once(PathElement::new(
            front.clone(),
            red.stroke_width(2),
        )))?
        .label("Pareto front")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], red.stroke_width(2)));
    }
    for (k, knob) in knobs.iter().enumerate() {
        let c = SERIES_COLOURS[k % SERIES_COLOURS.len()];
        let these: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| !p.reference && p.knob == *knob)
            .map(|p| (p.wall_s, y_of(p)))
            .collect();
        cc.draw_series(these.into_iter().map(|xy| Circle::new(xy, 5, c.filled())))?
            .label(knob.to_string())
            .legend(move |(x, y)| Circle::new((x + 12, y), 5, c.filled()));
    }
    for p in pts.iter().filter(|p| p.reference) {
        let xy = (p.wall_s, y_of(p));
        cc.draw_series(std::iter::once(TriangleMarker::new(xy, 7, BLACK.filled())))?
            .label("reference (error 0, drawn on the bottom row)")
            .legend(|(x, y)| TriangleMarker::new((x + 12, y), 7, BLACK.filled()));
    }
    for p in pts {
        let xy = (p.wall_s, y_of(p));
        if p.on_front {
            cc.draw_series(std::iter::once(Circle::new(
                xy,
                9,
                RGBColor(200, 0, 0).stroke_width(2),
            )))?;
        }
        cc.draw_series(std::iter::once(
            EmptyElement::at(xy)
                + Text::new(
                    p.label.clone(),
                    (8, -16),
                    (font::FAMILY, 13).into_font().color(&BLACK),
                ),
        ))?;
    }
    cc.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((font::FAMILY, 13))
        .draw()?;
    Ok(())
}
