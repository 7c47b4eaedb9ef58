//! The rolling laws against hand-computed values: the elastic-plastic spring-dashpot's spring,
//! dashpot and full mobilisation, its static hold where the constant directional torque creeps,
//! and torsion.

use snowdrift::dem::contact::{CdtRolling, EpsdRolling, RollingInput, RollingLaw};

const R: f64 = 1.5e-3;
const MU_R: f64 = 0.05;

/// A solid ice-density sphere of radius R: mass, inverse inertia.
fn sphere() -> (f64, f64) {
    let m = 917.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    (m, 1.0 / (0.4 * m * R * R))
}

/// Grain against a wall (r_j = 0, R* = R), cap force `f`, spin `w` about x.
fn wall_input(f: f64, k_n: f64, w: f64, dt: f64) -> RollingInput {
    let (_, ii) = sphere();
    RollingInput {
        mu_r: MU_R,
        f_cap: f,
        k_n,
        w_rel: [w, 0.0, 0.0],
        r_i: R,
        r_j: 0.0,
        r_star: R,
        inv_inertia_i: ii,
        inv_inertia_j: 0.0,
        dt,
    }
}

#[test]
fn epsd_spring_and_dashpot_match_hand_computed_values() {
    let (k_n, f, w, dt) = (2.0e3, 4.0e-4, 0.5, 1e-6);
    let (_, ii) = sphere();
    // k_f = 2.25 k_n mu_r^2 R* = 2.25 * 2000 * 0.0025 * 1.5e-3 = 1.6875e-2 N/rad.
    let k_f = 1.6875e-2;
    // c_f = 2 * 0.3 * sqrt(I_r k_f / R), I_r = 3.5 I (a wall).
    let c_f = 0.6 * (3.5 / ii * k_f / R).sqrt();
    let mut h = [0.0; 3];
    let steps = 100;
    let mut out = Default::default();
    for _ in 0..steps {
        out = EpsdRolling.torques(&wall_input(f, k_n, w, dt), &mut h);
    }
    // After 100 steps at 0.5 rad/s: dtheta = 5e-5 rad, h = -k_f dtheta (below mu_r F = 2e-5 N).
    let h_want = -k_f * 5e-5;
    assert!((h[0] / h_want - 1.0).abs() < 1e-12, "{} vs {h_want}", h[0]);
    let t_want = R * (h_want - c_f * w);
    println!(
        "spring h {:.6e} N (want {h_want:.6e}), torque {:.6e} N m (want {t_want:.6e})",
        h[0], out.torque_i[0]
    );
    assert!((out.torque_i[0] / t_want - 1.0).abs() < 1e-12);
    assert_eq!(out.torque_j, [0.0; 3]); // a wall takes no torque (r_j = 0)
}

#[test]
fn epsd_mobilised_equals_the_constant_directional_torque() {
    // A pair of unequal grains rotating far past mobilisation: the torque is mu_r F R_i on i
    // and mu_r F R_j on j, EDEM's constant directional torque, with no dashpot behind it.
    let (m, ii) = sphere();
    let (ri, rj) = (R, 1.2e-3);
    let ij = 1.0 / (0.4 * m * (rj / R).powi(3) * rj * rj);
    let w = [0.3, -0.4, 1.2];
    let c = RollingInput {
        mu_r: MU_R,
        f_cap: 3e-4,
        k_n: 2e3,
        w_rel: w,
        r_i: ri,
        r_j: rj,
        r_star: ri * rj / (ri + rj),
        inv_inertia_i: ii,
        inv_inertia_j: ij,
        dt: 1e-3,
    };
    let mut h = [0.0; 3];
    let mut e = Default::default();
    for _ in 0..50 {
        e = EpsdRolling.torques(&c, &mut h);
    }
    // (The constant directional torque at a step small enough for its one-step cap not to bind.)
    let cdt = CdtRolling.torques(&RollingInput { dt: 1e-12, ..c }, &mut [0.0; 3]);
    let size = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    println!(
        "mobilised: epsd {:.6e} / {:.6e} N m, cdt {:.6e} / {:.6e}, want {:.6e} / {:.6e}",
        size(e.torque_i),
        size(e.torque_j),
        size(cdt.torque_i),
        size(cdt.torque_j),
        MU_R * 3e-4 * ri,
        MU_R * 3e-4 * rj
    );
    for k in 0..3 {
        assert!((e.torque_i[k] - cdt.torque_i[k]).abs() < 1e-12 * size(cdt.torque_i));
        assert!((e.torque_j[k] - cdt.torque_j[k]).abs() < 1e-12 * size(cdt.torque_j));
    }
    assert!((size(e.torque_i) / (MU_R * 3e-4 * ri) - 1.0).abs() < 1e-12);
    // Reversing the rotation unloads the spring: one step back lowers |h| by k_f dt |w|.
    let h0 = size(h);
    let back = RollingInput {
        w_rel: [-w[0], -w[1], -w[2]],
        ..c
    };
    EpsdRolling.torques(&back, &mut h);
    let k_f = 2.25 * 2e3 * MU_R * MU_R * c.r_star;
    assert!((h0 - size(h) - k_f * 1e-3 * size(w)).abs() < 1e-12 * h0);
}

