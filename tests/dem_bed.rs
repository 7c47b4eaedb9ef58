//! Bed-level tests of the DEM engine: thread-count independence, exact restart, the blow-up
//! detector, settling, removal and periodicity.

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::settle::{
    bed_diagnostics, boxed_bed, particles_for_depth, settle, SettleCriteria,
};
use snowdrift::dem::stability::{max_stable_dt_fraction, StabilityParams};
use snowdrift::dem::{DemRng, DemState, DiameterDistribution, Interaction, Material, World};

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

/// Particle state sorted by id, as raw bits.
fn fingerprint(w: &World) -> Vec<(u64, [u64; 12])> {
    let p = &w.particles;
    let mut v: Vec<(u64, [u64; 12])> = (0..p.len())
        .map(|i| {
            let mut b = [0u64; 12];
            for c in 0..3 {
                b[c] = p.pos[i][c].to_bits();
                b[3 + c] = p.vel[i][c].to_bits();
                b[6 + c] = p.omega[i][c].to_bits();
                b[9 + c] = p.force[i][c].to_bits();
            }
            (p.id[i], b)
        })
        .collect();
    v.sort_by_key(|x| x.0);
    v
}

/// Contact history sorted by ids, as raw bits.
fn contacts(s: &DemState) -> Vec<(u64, u64, [u64; 3])> {
    let pc = &s.pair_contacts;
    let mut v: Vec<_> = (0..pc.id_i.len())
        .map(|k| {
            (
                pc.id_i[k],
                pc.id_j[k],
                [
                    pc.disp[k][0].to_bits(),
                    pc.disp[k][1].to_bits(),
                    pc.disp[k][2].to_bits(),
                ],
            )
        })
        .collect();
    v.sort();
    v
}

/// The stable fraction for the paper's snow, converted from T_R at r_min (the convention of
/// `max_stable_dt_fraction`) to T_R at the mean radius (the convention of `boxed_bed`); T_R is
/// proportional to the radius.
fn safe_fraction() -> f64 {
    let d = DiameterDistribution::zhao2016();
    max_stable_dt_fraction(&StabilityParams::for_bed(
        Material::snow_zhao2016(),
        Interaction::snow_snow_zhao2016(),
        0.5 * d.min_m(),
        true,
        0.05,
    )) * d.min_m()
        / d.mean_m
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    // 2500 grains so that every parallel loop splits into several tasks on 2 threads; a large
    // (but stable) step so that the bed is in contact within a short test.
    let run = |threads: usize| {
        pool(threads).install(|| {
            let mut w = boxed_bed(2500, 0.05, 0.011, 0.3, ContactModelSpec::default(), 11).unwrap();
            w.run(1500).unwrap();
            let (pp, pw) = w.contact_counts();
            (fingerprint(&w), contacts(&w.export_state()), pp, pw)
        })
    };
    let (a, ca, pp, pw) = run(1);
    let (b, cb, _, _) = run(2);
    println!(
        "threads: {} particles, {pp} pair and {pw} wall contacts after 1500 steps; identical: {}",
        a.len(),
        a == b && ca == cb
    );
    assert!(
        pp > 500,
        "the bed must be in contact for the test to mean something"
    );
    assert!(a == b, "particle state differs between 1 and 2 threads");
    assert!(ca == cb, "contact history differs between 1 and 2 threads");
}

