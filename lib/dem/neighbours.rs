//! Linked cells with a Verlet skin, periodic in y. The list is a half list: each pair once,
//! owned by the particle with the smaller id (its "a" side), stored contiguously per owner and
//! sorted by partner id; and, per particle, the indices of the pairs in which it is the "b"
//! side, sorted by owner id. The force kernel sums a particle's "a" contacts in partner-id
//! order, its "b" contacts in owner-id order, and adds the two partial sums: an order fixed by
//! ids alone, so the result does not depend on the thread count, on the list's build time or
//! on the particles' array order (docs/design.md §3, HELPER rules).
//!
//! At each rebuild the particles are permuted into cell order (x-major, the roofs are long in
//! x) for memory locality; ids stay. The rebuild also marks, per particle, the walls it can
//! reach before the next rebuild, so the kernel tests only those.
//! Tangential history is carried across rebuilds by (id_lo, id_hi) lookup.
//! Skins are per particle: a grain moving fast at a rebuild gets a wider one (see
//! `skin_horizon_s`), so a few saltating grains no longer force the whole resting bed to be
//! re-listed every few steps. A pair's cutoff is r_i + r_j + (s_i + s_j)/2 and each particle is
//! held to half its own skin, so no pair can close the gap unlisted; a wide particle searches as
//! many cells out as its cutoff reaches. The list's extent changes no force bit (pairs out of
//! contact add +0.0), only the rebuild schedule.
//! Cost per rebuild: O(N + cells of the particles' bounding box) for a compact bed; for particles
//! spread thin (more than 8 cells per particle) sorted cell keys, O(N log N), O(N) memory.

use rayon::prelude::*;

use super::contact::ContactHistory;
use super::particles::{Particles, PermuteScratch};
use super::vec3::V3;
use super::walls::{Domain, Wall};

mod partial;

/// Raw pointer that may be shared across rayon tasks writing disjoint ranges.
#[derive(Clone, Copy)]
pub(crate) struct SyncPtr<T>(pub(crate) *mut T);
unsafe impl<T> Send for SyncPtr<T> {}
unsafe impl<T> Sync for SyncPtr<T> {}
impl<T> SyncPtr<T> {
    #[inline(always)]
    pub(crate) fn get(self) -> *mut T {
        self.0
    }
}

/// `v` at length `n`, its contents to be overwritten: only slots past the old length are
/// written here.
pub(crate) fn fit_len<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.len() < n {
        v.resize(n, fill);
    } else {
        v.truncate(n);
    }
}

/// `v` at length `n`, every slot the default, written in parallel.
pub(crate) fn zero_par<T: Copy + Default + Send + Sync>(v: &mut Vec<T>, n: usize) {
    fit_len(v, n, T::default());
    v.par_chunks_mut(1 << 14).for_each(|c| c.fill(T::default()));
}

/// Per-particle wall-contact history carried through permutations and removals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallHistory {
    pub n_walls: usize,
    /// `n_walls` entries per particle.
    pub hist: Vec<ContactHistory>,
    /// Whether the particle touched the wall at the last force evaluation.
    pub touching: Vec<bool>,
}

impl WallHistory {
    pub fn new(n_walls: usize, n_particles: usize) -> Self {
        WallHistory {
            n_walls,
            hist: vec![ContactHistory::default(); n_walls * n_particles],
            touching: vec![false; n_walls * n_particles],
        }
    }
    pub fn resize(&mut self, n_particles: usize) {
        self.hist
            .resize(self.n_walls * n_particles, ContactHistory::default());
        self.touching.resize(self.n_walls * n_particles, false);
    }
    pub fn retain_mask(&mut self, keep: &[bool]) {
        let nw = self.n_walls;
        let mut w = 0;
        for (i, &k) in keep.iter().enumerate() {
            if k {
                for q in 0..nw {
                    self.hist[w * nw + q] = self.hist[i * nw + q];
                    self.touching[w * nw + q] = self.touching[i * nw + q];
                }
                w += 1;
            }
        }
        self.hist.truncate(w * nw);
        self.touching.truncate(w * nw);
    }
    fn permute(&mut self, perm: &[u32], sh: &mut Vec<ContactHistory>, st: &mut Vec<bool>) {
        let nw = self.n_walls;
        if nw == 0 {
            return;
        }
        debug_assert_eq!(self.hist.len(), perm.len() * nw);
        fit_len(sh, perm.len() * nw, ContactHistory::default());
        fit_len(st, perm.len() * nw, false);
        let (hist, touching) = (&self.hist, &self.touching);
        sh.par_chunks_mut(nw)
            .zip(st.par_chunks_mut(nw))
            .zip(perm.par_iter())
            .with_min_len(4096)
            .for_each(|((h, t), &k)| {
                let k = k as usize;
                h.copy_from_slice(&hist[k * nw..(k + 1) * nw]);
                t.copy_from_slice(&touching[k * nw..(k + 1) * nw]);
            });
        std::mem::swap(&mut self.hist, sh);
        std::mem::swap(&mut self.touching, st);
    }
}

