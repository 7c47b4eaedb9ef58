//! Plots (SVG and PNG from one call, with the bundled DejaVu Sans so PNG text needs no system
//! fonts) and progress bars.
//!
//! Every chart function takes plain slices/structs and a path *stem*; it writes `stem.svg` and
//! `stem.png` and returns both paths.

pub mod colour;
pub mod csv_table;
pub mod field_map;
pub mod font;
pub mod line_chart;
pub mod progress;
pub mod strip;

pub use csv_table::{csv_columns, csv_text};
pub use field_map::{canvas_size, plot_pixels, sample_at, write_field_map, FieldMap};
pub use line_chart::{
    series_colour_hex, tick_label, write_line_chart, LegendCorner, LineChart, MarkedPoint, Series,
    SeriesKind,
};
pub use progress::Progress;
pub use strip::{write_strip, StripPlot};

use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoDrawingArea, SVGBackend,
};
use std::path::{Path, PathBuf};

/// A chart could not be drawn or written; the message names the file and the cause.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("chart {path}: {message}")]
    Draw { path: String, message: String },
    #[error("chart {what}: bad input: {message}")]
    Input { what: String, message: String },
}

/// The two files one chart call writes.
#[derive(Clone, Debug)]
pub struct Written {
    pub svg: PathBuf,
    pub png: PathBuf,
}

/// A drawing on any plotters backend, so that one drawing makes both files.
pub(crate) trait Picture {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// Draw `picture` into `stem.svg` and `stem.png` (`size` in pixels), creating the parent folder.
pub(crate) fn write_svg_and_png(
    picture: &impl Picture,
    size: (u32, u32),
    stem: &Path,
) -> Result<Written, ReportError> {
    font::ensure_registered();
    let out = chart_paths(stem)?;
    {
        let root = SVGBackend::new(&out.svg, size).into_drawing_area();
        picture.draw(&root).map_err(draw_err(&out.svg))?;
        root.present().map_err(draw_err(&out.svg))?;
    }
    {
        let root = BitMapBackend::new(&out.png, size).into_drawing_area();
        picture.draw(&root).map_err(draw_err(&out.png))?;
        root.present().map_err(draw_err(&out.png))?;
    }
    Ok(out)
}

fn chart_paths(stem: &Path) -> Result<Written, ReportError> {
    if let Some(parent) = stem.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|e| ReportError::Draw {
                path: parent.display().to_string(),
                message: format!("cannot create folder: {e}"),
            })?;
        }
    }
    Ok(Written {
        svg: stem.with_extension("svg"),
        png: stem.with_extension("png"),
    })
}

fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Draw {
        path: path.display().to_string(),
        message: format!("{e:?}"),
    }
}

/// A finite range covering `values`, padded by `pad` of its span (a flat range gets +-0.5).
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return None;
    }
    let span = hi - lo;
    if span <= 0.0 {
        let half = if lo.abs() > 0.0 { 0.5 * lo.abs() } else { 0.5 };
        return Some((lo - half, hi + half));
    }
    Some((lo - pad * span, hi + pad * span))
}
