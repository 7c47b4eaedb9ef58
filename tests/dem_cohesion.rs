//! Issue 25: which normal force caps friction and rolling at a cohesive contact, and which area
//! the linear cohesion F = K A acts through. Each figure is computed by hand from the formulas
//! in `lib/dem/contact/cohesion.rs` and `hertz_mindlin.rs` (Table 1 snow, K = 11,000 J/m^3).

mod common;

use std::f64::consts::PI;

use snowdrift::dem::contact::{
    CohesionArea, ContactHistory, ContactInput, ContactLaw, FrictionNormalForce, HertzMindlin,
    LinearCohesion, NoRolling,
};
use snowdrift::dem::material::{MaterialTable, PairParams};
use snowdrift::dem::stability::{analyse, CohesiveContact, StabilityParams};
use snowdrift::dem::{BlowupLimits, ContactModelSpec, DemRng, Interaction, Material, World};

const R: f64 = 1.5e-3;
const K: f64 = 11000.0;

fn law(cap: FrictionNormalForce, area: CohesionArea) -> HertzMindlin<LinearCohesion, NoRolling> {
    HertzMindlin {
        cohesion: LinearCohesion { area },
        rolling: NoRolling,
        clip_attractive: false,
        friction_normal_force: cap,
    }
}

/// A contact at rest at overlap `delta` between two grains of radius R (`wall`: a grain on a
/// wall), with a tangential spring stretched far past any Coulomb cap.
fn at_rest(delta: f64, wall: bool) -> (ContactInput, ContactHistory) {
    let m = 30.0 * 4.0 / 3.0 * PI * R.powi(3);
    let c = ContactInput {
        n: [0.0, 0.0, 1.0],
        delta,
        v_rel: [0.0; 3],
        w_rel: [0.0; 3],
        r_i: R,
        r_j: if wall { 0.0 } else { R },
        r_star: if wall { R } else { 0.5 * R },
        m_star: if wall { m } else { 0.5 * m },
        inv_inertia_i: 0.0,
        inv_inertia_j: 0.0,
        dt: 1e-6,
    };
    (
        c,
        ContactHistory {
            tangential: [1e-3, 0.0, 0.0],
            rolling: [0.0; 3],
        },
    )
}

fn pair(wall: bool) -> PairParams {
    *MaterialTable::zhao2016().pair(0, if wall { 1 } else { 0 })
}

/// Hertz elastic force (4/3) E* sqrt(R*) delta^1.5.
fn hertz(p: &PairParams, r_star: f64, delta: f64) -> f64 {
    4.0 / 3.0 * p.e_star * r_star.sqrt() * delta.powf(1.5)
}

/// delta_c = (3 pi c K sqrt(R*) / (4 E*))^2: where Hertz balances F = K c pi R* delta.
fn delta_c(p: &PairParams, r_star: f64, c: f64) -> f64 {
    (3.0 * PI * c * K * r_star.sqrt() / (4.0 * p.e_star)).powi(2)
}

fn tangential(cap: FrictionNormalForce, area: CohesionArea, delta: f64, wall: bool) -> (f64, f64) {
    let p = pair(wall);
    let (c, mut h) = at_rest(delta, wall);
    let o = law(cap, area).evaluate(&c, &p, &mut h);
    (
        o.force_i[2],
        (o.force_i[0].powi(2) + o.force_i[1].powi(2)).sqrt(),
    )
}

#[test]
fn coulomb_cap_at_a_resting_cohesive_contact() {
    // At delta_c the elastic force equals the cohesion: net force zero. Under "contact" the cap is
    // mu_s times the elastic force K pi R* delta_c (5.5e-4 N here); under "net" it is zero.
    let p = pair(false);
    let rs = 0.5 * R;
    let d = delta_c(&p, rs, 1.0);
    let f_el = hertz(&p, rs, d);
    assert!((f_el / (K * PI * rs * d) - 1.0).abs() < 1e-12);
    let (fn_c, ft_c) = tangential(FrictionNormalForce::Contact, CohesionArea::Hertz, d, false);
    let (fn_n, ft_n) = tangential(FrictionNormalForce::Net, CohesionArea::Hertz, d, false);
    println!(
        "delta_c {d:.4e} m, F_el {f_el:.4e} N; contact cap {ft_c:.4e} N, net cap {ft_n:.3e} N"
    );
    assert!(fn_c.abs() < 1e-12 * f_el && fn_n.abs() < 1e-12 * f_el);
    assert!((ft_c / (p.mu_s * f_el) - 1.0).abs() < 1e-12, "{ft_c}");
    assert!(ft_n < 1e-10 * f_el, "{ft_n}");
    assert!((f_el - 5.6e-4).abs() < 0.3e-4, "{f_el}");
}

