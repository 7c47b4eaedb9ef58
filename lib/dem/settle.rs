//! Filling a region with particles and settling it under gravity (the initial snow layer of
//! Sect. 3.3, Fig. 6(b)), with bed diagnostics.

use rand::Rng;

use super::blowup::{kinetic_energy, BlowupError};
use super::integrator::World;
use super::particles::{DiameterDistribution, Particles};

/// An axis-aligned fill region in x-z (the whole span in y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FillRegion {
    pub x0_m: f64,
    pub x1_m: f64,
    /// Bottom of the region (e.g. the lower roof's height) [m].
    pub z0_m: f64,
    /// Top limit of the region [m]; filling fails if the lattice would need to go higher.
    pub z1_m: f64,
}

/// What to put into the region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FillSpec {
    pub region: FillRegion,
    pub n_particles: usize,
    pub diameters: DiameterDistribution,
    pub material: u16,
    /// Lattice spacing as a multiple of the largest diameter (> 1; default 1.05).
    pub spacing_factor: f64,
    /// Uniform jitter of each particle inside its lattice cell, as a fraction of the free gap
    /// (0..1; default 0.9). Placement never overlaps.
    pub jitter: f64,
}

/// Number of particles whose volume fills `length x span x depth` at `solid_fraction`, with the
/// mean sphere volume of the distribution, E[d^3] = mu^3 + 3 mu sigma^2 (truncation ignored,
/// a 1e-6 relative effect here). Case 1: 2.7 m x 11 mm x 0.1 m at 0.6 gives about 126,000.
pub fn particles_for_depth(
    length_m: f64,
    span_m: f64,
    depth_m: f64,
    solid_fraction: f64,
    d: &DiameterDistribution,
) -> usize {
    let ed3 = d.mean_m.powi(3) + 3.0 * d.mean_m * d.std_m * d.std_m;
    let vp = std::f64::consts::PI / 6.0 * ed3;
    (solid_fraction * length_m * span_m * depth_m / vp).round() as usize
}

/// Place `spec.n_particles` on a jittered lattice filling the region layer by layer from the
/// bottom, using the world's RNG (diameters, then jitter, per particle). Returns the height of
/// the top of the last layer [m].
pub fn fill_lattice(world: &mut World, spec: &FillSpec) -> Result<f64, String> {
    let r = spec.region;
    let dmax = spec.diameters.max_m();
    if !(spec.spacing_factor > 1.0) {
        return Err(format!(
            "spacing factor {} must be > 1",
            spec.spacing_factor
        ));
    }
    if !(0.0..1.0).contains(&spec.jitter) {
        return Err(format!("jitter {} must be in [0, 1)", spec.jitter));
    }
    let s = dmax * spec.spacing_factor;
    let w = world.config.domain.span_m;
    let nx = ((r.x1_m - r.x0_m) / s) as usize;
    let ny = ((w / s) as usize).max(1);
    if nx == 0 {
        return Err(format!(
            "fill region x in [{}, {}] m is narrower than one lattice spacing {s} m",
            r.x0_m, r.x1_m
        ));
    }
    let sx = (r.x1_m - r.x0_m) / nx as f64;
    let sy = w / ny as f64;
    let per_layer = nx * ny;
    let layers = spec.n_particles.div_ceil(per_layer);
    let top = r.z0_m + layers as f64 * s;
    if top > r.z1_m {
        return Err(format!(
            "{} particles need {layers} lattice layers of {s:.4e} m up to z = {top:.4} m, above \
             the fill region's top {:.4} m",
            spec.n_particles, r.z1_m
        ));
    }
    for k in 0..spec.n_particles {
        let layer = k / per_layer;
        let rem = k % per_layer;
        let ix = rem / ny;
        let iy = rem % ny;
        let d = spec.diameters.sample(&mut world.rng);
        let rad = 0.5 * d;
        // Free half-gap of this particle in its cell, per direction.
        let gx = 0.5 * (sx - d) * spec.jitter;
        let gy = 0.5 * (sy - d) * spec.jitter;
        let gz = 0.5 * (s - d) * spec.jitter;
        let rng = &mut world.rng.rng;
        let jx = gx * (2.0 * rng.random::<f64>() - 1.0);
        let jy = gy * (2.0 * rng.random::<f64>() - 1.0);
        let jz = gz * (2.0 * rng.random::<f64>() - 1.0);
        let pos = [
            r.x0_m + (ix as f64 + 0.5) * sx + jx,
            (iy as f64 + 0.5) * sy + jy,
            r.z0_m + (layer as f64 + 0.5) * s + jz,
        ];
        world.add_particle(pos, rad, spec.material)?;
    }
    Ok(top)
}

/// When to stop settling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleCriteria {
    /// Stop once the mean kinetic energy per particle is below this [J] ...
    pub ke_per_particle_j: f64,
    /// ... but not before this many steps (the bed must have fallen first) ...
    pub min_steps: u64,
    /// ... and give up after this many.
    pub max_steps: u64,
    /// Check interval [steps].
    pub check_every: u64,
}