/// The Verlet list and the per-pair contact state.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Verlet skin [m] of a particle at rest; the list is rebuilt once a particle moved more
    /// than half its own skin.
    pub skin_m: f64,
    /// Time over which a particle's speed at the rebuild sets its skin [s]: a grain moving at
    /// |v| gets 2 |v| horizon (at least `skin_m`, at most [`SKIN_CAP`] x `skin_m` and at most
    /// half the span), so at that speed it reaches half its skin after `horizon`. 0: every
    /// particle has `skin_m`.
    /// A few saltating grains then no longer set the rebuild rate of a whole resting bed.
    pub skin_horizon_s: f64,
    /// Per particle, its skin at the last rebuild [m] (array order).
    pub skin: Vec<f64>,
    /// Per particle, (skin_m / skin)^2: the drift compares weight x displacement^2 with
    /// (skin_m / 2)^2, which holds each particle to half its own skin. Empty while every
    /// particle has the rest skin (weights of 1), so the drift skips the product then.
    pub disp_weight: Vec<f64>,
    /// Pair members (array indices); `id[pair_a] < id[pair_b]`.
    pub pair_a: Vec<u32>,
    pub pair_b: Vec<u32>,
    /// The contact history of a relative to b.
    pub hist: Vec<ContactHistory>,
    /// In contact at the last force evaluation.
    pub touching: Vec<bool>,
    /// The force and torque on b from the last evaluation, in b order: slot `b_slot[k]` for
    /// pair k (zero where the pair is not touching). The owner pass scatters its writes so
    /// that the gather pass, which sums each particle's b side, reads one sequential stream:
    /// stores are buffered, a scattered load stalls.
    pub reaction: Vec<Reaction>,
    /// Per pair, its position in `b_pairs` (the inverse of that index).
    pub b_slot: Vec<u32>,
    /// Pairs owned by particle i (i is a): `own_start[i]..own_start[i+1]`, sorted by partner id.
    pub own_start: Vec<u32>,
    /// Pairs in which particle i is b: `b_pairs[b_start[i]..b_start[i+1]]`, sorted by owner id.
    pub b_start: Vec<u32>,
    pub b_pairs: Vec<u32>,
    /// Per particle, bit q set: wall q may be touched before the next rebuild (walls beyond
    /// 64 are always tested).
    pub wall_reach: Vec<u64>,
    /// Positions at the last rebuild.
    pub ref_pos: Vec<V3>,
    /// Positions of the last rebuild of the run a checkpoint came from, in its array order: the
    /// next rebuild grids these instead of the current positions (see [`Self::restore_reference`]).
    restored_ref: Option<Vec<V3>>,
    /// The skins of that rebuild (None: `skin_m` for all).
    restored_skin: Option<Vec<f64>>,
    /// Number of rebuilds so far, full and partial (diagnostic).
    pub rebuilds: u64,
    /// Of them, the partial ones ([`Self::rebuild_partial`]).
    pub partial_rebuilds: u64,
    /// A rebuild re-lists only the particles past half their skin while the particles
    /// re-listed so since the last full rebuild (each re-listing counted) stay within this
    /// share of all; 0: every rebuild is full.
    pub partial_share: f64,
    /// Re-listings by partial rebuilds since the last full one (checkpointed: it sets when the
    /// next full rebuild comes, and with it the array order).
    pub relisted_since_full: u64,
    /// The count of a checkpoint's run, for the rebuild that restores its list.
    restored_relisted: u64,
    /// The grid of the last full rebuild, kept for the partial ones: its geometry, whether it
    /// is dense, its cell edge [m], the largest radius [m] and the largest skin listed since.
    grid: Option<KeptGrid>,
    /// Cell order -> array index of the grid's particles; empty: the identity (the arrays were
    /// permuted into cell order; a restored list keeps its array order instead).
    order: Vec<u32>,
    /// Per particle: re-listed since the last full rebuild, so not in the grid cell of its
    /// listing position; and the list of them.
    stale: Vec<bool>,
    stale_list: Vec<u32>,
    /// Scratch of the partial rebuild, kept to avoid allocations per rebuild.
    partial_scratch: partial::Scratch,
    // Cell grid of the last rebuild.
    cell_start: Vec<u32>,
    cell_key: Vec<u64>,
    /// Occupied cell -> particle range in cell order (the sparse grid only).
    cell_map: rustc_hash::FxHashMap<u64, (u32, u32)>,
    /// Per search task, the partners it found (in owner order).
    chunk_pairs: Vec<Vec<u32>>,
    /// Per search task, the pairs a wide-skinned particle found for a smaller-id owner
    /// (owner, partner); then all of them, sorted.
    chunk_extra: Vec<Vec<(u32, u32)>>,
    extra: Vec<(u32, u32)>,
    /// `carry` rows of smaller id q: `carry_start[q]..carry_start[q + 1]`; after the rebuild's
    /// own stash ([`Self::stash_by_owner`]), the rows of the owner at array index q before it.
    carry_start: Vec<u32>,
    perm: Vec<u32>,
    counts: Vec<u32>,
    /// (id_a, id_b, history) of touching pairs, for carrying history over a rebuild: sorted by
    /// ids, or in the last list's order after the rebuild's own stash.
    carry: Vec<(u64, u64, ContactHistory)>,
    /// `carry` was filled by an import and must be used as is at the next rebuild.
    carry_preloaded: bool,
    scratch: PermuteScratch,
    scratch_wh: Vec<ContactHistory>,
    scratch_wt: Vec<bool>,
}

/// Force and torque on the pair's b side [N, N m], and for its point-implicit damping the
/// pair's normal (from b to a) and the dashpots b sees [normal, tangential, rolling on b]
/// (`dem::contact::ContactOutput::damping` without a's rolling: the gather pass reads this
/// back for every contact, so it holds nothing that pass does not use).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reaction {
    pub force: V3,
    pub torque: V3,
    pub normal: V3,
    pub damping: [f64; 3],
}

