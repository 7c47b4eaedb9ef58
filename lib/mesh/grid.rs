//! The structured tensor-product grid in the x-z plane (x downwind, z up), with a solid mask.
//!
//! Cells are indexed `c = i + nx * k` (i along x, k along z). Face coordinates are stored, cell
//! centres and widths are derived. The spanwise (y) depth of the slab is `span_m`; a cell's volume
//! is `dx * dz * span_m` (docs/design.md §3, "DEM slab").

/// Which side of the domain a boundary face lies on, or a solid (building) wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Patch {
    /// x = x_min: velocity inlet (Table 2).
    Inlet,
    /// x = x_max: outflow (zero gradient, fixed pressure).
    Outlet,
    /// z = 0: no-slip ground with wall functions.
    Ground,
    /// z = z_max: symmetry.
    Top,
    /// A face between a fluid cell and a solid (building) cell: no-slip with wall functions.
    Building,
}

impl Patch {
    pub const ALL: [Patch; 5] = [
        Patch::Inlet,
        Patch::Outlet,
        Patch::Ground,
        Patch::Top,
        Patch::Building,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Patch::Inlet => "inlet",
            Patch::Outlet => "outlet",
            Patch::Ground => "ground",
            Patch::Top => "top",
            Patch::Building => "building",
        }
    }
}

/// Orientation of a face relative to the fluid cell that owns it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    West,
    East,
    South,
    North,
}

/// A boundary face: the fluid cell it closes and on which side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryFace {
    pub cell: usize,
    pub side: Side,
    pub patch: Patch,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Face x-coordinates [m], strictly increasing, length nx + 1.
    pub xf: Vec<f64>,
    /// Face z-coordinates [m], strictly increasing, length nz + 1.
    pub zf: Vec<f64>,
    /// true where the cell lies inside the building; length nx * nz.
    pub solid: Vec<bool>,
    /// Spanwise depth of the slab W [m] (cell volume dx * dz * W).
    pub span_m: f64,
}

impl Grid {
    /// A grid from face coordinates with no solid cells.
    pub fn new(xf: Vec<f64>, zf: Vec<f64>, span_m: f64) -> Self {
        assert!(
            xf.len() >= 2 && zf.len() >= 2,
            "a grid needs at least one cell each way"
        );
        assert!(xf.windows(2).all(|w| w[1] > w[0]) && zf.windows(2).all(|w| w[1] > w[0]));
        let n = (xf.len() - 1) * (zf.len() - 1);
        Grid {
            xf,
            zf,
            solid: vec![false; n],
            span_m,
        }
    }

    /// Uniform grid of nx x nz cells over [0, lx] x [0, lz].
    pub fn uniform(nx: usize, nz: usize, lx: f64, lz: f64, span_m: f64) -> Self {
        let xf = (0..=nx).map(|i| lx * i as f64 / nx as f64).collect();
        let zf = (0..=nz).map(|k| lz * k as f64 / nz as f64).collect();
        Self::new(xf, zf, span_m)
    }

    #[inline]
    pub fn nx(&self) -> usize {
        self.xf.len() - 1
    }
    #[inline]
    pub fn nz(&self) -> usize {
        self.zf.len() - 1
    }
    #[inline]
    pub fn n_cells(&self) -> usize {
        self.nx() * self.nz()
    }
    #[inline]
    pub fn idx(&self, i: usize, k: usize) -> usize {
        i + self.nx() * k
    }
    #[inline]
    pub fn dx(&self, i: usize) -> f64 {
        self.xf[i + 1] - self.xf[i]
    }
    #[inline]
    pub fn dz(&self, k: usize) -> f64 {
        self.zf[k + 1] - self.zf[k]
    }
    #[inline]
    pub fn xc(&self, i: usize) -> f64 {
        0.5 * (self.xf[i] + self.xf[i + 1])
    }
    #[inline]
    pub fn zc(&self, k: usize) -> f64 {
        0.5 * (self.zf[k] + self.zf[k + 1])
    }
    /// Cell volume dx * dz * W [m^3].
    #[inline]
    pub fn volume(&self, i: usize, k: usize) -> f64 {
        self.dx(i) * self.dz(k) * self.span_m
    }
    #[inline]
    pub fn is_solid(&self, i: usize, k: usize) -> bool {
        self.solid[self.idx(i, k)]
    }

