//! k-epsilon transport (cell-centred; implicit upwind convection with a deferred correction to
//! `Settings::turbulence_convection`, van Leer TVD by default, switched on gradually after the
//! steady start-up (`Settings::turbulence_dc_start`, `turbulence_dc_ramp`); production explicit,
//! destruction implicit, a net negative deferred correction implicit too, so k, eps > 0 by
//! construction)
//! with log-law wall functions in the wall-adjacent cells:
//! d(aF k)/dt + div(aF u k) = div((nu + nu_t/sigma_k) grad k) + P_k - eps,
//! d(aF eps)/dt + div(aF u eps) = div((nu + nu_t/sigma_eps) grad eps) + S_eps (closure).
//! In a wall cell P_k comes from the wall shear and epsilon is fixed at C_mu^(3/4) k^(3/2)/(kappa y)
//! (Launder & Spalding 1974); no diffusive flux of k crosses a wall.

use super::bc::SideBc;
use super::linear::Stencil;
use super::solver::CfdSolver;
use super::state::FlowState;
use super::turbulence::wall::{shear_coefficient, wall_epsilon, wall_production};
use super::turbulence::ModulationLaw;
use super::turbulence::{KEpsClosure, TurbulenceModel};

pub(crate) const K_MIN: f64 = 1e-12;
pub(crate) const EPS_MIN: f64 = 1e-14;

/// One cell-centred turbulence scalar for [`CfdSolver::assemble_scalar`].
pub(crate) struct ScalarField<'a> {
    /// The current values.
    pub phi: &'a [f64],
    /// The values at the start of the time step (transient).
    pub old: &'a [f64],
    /// The inlet's values by row, when the west side is an inlet.
    pub inlet: Option<&'a [f64]>,
    /// Diffusivity per cell [m^2/s].
    pub gamma: &'a [f64],
    /// The positivity floor.
    pub floor: f64,
}

impl<M: KEpsClosure> TurbulenceModel<CfdSolver> for M {
    fn transport(&self, sv: &mut CfdSolver, s: &mut FlowState, dt: Option<f64>) -> (f64, f64) {
        sv.keps_with(s, dt, *self)
    }
    fn eddy_viscosity(&self, sv: &mut CfdSolver, s: &mut FlowState) {
        sv.keps_nu_t(s, *self)
    }
}