#[test]
fn coulomb_cap_in_net_tension() {
    // Below delta_c the contact pulls: net = F_el - F_c < 0. "contact" caps at mu_s F_el (it
    // falls as the contact opens); "net" at mu_s |F_el - F_c|, which grows as it is pulled
    // open toward the pull-off overlap 4/9 delta_c.
    let p = pair(false);
    let rs = 0.5 * R;
    let dc = delta_c(&p, rs, 1.0);
    let mut last_net = 0.0;
    for frac in [0.9, 0.7, 0.5] {
        let d = frac * dc;
        let (f_el, f_c) = (hertz(&p, rs, d), K * PI * rs * d);
        let (fn_c, ft_c) = tangential(FrictionNormalForce::Contact, CohesionArea::Hertz, d, false);
        let (_, ft_n) = tangential(FrictionNormalForce::Net, CohesionArea::Hertz, d, false);
        assert!((fn_c - (f_el - f_c)).abs() < 1e-12 * f_c && fn_c < 0.0);
        assert!((ft_c / (p.mu_s * f_el) - 1.0).abs() < 1e-12);
        assert!((ft_n / (p.mu_s * (f_c - f_el)) - 1.0).abs() < 1e-12);
        assert!(ft_n > last_net, "net capacity grows with the pull");
        last_net = ft_n;
    }
}

#[test]
fn contact_cap_ignores_a_separating_damper() {
    // A fast-opening contact: the spring-damper force is negative (the damper pulls), so the
    // cap under "contact" is zero rather than |F|.
    let p = pair(false);
    let (mut c, mut h) = at_rest(1e-6, false);
    c.v_rel = [0.0, 0.0, 1.0];
    let o = law(FrictionNormalForce::Contact, CohesionArea::Hertz).evaluate(&c, &p, &mut h);
    assert!(o.force_i[2] < 0.0);
    assert_eq!((o.force_i[0], o.force_i[1]), (0.0, 0.0));
}

#[test]
fn areas_against_their_formulas() {
    let (rs, d) = (0.5 * R, 2e-5);
    let a = |area: CohesionArea, wall: bool| {
        if wall {
            area.area(R, 0.0, R, d)
        } else {
            area.area(R, R, rs, d)
        }
    };
    assert_eq!(a(CohesionArea::Hertz, false), PI * rs * d);
    assert!((a(CohesionArea::EdemLinearV1, false) / (4.0 * PI * rs * d) - 1.0).abs() < 1e-15);
    assert!((a(CohesionArea::EdemLinearV1, true) / (2.0 * PI * R * d) - 1.0).abs() < 1e-15);
    // EDEM's stated ratios to V2 (= Hertz): 4 between equal spheres, 2 against a geometry.
    assert!(
        (a(CohesionArea::EdemLinearV1, false) / a(CohesionArea::Hertz, false) - 4.0).abs() < 1e-12
    );
    assert!(
        (a(CohesionArea::EdemLinearV1, true) / a(CohesionArea::Hertz, true) - 2.0).abs() < 1e-12
    );
    // Intersection disc of two equal spheres at centre distance 2R - d: pi (R d - d^2/4).
    let sj = a(CohesionArea::Sjkr, false);
    assert!(
        (sj / (PI * (R * d - d * d / 4.0)) - 1.0).abs() < 1e-9,
        "{sj}"
    );
    assert!((sj / (2.0 * PI * rs * d) - 1.0).abs() < 0.01);
    // Sphere on a plane: pi (2 R d - d^2).
    let sw = a(CohesionArea::Sjkr, true);
    assert!((sw / (PI * (2.0 * R * d - d * d)) - 1.0).abs() < 1e-12);
    // Unequal spheres: a^2 from the chord of the lens, checked against the two-circle geometry.
    let (ri, rj, dd) = (1.5e-3, 1.0e-3, 1e-5);
    let dist = ri + rj - dd;
    let x = (dist * dist + ri * ri - rj * rj) / (2.0 * dist);
    let want = PI * (ri * ri - x * x);
    let got = CohesionArea::Sjkr.area(ri, rj, ri * rj / (ri + rj), dd);
    assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
}