/// The grid of the last full rebuild, as the partial rebuilds search it.
#[derive(Clone, Copy, Debug)]
struct KeptGrid {
    cells: CellGrid,
    dense: bool,
    cell_m: f64,
    r_max: f64,
    s_max: f64,
}

/// Grid geometry of one rebuild.
#[derive(Clone, Copy, Debug)]
struct CellGrid {
    x0: f64,
    z0: f64,
    inv_cs: f64,
    inv_csy: f64,
    nx: usize,
    ny: usize,
    nz: usize,
}

impl CellGrid {
    #[inline(always)]
    fn coords(&self, p: V3) -> (usize, usize, usize) {
        let ix = (((p[0] - self.x0) * self.inv_cs) as usize).min(self.nx - 1);
        let iz = (((p[2] - self.z0) * self.inv_cs) as usize).min(self.nz - 1);
        let iy = ((p[1] * self.inv_csy) as usize).min(self.ny - 1);
        (ix, iy, iz)
    }
    #[inline(always)]
    fn index(&self, ix: usize, iy: usize, iz: usize) -> usize {
        (ix * self.nz + iz) * self.ny + iy
    }
}

/// The skin of a particle moving at `v` when listed: 2 |v| horizon (`two_h`), within
/// [`base`, `cap`]; a NaN speed gets `base` (the blow-up monitors report it).
#[inline]
fn speed_skin(v: V3, two_h: f64, base: f64, cap: f64) -> f64 {
    let s = two_h * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if s > base {
        s.min(cap)
    } else {
        base
    }
}

/// The particles of cell `c` of a rebuild's grid, as a range in cell order: from the dense
/// cell array, or from the map of occupied cells of a sparse grid.
#[inline(always)]
fn cell_range(
    dense: bool,
    cell_start: &[u32],
    cell_map: &rustc_hash::FxHashMap<u64, (u32, u32)>,
    c: usize,
) -> (usize, usize) {
    if dense {
        (cell_start[c] as usize, cell_start[c + 1] as usize)
    } else {
        cell_map
            .get(&(c as u64))
            .map_or((0, 0), |&(s, e)| (s as usize, e as usize))
    }
}

/// Particles per task of the pair search.
const SEARCH_CHUNK: usize = 512;

/// Largest per-particle skin, in units of the skin at rest. It bounds the wide search of the
/// fastest grains (a few cells further) and their extra candidate pairs.
pub const SKIN_CAP: f64 = 8.0;

/// The read-only state of one rebuild's pair search.
struct PairSearch<'a> {
    pos: &'a [V3],
    rad: &'a [f64],
    ids: &'a [u64],
    /// Per-particle skins; `skin[j] > skin_base` marks a wide particle.
    skins: &'a [f64],
    grid: CellGrid,
    dense: bool,
    cell_start: &'a [u32],
    cell_map: &'a rustc_hash::FxHashMap<u64, (u32, u32)>,
    domain: &'a Domain,
    /// Cell order -> array index (empty: the identity).
    order: &'a [u32],
    skin_base: f64,
    /// Cell edge [m] (>= 2 r_max + skin_base) and the largest radius and skin.
    cell_m: f64,
    r_max: f64,
    s_max: f64,
}

impl PairSearch<'_> {
    /// The array index of the particle at position `s` of the cell order.
    #[inline(always)]
    fn at(&self, s: usize) -> usize {
        if self.order.is_empty() {
            s
        } else {
            self.order[s] as usize
        }
    }

    /// Particles of the cell `c` (an index range in cell order).
    #[inline(always)]
    fn range(&self, c: usize) -> (usize, usize) {
        cell_range(self.dense, self.cell_start, self.cell_map, c)
    }

    /// Calls `f(j)` for every particle j of larger id within r_i + r_j + skin of particle i,
    /// both at rest skin (i is not wide). With `SKIP_WIDE`, wide partners are left to their own
    /// search ([`Self::visit_wide`]).
    #[inline(always)]
    fn visit<const SKIP_WIDE: bool>(&self, i: usize, mut f: impl FnMut(usize)) {
        let g = &self.grid;
        let (nx, ny, nz) = (g.nx, g.ny, g.nz);
        let p = self.pos[i];
        let (ix, iy, iz) = g.coords(p);
        let mut ys = [iy; 3];
        let nys = if ny >= 3 {
            ys = [(iy + ny - 1) % ny, iy, (iy + 1) % ny];
            3
        } else if ny == 2 {
            ys = [0, 1, 0];
            2
        } else {
            1
        };
        let id_i = self.ids[i];
        let ri = self.rad[i];
        for kx in ix.saturating_sub(1)..(ix + 2).min(nx) {
            for kz in iz.saturating_sub(1)..(iz + 2).min(nz) {
                for &ky in &ys[..nys] {
                    let (cs0, cs1) = self.range(g.index(kx, ky, kz));
                    for s in cs0..cs1 {
                        let j = self.at(s);
                        if self.ids[j] <= id_i || (SKIP_WIDE && self.skins[j] > self.skin_base) {
                            continue;
                        }
                        let cut = ri + self.rad[j] + self.skin_base;
                        if self.domain.distance2(p, self.pos[j]) < cut * cut {
                            f(j);
                        }
                    }
                }
            }
        }
    }

    /// The pairs of a wide particle i: every j within r_i + r_j + (s_i + s_j)/2, searched as
    /// many cells out as that reaches, except wide partners of smaller id (their own search
    /// finds the pair). `own(j)` for partners of larger id (i owns the pair), `other(j)` for
    /// those of smaller id (j owns it).
    fn visit_wide(&self, i: usize, mut own: impl FnMut(usize), mut other: impl FnMut(usize)) {
        let g = &self.grid;
        let (nx, ny, nz) = (g.nx, g.ny, g.nz);
        let p = self.pos[i];
        let (ix, iy, iz) = g.coords(p);
        let (id_i, ri, si) = (self.ids[i], self.rad[i], self.skins[i]);
        let reach = ri + self.r_max + 0.5 * (si + self.s_max);
        let l = ((reach / self.cell_m).ceil() as usize).max(1);
        // In y the cells wrap: all of them once the stencil spans the period.
        let (ny_visit, y0) = if 2 * l + 1 >= ny {
            (ny, 0)
        } else {
            (2 * l + 1, iy + ny - l)
        };
        for kx in ix.saturating_sub(l)..(ix + l + 1).min(nx) {
            for kz in iz.saturating_sub(l)..(iz + l + 1).min(nz) {
                for dy in 0..ny_visit {
                    let ky = (y0 + dy) % ny;
                    let (cs0, cs1) = self.range(g.index(kx, ky, kz));
                    for s in cs0..cs1 {
                        let j = self.at(s);
                        let (id_j, sj) = (self.ids[j], self.skins[j]);
                        if j == i || (sj > self.skin_base && id_j < id_i) {
                            continue;
                        }
                        let cut = ri + self.rad[j] + 0.5 * (si + sj);
                        if self.domain.distance2(p, self.pos[j]) < cut * cut {
                            if id_j > id_i {
                                own(j);
                            } else {
                                other(j);
                            }
                        }
                    }
                }
            }
        }
    }
}

