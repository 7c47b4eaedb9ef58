//! Eqs. (25)-(33) of Sect. 3.3 and 3.5.

use super::CalibrationError;
use std::f64::consts::PI;

/// Mean particle volume V_p for diameters d ~ N(mean, sd^2): (pi/6) E[d^3] =
/// (pi/6)(mu^3 + 3 mu sigma^2). The 3-sigma truncation of docs/design.md §3 changes E[d^3] by less than
/// 1e-6 relative for sigma/mu = 0.05/3, so it is left out.
pub fn particle_volume_mean(d_mean_m: f64, d_sd_m: f64) -> f64 {
    PI / 6.0 * (d_mean_m.powi(3) + 3.0 * d_mean_m * d_sd_m * d_sd_m)
}

/// Eq. (25): n_C = V_s / V_p, the particle count for a snow volume V_s when "the gaps between
/// particles are ignored". With a bed of solid fraction phi the count is phi V_s / V_p: pass
/// `solid_fraction = 1` for the equation as printed. (Table 3's n0 matches phi ~ 0.60, see
/// table3.rs.)
pub fn n_c_from_volume(v_s_m3: f64, v_p_m3: f64, solid_fraction: f64) -> f64 {
    solid_fraction * v_s_m3 / v_p_m3
}

/// Eq. (27): T_N = n_N / n_tN (physical time, s), with n_N = n_C by Eq. (26).
pub fn t_n(n_n: f64, n_tn_per_s: f64) -> Result<f64, CalibrationError> {
    if !(n_tn_per_s > 0.0) {
        return Err(CalibrationError::Input(format!(
            "Eq. (27): natural deposition rate n_tN = {n_tn_per_s} /s must be > 0"
        )));
    }
    Ok(n_n / n_tn_per_s)
}

/// Eq. (28): T_C = n_C / n_tC (simulation time, s).
pub fn t_c(n_c: f64, n_tc_per_s: f64) -> Result<f64, CalibrationError> {
    if !(n_tc_per_s > 0.0) {
        return Err(CalibrationError::Input(format!(
            "Eq. (28): simulated inflow rate n_tC = {n_tc_per_s} /s must be > 0 (mode 1 has no \
             inflow; its simulated time is the stable time t0)"
        )));
    }
    Ok(n_c / n_tc_per_s)
}

/// Eq. (29): lambda_n = n_tN / n_tC.
pub fn lambda_n(n_tn_per_s: f64, n_tc_per_s: f64) -> f64 {
    n_tn_per_s / n_tc_per_s
}

/// Inequality (30) T_C >= lambda_n T_N and its margin.
///
/// With T_C taken from Eq. (28) and n_C = n_N (Eq. 26) the two sides are equal by construction
/// (lambda_n T_N = n_tN (n_N/n_tN) / n_tC = n_N / n_tC): the inequality only says something
/// when T_C is the time actually simulated, which must exceed n_N/n_tC because some inserted
/// particles leave the domain in suspension.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Inequality30 {
    pub t_c_s: f64,
    pub lambda_n_t_n_s: f64,
    /// T_C - lambda_n T_N, s.
    pub margin_s: f64,
    /// Margin over lambda_n T_N.
    pub margin_fraction: f64,
    pub holds: bool,
}

pub fn inequality_30(t_c_s: f64, lambda_n: f64, t_n_s: f64) -> Inequality30 {
    let rhs = lambda_n * t_n_s;
    Inequality30 {
        t_c_s,
        lambda_n_t_n_s: rhs,
        margin_s: t_c_s - rhs,
        margin_fraction: (t_c_s - rhs) / rhs,
        holds: t_c_s >= rhs,
    }
}

/// Eqs. (31)-(32): E = sum 1/2 m_i v_i^2 (translational, as in the paper), summed in index
/// order so the result does not depend on how the arrays were produced.
pub fn kinetic_energy_total(mass_kg: &[f64], speed_m_s: &[f64]) -> Result<f64, CalibrationError> {
    if mass_kg.len() != speed_m_s.len() {
        return Err(CalibrationError::Input(format!(
            "Eq. (32): {} masses but {} speeds",
            mass_kg.len(),
            speed_m_s.len()
        )));
    }
    let mut e = 0.0;
    for (i, (&m, &v)) in mass_kg.iter().zip(speed_m_s).enumerate() {
        if !(m.is_finite() && v.is_finite()) {
            return Err(CalibrationError::Input(format!(
                "Eq. (32): particle {i} has mass {m} kg, speed {v} m/s"
            )));
        }
        e += 0.5 * m * v * v;
    }
    Ok(e)
}

/// Mean particle kinetic energy E / n (principle 3 of Sect. 3.5 matches this between models), J.
pub fn mean_kinetic_energy(mass_kg: &[f64], speed_m_s: &[f64]) -> Result<f64, CalibrationError> {
    if mass_kg.is_empty() {
        return Err(CalibrationError::Input(
            "mean kinetic energy of no particles".into(),
        ));
    }
    Ok(kinetic_energy_total(mass_kg, speed_m_s)? / mass_kg.len() as f64)
}

/// Eq. (33): gamma_v = v_iC / v_iN.
pub fn gamma_v(v_ic: f64, v_in: f64) -> f64 {
    v_ic / v_in
}
