//! The DEM world and its time integrator.
//!
//! Velocity Verlet in kick-drift-kick form, as LIGGGHTS `fix nve/sphere`:
//! v(t+dt/2) = v(t) + dt/2 a(t); x(t+dt) = x(t) + dt v(t+dt/2); forces at x(t+dt) with the
//! half-step velocities v(t+dt/2), w(t+dt/2) (used by damping, friction and rolling);
//! v(t+dt) = v(t+dt/2) + dt/2 a(t+dt). Rotation the same with torque / I (spheres).
//! a = (F_contact + F_ext)/m + g, Eq. (9); dw/dt = T/I, Eq. (10).
//! The external force (drag etc.) is set by the coupling between steps and used in both kicks.
//!
//! Damping (`DemConfig::implicit_damping`): explicit, as LIGGGHTS, the dashpots see the
//! half-step velocities; or point-implicit, each particle's own velocity in its dashpots taken
//! at the end of the step ([`super::forces::half_kick`]), which removes the damping from the
//! stability limit (`super::stability`): the e = 0.01 dashpots, not the contact stiffness, set
//! the explicit step.

use std::time::Instant;

use rayon::prelude::*;

use super::blowup::{BlowupError, BlowupLimits, KeMonitor};
use super::contact::{
    CdtRolling, CohesionLaw, ContactModelSpec, EpsdRolling, HertzMindlin, NoRolling, RollingKind,
    RollingLaw, WithCohesionLaw,
};
use super::forces::{compute_forces, half_kick, FusedKick, KickSummary, OverlapPeak};
use super::implicit::{DampingBlock, DampingFactor};
use super::material::MaterialTable;
use super::neighbours::{NeighbourList, WallHistory};
use super::particles::Particles;
use super::rng::DemRng;
use super::vec3::V3;
use super::walls::{Domain, Wall};

/// Rayleigh time step T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) [s] (EDEM user guide), with
/// R the smallest radius. For the paper's snow (G = E/(2(1+nu)) = 0.114 MPa) this is 8.32e-5 s at
/// R = 1.5 mm (the mean radius, the figure docs/design.md §3 quotes) and 7.90e-5 s at the truncated
/// minimum R = 1.425 mm.
pub fn rayleigh_time_step(r_min_m: f64, density_kg_m3: f64, shear_modulus_pa: f64, nu: f64) -> f64 {
    std::f64::consts::PI * r_min_m * (density_kg_m3 / shear_modulus_pa).sqrt()
        / (0.1631 * nu + 0.8766)
}

/// Constants of the opening half kick and drift.
struct KickParams {
    dt: f64,
    h: f64,
    g: V3,
    dom: Domain,
    dt_implicit: f64,
}

