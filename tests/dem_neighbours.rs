//! The neighbour list with per-particle skins: every touching pair is listed until the
//! displacement trigger fires (brute force over all pairs), the list keeps its layout, and a DEM
//! run with speed-scaled skins rebuilds less often with the same bits as one with a fixed skin.

use rand::Rng;
use snowdrift::dem::neighbours::{NeighbourList, WallHistory};
use snowdrift::dem::{DemRng, Domain, Particles};

mod common;
use common::{pool, thrown_bed};

const SKIN: f64 = 0.6e-3;
const DT: f64 = 4e-6;

fn domain(span_m: f64) -> Domain {
    Domain {
        x_min: -0.1,
        x_max: 0.3,
        z_min: -0.1,
        z_max: 0.3,
        span_m,
    }
}

/// A loose cloud of grains (r 1.2-2 mm) over 12 cm^2 / span x span x 3 cm: most creep (0.01 m/s), one in
/// six flies at up to 12 m/s.
fn cloud(n: usize, span_m: f64, seed: u64) -> Particles {
    let mut rng = DemRng::new(seed, 0);
    let mut p = Particles::default();
    for _ in 0..n {
        let r = 1.2e-3 + 0.8e-3 * rng.rng.random::<f64>();
        let pos = [
            (1.2e-3 / span_m) * rng.rng.random::<f64>(),
            span_m * rng.rng.random::<f64>(),
            0.03 * rng.rng.random::<f64>(),
        ];
        p.push(pos, r, 917.0, 0);
    }
    for i in 0..n {
        let fast = rng.rng.random::<f64>() < 1.0 / 6.0;
        let speed = if fast {
            12.0 * rng.rng.random::<f64>()
        } else {
            0.01
        };
        let dir: [f64; 3] = std::array::from_fn(|_| rng.rng.random::<f64>() - 0.5);
        let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        p.vel[i] = std::array::from_fn(|c| speed * dir[c] / norm);
    }
    p
}

/// All pairs closer than r_i + r_j + margin, by id, by brute force (y by minimum image).
fn touching(p: &Particles, dom: &Domain, margin: f64) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d2 = dom.distance2(p.pos[i], p.pos[j]);
            let cut = p.radius[i] + p.radius[j] + margin;
            if d2 < cut * cut {
                out.push((p.id[i].min(p.id[j]), p.id[i].max(p.id[j])));
            }
        }
    }
    out
}

/// The list's pairs by id, after checking its layout: owner id below partner id, each owner's
/// partners in increasing id, each pair once, and the b side's index in increasing owner id.
fn listed(nl: &NeighbourList, p: &Particles) -> std::collections::HashSet<(u64, u64)> {
    let n = p.len();
    assert_eq!(nl.own_start.len(), n + 1);
    let mut set = std::collections::HashSet::new();
    for i in 0..n {
        let (s, e) = (nl.own_start[i] as usize, nl.own_start[i + 1] as usize);
        for k in s..e {
            assert_eq!(nl.pair_a[k] as usize, i);
            let (ia, ib) = (p.id[i], p.id[nl.pair_b[k] as usize]);
            assert!(ia < ib, "pair ({ia}, {ib}) owned by the larger id");
            if k > s {
                assert!(
                    p.id[nl.pair_b[k - 1] as usize] < ib,
                    "owner {ia}: partners out of order"
                );
            }
            assert!(set.insert((ia, ib)), "pair ({ia}, {ib}) listed twice");
        }
        let bs = &nl.b_pairs[nl.b_start[i] as usize..nl.b_start[i + 1] as usize];
        for w in bs.windows(2) {
            assert!(
                p.id[nl.pair_a[w[0] as usize] as usize] < p.id[nl.pair_a[w[1] as usize] as usize]
            );
        }
        for &k in bs {
            assert_eq!(nl.pair_b[k as usize] as usize, i);
        }
    }
    set
}