impl NeighbourList {
    /// A list with skin `skin_m` at rest, widened for moving particles over `skin_horizon_s`
    /// (0: a fixed skin).
    pub fn new(skin_m: f64, skin_horizon_s: f64) -> Self {
        NeighbourList {
            skin_m,
            skin_horizon_s,
            ..Default::default()
        }
    }

    pub fn n_pairs(&self) -> usize {
        self.pair_a.len()
    }

    /// Preload pair histories (from a checkpoint) to be attached at the next rebuild.
    pub fn preload_history(&mut self, id_i: &[u64], id_j: &[u64], hist: &[ContactHistory]) {
        self.carry.clear();
        for k in 0..id_i.len() {
            let (a, b) = (id_i[k], id_j[k]);
            let (lo, hi, h) = if a < b {
                (a, b, hist[k])
            } else {
                (b, a, hist[k].reversed())
            };
            self.carry.push((lo, hi, h));
        }
        self.keep_carry_by_id();
    }

    /// The id-keyed histories waiting for the next rebuild (after a removal or an import), if
    /// the list is in that state: the pair arrays are empty then, so an export must read these.
    /// May name particles removed since (they are never matched again).
    pub fn pending_history(&self) -> Option<&[(u64, u64, ContactHistory)]> {
        self.carry_preloaded.then_some(&self.carry[..])
    }

    /// After an import: make the next rebuild reproduce the list the exporting run held, built
    /// at `reference` (each particle's position when it was last listed, in the same array
    /// order). That rebuild keeps the array order (no permutation) and searches at those
    /// positions, so it lists the same pairs, and the displacement trigger counts from the same
    /// origin: the resumed run rebuilds at the same steps, into the same order, as the
    /// uninterrupted one. Array order matters beyond the DEM: the coupling sums particles into
    /// cells in it. `skin`: the per-particle skins of those listings (None: `skin_m` for all,
    /// as a list of fixed skin had); `relisted`: [`Self::relisted_since_full`] of the run.
    /// `None` drops any reference an earlier import left.
    pub fn restore_reference(
        &mut self,
        reference: Option<Vec<V3>>,
        skin: Option<Vec<f64>>,
        relisted: u64,
    ) {
        self.restored_skin = reference.as_ref().and(skin);
        self.restored_relisted = if reference.is_some() { relisted } else { 0 };
        self.restored_ref = reference;
    }

    /// Positions were edited from outside: grid the current ones at the next rebuild.
    pub fn forget_reference(&mut self) {
        self.restored_ref = None;
        self.restored_skin = None;
        self.grid = None;
    }

    /// The positions the current list was built at and the skins it was built with (for the
    /// checkpoint): a restored reference not yet used, else the last rebuild's unless the list
    /// is `stale` or awaits a rebuild; None then (the next rebuild grids the current positions).
    pub fn reference(&self, n: usize, stale: bool) -> Option<(&[V3], Option<&[f64]>)> {
        let (r, s) = match &self.restored_ref {
            Some(r) => (r, self.restored_skin.as_deref()),
            None if stale || self.carry_preloaded => return None,
            None => (&self.ref_pos, Some(&self.skin[..])),
        };
        (r.len() == n && s.is_none_or(|s| s.len() == n)).then_some((&r[..], s))
    }

