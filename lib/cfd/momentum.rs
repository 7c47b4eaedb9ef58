//! Momentum equations on the staggered control volumes (Eq. (3)):
//! d(aF u)/dt + div(aF u u) = -aF grad p / rho + div(nu_eff (grad u + grad u^T)) + (S_e - beta u)/rho.
//!
//! Per unit span. Implicit upwind + diffusion, TVD deferred correction, backward Euler in time.
//! The diagonal is a_P = sum a_nb + aF^n V/dt (+ wall shear, + beta V/rho): this is the
//! conservative form with the discrete continuity d(aF)/dt + div(aF u) = 0 subtracted, so the
//! matrix stays diagonally dominant during the iterations. The isotropic part -2/3 k of the
//! Reynolds stress is absorbed into the pressure; the transpose part div(nu_t grad u^T) is
//! explicit.

use super::bc::SideBc;
use super::linear::Stencil;
use super::solver::{CfdSolver, FaceKind};
use super::state::FlowState;
use super::turbulence::wall::shear_coefficient;

impl CfdSolver {
    /// Wall shear coefficient tau_w / (rho |dU|) [m/s] for the wall beside `cell` at distance y.
    #[inline]
    pub(crate) fn wall_coef(&self, s: &FlowState, cell: usize, y: f64) -> f64 {
        let k = (!self.turbulence.is_laminar()).then(|| s.k[cell]);
        shear_coefficient(self.fluid.nu, y, k)
    }

