//! Filled-contour (banded colour) map of a cell-centred field on a non-uniform tensor grid, with
//! solid cells drawn grey and a colour bar — the form of the paper's Fig. 13 (u/U0 contours).
//!
//! The field is interpolated bilinearly between the centres of fluid cells onto a raster of
//! [`RASTER_PX`]-pixel squares (a solid neighbour takes no part, so the building does not bleed
//! into the air), the plot has equal scales in x and z (its height follows from its width and
//! the view), and an optional polyline (the snow surface) is drawn over it.

use super::colour::Bands;
use super::{font, write_svg_and_png, Picture, ReportError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Grey of masked (solid) cells.
pub const SOLID_GREY: RGBColor = RGBColor(150, 150, 150);

/// Side of one raster square of the interpolated map, in pixels.
pub const RASTER_PX: u32 = 2;

/// A cell-centred field on faces `xf` (nx+1) and `zf` (nz+1); cell `i + nx*k`.
#[derive(Clone, Debug)]
pub struct FieldMap<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Colour-bar label, e.g. "u/U0".
    pub bar_label: String,
    pub xf: &'a [f64],
    pub zf: &'a [f64],
    pub values: &'a [f64],
    /// `true` for solid (building) cells; their value is ignored.
    pub solid: &'a [bool],
    /// Coordinates are divided by this before plotting (H for x/H, z/H; 1 for metres).
    pub length_scale_m: f64,
    /// Subtracted from (x, z) before scaling: e.g. the windward wall for x/H as in Fig. 13.
    pub origin_m: (f64, f64),
    /// Plotted window in scaled coordinates ((x0, x1), (z0, z1)); `None` = the whole grid.
    pub view: Option<((f64, f64), (f64, f64))>,
    /// Colour range; `None` = min/max of the fluid cells in view.
    pub range: Option<(f64, f64)>,
    /// Number of colour bands (contour levels).
    pub levels: usize,
    /// Canvas size; with `equal_aspect` the height is derived from the width and the view.
    pub size: (u32, u32),
    /// Equal scales in x and z (a metre is as long across as up).
    pub equal_aspect: bool,
    /// Interpolate between cell centres (else each cell is one flat rectangle).
    pub interpolate: bool,
    /// A line drawn over the field in the grid's coordinates [m], e.g. the snow surface.
    pub surface: Option<Vec<(f64, f64)>>,
}

impl<'a> FieldMap<'a> {
    /// A map of `values` (one per cell of `grid`, index i + nx*k) with the grid's solid mask.
    pub fn from_grid(grid: &'a crate::mesh::Grid, values: &'a [f64]) -> Self {
        Self::new(&grid.xf, &grid.zf, values, &grid.solid)
    }

    pub fn new(xf: &'a [f64], zf: &'a [f64], values: &'a [f64], solid: &'a [bool]) -> Self {
        Self {
            title: String::new(),
            x_label: "x".into(),
            y_label: "z".into(),
            bar_label: String::new(),
            xf,
            zf,
            values,
            solid,
            length_scale_m: 1.0,
            origin_m: (0.0, 0.0),
            view: None,
            range: None,
            levels: 12,
            size: (1100, 520),
            equal_aspect: true,
            interpolate: true,
            surface: None,
        }
    }
}

/// One merged run of equal-colour cells in a grid row, in scaled coordinates.
struct Patch {
    x0: f64,
    x1: f64,
    z0: f64,
    z1: f64,
    colour: RGBColor,
}

