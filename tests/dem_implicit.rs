//! Issue 27: the point-implicit dashpots (`lib/dem/implicit.rs`). The block solve against a
//! hand-reduced 2 x 2 system, the pair's stability limit (w h < 2 whatever the damping, where the
//! explicit dashpot needs w^2 h^2 + 2 g h < 4), the stability analysis' limits, and the paper's
//! e = 0.01 restitution at the stages' default step.

mod common;

use snowdrift::dem::implicit::{solve_spd6, DampingBlock};
use snowdrift::dem::material::{effective, Interaction, Material, MaterialTable};
use snowdrift::dem::stability::{analyse, critical_step, StabilityParams};
use snowdrift::dem::{
    BlowupLimits, CohesionKind, ContactModelSpec, DemConfig, DemRng, DiameterDistribution, World,
};

const R: f64 = 1.5e-3;

#[test]
fn block_solve_matches_the_hand_reduced_rolling_system() {
    // One contact below the particle (n = +z): a tangential force F along x couples v_x with
    // w_y through the contact point's slip v_x - r w_y. Eliminating w_y from the two rows,
    //   dv_x (m + dt c_t - (dt c_t r)^2 / (I + dt c_t r^2)) = h F,
    //   dw_y = dt c_t r dv_x / (I + dt c_t r^2);
    // along z only the normal dashpot acts: dv_z = h F_z / (m + dt c_n).
    let (m, r, dt, h) = (4.24e-7, R, 2e-5, 1e-5);
    let inertia = 0.4 * m * r * r;
    let (c_n, c_t) = (3.0e-3, 2.5e-3);
    let mut b = DampingBlock::default();
    b.add([0.0, 0.0, 1.0], c_n, c_t, 0.0);
    let (fx, fz) = (1e-6, -2e-6);
    let (dv, dw) = b
        .factor(m, 1.0 / inertia, r, dt)
        .kick(h, [fx, 0.0, fz], [0.0; 3]);
    let k = dt * c_t * r;
    let want_vx = h * fx / (m + dt * c_t - k * k / (inertia + dt * c_t * r * r));
    let want_wy = k * want_vx / (inertia + dt * c_t * r * r);
    println!(
        "dv_x {:.6e} (hand {want_vx:.6e}), dw_y {:.6e} (hand {want_wy:.6e})",
        dv[0], dw[1]
    );
    assert!((dv[0] / want_vx - 1.0).abs() < 1e-12);
    assert!((dw[1] / want_wy - 1.0).abs() < 1e-12);
    assert!((dv[2] / (h * fz / (m + dt * c_n)) - 1.0).abs() < 1e-12);
    assert!(dv[1].abs() < 1e-30 && dw[0].abs() < 1e-30 && dw[2].abs() < 1e-30);
    // Rolling without slip is not resisted: a torque and force that move v_x and w_y together
    // (dv_x = r dw_y) as on a free sphere give the free sphere's response.
    let (f, t) = (1e-6, -0.4 * 1e-6 * r);
    let (dv, dw) = b
        .factor(m, 1.0 / inertia, r, dt)
        .kick(h, [f, 0.0, 0.0], [0.0, -t, 0.0]);
    println!(
        "free-rolling split: dv_x {:.6e} vs h F / m {:.6e}",
        dv[0],
        h * f / m
    );
    assert!((dv[0] / (h * f / m) - 1.0).abs() < 1e-9);
    assert!((dv[0] - r * dw[1]).abs() < 1e-9 * dv[0].abs());
    // No dashpot: the explicit kick.
    let (dv, _) = DampingBlock::default()
        .factor(m, 1.0 / inertia, r, dt)
        .kick(h, [fx, 0.0, 0.0], [0.0; 3]);
    assert!((dv[0] / (h * fx / m) - 1.0).abs() < 1e-15);
}