    /// Key the histories of touching pairs by particle id (before array indices change, e.g. by
    /// removal); they are attached again at the next rebuild.
    pub fn stash_history(&mut self, ids: &[u64]) {
        // The arrays are about to change (a removal), so a restored reference no longer applies,
        // nor the grid of the last full rebuild.
        self.restored_ref = None;
        self.restored_skin = None;
        self.grid = None;
        if self.carry_preloaded {
            return;
        }
        self.collect_touching(ids);
        self.keep_carry_by_id();
    }

    /// The rebuild's own stash: touching pairs in list order (grouped by owner index, each group
    /// by partner id), `carry_start` by owner index, so no sort by id is needed: the arrays keep
    /// their order until the permutation, and no particle left since the list was built (a
    /// removal or an import stashes by id first).
    fn stash_by_owner(&mut self, ids: &[u64]) {
        self.restored_ref = None;
        self.restored_skin = None;
        self.collect_touching(ids);
        self.drop_pairs();
    }

    /// The touching pairs into `carry` as (id_a, id_b, history), in list order, and
    /// `carry_start` over them by owner index.
    fn collect_touching(&mut self, ids: &[u64]) {
        // Counted per owner, then written at the counted offsets, both in parallel.
        const CH: usize = 1024;
        let n = self.own_start.len().saturating_sub(1);
        let (own, touching) = (&self.own_start, &self.touching);
        self.carry_start.clear();
        self.carry_start.resize(n + 1, 0);
        self.carry_start[1..]
            .par_chunks_mut(CH)
            .enumerate()
            .for_each(|(c, counts)| {
                for (o, count) in counts.iter_mut().enumerate() {
                    let i = c * CH + o;
                    let r = own[i] as usize..own[i + 1] as usize;
                    *count = touching[r].iter().filter(|&&t| t).count() as u32;
                }
            });
        for i in 0..n {
            self.carry_start[i + 1] += self.carry_start[i];
        }
        let m = self.carry_start[n] as usize;
        fit_len(&mut self.carry, m, (0, 0, ContactHistory::default()));
        let out = SyncPtr(self.carry.as_mut_ptr());
        let (starts, pa, pb, hist) = (&self.carry_start, &self.pair_a, &self.pair_b, &self.hist);
        (0..n.div_ceil(CH)).into_par_iter().for_each(|c| {
            for i in c * CH..((c + 1) * CH).min(n) {
                let mut s = starts[i] as usize;
                for k in own[i] as usize..own[i + 1] as usize {
                    if touching[k] {
                        let (a, b) = (ids[pa[k] as usize], ids[pb[k] as usize]);
                        // SAFETY: owner i's rows starts[i]..starts[i + 1] are written only
                        // by the task holding i.
                        unsafe { *out.get().add(s) = (a, b, hist[k]) };
                        s += 1;
                    }
                }
            }
        });
    }

    /// Sort `carry` by ids, to be used as is at the next rebuild, and drop the list it came
    /// from (its indices are about to go stale).
    fn keep_carry_by_id(&mut self) {
        self.carry.sort_unstable_by_key(|x| (x.0, x.1));
        self.carry_preloaded = true;
        self.drop_pairs();
    }

    /// Drop the pairs and their owner ranges, so no stale range outlives them (the next
    /// rebuild makes new ones).
    fn drop_pairs(&mut self) {
        self.own_start.clear();
        self.pair_a.clear();
        self.pair_b.clear();
        self.hist.clear();
        self.touching.clear();
        self.reaction.clear();
        self.b_slot.clear();
    }

    /// Largest squared displacement since the last rebuild (y by minimum image), each weighted
    /// by [`Self::disp_weight`] (all 1 when it is empty): the list is good while this stays
    /// below (skin_m / 2)^2.
    pub fn max_displacement2(&self, pos: &[V3], domain: &Domain) -> f64 {
        Self::max_displacement2_from(pos, &self.ref_pos, &self.disp_weight, domain)
    }

    fn max_displacement2_from(
        pos: &[V3],
        reference: &[V3],
        weight: &[f64],
        domain: &Domain,
    ) -> f64 {
        if reference.len() != pos.len() || !(weight.is_empty() || weight.len() == pos.len()) {
            return f64::INFINITY;
        }
        pos.par_iter()
            .zip(reference.par_iter())
            .enumerate()
            .with_min_len(1024)
            .map(|(i, (p, r))| {
                let d2 = domain.distance2(*p, *r);
                if weight.is_empty() {
                    d2
                } else {
                    weight[i] * d2
                }
            })
            .reduce(|| 0.0, f64::max)
    }

    /// The weights of `skin`: (skin_m / s)^2, exactly 1 at the rest skin; none (empty) if all
    /// are 1.
    fn weights_of(skin_m: f64, skin: &[f64], out: &mut Vec<f64>) {
        out.clear();
        if skin.iter().all(|&s| s == skin_m) {
            return;
        }
        out.extend(skin.iter().map(|&s| {
            let q = skin_m / s;
            q * q
        }));
    }

