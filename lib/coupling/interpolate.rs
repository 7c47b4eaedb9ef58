//! Fluid quantities at a particle from the staggered MAC grid.
//!
//! u lives on x-faces at (xf\[i\], zc\[k\]) (index `i + (nx+1)*k`), w on z-faces at (xc\[i\], zf\[k\])
//! (index `i + nx*k`), p at cell centres. A component is interpolated bilinearly on the
//! non-uniform grid between the two faces of the particle's cell along its own direction and the
//! two nearest face rows across it. Where the row across lies outside the domain or inside a solid,
//! an [`Edge`] rule replaces it: `Wall` puts a node of value 0 on the wall itself (no-slip, so a
//! field vanishing linearly at the wall is reproduced exactly), `Hold` keeps the particle's own row
//! (zero gradient: symmetry top, inlet/outlet). A particle whose centre lies in a solid cell sees 0.
//!
//! The pressure gradient is formed on the faces (central difference between cell centres), copied
//! from the next interior face on faces touching a boundary or a solid, and interpolated like the
//! velocity with `Hold` everywhere. Both are exact for linear fields.

use crate::coupling::error::{check_len, CouplingError};
use crate::mesh::{locate_1d, Grid};
use rayon::prelude::*;

/// What replaces a missing stencil row at a domain edge or a solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// A node of value 0 on the wall (no-slip).
    Wall,
    /// The particle's own row is held (zero gradient).
    Hold,
}

/// Edge rules per boundary (docs/design.md §3: inlet velocity, outlet outflow, ground no-slip, top
/// symmetry; buildings no-slip).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeRules {
    pub inlet: Edge,
    pub outlet: Edge,
    pub ground: Edge,
    pub top: Edge,
    pub solid: Edge,
}

impl EdgeRules {
    /// For velocities: walls no-slip, the rest zero-gradient.
    pub const VELOCITY: EdgeRules = EdgeRules {
        inlet: Edge::Hold,
        outlet: Edge::Hold,
        ground: Edge::Wall,
        top: Edge::Hold,
        solid: Edge::Wall,
    };
    /// For the pressure gradient: zero-gradient everywhere.
    pub const GRADIENT: EdgeRules = EdgeRules {
        inlet: Edge::Hold,
        outlet: Edge::Hold,
        ground: Edge::Hold,
        top: Edge::Hold,
        solid: Edge::Hold,
    };
}

impl Default for EdgeRules {
    fn default() -> Self {
        EdgeRules::VELOCITY
    }
}

/// Which staggered component: u on x-faces or w on z-faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    U,
    W,
}

/// Stateless interpolation routines (the grid and fields are passed in).
pub struct StaggeredInterpolator;

impl StaggeredInterpolator {
    /// Value of a face field of `comp` at (x, z) \[m\]; None outside the domain.
    pub fn at(
        grid: &Grid,
        field: &[f64],
        comp: Component,
        rules: &EdgeRules,
        x: f64,
        z: f64,
    ) -> Option<f64> {
        let ic = locate_1d(&grid.xf, x)?;
        let kc = locate_1d(&grid.zf, z)?;
        Some(Self::at_cell(grid, field, comp, rules, x, z, ic, kc))
    }

    /// As [`StaggeredInterpolator::at`] with the cell (ic, kc) holding (x, z) already known.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn at_cell(
        grid: &Grid,
        field: &[f64],
        comp: Component,
        rules: &EdgeRules,
        x: f64,
        z: f64,
        ic: usize,
        kc: usize,
    ) -> f64 {
        let (nx, nz) = (grid.nx(), grid.nz());
        if grid.is_solid(ic, kc) {
            return 0.0;
        }
        // (a, b): a along the component, b across it
        let (af, bf, a, b, ca, cb, na, nb, low, high) = match comp {
            Component::U => (
                &grid.xf,
                &grid.zf,
                x,
                z,
                ic,
                kc,
                nx,
                nz,
                rules.ground,
                rules.top,
            ),
            Component::W => (
                &grid.zf,
                &grid.xf,
                z,
                x,
                kc,
                ic,
                nz,
                nx,
                rules.inlet,
                rules.outlet,
            ),
        };
        let node = |ia: usize, ib: usize| match comp {
            Component::U => ia + (nx + 1) * ib,
            Component::W => ib + nx * ia,
        };
        let solid_ab = |ja: isize, jb: usize| -> bool {
            // a cell outside the domain along a counts as solid for "inside a wall" tests
            if ja < 0 || ja as usize >= na {
                return true;
            }
            match comp {
                Component::U => grid.is_solid(ja as usize, jb),
                Component::W => grid.is_solid(jb, ja as usize),
            }
        };
        let centre = |j: usize| 0.5 * (bf[j] + bf[j + 1]);
        let bc = centre(cb);
        let above = b >= bc;
        let column = |ia: usize| -> f64 {
            let v_c = field[node(ia, cb)];
            let (pos_o, v_o) = if above && cb + 1 >= nb || !above && cb == 0 {
                let rule = if above { high } else { low };
                match rule {
                    Edge::Wall => (if above { bf[nb] } else { bf[0] }, 0.0),
                    Edge::Hold => return v_c,
                }
            } else {
                let ob = if above { cb + 1 } else { cb - 1 };
                let inside = solid_ab(ia as isize - 1, ob) && solid_ab(ia as isize, ob);
                if inside {
                    match rules.solid {
                        Edge::Wall => (bf[cb.max(ob)], 0.0),
                        Edge::Hold => return v_c,
                    }
                } else {
                    (centre(ob), field[node(ia, ob)])
                }
            };
            let t = (b - bc) / (pos_o - bc);
            v_c + t * (v_o - v_c)
        };
        let ta = (a - af[ca]) / (af[ca + 1] - af[ca]);
        (1.0 - ta) * column(ca) + ta * column(ca + 1)
    }
}

