//! Partial rebuilds: when the displacement trigger fires, re-list only the particles past half
//! their skin and those close to it (the movers) instead of every particle.
//!
//! Why it is exact. The list holds every pair whose listing positions are closer than
//! r_i + r_j + (s_i + s_j)/2, each particle's listing position being where it stood when it was
//! last listed, and each particle is held to half its own skin from there; so no pair can close
//! the gap unlisted (the argument of the full rebuild, `super`, with each particle's own origin
//! in time). A pair of two particles that both stayed within half their skins stays valid; only
//! the movers need new pairs, found at their positions now against the others' listing
//! positions. The list after a partial rebuild is therefore the list a search over all the
//! listing positions would give, in the same canonical order (owners in array order, partners
//! by id), and pairs out of contact add exactly zero: the forces keep their bits whatever the
//! schedule of full and partial rebuilds.
//!
//! What stays: the array order (a partial rebuild permutes nothing, so the coupling's cell sums
//! keep their order until the next full rebuild), the grid of the last full rebuild (the
//! movers' new partners are found in it; particles re-listed since, whose cells are stale, are
//! searched in a small sorted grid of their own), and the histories (a touching pair is always
//! found again: its partner is within half its skin of its listing position).
//!
//! When a full rebuild comes instead: the first time, after particles were added or removed,
//! after an import, or once the re-listings since the last full rebuild would pass
//! `partial_share` of the particles (each re-listing counted, so a restarted run, which restores
//! the count, comes to the same full rebuilds).
//!
//! Cost: O(N) for the trigger's mover scan and the new pair arrays, O(N) for the b side, and a
//! stencil search per mover; against the full rebuild's search of every particle, its
//! permutation and its history lookups.

use rayon::prelude::*;

use super::{fit_len, NeighbourList, SyncPtr, SKIN_CAP};
use crate::dem::contact::ContactHistory;
use crate::dem::particles::Particles;
use crate::dem::walls::{Domain, Wall};

use super::WallHistory;

/// Buffers of the partial rebuild, kept across rebuilds.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    movers: Vec<u32>,
    is_mover: Vec<bool>,
    /// (owner, partner) array indices of the pairs found for the movers.
    found: Vec<(u32, u32)>,
    /// (cell key, array index) of the particles re-listed since the last full rebuild, sorted.
    stale_cells: Vec<(u64, u32)>,
    own_start: Vec<u32>,
    pair_a: Vec<u32>,
    pair_b: Vec<u32>,
    hist: Vec<ContactHistory>,
    touching: Vec<bool>,
}

/// Which list a merged pair comes from: the old one, the pairs found, or both (a pair found
/// again).
enum Merge {
    Old,
    New,
    Both,
}

/// Offset of cell coordinates in a stale-cell key, so cells outside the kept grid (a grain
/// above the bed) have keys too.
const KEY_OFFSET: i64 = 1 << 20;
const KEY_MASK: i64 = (1 << 21) - 1;

fn cell_key(ix: i64, iy: i64, iz: i64) -> u64 {
    let x = (ix + KEY_OFFSET).clamp(0, KEY_MASK) as u64;
    let z = (iz + KEY_OFFSET).clamp(0, KEY_MASK) as u64;
    (x << 42) | (z << 21) | iy as u64
}

/// The share of its half-skin budget past which a grain is re-listed along with the movers.
/// Re-listing only the movers, the next grain struck from rest fires the trigger again a step
/// or two later (on the coarse-grained Case 1, 107 partial rebuilds in 200 steps against 8
/// full ones); at half the budget the trigger keeps the full rebuilds' cadence
/// (validation/benchmarks.md).
const RELIST_USED: f64 = 0.5;

