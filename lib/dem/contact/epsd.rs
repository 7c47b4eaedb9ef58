//! Elastic-plastic spring-dashpot rolling resistance (`[dem] rolling = "epsd"`).
//!
//! Formula: Ai, Chen, Rotter & Ooi (2011, "Assessment of rolling resistance models in discrete
//! element simulations", Powder Technol. 206, 269-282), model C (LIGGGHTS `rolling_friction
//! epsd`), written with EDEM's lever arms so that its full mobilisation is exactly the
//! constant directional torque of `rolling.rs`: tau_i = -mu_r F_n R_i w/|w|, tau_j = +mu_r F_n
//! R_j w/|w|. The contact stores a rolling force h [N]; with the relative rotation of one step
//! dtheta = dt (w_i - w_j) (torsion included, as this crate's constant directional torque and
//! LIGGGHTS' `torsionTorque on`):
//!   spring   h <- h - k_f dtheta,  |h| <= mu_r F_n (full mobilisation),
//!   dashpot  h_d = -c_f dtheta/dt while |h| < mu_r F_n, 0 once mobilised (Ai et al.'s f = 0),
//!   torques  R_i (h + h_d) on i, -R_j (h + h_d) on j,
//! with k_f = 2.25 k_n mu_r^2 R* (so the rotation at mobilisation, mu_r F_n / k_f, is Ai et
//! al.'s M_m / k_r with their 3D prefactor 2.25; k_n the secant normal stiffness F_el/delta, as
//! LIGGGHTS takes it), c_f = 2 eta_r sqrt(I_r k_f / a) (Ai et al.'s C_r = 2 eta_r sqrt(I_r k_r)
//! for the torque stiffness a k_f), a the arm (r_i + r_j)/2 (r_i at a wall),
//! I_r = 1 / (1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)) = 3.5 / (1/I_i + 1/I_j) for solid
//! spheres (a wall's term is zero), and F_n the normal force `friction_normal_force` names.
//! h is kept in the lab frame: the contact frame turns by a small angle per step, and not at
//! all at a resting contact.
//!
//! Why it is here: the constant directional torque has no rest state of its own. Below its
//! one-step cap it is a stiff dashpot, under a sustained torque a grain held by it creeps, and
//! under the paper's contact-force cap (Eq. 17) a loose cohesive bed held by rolling resistance
//! never settles (validation/cohesion/diary.md). The spring holds a static torque up to the
//! same limit with no motion. Torsion is in the spring because nothing else resists a grain's
//! spin about a contact normal: without it that spin rings on (measured, diary).
//!
//! Defaults: mu_r from the materials library (the paper's Table 1: 0.05 snow-snow, 0.1
//! snow-concrete), eta_r = 0.3 (Ai et al.'s recommended rolling damping ratio). Restrictions:
//! the dashpot is explicit (dt c_f a / I is about 0.05 omega_n dt per contact, far inside the
//! stable range); EDEM 2.7, which the paper used, offers the constant directional torque, so
//! this law is a deviation from the paper's method (README, model section).

use super::rolling::{RollingInput, RollingLaw, RollingOutput};
use crate::dem::vec3::{add, norm2, scale, sub, V3};

/// Ai et al.'s rolling stiffness prefactor for 3D.
pub const ROLLING_STIFFNESS_PREFACTOR: f64 = 2.25;
/// Ai et al.'s recommended rolling damping ratio eta_r.
pub const ROLLING_DAMPING_RATIO: f64 = 0.3;
/// (I + m r^2) / I of a solid sphere (I = 0.4 m r^2).
const SPHERE_INERTIA_ABOUT_CONTACT: f64 = 3.5;

#[derive(Clone, Copy, Debug, Default)]
pub struct EpsdRolling;

impl EpsdRolling {
    /// Rolling spring k_f [N/rad] (module doc).
    #[inline(always)]
    pub fn stiffness(mu_r: f64, k_n: f64, r_star: f64) -> f64 {
        ROLLING_STIFFNESS_PREFACTOR * k_n * mu_r * mu_r * r_star
    }

    /// Rolling dashpot c_f [N s] for the spring `k_f`, radii `r_i`, `r_j` and inverse inertias
    /// `ii`, `ij` (0 for a wall).
    #[inline(always)]
    pub fn dashpot(k_f: f64, r_i: f64, r_j: f64, ii: f64, ij: f64) -> f64 {
        let arm = if r_j > 0.0 { 0.5 * (r_i + r_j) } else { r_i };
        let i_r = SPHERE_INERTIA_ABOUT_CONTACT / (ii + ij);
        2.0 * ROLLING_DAMPING_RATIO * (i_r * k_f / arm).sqrt()
    }
}

impl RollingLaw for EpsdRolling {
    #[inline(always)]
    fn torques(&self, c: &RollingInput, history: &mut V3) -> RollingOutput {
        if c.mu_r == 0.0 {
            *history = [0.0; 3];
            return RollingOutput::default();
        }
        let k_f = Self::stiffness(c.mu_r, c.k_n, c.r_star);
        let mut h = sub(*history, scale(c.w_rel, k_f * c.dt));
        let h_max = c.mu_r * c.f_cap;
        let h2 = norm2(h);
        let mobilised = h2 > h_max * h_max;
        if mobilised {
            h = scale(h, h_max / h2.sqrt());
        }
        *history = h;
        let total = if mobilised {
            h
        } else {
            let c_f = Self::dashpot(k_f, c.r_i, c.r_j, c.inv_inertia_i, c.inv_inertia_j);
            add(h, scale(c.w_rel, -c_f))
        };
        RollingOutput {
            torque_i: scale(total, c.r_i),
            torque_j: scale(total, -c.r_j),
            c_i: 0.0,
            c_j: 0.0,
        }
    }
}
