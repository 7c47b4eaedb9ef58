//! k-omega SST transport (the closure, its constants and sources: `turbulence::sst`).
//!
//! The same finite-volume treatment as the k-epsilon transport (`keps`): implicit upwind
//! convection with the TVD deferred correction, production explicit, destruction implicit, a
//! negative cross-diffusion made implicit, so k and omega stay positive by construction. In a
//! wall cell P_k comes from the wall shear and omega is fixed at its log-law value. omega lives
//! in the solver's workspace for the step; the state keeps epsilon = beta* k omega.

use super::bc::SideBc;
use super::keps::{relax_and_residual, solve_scalar, wall_sources, ScalarField, EPS_MIN, K_MIN};
use super::solver::CfdSolver;
use super::state::FlowState;
use super::turbulence::sst::KOmegaSst;
use super::turbulence::wall::wall_omega;
use super::turbulence::wall_distance::{wall_distance, WallSides};
use super::turbulence::TurbulenceModel;

const OMEGA_MIN: f64 = 1e-12;

impl TurbulenceModel<CfdSolver> for KOmegaSst {
    fn transport(&self, sv: &mut CfdSolver, s: &mut FlowState, dt: Option<f64>) -> (f64, f64) {
        sv.sst_transport(s, dt, *self)
    }
    fn eddy_viscosity(&self, sv: &mut CfdSolver, s: &mut FlowState) {
        sv.sst_nu_t(s, *self)
    }
}

impl CfdSolver {
    fn ensure_wall_distance(&mut self) {
        if self.w.wall_dist.is_empty() {
            let wall = |b: &SideBc| matches!(b, SideBc::Wall { .. });
            let sides = WallSides {
                west: wall(&self.bc.west),
                east: wall(&self.bc.east),
                south: wall(&self.bc.south),
                north: wall(&self.bc.north),
            };
            self.w.wall_dist = wall_distance(&self.grid, sides);
        }
    }

    /// omega from the state's epsilon, now, at the step's start (transient only: a steady
    /// solve has no old value), and on the inlet rows.
    fn load_omega(&mut self, s: &FlowState, m: &KOmegaSst, transient: bool) {
        let from = |k: f64, e: f64| m.omega(k.max(K_MIN), e.max(EPS_MIN)).max(OMEGA_MIN);
        for c in 0..s.k.len() {
            let solid = self.grid.solid[c];
            self.w.omega[c] = if solid { 0.0 } else { from(s.k[c], s.eps[c]) };
            if transient {
                self.w.omega_old[c] = if solid {
                    0.0
                } else {
                    from(self.w.k_old[c], self.w.eps_old[c])
                };
            }
        }
        if let SideBc::Inlet(p) = &self.bc.west {
            for (o, (&k, &e)) in self.w.omega_in.iter_mut().zip(p.k.iter().zip(&p.eps)) {
                *o = from(k, e);
            }
        }
    }

    /// grad a . grad b at the centre of cell (i, k): central differences between fluid
    /// neighbours, one-sided beside a wall or the domain's edge.
    fn gradient_dot(&self, a: &[f64], b: &[f64], i: usize, k: usize) -> f64 {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let c = i + nx * k;
        let (lo, hi) = (
            (i > 0 && self.fluid(i - 1, k)).then(|| c - 1),
            (i + 1 < nx && self.fluid(i + 1, k)).then(|| c + 1),
        );
        let (xlo, xhi) = (
            lo.map_or(g.xc(i), |_| g.xc(i - 1)),
            hi.map_or(g.xc(i), |_| g.xc(i + 1)),
        );
        let ddx = |f: &[f64]| {
            let span = xhi - xlo;
            if span > 0.0 {
                (f[hi.unwrap_or(c)] - f[lo.unwrap_or(c)]) / span
            } else {
                0.0
            }
        };
        let (dn, up) = (
            (k > 0 && self.fluid(i, k - 1)).then(|| c - nx),
            (k + 1 < nz && self.fluid(i, k + 1)).then(|| c + nx),
        );
        let (zlo, zhi) = (
            dn.map_or(g.zc(k), |_| g.zc(k - 1)),
            up.map_or(g.zc(k), |_| g.zc(k + 1)),
        );
        let ddz = |f: &[f64]| {
            let span = zhi - zlo;
            if span > 0.0 {
                (f[up.unwrap_or(c)] - f[dn.unwrap_or(c)]) / span
            } else {
                0.0
            }
        };
        ddx(a) * ddx(b) + ddz(a) * ddz(b)
    }

