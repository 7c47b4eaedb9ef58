//! A settled box of 1,500 grains with 40 of its top grains thrown over and into it (1.6 m/s):
//! they collide with the bed and the walls while the neighbour list carries wide skins and
//! re-lists grains one by one. For the neighbour-list tests that compare schedules bit for bit.

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::settle::boxed_bed;
use snowdrift::dem::{DemState, World};

/// A fresh world of the box (its configuration, materials and walls; state to be imported).
pub fn make() -> World {
    boxed_bed(1500, 0.04, 0.011, 0.3, ContactModelSpec::default(), 12).unwrap()
}

/// The box settled for 600 steps on `threads`, then the 40 highest grains thrown.
pub fn thrown_state(pool: &rayon::ThreadPool) -> DemState {
    let mut base = make();
    pool.install(|| base.run(600).unwrap());
    let n = base.particles.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| base.particles.pos[b][2].total_cmp(&base.particles.pos[a][2]));
    for (k, &i) in order.iter().take(40).enumerate() {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        base.particles.vel[i] = [1.5 * s, 0.3, -0.6];
    }
    base.invalidate();
    base.export_state()
}

/// Every particle's position, velocity, angular velocity, force and torque as bits, by id.
pub fn state_bits(w: &World) -> Vec<(u64, Vec<u64>)> {
    let p = &w.particles;
    let mut v: Vec<(u64, Vec<u64>)> = (0..p.len())
        .map(|i| {
            let b = [p.pos[i], p.vel[i], p.omega[i], p.force[i], p.torque[i]]
                .iter()
                .flat_map(|x| x.iter().map(|c| c.to_bits()))
                .collect();
            (p.id[i], b)
        })
        .collect();
    v.sort();
    v
}
