//! The DEM part of the schema: `/particles`, `/contacts`, `/rng` (stream "dem") and `/dem`
//! (integrator bookkeeping), written from and read into a plain [`DemState`].

use super::io::*;
use super::{CheckpointError, CheckpointReader, CheckpointWriter, Result};
use crate::dem::blowup::KeMonitor;
use crate::dem::implicit::DampingFactor;
use crate::dem::{DemState, PairContacts, Particles, RngState, WallContacts};

pub fn save_dem(w: &CheckpointWriter, s: &DemState) -> Result<()> {
    (|| -> hdf5::Result<()> {
        let p = &s.particles;
        let g = w.root().create_group("particles")?;
        write_attr_u64(&g, "count", p.len() as u64)?;
        write_attr_u64(&g, "next_id", p.next_id)?;
        write_u64(&g, "id", &p.id, "1")?;
        write_f64(&g, "radius", &p.radius, "m")?;
        write_f64(&g, "mass", &p.mass, "kg")?;
        write_f64(&g, "inv_inertia", &p.inv_inertia, "1/(kg m^2)")?;
        write_u16(&g, "material", &p.material, "index into the material table")?;
        write_v3(&g, "position", &p.pos, "m")?;
        write_v3(&g, "velocity", &p.vel, "m/s")?;
        write_v3(&g, "angular_velocity", &p.omega, "rad/s")?;
        write_v3(
            &g,
            "force",
            &p.force,
            "N (contact force of the current state)",
        )?;
        write_v3(
            &g,
            "torque",
            &p.torque,
            "N m (contact torque of the current state)",
        )?;
        write_v3(
            &g,
            "external_force",
            &p.f_ext,
            "N (drag, pressure gradient, buoyancy)",
        )?;
        let flat: Vec<f64> = p
            .damping
            .iter()
            .flat_map(|d| d.a22_inv.into_iter().chain(d.schur_inv).chain(d.c))
            .collect();
        write_f64(
            &g,
            "damping_factor",
            &flat,
            "15 per particle: the implicit dashpot block's inverse rotational part [1/(kg m^2)] \
             and inverse Schur complement [1/kg] packed (xx yy zz xy xz yz), and dt r sum c_t n \
             [kg m] (the next half kick's, dem::implicit)",
        )?;

        let c = w.root().create_group("contacts")?;
        let pc = &s.pair_contacts;
        write_u64(&c, "pair_id_i", &pc.id_i, "particle id (smaller)")?;
        write_u64(&c, "pair_id_j", &pc.id_j, "particle id (larger)")?;
        write_v3(
            &c,
            "pair_tangential",
            &pc.disp,
            "m (tangential displacement of i relative to j)",
        )?;
        let wc = &s.wall_contacts;
        write_u64(&c, "wall_particle_id", &wc.id, "particle id")?;
        write_u32(&c, "wall_index", &wc.wall, "index of the wall")?;
        write_v3(&c, "wall_tangential", &wc.disp, "m")?;
        write_v3(
            &c,
            "pair_rolling",
            &pc.rolling,
            "N (rolling spring force h of i, torque R_i h; zero without a rolling spring)",
        )?;
        write_v3(
            &c,
            "wall_rolling",
            &wc.rolling,
            "N (rolling spring force h of the particle, torque R h)",
        )?;

        let r = match w.root().group("rng") {
            Ok(g) => g,
            Err(_) => w.root().create_group("rng")?,
        };
        let d = r.create_group("dem")?;
        write_u8(&d, "seed", &s.rng.seed, "ChaCha8 key bytes")?;
        write_attr_u64(&d, "stream", s.rng.stream)?;
        write_attr_u64(&d, "word_pos_hi", (s.rng.word_pos >> 64) as u64)?;
        write_attr_u64(&d, "word_pos_lo", s.rng.word_pos as u64)?;

        let m = w.root().create_group("dem")?;
        write_attr_u64(&m, "step", s.step)?;
        write_attr_f64(&m, "time_s", s.time_s)?;
        write_attr_u64(&m, "removed", s.removed)?;
        write_attr_u64(&m, "forces_valid", s.forces_valid as u64)?;
        let k = &s.ke_monitor;
        write_attr_f64(&m, "ke_window_sum_j", k.window_sum_j)?;
        write_attr_u64(&m, "ke_window_steps", k.window_steps)?;
        write_attr_f64(&m, "ke_previous_mean_j", k.previous_mean_j)?;
        write_attr_f64(&m, "ke_last_j", k.last_ke_j)?;
        if let Some(r) = &s.neighbour_reference {
            write_v3(
                &m,
                "neighbour_reference_position",
                r,
                "m (positions at the last neighbour-list rebuild, in particle order; optional)",
            )?;
            if let Some(sk) = &s.neighbour_reference_skin {
                write_f64(
                    &m,
                    "neighbour_reference_skin",
                    sk,
                    "m (per-particle Verlet skin of that rebuild; optional, default the scene's)",
                )?;
            }
            if s.neighbour_relisted > 0 {
                write_attr_u64(&m, "neighbour_relisted", s.neighbour_relisted)?;
            }
        }
        Ok(())
    })()
    .map_err(|e| w.err(e))
}

