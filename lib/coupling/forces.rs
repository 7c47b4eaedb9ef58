//! Fluid forces on each particle: drag, pressure-gradient force and buoyancy (docs/design.md §3).
//!
//! The air solver puts gravity into the pressure: it solves Eq. (3) with p' = p - rho_F g.r, so
//! -alpha_F grad p + alpha_F rho_F g = -alpha_F grad p'. The force of the pressure on a particle is
//! -V_p grad p = -V_p grad p' + (-rho_F V_p g): the second term is the buoyancy (upward for g
//! downward), added here explicitly. With the -alpha_F grad p of Eq. (3) the air keeps the share
//! alpha_F of the pressure force and the particles take alpha_P through -V_p grad p, so the only
//! term the air must receive back is the drag (Eq. 5; see [`crate::coupling::exchange`]).
//!
//! Particles without kernel weights (outside the domain, buried in a solid) get no fluid force, so
//! that every force on a particle has its reaction in the air.

use crate::coupling::drag::{DragLaw, FluidProps};
use crate::coupling::error::{check_len, CouplingError};
use crate::coupling::interpolate::{Component, EdgeRules, PressureGradient, StaggeredInterpolator};
use crate::coupling::void_fraction::{sphere_volume, KernelWeights};
use crate::mesh::Grid;
use rayon::prelude::*;

/// Particle arrays the coupling reads (structure of arrays, SI units).
#[derive(Clone, Copy, Debug)]
pub struct ParticleState<'a> {
    /// Centre x \[m\].
    pub x: &'a [f64],
    /// Centre z \[m\].
    pub z: &'a [f64],
    /// Radius \[m\].
    pub radius: &'a [f64],
    /// Velocity [m/s] (x, y, z).
    pub v: [&'a [f64]; 3],
}

impl ParticleState<'_> {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    fn check(&self, step: &'static str) -> Result<(), CouplingError> {
        let n = self.len();
        check_len(step, "z", self.z.len(), n)?;
        check_len(step, "radius", self.radius.len(), n)?;
        check_len(step, "vx", self.v[0].len(), n)?;
        check_len(step, "vy", self.v[1].len(), n)?;
        check_len(step, "vz", self.v[2].len(), n)
    }
}

/// Per-particle fluid forces, reusable buffers (structure of arrays).
#[derive(Clone, Debug, Default)]
pub struct ParticleForces {
    /// Drag F_drag \[N\] (x, y, z) on the particle (Eq. 6 or the chosen law).
    pub drag: [Vec<f64>; 3],
    /// Secant drag coefficient beta [kg/s].
    pub beta: Vec<f64>,
    /// Diagonal of dF_drag/du_F [kg/s] (x, y, z).
    pub jac: [Vec<f64>; 3],
    /// Pressure-gradient force plus buoyancy, -V_p grad p' - rho_F V_p g \[N\] (x, z).
    pub pressure: [Vec<f64>; 2],
    /// Air velocity at the particle, interpolated mean plus any fluctuation [m/s] (x, z).
    pub u_fluid: [Vec<f64>; 2],
}

impl ParticleForces {
    fn resize(&mut self, n: usize) {
        for v in self.drag.iter_mut().chain(self.jac.iter_mut()) {
            v.resize(n, 0.0);
        }
        self.beta.resize(n, 0.0);
        for v in self.pressure.iter_mut().chain(self.u_fluid.iter_mut()) {
            v.resize(n, 0.0);
        }
    }

    /// Total fluid force on particle p \[N\] (x, z): drag + pressure-gradient force + buoyancy.
    pub fn total(&self, p: usize) -> [f64; 2] {
        [
            self.drag[0][p] + self.pressure[0][p],
            self.drag[2][p] + self.pressure[1][p],
        ]
    }