    pub(crate) fn assemble_u(&self, s: &FlowState, dt: Option<f64>, st: &mut Stencil) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let rho = self.fluid.rho;
        let w = &self.w;
        let conv = self.settings.convection;
        let (fu, fw, nu) = (&w.fu, &w.fw, &w.nu_eff);
        let p_out = match self.bc.east {
            SideBc::Outlet { pressure_pa } => pressure_pa,
            _ => 0.0,
        };
        for k in 0..nz {
            for i in 0..=nx {
                let r = self.iu(i, k);
                match self.u_kind[r] {
                    FaceKind::Inlet(_) | FaceKind::Wall => {
                        st.fix(r, s.u[r]);
                        continue;
                    }
                    _ => {}
                }
                let outlet = self.u_kind[r] == FaceKind::Outlet;
                let l = i - 1;
                let cl = g.idx(l, k);
                let xl = g.xc(l);
                let xr = if outlet { g.xf[nx] } else { g.xc(i) };
                let dxc = xr - xl;
                let dzk = g.dz(k);
                let vol = dxc * dzk;
                let mut b = 0.0;
                let mut ap_extra = 0.0;
                // West face at xc(l).
                let f_w = 0.5 * (fu[r - 1] + fu[r]);
                let aw = nu[cl] * dzk / g.dx(l) + f_w.max(0.0);
                // Deferred correction, west face.
                // The u row through this node: u faces 0..=nx.
                let row = r - i;
                let u_row = |m: usize| (s.u[row + m], g.xf[m]);
                let (up, down) = if f_w > 0.0 { (i - 1, i) } else { (i, i - 1) };
                b += f_w * conv.correction_on_line(up, down, nx + 1, xl, u_row);
                // East face at xc(i) (none at the outlet: zero gradient).
                let mut ae = 0.0;
                if !outlet {
                    let cr = g.idx(i, k);
                    let f_e = 0.5 * (fu[r] + fu[r + 1]);
                    ae = nu[cr] * dzk / g.dx(i) + (-f_e).max(0.0);
                    let (up, down) = if f_e > 0.0 { (i, i + 1) } else { (i + 1, i) };
                    b -= f_e * conv.correction_on_line(up, down, nx + 1, xr, u_row);
                    // Transpose stress d/dx(nu_t du/dx), explicit.
                    b += dzk
                        * (s.nu_t[cr] * (s.u[r + 1] - s.u[r]) / g.dx(i)
                            - s.nu_t[cl] * (s.u[r] - s.u[r - 1]) / g.dx(l));
                }
                // The two halves of the north/south faces: (cell column, length).
                let halves: [(usize, f64); 2] = [
                    (l, 0.5 * g.dx(l)),
                    (
                        i,
                        if outlet {
                            0.0
                        } else {
                            0.5 * g.dx(i.min(nx - 1))
                        },
                    ),
                ];
                let mut an = 0.0;
                let mut as_ = 0.0;
                for (north, side) in [(true, &self.bc.north), (false, &self.bc.south)] {
                    let at_edge = if north { k + 1 == nz } else { k == 0 };
                    if at_edge {
                        if let SideBc::Wall {
                            tangential_velocity,
                        } = side
                        {
                            for &(ci, len) in &halves {
                                if len > 0.0 {
                                    let c = g.idx(ci, k);
                                    let a = self.wall_coef(s, c, 0.5 * dzk) * len;
                                    ap_extra += a;
                                    b += a * tangential_velocity;
                                }
                            }
                        }
                        continue;
                    }
                    let kn = if north { k + 1 } else { k - 1 };
                    let fface = if north { kn } else { k };
                    let mut flux = 0.0;
                    let mut lf = 0.0;
                    let mut nsum = 0.0;
                    let mut ncount = 0.0;
                    for &(ci, len) in &halves {
                        if len <= 0.0 {
                            continue;
                        }
                        flux += 0.5 * fw[self.iw(ci, fface)] * (len / (0.5 * g.dx(ci)));
                        let c = g.idx(ci, k);
                        nsum += nu[c];
                        ncount += 1.0;
                        if self.fluid(ci, kn) {
                            lf += len;
                            nsum += nu[g.idx(ci, kn)];
                            ncount += 1.0;
                        } else {
                            // Building wall over this half.
                            let a = self.wall_coef(s, c, 0.5 * dzk) * len;
                            ap_extra += a;
                        }
                    }
                    let dzc = (g.zc(kn) - g.zc(k)).abs();
                    let diff = nsum / ncount * lf / dzc;
                    // Convection through this face; flux > 0 is +z.
                    let zface = if north { g.zf[k + 1] } else { g.zf[k] };
                    // Upwind is this u when the flux leaves toward the neighbour.
                    let (up, down) = if (flux > 0.0) == north {
                        (k, kn)
                    } else {
                        (kn, k)
                    };
                    let u_column = |m: usize| (s.u[self.iu(i, m)], g.zc(m));
                    let corr = conv.correction_on_line(up, down, nz, zface, u_column);
                    if north {
                        an = diff + (-flux).max(0.0);
                        b -= flux * corr;
                    } else {
                        as_ = diff + flux.max(0.0);
                        b += flux * corr;
                    }
                    // Transpose stress d/dz(nu_t dw/dx), explicit.
                    if !outlet {
                        let nut_c = 0.25
                            * (s.nu_t[cl]
                                + s.nu_t[g.idx(i, k)]
                                + s.nu_t[g.idx(l, kn)]
                                + s.nu_t[g.idx(i, kn)]);
                        let dw = s.w[self.iw(i, fface)] - s.w[self.iw(l, fface)];
                        b += if north { nut_c * dw } else { -nut_c * dw };
                    }
                }
                // Time, source, pressure.
                let ap0 = dt.map_or(0.0, |dt| w.afu_old[r] * vol / dt);
                let old = dt.map_or(0.0, |_| w.u_old[r]);
                b += ap0 * old;
                b += vol * s.source.u_explicit[r] / rho;
                ap_extra += vol * s.source.u_beta[r] / rho;
                let pr = if outlet { p_out } else { s.p[g.idx(i, k)] };
                b -= w.afu[r] * dzk * (pr - s.p[cl]) / rho;
                st.aw[r] = aw;
                st.ae[r] = ae;
                st.an[r] = an;
                st.as_[r] = as_;
                st.ap[r] = aw + ae + an + as_ + ap0 + ap_extra;
                st.b[r] = b;
            }
        }
    }

    pub(crate) fn assemble_w(&self, s: &FlowState, dt: Option<f64>, st: &mut Stencil) {
        let g = &self.grid;
        let (nx, nz) = (g.nx(), g.nz());
        let rho = self.fluid.rho;
        let w = &self.w;
        let conv = self.settings.convection;
        let (fu, fw, nu) = (&w.fu, &w.fw, &w.nu_eff);
        for k in 0..=nz {
            for i in 0..nx {
                let r = self.iw(i, k);
                if self.w_kind[r] != FaceKind::Unknown {
                    st.fix(r, s.w[r]);
                    continue;
                }
                let bl = k - 1;
                let cb = g.idx(i, bl);
                let ct = g.idx(i, k);
                let (zb, zt) = (g.zc(bl), g.zc(k));
                let dzc = zt - zb;
                let dxi = g.dx(i);
                let vol = dxi * dzc;
                let mut b = 0.0;
                let mut ap_extra = 0.0;
                let sr = nx; // stride between w rows
                             // South face at zc(bl).
                let f_s = 0.5 * (fw[r - sr] + fw[r]);
                let as_ = nu[cb] * dxi / g.dz(bl) + f_s.max(0.0);
                // The w column through this node: w faces 0..=nz.
                let column = r - k * sr;
                let w_column = |m: usize| (s.w[column + m * sr], g.zf[m]);
                let (up, down) = if f_s > 0.0 { (k - 1, k) } else { (k, k - 1) };
                b += f_s * conv.correction_on_line(up, down, nz + 1, zb, w_column);
                // North face at zc(k).
                let f_n = 0.5 * (fw[r] + fw[r + sr]);
                let an = nu[ct] * dxi / g.dz(k) + (-f_n).max(0.0);
                let (up, down) = if f_n > 0.0 { (k, k + 1) } else { (k + 1, k) };
                b -= f_n * conv.correction_on_line(up, down, nz + 1, zt, w_column);
                // Transpose stress d/dz(nu_t dw/dz), explicit.
                b += dxi
                    * (s.nu_t[ct] * (s.w[r + sr] - s.w[r]) / g.dz(k)
                        - s.nu_t[cb] * (s.w[r] - s.w[r - sr]) / g.dz(bl));
                let halves: [(usize, f64); 2] = [(bl, 0.5 * g.dz(bl)), (k, 0.5 * g.dz(k))];
                let mut ae = 0.0;
                let mut aw = 0.0;
                for (east, side) in [(true, &self.bc.east), (false, &self.bc.west)] {
                    let at_edge = if east { i + 1 == nx } else { i == 0 };
                    if at_edge {
                        match side {
                            SideBc::Wall {
                                tangential_velocity,
                            } => {
                                for &(ck, len) in &halves {
                                    let c = g.idx(i, ck);
                                    let a = self.wall_coef(s, c, 0.5 * dxi) * len;
                                    ap_extra += a;
                                    b += a * tangential_velocity;
                                }
                            }
                            SideBc::Inlet(_) => {
                                // w = 0 on the inlet: diffusion over half a cell + inflow.
                                let mut flux = 0.0;
                                for &(ck, len) in &halves {
                                    let c = g.idx(i, ck);
                                    ap_extra += nu[c] * len / (0.5 * dxi);
                                    flux += 0.5 * fu[self.iu(0, ck)];
                                }
                                ap_extra += flux.max(0.0);
                            }
                            _ => {}
                        }
                        continue;
                    }
                    let inb = if east { i + 1 } else { i - 1 };
                    let fface = if east { i + 1 } else { i };
                    let mut flux = 0.0;
                    let mut lf = 0.0;
                    let mut nsum = 0.0;
                    let mut ncount = 0.0;
                    for &(ck, len) in &halves {
                        flux += 0.5 * fu[self.iu(fface, ck)];
                        let c = g.idx(i, ck);
                        nsum += nu[c];
                        ncount += 1.0;
                        if self.fluid(inb, ck) {
                            lf += len;
                            nsum += nu[g.idx(inb, ck)];
                            ncount += 1.0;
                        } else {
                            ap_extra += self.wall_coef(s, c, 0.5 * dxi) * len;
                        }
                    }
                    let dxc = (g.xc(inb) - g.xc(i)).abs();
                    let diff = nsum / ncount * lf / dxc;
                    let xface = g.xf[fface];
                    let (up, down) = if (flux > 0.0) == east {
                        (i, inb)
                    } else {
                        (inb, i)
                    };
                    let w_row = |m: usize| (s.w[self.iw(m, k)], g.xc(m));
                    let corr = conv.correction_on_line(up, down, nx, xface, w_row);
                    if east {
                        ae = diff + (-flux).max(0.0);
                        b -= flux * corr;
                    } else {
                        aw = diff + flux.max(0.0);
                        b += flux * corr;
                    }
                    // Transpose stress d/dx(nu_t du/dz), explicit.
                    let nut_c = 0.25
                        * (s.nu_t[cb]
                            + s.nu_t[ct]
                            + s.nu_t[g.idx(inb, bl)]
                            + s.nu_t[g.idx(inb, k)]);
                    let du = s.u[self.iu(fface, k)] - s.u[self.iu(fface, bl)];
                    b += if east { nut_c * du } else { -nut_c * du };
                }
                let ap0 = dt.map_or(0.0, |dt| w.afw_old[r] * vol / dt);
                let old = dt.map_or(0.0, |_| w.w_old[r]);
                b += ap0 * old;
                b += vol * s.source.w_explicit[r] / rho;
                ap_extra += vol * s.source.w_beta[r] / rho;
                b -= w.afw[r] * dxi * (s.p[ct] - s.p[cb]) / rho;
                st.aw[r] = aw;
                st.ae[r] = ae;
                st.an[r] = an;
                st.as_[r] = as_;
                st.ap[r] = aw + ae + an + as_ + ap0 + ap_extra;
                st.b[r] = b;
            }
        }
    }
}
