//! Model constants and source terms of the k-epsilon closures (`[air] turbulence`).
//!
//! Formula: nu_t = C_mu k^2 / eps; dk/dt + div(u k) = div((nu + nu_t/sigma_k) grad k) + P_k - eps;
//! deps/dt + div(u eps) = div((nu + nu_t/sigma_eps) grad eps) + S_eps, with, per closure:
//! - standard (Launder & Spalding 1974, "The numerical computation of turbulent flows", Comput.
//!   Methods Appl. Mech. Eng. 3, 269-289): P_k = nu_t S^2, S_eps = C1 eps/k P_k - C2 eps^2/k,
//!   C_mu 0.09, C1 1.44, C2 1.92, sigma_k 1.0, sigma_eps 1.3;
//! - Kato-Launder (1993, Proc. 9th Symp. Turbulent Shear Flows): P_k = nu_t S Omega, else the
//!   standard model;
//! - realizable (Shih, Liou, Shabbir, Yang & Zhu 1995, Comput. Fluids 24(3), 227-238; the
//!   paper's Table 2): C_mu = 1/(A0 + A_s k U*/eps), A0 4.04, S_eps = C1 S eps - C2 eps^2/(k +
//!   sqrt(nu eps)), C1 = max(0.43, eta/(eta + 5)), eta = S k/eps, C2 1.9, sigma_k 1.0, sigma_eps 1.2.
//!
//! Defaults: realizable, as the paper. Restrictions: high-Reynolds-number forms, used with the
//! log-law wall functions of `wall.rs` (the first cell centre in the log layer); all three give
//! a weaker near-roof recirculation than the wind tunnel's -0.4 (docs/verification.md).

/// Cell-centred velocity gradient in the x-z plane [1/s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VelocityGradient {
    pub dudx: f64,
    pub dudz: f64,
    pub dwdx: f64,
    pub dwdz: f64,
}

impl VelocityGradient {
    /// Strain-rate magnitude S = sqrt(2 S_ij S_ij).
    pub fn strain(&self) -> f64 {
        let sxz = self.dudz + self.dwdx;
        (2.0 * (self.dudx * self.dudx + self.dwdz * self.dwdz) + sxz * sxz).sqrt()
    }
    /// Vorticity magnitude Omega = sqrt(2 W_ij W_ij).
    pub fn vorticity(&self) -> f64 {
        (self.dudz - self.dwdx).abs()
    }
}

/// A k-epsilon closure: eddy-viscosity coefficient, production of k, and the epsilon source
/// written as `explicit - implicit * eps` [m^2/s^4].
pub trait KEpsClosure: Copy + Send + Sync {
    fn sigma_k(&self) -> f64;
    fn sigma_eps(&self) -> f64;
    /// C_mu (constant or variable).
    fn c_mu(&self, k: f64, eps: f64, g: &VelocityGradient) -> f64;
    /// Production of k per unit mass [m^2/s^3].
    fn production(&self, nu_t: f64, g: &VelocityGradient) -> f64;
    /// (explicit, implicit) parts of the epsilon source.
    fn eps_source(&self, k: f64, eps: f64, pk: f64, g: &VelocityGradient, nu: f64) -> (f64, f64);
}

/// Launder & Spalding (1974): C_mu 0.09, C1 1.44, C2 1.92, sigma_k 1.0, sigma_eps 1.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandardKe {
    pub c_mu: f64,
    pub c1: f64,
    pub c2: f64,
    pub sigma_k: f64,
    pub sigma_eps: f64,
}

impl Default for StandardKe {
    fn default() -> Self {
        StandardKe {
            c_mu: 0.09,
            c1: 1.44,
            c2: 1.92,
            sigma_k: 1.0,
            sigma_eps: 1.3,
        }
    }
}

impl KEpsClosure for StandardKe {
    fn sigma_k(&self) -> f64 {
        self.sigma_k
    }
    fn sigma_eps(&self) -> f64 {
        self.sigma_eps
    }
    fn c_mu(&self, _k: f64, _eps: f64, _g: &VelocityGradient) -> f64 {
        self.c_mu
    }
    // P_k = nu_t S^2 (Boussinesq).
    fn production(&self, nu_t: f64, g: &VelocityGradient) -> f64 {
        let s = g.strain();
        nu_t * s * s
    }
    // C1 eps/k P_k - C2 eps^2/k.
    fn eps_source(&self, k: f64, eps: f64, pk: f64, _g: &VelocityGradient, _nu: f64) -> (f64, f64) {
        (self.c1 * eps / k * pk, self.c2 * eps / k)
    }
}

