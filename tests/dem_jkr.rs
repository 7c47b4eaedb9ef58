//! The JKR cohesion (`lib/dem/contact/jkr.rs`) against Johnson-Kendall-Roberts theory (Johnson
//! 1985, "Contact Mechanics", Sect. 5.5): the contact radius at zero load, the force at first
//! touch, the force-overlap curve in its parametric form, the contact law's normal force, the
//! resting overlap of the stability analysis, and a grain held on a wall that settles at the
//! zero-load overlap and detaches above the pull-off force. Table 1 snow on concrete, gamma =
//! 0.1 J/m^2 (about ice's surface energy), which rests a 3 mm grain at about 1 % of its radius.

mod common;

use std::f64::consts::PI;

use snowdrift::dem::contact::{
    jkr_attraction, jkr_contact, CohesionKind, ContactInput, ContactLaw, HertzMindlin, JkrCohesion,
    NoRolling,
};
use snowdrift::dem::material::{MaterialTable, PairParams};
use snowdrift::dem::stability::{analyse, CohesiveContact, StabilityParams};
use snowdrift::dem::{BlowupLimits, CohesionArea, ContactModelSpec, Interaction, Material};

const R: f64 = 1.5e-3;
const GAMMA: f64 = 0.1;

fn interaction() -> Interaction {
    Interaction {
        restitution: 0.01,
        static_friction: 0.3,
        rolling_friction: 0.0,
        cohesion_energy_density_j_m3: 0.0,
        surface_energy_j_m2: GAMMA,
    }
}

fn table() -> MaterialTable {
    let it = interaction();
    MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, it), (1, 1, it)],
    )
    .unwrap()
}

fn pair(wall: bool) -> PairParams {
    *table().pair(0, if wall { 1 } else { 0 })
}

/// JKR in its parametric form (Johnson 1985, Eqs. 5.57-5.58 with K = 4 E*/3, W = 2 gamma):
/// (delta, F) at contact radius a.
fn parametric(e: f64, rs: f64, a: f64) -> (f64, f64) {
    let delta = a * a / rs - 2.0 * (PI * GAMMA * a / e).sqrt();
    let f = 4.0 * e * a.powi(3) / (3.0 * rs) - 4.0 * (PI * GAMMA * e).sqrt() * a.powf(1.5);
    (delta, f)
}

/// a_0^3 = 9 pi gamma R*^2 / E* (JKR's 6 pi W R^2 / K at zero load) and its overlap.
fn zero_load(e: f64, rs: f64) -> (f64, f64) {
    let a0 = (9.0 * PI * GAMMA * rs * rs / e).cbrt();
    (a0, parametric(e, rs, a0).0)
}

#[test]
fn zero_load_radius_and_first_touch_are_jkrs() {
    for wall in [false, true] {
        let p = pair(wall);
        let rs = if wall { R } else { 0.5 * R };
        let (a0, d0) = zero_load(p.e_star, rs);
        let (a, f) = jkr_contact(p.e_star, rs, GAMMA, d0);
        let hertz = 4.0 / 3.0 * p.e_star * rs.sqrt() * d0.powf(1.5);
        println!(
            "wall={wall}: a0 {a0:.5e} m, delta0 {d0:.5e} m = {:.4} R",
            d0 / R
        );
        assert!((a / a0 - 1.0).abs() < 1e-10, "a {a} vs a0 {a0}");
        assert!(
            f.abs() < 1e-9 * hertz,
            "zero load: F {f} N against Hertz {hertz} N"
        );
        // At first touch a^1.5 = 2 sqrt(pi gamma / E*) R* and F = -(8/3) pi gamma R*.
        let (a_t, f_t) = jkr_contact(p.e_star, rs, GAMMA, 0.0);
        let a_t_hand = (2.0 * (PI * GAMMA / p.e_star).sqrt() * rs).powf(2.0 / 3.0);
        assert!((a_t / a_t_hand - 1.0).abs() < 1e-10);
        assert!(
            (f_t / (-8.0 / 3.0 * PI * GAMMA * rs) - 1.0).abs() < 1e-9,
            "{f_t}"
        );
        // The attraction the contact law subtracts, just past first touch.
        let f_c = jkr_attraction(p.e_star, rs, GAMMA, 1e-12 * rs);
        assert!(
            (f_c / (8.0 / 3.0 * PI * GAMMA * rs) - 1.0).abs() < 1e-4,
            "{f_c}"
        );
    }
    assert!((zero_load(pair(true).e_star, R).1 / R - 0.0112).abs() < 0.0005);
}