/// Write `stem.svg` and `stem.png`. Adjacent cells of one row in the same band are merged into
/// one rectangle (keeps the SVG small on fine grids without changing the picture).
pub fn write_field_map(map: &FieldMap, stem: &Path) -> Result<Written, ReportError> {
    let (nx, nz) = validate(map)?;
    let s = map.length_scale_m;
    let (ox, oz) = map.origin_m;
    let sx = |x: f64| (x - ox) / s;
    let sz = |z: f64| (z - oz) / s;
    let view = map.view.unwrap_or((
        (sx(map.xf[0]), sx(map.xf[nx])),
        (sz(map.zf[0]), sz(map.zf[nz])),
    ));
    let in_view = |i: usize, k: usize| {
        sx(map.xf[i + 1]) > view.0 .0
            && sx(map.xf[i]) < view.0 .1
            && sz(map.zf[k + 1]) > view.1 .0
            && sz(map.zf[k]) < view.1 .1
    };
    let range = match map.range {
        Some(r) => r,
        None => {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..nz {
                for i in 0..nx {
                    let c = i + nx * k;
                    if !map.solid[c] && in_view(i, k) {
                        lo = lo.min(map.values[c]);
                        hi = hi.max(map.values[c]);
                    }
                }
            }
            if !lo.is_finite() {
                (0.0, 1.0)
            } else if hi > lo {
                (lo, hi)
            } else {
                (lo - 0.5, hi + 0.5)
            }
        }
    };
    let bands = Bands {
        lo: range.0,
        hi: range.1,
        levels: map.levels.max(2),
    };
    let (size, plot) = layout(map, view);
    let patches = if map.interpolate {
        raster_patches(map, nx, nz, view, plot, &bands)
    } else {
        cell_patches(map, nx, nz, view, &bands)
    };
    let picture = MapPicture {
        map,
        view,
        bands: &bands,
        patches: &patches,
    };
    write_svg_and_png(&picture, size, stem)
}

type View = ((f64, f64), (f64, f64));

/// Pixels the layout takes around the plot: (width, height) of canvas minus plot, measured
/// on an off-screen canvas of the nominal size (the caption's and labels' heights do not
/// depend on the canvas height).
fn layout_overhead(map: &FieldMap, view: View) -> (u32, u32) {
    font::ensure_registered();
    let (w, h) = map.size;
    let mut buf = vec![0u8; (w * h * 3) as usize];
    let measured = (|| -> Option<(u32, u32)> {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let cc = chart(&root, map, view).ok()?;
        let (pw, ph) = cc.plotting_area().dim_in_pixel();
        Some((w.saturating_sub(pw), h.saturating_sub(ph)))
    })();
    measured.unwrap_or((240, 120))
}

/// The canvas and the plot inside it: the given size, or with `equal_aspect` its width and
/// the height that gives the plot equal scales. The layout's overhead (caption, labels,
/// margins, colour bar) is measured once: it does not depend on the canvas height.
fn layout(map: &FieldMap, view: View) -> ((u32, u32), (u32, u32)) {
    let (ow, oh) = layout_overhead(map, view);
    let pw = map.size.0.saturating_sub(ow).max(50);
    let canvas = if map.equal_aspect {
        let aspect = (view.1 .1 - view.1 .0) / (view.0 .1 - view.0 .0);
        (
            map.size.0,
            oh + (pw as f64 * aspect).round().max(50.0) as u32,
        )
    } else {
        map.size
    };
    (canvas, (pw, canvas.1.saturating_sub(oh).max(1)))
}

/// The canvas `write_field_map` draws `map` over `view` on.
pub fn canvas_size(map: &FieldMap, view: View) -> (u32, u32) {
    layout(map, view).0
}

/// The plot's own pixels for `map` over `view`.
pub fn plot_pixels(map: &FieldMap, view: View) -> (u32, u32) {
    layout(map, view).1
}

/// The value the map draws at (x, z) [m]: bilinear between fluid cell centres, `None` in a
/// solid cell.
pub fn sample_at(map: &FieldMap, x: f64, z: f64) -> Option<f64> {
    let (nx, nz) = validate(map).ok()?;
    sample(map, nx, nz, x, z)
}

/// Index of the interval of `faces` holding `x`, clamped.
fn locate(faces: &[f64], x: f64) -> usize {
    faces
        .partition_point(|&f| f <= x)
        .saturating_sub(1)
        .min(faces.len() - 2)
}

