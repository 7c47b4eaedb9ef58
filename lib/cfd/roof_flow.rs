//! Figures of a steady flow over the stepped roof, read the way `benches/peers/openfoam/run.py`
//! reads OpenFOAM's: cell-centre velocities, bilinear between fluid cell centres (renormalised
//! over the fluid corners next to a wall), the line z = 1.05 H over x/H = 0..3 (601 points, x
//! from the lower roof's windward wall), the recirculation zones on it and the drag on the
//! building.

use crate::cfd::turbulence::wall::shear_coefficient;
use crate::cfd::FlowState;
use crate::mesh::Grid;

/// x/H of the profiles (from the windward wall).
pub const PROFILE_XH: [f64; 6] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0];

/// The lower roof in the scene's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoofFrame {
    /// Windward wall of the lower roof [m].
    pub x_windward_m: f64,
    /// Lower roof height H [m].
    pub h_m: f64,
    /// Lower roof length [m] (the step wall is at x_windward + this).
    pub lower_length_m: f64,
    /// U0 = inlet u at z = H [m/s] (Fig. 13's reference).
    pub u0_m_s: f64,
}

impl RoofFrame {
    /// x/H at the step wall (3 for the paper's roof).
    pub fn step_xh(&self) -> f64 {
        self.lower_length_m / self.h_m
    }
}

/// Cell-centred x-velocity with bilinear interpolation between fluid cell centres (as run.py).
pub struct CellSampler<'a> {
    grid: &'a Grid,
    xc: Vec<f64>,
    zc: Vec<f64>,
    values: Vec<f64>,
}

impl<'a> CellSampler<'a> {
    /// Cell-centre u [m/s] of `state` (mean of the two x-faces).
    pub fn u(grid: &'a Grid, state: &FlowState) -> Self {
        let (nx, nz) = (grid.nx(), grid.nz());
        let mut values = vec![0.0; nx * nz];
        for k in 0..nz {
            for i in 0..nx {
                values[i + nx * k] = state.cell_velocity(i, k).0;
            }
        }
        Self::new(grid, values)
    }
    pub fn new(grid: &'a Grid, values: Vec<f64>) -> Self {
        CellSampler {
            xc: (0..grid.nx()).map(|i| grid.xc(i)).collect(),
            zc: (0..grid.nz()).map(|k| grid.zc(k)).collect(),
            grid,
            values,
        }
    }
    /// Value at (x, z) [m]; NaN if all four surrounding centres are solid.
    pub fn at(&self, x: f64, z: f64) -> f64 {
        let (nx, nz) = (self.grid.nx(), self.grid.nz());
        let i =
            (self.xc.partition_point(|&c| c < x) as isize - 1).clamp(0, nx as isize - 2) as usize;
        let k =
            (self.zc.partition_point(|&c| c < z) as isize - 1).clamp(0, nz as isize - 2) as usize;
        let tx = ((x - self.xc[i]) / (self.xc[i + 1] - self.xc[i])).clamp(0.0, 1.0);
        let tz = ((z - self.zc[k]) / (self.zc[k + 1] - self.zc[k])).clamp(0.0, 1.0);
        let corners = [
            (i, k, (1.0 - tx) * (1.0 - tz)),
            (i + 1, k, tx * (1.0 - tz)),
            (i, k + 1, (1.0 - tx) * tz),
            (i + 1, k + 1, tx * tz),
        ];
        let (mut sw, mut sv) = (0.0, 0.0);
        for (ii, kk, w) in corners {
            if !self.grid.is_solid(ii, kk) {
                sw += w;
                sv += w * self.values[ii + nx * kk];
            }
        }
        if corners
            .iter()
            .all(|&(ii, kk, _)| self.grid.is_solid(ii, kk))
        {
            return f64::NAN;
        }
        // All fluid corners at zero weight (the point sits on a fluid-solid line): their mean.
        if sw <= 0.0 {
            let fl: Vec<f64> = corners
                .iter()
                .filter(|&&(ii, kk, _)| !self.grid.is_solid(ii, kk))
                .map(|&(ii, kk, _)| self.values[ii + nx * kk])
                .collect();
            return fl.iter().sum::<f64>() / fl.len() as f64;
        }
        sv / sw
    }
}

/// Figures on the line z = 1.05 H over the lower roof and the profiles.
#[derive(Clone, Debug, PartialEq)]
pub struct RoofFigures {
    /// x/H of the line samples (0..step, 601 points).
    pub line_xh: Vec<f64>,
    pub line_u: Vec<f64>,
    /// A stretch of u < 0 starting at x/H <= 0.5.
    pub separated: bool,
    pub bubble_start_xh: Option<f64>,
    /// End of that stretch (linear zero crossing); None if separated and not reattached on the
    /// line, or not separated.
    pub reattachment_xh: Option<f64>,
    pub min_u_mid: f64,
    pub mean_u_mid: f64,
    /// Step vortex: min u/U0 on the line over the last 0.5 H before the step wall, where, and
    /// the start of the reversed stretch that ends at the wall (its extent is step - start).
    pub vortex_min_u: f64,
    pub vortex_at_xh: f64,
    pub vortex_start_xh: Option<f64>,
    /// Min u/U0 over the whole line (the monitored quantity).
    pub min_u_line: f64,
    /// (x/H, [(z/H, u/U0)]) at `PROFILE_XH`.
    pub profiles: Vec<(f64, Vec<(f64, f64)>)>,
}

