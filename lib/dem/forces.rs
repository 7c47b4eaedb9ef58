//! The force kernel, two passes over the particles in fixed chunks (docs/design.md §3):
//! 1. owner pass: each particle evaluates the pairs it owns (partners with a larger id) in
//!    partner-id order, sums their force and torque on itself, and stores the reaction on the
//!    partner in that partner's slot of the b-ordered reaction array;
//! 2. gather pass: each particle adds the reactions of the pairs where it is the partner, in
//!    owner-id order (its own contiguous run of that array), then its wall contacts in wall
//!    order, and takes the closing half kick.
//!
//! Every sum has an order fixed by ids, so no floating-point result depends on the thread count,
//! the list's build time or the array order. Each pass writes only slots its chunk owns.

use rayon::prelude::*;

use super::contact::{ContactHistory, ContactInput, ContactLaw};
use super::implicit::{DampingBlock, DampingFactor};
use super::material::{effective, MaterialTable};
use super::neighbours::{NeighbourList, Reaction, SyncPtr, WallHistory};
use super::particles::Particles;
use super::vec3::{add, cross, scale, sub, V3};
use super::walls::{Domain, Wall};

/// Particles per task: large enough that rayon's per-task cost is small against ~100 us of
/// work, small enough that two threads share a 20,000-grain bed evenly.
const CHUNK: usize = 512;

/// The deepest overlap found in one evaluation, relative to the smaller radius.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OverlapPeak {
    /// max delta / r_min over all contacts.
    pub ratio: f64,
    /// Ids of the contact (partner `u64::MAX - wall index` for a wall).
    pub id_i: u64,
    pub id_j: u64,
}

fn peak_max(a: OverlapPeak, b: OverlapPeak) -> OverlapPeak {
    // Ties broken by ids so the result is independent of the reduction order.
    if b.ratio > a.ratio || (b.ratio == a.ratio && (b.id_i, b.id_j) < (a.id_i, a.id_j)) {
        b
    } else {
        a
    }
}

/// The closing half kick of velocity Verlet, fused into the gather so that the particle arrays
/// are streamed once per step: gravity `g` [m/s^2] and half step `h` [s].
#[derive(Clone, Copy, Debug)]
pub struct FusedKick {
    pub h: f64,
    pub g: V3,
}

/// Unchecked read of `s[i]`.
///
/// SAFETY (callers): `i` comes from the neighbour list, whose indices are built from the current
/// particle arrays at each rebuild, and the list is rebuilt whenever the arrays change length
/// or order (insertion, removal, import, the cell-order permutation); `compute_forces` checks
/// that the list was built for this particle count.
#[inline(always)]
unsafe fn at<T: Copy>(s: &[T], i: usize) -> T {
    debug_assert!(i < s.len());
    *s.get_unchecked(i)
}

/// Read-only inputs shared by the chunks of both passes.
struct Kernel<'a, L: ContactLaw> {
    law: &'a L,
    id: &'a [u64],
    radius: &'a [f64],
    mass: &'a [f64],
    inv_inertia: &'a [f64],
    material: &'a [u16],
    pos: &'a [V3],
    f_ext: &'a [V3],
    walls: &'a [Wall],
    mats: &'a MaterialTable,
    domain: Domain,
    dt: f64,
}

/// Per-pair arrays written by pass 1, each slot by the task holding the pair's owner.
#[derive(Clone, Copy)]
struct PairSlots {
    hist: SyncPtr<ContactHistory>,
    touching: SyncPtr<bool>,
    reaction: SyncPtr<Reaction>,
}
unsafe impl Send for PairSlots {}
unsafe impl Sync for PairSlots {}

/// Mutable per-particle slices of one pass-2 chunk.
struct GatherChunk<'c> {
    base: usize,
    force: &'c mut [V3],
    torque: &'c mut [V3],
    /// The owner pass' partial dashpot sums, and the factored blocks written here.
    dsum: &'c [DampingBlock],
    damping: &'c mut [DampingFactor],
    vel: &'c mut [V3],
    omega: &'c mut [V3],
    ke: &'c mut [f64],
    wall_hist: &'c mut [ContactHistory],
    wall_touching: &'c mut [bool],
}