/// The field at (x, z) [m]: bilinear between the four fluid cell centres around it, a solid
/// one left out and the weights renormalised; `None` inside a solid cell.
fn sample(map: &FieldMap, nx: usize, nz: usize, x: f64, z: f64) -> Option<f64> {
    let (i, k) = (locate(map.xf, x), locate(map.zf, z));
    if map.solid[i + nx * k] {
        return None;
    }
    let centre = |f: &[f64], j: usize| 0.5 * (f[j] + f[j + 1]);
    // The centres below and above x (and z), and the weight of the upper one.
    let pair = |f: &[f64], n: usize, j: usize, v: f64| -> (usize, usize, f64) {
        let c = centre(f, j);
        let (a, b) = if v >= c {
            (j, (j + 1).min(n - 1))
        } else {
            (j.saturating_sub(1), j)
        };
        let (ca, cb) = (centre(f, a), centre(f, b));
        let t = if b > a {
            ((v - ca) / (cb - ca)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a, b, t)
    };
    let (i0, i1, tx) = pair(map.xf, nx, i, x);
    let (k0, k1, tz) = pair(map.zf, nz, k, z);
    let (mut sum, mut wsum) = (0.0, 0.0);
    for (ii, wx) in [(i0, 1.0 - tx), (i1, tx)] {
        for (kk, wz) in [(k0, 1.0 - tz), (k1, tz)] {
            let c = ii + nx * kk;
            let w = wx * wz;
            if w > 0.0 && !map.solid[c] {
                sum += w * map.values[c];
                wsum += w;
            }
        }
    }
    Some(if wsum > 0.0 {
        sum / wsum
    } else {
        map.values[i + nx * k]
    })
}

/// Raster squares of `RASTER_PX` pixels over the view, each row's equal colours merged.
fn raster_patches(
    map: &FieldMap,
    nx: usize,
    nz: usize,
    view: View,
    plot: (u32, u32),
    bands: &Bands,
) -> Vec<Patch> {
    let s = map.length_scale_m;
    let (ox, oz) = map.origin_m;
    let (cols, rows) = (
        (plot.0 / RASTER_PX).max(1) as usize,
        (plot.1 / RASTER_PX).max(1) as usize,
    );
    let (dx, dz) = (
        (view.0 .1 - view.0 .0) / cols as f64,
        (view.1 .1 - view.1 .0) / rows as f64,
    );
    let mut patches = Vec::new();
    for r in 0..rows {
        let (z0, z1) = (view.1 .0 + r as f64 * dz, view.1 .0 + (r + 1) as f64 * dz);
        let mut run: Option<Patch> = None;
        for c in 0..cols {
            let (x0, x1) = (view.0 .0 + c as f64 * dx, view.0 .0 + (c + 1) as f64 * dx);
            let (xm, zm) = (ox + 0.5 * (x0 + x1) * s, oz + 0.5 * (z0 + z1) * s);
            let colour = sample(map, nx, nz, xm, zm).map_or(SOLID_GREY, |v| bands.colour(v));
            match run.as_mut() {
                Some(p) if p.colour == colour => p.x1 = x1,
                _ => {
                    patches.extend(run.take());
                    run = Some(Patch {
                        x0,
                        x1,
                        z0,
                        z1,
                        colour,
                    });
                }
            }
        }
        patches.extend(run);
    }
    patches
}

/// One rectangle per cell (adjacent equal colours of a row merged), as the grid holds it.
fn cell_patches(map: &FieldMap, nx: usize, nz: usize, view: View, bands: &Bands) -> Vec<Patch> {
    let s = map.length_scale_m;
    let (ox, oz) = map.origin_m;
    let sx = |x: f64| (x - ox) / s;
    let sz = |z: f64| (z - oz) / s;
    let in_view = |i: usize, k: usize| {
        sx(map.xf[i + 1]) > view.0 .0
            && sx(map.xf[i]) < view.0 .1
            && sz(map.zf[k + 1]) > view.1 .0
            && sz(map.zf[k]) < view.1 .1
    };
    let mut patches = Vec::new();
    for k in 0..nz {
        let mut run: Option<Patch> = None;
        for i in 0..nx {
            if !in_view(i, k) {
                continue;
            }
            let c = i + nx * k;
            let colour = if map.solid[c] {
                SOLID_GREY
            } else {
                bands.colour(map.values[c])
            };
            let (x0, x1) = (
                sx(map.xf[i]).max(view.0 .0),
                sx(map.xf[i + 1]).min(view.0 .1),
            );
            match run.as_mut() {
                Some(p) if p.colour == colour && (p.x1 - x0).abs() < 1e-12 => p.x1 = x1,
                _ => {
                    if let Some(p) = run.take() {
                        patches.push(p);
                    }
                    run = Some(Patch {
                        x0,
                        x1,
                        z0: sz(map.zf[k]).max(view.1 .0),
                        z1: sz(map.zf[k + 1]).min(view.1 .1),
                        colour,
                    });
                }
            }
        }
        if let Some(p) = run {
            patches.push(p);
        }
    }
    patches
}

fn validate(map: &FieldMap) -> Result<(usize, usize), ReportError> {
    let bad = |m: String| ReportError::Input {
        what: map.title.clone(),
        message: m,
    };
    if map.xf.len() < 2 || map.zf.len() < 2 {
        return Err(bad("need at least two faces in x and z".into()));
    }
    let (nx, nz) = (map.xf.len() - 1, map.zf.len() - 1);
    if map.values.len() != nx * nz || map.solid.len() != nx * nz {
        return Err(bad(format!(
            "grid {nx}x{nz} needs {} values and mask entries, got {} and {}",
            nx * nz,
            map.values.len(),
            map.solid.len()
        )));
    }
    if map.xf.windows(2).any(|w| w[1] <= w[0]) || map.zf.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("face coordinates must increase strictly".into()));
    }
    if !(map.length_scale_m > 0.0) {
        return Err(bad("length scale must be positive".into()));
    }
    if let Some(c) = (0..nx * nz).find(|&c| !map.solid[c] && !map.values[c].is_finite()) {
        return Err(bad(format!(
            "non-finite value {} in fluid cell {c} (i {}, k {})",
            map.values[c],
            c % nx,
            c / nx
        )));
    }
    Ok((nx, nz))
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &FieldMap,
    view: ((f64, f64), (f64, f64)),
    bands: &Bands,
    patches: &[Patch],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (_, bar) = root.split_horizontally(w.saturating_sub(BAR_PX));
    let mut cc = chart(root, map, view)?;
    cc.configure_mesh()
        .disable_mesh()
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .label_style((font::FAMILY, 15))
        .axis_desc_style((font::FAMILY, 17))
        .draw()?;
    cc.draw_series(
        patches
            .iter()
            .map(|p| Rectangle::new([(p.x0, p.z0), (p.x1, p.z1)], p.colour.filled())),
    )?;
    if let Some(line) = &map.surface {
        let (ox, oz) = map.origin_m;
        let s = map.length_scale_m;
        let pts: Vec<(f64, f64)> = line
            .iter()
            .map(|&(x, z)| ((x - ox) / s, (z - oz) / s))
            .filter(|(x, _)| (view.0 .0..=view.0 .1).contains(x))
            .collect();
        // A white line edged in black reads on every band.
        cc.draw_series(LineSeries::new(pts.clone(), BLACK.stroke_width(4)))?;
        cc.draw_series(LineSeries::new(pts, WHITE.stroke_width(2)))?;
    }
    draw_colour_bar(&bar, bands, &map.bar_label)
}