impl KickParams {
    avx2_dispatch! {
        /// Opening half kick and drift of one chunk, with its monitors (`ref_pos` empty: no list
        /// yet, the displacement is infinite; `disp_weight`: the list's per-particle weights,
        /// empty when all are 1).
        fn kick_drift_chunk / kick_drift_avx2 => kick_drift_impl(
            &self,
            x: &mut [V3],
            v: &mut [V3],
            w: &mut [V3],
            mass: &[f64],
            inv_inertia: &[f64],
            force: &[V3],
            torque: &[V3],
            f_ext: &[V3],
            damping: &[DampingFactor],
            ref_pos: &[V3],
            disp_weight: &[f64],
        ) -> KickSummary;
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn kick_drift_impl(
        &self,
        x: &mut [V3],
        v: &mut [V3],
        w: &mut [V3],
        mass: &[f64],
        inv_inertia: &[f64],
        force: &[V3],
        torque: &[V3],
        f_ext: &[V3],
        damping: &[DampingFactor],
        ref_pos: &[V3],
        disp_weight: &[f64],
    ) -> KickSummary {
        let n = x.len();
        let damping = &damping[..n];
        let implicit = self.dt_implicit > 0.0;
        // Equal lengths let the compiler drop the bounds checks below.
        let (v, w, mass, inv_inertia) = (&mut v[..n], &mut w[..n], &mass[..n], &inv_inertia[..n]);
        let (force, torque, f_ext) = (&force[..n], &torque[..n], &f_ext[..n]);
        let dom = self.dom;
        let mut s = KickSummary::default();
        for i in 0..n {
            half_kick(
                mass[i],
                inv_inertia[i],
                &damping[i],
                implicit,
                force[i],
                f_ext[i],
                torque[i],
                self.g,
                self.h,
                &mut v[i],
                &mut w[i],
            );
            let xi = &mut x[i];
            for c in 0..3 {
                xi[c] += self.dt * v[i][c];
            }
            xi[1] = dom.wrap_y(xi[1]);
            // NaN (a blown-up particle) compares false here: `outside` catches it.
            s.outside |= !dom.contains(*xi);
        }
        if ref_pos.len() == n && disp_weight.len() == n {
            for ((xi, r), wt) in x.iter().zip(ref_pos).zip(disp_weight) {
                s.max_disp2 = s.max_disp2.max(wt * dom.distance2(*xi, *r));
            }
        } else if ref_pos.len() == n {
            for (xi, r) in x.iter().zip(ref_pos) {
                s.max_disp2 = s.max_disp2.max(dom.distance2(*xi, *r));
            }
        } else {
            s.max_disp2 = f64::INFINITY;
        }
        s
    }
}

/// Plain configuration of a DEM world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemConfig {
    /// Time step [s].
    pub dt_s: f64,
    /// Gravitational acceleration [m/s^2] (default (0, 0, -9.81)).
    pub gravity_m_s2: V3,
    pub domain: Domain,
    /// Verlet skin [m] of a particle at rest (default 0.3 mm, 10 % of the mean diameter).
    pub skin_m: f64,
    /// DEM steps over which a particle's speed at a list rebuild sets its own skin (0: the
    /// fixed skin `skin_m` for all; see [`super::neighbours::NeighbourList::skin_horizon_s`]).
    pub skin_horizon_steps: u32,
    pub contact: ContactModelSpec,
    pub blowup: BlowupLimits,
    /// Point-implicit damping (module doc); false: the dashpots explicit, as LIGGGHTS.
    pub implicit_damping: bool,
    /// A list rebuild re-lists only the particles past half their skin while the re-listings
    /// since the last full rebuild stay within this share of the particles; 0: every rebuild
    /// full (see [`super::neighbours::NeighbourList::partial_share`]).
    pub partial_rebuild_share: f64,
}

/// Diagnostics of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepInfo {
    pub step: u64,
    pub time_s: f64,
    /// Translational + rotational kinetic energy [J].
    pub kinetic_energy_j: f64,
    pub overlap_peak: OverlapPeak,
    /// Particles removed in this step (left the domain).
    pub removed_now: u64,
    pub rebuilt: bool,
}

/// The DEM system: particles, walls, materials, contact state, clock and RNG.
#[derive(Clone, Debug)]
pub struct World {
    pub particles: Particles,
    pub materials: MaterialTable,
    pub walls: Vec<Wall>,
    pub config: DemConfig,
    pub rng: DemRng,
    /// Steps taken.
    pub step: u64,
    /// Simulated time [s].
    pub time_s: f64,
    /// Particles removed so far (left the domain box).
    pub removed: u64,
    pub(crate) nl: NeighbourList,
    pub(crate) wall_hist: WallHistory,
    /// `particles.force/torque` hold the forces at the current state.
    pub(crate) forces_valid: bool,
    pub(crate) needs_rebuild: bool,
    pub(crate) ke: KeMonitor,
    keep: Vec<bool>,
    ke_buf: Vec<f64>,
    /// Scratch of the force pass: each particle's dashpot sums over the pairs it owns.
    damp_sum: Vec<DampingBlock>,
    last: StepInfo,
    /// Wall-clock time spent per phase since construction (profiling; not part of the state).
    pub timings: PhaseTimings,
}

/// Accumulated wall-clock time per phase of `step` [s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimings {
    /// The opening half kick with the drift and the fused monitors.
    pub kicks_s: f64,
    /// Neighbour-list rebuilds (including the cell-order permutation).
    pub neighbours_s: f64,
    /// Contact forces (pairs and walls) with the closing half kick fused into the gather.
    pub forces_s: f64,
}