/// Result of a settling run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SettleReport {
    pub steps: u64,
    pub converged: bool,
    pub ke_per_particle_j: f64,
}

/// Step until the kinetic-energy criterion holds (or `max_steps`). `on_check` is called at each
/// check with (steps so far, KE per particle) — for progress bars and checkpoints.
pub fn settle(
    world: &mut World,
    c: &SettleCriteria,
    mut on_check: impl FnMut(&World, u64, f64),
) -> Result<SettleReport, BlowupError> {
    let every = c.check_every.max(1);
    let mut steps = 0;
    let mut ke = f64::INFINITY;
    while steps < c.max_steps {
        world.step()?;
        steps += 1;
        if steps % every == 0 {
            let (kt, kr) = kinetic_energy(&world.particles);
            ke = (kt + kr) / world.particles.len().max(1) as f64;
            on_check(world, steps, ke);
            if steps >= c.min_steps && ke < c.ke_per_particle_j {
                return Ok(SettleReport {
                    steps,
                    converged: true,
                    ke_per_particle_j: ke,
                });
            }
        }
    }
    Ok(SettleReport {
        steps,
        converged: false,
        ke_per_particle_j: ke,
    })
}

/// Diagnostics of a bed resting on [x0, x1] above z_base.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BedDiagnostics {
    pub n_particles: usize,
    /// Mean over x bins (5 mean diameters wide) of the highest particle top, above z_base [m].
    pub surface_mean_m: f64,
    /// Highest particle top above z_base [m].
    pub surface_max_m: f64,
    /// Particle volume / (length x span x surface_mean).
    pub solid_fraction_bulk: f64,
    /// Solid fraction of the core (2 diameters in from the sides and the floor, 3 below the
    /// mean surface), counting spheres by centre.
    pub solid_fraction_core: f64,
    /// Mean contacts per particle (particle-particle counted at both ends, plus walls).
    pub coordination: f64,
    /// Mean kinetic energy per particle, translational + rotational [J].
    pub ke_per_particle_j: f64,
    /// Root-mean-square speed [m/s].
    pub rms_speed_m_s: f64,
}

/// Compute [`BedDiagnostics`] for the particles whose centre lies in [x0, x1].
pub fn bed_diagnostics(world: &World, x0_m: f64, x1_m: f64, z_base_m: f64) -> BedDiagnostics {
    let p = &world.particles;
    let n_all = p.len();
    let mut dsum = 0.0;
    let mut n = 0usize;
    for i in 0..n_all {
        if p.pos[i][0] >= x0_m && p.pos[i][0] <= x1_m {
            dsum += 2.0 * p.radius[i];
            n += 1;
        }
    }
    if n == 0 {
        return BedDiagnostics::default();
    }
    let dmean = dsum / n as f64;
    let bin = 5.0 * dmean;
    let nb = (((x1_m - x0_m) / bin) as usize).max(1);
    let bw = (x1_m - x0_m) / nb as f64;
    let mut top = vec![f64::NEG_INFINITY; nb];
    let mut vol = 0.0;
    let mut smax = f64::NEG_INFINITY;
    let mut v2 = 0.0;
    for i in 0..n_all {
        let x = p.pos[i];
        if x[0] < x0_m || x[0] > x1_m {
            continue;
        }
        let b = (((x[0] - x0_m) / bw) as usize).min(nb - 1);
        let t = x[2] + p.radius[i] - z_base_m;
        top[b] = top[b].max(t);
        smax = smax.max(t);
        vol += 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3);
        v2 += p.vel[i].iter().map(|v| v * v).sum::<f64>();
    }
    let filled: Vec<f64> = top.into_iter().filter(|t| t.is_finite()).collect();
    let surface = filled.iter().sum::<f64>() / filled.len() as f64;
    let w = world.config.domain.span_m;
    let bulk = vol / ((x1_m - x0_m) * w * surface);
    let (cx0, cx1) = (x0_m + 2.0 * dmean, x1_m - 2.0 * dmean);
    let (cz0, cz1) = (z_base_m + 2.0 * dmean, z_base_m + surface - 3.0 * dmean);
    let core = if cx1 > cx0 && cz1 > cz0 {
        let mut v = 0.0;
        for i in 0..n_all {
            let x = p.pos[i];
            if x[0] >= cx0 && x[0] < cx1 && x[2] >= cz0 && x[2] < cz1 {
                v += 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3);
            }
        }
        v / ((cx1 - cx0) * (cz1 - cz0) * w)
    } else {
        f64::NAN
    };
    let z = world.coordination();
    let mut zsum = 0u64;
    for i in 0..n_all {
        if p.pos[i][0] >= x0_m && p.pos[i][0] <= x1_m {
            zsum += z[i] as u64;
        }
    }
    let (kt, kr) = kinetic_energy(p);
    BedDiagnostics {
        n_particles: n,
        surface_mean_m: surface,
        surface_max_m: smax,
        solid_fraction_bulk: bulk,
        solid_fraction_core: core,
        coordination: zsum as f64 / n as f64,
        ke_per_particle_j: (kt + kr) / n_all as f64,
        rms_speed_m_s: (v2 / n as f64).sqrt(),
    }
}