/// Spin of a grain on a wall under an applied torque `t_app` about x for `steps` (symplectic
/// Euler on the grain alone): returns (final spin [rad/s], rotation [rad], last rolling torque).
fn spin_under(law: impl RollingLaw, t_app: f64, steps: usize, dt: f64) -> (f64, f64, f64) {
    let (_, ii) = sphere();
    let (f, k_n) = (4.0e-4, 2.0e3);
    let (mut w, mut theta, mut h, mut t) = (0.0, 0.0, [0.0; 3], 0.0);
    for _ in 0..steps {
        let o = law.torques(&wall_input(f, k_n, w, dt), &mut h);
        t = o.torque_i[0];
        w += dt * ii * (t_app + t);
        theta += dt * w;
    }
    (w, theta, t)
}

#[test]
fn epsd_holds_a_static_torque_below_mobilisation_where_cdt_creeps() {
    let dt = 1e-6;
    let limit = MU_R * 4.0e-4 * R; // 3e-8 N m
    let t_app = 0.5 * limit;
    let (w, theta, t) = spin_under(EpsdRolling, t_app, 200_000, dt);
    // Rest: the spring carries the applied torque at theta = t_app / (R k_f).
    let theta_want = t_app / (R * 2.25 * 2.0e3 * MU_R * MU_R * R);
    println!(
        "epsd at half the limit after 0.2 s: spin {w:.3e} rad/s, rotation {theta:.6e} rad (static {theta_want:.6e}), torque {t:.6e} N m"
    );
    assert!(w.abs() < 1e-9);
    assert!((theta / theta_want - 1.0).abs() < 1e-6);
    assert!((t + t_app).abs() < 1e-6 * t_app);
    // The constant directional torque under the same load: below its one-step cap it is the
    // dashpot 1 / (dt R / I) on the surface, so the grain creeps on at w = t_app dt / I.
    let (_, ii) = sphere();
    let (w_cdt, theta_cdt, _) = spin_under(CdtRolling, t_app, 200_000, dt);
    let creep = t_app * dt * ii;
    println!("cdt: spin {w_cdt:.4e} rad/s (creep t_app dt / I = {creep:.4e}), rotation {theta_cdt:.3e} rad");
    assert!((w_cdt / creep - 1.0).abs() < 1e-3);
    // Past the limit the grain accelerates at (t_app - limit) / I.
    let (w2, _, _) = spin_under(EpsdRolling, 2.0 * limit, 100_000, dt);
    let w2_want = 0.1 * ii * limit; // (2 limit - limit) / I over 0.1 s, after a short elastic start
    println!("epsd at twice the limit after 0.1 s: spin {w2:.4e} rad/s (free-slip {w2_want:.4e})");
    assert!((w2 / w2_want - 1.0).abs() < 0.02);
}