#[test]
fn resting_overlap_of_each_area() {
    // delta_c = (3 pi c K sqrt(R*) / (4 E*))^2 with c = 1, 4 (grains) and 1, 2 (wall). EDEM's
    // original area puts a resting grain-grain contact at 0.23 R.
    for (area, c_grain, c_wall) in [
        (CohesionArea::Hertz, 1.0, 1.0),
        (CohesionArea::EdemLinearV1, 4.0, 2.0),
    ] {
        for wall in [false, true] {
            let p = pair(wall);
            let rs = if wall { R } else { 0.5 * R };
            let want = delta_c(&p, rs, if wall { c_wall } else { c_grain });
            let cc = CohesiveContact {
                e_star: p.e_star,
                r_i: R,
                r_j: if wall { 0.0 } else { R },
                k_coh_j_m3: K,
                area,
                surface_energy_j_m2: 0.0,
            };
            let got = cc.resting_overlap(0.0);
            println!(
                "{} wall={wall}: delta_c/R {:.4} (hand {:.4})",
                area.name(),
                got / R,
                want / R
            );
            assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
        }
    }
    let v1 = delta_c(&pair(false), 0.5 * R, 4.0) / R;
    assert!((v1 - 0.231).abs() < 0.005, "{v1}");
}

/// A grain held at rest against a wall by cohesion alone settles at the area's delta_c, and a
/// slowly ramped pull detaches it only above the pull-off force c K pi R delta_po / 3,
/// delta_po = (c K pi R / (1.5 k_H))^2 (the minimum of k_H d^1.5 - c K pi R d).
#[test]
fn wall_rest_and_pull_off_with_edem_original_area() {
    let c = 2.0;
    let it = Interaction {
        restitution: 0.01,
        static_friction: 0.3,
        rolling_friction: 0.0,
        cohesion_energy_density_j_m3: K,
        surface_energy_j_m2: 0.0,
    };
    let mats = MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, it), (1, 1, it)],
    )
    .unwrap();
    let p = *mats.pair(0, 1);
    let kh = 4.0 / 3.0 * p.e_star * R.sqrt();
    let kc = c * K * PI * R;
    let (d_eq, d_po) = ((kc / kh).powi(2), (kc / (1.5 * kh)).powi(2));
    let f_po = kc * d_po / 3.0;
    let m = 30.0 * 4.0 / 3.0 * PI * R.powi(3);
    let period = 2.0 * PI * (m / (0.5 * kc)).sqrt();
    let cfg = common::free_dem(
        period / 200.0,
        ContactModelSpec {
            friction_normal_force: FrictionNormalForce::Contact,
            cohesion_area: CohesionArea::EdemLinearV1,
            ..Default::default()
        },
        BlowupLimits {
            max_overlap_ratio: 0.5,
            ..Default::default()
        },
        false,
    );
    let w0 = common::dem_scene::grain_at_rest_on_floor(cfg, mats, R, d_eq);
    let rest = R - w0.particles.pos[0][2];
    assert!((rest / d_eq - 1.0).abs() < 0.01, "{rest} vs {d_eq}");
    let detaches = |f: f64| common::dem_scene::pulled_off(&w0, f, period, R);
    assert!(
        !detaches(0.99 * f_po),
        "holds below the pull-off force {f_po:.4e} N"
    );
    assert!(
        detaches(1.01 * f_po),
        "detaches above the pull-off force {f_po:.4e} N"
    );
    println!("v1 on a wall: rest {rest:.4e} m (hand {d_eq:.4e}), pull-off {f_po:.4e} N");
}