#[test]
fn export_import_continue_equals_uninterrupted_run() {
    let make = || boxed_bed(1500, 0.04, 0.011, 0.3, ContactModelSpec::default(), 12).unwrap();
    let n = 800;
    let mut full = make();
    pool(2).install(|| full.run(2 * n).unwrap());

    let mut first = make();
    pool(2).install(|| first.run(n).unwrap());
    let state = first.export_state();
    assert!(!state.pair_contacts.id_i.is_empty() && !state.wall_contacts.id.is_empty());
    // A fresh world from the same scene, then the imported state; continue on 1 thread.
    let mut second = make();
    second.import_state(&state).unwrap();
    assert_eq!(second.export_state().rng, state.rng);
    pool(1).install(|| second.run(n).unwrap());

    let same = fingerprint(&full) == fingerprint(&second);
    let same_c = contacts(&full.export_state()) == contacts(&second.export_state());
    println!(
        "restart: {} pair contacts exported at step {n}; continued run identical: particles {same}, contacts {same_c}; clock {} vs {}",
        state.pair_contacts.id_i.len(),
        full.step,
        second.step
    );
    assert!(same && same_c);
    // The array order too (the coupling sums particles into cells in it): the import resumes
    // the rebuild schedule from the exported reference positions.
    assert!(state.neighbour_reference.is_some());
    // Same schedule: the resumed run's first rebuild repeats the exporter's last at the reference
    // (one extra), or is the uninterrupted run's own if that one fell on this step.
    let extra =
        first.neighbour_rebuilds() + second.neighbour_rebuilds() - full.neighbour_rebuilds();
    assert!(extra <= 1, "{extra} extra rebuilds after the restart");
    assert!(
        full.particles.id == second.particles.id,
        "array order differs after the restart"
    );
    // Without the reference (a checkpoint of another writer) the physics is the same, but the
    // forced rebuild at the import permutes by the current positions.
    let mut legacy = make();
    let mut bare = state.clone();
    bare.neighbour_reference = None;
    bare.neighbour_reference_skin = None;
    legacy.import_state(&bare).unwrap();
    pool(1).install(|| legacy.run(n).unwrap());
    assert!(fingerprint(&legacy) == fingerprint(&full));
    println!(
        "array order after the restart: with the reference identical, without it identical: {}",
        legacy.particles.id == full.particles.id
    );
    assert_eq!(full.step, second.step);
    assert_eq!(full.time_s.to_bits(), second.time_s.to_bits());
    assert_eq!(full.removed, second.removed);
}

/// An export on the step before a rebuild falls due: the drift of the resumed run's first step
/// takes some grain past half the skin from the reference, so after restoring the list it must
/// rebuild at the current positions, as the uninterrupted run does.
#[test]
fn restart_on_the_step_before_a_rebuild_keeps_order_and_bits() {
    let make = || boxed_bed(1500, 0.04, 0.011, 0.3, ContactModelSpec::default(), 12).unwrap();
    let total = 1600;
    // The first step after 600 at which the uninterrupted run rebuilds.
    let mut probe = make();
    pool(2).install(|| probe.run(600).unwrap());
    let mut m = 600;
    loop {
        let before = probe.neighbour_rebuilds();
        pool(2).install(|| probe.run(1).unwrap());
        if probe.neighbour_rebuilds() > before {
            break;
        }
        m += 1;
        assert!(m < total, "no rebuild between 600 and {total} steps");
    }
    let mut full = make();
    pool(2).install(|| full.run(total).unwrap());
    let mut first = make();
    pool(2).install(|| first.run(m).unwrap());
    let state = first.export_state();
    assert!(state.neighbour_reference.is_some());
    let mut second = make();
    second.import_state(&state).unwrap();
    pool(1).install(|| second.run(total - m).unwrap());
    println!(
        "export at step {m}, a rebuild due at step {}: order identical {}, state identical {}",
        m + 1,
        full.particles.id == second.particles.id,
        fingerprint(&full) == fingerprint(&second)
    );
    assert!(
        full.particles.id == second.particles.id,
        "array order differs after the restart"
    );
    assert!(fingerprint(&full) == fingerprint(&second));
    // The resumed run first rebuilds the exporter's list at its listing positions, then makes
    // the uninterrupted run's own rebuild at the same step.
    assert_eq!(
        first.neighbour_rebuilds() + second.neighbour_rebuilds(),
        full.neighbour_rebuilds() + 1,
        "the resumed run's rebuilds beyond restoring the list are the uninterrupted run's own"
    );
}

