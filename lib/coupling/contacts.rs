//! Which particles touch another particle or a wall, from positions and radii alone.
//!
//! The random walk must not shake grains that are held in the bed (see
//! [`crate::coupling::dispersion::BedScreening`]). The DEM knows its contacts, but its contact
//! flags are rebuilt only inside a DEM step, so right after a restart they are stale; a restarted
//! run would then screen differently from an uninterrupted one. Finding the overlaps again from
//! the state the checkpoint stores (positions, radii, walls) gives the same answer on both paths
//! and on any thread count. Touching means an overlap r_i + r_j - |x_i - x_j| > 0, the DEM's
//! contact condition (y periodic over the span).
//!
//! Cost per call: a sort of (cell, index) keys on an x-z grid of cell size 2 r_max and a scan of
//! the 3 x 3 neighbour columns (one search per row of three); the buffers keep their capacity,
//! so no allocation after the first.

use crate::dem::Wall;
use rayon::prelude::*;

#[derive(Clone, Debug, Default)]
pub struct ContactFinder {
    /// (cell key, particle index), sorted.
    keys: Vec<(u64, u32)>,
    /// Whether particle i touches another particle or a wall (array order of the last update).
    pub touching: Vec<bool>,
}

impl ContactFinder {
    /// Flag every particle in contact; returns how many are. `pos` [m], `radius` [m], `span_m`:
    /// the periodic slab width W [m].
    pub fn update(
        &mut self,
        pos: &[[f64; 3]],
        radius: &[f64],
        walls: &[Wall],
        span_m: f64,
    ) -> usize {
        let n = pos.len();
        self.touching.resize(n, false);
        self.keys.clear();
        if n == 0 {
            return 0;
        }
        let r_max = radius.iter().fold(0.0f64, |m, &r| m.max(r));
        let h = 2.0 * r_max;
        let (x0, z0) = pos
            .iter()
            .fold((f64::INFINITY, f64::INFINITY), |(a, b), p| {
                (a.min(p[0]), b.min(p[2]))
            });
        // column indices offset by one so that the neighbour column i - 1 stays non-negative
        let cell = |p: &[f64; 3]| -> (u64, u64) {
            (((p[0] - x0) / h) as u64 + 1, ((p[2] - z0) / h) as u64 + 1)
        };
        let key = |ix: u64, iz: u64| (ix << 32) | iz;
        self.keys.extend(pos.iter().enumerate().map(|(i, p)| {
            let (ix, iz) = cell(p);
            (key(ix, iz), i as u32)
        }));
        // Unique keys (the index is in them): the parallel sort's order is the serial one.
        self.keys.par_sort_unstable();
        let keys = &self.keys;
        let half = 0.5 * span_m;
        self.touching.par_iter_mut().enumerate().for_each(|(i, t)| {
            let (p, ri) = (pos[i], radius[i]);
            if walls.iter().any(|w| w.contact(p, ri).is_some()) {
                *t = true;
                return;
            }
            let (ix, iz) = cell(&p);
            for jx in ix - 1..=ix + 1 {
                // The three columns iz - 1 ..= iz + 1 of a row have consecutive keys: one
                // search finds the first, the scan runs on through the other two.
                let (k_lo, k_hi) = (key(jx, iz - 1), key(jx, iz + 1));
                let start = keys.partition_point(|e| e.0 < k_lo);
                for &(kj, j) in &keys[start..] {
                    if kj > k_hi {
                        break;
                    }
                    let j = j as usize;
                    if j == i {
                        continue;
                    }
                    let q = pos[j];
                    let mut dy = q[1] - p[1];
                    if dy > half {
                        dy -= span_m;
                    } else if dy < -half {
                        dy += span_m;
                    }
                    let (dx, dz) = (q[0] - p[0], q[2] - p[2]);
                    let s = ri + radius[j];
                    if dx * dx + dy * dy + dz * dz < s * s {
                        *t = true;
                        return;
                    }
                }
            }
            *t = false;
        });
        self.touching.iter().filter(|&&t| t).count()
    }
}