/// Mean kinetic energy (translation + rotation) per grain over the snow-covered roofs, each
/// (x0, x1, z_roof) [J]. Grains past their edges are excluded: at the open windward edge the bed's face crumbles and grains keep
/// dropping off for a long time, at about 0.8 m/s as they leave. On the Case 1 roof 1,000 such
/// grains held 97 % of the bed's kinetic energy at 0.37 s while the mean over the roof had fallen
/// to 2.7e-11 J, so a mean over every grain would not reach the threshold for seconds more.
pub fn roof_kinetic_energy(p: &Particles, roofs: &[(f64, f64, f64)]) -> f64 {
    let ((kt, kr), n) = super::blowup::kinetic_energy_where(p, |i| {
        let x = p.pos[i];
        roofs
            .iter()
            .any(|&(x0, x1, z_roof)| x[0] >= x0 && x[0] <= x1 && x[2] > z_roof)
    });
    (kt + kr) / n.max(1) as f64
}

/// A test scene used by the tests and benchmarks: snow grains of the paper (Table 1, Sect.
/// 3.1) filled into a box of inner width `width_m` (concrete ground and side walls) in a slab of
/// span `span_m`, with time step `dt_fraction` x T_R (T_R at the mean radius, 8.32e-5 s).
/// Returns the world (not yet settled).
pub fn boxed_bed(
    n_particles: usize,
    width_m: f64,
    span_m: f64,
    dt_fraction: f64,
    contact: super::contact::ContactModelSpec,
    seed: u64,
) -> Result<World, String> {
    use super::blowup::BlowupLimits;
    use super::integrator::{rayleigh_time_step, DemConfig};
    use super::material::{Material, MaterialTable};
    use super::rng::DemRng;
    use super::walls::{Domain, Wall, WallShape};
    let snow = Material::snow_zhao2016();
    let d = DiameterDistribution::zhao2016();
    let t_r = rayleigh_time_step(
        0.5 * d.mean_m,
        snow.density_kg_m3,
        snow.shear_modulus_pa(),
        snow.poisson_ratio,
    );
    let height = 1.0;
    let cfg = DemConfig {
        dt_s: dt_fraction * t_r,
        gravity_m_s2: [0.0, 0.0, -9.81],
        domain: Domain {
            x_min: -0.2,
            x_max: width_m + 0.2,
            z_min: -0.1,
            z_max: height + 0.5,
            span_m,
        },
        skin_m: 0.1 * d.mean_m,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact,
        blowup: BlowupLimits::default(),
        // The stages' default scheme; benches compare the explicit one by editing the config.
        implicit_damping: true,
    };
    let walls = vec![
        Wall {
            shape: WallShape::PlaneZ { z_m: 0.0 },
            material: 1,
        },
        Wall {
            shape: WallShape::BoxXZ {
                x0: -0.1,
                x1: 0.0,
                z0: 0.0,
                z1: height,
            },
            material: 1,
        },
        Wall {
            shape: WallShape::BoxXZ {
                x0: width_m,
                x1: width_m + 0.1,
                z0: 0.0,
                z1: height,
            },
            material: 1,
        },
    ];
    let mut w = World::new(cfg, MaterialTable::zhao2016(), walls, DemRng::new(seed, 0))?;
    fill_lattice(
        &mut w,
        &FillSpec {
            region: FillRegion {
                x0_m: 0.0,
                x1_m: width_m,
                z0_m: 0.0,
                z1_m: height,
            },
            n_particles,
            diameters: d,
            material: 0,
            spacing_factor: 1.05,
            jitter: 0.9,
        },
    )?;
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::{roof_kinetic_energy, Particles};

    #[test]
    fn grains_past_the_roof_edge_do_not_count() {
        let mut p = Particles::default();
        // Two grains at rest on the roof (x 1..3 m above z 0.5 m), one leaving the edge at 0.8 m/s.
        for x in [[1.5, 0.0, 0.6], [2.5, 0.0, 0.6], [0.98, 0.0, 0.55]] {
            p.push(x, 0.0015, 30.0, 0);
        }
        p.vel[0] = [1e-3, 0.0, 0.0];
        p.vel[2] = [-0.8, 0.0, -0.1];
        let m = p.mass[0];
        let want = 0.5 * m * 1e-6 / 2.0;
        let got = roof_kinetic_energy(&p, &[(1.0, 3.0, 0.5)]);
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        // Every grain on the roof: the falling one dominates.
        let all = roof_kinetic_energy(&p, &[(0.0, 3.0, 0.5)]);
        assert!(all > 1e4 * got, "{all} vs {got}");
    }
}