    /// Advance k and omega (stored back as epsilon); returns their scaled residuals.
    pub(crate) fn sst_transport(
        &mut self,
        s: &mut FlowState,
        dt: Option<f64>,
        m: KOmegaSst,
    ) -> (f64, f64) {
        let (nx, nz) = (self.nx(), self.nz());
        let nu = self.fluid.nu;
        self.ensure_wall_distance();
        self.compute_gradients(s);
        self.load_omega(s, &m, dt.is_some());
        // Blending, production and the wall treatment; `omega_fixed` > 0 marks a wall cell.
        let mut omega_fixed = std::mem::take(&mut self.w.eps_fixed);
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                omega_fixed[c] = -1.0;
                if self.grid.solid[c] {
                    self.w.pk[c] = 0.0;
                    self.w.f1[c] = 0.0;
                    continue;
                }
                let (kc, wc) = (s.k[c].max(K_MIN), self.w.omega[c]);
                let cd = m.cd_kw(self.gradient_dot(&s.k, &self.w.omega, i, k), wc);
                self.w.f1[c] = m.f1(kc, wc, self.w.wall_dist[c], nu, cd);
                let (walls, n) = self.cell_walls(s, i, k);
                if n == 0 {
                    let strain = self.w.grad[c].strain();
                    let pk = s.nu_t[c] * strain * strain;
                    self.w.pk[c] = m.limited_production(pk, kc, wc);
                } else {
                    let (pk, w) = wall_sources(nu, &walls[..n], kc, wall_omega);
                    self.w.pk[c] = pk;
                    omega_fixed[c] = w.max(OMEGA_MIN);
                }
            }
        }
        let relax = self.turbulence_relax(dt);
        let sweeps = self.settings.sweeps;
        let mut st = std::mem::take(&mut self.w.sc);
        let vol = |sv: &CfdSolver, c: usize| sv.grid.dx(c % nx) * sv.grid.dz(c / nx);

        // k equation: P~_k - beta* k omega.
        for c in 0..nx * nz {
            self.w.gamma[c] = nu + m.blend(self.w.f1[c]).sigma_k * s.nu_t[c];
        }
        let rk = self.solve_k(s, dt, relax, sweeps, &mut st, |sv, _, c| {
            m.beta_star * sv.w.omega[c]
        });

        // omega equation: alpha P~_k / nu_t - beta omega^2 + (1 - F1) CD.
        for c in 0..nx * nz {
            self.w.gamma[c] = nu + m.blend(self.w.f1[c]).sigma_w * s.nu_t[c];
        }
        let omega = std::mem::take(&mut self.w.omega);
        let has_inlet = self.inlet_profile().is_some();
        let f = ScalarField {
            phi: &omega,
            old: &self.w.omega_old,
            inlet: has_inlet.then_some(self.w.omega_in.as_slice()),
            gamma: &self.w.gamma,
            floor: OMEGA_MIN,
        };
        self.assemble_scalar(s, dt, &f, &mut st);
        for k in 0..nz {
            for i in 0..nx {
                let c = i + nx * k;
                if self.grid.solid[c] {
                    continue;
                }
                if omega_fixed[c] > 0.0 {
                    // From the updated k.
                    st.fix(c, self.wall_mean(s, i, k, wall_omega).max(OMEGA_MIN));
                    continue;
                }
                let v = vol(self, c);
                let (f1, w) = (self.w.f1[c], omega[c]);
                let set = m.blend(f1);
                let strain = self.w.grad[c].strain();
                let gain = if s.nu_t[c] > 0.0 {
                    self.w.pk[c] / s.nu_t[c]
                } else {
                    strain * strain
                };
                st.b[c] += set.alpha * gain * v;
                st.ap[c] += set.beta * w * v;
                // The grains' sinks of k and epsilon change omega = eps / (beta* k) at their
                // difference: none at the default C_e3 = 1 (`turbulence::modulation`).
                let (sk, se) = self.particle_sink(s, c);
                if se >= sk {
                    st.ap[c] += (se - sk) * v;
                } else {
                    st.b[c] += (sk - se) * w * v;
                }
                let cross =
                    (1.0 - f1) * 2.0 * m.outer.sigma_w / w * self.gradient_dot(&s.k, &omega, i, k);
                if cross >= 0.0 {
                    st.b[c] += cross * v;
                } else {
                    st.ap[c] += -cross / w * v;
                }
            }
        }
        let rw = relax_and_residual(&mut st, &omega, relax);
        let mut ww = omega;
        solve_scalar(self, &st, &mut ww, dt, sweeps);
        for c in 0..nx * nz {
            if self.grid.solid[c] {
                ww[c] = 0.0;
                s.eps[c] = 0.0;
            } else {
                ww[c] = ww[c].max(OMEGA_MIN);
                s.eps[c] = m.epsilon(s.k[c], ww[c]).max(EPS_MIN);
            }
        }
        self.w.omega = ww;
        self.w.sc = st;
        self.w.eps_fixed = omega_fixed;
        (rk, rw)
    }

    /// nu_t = a1 k / max(a1 omega, S F2).
    pub(crate) fn sst_nu_t(&mut self, s: &mut FlowState, m: KOmegaSst) {
        let nu = self.fluid.nu;
        self.ensure_wall_distance();
        self.compute_gradients(s);
        for c in 0..s.nu_t.len() {
            if self.grid.solid[c] {
                s.nu_t[c] = 0.0;
                continue;
            }
            let k = s.k[c].max(K_MIN);
            let w = m.omega(k, s.eps[c].max(EPS_MIN));
            let f2 = m.f2(k, w, self.w.wall_dist[c], nu);
            s.nu_t[c] = m.nu_t(k, w, self.w.grad[c].strain(), f2);
        }
    }
}