impl NeighbourList {
    /// Re-list only the particles past half their skin, if a partial rebuild may stand for a
    /// full one here (module doc); `Ok(false)`: it may not, call [`Self::rebuild`].
    pub fn rebuild_partial(
        &mut self,
        parts: &Particles,
        wh: &WallHistory,
        walls: &[Wall],
        domain: &Domain,
    ) -> Result<bool, String> {
        let n = parts.len();
        let Some(kept) = self.grid else {
            return Ok(false);
        };
        if !(self.partial_share > 0.0)
            || self.carry_preloaded
            || self.restored_ref.is_some()
            || self.stale.len() != n
            || self.ref_pos.len() != n
            || self.skin.len() != n
            || self.own_start.len() != n + 1
            || !(self.disp_weight.is_empty() || self.disp_weight.len() == n)
        {
            return Ok(false);
        }
        let base = self.skin_m;
        let half2 = 0.25 * base * base;
        let sc = &mut self.partial_scratch;

        // 1. The movers: the particles past half their skin, and with them those that have
        // used more than RELIST_USED of that budget. A NaN goes to the full rebuild, which
        // reports it.
        let relist2 = RELIST_USED * RELIST_USED * half2;
        let (pos, ref_pos, weight) = (&parts.pos, &self.ref_pos, &self.disp_weight);
        sc.is_mover.clear();
        sc.is_mover.resize(n, false);
        let any_nan = sc
            .is_mover
            .par_chunks_mut(SCAN_CHUNK)
            .enumerate()
            .map(|(c, flags)| {
                let mut nan = false;
                for (o, flag) in flags.iter_mut().enumerate() {
                    let i = c * SCAN_CHUNK + o;
                    let d2 = domain.distance2(pos[i], ref_pos[i]);
                    let d2 = if weight.is_empty() {
                        d2
                    } else {
                        weight[i] * d2
                    };
                    nan |= d2.is_nan();
                    *flag = d2 > relist2;
                }
                nan
            })
            .reduce(|| false, |a, b| a || b);
        if any_nan {
            return Ok(false);
        }
        sc.movers.clear();
        sc.movers.extend(
            sc.is_mover
                .iter()
                .enumerate()
                .filter(|(_, &m)| m)
                .map(|(i, _)| i as u32),
        );
        if sc.movers.is_empty() {
            return Ok(true);
        }
        let relisted = self.relisted_since_full + sc.movers.len() as u64;
        if relisted as f64 > self.partial_share * n as f64 {
            return Ok(false);
        }

        // 2. The movers' new listing positions and skins, as a full rebuild would give them.
        let skin_cap = (SKIN_CAP * base).min(0.5 * domain.span_m).max(base);
        let two_h = 2.0 * self.skin_horizon_s;
        let mut s_max = kept.s_max;
        for &i in &sc.movers {
            let i = i as usize;
            self.ref_pos[i] = parts.pos[i];
            self.skin[i] = if two_h > 0.0 {
                super::speed_skin(parts.vel[i], two_h, base, skin_cap)
            } else {
                base
            };
            s_max = s_max.max(self.skin[i]);
            if !self.stale[i] {
                self.stale[i] = true;
                self.stale_list.push(i as u32);
            }
        }
        Self::weights_of(base, &self.skin, &mut self.disp_weight);

        // 3. The stale particles (re-listed since the full rebuild, movers included) in a
        // sorted grid of their own, keyed by the cell of their listing position.
        let g = kept.cells;
        let cs = kept.cell_m;
        let coords = |p: [f64; 3]| -> (i64, i64, i64) {
            let ix = ((p[0] - g.x0) * g.inv_cs).floor() as i64;
            let iz = ((p[2] - g.z0) * g.inv_cs).floor() as i64;
            let iy = ((p[1] * g.inv_csy) as i64).clamp(0, g.ny as i64 - 1);
            (ix, iy, iz)
        };
        sc.stale_cells.clear();
        for &j in &self.stale_list {
            let (ix, iy, iz) = coords(self.ref_pos[j as usize]);
            sc.stale_cells.push((cell_key(ix, iy, iz), j));
        }
        sc.stale_cells.sort_unstable();

        // 4. Each mover's pairs: the grid's particles that stayed in their cells, then the
        // stale ones (a pair of two movers once, from the one of smaller id).
        let (pos, rad, ids, skins) = (&self.ref_pos, &parts.radius, &parts.id, &self.skin);
        let cell_range =
            |c: usize| super::cell_range(kept.dense, &self.cell_start, &self.cell_map, c);
        let order = &self.order;
        let at = |s: usize| {
            if order.is_empty() {
                s
            } else {
                order[s] as usize
            }
        };
        sc.found.clear();
        for &i in &sc.movers {
            let i = i as usize;
            let (p, ri, si, id_i) = (pos[i], rad[i], skins[i], ids[i]);
            let reach = ri + kept.r_max + 0.5 * (si + s_max);
            let l = ((reach / cs).ceil() as usize).max(1);
            let mut push = |j: usize| {
                let cut = ri + rad[j] + 0.5 * (si + skins[j]);
                if domain.distance2(p, pos[j]) < cut * cut {
                    sc.found.push(if id_i < ids[j] {
                        (i as u32, j as u32)
                    } else {
                        (j as u32, i as u32)
                    });
                }
            };
            // In y the cells wrap: all of them once the stencil spans the period.
            let ny = g.ny;
            let (ix, iy, iz) = g.coords(p);
            let (ny_visit, y_first) = if 2 * l + 1 >= ny {
                (ny, 0)
            } else {
                (2 * l + 1, iy + ny - l)
            };
            for kx in ix.saturating_sub(l)..(ix + l + 1).min(g.nx) {
                for kz in iz.saturating_sub(l)..(iz + l + 1).min(g.nz) {
                    for dy in 0..ny_visit {
                        let ky = (y_first + dy) % ny;
                        let (s0, s1) = cell_range(g.index(kx, ky, kz));
                        for s in s0..s1 {
                            let j = at(s);
                            if !self.stale[j] {
                                push(j);
                            }
                        }
                    }
                }
            }
            let (jx, _, jz) = coords(p);
            let l = l as i64;
            for kx in jx - l..=jx + l {
                for kz in jz - l..=jz + l {
                    for dy in 0..ny_visit {
                        let ky = ((y_first + dy) % ny) as i64;
                        let key = cell_key(kx, ky, kz);
                        let from = sc.stale_cells.partition_point(|c| c.0 < key);
                        for &(k, j) in &sc.stale_cells[from..] {
                            if k != key {
                                break;
                            }
                            let j = j as usize;
                            if j == i || (sc.is_mover[j] && ids[j] < id_i) {
                                continue;
                            }
                            push(j);
                        }
                    }
                }
            }
        }
        // Unique keys (each pair once): the parallel sort's order is the serial one.
        sc.found
            .par_sort_unstable_by_key(|&(a, b)| (a, ids[b as usize]));

        // 5. The new pair arrays: per owner, its old pairs of two particles that stayed, merged
        // by partner id with the pairs found, which take their history where they were listed.
        // Two parallel passes over chunks of owners, counting then writing at the counted
        // offsets, give the arrays of one serial merge.
        let found = &sc.found[..];
        let is_mover = &sc.is_mover[..];
        let old = OldPairs {
            own_start: &self.own_start,
            pair_b: &self.pair_b,
            hist: &self.hist,
            touching: &self.touching,
        };
        let n_chunks = n.div_ceil(MERGE_CHUNK);
        let found_at = |a: usize| found.partition_point(|x| (x.0 as usize) < a);
        sc.own_start.clear();
        sc.own_start.resize(n + 1, 0);
        sc.own_start[1..]
            .par_chunks_mut(MERGE_CHUNK)
            .enumerate()
            .for_each(|(c, counts)| {
                let a0 = c * MERGE_CHUNK;
                let mut f = found_at(a0);
                for (o, count) in counts.iter_mut().enumerate() {
                    let mut m = 0u32;
                    f = merge_owner(a0 + o, f, &old, found, ids, is_mover, |_, _, _| m += 1);
                    *count = m;
                }
            });
        let mut acc: u64 = 0;
        for s in sc.own_start[1..].iter_mut() {
            acc += *s as u64;
            if acc > (u32::MAX / 2) as u64 {
                return Err(format!(
                    "neighbour list of {acc} pairs exceeds the index range"
                ));
            }
            *s = acc as u32;
        }
        let np = acc as usize;
        fit_len(&mut sc.pair_a, np, 0);
        fit_len(&mut sc.pair_b, np, 0);
        fit_len(&mut sc.hist, np, ContactHistory::default());
        fit_len(&mut sc.touching, np, false);
        {
            let out = (
                SyncPtr(sc.pair_a.as_mut_ptr()),
                SyncPtr(sc.pair_b.as_mut_ptr()),
                SyncPtr(sc.hist.as_mut_ptr()),
                SyncPtr(sc.touching.as_mut_ptr()),
            );
            let starts = &sc.own_start[..];
            (0..n_chunks).into_par_iter().for_each(|c| {
                let a0 = c * MERGE_CHUNK;
                let mut f = found_at(a0);
                for a in a0..(a0 + MERGE_CHUNK).min(n) {
                    let mut s = starts[a] as usize;
                    f = merge_owner(a, f, &old, found, ids, is_mover, |b, h, t| {
                        // SAFETY: owner a's slots starts[a]..starts[a + 1] (counted by the
                        // same merge above) are written only here, by the task holding a.
                        unsafe {
                            *out.0.get().add(s) = a as u32;
                            *out.1.get().add(s) = b as u32;
                            *out.2.get().add(s) = h;
                            *out.3.get().add(s) = t;
                        }
                        s += 1;
                    });
                    debug_assert_eq!(s, starts[a + 1] as usize);
                }
            });
        }
        std::mem::swap(&mut self.own_start, &mut sc.own_start);
        std::mem::swap(&mut self.pair_a, &mut sc.pair_a);
        std::mem::swap(&mut self.pair_b, &mut sc.pair_b);
        std::mem::swap(&mut self.hist, &mut sc.hist);
        std::mem::swap(&mut self.touching, &mut sc.touching);
        // The force pass writes a pair's reaction only while it touches (or when it stops), and
        // the gather sums every slot: slots start at zero, as at a full rebuild.
        super::zero_par(&mut self.reaction, np);
        self.index_b_side(&parts.id);

        // 6. The movers' walls within reach (see the full rebuild's step 7).
        let nw = wh.n_walls;
        for &i in &self.partial_scratch.movers {
            let i = i as usize;
            let mut bits = 0u64;
            for (q, wall) in walls.iter().enumerate().take(64) {
                if wall.may_touch(parts.pos[i], parts.radius[i] + self.skin[i])
                    || wh.touching[i * nw + q]
                {
                    bits |= 1 << q;
                }
            }
            self.wall_reach[i] = bits;
        }
        if let Some(k) = self.grid.as_mut() {
            k.s_max = s_max;
        }
        self.relisted_since_full = relisted;
        self.rebuilds += 1;
        self.partial_rebuilds += 1;
        Ok(true)
    }
}

