//! The solver object: grid, boundary conditions, settings and the preallocated workspace, with
//! the steady (SIMPLE/SIMPLEC) and transient (incremental pressure-correction) drivers.

use super::bc::{BoundaryConditions, SideBc};
use super::convection::Convection;
use super::error::{first_non_finite, CfdError};
use super::linear::{LineSolver, Stencil};
use super::pressure::{MgSettings, MultigridPcg, PressureSystem, SolveStats};
use super::state::FlowState;
use super::turbulence::{Turbulence, TurbulenceModulation};
use crate::mesh::Grid;

/// Air properties (docs/design.md §3: rho 1.225 kg/m^3, mu 1.79e-5 Pa s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Density [kg/m^3].
    pub rho: f64,
    /// Kinematic viscosity [m^2/s].
    pub nu: f64,
}

impl Default for Fluid {
    fn default() -> Self {
        Fluid {
            rho: 1.225,
            nu: 1.79e-5 / 1.225,
        }
    }
}

/// Pressure-velocity coupling of the steady solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// Patankar & Spalding (1972): d = V/a_P.
    Simple,
    /// Van Doormaal & Raithby (1984): d = V/(a_P - sum a_nb).
    Simplec,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Momentum convection.
    pub convection: Convection,
    /// k and epsilon convection (bounded TVD; a negative deferred correction goes into the
    /// diagonal, so k and epsilon stay positive).
    pub turbulence_convection: Convection,
    /// Steady iterations with first-order k/epsilon before the deferred correction to
    /// `turbulence_convection` starts (the high-order face values of a flow that has not formed
    /// yet drive the start-up unstable: standard k-epsilon diverged on the Case 1 roof).
    pub turbulence_dc_start: usize,
    /// Iterations over which the correction is ramped linearly from 0 to 1. A steady solve is
    /// not declared converged (nor stopped by its monitor) before the ramp ends.
    pub turbulence_dc_ramp: usize,
    pub coupling: Coupling,
    /// Under-relaxation of momentum (steady).
    pub relax_u: f64,
    /// Under-relaxation of the pressure correction (steady).
    pub relax_p: f64,
    /// Under-relaxation of k and epsilon (steady).
    pub relax_turb: f64,
    /// Steady convergence: scaled mass and momentum residuals below this.
    pub tol: f64,
    pub max_iter: usize,
    /// Relative tolerance of the pressure-correction solve inside a steady iteration.
    pub p_tol_steady: f64,
    /// Relative tolerance of the pressure solve in a transient step (mass conserved to this).
    pub p_tol_transient: f64,
    /// Line-Gauss-Seidel sweeps per momentum/turbulence solve (steady).
    pub sweeps: usize,
    /// Outer (PIMPLE-style) iterations per transient step; 1 = incremental projection.
    pub outer_per_step: usize,
    /// A residual above this aborts the run as diverged.
    pub divergence_limit: f64,
    /// What the grains' drag does to k and epsilon (`turbulence::modulation`); none by default.
    pub modulation: TurbulenceModulation,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            convection: Convection::VanLeer,
            turbulence_convection: Convection::VanLeer,
            turbulence_dc_start: 100,
            turbulence_dc_ramp: 100,
            coupling: Coupling::Simplec,
            relax_u: 0.8,
            relax_p: 1.0,
            relax_turb: 0.8,
            tol: 1e-5,
            max_iter: 5000,
            p_tol_steady: 1e-2,
            p_tol_transient: 1e-8,
            sweeps: 2,
            outer_per_step: 1,
            divergence_limit: 1e6,
            modulation: TurbulenceModulation::default(),
        }
    }
}

/// What a velocity face is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceKind {
    /// Solved by its momentum equation.
    Unknown,
    /// Outlet face (east side): solved on a half control volume, fixed pressure beyond it.
    Outlet,
    /// Inlet face: value from the profile row.
    Inlet(usize),
    /// Wall-normal face (solid cell, wall or symmetry side): zero.
    Wall,
}

/// One steady iteration's residuals.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Residuals {
    pub iteration: usize,
    /// Sum |mass imbalance| / total face flux, before the correction.
    pub mass: f64,
    /// Scaled momentum residuals.
    pub u: f64,
    pub w: f64,
    pub k: f64,
    pub eps: f64,
    /// Pressure-correction solver iterations.
    pub p_iterations: usize,
}