#[test]
fn force_overlap_curve_is_the_parametric_one() {
    // From first touch to 20 times the zero-load radius (delta up to 0.5 R).
    let p = pair(false);
    let rs = 0.5 * R;
    let (a0, _) = zero_load(p.e_star, rs);
    let a_touch = (2.0 * (PI * GAMMA / p.e_star).sqrt() * rs).powf(2.0 / 3.0);
    for k in 0..40 {
        let a = a_touch * (1.0 + 0.02 * k as f64 * k as f64);
        let (delta, f_hand) = parametric(p.e_star, rs, a);
        let (a_got, f_got) = jkr_contact(p.e_star, rs, GAMMA, delta);
        let scale = f_hand.abs().max(8.0 / 3.0 * PI * GAMMA * rs);
        assert!(
            (a_got / a - 1.0).abs() < 1e-9,
            "a {a_got} vs {a} at delta {delta}"
        );
        assert!(
            (f_got - f_hand).abs() < 1e-9 * scale,
            "F {f_got} vs {f_hand}"
        );
    }
    assert!(a_touch < a0);
    // No surface energy: no attraction.
    assert_eq!(jkr_attraction(p.e_star, rs, 0.0, 1e-5), 0.0);
}

#[test]
fn contact_law_normal_force_is_jkrs() {
    // Hertz-Mindlin with the JKR cohesion at rest: the normal force on i is F_JKR(delta).
    let law = HertzMindlin {
        cohesion: JkrCohesion,
        rolling: NoRolling,
        clip_attractive: false,
        friction_normal_force: Default::default(),
    };
    let p = pair(false);
    let rs = 0.5 * R;
    let m = 30.0 * 4.0 / 3.0 * PI * R.powi(3);
    for frac in [0.2, 1.0, 3.0, 10.0] {
        let delta = frac * zero_load(p.e_star, rs).1;
        let c = ContactInput {
            n: [0.0, 0.0, 1.0],
            delta,
            v_rel: [0.0; 3],
            w_rel: [0.0; 3],
            r_i: R,
            r_j: R,
            r_star: rs,
            m_star: 0.5 * m,
            inv_inertia_i: 0.0,
            inv_inertia_j: 0.0,
            dt: 1e-6,
        };
        let o = law.evaluate(
            &c,
            &p,
            &mut snowdrift::dem::contact::ContactHistory::default(),
        );
        let want = parametric_at(p.e_star, rs, delta);
        assert!(
            (o.force_i[2] - want).abs() < 1e-9 * want.abs().max(1e-4),
            "{frac}: {} vs {want}",
            o.force_i[2]
        );
    }
}

/// F_JKR at overlap delta by bisection on the parametric curve (independent of the Newton solve).
fn parametric_at(e: f64, rs: f64, delta: f64) -> f64 {
    let (mut lo, mut hi) = ((2.0 * (PI * GAMMA / e).sqrt() * rs).powf(2.0 / 3.0), rs);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if parametric(e, rs, mid).0 < delta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    parametric(e, rs, 0.5 * (lo + hi)).1
}

#[test]
fn stability_analysis_rests_at_the_zero_load_overlap() {
    for wall in [false, true] {
        let p = pair(wall);
        let cc = CohesiveContact {
            e_star: p.e_star,
            r_i: R,
            r_j: if wall { 0.0 } else { R },
            k_coh_j_m3: 0.0,
            area: CohesionArea::Hertz,
            surface_energy_j_m2: GAMMA,
        };
        let want = zero_load(p.e_star, if wall { R } else { 0.5 * R }).1;
        let got = cc.resting_overlap(0.0);
        assert!(
            (got / want - 1.0).abs() < 1e-9,
            "wall={wall}: {got} vs {want}"
        );
    }
    // The bed analysis takes JKR's resting overlap and slope, not the linear law's.
    let base = StabilityParams {
        cohesion_law: CohesionKind::Jkr,
        gravity_m_s2: 0.0,
        ..StabilityParams::for_bed(Material::snow_zhao2016(), interaction(), R, true, 0.0)
    };
    let a = analyse(&base);
    let want = zero_load(pair(false).e_star, 0.5 * R).1;
    assert!(
        (a.delta_rest_m / want - 1.0).abs() < 1e-9,
        "{} vs {want}",
        a.delta_rest_m
    );
    assert!(a.critical_fraction.is_finite() && a.critical_fraction > 0.0);
}

