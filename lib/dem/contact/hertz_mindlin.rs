//! Hertz-Mindlin with restitution-based damping (EDEM "Hertz-Mindlin (no slip)", LIGGGHTS
//! `normal hertz` + `tangential history`), docs/design.md §3.
//!
//! Formula: F_n = (4/3) E* sqrt(R*) delta^1.5 - c_n v_n (Eqs. (15), (19)), c_n = -2 sqrt(5/6)
//! beta sqrt(S_n m*); F_t = -S_t xi - c_t v_t, |F_t| <= mu_s F_cap (Eqs. (17), (20)); then the
//! cohesion of Eq. (23) is added to the normal force and the rolling torque of the rolling law.
//!
//! The Coulomb and rolling caps (`[dem] friction_normal_force`):
//! - `contact`: F_cap = max(F_n, 0), the spring-damper force of Eq. (15) before cohesion. This
//!   is Eq. (17) as the paper writes it, and EDEM's reading, where linear cohesion is an
//!   additional model that adds a normal force after the base model has limited its own
//!   tangential force. LIGGGHTS' default (`tangential_reduce off`: the cohesion model does not
//!   add its force to the one the tangential model caps by) is the same but for |F_n| in place
//!   of max(F_n, 0). A resting cohesive contact then resists sliding and rolling with the
//!   elastic force that balances the cohesion, not with the overburden alone. The default.
//! - `net`: F_cap = |F_n - F_c|, the net normal force after cohesion (LIGGGHTS with
//!   `tangential_reduce on`). At a resting cohesive contact the elastic force nearly balances
//!   the cohesion, so the cap is of the order of the overburden; and a contact pulled into net
//!   tension gains capacity the further it is pulled (the absolute value). Kept for comparison
//!   with runs made before the choice existed.
//!
//! Reference: Tsuji et al. (1992) damping; EDEM Hertz-Mindlin (no slip) documentation.
//! Restrictions: spheres; small overlaps (the stages refuse resting overlaps above 0.3 R).

use super::{
    CohesionLaw, ContactHistory, ContactInput, ContactLaw, ContactOutput, RollingInput, RollingLaw,
};
use crate::dem::material::PairParams;
use crate::dem::vec3::{add, cross, dot, norm2, scale, sub};

/// 2 sqrt(5/6), the prefactor of the EDEM/LIGGGHTS damping coefficient.
const TWO_SQRT_5_6: f64 = 1.825_741_858_350_553_8;

/// Hertz normal spring, restitution damping, Mindlin tangential spring with history and Coulomb
/// cap, plus a cohesion law `C` and a rolling law `R`.
#[derive(Clone, Copy, Debug, Default)]
pub struct HertzMindlin<C: CohesionLaw, R: RollingLaw> {
    pub cohesion: C,
    pub rolling: R,
    /// Clip a negative elastic + damping normal force to zero before cohesion is added.
    pub clip_attractive: bool,
    /// Which normal force caps the tangential force and scales the rolling torque.
    pub friction_normal_force: FrictionNormalForce,
}

/// The normal force of the Coulomb cap of Eq. (17) and of the rolling torque (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FrictionNormalForce {
    /// max(spring-damper force, 0), before cohesion: Eq. (17) as written, EDEM.
    #[default]
    Contact,
    /// |spring-damper force - cohesion|: LIGGGHTS `tangential_reduce on`.
    Net,
}

crate::registry!(FrictionNormalForce, "friction normal force", [
    "contact" => FrictionNormalForce::Contact,
    "net" => FrictionNormalForce::Net,
]);

