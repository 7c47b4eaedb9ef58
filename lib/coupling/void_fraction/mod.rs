//! Particle volume fraction per cell, alpha_P (Eq. 13), and air fraction alpha_F (Eq. 14).
//!
//! A scheme gives each particle a small fixed set of (cell, weight) pairs whose weights sum to 1
//! (to round-off), plus an optional conservative smoothing of cell fields. The same weights (and the
//! same smoothing) carry the drag back to the air in [`crate::coupling::exchange`], so volume and
//! momentum are booked with one kernel (docs/design.md §3 "Coupling").
//!
//! Schemes, by name: `"divided"` (default; the sphere volume split among the cells its x-z
//! footprint overlaps, see [`divided`]) and `"diffused"` (the divided field smoothed by a
//! conservative diffusion of length scale sigma, see [`diffused`]).
//!
//! The spanwise coordinate y does not enter: the slab is spanwise periodic and one CFD cell spans
//! the whole width W (cell volume dx dz W, docs/design.md §3 "DEM slab").

pub mod diffused;
pub mod divided;

pub use diffused::Diffused;
pub use divided::Divided;

use crate::coupling::error::{check_len, CouplingError};
use crate::mesh::Grid;
use rayon::prelude::*;

/// Most cells one particle may touch: 3 along x times 3 along z.
pub const MAX_SLOTS: usize = 9;

/// Default floor of alpha_F (docs/design.md §3: alpha_min a scene key, default 0.3).
pub const DEFAULT_ALPHA_MIN: f64 = 0.3;

/// How a particle's weights were obtained; explicit so that lost volume is counted, never silent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParticleStatus {
    /// Every overlapped cell is fluid; weights are the plain overlap fractions.
    #[default]
    Fluid,
    /// Part of the footprint lay in solid cells; that share was given to the overlapped fluid cells
    /// in proportion to their overlap (volume conserved in the air).
    SolidCorrected,
    /// The whole footprint lay in solid cells; the volume went to the nearest fluid cell of the
    /// 3x3 neighbourhood of the centre's cell.
    Relocated,
    /// Inside a solid with no fluid cell in the 3x3 neighbourhood: no weight (counted).
    Buried,
    /// Centre outside the domain: no weight (the DEM removes such particles; counted).
    Outside,
    /// Footprint wider than the stencil (an error is returned).
    TooFine,
}

/// Per-particle kernel weights in reusable buffers (structure of arrays, `MAX_SLOTS` per particle).
#[derive(Clone, Debug, Default)]
pub struct KernelWeights {
    /// Cell index `i + nx*k` of slot s of particle p at `p*MAX_SLOTS + s`.
    pub cell: Vec<u32>,
    /// Weight of that slot (dimensionless, the used slots of a particle sum to 1).
    pub weight: Vec<f64>,
    /// Number of used slots per particle (0 for `Buried` and `Outside`).
    pub count: Vec<u8>,
    pub status: Vec<ParticleStatus>,
}

impl KernelWeights {
    pub fn n_particles(&self) -> usize {
        self.count.len()
    }

    /// Size the buffers for n particles; keeps the allocation when it is large enough.
    pub fn resize(&mut self, n: usize) {
        self.cell.resize(n * MAX_SLOTS, 0);
        self.weight.resize(n * MAX_SLOTS, 0.0);
        self.count.resize(n, 0);
        self.status.resize(n, ParticleStatus::Fluid);
    }

    /// The (cell, weight) pairs of particle p.
    pub fn slots(&self, p: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let b = p * MAX_SLOTS;
        let n = self.count[p] as usize;
        (b..b + n).map(move |s| (self.cell[s] as usize, self.weight[s]))
    }

    /// field\[cell\] += w * value\[p\] for every slot, in particle order (deterministic).
    pub fn scatter_add(&self, value: &[f64], field: &mut [f64]) {
        for (p, &v) in value.iter().enumerate() {
            for (c, w) in self.slots(p) {
                field[c] += w * v;
            }
        }
    }

    /// out\[p\] = sum over slots of w * field\[cell\], or `empty` for a particle without slots.
    pub fn gather(&self, field: &[f64], empty: f64, out: &mut [f64]) {
        out.par_iter_mut().enumerate().for_each(|(p, o)| {
            *o = if self.count[p] == 0 {
                empty
            } else {
                self.slots(p).map(|(c, w)| w * field[c]).sum()
            };
        });
    }
}

/// Work arrays of the smoothing operators, reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct SmoothScratch {
    pub(crate) phi: Vec<f64>,
    pub(crate) qx: Vec<f64>,
    pub(crate) qz: Vec<f64>,
    pub(crate) gx: Vec<f64>,
    pub(crate) gz: Vec<f64>,
}

/// A void-fraction scheme: per-particle weights plus a conservative smoothing of cell fields.
pub trait VoidFractionScheme: Send + Sync {
    fn name(&self) -> &'static str;

    /// Fill `out` with each particle's (cell, weight) pairs. Positions x, z \[m\], radii \[m\].
    fn weights(
        &self,
        grid: &Grid,
        x: &[f64],
        z: &[f64],
        radius: &[f64],
        out: &mut KernelWeights,
    ) -> Result<(), CouplingError> {
        divided::compute_weights(grid, x, z, radius, out)
    }

    /// Apply the scheme's smoothing to an extensive cell field (m^3, N, kg/s ...), conserving its
    /// sum over cells to round-off. The identity for `divided`.
    fn smooth(&self, grid: &Grid, field: &mut [f64], scratch: &mut SmoothScratch);
}

