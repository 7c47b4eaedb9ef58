//! Contact-law tests against analytical values (docs/design.md §4, rung 1). Each test states its time
//! step in steps per Hertz contact duration (>= 50).

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::material::{effective, Interaction, Material, MaterialTable, PairParams};
use snowdrift::dem::{
    BlowupLimits, CohesionKind, DemConfig, DemRng, Domain, NormalKind, RollingKind, Wall,
    WallShape, World,
};
use snowdrift::validation::ladder::{record, Rung};

const W: f64 = 0.011;
const R: f64 = 1.5e-3;

/// The verification ladder's record of one figure (listed in the validation report).
fn ladder(test: &str, quantity: &str, measured: f64, reference: f64, tol: f64, source: &str) {
    let r = Rung::new(
        1,
        &format!("dem_contact::{test}"),
        quantity,
        measured,
        reference,
        tol,
        source,
    );
    let _ = record(&r);
}

fn table(e: f64, mu_s: f64, mu_r: f64, k: f64) -> MaterialTable {
    let it = Interaction {
        restitution: e,
        static_friction: mu_s,
        rolling_friction: mu_r,
        cohesion_energy_density_j_m3: k,
        surface_energy_j_m2: 0.0,
    };
    MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, it), (1, 1, it)],
    )
    .unwrap()
}

fn spec(cohesion: bool, rolling: bool, clip: bool) -> ContactModelSpec {
    ContactModelSpec {
        normal: NormalKind::HertzMindlin,
        cohesion: if cohesion {
            CohesionKind::LinearArea
        } else {
            CohesionKind::None
        },
        rolling: if rolling {
            RollingKind::Cdt
        } else {
            RollingKind::None
        },
        clip_attractive: clip,
        ..Default::default()
    }
}

fn world(mats: MaterialTable, spec: ContactModelSpec, g: f64, dt: f64, ground: bool) -> World {
    let cfg = DemConfig {
        dt_s: dt,
        gravity_m_s2: [0.0, 0.0, -g],
        domain: Domain {
            x_min: -10.0,
            x_max: 10.0,
            z_min: -1.0,
            z_max: 10.0,
            span_m: W,
        },
        skin_m: 3e-4,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact: spec,
        blowup: BlowupLimits::default(),
        implicit_damping: true,
    };
    let walls = if ground {
        vec![Wall {
            shape: WallShape::PlaneZ { z_m: 0.0 },
            material: 1,
        }]
    } else {
        vec![]
    };
    World::new(cfg, mats, walls, DemRng::new(7, 0)).unwrap()
}

fn idx(w: &World, id: u64) -> usize {
    w.particles.id.iter().position(|&i| i == id).unwrap()
}

/// Hertz contact duration 2.87 (m*^2 / (R* E*^2 v))^(1/5) for impact speed v.
fn hertz_duration(m_star: f64, r_star: f64, e_star: f64, v: f64) -> f64 {
    2.87 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2)
}

