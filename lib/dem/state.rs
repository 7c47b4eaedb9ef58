//! Export and import of the complete DEM state as plain arrays (for the HDF5 checkpoint,
//! docs/design.md §5): particles (including the contact forces the next half-kick uses), pair and wall
//! contact history keyed by ids, RNG, clock, removed count and the blow-up monitor.
//! Contract: run 2N == run N, export, import, run N, bit for bit, on any thread count.

use super::blowup::KeMonitor;
use super::contact::ContactHistory;
use super::integrator::World;
use super::neighbours::WallHistory;
use super::particles::Particles;
use super::rng::RngState;
use super::vec3::V3;

/// Tangential history of particle-particle contacts: one row per touching pair.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairContacts {
    /// Smaller id of the pair.
    pub id_i: Vec<u64>,
    /// Larger id.
    pub id_j: Vec<u64>,
    /// Tangential displacement of i relative to j [m].
    pub disp: Vec<V3>,
    /// Rolling spring force h of i [N], its torque R_i h (zero unless the rolling law has a spring).
    pub rolling: Vec<V3>,
}

/// Tangential history of particle-wall contacts: one row per touching (particle, wall).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallContacts {
    pub id: Vec<u64>,
    /// Index into `World::walls`.
    pub wall: Vec<u32>,
    /// Tangential displacement [m].
    pub disp: Vec<V3>,
    /// Rolling spring force h of the particle [N], its torque R h.
    pub rolling: Vec<V3>,
}

/// The complete restartable state.
#[derive(Clone, Debug, PartialEq)]
pub struct DemState {
    pub particles: Particles,
    pub pair_contacts: PairContacts,
    pub wall_contacts: WallContacts,
    pub rng: RngState,
    pub step: u64,
    pub time_s: f64,
    pub removed: u64,
    /// `particles.force/torque` are the forces of the current state (false before the first
    /// force evaluation).
    pub forces_valid: bool,
    pub ke_monitor: KeMonitor,
    /// Positions at the neighbour list's last rebuild, in array order (None if a rebuild is due
    /// anyway). With it an import resumes the rebuild schedule and array order exactly.
    pub neighbour_reference: Option<Vec<V3>>,
    /// The per-particle skins of that rebuild [m] (None: the configured skin for all).
    pub neighbour_reference_skin: Option<Vec<f64>>,
    /// Re-listings by partial rebuilds since the last full one (sets when the next full rebuild
    /// comes; 0 in checkpoints from before partial rebuilds).
    pub neighbour_relisted: u64,
}

impl World {
    /// Export the full state.
    pub fn export_state(&self) -> DemState {
        let mut pc = PairContacts::default();
        if let Some(pending) = self.nl.pending_history() {
            // Between a removal (or an import) and the next rebuild the histories live keyed by
            // id; without this an export there (the settle stage checkpoints right after
            // dropping fallen grains) would lose every pair's tangential spring.
            let present: std::collections::HashSet<u64> =
                self.particles.id.iter().copied().collect();
            for &(a, b, h) in pending {
                if present.contains(&a) && present.contains(&b) {
                    pc.id_i.push(a);
                    pc.id_j.push(b);
                    pc.disp.push(h.tangential);
                    pc.rolling.push(h.rolling);
                }
            }
        } else {
            for k in 0..self.nl.n_pairs() {
                if self.nl.touching[k] {
                    pc.id_i.push(self.particles.id[self.nl.pair_a[k] as usize]);
                    pc.id_j.push(self.particles.id[self.nl.pair_b[k] as usize]);
                    pc.disp.push(self.nl.hist[k].tangential);
                    pc.rolling.push(self.nl.hist[k].rolling);
                }
            }
        }
        let mut wc = WallContacts::default();
        let nw = self.wall_hist.n_walls;
        for i in 0..self.particles.len() {
            for q in 0..self.walls.len() {
                if self.wall_hist.touching[i * nw + q] {
                    wc.id.push(self.particles.id[i]);
                    wc.wall.push(q as u32);
                    wc.disp.push(self.wall_hist.hist[i * nw + q].tangential);
                    wc.rolling.push(self.wall_hist.hist[i * nw + q].rolling);
                }
            }
        }
        let reference = self.nl.reference(self.particles.len(), self.needs_rebuild);
        DemState {
            particles: self.particles.clone(),
            pair_contacts: pc,
            wall_contacts: wc,
            rng: self.rng.export(),
            step: self.step,
            time_s: self.time_s,
            removed: self.removed,
            forces_valid: self.forces_valid,
            ke_monitor: self.ke,
            neighbour_reference: reference.map(|(r, _)| r.to_vec()),
            neighbour_reference_skin: reference.and_then(|(_, s)| s).map(<[f64]>::to_vec),
            neighbour_relisted: self.nl.relisted_since_full,
        }
    }