#[test]
fn epsd_resists_torsion() {
    // Spin about the contact normal: nothing else in the contact law resists it.
    let c = RollingInput {
        w_rel: [0.0, 0.0, 2.0],
        ..wall_input(4e-4, 2e3, 0.0, 1e-6)
    };
    let mut h = [0.0; 3];
    let o = EpsdRolling.torques(&c, &mut h);
    assert!(o.torque_i[2] < 0.0 && o.torque_i[0] == 0.0 && o.torque_i[1] == 0.0);
}

/// The constant directional torque below its one-step cap is the linear dashpot c = m R on each
/// side, and that is what it hands to the point-implicit block: its own-spin derivative.
#[test]
fn cdt_block_dashpot_is_its_own_spin_derivative_below_the_cap() {
    let (m, ii) = sphere();
    let (ri, rj) = (R, 1.2e-3);
    let ij = 1.0 / (0.4 * m * (rj / R).powi(3) * rj * rj);
    let base = RollingInput {
        mu_r: MU_R,
        f_cap: 4e-4,
        k_n: 2e3,
        w_rel: [1e-3, -2e-3, 5e-4],
        r_i: ri,
        r_j: rj,
        r_star: ri * rj / (ri + rj),
        inv_inertia_i: ii,
        inv_inertia_j: ij,
        dt: 1e-6,
    };
    let out = CdtRolling.torques(&base, &mut [0.0; 3]);
    // Capped: m = 1 / (dt (R_i/I_i + R_j/I_j)) by hand.
    let m_hand = 1.0 / (1e-6 * (ri * ii + rj * ij));
    assert!(
        (out.c_i / (m_hand * ri) - 1.0).abs() < 1e-12,
        "{} {}",
        out.c_i,
        m_hand * ri
    );
    assert!((out.c_j / (m_hand * rj) - 1.0).abs() < 1e-12);
    let e = 1e-6;
    for k in 0..3 {
        let at = |d: f64| {
            let mut w = base.w_rel;
            w[k] += d; // w_i up by d (or w_j down by d)
            CdtRolling.torques(&RollingInput { w_rel: w, ..base }, &mut [0.0; 3])
        };
        let (p, q) = (at(e), at(-e));
        let dti = (p.torque_i[k] - q.torque_i[k]) / (2.0 * e);
        // w_rel = w_i - w_j: d/dw_j = -d/dw_rel.
        let dtj = -(p.torque_j[k] - q.torque_j[k]) / (2.0 * e);
        assert!(
            (dti + out.c_i).abs() < 1e-9 * out.c_i,
            "{dti} vs -{}",
            out.c_i
        );
        assert!(
            (dtj + out.c_j).abs() < 1e-9 * out.c_j,
            "{dtj} vs -{}",
            out.c_j
        );
    }
}

/// A grain held by six fixed partners through the constant directional torque below its cap:
/// each contact alone stops the spin in one step, so explicitly the six together reverse it
/// fivefold (w -> -5 w); through the implicit block the step gives w / 7 (by hand:
/// dw = -6 w / (1 + 6)), the same sign, decaying.
#[test]
fn cdt_through_the_implicit_block_cannot_overshoot_at_many_contacts() {
    use snowdrift::dem::implicit::DampingBlock;
    let (m, ii) = sphere();
    let dt = 1e-6;
    let w0 = 1e-3;
    let c = RollingInput {
        w_rel: [w0, 0.0, 0.0],
        ..wall_input(4e-4, 2e3, w0, dt)
    };
    let one = CdtRolling.torques(&c, &mut [0.0; 3]);
    let torque = 6.0 * one.torque_i[0];
    let explicit = w0 + dt * ii * torque;
    let mut b = DampingBlock::default();
    for _ in 0..6 {
        b.add([0.0, 0.0, 1.0], 0.0, 0.0, one.c_i);
    }
    let (_, dw) = b
        .factor(m, ii, R, dt)
        .kick(dt, [0.0; 3], [torque, 0.0, 0.0]);
    let implicit = w0 + dw[0];
    println!(
        "six cdt contacts, one step from {w0}: explicit {explicit:.4e}, implicit {implicit:.4e}"
    );
    assert!((explicit / w0 + 5.0).abs() < 1e-9);
    assert!((implicit / w0 - 1.0 / 7.0).abs() < 1e-9);
}