#[test]
fn stability_follows_the_area() {
    // All stiffnesses at delta_c scale with c, the damping ratio does not: without overburden
    // the critical step of the 4x area is half the Hertz one's, and delta_c is 16 times deeper.
    let base = StabilityParams::for_bed(
        Material::snow_zhao2016(),
        Interaction::snow_snow_zhao2016(),
        R,
        true,
        0.0,
    );
    let hz = analyse(&base);
    let v1 = analyse(&StabilityParams {
        cohesion_area: CohesionArea::EdemLinearV1,
        gravity_m_s2: 0.0,
        ..base.clone()
    });
    let hz0 = analyse(&StabilityParams {
        gravity_m_s2: 0.0,
        ..base.clone()
    });
    println!(
        "critical fraction: hertz {:.4}, edem_linear_v1 {:.4}; delta_rest/R {:.4} / {:.4}",
        hz.critical_fraction,
        v1.critical_fraction,
        hz.delta_rest_m / R,
        v1.delta_rest_m / R
    );
    assert!((v1.delta_rest_m / hz0.delta_rest_m - 16.0).abs() < 1e-6);
    assert!((v1.critical_fraction / hz0.critical_fraction - 0.5).abs() < 1e-6);
    let sj = analyse(&StabilityParams {
        cohesion_area: CohesionArea::Sjkr,
        gravity_m_s2: 0.0,
        ..base
    });
    // The intersection disc is ~2x Hertz: delta_c ~4x, step ~1/sqrt(2), within the disc's
    // curvature at that overlap.
    assert!((sj.delta_rest_m / hz0.delta_rest_m / 4.0 - 1.0).abs() < 0.05);
    assert!((sj.critical_fraction / hz0.critical_fraction * 2f64.sqrt() - 1.0).abs() < 0.05);
}

/// The quick scene with the given `[dem]` lines and a materials file whose snow cohesion is
/// `k_j_m3`, written into a fresh folder.
fn scene_with(
    name: &str,
    dem_lines: &str,
    k_j_m3: f64,
) -> (std::path::PathBuf, std::path::PathBuf) {
    common::dem_scene::scene_with_materials(name, dem_lines, |m| {
        m.replace(
            "cohesion_energy_density_j_m3 = 11000.0",
            &format!("cohesion_energy_density_j_m3 = {k_j_m3:.1}"),
        )
    })
}

use common::dem_scene::stage_time_step;

