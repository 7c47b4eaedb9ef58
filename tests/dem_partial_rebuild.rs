//! Partial neighbour-list rebuilds (lib/dem/neighbours/partial.rs): after each one the list is
//! exactly the pairs within reach of the listing positions (brute force), every touching pair
//! is listed, and a DEM run with partial rebuilds keeps the bits of one with full rebuilds
//! only, on 1 and 2 threads, and through a checkpoint file mid-run.

use snowdrift::checkpoint::{
    restore_dem, save_dem, CheckpointReader, CheckpointWriter, Provenance, Stage,
};
use snowdrift::dem::neighbours::{NeighbourList, WallHistory};
use snowdrift::dem::{DemRng, Domain, Particles};

mod common;
use common::{pool, thrown_bed};

use rand::Rng;

const SKIN: f64 = 0.6e-3;
const DT: f64 = 4e-6;

/// 1500 grains (r 1.2-2 mm) in a 1.2 cm x span x 3 cm box: most creep at 0.01 m/s, a sixth fly
/// at up to 12 m/s.
fn cloud(span_m: f64) -> Particles {
    let mut rng = DemRng::new(11, 0);
    let mut p = Particles::default();
    for _ in 0..1500 {
        let r = 1.2e-3 + 0.8e-3 * rng.rng.random::<f64>();
        let pos = [
            0.012 * rng.rng.random::<f64>(),
            span_m * rng.rng.random::<f64>(),
            0.03 * rng.rng.random::<f64>(),
        ];
        p.push(pos, r, 917.0, 0);
    }
    for i in 0..p.len() {
        let speed = if rng.rng.random::<f64>() < 1.0 / 6.0 {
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

/// The list's pairs by id, checking its layout on the way (owner below partner, partners in
/// increasing id, the b side in increasing owner id, each pair once).
fn listed(nl: &NeighbourList, p: &Particles) -> Vec<(u64, u64)> {
    let n = p.len();
    assert_eq!(nl.own_start.len(), n + 1);
    let mut out = vec![];
    for i in 0..n {
        let (s, e) = (nl.own_start[i] as usize, nl.own_start[i + 1] as usize);
        for k in s..e {
            assert_eq!(nl.pair_a[k] as usize, i);
            let (ia, ib) = (p.id[i], p.id[nl.pair_b[k] as usize]);
            assert!(ia < ib);
            if k > s {
                assert!(
                    p.id[nl.pair_b[k - 1] as usize] < ib,
                    "partners out of order"
                );
            }
            out.push((ia, ib));
        }
        let bs = &nl.b_pairs[nl.b_start[i] as usize..nl.b_start[i + 1] as usize];
        for w in bs.windows(2) {
            assert!(
                p.id[nl.pair_a[w[0] as usize] as usize] < p.id[nl.pair_a[w[1] as usize] as usize]
            );
        }
        for &k in bs {
            assert_eq!(nl.pair_b[k as usize] as usize, i);
            assert_eq!(nl.b_pairs[nl.b_slot[k as usize] as usize], k);
        }
    }
    out.sort();
    let len = out.len();
    out.dedup();
    assert_eq!(out.len(), len, "a pair listed twice");
    out
}

/// The pairs within r_i + r_j + (s_i + s_j)/2 of the listing positions, by brute force.
fn within_reach(nl: &NeighbourList, p: &Particles, dom: &Domain) -> Vec<(u64, u64)> {
    let mut out = vec![];
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let cut = p.radius[i] + p.radius[j] + 0.5 * (nl.skin[i] + nl.skin[j]);
            if dom.distance2(nl.ref_pos[i], nl.ref_pos[j]) < cut * cut {
                out.push((p.id[i].min(p.id[j]), p.id[i].max(p.id[j])));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_partial_rebuild_lists_exactly_the_pairs_within_reach_of_the_listing_positions() {
    for span in [0.02, 0.011] {
        let dom = Domain {
            x_min: -0.1,
            x_max: 0.3,
            z_min: -0.1,
            z_max: 0.3,
            span_m: span,
        };
        let mut p = cloud(span);
        let mut nl = NeighbourList::new(SKIN, 32.0 * DT);
        nl.partial_share = 0.6;
        let mut wh = WallHistory::new(1, p.len());
        let (mut full, mut partial) = (0, 0);
        let order_at_full = |p: &Particles| p.id.clone();
        let mut order = vec![];
        for step in 0..=300 {
            let half = 0.5 * SKIN;
            if step == 0 || nl.max_displacement2(&p.pos, &dom) > half * half {
                let before = p.id.clone();
                if step > 0 && nl.rebuild_partial(&p, &wh, &[], &dom).unwrap() {
                    partial += 1;
                    assert_eq!(p.id, before, "a partial rebuild permuted the particles");
                } else {
                    nl.rebuild(&mut p, &mut wh, &[], &dom).unwrap();
                    full += 1;
                    order = order_at_full(&p);
                }
                assert_eq!(listed(&nl, &p), within_reach(&nl, &p, &dom), "step {step}");
                // Each particle within half its own skin of its listing position.
                for i in 0..p.len() {
                    let d = dom.distance2(p.pos[i], nl.ref_pos[i]).sqrt();
                    assert!(d <= 0.5 * nl.skin[i] + 1e-15, "step {step}: particle {i}");
                }
            }
            assert_eq!(p.id, order);
            for i in 0..p.len() {
                for c in 0..3 {
                    p.pos[i][c] += DT * p.vel[i][c];
                }
                p.pos[i][1] = dom.wrap_y(p.pos[i][1]);
            }
        }
        println!("span {span} m: {full} full and {partial} partial rebuilds in 300 steps, relisted since the last full {}", nl.relisted_since_full);
        assert!(partial >= 5, "{partial} partial rebuilds");
        assert!(full >= 2, "{full} full rebuilds: the share never ran out");
        assert_eq!(nl.partial_rebuilds, partial);
    }
}

#[test]
fn partial_rebuilds_keep_the_bits_of_full_ones_on_one_and_two_threads_and_through_a_checkpoint() {
    // A settled box, then 40 grains thrown over it and into it: they collide with the bed and
    // the walls, and re-list one by one.
    let make = thrown_bed::make;
    let state = thrown_bed::thrown_state(&pool(2));
    let world = |share: f64| {
        let mut w = make();
        w.import_state(&state).unwrap();
        w.config.skin_horizon_steps = 32;
        w.config.partial_rebuild_share = share;
        w
    };
    let total = 500;
    let mut full = world(0.0);
    pool(2).install(|| full.run(total).unwrap());
    let mut part = world(0.5);
    pool(2).install(|| part.run(total).unwrap());
    let mut part1 = world(0.5);
    pool(1).install(|| part1.run(total).unwrap());
    // Through an HDF5 checkpoint mid-run, while re-listed grains await the next full rebuild.
    let mut first = world(0.5);
    let mut at = 0;
    while (at < 20 || first.export_state().neighbour_relisted == 0) && at < 400 {
        pool(2).install(|| first.run(1).unwrap());
        at += 1;
    }
    let mid = first.export_state();
    assert!(
        mid.neighbour_relisted > 0,
        "no grain re-listed in steps 200-400"
    );
    let file = std::env::temp_dir().join(format!("snowdrift-partial-{}.h5", std::process::id()));
    let w = CheckpointWriter::create(&file, Stage::Settle, &Provenance::default()).unwrap();
    save_dem(&w, &mid).unwrap();
    w.commit().unwrap();
    let back = restore_dem(&CheckpointReader::open(&file, &[Stage::Settle]).unwrap()).unwrap();
    let _ = std::fs::remove_file(&file);
    assert_eq!(back.neighbour_relisted, mid.neighbour_relisted);
    let mut second = make();
    second.config.skin_horizon_steps = 32;
    second.config.partial_rebuild_share = 0.5;
    second.import_state(&back).unwrap();
    pool(1).install(|| second.run(total - at).unwrap());

    let bits = thrown_bed::state_bits;
    let (rf, rp) = (full.neighbour_rebuilds(), part.neighbour_rebuilds());
    println!(
        "{total} steps: full rebuilds only {rf}; with partial ones {rp} of which {} partial; \
         same bits {}, 1 thread {}, resumed at step {at} with {} re-listed: {} (same order {})",
        part.partial_neighbour_rebuilds(),
        bits(&full) == bits(&part),
        bits(&part1) == bits(&part),
        mid.neighbour_relisted,
        bits(&second) == bits(&part),
        second.particles.id == part.particles.id
    );
    assert!(part.partial_neighbour_rebuilds() >= 3);
    assert!(
        bits(&full) == bits(&part),
        "partial rebuilds changed the trajectories"
    );
    assert!(bits(&part1) == bits(&part), "1 and 2 threads differ");
    assert_eq!(
        part1.particles.id, part.particles.id,
        "array order differs between 1 and 2 threads"
    );
    assert!(bits(&second) == bits(&part), "resumed run differs");
    assert_eq!(
        second.particles.id, part.particles.id,
        "array order differs after the restart"
    );
}