/// The settle stage removes fallen grains between steps and checkpoints right after: the pair
/// histories are then keyed by id awaiting the next rebuild, and the export must carry them.
#[test]
fn export_right_after_a_removal_keeps_the_pair_histories() {
    let make = || boxed_bed(1500, 0.04, 0.011, 0.3, ContactModelSpec::default(), 13).unwrap();
    let n = 1500;
    // Five grains at the bottom of the bed go (each in several contacts), as the settle stage
    // drops grains that fell off the roof.
    let drop_top = |w: &mut World| {
        let mut z: Vec<f64> = w.particles.pos.iter().map(|p| p[2]).collect();
        z.sort_by(f64::total_cmp);
        let cut = z[5];
        let keep: Vec<bool> = w.particles.pos.iter().map(|p| p[2] >= cut).collect();
        w.remove_where_not(&keep);
    };
    let mut full = make();
    pool(2).install(|| full.run(n).unwrap());
    let before = full.export_state().pair_contacts.id_i.len();
    drop_top(&mut full);
    let state = full.export_state();
    let after = state.pair_contacts.id_i.len();
    pool(2).install(|| full.run(n).unwrap());

    let mut second = make();
    second.import_state(&state).unwrap();
    pool(1).install(|| second.run(n).unwrap());
    let same = fingerprint(&full) == fingerprint(&second)
        && contacts(&full.export_state()) == contacts(&second.export_state());
    println!(
        "removal then export: {before} pair contacts before, {after} exported after removing the 5 lowest grains; continued run identical: {same}"
    );
    assert!(
        before > 300,
        "the bed must be in contact for the test to mean something"
    );
    assert!(
        after + 60 >= before && after < before,
        "the export after a removal lost pair histories: {after} of {before}"
    );
    assert!(
        same,
        "the run resumed from the export differs from the uninterrupted one"
    );
}

#[test]
fn import_rejects_inconsistent_state() {
    let mut w = boxed_bed(50, 0.02, 0.011, 0.1, ContactModelSpec::default(), 1).unwrap();
    let mut s = w.export_state();
    s.particles.vel.pop();
    let e = w.import_state(&s).unwrap_err();
    assert!(e.contains("velocity"), "{e}");
    let mut s = w.export_state();
    s.pair_contacts.id_i.push(999_999);
    s.pair_contacts.id_j.push(1_000_000);
    s.pair_contacts.disp.push([0.0; 3]);
    let e = w.import_state(&s).unwrap_err();
    assert!(e.contains("arrays differ in length"), "{e}");
    s.pair_contacts.rolling.push([0.0; 3]);
    let e = w.import_state(&s).unwrap_err();
    assert!(e.contains("unknown particle"), "{e}");
    let mut s = w.export_state();
    let n = s.particles.pos.len();
    s.neighbour_reference = Some(s.particles.pos.clone());
    s.neighbour_reference_skin = Some(vec![1e-3; n - 1]);
    let e = w.import_state(&s).unwrap_err();
    assert!(e.contains("skins have 49 rows, ids have 50"), "{e}");
    s.neighbour_reference = None;
    let e = w.import_state(&s).unwrap_err();
    assert!(e.contains("skins given without reference positions"), "{e}");
}

#[test]
fn blowup_detector_fires_at_unstable_step_and_stays_quiet_at_stable_one() {
    // 2 T_R with cohesion.
    let mut w = boxed_bed(300, 0.02, 0.011, 2.0, ContactModelSpec::default(), 4).unwrap();
    let err = w.run(20_000).unwrap_err();
    println!("at 2 T_R: {err}");
    assert!(err.step > 0 && err.step < 20_000);
    assert!(err.to_string().contains(&format!("step {}", err.step)));
    // At the returned stable fraction, the same bed runs 0.05 s (contacts formed) without error.
    let f = safe_fraction();
    let mut w = boxed_bed(300, 0.02, 0.011, f, ContactModelSpec::default(), 4).unwrap();
    let steps = (0.05 / w.config.dt_s) as u64;
    w.run(steps).unwrap();
    let (pp, _) = w.contact_counts();
    println!("at {f:.4} T_R: {steps} steps without error, {pp} pair contacts");
    assert!(pp > 200);
}