impl World {
    /// A world without particles; add them with [`World::add_particle`] or the settle helpers.
    pub fn new(
        config: DemConfig,
        materials: MaterialTable,
        walls: Vec<Wall>,
        rng: DemRng,
    ) -> Result<Self, String> {
        if !(config.dt_s > 0.0 && config.dt_s.is_finite()) {
            return Err(format!("time step {} s must be > 0", config.dt_s));
        }
        if !(config.domain.span_m > 0.0) {
            return Err(format!("span W = {} m must be > 0", config.domain.span_m));
        }
        if !(config.skin_m > 0.0) {
            return Err(format!("Verlet skin {} m must be > 0", config.skin_m));
        }
        for w in &walls {
            if w.material as usize >= materials.len() {
                return Err(format!("wall material index {} out of range", w.material));
            }
        }
        let nw = walls.len().max(1);
        Ok(World {
            particles: Particles::default(),
            materials,
            walls,
            nl: NeighbourList::new(
                config.skin_m,
                config.skin_horizon_steps as f64 * config.dt_s,
            ),
            wall_hist: WallHistory::new(nw, 0),
            config,
            rng,
            step: 0,
            time_s: 0.0,
            removed: 0,
            forces_valid: false,
            needs_rebuild: true,
            ke: KeMonitor::new(),
            keep: Vec::new(),
            ke_buf: Vec::new(),
            damp_sum: Vec::new(),
            timings: PhaseTimings::default(),
            last: StepInfo::default(),
        })
    }

    /// Add a particle at rest of the given material; returns its id.
    pub fn add_particle(&mut self, pos: V3, radius_m: f64, material: u16) -> Result<u64, String> {
        let m = self
            .materials
            .materials
            .get(material as usize)
            .ok_or_else(|| format!("particle material index {material} out of range"))?;
        if !(radius_m > 0.0) {
            return Err(format!("particle radius {radius_m} m must be > 0"));
        }
        let pos = [pos[0], self.config.domain.wrap_y(pos[1]), pos[2]];
        let id = self
            .particles
            .push(pos, radius_m, m.density_kg_m3, material);
        self.wall_hist.resize(self.particles.len());
        self.nl.forget_reference();
        self.needs_rebuild = true;
        self.forces_valid = false;
        Ok(id)
    }

    /// Mark the state as changed from outside (positions or velocities edited): forces and the
    /// neighbour list are recomputed before the next step.
    /// The kinetic-energy growth monitor restarts, since an edit may add energy legitimately.
    pub fn invalidate(&mut self) {
        self.nl.forget_reference();
        self.needs_rebuild = true;
        self.forces_valid = false;
        self.ke = KeMonitor::new();
    }