impl RoofFigures {
    pub fn vortex_extent_h(&self, step_xh: f64) -> Option<f64> {
        self.vortex_start_xh.map(|s| step_xh - s)
    }
}

/// u/U0 on the monitored line z = 1.05 H, x/H = 0..step (601 points).
pub fn line_u(s: &CellSampler, f: &RoofFrame) -> (Vec<f64>, Vec<f64>) {
    let step = f.step_xh();
    let xh: Vec<f64> = (0..=600).map(|j| step * j as f64 / 600.0).collect();
    let z = 1.05 * f.h_m;
    let u = xh
        .iter()
        .map(|&x| s.at(f.x_windward_m + x * f.h_m, z) / f.u0_m_s)
        .collect();
    (xh, u)
}

pub fn roof_figures(grid: &Grid, state: &FlowState, f: &RoofFrame) -> RoofFigures {
    let s = CellSampler::u(grid, state);
    let (xh, ur) = line_u(&s, f);
    let step = f.step_xh();
    let n = xh.len();
    // The zones of reversed flow, found as the profile stage finds them on its probe line.
    let rec = crate::profile::recirculation::zones_on(&xh, &ur, step, 0.05);
    let bubble = rec.leading_edge_bubble.as_ref();
    // A zone still open at the step (end = step exactly) has not reattached on the roof.
    let reattach = bubble
        .filter(|z| z.end_x_over_h < step)
        .map(|z| z.end_x_over_h);
    let mid: Vec<f64> = (0..n)
        .filter(|&j| xh[j] >= 1.0 && xh[j] <= 2.5)
        .map(|j| ur[j])
        .collect();
    let (mut vmin, mut vat) = (f64::INFINITY, step);
    for j in 0..n {
        if xh[j] >= step - 0.5 && ur[j] < vmin {
            vmin = ur[j];
            vat = xh[j];
        }
    }
    // The reversed stretch ending at the wall: reversed at the last or the last-but-one sample.
    let vortex_start = rec
        .step_vortex
        .as_ref()
        .filter(|z| z.end_x_over_h >= xh[n - 2])
        .map(|z| z.start_x_over_h);
    let profiles = PROFILE_XH
        .iter()
        .map(|&px| {
            let pts = (1..=200)
                .map(|j| {
                    let zh = 1.0 + 2.0 * j as f64 / 200.0;
                    (zh, s.at(f.x_windward_m + px * f.h_m, zh * f.h_m) / f.u0_m_s)
                })
                .collect();
            (px, pts)
        })
        .collect();
    RoofFigures {
        separated: bubble.is_some(),
        bubble_start_xh: bubble.map(|z| z.start_x_over_h),
        reattachment_xh: reattach,
        min_u_mid: mid.iter().copied().fold(f64::INFINITY, f64::min),
        mean_u_mid: mid.iter().sum::<f64>() / mid.len().max(1) as f64,
        vortex_min_u: vmin,
        vortex_at_xh: vat,
        vortex_start_xh: vortex_start,
        min_u_line: ur.iter().copied().fold(f64::INFINITY, f64::min),
        line_xh: xh,
        line_u: ur,
        profiles,
    }
}

/// Streamwise force on the building per metre of span [N/m]: pressure on its vertical faces
/// plus the wall-function shear on its horizontal faces (the viscous force on the vertical faces
/// is along z). `rho` [kg/m^3], `nu` [m^2/s]; `turbulent` selects the log-law wall shear.
pub fn building_drag(grid: &Grid, s: &FlowState, rho: f64, nu: f64, turbulent: bool) -> f64 {
    let (nx, nz) = (grid.nx(), grid.nz());
    let mut fx = 0.0;
    for k in 0..nz {
        for i in 0..nx {
            if grid.is_solid(i, k) {
                continue;
            }
            let c = i + nx * k;
            // Windward faces (building to the east) are pushed +x, leeward faces -x.
            if i + 1 < nx && grid.is_solid(i + 1, k) {
                fx += s.p[c] * grid.dz(k);
            }
            if i > 0 && grid.is_solid(i - 1, k) {
                fx -= s.p[c] * grid.dz(k);
            }
            let roof_below = k > 0 && grid.is_solid(i, k - 1);
            let ceiling_above = k + 1 < nz && grid.is_solid(i, k + 1);
            if roof_below || ceiling_above {
                let y = 0.5 * grid.dz(k);
                let coef = shear_coefficient(nu, y, turbulent.then_some(s.k[c]));
                let uc = s.cell_velocity(i, k).0;
                let n = roof_below as u8 + ceiling_above as u8;
                fx += n as f64 * rho * coef * uc * grid.dx(i);
            }
        }
    }
    fx
}