/// Drift the cloud at constant velocity, rebuilding when the weighted trigger fires; at every
/// step every touching pair must be listed. Returns (rebuilds, wide particles at the last
/// rebuild, listed pairs summed over rebuilds).
fn drift(horizon_steps: u32, steps: usize, span_m: f64) -> (u64, usize, usize) {
    let dom = domain(span_m);
    let mut p = cloud(1500, span_m, 7);
    // The cap: 8 rest skins, or half the span (the trigger's minimum image); a cutoff may pass
    // half the span, and the brute-force list below must still be matched.
    let cap = (8.0 * SKIN).min(0.5 * span_m);
    let mut nl = NeighbourList::new(SKIN, horizon_steps as f64 * DT);
    let mut wh = WallHistory::new(1, p.len());
    let mut pairs = 0;
    let mut wide = 0;
    for step in 0..=steps {
        let half = 0.5 * SKIN;
        if step == 0 || nl.max_displacement2(&p.pos, &dom) > half * half {
            nl.rebuild(&mut p, &mut wh, &[], &dom).unwrap();
            pairs += nl.n_pairs();
            wide = nl.skin.iter().filter(|&&s| s > SKIN).count();
            // Skins follow the speed: 2 |v| horizon, within [skin, cap].
            for i in 0..p.len() {
                let v = p.vel[i];
                let want = (2.0
                    * horizon_steps as f64
                    * DT
                    * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .clamp(SKIN, cap);
                assert!(
                    (nl.skin[i] - want).abs() <= 1e-12 * want,
                    "skin of particle {i}"
                );
            }
            // The list is exactly the pairs within r_i + r_j + (s_i + s_j) / 2.
            let mut want = std::collections::HashSet::new();
            for i in 0..p.len() {
                for j in i + 1..p.len() {
                    let d2 = dom.distance2(p.pos[i], p.pos[j]);
                    let cut = p.radius[i] + p.radius[j] + 0.5 * (nl.skin[i] + nl.skin[j]);
                    if d2 < cut * cut {
                        want.insert((p.id[i].min(p.id[j]), p.id[i].max(p.id[j])));
                    }
                }
            }
            assert!(
                listed(&nl, &p) == want,
                "step {step}: the list is not the pairs within reach"
            );
        }
        let set = listed(&nl, &p);
        for pair in touching(&p, &dom, 0.0) {
            assert!(
                set.contains(&pair),
                "step {step}: touching pair {pair:?} not listed"
            );
        }
        for i in 0..p.len() {
            for c in 0..3 {
                p.pos[i][c] += DT * p.vel[i][c];
            }
            p.pos[i][1] = dom.wrap_y(p.pos[i][1]);
        }
    }
    (nl.rebuilds, wide, pairs)
}

#[test]
fn speed_scaled_skins_list_every_touching_pair_until_the_trigger() {
    let steps = 120;
    // Spans of 4 cells (a wide grain's stencil covers all of y), 13 (the stencil wraps) and
    // 2 (the span, not 8 rest skins, caps the skin, and cutoffs pass half the span).
    for (span, min_ratio) in [(0.02, 3), (0.06, 3), (0.011, 2)] {
        let (fixed, w0, pairs0) = pool(2).install(|| drift(0, steps, span));
        let (scaled, w1, pairs1) = pool(2).install(|| drift(32, steps, span));
        println!(
            "span {span} m, {steps} steps, 1500 grains (a sixth at up to 12 m/s): fixed skin \
             {fixed} rebuilds ({} pairs per rebuild), speed-scaled {scaled} ({} per rebuild, \
             {w1} wide grains)",
            pairs0 / fixed as usize,
            pairs1 / scaled as usize
        );
        assert_eq!(w0, 0);
        assert!(w1 > 100, "{w1} wide grains");
        // The fastest grain covers half the fixed skin in ~6 steps, half of its own in ~32.
        assert!(fixed >= 15, "fixed skin: {fixed} rebuilds");
        assert!(
            scaled * min_ratio <= fixed,
            "speed-scaled: {scaled} rebuilds against {fixed}"
        );
    }
}

#[test]
fn speed_scaled_skins_keep_the_bits_of_a_fixed_skin_and_restart_exactly() {
    // A settled box, then a few grains thrown over it and into it: they collide with the bed
    // and the walls while the list carries wide skins.
    let make = thrown_bed::make;
    let state = thrown_bed::thrown_state(&pool(2));
    let world = |steps: u32| {
        let mut w = make();
        w.import_state(&state).unwrap();
        w.config.skin_horizon_steps = steps;
        w
    };
    let total = 500;
    let mut fixed = world(0);
    pool(2).install(|| fixed.run(total).unwrap());
    let mut scaled = world(32);
    pool(2).install(|| scaled.run(total).unwrap());
    let mut scaled1 = world(32);
    pool(1).install(|| scaled1.run(total).unwrap());
    // Resumed: exported mid-run, continued in a fresh world on one thread.
    let mut first = world(32);
    pool(2).install(|| first.run(230).unwrap());
    let mid = first.export_state();
    assert!(mid.neighbour_reference_skin.is_some());
    let mut second = make();
    second.config.skin_horizon_steps = 32;
    second.import_state(&mid).unwrap();
    pool(1).install(|| second.run(total - 230).unwrap());
    // A checkpoint of the older code (reference without skins) and one of another writer
    // (skins beyond the cap): the reference is used at the rest skin or dropped, the schedule
    // changes, the bits do not.
    let resume = |skin: Option<Vec<f64>>| {
        let mut st = mid.clone();
        st.neighbour_reference_skin = skin;
        let mut w = make();
        w.config.skin_horizon_steps = 32;
        w.import_state(&st).unwrap();
        pool(2).install(|| w.run(total - 230).unwrap());
        w
    };
    let legacy = resume(None);
    let foreign = resume(Some(vec![1.0; mid.particles.len()]));

    let bits = thrown_bed::state_bits;
    let (rf, rs) = (fixed.neighbour_rebuilds(), scaled.neighbour_rebuilds());
    let (pp, _) = scaled.contact_counts();
    println!(
        "{total} steps after throwing 40 grains at 1.6 m/s: rebuilds fixed {rf}, speed-scaled {rs}; \
         {pp} pair contacts; same bits {} (1 thread: {}); resumed run same bits {}, same order {}",
        bits(&fixed) == bits(&scaled),
        bits(&scaled1) == bits(&scaled),
        bits(&second) == bits(&scaled),
        second.particles.id == scaled.particles.id
    );
    // Forces sum in id order and a listed pair out of contact adds +0.0: the list's extent
    // changes no bit, only how often it is rebuilt.
    assert!(
        bits(&fixed) == bits(&scaled),
        "speed-scaled skins changed the trajectories"
    );
    assert!(rs * 2 <= rf, "speed-scaled: {rs} rebuilds against {rf}");
    assert!(bits(&second) == bits(&scaled), "resumed run differs");
    assert!(bits(&scaled1) == bits(&scaled), "1 and 2 threads differ");
    assert!(
        scaled1.particles.id == scaled.particles.id,
        "array order differs between 1 and 2 threads"
    );
    assert!(
        bits(&legacy) == bits(&scaled),
        "resumed from a reference without skins: differs"
    );
    assert!(
        bits(&foreign) == bits(&scaled),
        "resumed from skins beyond the cap: differs"
    );
    assert!(
        second.particles.id == scaled.particles.id,
        "array order differs after the restart"
    );
    // The resumed run repeats the exporter's last rebuild once at most, then keeps its schedule.
    let extra =
        first.neighbour_rebuilds() + second.neighbour_rebuilds() - scaled.neighbour_rebuilds();
    assert!(extra <= 1, "{extra} extra rebuilds after the restart");
}

/// The branch-free minimum image gives the bits of the plain three-way branch for separations
/// on both sides of the seam, at half the span exactly, at zero of either sign, and for NaN.
#[test]
fn minimum_image_keeps_the_branch_bits() {
    let d = domain(0.011);
    let w = d.span_m;
    let branch = |dy: f64| {
        if dy > 0.5 * w {
            dy - w
        } else if dy < -0.5 * w {
            dy + w
        } else {
            dy
        }
    };
    let mut rng = DemRng::new(7, 0);
    let mut cases = vec![
        0.0,
        -0.0,
        0.5 * w,
        -0.5 * w,
        w,
        -w,
        1e-300,
        -1e-300,
        f64::NAN,
    ];
    cases.extend((0..10_000).map(|_| (rng.rng.random::<f64>() - 0.5) * 2.0 * w));
    for dy in cases {
        let (a, b) = (d.min_image_y(dy), branch(dy));
        assert_eq!(a.to_bits(), b.to_bits(), "dy {dy:e}: {a:e} against {b:e}");
    }
    // The shifted side really shifts: one grain at y = 0.001 m sees one at 0.010 m 2 mm away.
    assert!((d.min_image_y(0.001 - 0.010) - 0.002).abs() < 1e-15);
}