#[test]
fn factored_kick_equals_the_assembled_block_solve() {
    // Five contacts in assorted directions: the block of the module doc assembled as a 6 x 6
    // and solved by Cholesky, against the factored kick (Schur complement of the rotation).
    let (m, r, dt, h) = (4.24e-7, R, 2e-5, 1e-5);
    let inertia = 0.4 * m * r * r;
    let dirs: [[f64; 3]; 5] = [
        [0.0, 0.0, 1.0],
        [0.6, 0.0, 0.8],
        [-0.3, 0.4, -0.866],
        [1.0, 0.0, 0.0],
        [0.0, -0.8, 0.6],
    ];
    let mut b = DampingBlock::default();
    let mut a = [[0.0; 6]; 6];
    for i in 0..3 {
        a[i][i] = m;
        a[i + 3][i + 3] = inertia;
    }
    for (k, d) in dirs.iter().enumerate() {
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let n = [d[0] / l, d[1] / l, d[2] / l];
        let (c_n, c_t) = (
            1e-3 * (1.0 + k as f64),
            if k == 3 { 0.0 } else { 7e-4 * (2.0 + k as f64) },
        );
        b.add(n, c_n, c_t, 0.0);
        let nx = [[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                let p = if i == j { 1.0 } else { 0.0 } - n[i] * n[j];
                a[i][j] += dt * (c_n * n[i] * n[j] + c_t * p);
                a[i + 3][j + 3] += dt * c_t * r * r * p;
                a[i][j + 3] += dt * c_t * r * nx[i][j];
                a[j + 3][i] += dt * c_t * r * nx[i][j];
            }
        }
    }
    let (f, t) = ([1e-6, -3e-7, 2e-6], [4e-10, 1e-10, -2e-10]);
    let x = solve_spd6(
        &a,
        [h * f[0], h * f[1], h * f[2], h * t[0], h * t[1], h * t[2]],
    );
    let (dv, dw) = b.factor(m, 1.0 / inertia, r, dt).kick(h, f, t);
    for k in 0..3 {
        assert!(
            (dv[k] - x[k]).abs() < 1e-10 * x[k].abs().max(1e-12),
            "{dv:?} {x:?}"
        );
        assert!(
            (dw[k] - x[k + 3]).abs() < 1e-10 * x[k + 3].abs().max(1e-9),
            "{dw:?} {x:?}"
        );
    }
}

#[test]
fn spd6_solve_against_a_known_system() {
    let mut a = [[0.0; 6]; 6];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = if i == j {
                10.0 + i as f64
            } else {
                1.0 / (1.0 + (i + j) as f64)
            };
        }
    }
    let x0 = [1.0, -2.0, 0.5, 3.0, -1.0, 0.25];
    let mut b = [0.0; 6];
    for i in 0..6 {
        b[i] = (0..6).map(|j| a[i][j] * x0[j]).sum();
    }
    let x = solve_spd6(&a, b);
    for i in 0..6 {
        assert!((x[i] - x0[i]).abs() < 1e-13, "{x:?}");
    }
}

/// Two cohesive grains resting head-on at delta_c, set oscillating at 1e-3 m/s, stepped at
/// w h = `wh` for the linearised mode there (k_n = S_n - K pi R*, m*); returns the largest
/// speed over the last 100 of 1000 steps, or the error that stopped the run.
fn pair_oscillation(wh: f64, implicit: bool, cohesive_damping: bool) -> Result<f64, String> {
    let e = if cohesive_damping { 0.01 } else { 1.0 };
    let it = Interaction {
        restitution: e,
        static_friction: 0.0,
        rolling_friction: 0.0,
        cohesion_energy_density_j_m3: 11000.0,
        surface_energy_j_m2: 0.0,
    };
    let mats = MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, it), (1, 1, it)],
    )
    .unwrap();
    let p = *mats.pair(0, 0);
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (ms, rs) = (effective(m, m), effective(R, R));
    let kc = 11000.0 * std::f64::consts::PI * rs;
    let dc = (3.0 * kc / (4.0 * p.e_star * rs.sqrt())).powi(2);
    let k_n = 2.0 * p.e_star * (rs * dc).sqrt() - kc;
    let w = (k_n / ms).sqrt();
    let cfg = common::free_dem(
        wh / w,
        ContactModelSpec::default(),
        BlowupLimits {
            max_overlap_ratio: 0.5,
            ke_window_steps: 0,
            ..Default::default()
        },
        implicit,
    );
    let mut world = World::new(cfg, mats, vec![], DemRng::new(1, 0)).unwrap();
    world
        .add_particle([-R + 0.5 * dc, 0.005, 0.0], R, 0)
        .unwrap();
    world
        .add_particle([R - 0.5 * dc, 0.005, 0.0], R, 0)
        .unwrap();
    world.particles.vel[0] = [1e-3, 0.0, 0.0];
    world.particles.vel[1] = [-1e-3, 0.0, 0.0];
    world.invalidate();
    let mut vmax: f64 = 0.0;
    for k in 0..1000 {
        world.step().map_err(|e| e.to_string())?;
        let gap = (world.particles.pos[1][0] - world.particles.pos[0][0]).abs() - 2.0 * R;
        if gap > 0.0 {
            return Err(format!("separated at step {k}"));
        }
        if k >= 900 {
            for v in &world.particles.vel {
                vmax = vmax.max(v[0].abs());
            }
        }
    }
    Ok(vmax)
}