impl<L: ContactLaw> Kernel<'_, L> {
    avx2_dispatch! {
        /// Pass 1 over particles `base..base + fc.len()`: the pairs they own; their partial sums
        /// into `fc`, `tc`.
        fn owner_chunk / owner_chunk_avx2 => owner_chunk_impl(
            &self,
            base: usize,
            fc: &mut [V3],
            tc: &mut [V3],
            dc: &mut [DampingBlock],
            vel: &[V3],
            omega: &[V3],
            own: &[u32],
            pb: &[u32],
            b_slot: &[u32],
            slots: PairSlots,
        ) -> OverlapPeak;
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn owner_chunk_impl(
        &self,
        base: usize,
        fc: &mut [V3],
        tc: &mut [V3],
        dc: &mut [DampingBlock],
        vel: &[V3],
        omega: &[V3],
        own: &[u32],
        pb: &[u32],
        b_slot: &[u32],
        slots: PairSlots,
    ) -> OverlapPeak {
        let (pos, radius, mass, inv_inertia, material) = (
            self.pos,
            self.radius,
            self.mass,
            self.inv_inertia,
            self.material,
        );
        let dt = self.dt;
        let mut peak = OverlapPeak::default();
        for (l, ((fo, to), dmp)) in fc
            .iter_mut()
            .zip(tc.iter_mut())
            .zip(dc.iter_mut())
            .enumerate()
        {
            let i = base + l;
            let (xi, ri, vi, wi) = (pos[i], radius[i], vel[i], omega[i]);
            let (mi, iii, mati) = (mass[i], inv_inertia[i], material[i] as usize);
            let mut fs: V3 = [0.0; 3];
            let mut ts: V3 = [0.0; 3];
            let mut ds = DampingBlock::default();
            for k in own[i] as usize..own[i + 1] as usize {
                // SAFETY: k < np (own_start is a prefix sum ending at np); j < n (see `at`).
                // Pair slots k of particle i's range, and their reaction slots b_slot[k] (a
                // permutation of 0..np), are written only here, by the one task that holds
                // particle i.
                unsafe {
                    let j = at(pb, k) as usize;
                    let q = at(pos, j);
                    let dx = xi[0] - q[0];
                    let dy = self.domain.min_image_y(xi[1] - q[1]);
                    let dz = xi[2] - q[2];
                    let d2 = dx * dx + dy * dy + dz * dz;
                    let rj = at(radius, j);
                    let rs = ri + rj;
                    let t = &mut *slots.touching.get().add(k);
                    if d2 >= rs * rs || d2 == 0.0 {
                        // Contact ended (or never began): forget the history. Written only on
                        // change, as most listed pairs stay apart.
                        if *t {
                            *slots.hist.get().add(k) = ContactHistory::default();
                            *slots.reaction.get().add(at(b_slot, k) as usize) = Reaction::default();
                            *t = false;
                        }
                        continue;
                    }
                    let d = d2.sqrt();
                    let inv = 1.0 / d;
                    let nrm = [dx * inv, dy * inv, dz * inv];
                    let delta = rs - d;
                    let wj = at(omega, j);
                    let arm = add(scale(wi, ri), scale(wj, rj));
                    let v_rel = sub(sub(vi, at(vel, j)), cross(arm, nrm));
                    let cin = ContactInput {
                        n: nrm,
                        delta,
                        v_rel,
                        w_rel: sub(wi, wj),
                        r_i: ri,
                        r_j: rj,
                        r_star: effective(ri, rj),
                        m_star: effective(mi, at(mass, j)),
                        inv_inertia_i: iii,
                        inv_inertia_j: at(inv_inertia, j),
                        dt,
                    };
                    let pp = self.mats.pair(mati, at(material, j) as usize);
                    let o = self.law.evaluate(&cin, pp, &mut *slots.hist.get().add(k));
                    *t = true;
                    fs = add(fs, o.force_i);
                    ts = add(ts, o.torque_i);
                    ds.add(nrm, o.damping[0], o.damping[1], o.damping[2]);
                    *slots.reaction.get().add(at(b_slot, k) as usize) = Reaction {
                        force: [-o.force_i[0], -o.force_i[1], -o.force_i[2]],
                        torque: o.torque_j,
                        normal: nrm,
                        damping: [o.damping[0], o.damping[1], o.damping[3]],
                    };
                    // The exact ratio (a division) only where it may beat the current peak;
                    // the margin covers the rounding of the product, so the exact maximum
                    // (ties by ids) is found in any processing order.
                    let rmin = ri.min(rj);
                    if delta >= peak.ratio * rmin * (1.0 - 1e-9) {
                        let ratio = delta / rmin;
                        peak = peak_max(
                            peak,
                            OverlapPeak {
                                ratio,
                                id_i: self.id[i],
                                id_j: at(self.id, j),
                            },
                        );
                    }
                }
            }
            *fo = fs;
            *to = ts;
            *dmp = ds;
        }
        peak
    }

    avx2_dispatch! {
        /// Pass 2 over one chunk: reactions of the pairs where the particle is b (owner-id
        /// order), walls (index order), closing half kick.
        fn gather_chunk / gather_chunk_avx2 => gather_chunk_impl(
            &self,
            ch: GatherChunk<'_>,
            nl: &NeighbourList,
            nw: usize,
            kick: Option<FusedKick>,
            dt_implicit: f64,
        ) -> (OverlapPeak, KickSummary);
    }

    #[inline(always)]
    fn gather_chunk_impl(
        &self,
        ch: GatherChunk<'_>,
        nl: &NeighbourList,
        nw: usize,
        kick: Option<FusedKick>,
        dt_implicit: f64,
    ) -> (OverlapPeak, KickSummary) {
        let (bs, reaction, reach) = (&nl.b_start[..], &nl.reaction[..], &nl.wall_reach[..]);
        let m = ch.force.len();
        let base = ch.base;
        // Chunk-local views of equal length, so that the loop below needs no bounds checks.
        let bs = &bs[base..base + m + 1];
        let reach = &reach[base..base + m];
        let (mass, inv_inertia, f_ext) = (
            &self.mass[base..base + m],
            &self.inv_inertia[base..base + m],
            &self.f_ext[base..base + m],
        );
        let (force, torque, dsum, damping) = (
            &mut ch.force[..m],
            &mut ch.torque[..m],
            &ch.dsum[..m],
            &mut ch.damping[..m],
        );
        let radius = &self.radius[base..base + m];
        let (vel, omega, ke) = (&mut ch.vel[..m], &mut ch.omega[..m], &mut ch.ke[..m]);
        let mut peak = OverlapPeak::default();
        let mut sum = KickSummary::default();
        for l in 0..m {
            let i = base + l;
            let mut fb: V3 = [0.0; 3];
            let mut tb: V3 = [0.0; 3];
            let mut ds = dsum[l];
            // Without a branch on `touching`: a pair not in contact holds a zero reaction
            // (zeroed at the rebuild and when a contact ends), and adding +0.0 to a sum that
            // starts at +0.0 leaves its bits unchanged.
            for r in &reaction[bs[l] as usize..bs[l + 1] as usize] {
                fb = add(fb, r.force);
                tb = add(tb, r.torque);
                ds.add(
                    [-r.normal[0], -r.normal[1], -r.normal[2]],
                    r.damping[0],
                    r.damping[1],
                    r.damping[2],
                );
            }
            let mut fs = add(force[l], fb);
            let mut ts = add(torque[l], tb);
            let mut bits = reach[l];
            if bits != 0 || self.walls.len() > 64 {
                let whh = &mut ch.wall_hist[l * nw..(l + 1) * nw];
                let wht = &mut ch.wall_touching[l * nw..(l + 1) * nw];
                let (v, w) = (vel[l], omega[l]);
                // Walls in index order: the reachable ones among the first 64, then any others.
                while bits != 0 {
                    let q = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    self.wall(i, q, v, w, whh, wht, (&mut fs, &mut ts, &mut ds), &mut peak);
                }
                for q in 64..self.walls.len() {
                    self.wall(i, q, v, w, whh, wht, (&mut fs, &mut ts, &mut ds), &mut peak);
                }
            }
            force[l] = fs;
            torque[l] = ts;
            let implicit = dt_implicit > 0.0;
            if implicit {
                damping[l] = ds.factor(mass[l], inv_inertia[l], radius[l], dt_implicit);
            }
            if let Some(k) = kick {
                let (v, w) = (&mut vel[l], &mut omega[l]);
                let (mi, ii) = (mass[l], inv_inertia[l]);
                half_kick(
                    mi,
                    ii,
                    &damping[l],
                    implicit,
                    fs,
                    f_ext[l],
                    ts,
                    k.g,
                    k.h,
                    v,
                    w,
                );
                let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                let w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
                ke[l] = 0.5 * (mi * v2 + w2 / ii);
                // A non-finite speed counts as infinite (`!(v2 <= MAX)` is true for NaN too);
                // positions here are finite, as the drift removed any particle that left the
                // domain. Ties go to the lower index (as in `KickSummary::merge`).
                let s = if v2 <= f64::MAX { v2 } else { f64::INFINITY };
                if s > sum.vmax2 || sum.imax == usize::MAX {
                    sum.vmax2 = s;
                    sum.imax = i;
                }
            }
        }
        (peak, sum)
    }

    /// Contact of particle i with wall q, added to `fs`, `ts`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn wall(
        &self,
        i: usize,
        q: usize,
        v: V3,
        w: V3,
        whh: &mut [ContactHistory],
        wht: &mut [bool],
        (fs, ts, ds): (&mut V3, &mut V3, &mut DampingBlock),
        peak: &mut OverlapPeak,
    ) {
        let wall = &self.walls[q];
        let r = self.radius[i];
        let Some((nrm, delta)) = wall.contact(self.pos[i], r) else {
            if wht[q] {
                whh[q] = ContactHistory::default();
                wht[q] = false;
            }
            return;
        };
        let v_rel = sub(v, cross(scale(w, r), nrm));
        let cin = ContactInput {
            n: nrm,
            delta,
            v_rel,
            w_rel: w,
            r_i: r,
            r_j: 0.0,
            r_star: r,
            m_star: self.mass[i],
            inv_inertia_i: self.inv_inertia[i],
            inv_inertia_j: 0.0,
            dt: self.dt,
        };
        let pp = self
            .mats
            .pair(self.material[i] as usize, wall.material as usize);
        let o = self.law.evaluate(&cin, pp, &mut whh[q]);
        wht[q] = true;
        *fs = add(*fs, o.force_i);
        *ts = add(*ts, o.torque_i);
        ds.add(nrm, o.damping[0], o.damping[1], o.damping[2]);
        *peak = peak_max(
            *peak,
            OverlapPeak {
                ratio: delta / r,
                id_i: self.id[i],
                id_j: u64::MAX - q as u64,
            },
        );
    }
}