#[derive(Clone, Debug, Default)]
pub struct SteadyReport {
    pub iterations: usize,
    pub converged: bool,
    pub history: Vec<Residuals>,
    pub seconds: f64,
    /// The caller's stop rule ended the solve (`solve_steady_monitored`).
    pub stopped_by_monitor: bool,
}

#[derive(Clone, Copy, Debug, Default)]
pub struct StepReport {
    pub pressure: SolveStats,
    /// max |div(aF u) + d(aF)/dt| V-scaled, after the step [m^2/s per unit span].
    pub max_cell_imbalance: f64,
    /// Largest cell Courant number |u| dt / dx.
    pub cfl: f64,
}

/// Preallocated arrays reused every iteration (no allocation in the loops).
#[derive(Clone, Debug)]
pub(crate) struct Work {
    pub fu: Vec<f64>,
    pub fw: Vec<f64>,
    pub afu: Vec<f64>,
    pub afw: Vec<f64>,
    pub afu_old: Vec<f64>,
    pub afw_old: Vec<f64>,
    pub nu_eff: Vec<f64>,
    pub su: Stencil,
    pub sw: Stencil,
    pub du: Vec<f64>,
    pub dw: Vec<f64>,
    pub psys: PressureSystem,
    pub mg: MultigridPcg,
    pub prhs: Vec<f64>,
    pub pcorr: Vec<f64>,
    pub sc: Stencil,
    pub u_old: Vec<f64>,
    pub w_old: Vec<f64>,
    pub k_old: Vec<f64>,
    pub eps_old: Vec<f64>,
    pub lines: LineSolver,
    pub pk: Vec<f64>,
    pub grad: Vec<super::turbulence::VelocityGradient>,
    pub eps_fixed: Vec<f64>,
    /// Per-cell diffusivity of the turbulence scalar being assembled [m^2/s].
    pub gamma: Vec<f64>,
    /// k-omega SST: omega now, at the step's start and on the inlet rows [1/s], the blending
    /// F1 per cell, and the wall distance [m] (made on first use).
    pub omega: Vec<f64>,
    pub omega_old: Vec<f64>,
    pub omega_in: Vec<f64>,
    pub f1: Vec<f64>,
    pub wall_dist: Vec<f64>,
    /// Weight of the k/epsilon deferred correction this iteration (0 = upwind, 1 = full).
    pub dc_blend: f64,
}

impl super::turbulence::TurbulenceModel<CfdSolver> for super::turbulence::Laminar {
    fn transport(&self, _: &mut CfdSolver, _: &mut FlowState, _: Option<f64>) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn eddy_viscosity(&self, _: &mut CfdSolver, s: &mut FlowState) {
        s.nu_t.iter_mut().for_each(|v| *v = 0.0);
    }
}

/// The 2D incompressible RANS air solver on a `Grid`.
pub struct CfdSolver {
    pub grid: Grid,
    pub bc: BoundaryConditions,
    pub fluid: Fluid,
    pub turbulence: Turbulence,
    pub settings: Settings,
    pub(crate) u_kind: Vec<FaceKind>,
    pub(crate) w_kind: Vec<FaceKind>,
    pub(crate) w: Work,
    /// Fluid cell used to pin the pressure level when no side fixes it.
    pub(crate) p_ref: Option<usize>,
    pub(crate) last_p_stats: SolveStats,
}