#[test]
fn implicit_dashpots_leave_the_stability_limit() {
    // At the cohesive rest the damping ratio is sqrt(5/6) |beta| sqrt(S_n / k_n) = 1.31
    // (S_n = 3 k_n there). The explicit dashpot's analysed pair limit, (wh)^2 + 5.22 wh < 4,
    // is wh < 0.68; measured here it lies between 0.8 and 1.0 (the analysis is conservative,
    // and the stages use it with the bed's mode factor measured on a bed). Implicit: wh < 2.
    let b = snowdrift::dem::material::beta_from_restitution(0.01).abs();
    let g_over_w = 2.0 * (5.0f64 / 6.0).sqrt() * b * 3f64.sqrt();
    let explicit_limit = critical_step(1.0, g_over_w);
    println!("pair limit w h: explicit analysed {explicit_limit:.3}, implicit 2");
    assert!((explicit_limit - 0.68).abs() < 0.01, "{explicit_limit}");
    assert!(pair_oscillation(0.8, false, true).unwrap() < 1e-4);
    assert!(
        pair_oscillation(1.0, false, true).is_err(),
        "explicit at w h = 1 diverges"
    );
    for wh in [1.0, 1.5, 1.9] {
        let v = pair_oscillation(wh, true, true).unwrap();
        println!("implicit at w h {wh}: largest speed over the last 100 steps {v:.3e} m/s");
        assert!(v < 1e-4, "implicit at w h {wh}: {v}");
    }
    // Undamped (e = 1) both schemes are leapfrog: stable below w h = 2 only.
    assert!(pair_oscillation(1.9, true, false).is_ok());
    assert!(pair_oscillation(2.1, true, false).is_err());
}

#[test]
fn analysis_limits_for_both_schemes() {
    let d = DiameterDistribution::zhao2016();
    let base = StabilityParams::for_bed(
        Material::snow_zhao2016(),
        Interaction::snow_snow_zhao2016(),
        0.5 * d.min_m(),
        true,
        0.1,
    );
    let ex = analyse(&base);
    let im = analyse(&StabilityParams {
        implicit_damping: true,
        ..base.clone()
    });
    // Implicit: the bed's tangential mode undamped, h = 2 / sqrt(A 3.5 S_t / m*).
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * base.r_min_m.powi(3);
    let want = 2.0 / (base.mode_factor * 3.5 * im.s_t / (0.5 * m)).sqrt();
    println!(
        "critical fraction explicit {:.4}, implicit {:.4} (ratio {:.2}); implicit h {:.4e} s vs hand {want:.4e} s",
        ex.critical_fraction,
        im.critical_fraction,
        im.critical_fraction / ex.critical_fraction,
        im.h_bed_s
    );
    assert!((im.h_bed_s / want - 1.0).abs() < 1e-9);
    assert!(im.critical_fraction / ex.critical_fraction > 4.5);
    // Explicit: the damped tangential mode, h = critical_step(A 3.5 S_t/m*, A 3.5 c_t/m*).
    let b = snowdrift::dem::material::beta_from_restitution(0.01).abs();
    let c_t = 2.0 * (5.0f64 / 6.0).sqrt() * b * (ex.s_t * 0.5 * m).sqrt();
    let a = base.mode_factor * 3.5 / (0.5 * m);
    let want_ex = critical_step(a * ex.s_t, a * c_t);
    assert!(
        (ex.h_bed_s / want_ex - 1.0).abs() < 1e-9,
        "{} vs {want_ex}",
        ex.h_bed_s
    );
}

