//! Log-law wall functions (Launder & Spalding 1974): kappa 0.4187, E 9.793, switching to the
//! linear law below y* = 11.225.

pub const KAPPA: f64 = 0.4187;
pub const E_WALL: f64 = 9.793;
pub const Y_STAR_LAM: f64 = 11.225;
/// C_mu used in the wall-function velocity scale C_mu^(1/4) k^(1/2).
pub const C_MU_WALL: f64 = 0.09;

/// Wall shear per unit density and per unit slip velocity, tau_w / (rho |U_P - U_w|) [m/s],
/// at a wall-adjacent point at distance `y` [m] with turbulent kinetic energy `k`.
/// Log law: tau_w/rho = kappa C_mu^(1/4) k^(1/2) U_P / ln(E y*), y* = C_mu^(1/4) k^(1/2) y / nu;
/// linear law nu U_P / y when y* < 11.225 or without turbulence (`k` = None).
#[inline]
pub fn shear_coefficient(nu: f64, y: f64, k: Option<f64>) -> f64 {
    if let Some(k) = k {
        let us = C_MU_WALL.powf(0.25) * k.max(0.0).sqrt();
        let ystar = us * y / nu;
        if ystar > Y_STAR_LAM {
            return KAPPA * us / (E_WALL * ystar).ln();
        }
    }
    nu / y
}

/// epsilon in a wall-adjacent cell: C_mu^(3/4) k^(3/2) / (kappa y).
#[inline]
pub fn wall_epsilon(k: f64, y: f64) -> f64 {
    C_MU_WALL.powf(0.75) * k.max(0.0).powf(1.5) / (KAPPA * y)
}

/// Production of k in a wall-adjacent cell from the wall shear: G = tau_w/rho *
/// C_mu^(1/4) k^(1/2) / (kappa y) (the log-law velocity gradient u_tau / (kappa y)).
#[inline]
pub fn wall_production(tau_over_rho: f64, k: f64, y: f64) -> f64 {
    tau_over_rho * C_MU_WALL.powf(0.25) * k.max(0.0).sqrt() / (KAPPA * y)
}

/// omega in a wall-adjacent cell, epsilon / (C_mu k) = k^(1/2) / (C_mu^(1/4) kappa y): the
/// log-law value, consistent with [`wall_epsilon`].
#[inline]
pub fn wall_omega(k: f64, y: f64) -> f64 {
    k.max(0.0).sqrt() / (C_MU_WALL.powf(0.25) * KAPPA * y)
}