    /// Array index of the particle with this id (O(N) search). Indices change inside `step`
    /// (removal, cell-order permutation at list rebuilds): between two steps they are stable, so
    /// the coupling may write `particles.f_ext[i]` for all i after reading `particles.pos[i]`,
    /// but must not keep indices across steps — keep ids.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.particles.id.iter().position(|&x| x == id)
    }

    pub fn last_step(&self) -> &StepInfo {
        &self.last
    }
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.nl.rebuilds
    }
    /// Of [`Self::neighbour_rebuilds`], those that re-listed only the grains past half their skin.
    pub fn partial_neighbour_rebuilds(&self) -> u64 {
        self.nl.partial_rebuilds
    }
    pub fn n_pairs(&self) -> usize {
        self.nl.n_pairs()
    }

    /// Number of particle-particle contacts and particle-wall contacts at the last evaluation.
    pub fn contact_counts(&self) -> (usize, usize) {
        let pp = self.nl.touching.iter().filter(|&&t| t).count();
        let pw = self.wall_hist.touching.iter().filter(|&&t| t).count();
        (pp, pw)
    }

    /// Per-particle contact counts (particle-particle + wall), in array order.
    pub fn coordination(&self) -> Vec<u32> {
        let n = self.particles.len();
        let mut z = vec![0u32; n];
        for k in 0..self.nl.n_pairs() {
            if self.nl.touching[k] {
                z[self.nl.pair_a[k] as usize] += 1;
                z[self.nl.pair_b[k] as usize] += 1;
            }
        }
        let nw = self.wall_hist.n_walls;
        for (i, zi) in z.iter_mut().enumerate() {
            for q in 0..self.walls.len() {
                if self.wall_hist.touching[i * nw + q] {
                    *zi += 1;
                }
            }
        }
        z
    }

    /// Rebuild the list if flagged or if a particle moved more than half its skin (`max_disp2`,
    /// weighted by the list's per-particle weights, from the drift; `None`: measure it here).
    fn ensure_list(&mut self, max_disp2: Option<f64>) -> Result<bool, String> {
        let half_skin = 0.5 * self.config.skin_m;
        let rebuild = self.needs_rebuild
            || max_disp2.unwrap_or_else(|| {
                self.nl
                    .max_displacement2(&self.particles.pos, &self.config.domain)
            }) > half_skin * half_skin;
        if rebuild {
            // From the configuration at each rebuild: it may be edited between steps.
            self.nl.skin_horizon_s = self.config.skin_horizon_steps as f64 * self.config.dt_s;
            self.nl.partial_share = self.config.partial_rebuild_share;
            // Flagged (particles added, removed or edited, an import): a full rebuild.
            if self.needs_rebuild || !self.rebuild_partial()? {
                self.rebuild_full()?;
                // A list restored from a checkpoint is built at the exporter's listing
                // positions: grains past half their skin since then are re-listed now, as the
                // exporting run re-listed them at this step (after any other full rebuild
                // nothing has moved, and this finds nothing).
                let moved = self
                    .nl
                    .max_displacement2(&self.particles.pos, &self.config.domain);
                if moved > half_skin * half_skin && !self.rebuild_partial()? {
                    self.rebuild_full()?;
                }
            }
            self.needs_rebuild = false;
        }
        Ok(rebuild)
    }

    /// Re-list the grains past half their skin; false: a full rebuild must be made instead.
    fn rebuild_partial(&mut self) -> Result<bool, String> {
        self.nl.rebuild_partial(
            &self.particles,
            &self.wall_hist,
            &self.walls,
            &self.config.domain,
        )
    }

    /// Re-list every grain, the arrays permuted into cell order.
    fn rebuild_full(&mut self) -> Result<(), String> {
        self.nl.rebuild(
            &mut self.particles,
            &mut self.wall_hist,
            &self.walls,
            &self.config.domain,
        )
    }

    /// Contact forces at the current state; with `kick`, the closing half kick is fused in.
    fn eval_forces(&mut self, kick: bool) -> (OverlapPeak, KickSummary) {
        let spec = self.config.contact;
        let dt = self.config.dt_s;
        let dt_implicit = self.dt_implicit();
        let g = self.config.gravity_m_s2;
        self.ke_buf.resize(self.particles.len(), 0.0);
        self.damp_sum
            .resize(self.particles.len(), DampingBlock::default());
        let kernel = ForceKernel {
            spec,
            particles: &mut self.particles,
            nl: &mut self.nl,
            walls: &self.walls,
            wall_hist: &mut self.wall_hist,
            materials: &self.materials,
            domain: &self.config.domain,
            dt,
            kick: kick.then_some(FusedKick { h: 0.5 * dt, g }),
            dt_implicit,
            damp_sum: &mut self.damp_sum,
            ke: &mut self.ke_buf,
        };
        // Dispatch once per evaluation into a monomorphised kernel: the cohesion table
        // (`contact::cohesion_laws!`) picks the cohesion law, the kernel the rolling law.
        spec.cohesion.with_law(&spec, kernel)
    }

    /// The opening half kick and the drift, fused with the monitors so that the particle arrays
    /// are streamed once: the largest displacement since the last rebuild and whether any
    /// particle left the domain. (The closing half kick is fused into the force gather.)
    /// The full step under the point-implicit damping, 0 under the explicit scheme.
    fn dt_implicit(&self) -> f64 {
        if self.config.implicit_damping {
            self.config.dt_s
        } else {
            0.0
        }
    }

    fn kick_drift(&mut self) -> KickSummary {
        let dt_implicit = self.dt_implicit();
        let dt = self.config.dt_s;
        let h = 0.5 * dt;
        let g = self.config.gravity_m_s2;
        let dom = self.config.domain;
        let n = self.particles.len();
        let have_ref = self.nl.ref_pos.len() == n;
        let weighted = self.nl.disp_weight.len() == n;
        let (ref_pos, disp_weight) = (&self.nl.ref_pos, &self.nl.disp_weight);
        let Particles {
            mass,
            inv_inertia,
            pos,
            vel,
            omega,
            force,
            torque,
            f_ext,
            damping,
            ..
        } = &mut self.particles;
        let (mass, inv_inertia, force, torque, f_ext, damping) =
            (&*mass, &*inv_inertia, &*force, &*torque, &*f_ext, &*damping);
        const CHUNK: usize = 2048;
        pos.par_chunks_mut(CHUNK)
            .zip(vel.par_chunks_mut(CHUNK))
            .zip(omega.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((xc, vc), wc))| {
                let b = c * CHUNK;
                let e = b + xc.len();
                let r = if have_ref { &ref_pos[b..e] } else { &[][..] };
                let wt = if weighted {
                    &disp_weight[b..e]
                } else {
                    &[][..]
                };
                let k = KickParams {
                    dt,
                    h,
                    g,
                    dom,
                    dt_implicit,
                };
                k.kick_drift_chunk(
                    xc,
                    vc,
                    wc,
                    &mass[b..e],
                    &inv_inertia[b..e],
                    &force[b..e],
                    &torque[b..e],
                    &f_ext[b..e],
                    &damping[b..e],
                    r,
                    wt,
                )
            })
            .reduce(KickSummary::default, KickSummary::merge)
    }

    fn remove_outside(&mut self, outside: bool) -> u64 {
        let dom = self.config.domain;
        let n = self.particles.len();
        if !outside {
            return 0;
        }
        // Array indices are about to change: key the pair histories by id first.
        self.nl.stash_history(&self.particles.id);
        self.keep.clear();
        self.keep
            .extend(self.particles.pos.iter().map(|p| dom.contains(*p)));
        let kept = self.keep.iter().filter(|&&k| k).count();
        self.particles.retain_mask(&self.keep);
        self.wall_hist.retain_mask(&self.keep);
        self.needs_rebuild = true;
        (n - kept) as u64
    }

    fn check(&mut self, peak: OverlapPeak, k: KickSummary) -> Result<(), BlowupError> {
        let lim = self.config.blowup;
        let err = |q: &str, value: f64, limit: f64, detail: String, s: &World| BlowupError {
            step: s.step,
            time_s: s.time_s,
            quantity: q.to_string(),
            value,
            limit,
            detail,
        };
        if peak.ratio > lim.max_overlap_ratio || peak.ratio.is_nan() {
            let j = if peak.id_j > u64::MAX - 1000 {
                format!("wall {}", u64::MAX - peak.id_j)
            } else {
                format!("particle {}", peak.id_j)
            };
            return Err(err(
                "overlap / radius",
                peak.ratio,
                lim.max_overlap_ratio,
                format!(" (particle {} and {j})", peak.id_i),
                self,
            ));
        }
        let (vmax2, imax) = (k.vmax2, k.imax);
        if vmax2 > lim.max_speed_m_s * lim.max_speed_m_s {
            let id = self.particles.id[imax];
            let q = if vmax2.is_finite() {
                "particle speed [m/s]"
            } else {
                "particle speed or position (not finite)"
            };
            return Err(err(
                q,
                vmax2.sqrt(),
                lim.max_speed_m_s,
                format!(" (particle {id})"),
                self,
            ));
        }
        // Fixed-order sum of the per-particle energies from the kick.
        let ke: f64 = self.ke_buf.iter().sum();
        self.ke.last_ke_j = ke;
        self.last.kinetic_energy_j = ke;
        if lim.ke_window_steps > 0 {
            self.ke.window_sum_j += ke;
            self.ke.window_steps += 1;
            if self.ke.window_steps >= lim.ke_window_steps {
                let mean = self.ke.window_sum_j / self.ke.window_steps as f64;
                let prev = self.ke.previous_mean_j;
                let n = self.particles.len().max(1) as f64;
                self.ke.previous_mean_j = mean;
                self.ke.window_sum_j = 0.0;
                self.ke.window_steps = 0;
                if prev > 0.0 && mean > lim.ke_growth_factor * prev && mean / n > lim.ke_floor_j {
                    return Err(err(
                        "kinetic-energy growth over a window (ratio)",
                        mean / prev,
                        lim.ke_growth_factor,
                        format!(
                            " (mean KE per particle {:.3e} J over {} steps)",
                            mean / n,
                            lim.ke_window_steps
                        ),
                        self,
                    ));
                }
            }
        }
        Ok(())
    }

    /// Compute forces at the current state if they are not valid (after construction, insertion
    /// or an external edit). Called by `step`; public so diagnostics can see contacts at t = 0.
    pub fn prepare(&mut self) -> Result<(), String> {
        if !self.forces_valid {
            self.ensure_list(None)?;
            self.eval_forces(false);
            self.forces_valid = true;
        }
        Ok(())
    }

    /// Advance one time step.
    pub fn step(&mut self) -> Result<&StepInfo, BlowupError> {
        let neighbour_err = |e: String, s: &World| BlowupError {
            step: s.step,
            time_s: s.time_s,
            quantity: format!("neighbour list: {e}"),
            value: f64::NAN,
            limit: f64::NAN,
            detail: String::new(),
        };
        if let Err(e) = self.prepare() {
            return Err(neighbour_err(e, self));
        }
        let t0 = Instant::now();
        let k1 = self.kick_drift();
        let removed_now = self.remove_outside(k1.outside);
        self.removed += removed_now;
        let t1 = Instant::now();
        let rebuilt = match self.ensure_list(Some(k1.max_disp2)) {
            Ok(r) => r,
            Err(e) => return Err(neighbour_err(e, self)),
        };
        let t2 = Instant::now();
        let (peak, k2) = self.eval_forces(true);
        let t3 = Instant::now();
        self.timings.kicks_s += (t1 - t0).as_secs_f64();
        self.timings.neighbours_s += (t2 - t1).as_secs_f64();
        self.timings.forces_s += (t3 - t2).as_secs_f64();
        self.step += 1;
        self.time_s += self.config.dt_s;
        self.last = StepInfo {
            step: self.step,
            time_s: self.time_s,
            kinetic_energy_j: 0.0,
            overlap_peak: peak,
            removed_now,
            rebuilt,
        };
        self.check(peak, k2)?;
        Ok(&self.last)
    }

    /// Advance `n` steps, stopping at the first error.
    pub fn run(&mut self, n: u64) -> Result<(), BlowupError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }
}