    /// Mark every cell whose centre lies inside the box [x0, x1] x [z0, z1] as solid.
    pub fn mark_solid_box(&mut self, x0: f64, x1: f64, z0: f64, z1: f64) {
        for k in 0..self.nz() {
            for i in 0..self.nx() {
                let (x, z) = (self.xc(i), self.zc(k));
                if x > x0 && x < x1 && z > z0 && z < z1 {
                    let c = self.idx(i, k);
                    self.solid[c] = true;
                }
            }
        }
    }

    /// Index of the cell containing (x, z), or None outside the domain.
    pub fn locate(&self, x: f64, z: f64) -> Option<(usize, usize)> {
        let i = locate_1d(&self.xf, x)?;
        let k = locate_1d(&self.zf, z)?;
        Some((i, k))
    }

    /// Every boundary face of the fluid region, tagged with its patch. Domain edges come first in
    /// cell order, then building faces; the order is deterministic.
    pub fn boundary_faces(&self) -> Vec<BoundaryFace> {
        let (nx, nz) = (self.nx(), self.nz());
        let mut out = Vec::new();
        for k in 0..nz {
            for i in 0..nx {
                if self.is_solid(i, k) {
                    continue;
                }
                let cell = self.idx(i, k);
                let mut push = |side, patch| out.push(BoundaryFace { cell, side, patch });
                if i == 0 {
                    push(Side::West, Patch::Inlet);
                } else if self.is_solid(i - 1, k) {
                    push(Side::West, Patch::Building);
                }
                if i == nx - 1 {
                    push(Side::East, Patch::Outlet);
                } else if self.is_solid(i + 1, k) {
                    push(Side::East, Patch::Building);
                }
                if k == 0 {
                    push(Side::South, Patch::Ground);
                } else if self.is_solid(i, k - 1) {
                    push(Side::South, Patch::Building);
                }
                if k == nz - 1 {
                    push(Side::North, Patch::Top);
                } else if self.is_solid(i, k + 1) {
                    push(Side::North, Patch::Building);
                }
            }
        }
        out
    }
}

/// Index of the interval of sorted `faces` that holds `x` (the last interval is closed).
pub fn locate_1d(faces: &[f64], x: f64) -> Option<usize> {
    let n = faces.len() - 1;
    if !(x >= faces[0] && x <= faces[n]) {
        return None;
    }
    let j = faces.partition_point(|&f| f <= x);
    Some(j.saturating_sub(1).min(n - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_and_volume() {
        let g = Grid::uniform(4, 2, 4.0, 2.0, 0.5);
        assert_eq!(g.locate(0.0, 0.0), Some((0, 0)));
        assert_eq!(g.locate(3.99, 1.5), Some((3, 1)));
        assert_eq!(g.locate(4.0, 2.0), Some((3, 1)));
        assert_eq!(g.locate(4.01, 1.0), None);
        assert!((g.volume(1, 1) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn building_faces_are_tagged() {
        let mut g = Grid::uniform(4, 4, 4.0, 4.0, 1.0);
        g.mark_solid_box(1.0, 2.0, 0.0, 2.0);
        let faces = g.boundary_faces();
        let building = faces.iter().filter(|f| f.patch == Patch::Building).count();
        // two west/east faces each side of a 1x2 block, plus its roof
        assert_eq!(building, 5);
        let ground = faces.iter().filter(|f| f.patch == Patch::Ground).count();
        assert_eq!(ground, 3);
    }
}