/// Evaluate all contact forces and torques into `parts.force` / `parts.torque`; with `kick`,
/// also apply the closing half kick to each particle right after its force is complete (the
/// same arithmetic as the opening kick, see [`half_kick`]) and write its kinetic energy into
/// `ke` (length N).
#[allow(clippy::too_many_arguments)]
pub fn compute_forces<L: ContactLaw>(
    law: &L,
    parts: &mut Particles,
    nl: &mut NeighbourList,
    walls: &[Wall],
    wh: &mut WallHistory,
    mats: &MaterialTable,
    domain: &Domain,
    dt: f64,
    kick: Option<FusedKick>,
    dt_implicit: f64,
    dsum: &mut [DampingBlock],
    ke: &mut [f64],
) -> (OverlapPeak, KickSummary) {
    let n = parts.len();
    if n == 0 {
        return (OverlapPeak::default(), KickSummary::default());
    }
    let np = nl.pair_b.len();
    assert!(
        nl.own_start.len() == n + 1
            && nl.b_start.len() == n + 1
            && nl.wall_reach.len() == n
            && nl.hist.len() == np
            && nl.touching.len() == np
            && nl.reaction.len() == np
            && nl.b_pairs.len() == np
            && nl.b_slot.len() == np
            && ke.len() == n
            && dsum.len() == n
            && wh.n_walls >= walls.len().max(1)
            && wh.hist.len() == n * wh.n_walls,
        "neighbour list not built for the current particles"
    );
    let Particles {
        id,
        radius,
        mass,
        inv_inertia,
        material,
        pos,
        vel,
        omega,
        force,
        torque,
        f_ext,
        damping,
        ..
    } = parts;
    let kern = Kernel {
        law,
        id,
        radius,
        mass,
        inv_inertia,
        material,
        pos,
        f_ext,
        walls,
        mats,
        domain: *domain,
        dt,
    };

    // Pass 1: owned pairs.
    let peak_pairs = {
        let (vel, omega) = (&vel[..], &omega[..]);
        let (own, pb, b_slot) = (&nl.own_start[..], &nl.pair_b[..], &nl.b_slot[..]);
        let slots = PairSlots {
            hist: SyncPtr(nl.hist.as_mut_ptr()),
            touching: SyncPtr(nl.touching.as_mut_ptr()),
            reaction: SyncPtr(nl.reaction.as_mut_ptr()),
        };
        let kern = &kern;
        force
            .par_chunks_mut(CHUNK)
            .zip(torque.par_chunks_mut(CHUNK))
            .zip(dsum.par_chunks_mut(CHUNK))
            .enumerate()
            .map(move |(c, ((fc, tc), dc))| {
                kern.owner_chunk(c * CHUNK, fc, tc, dc, vel, omega, own, pb, b_slot, slots)
            })
            .reduce(OverlapPeak::default, peak_max)
    };

    // Pass 2: reactions of the pairs where the particle is b, walls, closing kick.
    let nw = wh.n_walls;
    let nl = &*nl;
    let kern = &kern;
    let (peak_walls, summary) = force
        .par_chunks_mut(CHUNK)
        .zip(torque.par_chunks_mut(CHUNK))
        .zip(dsum.par_chunks(CHUNK))
        .zip(damping.par_chunks_mut(CHUNK))
        .zip(vel.par_chunks_mut(CHUNK))
        .zip(omega.par_chunks_mut(CHUNK))
        .zip(ke.par_chunks_mut(CHUNK))
        .zip(wh.hist.par_chunks_mut(CHUNK * nw))
        .zip(wh.touching.par_chunks_mut(CHUNK * nw))
        .enumerate()
        .map(|(c, ((((((((fc, tc), sc), dc), vc), oc), kc), hc), htc))| {
            let ch = GatherChunk {
                base: c * CHUNK,
                force: fc,
                torque: tc,
                dsum: sc,
                damping: dc,
                vel: vc,
                omega: oc,
                ke: kc,
                wall_hist: hc,
                wall_touching: htc,
            };
            kern.gather_chunk(ch, nl, nw, kick, dt_implicit)
        })
        .reduce(
            || (OverlapPeak::default(), KickSummary::default()),
            |a, b| (peak_max(a.0, b.0), KickSummary::merge(a.1, b.1)),
        );
    (peak_max(peak_pairs, peak_walls), summary)
}