/// One contact-force evaluation's borrows of the world, run with the scene's laws.
struct ForceKernel<'a> {
    spec: ContactModelSpec,
    particles: &'a mut Particles,
    nl: &'a mut NeighbourList,
    walls: &'a [Wall],
    wall_hist: &'a mut WallHistory,
    materials: &'a MaterialTable,
    domain: &'a Domain,
    dt: f64,
    kick: Option<FusedKick>,
    dt_implicit: f64,
    damp_sum: &'a mut [DampingBlock],
    ke: &'a mut [f64],
}

impl ForceKernel<'_> {
    fn with<C: CohesionLaw, R: RollingLaw>(
        self,
        cohesion: C,
        rolling: R,
    ) -> (OverlapPeak, KickSummary) {
        let law = HertzMindlin {
            cohesion,
            rolling,
            clip_attractive: self.spec.clip_attractive,
            friction_normal_force: self.spec.friction_normal_force,
        };
        compute_forces(
            &law,
            self.particles,
            self.nl,
            self.walls,
            self.wall_hist,
            self.materials,
            self.domain,
            self.dt,
            self.kick,
            self.dt_implicit,
            self.damp_sum,
            self.ke,
        )
    }
}

impl WithCohesionLaw for ForceKernel<'_> {
    type Out = (OverlapPeak, KickSummary);
    fn run<C: CohesionLaw>(self, cohesion: C) -> Self::Out {
        match self.spec.rolling {
            RollingKind::Cdt => self.with(cohesion, CdtRolling),
            RollingKind::Epsd => self.with(cohesion, EpsdRolling),
            RollingKind::None => self.with(cohesion, NoRolling),
        }
    }
}