/// Head-on collision of two equal snow particles at relative speed v; returns (realised
/// restitution, contact duration).
fn collide(e: f64, clip: bool, v: f64, steps_per_contact: f64) -> (f64, f64) {
    let mats = table(e, 0.0, 0.0, 0.0);
    let pp = *mats.pair(0, 0);
    let m = Material::snow_zhao2016().density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = hertz_duration(effective(m, m), effective(R, R), pp.e_star, v);
    let dt = tc / steps_per_contact;
    let mut w = world(mats, spec(false, false, clip), 0.0, dt, false);
    let gap = 0.2 * v * tc;
    let a = w.add_particle([-R - gap, 0.5 * W, 0.0], R, 0).unwrap();
    let b = w.add_particle([R + gap, 0.5 * W, 0.0], R, 0).unwrap();
    let (ia, ib) = (idx(&w, a), idx(&w, b));
    w.particles.vel[ia] = [0.5 * v, 0.0, 0.0];
    w.particles.vel[ib] = [-0.5 * v, 0.0, 0.0];
    w.invalidate();
    let mut t_start = None;
    let mut t_end = None;
    for _ in 0..(20.0 * steps_per_contact) as usize {
        w.step().unwrap();
        let (ia, ib) = (idx(&w, a), idx(&w, b));
        let d = w.particles.pos[ib][0] - w.particles.pos[ia][0];
        let touching = d < 2.0 * R;
        if touching && t_start.is_none() {
            // Interpolate the start inside the step from the approach speed.
            t_start = Some(w.time_s - (2.0 * R - d) / v);
        }
        if !touching && t_start.is_some() && t_end.is_none() {
            let vs = w.particles.vel[ib][0] - w.particles.vel[ia][0];
            t_end = Some(w.time_s - (d - 2.0 * R) / vs);
        }
    }
    let (ia, ib) = (idx(&w, a), idx(&w, b));
    assert!(
        t_end.is_some(),
        "v = {v}: no separation; positions {:?} {:?} rebuilds {}",
        w.particles.pos[ia],
        w.particles.pos[ib],
        w.neighbour_rebuilds()
    );
    let v_after = w.particles.vel[ib][0] - w.particles.vel[ia][0];
    (v_after / v, t_end.unwrap() - t_start.unwrap())
}

#[test]
fn restitution_realised_equals_input_without_clip() {
    // dt = t_contact / 200.
    for &e in &[0.01, 0.1, 0.5, 0.9] {
        let (er, _) = collide(e, false, 1.0, 200.0);
        println!("restitution: input {e}, realised {er:.5} (no clip)");
        let tol = if e == 0.01 { 0.001 } else { 0.02 * e };
        ladder(
            "restitution_realised_equals_input_without_clip",
            &format!("restitution for e = {e}, no clip, 200 steps/contact"),
            er,
            e,
            tol,
            "the input e",
        );
        if e == 0.01 {
            assert!((er - e).abs() < 0.001, "e = {e}: realised {er}");
        } else {
            assert!((er - e).abs() < 0.02 * e, "e = {e}: realised {er}");
        }
    }
}

#[test]
fn restitution_error_falls_with_the_step() {
    // The half-step velocity in the damping force is a first-order error for the heavily damped
    // e = 0.01; it must shrink as dt does (reference value 0.0100 from RK4 at 2e5 steps).
    let errs: Vec<f64> = [200.0, 400.0, 800.0]
        .iter()
        .map(|&s| (collide(0.01, false, 1.0, s).0 - 0.01).abs())
        .collect();
    println!(
        "restitution e = 0.01: |error| {:.2e} (200 steps/contact), {:.2e} (400), {:.2e} (800)",
        errs[0], errs[1], errs[2]
    );
    assert!(errs[1] < 0.7 * errs[0] && errs[2] < 0.7 * errs[1]);
}

#[test]
fn restitution_with_clip_matches_reference_table() {
    // data/reference/hertz_tsuji_restitution_check.csv: clip column.
    for &(e, reference) in &[(0.01, 0.1729), (0.1, 0.2527), (0.5, 0.5503), (0.9, 0.9020)] {
        let (er, _) = collide(e, true, 1.0, 200.0);
        println!("restitution: input {e}, realised {er:.5} with clip, reference {reference}");
        ladder(
            "restitution_with_clip_matches_reference_table",
            &format!("restitution for e = {e}, attractive end clipped"),
            er,
            reference,
            0.02 * reference,
            "data/reference/hertz_tsuji_restitution_check.csv",
        );
        assert!(
            (er - reference).abs() < 0.02 * reference,
            "e = {e}: {er} vs {reference}"
        );
    }
}

#[test]
fn restitution_is_independent_of_impact_speed() {
    for &v in &[0.1, 2.0] {
        let (er, _) = collide(0.5, false, v, 200.0);
        println!("restitution at v = {v} m/s: {er:.5} (input 0.5)");
        assert!((er - 0.5).abs() < 0.01);
    }
}