impl CfdSolver {
    pub fn new(
        grid: Grid,
        bc: BoundaryConditions,
        fluid: Fluid,
        turbulence: Turbulence,
        settings: Settings,
    ) -> Result<Self, CfdError> {
        bc.validate(&grid).map_err(CfdError::Setup)?;
        let (nx, nz) = (grid.nx(), grid.nz());
        if nx < 2 || nz < 2 {
            return Err(CfdError::Setup(format!("grid {nx}x{nz} too small")));
        }
        let fluid_at = |i: usize, k: usize| !grid.is_solid(i, k);
        let mut u_kind = vec![FaceKind::Wall; (nx + 1) * nz];
        for k in 0..nz {
            for i in 0..=nx {
                let r = i + (nx + 1) * k;
                u_kind[r] = if i == 0 {
                    match (&bc.west, fluid_at(0, k)) {
                        (SideBc::Inlet(_), true) => FaceKind::Inlet(k),
                        _ => FaceKind::Wall,
                    }
                } else if i == nx {
                    match (&bc.east, fluid_at(nx - 1, k)) {
                        (SideBc::Outlet { .. }, true) => FaceKind::Outlet,
                        _ => FaceKind::Wall,
                    }
                } else if fluid_at(i - 1, k) && fluid_at(i, k) {
                    FaceKind::Unknown
                } else {
                    FaceKind::Wall
                };
            }
        }
        let mut w_kind = vec![FaceKind::Wall; nx * (nz + 1)];
        for k in 1..nz {
            for i in 0..nx {
                if fluid_at(i, k - 1) && fluid_at(i, k) {
                    w_kind[i + nx * k] = FaceKind::Unknown;
                }
            }
        }
        let n = nx * nz;
        let nu_f = (nx + 1) * nz;
        let nw_f = nx * (nz + 1);
        let psys = PressureSystem::new(nx, nz);
        let mg = MultigridPcg::new(&psys, MgSettings::default());
        let p_ref = if bc.has_outlet() {
            None
        } else {
            (0..n).find(|&c| !grid.solid[c])
        };
        let work = Work {
            fu: vec![0.0; nu_f],
            fw: vec![0.0; nw_f],
            afu: vec![1.0; nu_f],
            afw: vec![1.0; nw_f],
            afu_old: vec![1.0; nu_f],
            afw_old: vec![1.0; nw_f],
            nu_eff: vec![fluid.nu; n],
            su: Stencil::new(nx + 1, nz),
            sw: Stencil::new(nx, nz + 1),
            du: vec![0.0; nu_f],
            dw: vec![0.0; nw_f],
            psys,
            mg,
            prhs: vec![0.0; n],
            pcorr: vec![0.0; n],
            sc: Stencil::new(nx, nz),
            u_old: vec![0.0; nu_f],
            w_old: vec![0.0; nw_f],
            k_old: vec![0.0; n],
            eps_old: vec![0.0; n],
            lines: LineSolver::new(nx.max(nz) + 1),
            pk: vec![0.0; n],
            grad: vec![Default::default(); n],
            eps_fixed: vec![0.0; n],
            gamma: vec![0.0; n],
            omega: vec![0.0; n],
            omega_old: vec![0.0; n],
            omega_in: vec![0.0; nz],
            f1: vec![0.0; n],
            wall_dist: Vec::new(),
            dc_blend: 1.0,
        };
        Ok(CfdSolver {
            grid,
            bc,
            fluid,
            turbulence,
            settings,
            u_kind,
            w_kind,
            w: work,
            p_ref,
            last_p_stats: SolveStats::default(),
        })
    }

    pub fn nx(&self) -> usize {
        self.grid.nx()
    }
    pub fn nz(&self) -> usize {
        self.grid.nz()
    }
    #[inline]
    pub(crate) fn iu(&self, i: usize, k: usize) -> usize {
        i + (self.grid.nx() + 1) * k
    }
    #[inline]
    pub(crate) fn iw(&self, i: usize, k: usize) -> usize {
        i + self.grid.nx() * k
    }
    #[inline]
    pub(crate) fn fluid(&self, i: usize, k: usize) -> bool {
        !self.grid.solid[i + self.grid.nx() * k]
    }

    /// A state with the boundary values applied, the inlet profile (or zero) inside, and k,
    /// epsilon from the inlet (or a small floor).
    pub fn initial_state(&mut self) -> FlowState {
        let (nx, nz) = (self.nx(), self.nz());
        let mut s = FlowState::zeros(nx, nz);
        let (k0, e0) = match &self.bc.west {
            SideBc::Inlet(p) => (p.k.clone(), p.eps.clone()),
            _ => (vec![1e-8; nz], vec![1e-10; nz]),
        };
        for k in 0..nz {
            for i in 0..nx {
                let c = self.grid.idx(i, k);
                if self.grid.solid[c] {
                    continue;
                }
                s.k[c] = k0[k].max(1e-10);
                s.eps[c] = e0[k].max(1e-12);
            }
            if let SideBc::Inlet(p) = &self.bc.west {
                for i in 0..=nx {
                    let r = s.iu(i, k);
                    if self.u_kind[r] != FaceKind::Wall {
                        s.u[r] = p.u[k];
                    }
                }
            }
        }
        self.apply_velocity_bc(&mut s);
        self.update_nu_t(&mut s);
        s
    }