/// Kato & Launder (1993): P_k = nu_t S Omega, which removes the spurious k build-up at
/// stagnation (leading edge), where S is large but Omega ~ 0. Other terms as `StandardKe`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct KatoLaunder {
    pub base: StandardKe,
}

impl KEpsClosure for KatoLaunder {
    fn sigma_k(&self) -> f64 {
        self.base.sigma_k
    }
    fn sigma_eps(&self) -> f64 {
        self.base.sigma_eps
    }
    fn c_mu(&self, _k: f64, _eps: f64, _g: &VelocityGradient) -> f64 {
        self.base.c_mu
    }
    fn production(&self, nu_t: f64, g: &VelocityGradient) -> f64 {
        nu_t * g.strain() * g.vorticity()
    }
    fn eps_source(&self, k: f64, eps: f64, pk: f64, g: &VelocityGradient, nu: f64) -> (f64, f64) {
        self.base.eps_source(k, eps, pk, g, nu)
    }
}

/// Shih, Liou, Shabbir, Yang & Zhu (1995) realizable k-epsilon: C2 1.9, sigma_k 1.0,
/// sigma_eps 1.2, A0 4.04; C_mu = 1/(A0 + A_s k U*/eps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealizableKe {
    pub a0: f64,
    pub c2: f64,
    pub sigma_k: f64,
    pub sigma_eps: f64,
}

impl Default for RealizableKe {
    fn default() -> Self {
        RealizableKe {
            a0: 4.04,
            c2: 1.9,
            sigma_k: 1.0,
            sigma_eps: 1.2,
        }
    }
}

impl KEpsClosure for RealizableKe {
    fn sigma_k(&self) -> f64 {
        self.sigma_k
    }
    fn sigma_eps(&self) -> f64 {
        self.sigma_eps
    }
    // Shih et al. (1995) Eqs. for C_mu: A_s = sqrt(6) cos(phi), phi = acos(sqrt(6) W)/3,
    // W = S_ij S_jk S_ki / S~^3, U* = sqrt(S_ij S_ij + W_ij W_ij).
    fn c_mu(&self, k: f64, eps: f64, g: &VelocityGradient) -> f64 {
        let (sxx, szz, sxz) = (g.dudx, g.dwdz, 0.5 * (g.dudz + g.dwdx));
        let wxz = 0.5 * (g.dudz - g.dwdx);
        let ss = sxx * sxx + szz * szz + 2.0 * sxz * sxz;
        let ww = 2.0 * wxz * wxz;
        let st = ss.sqrt();
        // trace(S^3) of the 2x2 strain tensor (the y-components vanish in 2D).
        let tr3 = sxx.powi(3) + szz.powi(3) + 3.0 * sxz * sxz * (sxx + szz);
        let w = if st > 1e-30 { tr3 / st.powi(3) } else { 0.0 };
        let phi = ((6f64.sqrt() * w).clamp(-1.0, 1.0)).acos() / 3.0;
        let a_s = 6f64.sqrt() * phi.cos();
        let ustar = (ss + ww).sqrt();
        1.0 / (self.a0 + a_s * k * ustar / eps.max(1e-30))
    }
    fn production(&self, nu_t: f64, g: &VelocityGradient) -> f64 {
        let s = g.strain();
        nu_t * s * s
    }
    // eps source C1 S eps - C2 eps^2/(k + sqrt(nu eps)), C1 = max(0.43, eta/(eta+5)), eta = S k/eps.
    fn eps_source(&self, k: f64, eps: f64, _pk: f64, g: &VelocityGradient, nu: f64) -> (f64, f64) {
        let s = g.strain();
        let eta = s * k / eps;
        let c1 = (eta / (eta + 5.0)).max(0.43);
        (c1 * s * eps, self.c2 * eps / (k + (nu * eps).sqrt()))
    }
}