    /// Rebuild: permute particles (and wall history) into cell order, build the half list
    /// (owner ranges sorted by partner id), the b-side index (sorted by owner id) and the wall
    /// reach masks, and carry tangential history over by id pair.
    pub fn rebuild(
        &mut self,
        parts: &mut Particles,
        wh: &mut WallHistory,
        walls: &[Wall],
        domain: &Domain,
    ) -> Result<(), String> {
        let n = parts.len();
        let base = self.skin_m;
        let w = domain.span_m;
        let r_max = parts.radius.iter().copied().fold(0.0, f64::max);
        // The trigger measures displacements by the minimum image, so half a skin (plus a
        // step) must stay below half the span: skins up to half the span. A pair's cutoff may
        // then pass half the span: a contact (r_i + r_j < w / 2, checked below) has one image,
        // and a wide particle's search visits every y cell once when its stencil spans them.
        let skin_cap = (SKIN_CAP * base).min(0.5 * w).max(base);
        // A reference is used only while it is one: the same particles, finite, skins of the
        // allowed range (a checkpoint from another writer may carry anything). Particles past
        // half their skin from it are the caller's to re-list next (`World::ensure_list`), as
        // the exporting run would have at this step.
        let restored_skin = self.restored_skin.take();
        let at = self.restored_ref.take().filter(|r| {
            let skin_ok = restored_skin
                .as_ref()
                .is_none_or(|s| s.len() == n && s.iter().all(|&x| x >= base && x <= skin_cap));
            r.len() == n && skin_ok && r.iter().all(|p| p.iter().all(|c| c.is_finite()))
        });
        // 1. Keep the histories of touching pairs: by id after a removal or an import, else in
        // the list's own order, found again through the permutation.
        let by_owner = !self.carry_preloaded && self.own_start.len() <= n + 1;
        if by_owner {
            self.stash_by_owner(&parts.id);
        } else {
            self.stash_history(&parts.id);
        }
        self.carry_preloaded = false;
        self.rebuilds += 1;
        if n == 0 {
            // The stash above dropped the pairs and their ranges.
            self.own_start.clear();
            self.own_start.push(0);
            self.b_start.clear();
            self.b_start.push(0);
            self.b_pairs.clear();
            self.wall_reach.clear();
            self.ref_pos.clear();
            self.skin.clear();
            self.disp_weight.clear();
            self.grid = None;
            return Ok(());
        }

        // 2. Grid over the particles' bounding box in x-z, the whole span in y.
        let (mut x_lo, mut x_hi, mut z_lo, mut z_hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let grid_pos: &[V3] = at.as_deref().unwrap_or(&parts.pos);
        for i in 0..n {
            let p = grid_pos[i];
            x_lo = x_lo.min(p[0]);
            x_hi = x_hi.max(p[0]);
            z_lo = z_lo.min(p[2]);
            z_hi = z_hi.max(p[2]);
        }
        if !(x_lo.is_finite() && x_hi.is_finite() && z_lo.is_finite() && z_hi.is_finite()) {
            return Err("neighbour rebuild: particle position not finite".into());
        }
        let cs = 2.0 * r_max + base;
        if w < 2.0 * cs {
            return Err(format!(
                "span W = {w} m is smaller than twice the neighbour cutoff {cs} m \
                 (2 r_max + skin): the minimum image would miss contacts"
            ));
        }
        let nx = ((x_hi - x_lo) / cs) as usize + 1;
        let nz = ((z_hi - z_lo) / cs) as usize + 1;
        let ny = ((w / cs) as usize).max(1);
        let n_cells = nx as u64 * ny as u64 * nz as u64;
        // Dense cell array over the bounding box when it is compact (a bed); a hash map of the
        // occupied cells when particles are spread thin (saltation over the whole domain), so
        // memory stays O(N). Both give the same particle order (by cell, then old index).
        let dense = n_cells <= 8 * n as u64 + 4096;
        let grid = CellGrid {
            x0: x_lo,
            z0: z_lo,
            inv_cs: 1.0 / cs,
            inv_csy: ny as f64 / w,
            nx,
            ny,
            nz,
        };

        // 3. Sort by cell -> permutation into cell order.
        fit_len(&mut self.cell_key, n, 0);
        self.cell_key
            .par_iter_mut()
            .zip(grid_pos.par_iter())
            .with_min_len(4096)
            .for_each(|(key, &p)| {
                let (ix, iy, iz) = grid.coords(p);
                *key = grid.index(ix, iy, iz) as u64;
            });
        self.perm.clear();
        self.perm.resize(n, 0);
        if dense {
            let n_cells = n_cells as usize;
            self.cell_start.clear();
            self.cell_start.resize(n_cells + 1, 0);
            for &c in &self.cell_key {
                self.cell_start[c as usize + 1] += 1;
            }
            for c in 0..n_cells {
                self.cell_start[c + 1] += self.cell_start[c];
            }
            // Use `counts` as the fill cursor per cell.
            self.counts.clear();
            self.counts.extend_from_slice(&self.cell_start[..n_cells]);
            for i in 0..n {
                let c = self.cell_key[i] as usize;
                self.perm[self.counts[c] as usize] = i as u32;
                self.counts[c] += 1;
            }
        } else {
            self.cell_start.clear();
            for (k, p) in self.perm.iter_mut().enumerate() {
                *p = k as u32;
            }
            let keys = &self.cell_key;
            // Unique keys: the parallel sort's order is the serial one.
            self.perm
                .par_sort_unstable_by_key(|&i| (keys[i as usize], i));
        }
        // The sparse grid's occupied cells: runs of equal keys in the new (sorted) order.
        self.cell_map.clear();
        if !dense {
            let key = |s: usize| self.cell_key[self.perm[s] as usize];
            let mut s = 0;
            while s < n {
                let k = key(s);
                let mut e = s + 1;
                while e < n && key(e) == k {
                    e += 1;
                }
                self.cell_map.insert(k, (s as u32, e as u32));
                s = e;
            }
        }
        // A restored list keeps the array order of the run it came from (its particles were
        // listed at different times, so their listing positions are not in cell order): the
        // search reads the cells through `order`. Otherwise the particles move into cell order.
        self.order.clear();
        if at.is_some() {
            self.order.extend_from_slice(&self.perm);
            for (k, p) in self.perm.iter_mut().enumerate() {
                *p = k as u32;
            }
        } else {
            parts.permute(&self.perm, &mut self.scratch);
            wh.permute(&self.perm, &mut self.scratch_wh, &mut self.scratch_wt);
        }

        // 3b. Each particle's skin, in the new order: the restored ones with a reference, else
        // from its speed now (see `skin_horizon_s`). NaN speeds get the rest skin (the blow-up
        // monitors report them).
        self.skin.clear();
        match (&at, &restored_skin) {
            (Some(_), Some(rs)) => self.skin.extend_from_slice(rs),
            (None, _) if self.skin_horizon_s > 0.0 => {
                let two_h = 2.0 * self.skin_horizon_s;
                self.skin.extend(
                    parts
                        .vel
                        .iter()
                        .map(|&v| speed_skin(v, two_h, base, skin_cap)),
                );
            }
            _ => self.skin.resize(n, base),
        }
        let s_max = self.skin.iter().copied().fold(base, f64::max);
        let any_wide = s_max > base;

        // 4. The pairs each particle owns (it has the smaller id), sorted by partner id: one
        // search pass into per-chunk buffers (kept across rebuilds), then concatenated in
        // particle order, so the list does not depend on the thread count. A wide particle
        // finds all its pairs itself; those a smaller-id particle owns are merged in after.
        let pos = at.as_deref().unwrap_or(&parts.pos);
        let (ids, rad, skins) = (&parts.id, &parts.radius, &self.skin);
        let search = PairSearch {
            pos,
            rad,
            ids,
            skins,
            grid,
            dense,
            cell_start: &self.cell_start,
            cell_map: &self.cell_map,
            domain,
            order: &self.order,
            skin_base: base,
            cell_m: cs,
            r_max,
            s_max,
        };
        let n_chunks = n.div_ceil(SEARCH_CHUNK);
        if self.chunk_pairs.len() < n_chunks {
            self.chunk_pairs.resize_with(n_chunks, Vec::new);
        }
        if self.chunk_extra.len() < n_chunks {
            self.chunk_extra.resize_with(n_chunks, Vec::new);
        }
        self.counts.clear();
        self.counts.resize(n, 0);
        self.chunk_pairs[..n_chunks]
            .par_iter_mut()
            .zip(self.chunk_extra[..n_chunks].par_iter_mut())
            .zip(self.counts.par_chunks_mut(SEARCH_CHUNK))
            .enumerate()
            .for_each(|(c, ((buf, xbuf), counts))| {
                buf.clear();
                xbuf.clear();
                for (o, count) in counts.iter_mut().enumerate() {
                    let i = c * SEARCH_CHUNK + o;
                    let s = buf.len();
                    if !any_wide {
                        search.visit::<false>(i, |j| buf.push(j as u32));
                    } else if skins[i] > base {
                        search.visit_wide(
                            i,
                            |j| buf.push(j as u32),
                            |j| xbuf.push((j as u32, i as u32)),
                        );
                    } else {
                        search.visit::<true>(i, |j| buf.push(j as u32));
                    }
                    buf[s..].sort_unstable_by_key(|&j| ids[j as usize]);
                    *count = (buf.len() - s) as u32;
                }
            });
        self.extra.clear();
        for xb in &self.chunk_extra[..n_chunks] {
            self.extra.extend_from_slice(xb);
        }
        // Unique keys (each pair once): the parallel sort's order is the serial one.
        self.extra
            .par_sort_unstable_by_key(|&(a, b)| (a, ids[b as usize]));
        self.pair_b.clear();
        if self.extra.is_empty() {
            for buf in &self.chunk_pairs[..n_chunks] {
                self.pair_b.extend_from_slice(buf);
            }
        } else {
            let mut k = 0;
            for (c, buf) in self.chunk_pairs[..n_chunks].iter().enumerate() {
                let mut off = 0;
                for i in c * SEARCH_CHUNK..((c + 1) * SEARCH_CHUNK).min(n) {
                    let (s, cnt) = (self.pair_b.len(), self.counts[i] as usize);
                    self.pair_b.extend_from_slice(&buf[off..off + cnt]);
                    off += cnt;
                    let k0 = k;
                    while k < self.extra.len() && self.extra[k].0 as usize == i {
                        self.pair_b.push(self.extra[k].1);
                        k += 1;
                    }
                    if k > k0 {
                        self.pair_b[s..].sort_unstable_by_key(|&j| ids[j as usize]);
                        self.counts[i] = (self.pair_b.len() - s) as u32;
                    }
                }
            }
        }
        self.own_start.clear();
        self.own_start.push(0);
        let mut acc: u64 = 0;
        for &c in &self.counts {
            acc += c as u64;
            self.own_start.push(acc as u32);
        }
        if acc > (u32::MAX / 2) as u64 {
            return Err(format!(
                "neighbour list of {acc} pairs exceeds the index range"
            ));
        }
        let np = acc as usize;
        fit_len(&mut self.pair_a, np, 0);
        let owners = SyncPtr(self.pair_a.as_mut_ptr());
        self.own_start[..n]
            .par_iter()
            .zip(self.counts.par_iter())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (&s, &c))| {
                // SAFETY: owner i's slots s..s + c are written only here.
                let slots = unsafe {
                    std::slice::from_raw_parts_mut(owners.get().add(s as usize), c as usize)
                };
                slots.fill(i as u32);
            });

