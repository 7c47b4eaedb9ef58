//! Particles in structure-of-arrays form. Each particle keeps a stable `id` (never reused, kept
//! across removal and across the cell-order permutation done at neighbour-list rebuilds), so
//! contact history and checkpoints are keyed by ids, not by array positions.

use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use super::implicit::DampingFactor;
use super::rng::DemRng;
use super::vec3::V3;

/// Structure of arrays. Vectors are `[f64; 3]` per particle (x, y, z).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    pub id: Vec<u64>,
    /// Radius [m].
    pub radius: Vec<f64>,
    /// Mass [kg].
    pub mass: Vec<f64>,
    /// Inverse moment of inertia [1/(kg m^2)], solid sphere I = (2/5) m r^2 (Eq. (12), I = m d^2/10).
    pub inv_inertia: Vec<f64>,
    /// Index into the material table.
    pub material: Vec<u16>,
    /// Position [m]; y is kept in [0, W) (spanwise periodic).
    pub pos: Vec<V3>,
    /// Velocity [m/s].
    pub vel: Vec<V3>,
    /// Angular velocity [rad/s].
    pub omega: Vec<V3>,
    /// Contact force [N] (particle-particle and particle-wall) from the last force evaluation.
    /// Gravity and the external force are added separately in the kicks.
    pub force: Vec<V3>,
    /// Contact torque [N m] from the last force evaluation.
    pub torque: Vec<V3>,
    /// External force [N] (drag, pressure gradient, buoyancy), written by the coupling between
    /// steps and held constant over a step.
    pub f_ext: Vec<V3>,
    /// The particle's implicit dashpot block from the last force evaluation, factored for the
    /// next half kicks (`dem::implicit`; unused under the explicit scheme).
    pub damping: Vec<DampingFactor>,
    /// The id the next inserted particle gets.
    pub next_id: u64,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.id.len()
    }
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Append a particle at rest; mass from the density [kg/m^3]. Returns its id.
    pub fn push(&mut self, pos: V3, radius: f64, density: f64, material: u16) -> u64 {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        let id = self.next_id;
        self.next_id += 1;
        self.id.push(id);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inv_inertia.push(1.0 / (0.4 * mass * radius * radius));
        self.material.push(material);
        self.pos.push(pos);
        self.vel.push([0.0; 3]);
        self.omega.push([0.0; 3]);
        self.force.push([0.0; 3]);
        self.torque.push([0.0; 3]);
        self.f_ext.push([0.0; 3]);
        self.damping.push(DampingFactor::free(
            mass,
            1.0 / (0.4 * mass * radius * radius),
        ));
        id
    }

    /// Keep the particles for which `keep[i]` is true, preserving order.
    pub fn retain_mask(&mut self, keep: &[bool]) {
        fn r<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut w = 0;
            for i in 0..v.len() {
                if keep[i] {
                    v[w] = v[i];
                    w += 1;
                }
            }
            v.truncate(w);
        }
        r(&mut self.id, keep);
        r(&mut self.radius, keep);
        r(&mut self.mass, keep);
        r(&mut self.inv_inertia, keep);
        r(&mut self.material, keep);
        r(&mut self.pos, keep);
        r(&mut self.vel, keep);
        r(&mut self.omega, keep);
        r(&mut self.force, keep);
        r(&mut self.torque, keep);
        r(&mut self.f_ext, keep);
        r(&mut self.damping, keep);
    }

    /// Reorder all arrays so that new index `k` holds old particle `perm[k]`, through reused
    /// scratch buffers (no allocation once they have grown to the particle count).
    pub fn permute(&mut self, perm: &[u32], s: &mut PermuteScratch) {
        // Gathered in parallel into the scratch, which then takes the old array's place.
        fn p<T: Copy + Send + Sync + Default>(v: &mut Vec<T>, perm: &[u32], s: &mut Vec<T>) {
            debug_assert_eq!(v.len(), perm.len());
            s.resize(perm.len(), T::default());
            let src = &v[..];
            s.par_iter_mut()
                .zip(perm.par_iter())
                .with_min_len(4096)
                .for_each(|(d, &k)| *d = src[k as usize]);
            std::mem::swap(v, s);
        }
        p(&mut self.id, perm, &mut s.u64s);
        p(&mut self.material, perm, &mut s.u16s);
        p(&mut self.radius, perm, &mut s.f1);
        p(&mut self.mass, perm, &mut s.f1);
        p(&mut self.inv_inertia, perm, &mut s.f1);
        p(&mut self.pos, perm, &mut s.v3);
        p(&mut self.vel, perm, &mut s.v3);
        p(&mut self.omega, perm, &mut s.v3);
        p(&mut self.force, perm, &mut s.v3);
        p(&mut self.torque, perm, &mut s.v3);
        p(&mut self.f_ext, perm, &mut s.v3);
        p(&mut self.damping, perm, &mut s.blocks);
    }
}

/// Scratch buffers for [`Particles::permute`].
#[derive(Clone, Debug, Default)]
pub struct PermuteScratch {
    pub v3: Vec<V3>,
    pub f1: Vec<f64>,
    pub blocks: Vec<DampingFactor>,
    pub u64s: Vec<u64>,
    pub u16s: Vec<u16>,
}

/// Particle diameter distribution d ~ N(mean, std) truncated at `trunc_sigmas` standard
/// deviations by rejection (Sect. 3.1: mean 3 mm, std 0.05 mm; truncation at 3 sigma, docs/design.md §3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiameterDistribution {
    pub mean_m: f64,
    pub std_m: f64,
    pub trunc_sigmas: f64,
}

impl DiameterDistribution {
    /// The paper's snow: N(3 mm, 0.05 mm), truncated at 3 sigma.
    pub fn zhao2016() -> Self {
        DiameterDistribution {
            mean_m: 3.0e-3,
            std_m: 0.05e-3,
            trunc_sigmas: 3.0,
        }
    }
    pub fn max_m(&self) -> f64 {
        self.mean_m + self.trunc_sigmas * self.std_m
    }
    pub fn min_m(&self) -> f64 {
        self.mean_m - self.trunc_sigmas * self.std_m
    }
    /// Draw one diameter [m].
    pub fn sample(&self, rng: &mut DemRng) -> f64 {
        if self.std_m == 0.0 {
            return self.mean_m;
        }
        let normal = Normal::new(self.mean_m, self.std_m).expect("std >= 0");
        loop {
            let d: f64 = normal.sample(&mut rng.rng);
            if (d - self.mean_m).abs() <= self.trunc_sigmas * self.std_m && d > 0.0 {
                return d;
            }
        }
    }
}