    /// Write the fixed face values (inlet profile, zero on walls) into the state.
    pub fn apply_velocity_bc(&self, s: &mut FlowState) {
        for (r, kind) in self.u_kind.iter().enumerate() {
            match kind {
                FaceKind::Inlet(row) => {
                    if let SideBc::Inlet(p) = &self.bc.west {
                        s.u[r] = p.u[*row];
                    }
                }
                FaceKind::Wall => s.u[r] = 0.0,
                _ => {}
            }
        }
        for (r, kind) in self.w_kind.iter().enumerate() {
            if *kind == FaceKind::Wall {
                s.w[r] = 0.0;
            }
        }
    }

    /// Face values of alpha_F (mean of the fluid cells either side) and the mass fluxes
    /// alpha_F u A per unit span [m^2/s].
    pub(crate) fn update_faces(&mut self, s: &FlowState) {
        let (nx, nz) = (self.nx(), self.nz());
        let g = &self.grid;
        let af = |a: &[f64], i: usize, k: usize| a[i + nx * k];
        for k in 0..nz {
            for i in 0..=nx {
                let r = i + (nx + 1) * k;
                let (new, old) = face_mean(
                    i.checked_sub(1)
                        .filter(|&l| !g.is_solid(l, k))
                        .map(|l| (af(&s.alpha_f, l, k), af(&s.alpha_f_old, l, k))),
                    (i < nx && !g.is_solid(i, k))
                        .then(|| (af(&s.alpha_f, i, k), af(&s.alpha_f_old, i, k))),
                );
                self.w.afu[r] = new;
                self.w.afu_old[r] = old;
                self.w.fu[r] = new * s.u[r] * g.dz(k);
            }
        }
        for k in 0..=nz {
            for i in 0..nx {
                let r = i + nx * k;
                let (new, old) = face_mean(
                    k.checked_sub(1)
                        .filter(|&b| !g.is_solid(i, b))
                        .map(|b| (af(&s.alpha_f, i, b), af(&s.alpha_f_old, i, b))),
                    (k < nz && !g.is_solid(i, k))
                        .then(|| (af(&s.alpha_f, i, k), af(&s.alpha_f_old, i, k))),
                );
                self.w.afw[r] = new;
                self.w.afw_old[r] = old;
                self.w.fw[r] = new * s.w[r] * g.dx(i);
            }
        }
    }

    /// nu_t from the turbulence model; nu_eff = nu + nu_t.
    pub fn update_nu_t(&mut self, s: &mut FlowState) {
        let nu = self.fluid.nu;
        let model = self.turbulence;
        model.eddy_viscosity(self, s);
        for c in 0..s.nu_t.len() {
            self.w.nu_eff[c] = nu + s.nu_t[c];
        }
    }

    /// Cell mass imbalance div(aF u) + d(aF)/dt V per unit span [m^2/s], into `out`.
    pub fn continuity_residual(&mut self, s: &FlowState, dt: Option<f64>, out: &mut [f64]) {
        self.update_faces(s);
        self.divergence_into(s, dt, out);
    }