        // 5. Attach carried history.
        zero_par(&mut self.hist, np);
        zero_par(&mut self.touching, np);
        zero_par(&mut self.reaction, np);
        if !self.carry.is_empty() {
            // Each new pair searches only its owner's few carried rows. In the rebuild's own
            // stash they are the rows of the owner's old array index, perm[a] (the same
            // particle owns the pair: the one of smaller id). A stash by id is sorted by
            // (smaller id, larger id) and indexed here by the smaller id; ids only grow (inflow
            // and removal), so past a few times N that index would cost more than it saves,
            // and every pair searches all rows.
            let carry = &self.carry;
            let max_lo = carry.last().map_or(0, |c| c.0);
            let indexed = by_owner || max_lo <= 4 * n as u64 + 1024;
            if !by_owner {
                self.carry_start.clear();
                if indexed {
                    let max_lo = max_lo as usize;
                    self.carry_start.resize(max_lo + 2, 0);
                    for c in carry {
                        self.carry_start[c.0 as usize + 1] += 1;
                    }
                    for q in 0..=max_lo {
                        self.carry_start[q + 1] += self.carry_start[q];
                    }
                }
            }
            let (starts, perm) = (&self.carry_start, &self.perm);
            let (pa, pb) = (&self.pair_a, &self.pair_b);
            self.hist
                .par_iter_mut()
                .zip(self.touching.par_iter_mut())
                .enumerate()
                .with_min_len(1024)
                .for_each(|(k, (h, t))| {
                    let (lo, hi) = (ids[pa[k] as usize], ids[pb[k] as usize]);
                    let row = if by_owner {
                        perm[pa[k] as usize] as usize
                    } else {
                        lo as usize
                    };
                    let own = if !indexed {
                        &carry[..]
                    } else if row + 1 >= starts.len() {
                        return;
                    } else {
                        &carry[starts[row] as usize..starts[row + 1] as usize]
                    };
                    if let Ok(f) = own.binary_search_by(|x| (x.0, x.1).cmp(&(lo, hi))) {
                        *h = own[f].2;
                        *t = true;
                    }
                });
        }