/// Monitors gathered during a kick (maxima are order independent).
#[derive(Clone, Copy, Debug)]
pub struct KickSummary {
    /// Largest squared displacement since the rebuild, weighted by the list's
    /// `disp_weight` (compared with (skin_m / 2)^2).
    pub max_disp2: f64,
    pub outside: bool,
    pub vmax2: f64,
    pub imax: usize,
}

impl Default for KickSummary {
    fn default() -> Self {
        KickSummary {
            max_disp2: 0.0,
            outside: false,
            vmax2: 0.0,
            imax: usize::MAX,
        }
    }
}

impl KickSummary {
    pub fn merge(a: KickSummary, b: KickSummary) -> KickSummary {
        let (vmax2, imax) = if b.vmax2 > a.vmax2 || (b.vmax2 == a.vmax2 && b.imax < a.imax) {
            (b.vmax2, b.imax)
        } else {
            (a.vmax2, a.imax)
        };
        KickSummary {
            max_disp2: a.max_disp2.max(b.max_disp2),
            outside: a.outside || b.outside,
            vmax2,
            imax,
        }
    }
}

/// A half kick v += h a, w += h T/I with a = (F + F_ext)/m + g, Eq. (9)-(10); with `implicit`
/// the particle's own velocity and spin in its dashpots are taken at the end of the step
/// through its factored block (`dem::implicit`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn half_kick(
    m: f64,
    ii: f64,
    damping: &DampingFactor,
    implicit: bool,
    f: V3,
    fe: V3,
    t: V3,
    g: V3,
    h: f64,
    v: &mut V3,
    w: &mut V3,
) {
    if !implicit {
        let im = 1.0 / m;
        for c in 0..3 {
            v[c] += h * ((f[c] + fe[c]) * im + g[c]);
            w[c] += h * t[c] * ii;
        }
    } else {
        let ft = [
            f[0] + fe[0] + m * g[0],
            f[1] + fe[1] + m * g[1],
            f[2] + fe[2] + m * g[2],
        ];
        let (dv, dw) = damping.kick(h, ft, t);
        for c in 0..3 {
            v[c] += dv[c];
            w[c] += dw[c];
        }
    }
}
