//! Menter's k-omega SST closure (`[air] turbulence = "k_omega_sst"`).
//!
//! Formula (Menter, Kuntz & Langtry 2003, "Ten years of industrial experience with the SST
//! turbulence model", Turbulence, Heat and Mass Transfer 4, 625-632; first in Menter 1994, AIAA
//! J. 32(8), 1598-1605):
//! - dk/dt + div(u k) = div((nu + sigma_k nu_t) grad k) + P~_k - beta* k omega,
//!   P~_k = min(nu_t S^2, 10 beta* k omega);
//! - domega/dt + div(u omega) = div((nu + sigma_w nu_t) grad omega) + alpha P~_k / nu_t
//!   - beta omega^2 + 2 (1 - F1) sigma_w2 / omega grad k . grad omega;
//! - nu_t = a1 k / max(a1 omega, S F2);
//! - each of alpha, beta, sigma_k, sigma_w is F1 phi_1 + (1 - F1) phi_2, with
//!   F1 = tanh(arg1^4), arg1 = min(max(sqrt(k)/(beta* omega y), 500 nu/(y^2 omega)),
//!   4 sigma_w2 k / (CD_kw y^2)), CD_kw = max(2 sigma_w2 / omega grad k . grad omega, 1e-10),
//!   F2 = tanh(arg2^2), arg2 = max(2 sqrt(k)/(beta* omega y), 500 nu/(y^2 omega)),
//!   y the distance to the nearest wall (`wall_distance`).
//!
//! Defaults (Menter et al. 2003): beta* 0.09, a1 0.31; inner (k-omega) set alpha 5/9, beta
//! 3/40, sigma_k 0.85, sigma_w 0.5; outer (k-epsilon) set alpha 0.44, beta 0.0828, sigma_k 1.0,
//! sigma_w 0.856.
//!
//! The state keeps epsilon = beta* k omega, so every reader of the flow (checkpoints, the DEM's
//! dispersion, the figures) sees the same fields whatever the closure.
//!
//! Restrictions: used here with the log-law wall functions of `wall` (omega in a wall cell
//! fixed at sqrt(k)/(C_mu^(1/4) kappa y), the first cell centre in the log layer), not resolved
//! to y+ ~ 1 as SST is usually run; the blending then only matters away from the first cell.

/// One set of the SST model constants (inner k-omega or outer k-epsilon).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SstSet {
    pub alpha: f64,
    pub beta: f64,
    pub sigma_k: f64,
    pub sigma_w: f64,
}

/// k-omega SST constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KOmegaSst {
    pub beta_star: f64,
    pub a1: f64,
    /// Set 1, near walls (F1 = 1).
    pub inner: SstSet,
    /// Set 2, away from walls (F1 = 0).
    pub outer: SstSet,
}

impl Default for KOmegaSst {
    fn default() -> Self {
        KOmegaSst {
            beta_star: 0.09,
            a1: 0.31,
            inner: SstSet {
                alpha: 5.0 / 9.0,
                beta: 0.075,
                sigma_k: 0.85,
                sigma_w: 0.5,
            },
            outer: SstSet {
                alpha: 0.44,
                beta: 0.0828,
                sigma_k: 1.0,
                sigma_w: 0.856,
            },
        }
    }
}

impl KOmegaSst {
    /// The constants at blending weight F1: F1 inner + (1 - F1) outer.
    pub fn blend(&self, f1: f64) -> SstSet {
        let (a, b) = (&self.inner, &self.outer);
        let mix = |x: f64, y: f64| f1 * x + (1.0 - f1) * y;
        SstSet {
            alpha: mix(a.alpha, b.alpha),
            beta: mix(a.beta, b.beta),
            sigma_k: mix(a.sigma_k, b.sigma_k),
            sigma_w: mix(a.sigma_w, b.sigma_w),
        }
    }

    /// omega = epsilon / (beta* k) [1/s].
    #[inline]
    pub fn omega(&self, k: f64, eps: f64) -> f64 {
        eps / (self.beta_star * k)
    }

    /// epsilon = beta* k omega [m^2/s^3].
    #[inline]
    pub fn epsilon(&self, k: f64, omega: f64) -> f64 {
        self.beta_star * k * omega
    }

    /// The positive cross-diffusion measure CD_kw = max(2 sigma_w2 / omega grad k . grad omega,
    /// 1e-10) [1/s^2], from `gk_gw` = grad k . grad omega.
    #[inline]
    pub fn cd_kw(&self, gk_gw: f64, omega: f64) -> f64 {
        (2.0 * self.outer.sigma_w * gk_gw / omega).max(1e-10)
    }

    /// F1 at wall distance `y` [m].
    pub fn f1(&self, k: f64, omega: f64, y: f64, nu: f64, cd_kw: f64) -> f64 {
        let a = k.sqrt() / (self.beta_star * omega * y);
        let b = 500.0 * nu / (y * y * omega);
        let c = 4.0 * self.outer.sigma_w * k / (cd_kw * y * y);
        a.max(b).min(c).powi(4).tanh()
    }

    /// F2 at wall distance `y` [m].
    pub fn f2(&self, k: f64, omega: f64, y: f64, nu: f64) -> f64 {
        let a = 2.0 * k.sqrt() / (self.beta_star * omega * y);
        let b = 500.0 * nu / (y * y * omega);
        a.max(b).powi(2).tanh()
    }

    /// nu_t = a1 k / max(a1 omega, S F2) [m^2/s], S the strain-rate magnitude.
    #[inline]
    pub fn nu_t(&self, k: f64, omega: f64, strain: f64, f2: f64) -> f64 {
        self.a1 * k / (self.a1 * omega).max(strain * f2)
    }

    /// The limited production P~_k = min(P_k, 10 beta* k omega) [m^2/s^3].
    #[inline]
    pub fn limited_production(&self, pk: f64, k: f64, omega: f64) -> f64 {
        pk.min(10.0 * self.beta_star * k * omega)
    }
}
