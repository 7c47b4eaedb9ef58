//! Strip (heat-map) plot of a normalised profile against position and time, e.g. s/s_max over
//! (x/H, t): the evolution shown as depth profiles at several times in the paper's Fig. 8.

use super::colour::Bands;
use super::field_map::draw_colour_bar;
use super::{font, write_svg_and_png, Picture, ReportError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// `values[j][b]` is the profile at `times[j]` in bin `b` between `x_edges[b]` and `x_edges[b+1]`.
#[derive(Clone, Debug)]
pub struct StripPlot<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub bar_label: String,
    pub x_edges: &'a [f64],
    pub times: &'a [f64],
    pub values: &'a [Vec<f64>],
    pub range: (f64, f64),
    pub levels: usize,
    pub size: (u32, u32),
}

/// Write `stem.svg` and `stem.png`. Each snapshot fills the time band from the midpoint with
/// its predecessor to the midpoint with its successor (half a gap beyond the ends).
pub fn write_strip(plot: &StripPlot, stem: &Path) -> Result<Written, ReportError> {
    let bad = |m: String| ReportError::Input {
        what: plot.title.clone(),
        message: m,
    };
    let nb = plot.x_edges.len().saturating_sub(1);
    if nb == 0 || plot.times.is_empty() {
        return Err(bad("need at least one bin and one snapshot".into()));
    }
    if plot.values.len() != plot.times.len() {
        return Err(bad(format!(
            "{} snapshots but {} profiles",
            plot.times.len(),
            plot.values.len()
        )));
    }
    if let Some(j) = plot.values.iter().position(|v| v.len() != nb) {
        return Err(bad(format!(
            "profile {j} has {} bins, expected {nb}",
            plot.values[j].len()
        )));
    }
    if plot.times.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("snapshot times must increase strictly".into()));
    }
    let n = plot.times.len();
    let mut t_edges = Vec::with_capacity(n + 1);
    let gap0 = if n > 1 {
        plot.times[1] - plot.times[0]
    } else {
        1.0
    };
    t_edges.push(plot.times[0] - 0.5 * gap0);
    for j in 1..n {
        t_edges.push(0.5 * (plot.times[j - 1] + plot.times[j]));
    }
    let gapn = if n > 1 {
        plot.times[n - 1] - plot.times[n - 2]
    } else {
        1.0
    };
    t_edges.push(plot.times[n - 1] + 0.5 * gapn);
    let bands = Bands {
        lo: plot.range.0,
        hi: plot.range.1,
        levels: plot.levels.max(2),
    };
    let picture = StripPicture {
        plot,
        t_edges: &t_edges,
        bands: &bands,
    };
    write_svg_and_png(&picture, plot.size, stem)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &StripPlot,
    t_edges: &[f64],
    bands: &Bands,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w.saturating_sub(120));
    let nb = plot.x_edges.len() - 1;
    let mut cc = ChartBuilder::on(&main)
        .caption(&plot.title, (font::FAMILY, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(
            plot.x_edges[0]..plot.x_edges[nb],
            t_edges[0]..t_edges[t_edges.len() - 1],
        )?;
    cc.configure_mesh()
        .disable_mesh()
        .x_desc(&plot.x_label)
        .y_desc(&plot.y_label)
        .label_style((font::FAMILY, 15))
        .axis_desc_style((font::FAMILY, 17))
        .draw()?;
    cc.draw_series(plot.values.iter().enumerate().flat_map(|(j, row)| {
        row.iter().enumerate().map(move |(b, &v)| {
            let colour = if v.is_finite() {
                bands.colour(v)
            } else {
                RGBColor(255, 255, 255)
            };
            Rectangle::new(
                [
                    (plot.x_edges[b], t_edges[j]),
                    (plot.x_edges[b + 1], t_edges[j + 1]),
                ],
                colour.filled(),
            )
        })
    }))?;
    draw_colour_bar(&bar, bands, &plot.bar_label)
}

struct StripPicture<'a> {
    plot: &'a StripPlot<'a>,
    t_edges: &'a [f64],
    bands: &'a Bands,
}

impl Picture for StripPicture<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self.plot, self.t_edges, self.bands)
    }
}