#[test]
fn hertz_contact_duration() {
    // Elastic (e = 1) head-on collision, 200 steps per contact; 2.87 (m*^2/(R* E*^2 v))^(1/5).
    let mats = table(1.0, 0.0, 0.0, 0.0);
    let e_star = mats.pair(0, 0).e_star;
    // 2 m/s is near the speed at which the overlap reaches the 10 % blow-up limit.
    for &v in &[0.3, 1.0, 2.0] {
        let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
        let tc_ref = hertz_duration(m / 2.0, R / 2.0, e_star, v);
        let (er, tc) = collide(1.0, false, v, 200.0);
        println!(
            "contact duration at v = {v} m/s: {tc:.5e} s, Hertz {tc_ref:.5e} s, ratio {:.5}; e = {er:.6}",
            tc / tc_ref
        );
        ladder(
            "hertz_contact_duration",
            &format!("Hertz contact duration / reference at {v} m/s"),
            tc / tc_ref,
            1.0,
            0.02,
            "2.87 (m*^2/(R* E*^2 v))^(1/5)",
        );
        assert!((tc / tc_ref - 1.0).abs() < 0.02);
        assert!((er - 1.0).abs() < 1e-3);
    }
}

/// A particle bouncing on the ground, e = 1, no friction: relative energy error over ten
/// contacts, measured out of contact.
fn bounce_energy_error(steps_per_contact: f64) -> f64 {
    let mats = table(1.0, 0.0, 0.0, 0.0);
    let e_star = mats.pair(0, 1).e_star;
    let g: f64 = 9.81;
    let h: f64 = 2e-3;
    let v_imp = (2.0 * g * h).sqrt();
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = hertz_duration(m, R, e_star, v_imp);
    let dt = tc / steps_per_contact;
    let mut w = world(mats, spec(false, false, false), g, dt, true);
    w.config.blowup.ke_window_steps = 0;
    let a = w.add_particle([0.0, 0.5 * W, R + h], R, 0).unwrap();
    let energy = |w: &World| {
        let i = idx(w, a);
        let v = w.particles.vel[i];
        0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + m * g * w.particles.pos[i][2]
    };
    let e0 = energy(&w);
    let mut contacts = 0;
    let mut was = false;
    let mut err: f64 = 0.0;
    while contacts < 10 || was {
        w.step().unwrap();
        let i = idx(&w, a);
        let touching = w.particles.pos[i][2] < R;
        if touching && !was {
            contacts += 1;
        }
        if !touching {
            err = err.max(((energy(&w) - e0) / e0).abs());
        }
        was = touching;
    }
    err
}

#[test]
fn elastic_bounce_conserves_energy_at_second_order() {
    let e1 = bounce_energy_error(50.0);
    let e2 = bounce_energy_error(100.0);
    let e4 = bounce_energy_error(200.0);
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e4).log2();
    println!(
        "energy error over 10 contacts: {e1:.3e} (50 steps/contact), {e2:.3e} (100), {e4:.3e} (200); observed order {p1:.2}, {p2:.2}"
    );
    ladder(
        "elastic_bounce_conserves_energy_at_second_order",
        "energy error over 10 elastic contacts, 50 steps/contact",
        e1,
        0.0,
        1e-4,
        "exact conservation (e = 1, no friction)",
    );
    let _ = record(&Rung::at_least(
        1,
        "dem_contact::elastic_bounce_conserves_energy_at_second_order",
        "observed order of the energy error (200 vs 100 steps/contact)",
        p1.min(p2),
        1.8,
        "velocity Verlet: second order",
    ));
    assert!(e1 < 1e-4);
    assert!(p1 > 1.8 && p2 > 1.8, "order {p1}, {p2}");
}