impl CfdSolver {
    /// Walls of cell (i, k): (tangential slip speed, wall distance y, face length).
    pub(crate) fn cell_walls(
        &self,
        s: &FlowState,
        i: usize,
        k: usize,
    ) -> ([(f64, f64, f64); 4], usize) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let (uc, wc) = s.cell_velocity(i, k);
        let mut out = [(0.0, 0.0, 0.0); 4];
        let mut n = 0;
        let mut push = |slip: f64, y: f64, len: f64| {
            out[n] = (slip.abs(), y, len);
            n += 1;
        };
        let side_wall = |b: &SideBc| match b {
            SideBc::Wall {
                tangential_velocity,
            } => Some(*tangential_velocity),
            _ => None,
        };
        let (dx, dz) = (g.dx(i), g.dz(k));
        let south = if k == 0 {
            side_wall(&self.bc.south)
        } else {
            (!self.fluid(i, k - 1)).then_some(0.0)
        };
        let north = if k + 1 == nz {
            side_wall(&self.bc.north)
        } else {
            (!self.fluid(i, k + 1)).then_some(0.0)
        };
        let west = if i == 0 {
            side_wall(&self.bc.west)
        } else {
            (!self.fluid(i - 1, k)).then_some(0.0)
        };
        let east = if i + 1 == nx {
            side_wall(&self.bc.east)
        } else {
            (!self.fluid(i + 1, k)).then_some(0.0)
        };
        for ut in [south, north].into_iter().flatten() {
            push(uc - ut, 0.5 * dz, dx);
        }
        for ut in [west, east].into_iter().flatten() {
            push(wc - ut, 0.5 * dx, dz);
        }
        (out, n)
    }

    /// Advance k and epsilon; returns their scaled residuals.
    pub(crate) fn keps_with<M: KEpsClosure>(
        &mut self,
        s: &mut FlowState,
        dt: Option<f64>,
        m: M,
    ) -> (f64, f64) {
        let (nx, nz) = (self.nx(), self.nz());
        let nu = self.fluid.nu;
        self.compute_gradients(s);
        // Production and wall treatment.
        let mut eps_fixed = std::mem::take(&mut self.w.eps_fixed);
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                eps_fixed[c] = -1.0;
                if self.grid.solid[c] {
                    self.w.pk[c] = 0.0;
                    continue;
                }
                let (walls, n) = self.cell_walls(s, i, k);
                if n == 0 {
                    self.w.pk[c] = m.production(s.nu_t[c], &self.w.grad[c]);
                } else {
                    let (pk, e) = wall_sources(nu, &walls[..n], s.k[c], wall_epsilon);
                    self.w.pk[c] = pk;
                    eps_fixed[c] = e.max(EPS_MIN);
                }
            }
        }
        let relax = self.turbulence_relax(dt);
        let sweeps = self.settings.sweeps;
        let mut st = std::mem::take(&mut self.w.sc);
        // k equation: P_k - (eps / k) k.
        self.fill_gamma(s, m.sigma_k());
        let rk = self.solve_k(s, dt, relax, sweeps, &mut st, |_, s, c| {
            s.eps[c] / s.k[c].max(K_MIN)
        });
        // epsilon equation.
        self.fill_gamma(s, m.sigma_eps());
        let inlet = self.inlet_profile();
        let f = ScalarField {
            phi: &s.eps,
            old: &self.w.eps_old,
            inlet: inlet.map(|p| p.eps.as_slice()),
            gamma: &self.w.gamma,
            floor: EPS_MIN,
        };
        self.assemble_scalar(s, dt, &f, &mut st);
        for c in 0..nx * nz {
            if self.grid.solid[c] {
                continue;
            }
            if eps_fixed[c] > 0.0 {
                // Recompute from the updated k.
                let e = self.wall_mean(s, c % nx, c / nx, wall_epsilon);
                st.fix(c, e.max(EPS_MIN));
                continue;
            }
            let vol = self.grid.dx(c % nx) * self.grid.dz(c / nx);
            let (ex, im) = m.eps_source(
                s.k[c].max(K_MIN),
                s.eps[c].max(EPS_MIN),
                self.w.pk[c],
                &self.w.grad[c],
                nu,
            );
            st.b[c] += ex * vol;
            st.ap[c] += (im + self.particle_sink(s, c).1) * vol;
        }
        let re = relax_and_residual(&mut st, &s.eps, relax);
        let mut ee = std::mem::take(&mut s.eps);
        solve_scalar(self, &st, &mut ee, dt, sweeps);
        ee.iter_mut()
            .zip(&self.grid.solid)
            .for_each(|(v, &sol)| *v = if sol { 0.0 } else { v.max(EPS_MIN) });
        s.eps = ee;
        self.w.sc = st;
        self.w.eps_fixed = eps_fixed;
        (rk, re)
    }

    /// The k equation with the diffusivity already in `w.gamma`: convection-diffusion, the
    /// production `w.pk` and the implicit sink `sink_rate(solver, state, cell)` k [1/s]; solved
    /// into `s.k` (floored); returns the scaled residual.
    pub(crate) fn solve_k(
        &mut self,
        s: &mut FlowState,
        dt: Option<f64>,
        relax: f64,
        sweeps: usize,
        st: &mut Stencil,
        sink_rate: impl Fn(&CfdSolver, &FlowState, usize) -> f64,
    ) -> f64 {
        let nx = self.nx();
        let f = ScalarField {
            phi: &s.k,
            old: &self.w.k_old,
            inlet: self.inlet_profile().map(|p| p.k.as_slice()),
            gamma: &self.w.gamma,
            floor: K_MIN,
        };
        self.assemble_scalar(s, dt, &f, st);
        for c in 0..s.k.len() {
            if self.grid.solid[c] {
                continue;
            }
            let vol = self.grid.dx(c % nx) * self.grid.dz(c / nx);
            st.b[c] += self.w.pk[c] * vol;
            st.ap[c] += (sink_rate(self, s, c) + self.particle_sink(s, c).0) * vol;
        }
        let rk = relax_and_residual(st, &s.k, relax);
        let mut kk = std::mem::take(&mut s.k);
        solve_scalar(self, st, &mut kk, dt, sweeps);
        kk.iter_mut()
            .zip(&self.grid.solid)
            .for_each(|(v, &sol)| *v = if sol { 0.0 } else { v.max(K_MIN) });
        s.k = kk;
        rk
    }

    /// The grains' implicit sink rates of k and epsilon in cell `c` [1/s]
    /// (`turbulence::modulation`), from the mean drag coefficient on the cell's four faces.
    pub(crate) fn particle_sink(&self, s: &FlowState, c: usize) -> (f64, f64) {
        let m = self.settings.modulation;
        if m.is_none() {
            return (0.0, 0.0);
        }
        let nx = self.nx();
        let (i, k) = (c % nx, c / nx);
        let src = &s.source;
        let beta = 0.25
            * (src.u_beta[s.iu(i, k)]
                + src.u_beta[s.iu(i + 1, k)]
                + src.w_beta[s.iw(i, k)]
                + src.w_beta[s.iw(i, k + 1)]);
        m.rates(beta, self.fluid.rho)
    }

    /// nu_t = C_mu k^2 / epsilon with the closure's C_mu.
    pub(crate) fn keps_nu_t<M: KEpsClosure>(&mut self, s: &mut FlowState, m: M) {
        self.compute_gradients(s);
        // No cap on nu_t: the Table 2 inlet (L up to 100 m) gives nu_t of 10-400 m^2/s in the
        // approach flow, 1e6-1e7 nu, and a cap there changes the converged solution (an earlier
        // cap of 1e5 nu bound in half the cells and halved k over the lower roof). OpenFOAM has none.
        for c in 0..s.nu_t.len() {
            if self.grid.solid[c] {
                s.nu_t[c] = 0.0;
                continue;
            }
            let (k, e) = (s.k[c], s.eps[c]);
            let cmu = m.c_mu(k, e, &self.w.grad[c]);
            s.nu_t[c] = cmu * k * k / e.max(1e-30);
        }
    }

    /// The mean over the walls of wall cell (i, k) of `f(k, y)` at the cell's current k (its
    /// wall epsilon or omega).
    pub(crate) fn wall_mean(
        &self,
        s: &FlowState,
        i: usize,
        k: usize,
        f: fn(f64, f64) -> f64,
    ) -> f64 {
        let (walls, n) = self.cell_walls(s, i, k);
        let kc = s.k[i + self.nx() * k];
        let sum: f64 = walls[..n].iter().map(|&(_, y, _)| f(kc, y)).sum();
        sum / n as f64
    }

    /// Under-relaxation of the turbulence scalars: none in a time step.
    pub(crate) fn turbulence_relax(&self, dt: Option<f64>) -> f64 {
        if dt.is_some() {
            1.0
        } else {
            self.settings.relax_turb
        }
    }

    /// The inlet's profile, when the west side is an inlet.
    pub(crate) fn inlet_profile(&self) -> Option<&super::bc::InletProfile> {
        match &self.bc.west {
            SideBc::Inlet(p) => Some(p),
            _ => None,
        }
    }

    /// Diffusivity nu + nu_t / sigma of every cell into `w.gamma`.
    fn fill_gamma(&mut self, s: &FlowState, sigma: f64) {
        let nu = self.fluid.nu;
        for (g, nt) in self.w.gamma.iter_mut().zip(&s.nu_t) {
            *g = nu + nt / sigma;
        }
    }

    /// Convection-diffusion part of a cell-centred scalar equation (k, epsilon or omega).
    pub(crate) fn assemble_scalar(
        &self,
        s: &FlowState,
        dt: Option<f64>,
        f: &ScalarField,
        st: &mut Stencil,
    ) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let (fu, fw) = (&self.w.fu, &self.w.fw);
        let (phi, old, inlet, floor) = (f.phi, f.old, f.inlet, f.floor);
        let conv = self.settings.turbulence_convection;
        let blend = self.w.dc_blend;
        let fl = |i: usize, k: usize| !g.solid[i + nx * k];
        // Deferred correction phi_f(TVD) - phi_upwind on the x-face at xf[i] (between cells i-1
        // and i, both fluid) for a flux of sign `pos` (+x), and likewise on the z-face at zf[k].
        let corr_x = |i: usize, k: usize, pos: bool| -> f64 {
            let (c, d, u) = if pos {
                (i - 1, i, i.checked_sub(2))
            } else {
                (i, i - 1, (i + 1 < nx).then_some(i + 1))
            };
            // Beside the inlet the far-upwind value is the inlet's, on its face (a first-order
            // face there would make the whole solution first order).
            let up = match u {
                Some(u) => fl(u, k).then(|| (phi[u + nx * k], g.xc(u))),
                None if pos => inlet.map(|v| (v[k], g.xf[0])),
                None => None,
            };
            conv.correction(
                up,
                phi[c + nx * k],
                g.xc(c),
                phi[d + nx * k],
                g.xc(d),
                g.xf[i],
            )
        };
        let corr_z = |i: usize, k: usize, pos: bool| -> f64 {
            let (c, d, u) = if pos {
                (k - 1, k, k.checked_sub(2))
            } else {
                (k, k - 1, (k + 1 < nz).then_some(k + 1))
            };
            let up = u.filter(|&u| fl(i, u)).map(|u| (phi[i + nx * u], g.zc(u)));
            conv.correction(
                up,
                phi[i + nx * c],
                g.zc(c),
                phi[i + nx * d],
                g.zc(d),
                g.zf[k],
            )
        };
        let gam = |c: usize| f.gamma[c];
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                if g.solid[c] {
                    st.fix(c, 0.0);
                    continue;
                }
                let (dx, dz) = (g.dx(i), g.dz(k));
                let vol = dx * dz;
                let mut b = 0.0;
                let mut ap_b = 0.0;
                // Deferred-correction source -sum F (phi_f(TVD) - phi_upwind) [per unit span].
                let mut dc = 0.0;
                let (mut aw, mut ae, mut as_, mut an) = (0.0, 0.0, 0.0, 0.0);
                let f_w = fu[self.iu(i, k)];
                let f_e = fu[self.iu(i + 1, k)];
                let f_s = fw[self.iw(i, k)];
                let f_n = fw[self.iw(i, k + 1)];
                if i > 0 && self.fluid(i - 1, k) {
                    let cn = c - 1;
                    aw = 0.5 * (gam(c) + gam(cn)) * dz / (g.xc(i) - g.xc(i - 1)) + f_w.max(0.0);
                    dc += f_w * corr_x(i, k, f_w > 0.0);
                } else if i == 0 {
                    if let Some(v) = inlet {
                        let a = gam(c) * dz / (0.5 * dx) + f_w.max(0.0);
                        ap_b += a;
                        b += a * v[k];
                    }
                }
                if i + 1 < nx && self.fluid(i + 1, k) {
                    let cn = c + 1;
                    ae = 0.5 * (gam(c) + gam(cn)) * dz / (g.xc(i + 1) - g.xc(i)) + (-f_e).max(0.0);
                    dc -= f_e * corr_x(i + 1, k, f_e > 0.0);
                }
                // Outlet (zero gradient), walls (wall functions) and symmetry: no flux term.
                if k > 0 && self.fluid(i, k - 1) {
                    let cn = c - nx;
                    as_ = 0.5 * (gam(c) + gam(cn)) * dx / (g.zc(k) - g.zc(k - 1)) + f_s.max(0.0);
                    dc += f_s * corr_z(i, k, f_s > 0.0);
                }
                if k + 1 < nz && self.fluid(i, k + 1) {
                    let cn = c + nx;
                    an = 0.5 * (gam(c) + gam(cn)) * dx / (g.zc(k + 1) - g.zc(k)) + (-f_n).max(0.0);
                    dc -= f_n * corr_z(i, k + 1, f_n > 0.0);
                }
                let ap0 = dt.map_or(0.0, |dt| s.alpha_f_old[c] * vol / dt);
                b += ap0 * dt.map_or(0.0, |_| old[c]);
                // Positivity by construction (Patankar 1980, Sect. 7.2: negative sources are
                // linearised into the diagonal): a net negative correction becomes the implicit
                // sink (-dc/phi_P) phi, so the matrix stays an M-matrix with b >= 0 and the
                // solution stays positive; at convergence the two forms are the same equation.
                let dc = blend * dc;
                if dc >= 0.0 {
                    b += dc;
                } else {
                    ap_b += -dc / phi[c].max(floor);
                }
                st.aw[c] = aw;
                st.ae[c] = ae;
                st.as_[c] = as_;
                st.an[c] = an;
                st.ap[c] = aw + ae + as_ + an + ap_b + ap0;
                st.b[c] = b;
            }
        }
    }
}