#[test]
fn cohesive_bed_settles_at_the_stable_step() {
    let f = safe_fraction();
    let mut w = boxed_bed(400, 0.03, 0.011, f, ContactModelSpec::default(), 3).unwrap();
    let n = w.particles.len() as f64;
    // Rest: mean kinetic energy per grain below that of 1 mm/s.
    let m = w.particles.mass[0];
    let crit = SettleCriteria {
        ke_per_particle_j: 0.5 * m * 1e-6,
        min_steps: 1000,
        max_steps: (0.6 / w.config.dt_s) as u64,
        check_every: 200,
    };
    let rep = settle(&mut w, &crit, |_, _, _| {}).unwrap();
    let b = bed_diagnostics(&w, 0.0, 0.03, 0.0);
    println!(
        "settled at {f:.4} T_R in {} steps ({:.3} s): {b:?}; mean KE per grain {:.3e} J",
        rep.steps, w.time_s, rep.ke_per_particle_j
    );
    assert!(rep.converged);
    assert_eq!(w.removed, 0);
    assert_eq!(b.n_particles as f64, n);
    // A cohesive packing that resists sliding and rolling: looser than random loose packing
    // (about 0.55), as adhesive loose packings are (Liu, Li, Baule & Makse 2015, Soft Matter
    // 11, 6492: down to Z = 2 and phi = 1/8 at the strongest adhesion), and held at fewer
    // contacts than a frictional packing's 4 to 6 (walls counted here).
    assert!(b.solid_fraction_bulk > 0.3 && b.solid_fraction_bulk < 0.55);
    assert!(b.coordination > 2.0 && b.coordination < 4.0);
}

#[test]
fn particles_leaving_the_domain_are_removed_and_counted() {
    let mut w = boxed_bed(20, 0.02, 0.011, 0.1, ContactModelSpec::default(), 2).unwrap();
    w.config.contact.cohesion = snowdrift::dem::CohesionKind::None;
    // Throw one grain upward out of the top of the domain and one sideways out of it.
    let top = w.config.domain.z_max;
    w.particles.pos[0][2] = top - 1e-4;
    w.particles.vel[0] = [0.0, 0.0, 1.0];
    w.particles.pos[1] = [w.config.domain.x_max - 1e-4, 0.005, 0.5];
    w.particles.vel[1] = [1.0, 0.0, 0.0];
    let ids = (w.particles.id[0], w.particles.id[1]);
    w.invalidate();
    w.run(100).unwrap();
    println!("removed {} of 20", w.removed);
    assert_eq!(w.removed, 2);
    assert_eq!(w.particles.len(), 18);
    assert!(!w.particles.id.contains(&ids.0) && !w.particles.id.contains(&ids.1));
    // The count is part of the exported state.
    assert_eq!(w.export_state().removed, 2);
}

#[test]
fn contacts_act_across_the_periodic_span() {
    let mut w = boxed_bed(0, 0.02, 0.011, 0.1, ContactModelSpec::default(), 2).unwrap();
    w.config.gravity_m_s2 = [0.0; 3];
    let r = 1.5e-3;
    let span = w.config.domain.span_m;
    // Centres 2.9 mm apart through the y = 0 / y = W boundary: overlap 0.1 mm.
    let a = w.add_particle([0.01, 1.45e-3, 0.5], r, 0).unwrap();
    let b = w.add_particle([0.01, span - 1.45e-3, 0.5], r, 0).unwrap();
    w.prepare().unwrap();
    let ia = w.particles.id.iter().position(|&i| i == a).unwrap();
    let ib = w.particles.id.iter().position(|&i| i == b).unwrap();
    let (fa, fb) = (w.particles.force[ia], w.particles.force[ib]);
    println!("periodic contact: force on a {fa:?}, on b {fb:?}");
    // a (near y = 0) is pushed towards +y, b (near y = W) towards -y: repulsion through the
    // boundary; equal and opposite.
    assert!(fa[1] > 0.0 && fb[1] < 0.0);
    assert_eq!(fa[1], -fb[1]);
    assert_eq!(w.contact_counts().0, 1);
}