/// grad p on the faces [Pa/m], reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct PressureGradient {
    /// dp/dx on x-faces, `i + (nx+1)*k`.
    pub gx: Vec<f64>,
    /// dp/dz on z-faces, `i + nx*k`.
    pub gz: Vec<f64>,
    raw_x: Vec<f64>,
    raw_z: Vec<f64>,
    ok_x: Vec<bool>,
    ok_z: Vec<bool>,
}

impl PressureGradient {
    /// Form the face gradients of the cell-centred pressure `p` \[Pa\] (length nx*nz).
    pub fn update(&mut self, grid: &Grid, p: &[f64]) -> Result<(), CouplingError> {
        let (nx, nz) = (grid.nx(), grid.nz());
        check_len("pressure gradient", "p", p.len(), nx * nz)?;
        let nfx = (nx + 1) * nz;
        let nfz = nx * (nz + 1);
        self.raw_x.resize(nfx, 0.0);
        self.ok_x.resize(nfx, false);
        self.raw_z.resize(nfz, 0.0);
        self.ok_z.resize(nfz, false);
        self.raw_x
            .par_iter_mut()
            .zip(self.ok_x.par_iter_mut())
            .enumerate()
            .for_each(|(f, (g, ok))| {
                let (i, k) = (f % (nx + 1), f / (nx + 1));
                *ok = i > 0 && i < nx && !grid.is_solid(i - 1, k) && !grid.is_solid(i, k);
                *g = if *ok {
                    (p[i + nx * k] - p[i - 1 + nx * k]) / (grid.xc(i) - grid.xc(i - 1))
                } else {
                    0.0
                };
            });
        self.raw_z
            .par_iter_mut()
            .zip(self.ok_z.par_iter_mut())
            .enumerate()
            .for_each(|(f, (g, ok))| {
                let (i, k) = (f % nx, f / nx);
                *ok = k > 0 && k < nz && !grid.is_solid(i, k - 1) && !grid.is_solid(i, k);
                *g = if *ok {
                    (p[i + nx * k] - p[i + nx * (k - 1)]) / (grid.zc(k) - grid.zc(k - 1))
                } else {
                    0.0
                };
            });
        // faces without two fluid neighbours take the next interior face on their fluid side
        let (rx, okx) = (&self.raw_x, &self.ok_x);
        self.gx.resize(nfx, 0.0);
        self.gx.par_iter_mut().enumerate().for_each(|(f, g)| {
            let (i, k) = (f % (nx + 1), f / (nx + 1));
            *g = if okx[f] {
                rx[f]
            } else if i < nx && !grid.is_solid(i, k) && okx[f + 1] {
                rx[f + 1]
            } else if i > 0 && !grid.is_solid(i - 1, k) && okx[f - 1] {
                rx[f - 1]
            } else {
                0.0
            };
        });
        let (rz, okz) = (&self.raw_z, &self.ok_z);
        self.gz.resize(nfz, 0.0);
        self.gz.par_iter_mut().enumerate().for_each(|(f, g)| {
            let (i, k) = (f % nx, f / nx);
            *g = if okz[f] {
                rz[f]
            } else if k < nz && !grid.is_solid(i, k) && okz[f + nx] {
                rz[f + nx]
            } else if k > 0 && !grid.is_solid(i, k - 1) && okz[f - nx] {
                rz[f - nx]
            } else {
                0.0
            };
        });
        if let Some(f) = self.gx.iter().position(|g| !g.is_finite()) {
            return Err(CouplingError::NonFinite {
                step: "pressure gradient",
                quantity: "dp/dx",
                value: self.gx[f],
                location: format!("x-face {f}"),
            });
        }
        if let Some(f) = self.gz.iter().position(|g| !g.is_finite()) {
            return Err(CouplingError::NonFinite {
                step: "pressure gradient",
                quantity: "dp/dz",
                value: self.gz[f],
                location: format!("z-face {f}"),
            });
        }
        Ok(())
    }

    /// (dp/dx, dp/dz) at (x, z); None outside the domain.
    pub fn at(&self, grid: &Grid, x: f64, z: f64) -> Option<[f64; 2]> {
        let (ic, kc) = grid.locate(x, z)?;
        Some(self.at_cell(grid, x, z, ic, kc))
    }

    /// As [`PressureGradient::at`] with the cell (ic, kc) holding (x, z) already known.
    #[inline]
    pub fn at_cell(&self, grid: &Grid, x: f64, z: f64, ic: usize, kc: usize) -> [f64; 2] {
        let r = &EdgeRules::GRADIENT;
        [
            StaggeredInterpolator::at_cell(grid, &self.gx, Component::U, r, x, z, ic, kc),
            StaggeredInterpolator::at_cell(grid, &self.gz, Component::W, r, x, z, ic, kc),
        ]
    }
}