/// Production of k and the wall value of the second variable (`second(k, y)`: epsilon or
/// omega) in a wall-adjacent cell, each averaged over its walls `(slip, y, length)`.
pub(crate) fn wall_sources(
    nu: f64,
    walls: &[(f64, f64, f64)],
    k: f64,
    second: fn(f64, f64) -> f64,
) -> (f64, f64) {
    let (mut pk, mut v) = (0.0, 0.0);
    for &(slip, y, _len) in walls {
        let tau = shear_coefficient(nu, y, Some(k)) * slip;
        pk += wall_production(tau, k, y);
        v += second(k, y);
    }
    let n = walls.len() as f64;
    (pk / n, v / n)
}

pub(crate) fn relax_and_residual(st: &mut Stencil, x: &[f64], relax: f64) -> f64 {
    let r = st.scaled_residual(x);
    if relax < 1.0 {
        for c in 0..x.len() {
            if st.aw[c] == 0.0
                && st.ae[c] == 0.0
                && st.as_[c] == 0.0
                && st.an[c] == 0.0
                && st.ap[c] == 1.0
            {
                continue;
            }
            let ap = st.ap[c] / relax;
            st.b[c] += (1.0 - relax) * ap * x[c];
            st.ap[c] = ap;
        }
    }
    r
}

pub(crate) fn solve_scalar(
    sv: &mut CfdSolver,
    st: &Stencil,
    x: &mut [f64],
    dt: Option<f64>,
    sweeps: usize,
) {
    if dt.is_none() {
        sv.w.lines.solve(st, x, sweeps);
        return;
    }
    let r0 = st.scaled_residual(x).max(1e-300);
    for _ in 0..30 {
        sv.w.lines.solve(st, x, 1);
        let r = st.scaled_residual(x);
        if r < 1e-8 || r < 1e-6 * r0 {
            break;
        }
    }
}