#[test]
fn particle_count_of_case_1() {
    // 2.7 m x 0.1 m x 11 mm at phi = 0.6 of 3 mm grains vs Table 3's n0 = 126,920.
    let n = particles_for_depth(2.7, 0.011, 0.1, 0.6, &DiameterDistribution::zhao2016());
    println!("Case 1 particle count: {n} (Table 3: 126,920)");
    assert!((n as f64 / 126_920.0 - 1.0).abs() < 0.01);
}

#[test]
fn rng_state_round_trips_exactly() {
    let d = DiameterDistribution::zhao2016();
    let mut a = DemRng::new(42, 3);
    for _ in 0..17 {
        d.sample(&mut a);
    }
    let s = a.export();
    let x: Vec<f64> = (0..100).map(|_| d.sample(&mut a)).collect();
    let mut b = DemRng::import(&s);
    let y: Vec<f64> = (0..100).map(|_| d.sample(&mut b)).collect();
    assert_eq!(x, y);
    // Truncation at 3 sigma, mean 3 mm.
    let mut c = DemRng::new(1, 0);
    let v: Vec<f64> = (0..20000).map(|_| d.sample(&mut c)).collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
    println!("diameters: mean {mean:.6e} m, sd {sd:.4e} m (N(3 mm, 0.05 mm) truncated at 3 sigma)");
    assert!(v.iter().all(|&x| (x - 3e-3).abs() <= 0.15e-3));
    assert!((mean - 3e-3).abs() < 2e-6 && (sd / 0.05e-3 - 1.0).abs() < 0.03);
}

#[test]
fn spread_particles_use_sparse_cells_and_find_every_contact() {
    // 60 touching pairs scattered over 20 m x 5 m: the bounding-box grid would have ~3e7 cells
    // for 120 grains, so the list uses sorted cell keys. Every pair must be found, with the same
    // force as an isolated pair.
    let mut w = boxed_bed(0, 0.02, 0.011, 0.1, ContactModelSpec::default(), 2).unwrap();
    w.config.gravity_m_s2 = [0.0; 3];
    w.config.domain.x_max = 30.0;
    w.config.domain.z_max = 10.0;
    let r = 1.5e-3;
    let mut rng = DemRng::new(9, 1);
    use rand::Rng;
    for k in 0..60 {
        let x = 0.5 + 19.0 * rng.rng.random::<f64>();
        let z = 1.2 + 4.0 * rng.rng.random::<f64>();
        let y = (k as f64 * 1.7e-3) % 0.011;
        w.add_particle([x, y, z], r, 0).unwrap();
        w.add_particle([x + 2.0 * r - 1e-4, y, z], r, 0).unwrap();
    }
    w.prepare().unwrap();
    let (pp, pw) = w.contact_counts();
    let fx: Vec<f64> = w.particles.force.iter().map(|f| f[0].abs()).collect();
    let f0 = fx[0];
    println!("sparse cells: {pp} pair contacts of 60, {pw} wall contacts; |F| = {f0:.5e} N");
    assert_eq!(pp, 60);
    assert!(fx.iter().all(|&f| (f / f0 - 1.0).abs() < 1e-6));
}

