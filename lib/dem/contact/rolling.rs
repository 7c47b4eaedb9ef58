//! Rolling-friction models (`[dem] rolling`).
//!
//! Formula: the constant directional torque of Ai et al. (2011, "Assessment of rolling
//! resistance models in discrete element simulations", Powder Technol. 206, 269-282, model A;
//! EDEM's "Standard Rolling Friction", LIGGGHTS `rolling_friction cdt`):
//! tau_i = -mu_r |F_n| R_i w_rel/|w_rel| on i and +mu_r |F_n| R_j w_rel/|w_rel| on j, with
//! w_rel = w_i - w_j and F_n the normal force the scene's `friction_normal_force` names.
//! Defaults: mu_r from the materials library, 0.05 snow-snow and 0.1 snow-concrete (the
//! paper's Table 1). Restrictions: a torque of constant size has no rest state of its own; the
//! one-step cap below gives it one (a static resistance below the rate it can stop in one step),
//! and it carries no elastic rolling spring, so a resting grain does not store rolling energy.

use crate::dem::vec3::{norm, scale, V3};

/// Rolling torques (on i, on j) [N m].
pub trait RollingLaw: Sync + Send + Copy {
    #[allow(clippy::too_many_arguments)]
    fn torques(
        &self,
        mu_r: f64,
        fn_abs: f64,
        r_i: f64,
        r_j: f64,
        w_rel: V3,
        inv_inertia_i: f64,
        inv_inertia_j: f64,
        dt: f64,
    ) -> (V3, V3);
}

/// Constant directional torque (EDEM type A, LIGGGHTS `rolling_friction cdt`):
/// tau_i = -mu_r |F_n| R_i w_rel/|w_rel|, tau_j = +mu_r |F_n| R_j w_rel/|w_rel|.
///
/// Chatter guard: a constant torque flips sign every step once |w_rel| is smaller than the
/// change it causes in one step, so the rolling "friction" would pump noise into a resting bed.
/// We cap the torque at the value that brings w_rel to zero in one step,
/// mu_r |F_n| <= |w_rel| / (dt (R_i/I_i + R_j/I_j)), i.e. the model becomes a static rolling
/// resistance below that rate, exactly as a Coulomb friction sticks.
#[derive(Clone, Copy, Debug, Default)]
pub struct CdtRolling;

impl RollingLaw for CdtRolling {
    #[inline(always)]
    fn torques(
        &self,
        mu_r: f64,
        fn_abs: f64,
        r_i: f64,
        r_j: f64,
        w_rel: V3,
        inv_inertia_i: f64,
        inv_inertia_j: f64,
        dt: f64,
    ) -> (V3, V3) {
        let w = norm(w_rel);
        if w == 0.0 || mu_r == 0.0 {
            return ([0.0; 3], [0.0; 3]);
        }
        // Change of |w_rel| over one step under the full torque: dt mu_r F (R_i/I_i + R_j/I_j).
        let base = mu_r * fn_abs;
        let dw = dt * base * (r_i * inv_inertia_i + r_j * inv_inertia_j);
        let s = if dw > w { w / dw } else { 1.0 };
        let m = base * s / w;
        (scale(w_rel, -m * r_i), scale(w_rel, m * r_j))
    }
}

/// No rolling friction.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRolling;

impl RollingLaw for NoRolling {
    #[inline(always)]
    fn torques(
        &self,
        _mu_r: f64,
        _fn_abs: f64,
        _r_i: f64,
        _r_j: f64,
        _w_rel: V3,
        _ii: f64,
        _ij: f64,
        _dt: f64,
    ) -> (V3, V3) {
        ([0.0; 3], [0.0; 3])
    }
}