/// A sphere resting on the ground (mu_s = 0.3, no rolling friction, no cohesion), released at
/// speed v0 without spin. Sliding: dv/dt = -mu g until v = 5/7 v0 at t = 2 v0 / (7 mu g).
#[test]
fn coulomb_sliding_then_rolling() {
    let mu = 0.3;
    let g: f64 = 9.81;
    let v0 = 0.5;
    let mats = table(0.01, mu, 0.0, 0.0);
    let pp: PairParams = *mats.pair(0, 1);
    // Resting contact: period of the normal oscillation about the static overlap sets the step.
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = hertz_duration(m, R, pp.e_star, 0.05);
    let dt = tc / 100.0;
    let mut w = world(mats, spec(false, false, false), g, dt, true);
    let a = w.add_particle([0.0, 0.5 * W, R], R, 0).unwrap();
    w.run(4000).unwrap();
    let i = idx(&w, a);
    w.particles.vel[i] = [v0, 0.0, 0.0];
    w.particles.omega[i] = [0.0; 3];
    w.invalidate();
    let t0 = w.time_s;
    let t_roll = 2.0 * v0 / (7.0 * mu * g);
    let v_at = |w: &mut World, t: f64| {
        while w.time_s - t0 < t {
            w.step().unwrap();
        }
        w.particles.vel[idx(w, a)][0]
    };
    let v1 = v_at(&mut w, 0.2 * t_roll);
    let v2 = v_at(&mut w, 0.8 * t_roll);
    let decel = (v1 - v2) / (0.6 * t_roll);
    let v_final = v_at(&mut w, 2.0 * t_roll);
    let i = idx(&w, a);
    let slip = w.particles.vel[i][0] - w.particles.omega[i][1] * R;
    println!(
        "sliding deceleration {decel:.5} m/s^2 vs mu g = {:.5}; final speed {v_final:.5} vs 5/7 v0 = {:.5}; residual slip {slip:.2e} m/s",
        mu * g,
        5.0 / 7.0 * v0
    );
    ladder(
        "coulomb_sliding_then_rolling",
        "sliding deceleration [m/s^2]",
        decel,
        mu * g,
        0.02 * mu * g,
        "mu g",
    );
    assert!((decel / (mu * g) - 1.0).abs() < 0.02);
    assert!((v_final / (5.0 / 7.0 * v0) - 1.0).abs() < 0.01);
    assert!(slip.abs() < 1e-3 * v0);
}

/// A sphere rolling without slip on the ground under constant directional torque rolling
/// friction: m dv/dt = f, I dw/dt = -r f - mu_r F_n r with v = w r gives a deceleration
/// (5/7) mu_r g for a solid sphere, so it stops at t = 7 v0 / (5 mu_r g).
#[test]
fn rolling_friction_stopping_time() {
    let mu_r = 0.1;
    let g: f64 = 9.81;
    let v0 = 0.2;
    let mats = table(0.01, 0.3, mu_r, 0.0);
    let pp = *mats.pair(0, 1);
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let dt = hertz_duration(m, R, pp.e_star, 0.05) / 100.0;
    let mut w = world(mats, spec(false, true, false), g, dt, true);
    let a = w.add_particle([0.0, 0.5 * W, R], R, 0).unwrap();
    w.run(4000).unwrap();
    let i = idx(&w, a);
    w.particles.vel[i] = [v0, 0.0, 0.0];
    w.particles.omega[i] = [0.0, v0 / R, 0.0];
    w.invalidate();
    let t0 = w.time_s;
    let t_ref = 7.0 * v0 / (5.0 * mu_r * g);
    let mut t_stop = None;
    let mut max_back: f64 = 0.0;
    while w.time_s - t0 < 1.5 * t_ref {
        w.step().unwrap();
        let v = w.particles.vel[idx(&w, a)][0];
        if t_stop.is_none() && v < 1e-3 * v0 {
            t_stop = Some(w.time_s - t0);
        }
        if t_stop.is_some() {
            max_back = max_back.max(-v);
        }
    }
    let t_stop = t_stop.expect("sphere did not stop");
    let i = idx(&w, a);
    println!(
        "rolling-friction stop time {t_stop:.5} s vs 7 v0/(5 mu_r g) = {t_ref:.5} s; after the stop |v| = {:.2e} m/s, w = {:.2e} rad/s, largest backward speed {max_back:.2e} m/s",
        w.particles.vel[i][0].abs(),
        w.particles.omega[i][1]
    );
    ladder(
        "rolling_friction_stopping_time",
        "rolling-friction stopping time [s]",
        t_stop,
        t_ref,
        0.02 * t_ref,
        "7 v0 / (5 mu_r g)",
    );
    assert!((t_stop / t_ref - 1.0).abs() < 0.02);
    // The chatter guard: at rest the sphere stays at rest.
    assert!(w.particles.vel[i][0].abs() < 1e-4 * v0);
    assert!(max_back < 1e-3 * v0);
}