/// 0.3 T_R (the paper's lower bound of 30-70 % of T_R) against the settling criterion of
/// `cohesive_bed_settles_at_the_stable_step` within 0.4 s: returns (converged, rms speed).
fn settle_at_0_3(implicit: bool) -> (bool, f64) {
    let mut w = boxed_bed(400, 0.03, 0.011, 0.3, ContactModelSpec::default(), 3).unwrap();
    w.config.implicit_damping = implicit;
    let m = w.particles.mass[0];
    let crit = SettleCriteria {
        ke_per_particle_j: 0.5 * m * 1e-6,
        min_steps: 1000,
        max_steps: (0.4 / w.config.dt_s) as u64,
        check_every: 200,
    };
    let rep = settle(&mut w, &crit, |_, _, _| {}).unwrap();
    let b = bed_diagnostics(&w, 0.0, 0.03, 0.0);
    println!(
        "at 0.3 T_R ({} dashpots) after {:.3} s: converged {}, rms speed {:.3e} m/s, KE per grain {:.3e} J",
        if implicit { "implicit" } else { "explicit" },
        w.time_s,
        rep.converged,
        b.rms_speed_m_s,
        rep.ke_per_particle_j
    );
    (rep.converged, b.rms_speed_m_s)
}

#[test]
fn cohesive_bed_boils_above_the_explicit_stable_step() {
    // 2.6 times the explicit dashpots' critical step: a numerically driven agitation that never
    // settles; the implicit dashpots (the stages' default) settle the same bed at the same step.
    let (converged, rms) = settle_at_0_3(false);
    assert!(!converged);
    assert!(rms > 2e-3);
    let (converged, rms) = settle_at_0_3(true);
    assert!(converged && rms < 1e-3, "{rms}");
}

#[test]
fn stability_analysis_figures() {
    use snowdrift::dem::stability::analyse;
    let d = DiameterDistribution::zhao2016();
    let p = StabilityParams::for_bed(
        Material::snow_zhao2016(),
        Interaction::snow_snow_zhao2016(),
        0.5 * d.min_m(),
        true,
        0.0,
    );
    let a = analyse(&p);
    // Cohesive equilibrium overlap delta_c = (3 pi K sqrt(R*) / (4 E*))^2 with R* = r/2 and
    // E* = E / (2 (1 - nu^2)); the weight of one grain adds little.
    let snow = Material::snow_zhao2016();
    let e_star = snow.youngs_modulus_pa / (2.0 * (1.0 - 0.25f64 * 0.25));
    let r_star = 0.25 * d.min_m();
    let delta_c = (3.0 * std::f64::consts::PI * 11000.0 * r_star.sqrt() / (4.0 * e_star)).powi(2);
    println!(
        "stability: T_R(r_min) {:.4e} s, rest overlap {:.4e} m (cohesion alone {delta_c:.4e}), weight overlap {:.4e} m (ratio {:.1}), pair critical steps normal {:.3e} s tangential {:.3e} s, bed {:.3e} s = {:.4} T_R, safe {:.4} T_R",
        a.t_rayleigh_s,
        a.delta_rest_m,
        a.delta_weight_m,
        a.delta_rest_m / a.delta_weight_m,
        a.h_pair_normal_s,
        a.h_pair_tangential_s,
        a.h_bed_s,
        a.critical_fraction,
        a.safe_fraction
    );
    assert!((a.t_rayleigh_s / 7.906e-5 - 1.0).abs() < 1e-3);
    assert!(a.delta_rest_m > delta_c && a.delta_rest_m < 1.1 * delta_c);
    // "Cohesion pulls the overlaps about 20 times deeper than gravity" (docs/design.md §3).
    assert!(a.delta_rest_m / a.delta_weight_m > 15.0);
    // Without cohesion the limit is far larger (set by T_R, not by cohesive damping).
    let nc = analyse(&StabilityParams {
        cohesion: false,
        ..p.clone()
    });
    println!(
        "stability without cohesion: rest overlap {:.4e} m, critical {:.4} T_R, safe {:.4} T_R",
        nc.delta_rest_m, nc.critical_fraction, nc.safe_fraction
    );
    assert!(nc.critical_fraction > 2.0 * a.critical_fraction);
    assert!(a.safe_fraction > 0.04 && a.safe_fraction < 0.3);
}
