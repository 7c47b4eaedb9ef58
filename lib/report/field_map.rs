//! Filled-contour (banded colour) map of a cell-centred field on a non-uniform tensor grid, with
//! solid cells drawn grey and a colour bar — the form of the paper's Fig. 13 (u/U0 contours).

use super::colour::Bands;
use super::{font, write_svg_and_png, Picture, ReportError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Grey of masked (solid) cells.
pub const SOLID_GREY: RGBColor = RGBColor(150, 150, 150);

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
    pub size: (u32, u32),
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
    let picture = MapPicture {
        map,
        view,
        bands: &bands,
        patches: &patches,
    };
    write_svg_and_png(&picture, map.size, stem)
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
    let (main, bar) = root.split_horizontally(w.saturating_sub(120));
    let mut cc = ChartBuilder::on(&main)
        .caption(&map.title, (font::FAMILY, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(view.0 .0..view.0 .1, view.1 .0..view.1 .1)?;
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
    draw_colour_bar(&bar, bands, &map.bar_label)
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