/// A grain held on a wall by JKR alone comes to rest at the zero-load overlap; a slowly ramped
/// pull detaches it only above (8/3) pi gamma R, the largest attraction at delta >= 0.
#[test]
fn grain_on_a_wall_rests_at_delta_0_and_pulls_off_at_8_3_pi_gamma_r() {
    let mats = table();
    let p = *mats.pair(0, 1);
    let (_, d0) = zero_load(p.e_star, R);
    let f_po = 8.0 / 3.0 * PI * GAMMA * R;
    let m = 30.0 * 4.0 / 3.0 * PI * R.powi(3);
    let (a0, _) = zero_load(p.e_star, R);
    let period = 2.0 * PI * (m / (p.e_star * a0)).sqrt();
    let cfg = common::free_dem(
        period / 200.0,
        ContactModelSpec {
            cohesion: CohesionKind::Jkr,
            ..Default::default()
        },
        BlowupLimits::default(),
        false,
    );
    let w0 = common::dem_scene::grain_at_rest_on_floor(cfg, mats, R, d0);
    let rest = R - w0.particles.pos[0][2];
    println!("rest {rest:.5e} m (JKR zero load {d0:.5e} m), pull-off {f_po:.4e} N");
    assert!((rest / d0 - 1.0).abs() < 0.01, "{rest} vs {d0}");
    let detaches = |f: f64| common::dem_scene::pulled_off(&w0, f, period, R);
    assert!(!detaches(0.97 * f_po), "holds below {f_po:.4e} N");
    assert!(detaches(1.03 * f_po), "detaches above {f_po:.4e} N");
}

/// The scene's choices around JKR, each refused before any work: no surface energy for the
/// grains, coarse graining; and with a surface energy the stages take JKR's resting overlap.
#[test]
fn scenes_choose_jkr_by_name_and_are_refused_without_a_surface_energy() {
    use common::dem_scene::{scene_with_materials, stage_time_step};
    let with_gamma = |m: String| {
        m.replace(
            "cohesion_energy_density_j_m3 = 11000.0",
            "cohesion_energy_density_j_m3 = 11000.0\nsurface_energy_j_m2 = 0.1",
        )
    };
    let (_, ok) = scene_with_materials("jkr-ok", "cohesion = \"jkr\"", with_gamma);
    let ts = stage_time_step(&ok).unwrap();
    let want = zero_load(pair(false).e_star, 0.5 * R).1;
    println!(
        "jkr scene: dt fraction {:.4}, resting grain overlap {:.4} R",
        ts.fraction, ts.resting.grain_ratio
    );
    assert!(
        ts.resting.grain_ratio > want / R,
        "overburden deepens the rest: {}",
        ts.resting.grain_ratio
    );
    assert!(ts.resting.grain_ratio < 0.3);

    let (_, none) = scene_with_materials("jkr-none", "cohesion = \"jkr\"", |m| m);
    let msg = stage_time_step(&none).unwrap_err();
    assert!(
        msg.contains("surface_energy_j_m2 = 0") && msg.contains("cohesion = \"jkr\""),
        "{msg}"
    );

    let (_, cg) = scene_with_materials(
        "jkr-cg",
        "cohesion = \"jkr\"\ncoarse_grain_factor = 2.0",
        with_gamma,
    );
    let msg = snowdrift::scene::Scene::load(&cg).unwrap_err().to_string();
    assert!(
        msg.contains("dem.coarse_grain_factor") && msg.contains("jkr"),
        "{msg}"
    );
}