/// Width of the colour bar's column [px].
const BAR_PX: u32 = 120;

/// A chart in scaled x, z coordinates.
type MapChart<'b, DB> = ChartContext<
    'b,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The map's chart (caption, margins, label areas) on the canvas left of the colour bar.
fn chart<'b, DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &FieldMap,
    view: View,
) -> Result<MapChart<'b, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = root.dim_in_pixel();
    let (main, _) = root.split_horizontally(w.saturating_sub(BAR_PX));
    ChartBuilder::on(&main)
        .caption(&map.title, (font::FAMILY, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(view.0 .0..view.0 .1, view.1 .0..view.1 .1)
}

/// Vertical colour bar for banded scales, in its own drawing area.
pub(crate) fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bands: &Bands,
    label: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut cb = ChartBuilder::on(area)
        .margin_top(50)
        .margin_bottom(62)
        .margin_right(8)
        .y_label_area_size(62)
        .caption(label, (font::FAMILY, 17))
        .build_cartesian_2d(0.0..1.0, bands.lo..bands.hi)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(bands.levels.min(12) + 1)
        .label_style((font::FAMILY, 14))
        .draw()?;
    cb.draw_series((0..bands.levels).map(|b| {
        Rectangle::new(
            [(0.0, bands.edge(b)), (1.0, bands.edge(b + 1))],
            bands.band_colour(b).filled(),
        )
    }))?;
    Ok(())
}

struct MapPicture<'a> {
    map: &'a FieldMap<'a>,
    view: ((f64, f64), (f64, f64)),
    bands: &'a Bands,
    patches: &'a [Patch],
}

impl Picture for MapPicture<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        draw(root, self.map, self.view, self.bands, self.patches)
    }
}