/// Pull-off of a cohesive particle from the ground: with F = k_H delta^1.5 - K pi R* delta
/// (Eq. (23), A = pi R* delta), the largest attraction is at delta_po = (K pi R*/(1.5 k_H))^2
/// and equals F_po = K pi R* delta_po / 3. A pull ramped slowly to f and then held detaches the
/// particle if and only if f > F_po; bisection on f finds the pull-off force of the model.
#[test]
fn cohesive_pull_off_force() {
    let k = 11000.0;
    let mats = table(0.01, 0.3, 0.0, k);
    let pp = *mats.pair(0, 1);
    let kh = 4.0 / 3.0 * pp.e_star * R.sqrt();
    let kc = k * std::f64::consts::PI * R;
    let delta_po = (kc / (1.5 * kh)).powi(2);
    let f_po = kc * delta_po / 3.0;
    let delta_eq = (kc / kh).powi(2);
    let m = 30.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    // Period of the oscillation about delta_eq (stiffness 0.5 K pi R*); 200 steps per period.
    let period = 2.0 * std::f64::consts::PI * (m / (0.5 * kc)).sqrt();
    let dt = period / 200.0;
    let mut w0 = world(mats, spec(true, false, false), 0.0, dt, true);
    let a = w0
        .add_particle([0.0, 0.5 * W, R - 0.5 * delta_eq], R, 0)
        .unwrap();
    w0.run(4000).unwrap();
    let delta_rest = R - w0.particles.pos[idx(&w0, a)][2];
    let detaches = |f: f64| {
        let mut w = w0.clone();
        let t0 = w.time_s;
        let ramp = 50.0 * period;
        while w.time_s - t0 < ramp + 50.0 * period {
            let i = idx(&w, a);
            w.particles.f_ext[i] = [0.0, 0.0, f * ((w.time_s - t0) / ramp).min(1.0)];
            w.step().unwrap();
            if w.particles.pos[idx(&w, a)][2] > R {
                return true;
            }
        }
        false
    };
    let (mut lo, mut hi) = (0.9 * f_po, 1.1 * f_po);
    assert!(!detaches(lo) && detaches(hi));
    for _ in 0..10 {
        let mid = 0.5 * (lo + hi);
        if detaches(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let f_sep = 0.5 * (lo + hi);
    println!(
        "cohesive rest overlap {delta_rest:.5e} m vs analytical {delta_eq:.5e} m; pull-off force {f_sep:.5e} N vs analytical {f_po:.5e} N (ratio {:.5})",
        f_sep / f_po
    );
    ladder(
        "cohesive_pull_off_force",
        "cohesive pull-off force [N]",
        f_sep,
        f_po,
        0.005 * f_po,
        "analytical (Hertz + F = K A, Eq. 23)",
    );
    assert!((delta_rest / delta_eq - 1.0).abs() < 0.01);
    assert!((f_sep / f_po - 1.0).abs() < 0.005);
}

#[test]
fn model_names_are_checked() {
    assert!(ContactModelSpec::from_names("hertz_mindlin", "linear_area", "cdt", false).is_ok());
    let e = ContactModelSpec::from_names("hertz_mindlin", "sjkr", "cdt", false).unwrap_err();
    assert!(e.contains("linear_area") && e.contains("none"), "{e}");
    let e = ContactModelSpec::from_names("hooke", "none", "none", false).unwrap_err();
    assert!(e.contains("hertz_mindlin"), "{e}");
    assert!(ContactModelSpec::from_names("hertz_mindlin", "none", "epsd", false).is_ok());
    let e = ContactModelSpec::from_names("hertz_mindlin", "none", "epsd2", false).unwrap_err();
    assert!(e.contains("cdt") && e.contains("epsd"), "{e}");
}

#[test]
fn wall_impact_peak_overlap_matches_hertz() {
    // A snow grain thrown at the concrete roof (e = 1, no friction, no gravity): the largest
    // overlap / radius against (5 pi rho v^2 / (4 E*))^(2/5), the figure the coupled stage's
    // overlap test allows for (stages::dem_setup::wall_impact_overlap_ratio). E* here is the
    // snow-concrete pair's, which tends to E / (1 - nu^2) of the snow.
    let mats = table(1.0, 0.0, 0.0, 0.0);
    let e_star = mats.pair(0, 1).e_star;
    let snow = Material::snow_zhao2016();
    let m = snow.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    for &v in &[1.0, 3.0, 10.0] {
        let tc = hertz_duration(m, R, e_star, v);
        let dt = tc / 200.0;
        let mut w = world(
            table(1.0, 0.0, 0.0, 0.0),
            spec(false, false, false),
            0.0,
            dt,
            true,
        );
        w.config.blowup.max_overlap_ratio = 0.95;
        w.config.blowup.ke_window_steps = 0;
        let a = w
            .add_particle([0.0, 0.5 * W, R + 0.2 * v * tc], R, 0)
            .unwrap();
        let i = idx(&w, a);
        w.particles.vel[i] = [0.0, 0.0, -v];
        w.invalidate();
        let mut peak: f64 = 0.0;
        for _ in 0..1000 {
            w.step().unwrap();
            let i = idx(&w, a);
            peak = peak.max((R - w.particles.pos[i][2]) / R);
        }
        let want =
            (5.0 * std::f64::consts::PI * snow.density_kg_m3 * v * v / (4.0 * e_star)).powf(0.4);
        let formula = snowdrift::stages::dem_setup::wall_impact_overlap_ratio(&snow, v);
        println!(
            "wall impact at {v} m/s: peak overlap/R {peak:.5}, Hertz {want:.5} (snow on a rigid wall {formula:.5})"
        );
        assert!((peak / want - 1.0).abs() < 0.01, "{peak} vs {want}");
        assert!((formula / want - 1.0).abs() < 0.01, "{formula} vs {want}");
    }
}

#[test]
fn coupled_overlap_limit_is_the_hertz_impact_at_the_reference_wind() {
    // The figures stages::dem_setup::coupled_blowup_limits documents for Zhao et al.'s snow:
    // the Hertz wall-impact overlap reaches the default 0.1 near 2.9 m/s, and at v_b = 24 m/s
    // the coupled limit is 1.2 x 0.55 = 0.66.
    let snow = Material::snow_zhao2016();
    let at_2_9 = snowdrift::stages::dem_setup::wall_impact_overlap_ratio(&snow, 2.9);
    let ls = snowdrift::scene::Scene::load(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.toml"),
    )
    .unwrap();
    let v_b = ls.scene.inlet.reference_speed_m_s;
    let table = snowdrift::stages::dem_setup::material_table(&ls.scene).unwrap();
    let dt = snowdrift::stages::dem_setup::time_step(&ls, &table, None, false).unwrap();
    let limit = snowdrift::stages::dem_setup::coupled_blowup_limits(&ls.scene, &snow, &dt)
        .max_overlap_ratio;
    let hertz = snowdrift::stages::dem_setup::wall_impact_overlap_ratio(&snow, v_b);
    println!("overlap/R at 2.9 m/s {at_2_9:.4}; at v_b = {v_b} m/s {hertz:.4}, limit {limit:.4}");
    assert!((at_2_9 - 0.1).abs() < 0.003, "{at_2_9}");
    assert_eq!(v_b, 24.0);
    // Plus the cohesive snap-in swing of the scene's resting overlap, (25/16) x 0.0146 R.
    let swing = snowdrift::stages::dem_setup::SNAP_IN_FACTOR * dt.resting.max_ratio();
    assert!(
        (limit - 1.2 * hertz - swing).abs() < 1e-12 && (limit - 0.68).abs() < 0.01,
        "{limit}"
    );
}