#[test]
fn too_deep_a_resting_overlap_is_refused_before_any_work() {
    // K doubled with EDEM's original area: delta_c = 0.23 R x 4 = 0.92 R, beyond Hertz theory.
    let (dir, scene) = scene_with("refuse", "cohesion_area = \"edem_linear_v1\"", 22000.0);
    let mesh = dir.join("mesh.h5");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_snowdrift-mesh"))
        .args([
            "--scene",
            scene.to_str().unwrap(),
            "-o",
            mesh.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let bed = dir.join("bed.h5");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_snowdrift-settle"))
        .args([
            "--scene",
            scene.to_str().unwrap(),
            "--mesh",
            mesh.to_str().unwrap(),
        ])
        .args(["-o", bed.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    let msg = String::from_utf8_lossy(&out.stderr).to_string();
    println!("{msg}");
    assert_eq!(out.status.code(), Some(2), "{msg}");
    for key in [
        "cohesion_area = \"edem_linear_v1\"",
        "cohesion_energy_density_j_m3 = 22000",
        "at most 0.3",
        "materials.toml",
    ] {
        assert!(msg.contains(key), "names {key}: {msg}");
    }
    let implied: f64 = msg
        .split("of ")
        .filter_map(|s| s.split_whitespace().next()?.parse().ok())
        .next()
        .unwrap();
    assert!((implied - 0.92).abs() < 0.03, "{implied}");
    assert!(!bed.exists());
    // The same K through the Hertz area (0.058 R) or the paper's K with the original area
    // (0.23 R) is accepted.
    let (_, ok1) = scene_with("accept1", "cohesion_area = \"hertz\"", 22000.0);
    let (_, ok2) = scene_with("accept2", "cohesion_area = \"edem_linear_v1\"", 11000.0);
    assert!(stage_time_step(&ok1).is_ok() && stage_time_step(&ok2).is_ok());
}

#[test]
fn overlap_detector_sits_above_the_scenes_own_resting_overlap() {
    let (_, scene) = scene_with(
        "limit",
        "cohesion_area = \"edem_linear_v1\"\nfriction_normal_force = \"contact\"",
        11000.0,
    );
    let ts = stage_time_step(&scene).unwrap();
    let limit = ts.resting.overlap_limit();
    println!(
        "resting grain {:.4} R, wall {:.4} R; overlap limit {limit:.4}",
        ts.resting.grain_ratio, ts.resting.wall_ratio
    );
    assert!((limit - 25.0 / 16.0 * ts.resting.max_ratio() - 0.1).abs() < 1e-12);
    assert!(ts.resting.grain_ratio > 0.2 && limit > 0.45);
    // The Hertz area keeps the old 0.1-and-a-little.
    let (_, hz) = scene_with("limit-hz", "", 11000.0);
    let hz = stage_time_step(&hz).unwrap().resting.overlap_limit();
    assert!(hz > 0.12 && hz < 0.13, "{hz}");

    // Two grains resting at the v1 delta_c (no gravity): quiet under the scene's limit, a
    // blow-up under the fixed 0.1 R it replaces; and pressed to limit + 0.02 they are caught.
    let p = pair(false);
    let dc = delta_c(&p, 0.5 * R, 4.0);
    let run = |gap_overlap: f64, max_ratio: f64| {
        let cfg = common::free_dem(
            2e-6,
            ContactModelSpec {
                cohesion_area: CohesionArea::EdemLinearV1,
                friction_normal_force: FrictionNormalForce::Contact,
                ..Default::default()
            },
            BlowupLimits {
                max_overlap_ratio: max_ratio,
                ..Default::default()
            },
            false,
        );
        let mut w = World::new(cfg, MaterialTable::zhao2016(), vec![], DemRng::new(1, 0)).unwrap();
        w.add_particle([0.0, 0.005, 0.0], R, 0).unwrap();
        w.add_particle([0.0, 0.005, 2.0 * R - gap_overlap], R, 0)
            .unwrap();
        w.run(200).map_err(|e| e.to_string())
    };
    assert!(run(dc, limit).is_ok());
    let e = run(dc, 0.1).unwrap_err();
    assert!(e.contains("overlap / radius"), "{e}");
    let e = run((limit + 0.02) * R, limit).unwrap_err();
    assert!(
        e.contains("overlap / radius") && e.contains("step 1 "),
        "{e}"
    );
}

/// Two grains touching at rest snap together under cohesion: undamped (e = 1) the overlap swings
/// to (5/4)^2 delta_c, where the elastic energy (2/5) k_H d^2.5 equals the cohesive work
/// (1/2) k_c d^2 (`stages::dem_setup::SNAP_IN_FACTOR`); the detector's limit sits above it.
#[test]
fn cohesive_snap_in_swings_to_25_16_of_the_resting_overlap() {
    let it = Interaction {
        restitution: 1.0,
        static_friction: 0.2,
        rolling_friction: 0.0,
        cohesion_energy_density_j_m3: K,
        surface_energy_j_m2: 0.0,
    };
    let mats = MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, it), (1, 1, it)],
    )
    .unwrap();
    let p = *mats.pair(0, 0);
    let dc = delta_c(&p, 0.5 * R, 4.0);
    let m = 30.0 * 4.0 / 3.0 * PI * R.powi(3);
    let k_n = 0.5 * 4.0 * K * PI * 0.5 * R;
    let dt = 2.0 * PI * (0.5 * m / k_n).sqrt() / 400.0;
    let cfg = common::free_dem(
        dt,
        ContactModelSpec {
            cohesion_area: CohesionArea::EdemLinearV1,
            ..Default::default()
        },
        BlowupLimits {
            max_overlap_ratio: 0.9,
            ke_window_steps: 0,
            ..Default::default()
        },
        true,
    );
    let mut w = World::new(cfg, mats, vec![], DemRng::new(1, 0)).unwrap();
    w.add_particle([0.0, 0.005, 0.0], R, 0).unwrap();
    w.add_particle([0.0, 0.005, 2.0 * R - 1e-3 * dc], R, 0)
        .unwrap();
    let mut peak: f64 = 0.0;
    for _ in 0..2000 {
        w.step().unwrap();
        peak = peak.max(2.0 * R - (w.particles.pos[1][2] - w.particles.pos[0][2]).abs());
    }
    let want = 25.0 / 16.0 * dc;
    println!(
        "snap-in peak {:.4} R, (25/16) delta_c {:.4} R",
        peak / R,
        want / R
    );
    assert!((peak / want - 1.0).abs() < 0.02, "{peak} vs {want}");
    assert!(peak / R < 25.0 / 16.0 * 0.2317 + 0.1);
}