    pub(crate) fn divergence_into(&self, s: &FlowState, dt: Option<f64>, out: &mut [f64]) {
        let (nx, nz) = (self.nx(), self.nz());
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                if self.grid.solid[c] {
                    out[c] = 0.0;
                    continue;
                }
                let fu = &self.w.fu;
                let fw = &self.w.fw;
                let mut d = fu[self.iu(i + 1, k)] - fu[self.iu(i, k)] + fw[self.iw(i, k + 1)]
                    - fw[self.iw(i, k)];
                if let Some(dt) = dt {
                    d += (s.alpha_f[c] - s.alpha_f_old[c]) * self.grid.dx(i) * self.grid.dz(k) / dt;
                }
                out[c] = d;
            }
        }
    }

    /// Total |face flux| per cell summed, the scale of the mass residual.
    pub(crate) fn flux_scale(&self) -> f64 {
        let a: f64 = self.w.fu.iter().map(|f| f.abs()).sum();
        let b: f64 = self.w.fw.iter().map(|f| f.abs()).sum();
        (a + b).max(1e-300)
    }

    /// Steady solve (SIMPLE or SIMPLEC with under-relaxation) from the state given.
    pub fn solve_steady(&mut self, s: &mut FlowState) -> Result<SteadyReport, CfdError> {
        self.solve_steady_monitored(s, |_, _| false)
    }

    /// As `solve_steady`, calling `stop(residuals, state)` after every iteration: the solve ends
    /// when the residuals are below `Settings::tol` (`converged`), when `stop` returns true
    /// (`stopped_by_monitor`; e.g. integral quantities steady to a tolerance), or at `max_iter`.
    pub fn solve_steady_monitored(
        &mut self,
        s: &mut FlowState,
        mut stop: impl FnMut(&Residuals, &FlowState) -> bool,
    ) -> Result<SteadyReport, CfdError> {
        let t0 = std::time::Instant::now();
        let mut rep = SteadyReport::default();
        self.apply_velocity_bc(s);
        self.w.mg.settings.rel_tol = self.settings.p_tol_steady;
        for it in 1..=self.settings.max_iter {
            let blend = self.dc_blend_at(it);
            self.w.dc_blend = blend;
            let r = self.iterate(s, None, it, "steady")?;
            rep.history.push(r);
            rep.iterations = it;
            let lim = self.settings.divergence_limit;
            for (q, v) in [("mass", r.mass), ("u-momentum", r.u), ("w-momentum", r.w)] {
                if !v.is_finite() || v > lim {
                    return Err(CfdError::Diverged {
                        stage: "steady",
                        iteration: it,
                        quantity: q,
                        value: v,
                        limit: lim,
                    });
                }
            }
            // The monitor sees every iteration, the last one included.
            let stop_now = stop(&r, s) && blend == 1.0;
            let tol = self.settings.tol;
            if it > 5
                && blend == 1.0
                && r.mass < tol
                && r.u < tol
                && r.w < tol
                && r.k < tol
                && r.eps < tol
            {
                rep.converged = true;
                break;
            }
            if stop_now {
                rep.stopped_by_monitor = true;
                break;
            }
        }
        rep.seconds = t0.elapsed().as_secs_f64();
        self.w.dc_blend = 1.0;
        Ok(rep)
    }

    /// Weight of the k/epsilon deferred correction at steady iteration `it` (1-based): 0 up to
    /// `turbulence_dc_start`, then linear to 1 over `turbulence_dc_ramp` iterations.
    pub fn dc_blend_at(&self, it: usize) -> f64 {
        let (start, ramp) = (
            self.settings.turbulence_dc_start,
            self.settings.turbulence_dc_ramp,
        );
        if it <= start {
            0.0
        } else if it >= start + ramp {
            1.0
        } else {
            (it - start) as f64 / ramp as f64
        }
    }

    /// One transient step of length dt [s] (backward Euler, implicit momentum solved by line
    /// Gauss-Seidel, incremental pressure correction with alpha_F's time derivative in the
    /// continuity equation). Uses `s.source`, `s.alpha_f` (new) and `s.alpha_f_old`; on return
    /// alpha_f_old = alpha_f.
    pub fn step(&mut self, s: &mut FlowState, dt: f64) -> Result<StepReport, CfdError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(CfdError::Setup(format!("time step {dt} s is not positive")));
        }
        self.apply_velocity_bc(s);
        self.w.u_old.copy_from_slice(&s.u);
        self.w.w_old.copy_from_slice(&s.w);
        self.w.k_old.copy_from_slice(&s.k);
        self.w.eps_old.copy_from_slice(&s.eps);
        self.w.mg.settings.rel_tol = self.settings.p_tol_transient;
        let it = s.steps as usize + 1;
        let mut last = Residuals::default();
        for _ in 0..self.settings.outer_per_step.max(1) {
            last = self.iterate(s, Some(dt), it, "transient")?;
        }
        let mut rep = StepReport {
            pressure: SolveStats {
                iterations: last.p_iterations,
                ..Default::default()
            },
            ..Default::default()
        };
        // Mass balance after the correction, before alpha_f_old is advanced.
        self.update_faces(s);
        let mut div = std::mem::take(&mut self.w.prhs);
        self.divergence_into(s, Some(dt), &mut div);
        rep.max_cell_imbalance = div.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        self.w.prhs = div;
        rep.pressure.rel_residual = self.last_p_stats.rel_residual;
        rep.pressure.converged = self.last_p_stats.converged;
        rep.cfl = self.max_cfl(s, dt);
        s.alpha_f_old.copy_from_slice(&s.alpha_f);
        s.time += dt;
        s.steps += 1;
        Ok(rep)
    }

    /// Largest tangential speed of a moving wall [m/s].
    fn wall_speed(&self) -> f64 {
        [&self.bc.west, &self.bc.east, &self.bc.south, &self.bc.north]
            .iter()
            .map(|b| match b {
                SideBc::Wall {
                    tangential_velocity,
                } => tangential_velocity.abs(),
                _ => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// max over cells of (|u_c|/dx + |w_c|/dz) dt.
    pub fn max_cfl(&self, s: &FlowState, dt: f64) -> f64 {
        let mut m = 0.0f64;
        for k in 0..self.nz() {
            for i in 0..self.nx() {
                if !self.fluid(i, k) {
                    continue;
                }
                let (uc, wc) = s.cell_velocity(i, k);
                m = m.max((uc.abs() / self.grid.dx(i) + wc.abs() / self.grid.dz(k)) * dt);
            }
        }
        m
    }

    /// One outer iteration: momentum predictor, pressure correction, turbulence.
    fn iterate(
        &mut self,
        s: &mut FlowState,
        dt: Option<f64>,
        it: usize,
        stage: &'static str,
    ) -> Result<Residuals, CfdError> {
        let mut res = Residuals {
            iteration: it,
            ..Default::default()
        };
        self.update_faces(s);
        for c in 0..s.nu_t.len() {
            self.w.nu_eff[c] = self.fluid.nu + s.nu_t[c];
        }
        let (relax, sweeps) = match dt {
            None => (self.settings.relax_u, self.settings.sweeps),
            Some(_) => (1.0, 0),
        };
        let mut su = std::mem::take(&mut self.w.su);
        self.assemble_u(s, dt, &mut su);
        let vscale =
            s.u.iter()
                .chain(s.w.iter())
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(self.wall_speed())
                .max(1e-30);
        res.u = self.finish_momentum(&mut su, true, &s.u, relax, vscale);
        let mut u_new = std::mem::take(&mut s.u);
        self.solve_momentum(&su, &mut u_new, sweeps);
        s.u = u_new;
        self.w.su = su;
        let mut sw = std::mem::take(&mut self.w.sw);
        self.assemble_w(s, dt, &mut sw);
        res.w = self.finish_momentum(&mut sw, false, &s.w, relax, vscale);
        let mut w_new = std::mem::take(&mut s.w);
        self.solve_momentum(&sw, &mut w_new, sweeps);
        s.w = w_new;
        self.w.sw = sw;
        if let Some(i) = first_non_finite(&s.u) {
            return Err(CfdError::NotFinite {
                stage,
                iteration: it,
                quantity: "u",
                index: i,
            });
        }
        if let Some(i) = first_non_finite(&s.w) {
            return Err(CfdError::NotFinite {
                stage,
                iteration: it,
                quantity: "w",
                index: i,
            });
        }
        let (mass, pst) = self.correct_pressure(s, dt, stage, it)?;
        res.mass = mass;
        res.p_iterations = pst.iterations;
        if !self.turbulence.is_laminar() {
            let model = self.turbulence;
            let (rk, re) = model.transport(self, s, dt);
            res.k = rk;
            res.eps = re;
            if let Some(i) = first_non_finite(&s.k) {
                return Err(CfdError::NotFinite {
                    stage,
                    iteration: it,
                    quantity: "k",
                    index: i,
                });
            }
            if let Some(i) = first_non_finite(&s.eps) {
                return Err(CfdError::NotFinite {
                    stage,
                    iteration: it,
                    quantity: "epsilon",
                    index: i,
                });
            }
            self.update_nu_t(s);
        }
        Ok(res)
    }

    /// Under-relax (steady), store the d-coefficients, return the scaled residual at the current
    /// velocity.
    fn finish_momentum(
        &mut self,
        st: &mut Stencil,
        is_u: bool,
        x: &[f64],
        relax: f64,
        vscale: f64,
    ) -> f64 {
        let res = st.residual_with_scale(x, vscale);
        let simplec = self.settings.coupling == Coupling::Simplec;
        let n = st.ap.len();
        for r in 0..n {
            let kind = if is_u { self.u_kind[r] } else { self.w_kind[r] };
            if !matches!(kind, FaceKind::Unknown | FaceKind::Outlet) {
                if is_u {
                    self.w.du[r] = 0.0;
                } else {
                    self.w.dw[r] = 0.0;
                }
                continue;
            }
            let ap = st.ap[r] / relax;
            st.b[r] += (1.0 - relax) * ap * x[r];
            st.ap[r] = ap;
            let sum_nb = st.aw[r] + st.ae[r] + st.as_[r] + st.an[r];
            let denom = if simplec {
                (ap - sum_nb).max(1e-12 * ap)
            } else {
                ap
            };
            // d carries the face area and alpha_F of the pressure term: u = u* - d dp'.
            let (area, af) = if is_u {
                let k = r / (self.nx() + 1);
                (self.grid.dz(k), self.w.afu[r])
            } else {
                let i = r % self.nx();
                (self.grid.dx(i), self.w.afw[r])
            };
            let d = if is_u { &mut self.w.du } else { &mut self.w.dw };
            d[r] = af * area / (self.fluid.rho * denom);
        }
        res
    }

    fn solve_momentum(&mut self, st: &Stencil, x: &mut [f64], sweeps: usize) {
        if sweeps > 0 {
            self.w.lines.solve(st, x, sweeps);
            return;
        }
        // Transient: iterate the line solver until the implicit system is solved.
        let r0 = st.scaled_residual(x).max(1e-300);
        for _ in 0..30 {
            self.w.lines.solve(st, x, 1);
            let r = st.scaled_residual(x);
            if r < 1e-8 || r < 1e-6 * r0 {
                break;
            }
        }
    }

    /// Velocity gradients at cell centres (for production, C_mu and the strain diagnostics).
    pub(crate) fn compute_gradients(&mut self, s: &FlowState) {
        let (nx, nz) = (self.nx(), self.nz());
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                if self.grid.solid[c] {
                    continue;
                }
                let g = &self.grid;
                let dudx = (s.u[self.iu(i + 1, k)] - s.u[self.iu(i, k)]) / g.dx(i);
                let dwdz = (s.w[self.iw(i, k + 1)] - s.w[self.iw(i, k)]) / g.dz(k);
                let (uc, wc) = s.cell_velocity(i, k);
                // Neighbour values along z for u, along x for w: the cell centre beyond, or the
                // boundary value on the face.
                let zn = |kk: usize, up: bool| -> (f64, f64) {
                    let face_z = if up { g.zf[kk + 1] } else { g.zf[kk] };
                    let nb = if up {
                        (kk + 1 < nz).then(|| kk + 1)
                    } else {
                        kk.checked_sub(1)
                    };
                    match nb {
                        Some(n) if self.fluid(i, n) => (s.cell_velocity(i, n).0, g.zc(n)),
                        Some(_) => (0.0, face_z),
                        None => {
                            let side = if up { &self.bc.north } else { &self.bc.south };
                            match side {
                                SideBc::Wall {
                                    tangential_velocity,
                                } => (*tangential_velocity, face_z),
                                _ => (uc, face_z),
                            }
                        }
                    }
                };
                let xn = |ii: usize, right: bool| -> (f64, f64) {
                    let face_x = if right { g.xf[ii + 1] } else { g.xf[ii] };
                    let nb = if right {
                        (ii + 1 < nx).then(|| ii + 1)
                    } else {
                        ii.checked_sub(1)
                    };
                    match nb {
                        Some(n) if self.fluid(n, k) => (s.cell_velocity(n, k).1, g.xc(n)),
                        Some(_) => (0.0, face_x),
                        None => {
                            let side = if right { &self.bc.east } else { &self.bc.west };
                            match side {
                                SideBc::Wall {
                                    tangential_velocity,
                                } => (*tangential_velocity, face_x),
                                SideBc::Inlet(_) => (0.0, face_x),
                                _ => (wc, face_x),
                            }
                        }
                    }
                };
                let (un, zn_) = zn(k, true);
                let (us, zs_) = zn(k, false);
                let (we, xe_) = xn(i, true);
                let (ww, xw_) = xn(i, false);
                self.w.grad[c] = super::turbulence::VelocityGradient {
                    dudx,
                    dudz: (un - us) / (zn_ - zs_),
                    dwdx: (we - ww) / (xe_ - xw_),
                    dwdz,
                };
            }
        }
    }
}

/// Mean of the (new, old) alpha_F of the fluid cells either side of a face; 1 if none.
fn face_mean(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> (f64, f64) {
    match (a, b) {
        (Some(x), Some(y)) => (0.5 * (x.0 + y.0), 0.5 * (x.1 + y.1)),
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => (1.0, 1.0),
    }
}