#[test]
fn paper_restitution_at_the_stage_step() {
    // The stages' default dt for the paper's snow (safe fraction of the implicit analysis, T_R at
    // the smallest radius) against a head-on collision at 1 m/s (about 10 steps per contact).
    let ls = snowdrift::scene::Scene::load(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml"),
    )
    .unwrap();
    let table = snowdrift::stages::dem_setup::material_table(&ls.scene).unwrap();
    let ts = snowdrift::stages::dem_setup::time_step(&ls, &table, None, false).unwrap();
    let p = *table.pair(0, 0);
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (ms, rs) = (effective(m, m), effective(R, R));
    let v = 1.0;
    let tc = 2.87 * (ms * ms / (rs * p.e_star * p.e_star * v)).powf(0.2);
    let cfg = common::free_dem(
        ts.dt_s,
        ContactModelSpec {
            cohesion: CohesionKind::None,
            ..Default::default()
        },
        BlowupLimits {
            ke_window_steps: 0,
            ..Default::default()
        },
        true,
    );
    let collide = |implicit: bool| {
        let mut w = World::new(
            DemConfig {
                implicit_damping: implicit,
                ..cfg
            },
            table.clone(),
            vec![],
            DemRng::new(1, 0),
        )
        .unwrap();
        let gap = 0.2 * v * tc;
        w.add_particle([-R - gap, 0.005, 0.0], R, 0).unwrap();
        w.add_particle([R + gap, 0.005, 0.0], R, 0).unwrap();
        w.particles.vel[0] = [0.5 * v, 0.0, 0.0];
        w.particles.vel[1] = [-0.5 * v, 0.0, 0.0];
        w.invalidate();
        for _ in 0..200 {
            w.step().unwrap();
        }
        let ia = w.particles.id.iter().position(|&i| i == 0).unwrap();
        (w.particles.vel[1 - ia][0] - w.particles.vel[ia][0]) / v
    };
    let (e_im, e_ex) = (collide(true), collide(false));
    println!(
        "dt {:.3e} s = {:.4} T_R, {:.1} steps per contact: realised e {e_im:.5} implicit, {e_ex:.5} explicit (input 0.01)",
        ts.dt_s,
        ts.fraction,
        tc / ts.dt_s
    );
    assert!((e_im - 0.01).abs() < 0.002, "{e_im}");
}

#[test]
fn a_material_set_without_a_stable_step_is_refused() {
    // A snow of E = 1e-3 Pa: cohesion pulls its contacts to an overlap of many radii (the
    // Hertz force catches up with the linear cohesion only there), refused at stage start with
    // the keys and the implied overlap, before the analysis' step is used.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("snowdrift-nostep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mats = std::fs::read_to_string(root.join("data/materials/zhao2016.toml"))
        .unwrap()
        .replace("youngs_modulus_pa = 2.858e5", "youngs_modulus_pa = 1.0e-3");
    std::fs::write(dir.join("m.toml"), mats).unwrap();
    let text = std::fs::read_to_string(root.join("pipelines/quick.toml"))
        .unwrap()
        .replace(
            "[geometry]",
            &format!(
                "[materials]\nfile = \"{}\"\n\n[geometry]",
                dir.join("m.toml").display()
            ),
        );
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let ls = snowdrift::scene::Scene::load(dir.join("s.toml")).unwrap();
    let table = snowdrift::stages::dem_setup::material_table(&ls.scene).unwrap();
    let e = snowdrift::stages::dem_setup::time_step(&ls, &table, None, false).unwrap_err();
    println!("{}", e.message);
    assert_eq!(e.code, 2);
    assert!(
        e.message.contains("resting overlap") && e.message.contains("cohesion_area = \"hertz\""),
        "{}",
        e.message
    );
}