/// The schemes, selectable by name (dispatched once per call).
#[derive(Clone, Debug, PartialEq)]
pub enum VoidFractionModel {
    Divided(Divided),
    Diffused(Diffused),
}

impl Default for VoidFractionModel {
    fn default() -> Self {
        VoidFractionModel::Divided(Divided)
    }
}

crate::registry!(VoidFractionModel, "void-fraction scheme", [
    "divided" => VoidFractionModel::Divided(Divided),
    "diffused" => VoidFractionModel::Diffused(Diffused::default()),
]);

impl VoidFractionModel {
    pub fn scheme(&self) -> &dyn VoidFractionScheme {
        match self {
            VoidFractionModel::Divided(s) => s,
            VoidFractionModel::Diffused(s) => s,
        }
    }
}

/// Counts of the particle statuses and the volume booked, for diagnostics and balance checks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VoidStats {
    pub fluid: usize,
    pub solid_corrected: usize,
    pub relocated: usize,
    pub buried: usize,
    pub outside: usize,
    /// Sum of V_p over particles that received weights [m^3].
    pub volume_booked_m3: f64,
    /// Largest alpha_P over fluid cells (before the alpha_F floor).
    pub alpha_p_max: f64,
    /// Fluid cells where the floor alpha_min was applied.
    pub floored_cells: usize,
}

/// Cell fields of the void fraction and the particle-side values, in reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct VoidFraction {
    /// Particle volume per cell [m^3] (after smoothing).
    pub volume_m3: Vec<f64>,
    /// alpha_P per cell (Eq. 13); 0 in solid cells.
    pub alpha_p: Vec<f64>,
    /// alpha_F = max(1 - alpha_P, alpha_min) per cell (Eq. 14 with a floor); 1 in solid cells.
    pub alpha_f: Vec<f64>,
    /// alpha_F seen by each particle: the kernel-weighted mean of the cells' alpha_F (1 without
    /// weights). Enters Re (Eq. 7) and the dense-bed drag laws.
    pub alpha_f_particle: Vec<f64>,
    pub(crate) particle_volume: Vec<f64>,
    pub scratch: SmoothScratch,
}

/// Volume of a sphere of radius r [m^3].
#[inline]
pub fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

impl VoidFraction {
    /// Compute weights, alpha_P and alpha_F. `alpha_min` is the floor of alpha_F (default 0.3).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        model: &VoidFractionModel,
        grid: &Grid,
        x: &[f64],
        z: &[f64],
        radius: &[f64],
        alpha_min: f64,
        weights: &mut KernelWeights,
    ) -> Result<VoidStats, CouplingError> {
        let n = x.len();
        check_len("void fraction", "z", z.len(), n)?;
        check_len("void fraction", "radius", radius.len(), n)?;
        if !(0.0..1.0).contains(&alpha_min) {
            return Err(CouplingError::BadParameter {
                what: "alpha_min",
                message: format!("{alpha_min} must lie in [0, 1)"),
            });
        }
        let scheme = model.scheme();
        scheme.weights(grid, x, z, radius, weights)?;

        let nc = grid.n_cells();
        self.particle_volume.resize(n, 0.0);
        self.particle_volume
            .par_iter_mut()
            .zip(radius.par_iter())
            .for_each(|(v, &r)| *v = sphere_volume(r));
        self.volume_m3.clear();
        self.volume_m3.resize(nc, 0.0);
        weights.scatter_add(&self.particle_volume, &mut self.volume_m3);
        scheme.smooth(grid, &mut self.volume_m3, &mut self.scratch);

        self.alpha_p.resize(nc, 0.0);
        self.alpha_f.resize(nc, 1.0);
        let nx = grid.nx();
        let mut stats = VoidStats::default();
        for c in 0..nc {
            let (i, k) = (c % nx, c / nx);
            if grid.solid[c] {
                self.alpha_p[c] = 0.0;
                self.alpha_f[c] = 1.0;
                continue;
            }
            let ap = self.volume_m3[c] / grid.volume(i, k); // Eq. (13)
            self.alpha_p[c] = ap;
            stats.alpha_p_max = stats.alpha_p_max.max(ap);
            let af = 1.0 - ap; // Eq. (14)
            if af < alpha_min {
                stats.floored_cells += 1;
            }
            self.alpha_f[c] = af.max(alpha_min);
        }
        self.alpha_f_particle.resize(n, 1.0);
        weights.gather(&self.alpha_f, 1.0, &mut self.alpha_f_particle);

        for p in 0..n {
            match weights.status[p] {
                ParticleStatus::Fluid => stats.fluid += 1,
                ParticleStatus::SolidCorrected => stats.solid_corrected += 1,
                ParticleStatus::Relocated => stats.relocated += 1,
                ParticleStatus::Buried => stats.buried += 1,
                ParticleStatus::Outside => stats.outside += 1,
                ParticleStatus::TooFine => unreachable!("weights() returns the error first"),
            }
            if weights.count[p] > 0 {
                stats.volume_booked_m3 += self.particle_volume[p];
            }
        }
        Ok(stats)
    }

    /// Total particle volume held by the cells, sum of alpha_P * V_cell [m^3] (fixed order).
    pub fn total_volume(&self, grid: &Grid) -> f64 {
        let nx = grid.nx();
        (0..grid.n_cells())
            .map(|c| self.alpha_p[c] * grid.volume(c % nx, c / nx))
            .sum()
    }
}