impl<C: CohesionLaw, R: RollingLaw> ContactLaw for HertzMindlin<C, R> {
    #[inline(always)]
    fn evaluate(
        &self,
        c: &ContactInput,
        p: &PairParams,
        hist: &mut ContactHistory,
    ) -> ContactOutput {
        let n = c.n;
        let delta = c.delta;
        let sqrt_rd = (c.r_star * delta).sqrt();
        // Contact stiffnesses S_n = 2 E* sqrt(R* delta), S_t = 8 G* sqrt(R* delta) (EDEM; the
        // tangential one is Eq. (20) in effective-modulus form).
        let s_n = 2.0 * p.e_star * sqrt_rd;
        let s_t = 8.0 * p.g_star * sqrt_rd;
        // Hertz: F = (4/3) E* sqrt(R*) delta^1.5 = (2/3) S_n delta (standard form; the paper's
        // Eq. (19) carries sqrt(2R*), a typo, docs/design.md §3).
        let f_el = (2.0 / 3.0) * s_n * delta;
        // Damping F_d = -2 sqrt(5/6) beta sqrt(S m*) v (beta <= 0), replacing the paper's
        // critical-damping Eqs. (21-22), which contradict e = 0.01 of Table 1 (docs/design.md §3).
        let gamma_n = -TWO_SQRT_5_6 * p.beta * (s_n * c.m_star).sqrt();
        let gamma_t = gamma_n * p.damp_t_over_n;
        let v_n = dot(c.v_rel, n);
        let mut f_n = f_el - gamma_n * v_n;
        let mut dashpot_n = gamma_n;
        if self.clip_attractive && f_n < 0.0 {
            f_n = 0.0;
            dashpot_n = 0.0;
        }
        let f_contact = f_n;
        f_n -= self.cohesion.force(p, c);
        let f_cap = match self.friction_normal_force {
            FrictionNormalForce::Contact => f_contact.max(0.0),
            FrictionNormalForce::Net => f_n.abs(),
        };

        // Tangential spring with history (Mindlin, Eq. (17)): rotate the stored displacement into
        // the current tangent plane keeping its length, then add this step's slip.
        let v_t = sub(c.v_rel, scale(n, v_n));
        let h_old2 = norm2(hist.tangential);
        let mut h = sub(hist.tangential, scale(n, dot(hist.tangential, n)));
        let h_new2 = norm2(h);
        if h_new2 > 0.0 {
            h = scale(h, (h_old2 / h_new2).sqrt());
        }
        h = add(h, scale(v_t, c.dt));
        let f_t_max = p.mu_s * f_cap;
        let f_spring2 = s_t * s_t * norm2(h);
        let slipping = f_spring2 > f_t_max * f_t_max;
        let f_t = if slipping {
            // Coulomb slip, Eq. (17): cap the spring at mu_s |F_n| and shrink the history to it.
            let ratio = f_t_max / f_spring2.sqrt();
            h = scale(h, ratio);
            scale(h, -s_t)
        } else {
            sub(scale(h, -s_t), scale(v_t, gamma_t))
        };
        hist.tangential = h;

        let force_i = add(scale(n, f_n), f_t);
        // Torques of the tangential force about each centre: contact point at x_i - r_i n and
        // x_j + r_j n (Eq. (11)).
        let nxf = cross(n, f_t);
        let roll = self.rolling.torques(
            &RollingInput {
                mu_r: p.mu_r,
                f_cap,
                k_n: (2.0 / 3.0) * s_n,
                w_rel: c.w_rel,
                r_i: c.r_i,
                r_j: c.r_j,
                r_star: c.r_star,
                inv_inertia_i: c.inv_inertia_i,
                inv_inertia_j: c.inv_inertia_j,
                dt: c.dt,
            },
            &mut hist.rolling,
        );
        // A slipping contact's tangential force is the Coulomb cap, with no dashpot behind it.
        let dashpot_t = if slipping { 0.0 } else { gamma_t };
        ContactOutput {
            force_i,
            torque_i: add(scale(nxf, -c.r_i), roll.torque_i),
            torque_j: add(scale(nxf, -c.r_j), roll.torque_j),
            damping: [dashpot_n, dashpot_t, roll.c_i, roll.c_j],
        }
    }
}