    /// Evaluate every particle's forces with drag law `L` (generic: monomorphised per law).
    ///
    /// `u`, `w`: staggered air velocity [m/s]; `grad`: face pressure gradient of p' (gravity
    /// removed); `alpha_f_particle`: alpha_F at each particle; `fluct`: optional turbulent
    /// fluctuation (x, y, z) [m/s] added to the air velocity; `gravity` = (g_x, g_z) [m/s^2];
    /// `rules`: edge rules of the velocity interpolation ([`EdgeRules::VELOCITY`] normally).
    #[allow(clippy::too_many_arguments)]
    pub fn compute<L: DragLaw>(
        &mut self,
        law: &L,
        fluid: &FluidProps,
        grid: &Grid,
        u: &[f64],
        w: &[f64],
        grad: &PressureGradient,
        weights: &KernelWeights,
        alpha_f_particle: &[f64],
        particles: &ParticleState,
        fluct: Option<[&[f64]; 3]>,
        gravity: [f64; 2],
        rules: &EdgeRules,
    ) -> Result<(), CouplingError> {
        let n = particles.len();
        let step = "particle forces";
        particles.check(step)?;
        check_len(step, "u", u.len(), (grid.nx() + 1) * grid.nz())?;
        check_len(step, "w", w.len(), grid.nx() * (grid.nz() + 1))?;
        check_len(step, "weights", weights.n_particles(), n)?;
        check_len(step, "alpha_f_particle", alpha_f_particle.len(), n)?;
        if let Some(f) = fluct {
            for c in f {
                check_len(step, "fluctuation", c.len(), n)?;
            }
        }
        self.resize(n);
        let [dx, dy, dz] = &mut self.drag;
        let [jx, jy, jz] = &mut self.jac;
        let [px, pz] = &mut self.pressure;
        let [ux, uz] = &mut self.u_fluid;
        (dx, dy, dz, &mut self.beta, jx, jy, jz, px, pz, ux, uz)
            .into_par_iter()
            .enumerate()
            .for_each(|(p, (dx, dy, dz, beta, jx, jy, jz, px, pz, ux, uz))| {
                let (x, z, r) = (particles.x[p], particles.z[p], particles.radius[p]);
                let cell = if weights.count[p] == 0 {
                    None
                } else {
                    grid.locate(x, z)
                };
                let Some((ic, kc)) = cell else {
                    *dx = 0.0;
                    *dy = 0.0;
                    *dz = 0.0;
                    *beta = 0.0;
                    *jx = 0.0;
                    *jy = 0.0;
                    *jz = 0.0;
                    *px = 0.0;
                    *pz = 0.0;
                    *ux = 0.0;
                    *uz = 0.0;
                    return;
                };
                let uf = StaggeredInterpolator::at_cell(grid, u, Component::U, rules, x, z, ic, kc);
                let wf = StaggeredInterpolator::at_cell(grid, w, Component::W, rules, x, z, ic, kc);
                let gp = grad.at_cell(grid, x, z, ic, kc);
                let f = fluct.map_or([0.0; 3], |f| [f[0][p], f[1][p], f[2][p]]);
                let air = [uf + f[0], f[1], wf + f[2]];
                *ux = air[0];
                *uz = air[2];
                let rel = [
                    air[0] - particles.v[0][p],
                    air[1] - particles.v[1][p],
                    air[2] - particles.v[2][p],
                ];
                let out = law.drag(fluid, 2.0 * r, alpha_f_particle[p], rel);
                *dx = out.force[0];
                *dy = out.force[1];
                *dz = out.force[2];
                *beta = out.beta;
                *jx = out.jac_diag[0];
                *jy = out.jac_diag[1];
                *jz = out.jac_diag[2];
                let vp = sphere_volume(r);
                // -V_p grad p' plus buoyancy -rho_F V_p g
                *px = -vp * gp[0] - fluid.rho * vp * gravity[0];
                *pz = -vp * gp[1] - fluid.rho * vp * gravity[1];
            });
        for (name, arr) in [
            ("drag x", &self.drag[0]),
            ("drag y", &self.drag[1]),
            ("drag z", &self.drag[2]),
            ("pressure force x", &self.pressure[0]),
            ("pressure force z", &self.pressure[1]),
        ] {
            if let Some(p) = arr.iter().position(|v| !v.is_finite()) {
                return Err(CouplingError::NonFinite {
                    step,
                    quantity: name,
                    value: arr[p],
                    location: format!(
                        "particle {p} at (x, z) = ({}, {}) m, alpha_F = {}",
                        particles.x[p], particles.z[p], alpha_f_particle[p]
                    ),
                });
            }
        }
        Ok(())
    }
}