pub fn restore_dem(r: &CheckpointReader) -> Result<DemState> {
    let g = r.group("particles")?;
    let c = r.group("contacts")?;
    let d = r
        .group("rng/dem")
        .map_err(|_| r.missing("/rng/dem", "no DEM generator state"))?;
    let m = r.group("dem")?;
    let st = (|| -> hdf5::Result<DemState> {
        let particles = Particles {
            id: read_u64(&g, "id")?,
            radius: read_f64(&g, "radius")?,
            mass: read_f64(&g, "mass")?,
            inv_inertia: read_f64(&g, "inv_inertia")?,
            material: read_u16(&g, "material")?,
            pos: read_v3(&g, "position")?,
            vel: read_v3(&g, "velocity")?,
            omega: read_v3(&g, "angular_velocity")?,
            force: read_v3(&g, "force")?,
            torque: read_v3(&g, "torque")?,
            f_ext: read_v3(&g, "external_force")?,
            damping: Vec::new(),
            next_id: read_attr_u64(&g, "next_id")?,
        };
        if let Ok(n) = read_attr_u64(&g, "count") {
            if n as usize != particles.id.len() {
                return Err(format!(
                    "/particles attribute count = {n}, but its arrays hold {} rows",
                    particles.id.len()
                )
                .as_str()
                .into());
            }
        }
        // Files written before the point-implicit damping hold none: the first half kick then
        // sees no dashpots (the explicit scheme's kick).
        let mut particles = particles;
        let has_factor = g.link_exists("damping_factor");
        particles.damping = match read_f64(&g, "damping_factor") {
            Ok(f) if f.len() == 15 * particles.id.len() => f
                .chunks_exact(15)
                .map(|c| DampingFactor {
                    a22_inv: c[0..6].try_into().expect("6"),
                    schur_inv: c[6..12].try_into().expect("6"),
                    c: c[12..15].try_into().expect("3"),
                })
                .collect(),
            Ok(f) => {
                return Err(format!(
                    "particles/damping_factor has {} values, 15 per particle expected",
                    f.len()
                )
                .as_str()
                .into())
            }
            Err(e) if has_factor => return Err(e),
            Err(_) => particles
                .mass
                .iter()
                .zip(&particles.inv_inertia)
                .map(|(&m, &ii)| DampingFactor::free(m, ii))
                .collect(),
        };
        let seed_v = read_u8(&d, "seed")?;
        let seed: [u8; 32] = seed_v
            .as_slice()
            .try_into()
            .map_err(|_| hdf5::Error::from("rng/dem/seed must hold 32 bytes"))?;
        let word_pos = ((read_attr_u64(&d, "word_pos_hi")? as u128) << 64)
            | read_attr_u64(&d, "word_pos_lo")? as u128;
        let pair_disp = read_v3(&c, "pair_tangential")?;
        let wall_disp = read_v3(&c, "wall_tangential")?;
        Ok(DemState {
            particles,
            pair_contacts: PairContacts {
                id_i: read_u64(&c, "pair_id_i")?,
                id_j: read_u64(&c, "pair_id_j")?,
                rolling: read_rolling(&c, "pair_rolling", pair_disp.len())?,
                disp: pair_disp,
            },
            wall_contacts: WallContacts {
                id: read_u64(&c, "wall_particle_id")?,
                wall: read_u32(&c, "wall_index")?,
                rolling: read_rolling(&c, "wall_rolling", wall_disp.len())?,
                disp: wall_disp,
            },
            rng: RngState {
                seed,
                stream: read_attr_u64(&d, "stream")?,
                word_pos,
            },
            step: read_attr_u64(&m, "step")?,
            time_s: read_attr_f64(&m, "time_s")?,
            removed: read_attr_u64(&m, "removed")?,
            forces_valid: read_attr_u64(&m, "forces_valid")? != 0,
            ke_monitor: KeMonitor {
                window_sum_j: read_attr_f64(&m, "ke_window_sum_j")?,
                window_steps: read_attr_u64(&m, "ke_window_steps")?,
                previous_mean_j: read_attr_f64(&m, "ke_previous_mean_j")?,
                last_ke_j: read_attr_f64(&m, "ke_last_j")?,
            },
            // Optional: without it the resumed run rebuilds at its current positions (same
            // physics, round-off differences in the coupling's sums over particles).
            neighbour_reference: if m.link_exists("neighbour_reference_position") {
                Some(read_v3(&m, "neighbour_reference_position")?)
            } else {
                None
            },
            neighbour_reference_skin: if m.link_exists("neighbour_reference_skin") {
                Some(read_f64(&m, "neighbour_reference_skin")?)
            } else {
                None
            },
            // Optional: absent in checkpoints from before partial rebuilds, and when 0.
            neighbour_relisted: if m.attr("neighbour_relisted").is_ok() {
                read_attr_u64(&m, "neighbour_relisted")?
            } else {
                0
            },
        })
    })()
    .map_err(|e| CheckpointError::Missing {
        file: r.path.clone(),
        item: "DEM state".into(),
        reason: e.to_string(),
    })?;
    Ok(st)
}

/// A contact group's rolling torques; absent in checkpoints written before the rolling spring
/// existed, whose laws carried none: zeros then.
fn read_rolling(c: &hdf5::Group, name: &str, rows: usize) -> hdf5::Result<Vec<[f64; 3]>> {
    if c.link_exists(name) {
        read_v3(c, name)
    } else {
        Ok(vec![[0.0; 3]; rows])
    }
}