/// Owners per task of the merge (about 3,500 pairs) and particles per task of the mover scan.
const MERGE_CHUNK: usize = 1024;
const SCAN_CHUNK: usize = 4096;

/// The list before the merge.
struct OldPairs<'a> {
    own_start: &'a [u32],
    pair_b: &'a [u32],
    hist: &'a [ContactHistory],
    touching: &'a [bool],
}

/// Owner `a`'s merged pairs in partner-id order, each passed to `emit(b, history, touching)`:
/// its old pairs of two particles that stayed, and the pairs found for it from `found[f..]`
/// (sorted by owner, then partner id). Returns the index of the first found pair past `a`.
fn merge_owner(
    a: usize,
    mut f: usize,
    old: &OldPairs<'_>,
    found: &[(u32, u32)],
    ids: &[u64],
    is_mover: &[bool],
    mut emit: impl FnMut(usize, ContactHistory, bool),
) -> usize {
    let (mut k, k_end) = (old.own_start[a] as usize, old.own_start[a + 1] as usize);
    let f_end = f + found[f..].partition_point(|x| x.0 as usize == a);
    let a_moved = is_mover[a];
    loop {
        let o = (k < k_end).then(|| ids[old.pair_b[k] as usize]);
        let nw = (f < f_end).then(|| ids[found[f].1 as usize]);
        let step = match (o, nw) {
            (None, None) => break,
            (Some(_), None) => Merge::Old,
            (None, Some(_)) => Merge::New,
            (Some(o), Some(nw)) if o < nw => Merge::Old,
            (Some(o), Some(nw)) if o == nw => Merge::Both,
            _ => Merge::New,
        };
        match step {
            Merge::Old => {
                let b = old.pair_b[k] as usize;
                let (h, t) = (old.hist[k], old.touching[k]);
                k += 1;
                if a_moved || is_mover[b] {
                    // Not found again: out of reach, so not touching (module doc).
                    debug_assert!(!t, "a touching pair was not found again");
                    continue;
                }
                emit(b, h, t);
            }
            Merge::Both => {
                emit(found[f].1 as usize, old.hist[k], old.touching[k]);
                k += 1;
                f += 1;
            }
            Merge::New => {
                emit(found[f].1 as usize, ContactHistory::default(), false);
                f += 1;
            }
        }
    }
    f_end
}