    /// Replace the state of this world (built with the same configuration, materials and walls)
    /// by an exported one. Errors name the inconsistent array.
    pub fn import_state(&mut self, s: &DemState) -> Result<(), String> {
        let p = &s.particles;
        let n = p.id.len();
        let lens = [
            ("radius", p.radius.len()),
            ("mass", p.mass.len()),
            ("inv_inertia", p.inv_inertia.len()),
            ("material", p.material.len()),
            ("position", p.pos.len()),
            ("velocity", p.vel.len()),
            ("angular velocity", p.omega.len()),
            ("force", p.force.len()),
            ("torque", p.torque.len()),
            ("external force", p.f_ext.len()),
            ("damping", p.damping.len()),
        ];
        for (name, l) in lens {
            if l != n {
                return Err(format!(
                    "particle array '{name}' has {l} rows, ids have {n}"
                ));
            }
        }
        // A centre outside the domain box is no state the stages write (a leaving grain is
        // removed in the step it leaves): the file is damaged or of another domain.
        let d = &self.config.domain;
        let w = d.span_m;
        if let Some((k, x)) =
            p.pos.iter().enumerate().find(|(_, x)| {
                !(d.contains(**x) && x[1] >= -w && x[1] <= 2.0 * w && x[1].is_finite())
            })
        {
            return Err(format!(
                "particle id {} lies at ({:.6}, {:.6}, {:.6}) m, outside the domain \
                 x [{}, {}] m, y [0, {w}) m, z [{}, {}] m",
                p.id[k], x[0], x[1], x[2], d.x_min, d.x_max, d.z_min, d.z_max
            ));
        }
        if let Some(&m) = p
            .material
            .iter()
            .find(|&&m| m as usize >= self.materials.len())
        {
            return Err(format!("particle material index {m} out of range"));
        }
        let max_id = p.id.iter().copied().max();
        if let Some(mx) = max_id {
            if p.next_id <= mx {
                return Err(format!(
                    "next_id {} is not above the largest id {mx}",
                    p.next_id
                ));
            }
        }
        let pc = &s.pair_contacts;
        if pc.id_j.len() != pc.id_i.len()
            || pc.disp.len() != pc.id_i.len()
            || pc.rolling.len() != pc.id_i.len()
        {
            return Err("pair contact arrays differ in length".into());
        }
        let wc = &s.wall_contacts;
        if wc.wall.len() != wc.id.len()
            || wc.disp.len() != wc.id.len()
            || wc.rolling.len() != wc.id.len()
        {
            return Err("wall contact arrays differ in length".into());
        }
        let nw = self.walls.len().max(1);
        let mut wh = WallHistory::new(nw, n);
        let index: std::collections::HashMap<u64, usize> =
            p.id.iter().enumerate().map(|(i, &id)| (id, i)).collect();
        if index.len() != n {
            return Err("particle ids are not unique".into());
        }
        for k in 0..wc.id.len() {
            let i = *index
                .get(&wc.id[k])
                .ok_or_else(|| format!("wall contact of unknown particle id {}", wc.id[k]))?;
            let q = wc.wall[k] as usize;
            if q >= self.walls.len() {
                return Err(format!(
                    "wall contact with wall {q}, the scene has {}",
                    self.walls.len()
                ));
            }
            wh.hist[i * nw + q] = ContactHistory {
                tangential: wc.disp[k],
                rolling: wc.rolling[k],
            };
            wh.touching[i * nw + q] = true;
        }
        for k in 0..pc.id_i.len() {
            if !index.contains_key(&pc.id_i[k]) || !index.contains_key(&pc.id_j[k]) {
                return Err(format!(
                    "pair contact ({}, {}) names an unknown particle",
                    pc.id_i[k], pc.id_j[k]
                ));
            }
        }
        if let Some(r) = &s.neighbour_reference {
            if r.len() != n {
                return Err(format!(
                    "neighbour reference positions have {} rows, ids have {n}",
                    r.len()
                ));
            }
        }
        if let Some(sk) = &s.neighbour_reference_skin {
            if s.neighbour_reference.is_none() {
                return Err("neighbour reference skins given without reference positions".into());
            }
            if sk.len() != n {
                return Err(format!(
                    "neighbour reference skins have {} rows, ids have {n}",
                    sk.len()
                ));
            }
        }
        // Checked in full: only now is the world's state replaced.
        self.particles = p.clone();
        self.wall_hist = wh;
        let hist: Vec<ContactHistory> = pc
            .disp
            .iter()
            .zip(&pc.rolling)
            .map(|(&tangential, &rolling)| ContactHistory {
                tangential,
                rolling,
            })
            .collect();
        self.nl.preload_history(&pc.id_i, &pc.id_j, &hist);
        self.nl.restore_reference(
            s.neighbour_reference.clone(),
            s.neighbour_reference_skin.clone(),
            s.neighbour_relisted,
        );
        self.rng = super::rng::DemRng::import(&s.rng);
        self.step = s.step;
        self.time_s = s.time_s;
        self.removed = s.removed;
        self.forces_valid = s.forces_valid;
        self.needs_rebuild = true;
        self.ke = s.ke_monitor;
        Ok(())
    }
}
