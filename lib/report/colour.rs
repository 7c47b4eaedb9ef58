//! Colour scales for field maps: plotters' perceptually ordered viridis map and a banded
//! (filled contour) lookup over it.

use plotters::style::RGBColor;

/// Colour at `t` in [0, 1] (clamped; non-finite reads 0) on plotters' viridis map.
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    plotters::style::colors::colormaps::ViridisRGB::get_color(t)
}

/// Banded colour scale from `lo` to `hi` with `levels` bands (a filled contour look).
#[derive(Clone, Copy, Debug)]
pub struct Bands {
    pub lo: f64,
    pub hi: f64,
    pub levels: usize,
}

impl Bands {
    /// Band index of `v` (values outside the range go to the end bands).
    pub fn band(&self, v: f64) -> usize {
        let t = (v - self.lo) / (self.hi - self.lo);
        ((t * self.levels as f64).floor().max(0.0) as usize).min(self.levels - 1)
    }
    /// Colour of band `b`: the band's midpoint on the sequential map.
    pub fn band_colour(&self, b: usize) -> RGBColor {
        viridis((b as f64 + 0.5) / self.levels as f64)
    }
    pub fn colour(&self, v: f64) -> RGBColor {
        self.band_colour(self.band(v))
    }
    /// Lower edge of band `b` in field units.
    pub fn edge(&self, b: usize) -> f64 {
        self.lo + (self.hi - self.lo) * b as f64 / self.levels as f64
    }
}
