//! Rolling-friction models (`[dem] rolling`): the trait, the constant directional torque and
//! none; the elastic-plastic spring-dashpot law is `epsd.rs`.
//!
//! Formula (CDT): the constant directional torque of Ai et al. (2011, "Assessment of rolling
//! resistance models in discrete element simulations", Powder Technol. 206, 269-282, model A;
//! EDEM's "Standard Rolling Friction", LIGGGHTS `rolling_friction cdt`):
//! tau_i = -mu_r |F_n| R_i w_rel/|w_rel| on i and +mu_r |F_n| R_j w_rel/|w_rel| on j, with
//! w_rel = w_i - w_j and F_n the normal force the scene's `friction_normal_force` names.
//! Defaults: mu_r from the materials library, 0.05 snow-snow and 0.1 snow-concrete (the
//! paper's Table 1). Restrictions: a torque of constant size has no rest state of its own; the
//! one-step cap below gives it one (a static resistance below the rate it can stop in one step),
//! and it carries no elastic rolling spring, so a resting grain does not store rolling energy.

use crate::dem::vec3::{norm, scale, V3};

/// What a rolling law sees of one contact.
#[derive(Clone, Copy, Debug)]
pub struct RollingInput {
    /// Rolling friction coefficient mu_r [-].
    pub mu_r: f64,
    /// The normal force of the cap, as `friction_normal_force` names it [N].
    pub f_cap: f64,
    /// Secant normal stiffness F_el / delta [N/m] (EPSD's rolling stiffness scales with it).
    pub k_n: f64,
    /// w_i - w_j [rad/s].
    pub w_rel: V3,
    pub r_i: f64,
    /// 0 for a wall.
    pub r_j: f64,
    pub r_star: f64,
    pub inv_inertia_i: f64,
    /// 0 for a wall.
    pub inv_inertia_j: f64,
    pub dt: f64,
}

/// Rolling torques [N m] and the rotational dashpots [N m s] through which the point-implicit
/// damping (`dem::implicit`) takes the torque into each side's own block: d tau_i / d w_i =
/// -c_i I and d tau_j / d w_j = -c_j I where the law is linear in the spin, else 0 (explicit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RollingOutput {
    pub torque_i: V3,
    pub torque_j: V3,
    pub c_i: f64,
    pub c_j: f64,
}

/// A rolling-friction law, with the contact's rolling history (a torque [N m] on i, zero for
/// laws without one).
pub trait RollingLaw: Sync + Send + Copy {
    fn torques(&self, c: &RollingInput, history: &mut V3) -> RollingOutput;
}

/// Constant directional torque (EDEM type A, LIGGGHTS `rolling_friction cdt`):
/// tau_i = -mu_r |F_n| R_i w_rel/|w_rel|, tau_j = +mu_r |F_n| R_j w_rel/|w_rel|.
///
/// Chatter guard: a constant torque flips sign every step once |w_rel| is smaller than the
/// change it causes in one step, so the rolling "friction" would pump noise into a resting bed.
/// We cap the torque at the value that brings w_rel to zero in one step,
/// mu_r |F_n| <= |w_rel| / (dt (R_i/I_i + R_j/I_j)), i.e. the model becomes a static rolling
/// resistance below that rate, exactly as a Coulomb friction sticks.
///
/// The cap is per contact, so a grain's several contacts together can still remove several
/// times its rotation in one step and reverse it. Under the point-implicit damping the torque,
/// tau_i = -m R_i w_rel, is therefore also taken into each grain's own block as the dashpot
/// m R: the backward-Euler solve sums all of a grain's contacts, and its own spin can no longer
/// overshoot (restriction: partners stay explicit, as for the dashpots). Below the cap the law
/// is a dashpot, not a spring: a grain under a sustained torque creeps at a rate proportional
/// to dt, so a loose cohesive structure held by rolling resistance never rests; `epsd` holds
/// it with a spring.
#[derive(Clone, Copy, Debug, Default)]
pub struct CdtRolling;

impl RollingLaw for CdtRolling {
    #[inline(always)]
    fn torques(&self, c: &RollingInput, _history: &mut V3) -> RollingOutput {
        let w = norm(c.w_rel);
        if w == 0.0 || c.mu_r == 0.0 {
            return RollingOutput::default();
        }
        // Change of |w_rel| over one step under the full torque: dt mu_r F (R_i/I_i + R_j/I_j).
        let base = c.mu_r * c.f_cap;
        let dw = c.dt * base * (c.r_i * c.inv_inertia_i + c.r_j * c.inv_inertia_j);
        let s = if dw > w { w / dw } else { 1.0 };
        let m = base * s / w;
        RollingOutput {
            torque_i: scale(c.w_rel, -m * c.r_i),
            torque_j: scale(c.w_rel, m * c.r_j),
            c_i: m * c.r_i,
            c_j: m * c.r_j,
        }
    }
}

/// No rolling friction.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRolling;

impl RollingLaw for NoRolling {
    #[inline(always)]
    fn torques(&self, _c: &RollingInput, _history: &mut V3) -> RollingOutput {
        RollingOutput::default()
    }
}