/// The block each side of a contact adds (`DampingBlock::add` with the normal from the partner,
/// as the force kernel calls it) against the contact law itself: minus the derivative of the
/// law's force and torque on each side with respect to that side's own velocity and spin, by
/// central differences, at a step so small that the tangential spring's dt S_t is negligible
/// beside the dashpot (1e-7 of it). Covers the cross block's sign, the partner's -n and a wall.
#[test]
fn block_equals_the_contact_laws_own_velocity_derivative() {
    use snowdrift::dem::contact::{
        ContactInput, ContactLaw, HertzMindlin, LinearCohesion, NoRolling,
    };
    let mats = MaterialTable::zhao2016();
    let law = HertzMindlin {
        cohesion: LinearCohesion::default(),
        rolling: NoRolling,
        clip_attractive: false,
        friction_normal_force: Default::default(),
    };
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let ii = 1.0 / (0.4 * m * R * R);
    let n = {
        let d = [0.3f64, -0.5, 0.81];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        [d[0] / l, d[1] / l, d[2] / l]
    };
    let (ri, rj) = (R, 1.2e-3);
    for wall in [false, true] {
        let rj = if wall { 0.0 } else { rj };
        let p = *mats.pair(0, if wall { 1 } else { 0 });
        // State: velocities and spins of i and j (j's ignored for a wall).
        let base: [f64; 12] = [
            1e-3, -2e-3, 5e-4, 3.0, -1.0, 2.0, -4e-4, 1e-3, 2e-4, -1.0, 0.5, 1.5,
        ];
        let eval = |s: &[f64; 12]| -> ([f64; 6], [f64; 6], [f64; 4]) {
            let (vi, wi) = ([s[0], s[1], s[2]], [s[3], s[4], s[5]]);
            let (vj, wj) = if wall {
                ([0.0; 3], [0.0; 3])
            } else {
                ([s[6], s[7], s[8]], [s[9], s[10], s[11]])
            };
            let arm = [
                ri * wi[0] + rj * wj[0],
                ri * wi[1] + rj * wj[1],
                ri * wi[2] + rj * wj[2],
            ];
            let axn = [
                arm[1] * n[2] - arm[2] * n[1],
                arm[2] * n[0] - arm[0] * n[2],
                arm[0] * n[1] - arm[1] * n[0],
            ];
            let c = ContactInput {
                n,
                delta: 2e-5,
                v_rel: [
                    vi[0] - vj[0] - axn[0],
                    vi[1] - vj[1] - axn[1],
                    vi[2] - vj[2] - axn[2],
                ],
                w_rel: [wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]],
                r_i: ri,
                r_j: rj,
                r_star: if wall { ri } else { ri * rj / (ri + rj) },
                m_star: if wall { m } else { 0.5 * m },
                inv_inertia_i: ii,
                inv_inertia_j: if wall { 0.0 } else { ii },
                dt: 1e-12,
            };
            let mut hist = snowdrift::dem::contact::ContactHistory::default();
            let o = law.evaluate(&c, &p, &mut hist);
            let fi = o.force_i;
            (
                [
                    fi[0],
                    fi[1],
                    fi[2],
                    o.torque_i[0],
                    o.torque_i[1],
                    o.torque_i[2],
                ],
                [
                    -fi[0],
                    -fi[1],
                    -fi[2],
                    o.torque_j[0],
                    o.torque_j[1],
                    o.torque_j[2],
                ],
                o.damping,
            )
        };
        let (_, _, damping) = eval(&base);
        let sides: &[(usize, V3Sign)] = if wall {
            &[(0, V3Sign::Plus)]
        } else {
            &[(0, V3Sign::Plus), (6, V3Sign::Minus)]
        };
        for &(off, sign) in sides {
            let r = if off == 0 { ri } else { rj };
            let nn = match sign {
                V3Sign::Plus => n,
                V3Sign::Minus => [-n[0], -n[1], -n[2]],
            };
            let mut b = DampingBlock::default();
            b.add(nn, damping[0], damping[1], 0.0);
            // The block as a 6 x 6 from the factor of a unit mass and inertia at dt = 1:
            // A = I + B, recovered column by column from A^-1 by the reference solver.
            let f = b.factor(1.0, 1.0, r, 1.0);
            let mut ainv = [[0.0; 6]; 6];
            for k in 0..6 {
                let mut e = [0.0; 6];
                e[k] = 1.0;
                let (dv, dw) = f.kick(1.0, [e[0], e[1], e[2]], [e[3], e[4], e[5]]);
                for i in 0..3 {
                    ainv[i][k] = dv[i];
                    ainv[i + 3][k] = dw[i];
                }
            }
            let mut want = [[0.0; 6]; 6];
            for k in 0..6 {
                let mut e = [0.0; 6];
                e[k] = 1.0;
                // Column k of A = (A^-1)^-1 e_k.
                let col = solve_spd6(&ainv, e);
                for i in 0..6 {
                    want[i][k] = col[i] - if i == k { 1.0 } else { 0.0 };
                }
            }
            let scale = damping[0].max(damping[1]);
            for k in 0..6 {
                let eps = if k < 3 { 1e-6 } else { 1e-3 };
                let (mut sp, mut sm) = (base, base);
                sp[off + k] += eps;
                sm[off + k] -= eps;
                let pick = |s: &[f64; 12]| if off == 0 { eval(s).0 } else { eval(s).1 };
                let (fp, fm) = (pick(&sp), pick(&sm));
                for i in 0..6 {
                    let d = -(fp[i] - fm[i]) / (2.0 * eps);
                    let arm = |q: usize| if q < 3 { 1.0 } else { r };
                    let tol = 1e-6 * scale * arm(i) * arm(k);
                    assert!(
                        (d - want[i][k]).abs() < tol,
                        "wall {wall}, side {off}: B[{i}][{k}] law {d:.6e} vs block {:.6e}",
                        want[i][k]
                    );
                }
            }
        }
    }
}

#[derive(Clone, Copy)]
enum V3Sign {
    Plus,
    Minus,
}