        // 6. The b side per particle, sorted by owner id.
        self.index_b_side(ids);

        // 7. Walls within reach until the next rebuild: a particle moves at most half its skin
        // before it, so a full skin of margin is safe; a wall touched now is always kept.
        let nw = wh.n_walls;
        let skins = &self.skin;
        self.wall_reach.clear();
        self.wall_reach.resize(n, 0);
        self.wall_reach
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, m)| {
                let mut bits = 0u64;
                for (q, wall) in walls.iter().enumerate() {
                    if q >= 64 {
                        break;
                    }
                    if wall.may_touch(pos[i], rad[i] + skins[i]) || wh.touching[i * nw + q] {
                        bits |= 1 << q;
                    }
                }
                *m = bits;
            });

        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(pos);
        Self::weights_of(base, &self.skin, &mut self.disp_weight);
        self.grid = Some(KeptGrid {
            cells: grid,
            dense,
            cell_m: cs,
            r_max,
            s_max,
        });
        self.stale.clear();
        self.stale.resize(n, false);
        self.stale_list.clear();
        self.relisted_since_full = std::mem::take(&mut self.restored_relisted);
        Ok(())
    }

    /// The b side of the pairs: per particle, the pairs where it is b, sorted by owner id,
    /// and each pair's slot in that order.
    fn index_b_side(&mut self, ids: &[u64]) {
        let n = self.own_start.len() - 1;
        let np = self.pair_b.len();
        self.b_start.clear();
        self.b_start.resize(n + 1, 0);
        for &b in &self.pair_b {
            self.b_start[b as usize + 1] += 1;
        }
        for i in 0..n {
            self.b_start[i + 1] += self.b_start[i];
        }
        fit_len(&mut self.b_pairs, np, 0);
        self.counts.clear();
        self.counts.extend_from_slice(&self.b_start[..n]);
        for (k, &b) in self.pair_b.iter().enumerate() {
            let b = b as usize;
            self.b_pairs[self.counts[b] as usize] = k as u32;
            self.counts[b] += 1;
        }
        {
            let bp = SyncPtr(self.b_pairs.as_mut_ptr());
            let starts = &self.b_start;
            let pa = &self.pair_a;
            (0..n).into_par_iter().with_min_len(256).for_each(|i| {
                let (s, e) = (starts[i] as usize, starts[i + 1] as usize);
                // SAFETY: each particle sorts only its own disjoint range.
                let slice = unsafe { std::slice::from_raw_parts_mut(bp.get().add(s), e - s) };
                slice.sort_unstable_by_key(|&k| ids[pa[k as usize] as usize]);
            });
        }
        fit_len(&mut self.b_slot, np, 0);
        let slot = SyncPtr(self.b_slot.as_mut_ptr());
        self.b_pairs
            .par_chunks(1 << 14)
            .enumerate()
            .for_each(|(c, ks)| {
                for (o, &k) in ks.iter().enumerate() {
                    // SAFETY: b_pairs is a permutation of 0..np, so each slot is written once.
                    unsafe { *slot.get().add(k as usize) = ((c << 14) + o) as u32 };
                }
            });
    }
}
