//! The coupled CFD-DEM run (Sect. 2.3, 3.6, Fig. 4): the converged no-snow air, then per CFD step
//! (1) void fraction from the particles (Eqs. 13-14), (2) drag, pressure-gradient force and
//! buoyancy on each particle (Eqs. 6-9) from the air of this step, (3) the reaction on the air from
//! the same kernel weights (Eq. 5), (4) one transient air step with alpha_F in its equations
//! (Eqs. 1, 3), (5) n DEM steps with the fluid forces held, (6) inflow (input modes 2 and 3).
//! Forces on both sides are those of one instant, so momentum balances to round-off over the step.

use super::dem_setup::{self, TimeStep, PARTICLE_MATERIAL};
use super::preflight;
use crate::cfd::error::{check_courant, MAX_COURANT};
use crate::cfd::{atmospheric_solver, CfdSolver, FlowState, Settings};
use crate::checkpoint::{
    numbered_path, prune_old, read_attr_f64, read_attr_u64, read_u8, restore_dem,
    restore_dispersion, save_dem, save_dispersion, save_view, write_attr_f64, write_attr_u64,
    write_snapshot_xdmf, write_u8, CheckpointReader, CheckpointWriter, Clock, ParticleView,
    Provenance, Stage,
};
use crate::cli::StageError;
use crate::coupling::contacts::ContactFinder;
use crate::coupling::dispersion::{DispersionModel, RandomWalk};
use crate::coupling::guard::DragGuard;
use crate::coupling::inflow::{Inflow, InflowParams, InflowState, Inserted};
use crate::coupling::{Coupler, CouplingConfig, FluidProps, ParticleState};
use crate::dem::World;
use crate::diagnostics::cost;
use crate::diagnostics::TimeSeries;
use crate::mesh::{self, Grid};
use crate::report::Progress;
use crate::scene::{LoadedScene, Scope};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

pub const FLOW0: &str = "flow0.h5";
const CKPT: &str = "ckpt";
const SNAP: &str = "snap";
/// XOR-ed into the scene seed for the random walk's ChaCha8 key: the inflow draws from the scene
/// seed itself with stream 7, and the walk's streams are particle ids, so without it particle 7
/// would repeat the inflow's numbers.
const DISPERSION_SEED_SALT: u64 = 0x6472_772d_7365_6564; // "drw-seed"

pub struct CoupleOptions {
    pub output_dir: PathBuf,
    /// Simulated end time [s] (overrides couple.end_time_s).
    pub until_s: Option<f64>,
    pub resume: Option<String>,
    pub dt_fraction: Option<f64>,
    pub allow_unstable: bool,
    pub quiet: bool,
    /// Stop after this many CFD steps in this invocation, writing a checkpoint (exit 75).
    pub max_cfd_steps_now: Option<u64>,
}

/// Wall time spent per part [s].
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    pub dem_s: f64,
    pub air_s: f64,
    pub coupling_s: f64,
    pub io_s: f64,
}

/// The diagnostic columns, in order (also read by snowdrift-calibrate and snowdrift-profile).
pub fn columns() -> TimeSeries {
    TimeSeries::new(&[
        ("time", "s"),
        ("particles_on_roof", "1"),
        ("particles_airborne", "1"),
        ("particles_removed", "1"),
        ("particles_inserted", "1"),
        ("ke_mean_j", "J"),
        ("u_max_m_s", "m/s"),
        ("alpha_f_min", "1"),
        ("momentum_imbalance_rel", "1"),
        ("drag_x_n", "N"),
        ("cfl", "1"),
    ])
}

/// The air of the scene: Table 2 inlet, realizable k-epsilon by default.
pub use super::adapters::{fluid, inlet};

fn solver(ls: &LoadedScene, grid: &Grid) -> Result<CfdSolver, StageError> {
    atmospheric_solver(
        grid,
        &inlet(ls),
        &ls.scene.air.turbulence,
        fluid(ls),
        Settings {
            p_tol_transient: ls.scene.couple.pressure_rel_tol,
            ..Settings::default()
        },
    )
    .map_err(|e| StageError::bad_input(format!("{}: [air]: {e}", ls.path.display())))
}

/// The converged air without snow -> `<dir>/flow0.h5`, with the u/U0 map of Fig. 13 beside it
/// (`<dir>/u-flow0.svg`, `.png`). Runs until the residual tolerance and the steady rule
/// (`stages::air::STEADY_RULE`: drag, min u/U0, leading-edge reattachment and step-vortex
/// strength each steady to 0.5 %) both hold; the rule and where it held are recorded in the root
/// attributes (`steady_monitor_*`) and the diagnostics (`drag_n_per_m`, `min_u_over_u0`).
pub fn flow_only(
    ls: &LoadedScene,
    grid: &Grid,
    mesh_path: &Path,
    dir: &Path,
    quiet: bool,
) -> Result<(PathBuf, FlowState, usize), StageError> {
    use super::air;
    use crate::checkpoint::write_attr_str;
    let model = ls.scene.air.turbulence.clone();
    let run = air::solve_monitored(ls, grid, &model, Settings::default(), false)?;
    let (state, rep, mon) = (run.state, run.report, run.monitor);
    let mut hist = TimeSeries::new(&[
        ("iteration", "1"),
        ("mass", "1"),
        ("u", "1"),
        ("w", "1"),
        ("k", "1"),
        ("epsilon", "1"),
        ("drag_n_per_m", "N/m"),
        ("min_u_over_u0", "1"),
        ("elapsed_s", "s"),
    ]);
    for (it, r) in rep.history.iter().enumerate() {
        hist.push(&[
            it as f64,
            r.mass,
            r.u,
            r.w,
            r.k,
            r.eps,
            mon.drag[it],
            mon.min_u[it],
            mon.elapsed_s[it],
        ]);
    }
    let path = dir.join(FLOW0);
    let w = CheckpointWriter::create(
        &path,
        Stage::Flow,
        &Provenance::from_scene(ls).with_parent(mesh_path),
    )?;
    w.save(grid)?;
    w.save(&state)?;
    w.save(&hist)?;
    let drag = *mon.drag.last().unwrap_or(&f64::NAN);
    let steady_at = mon.converged_at.unwrap_or(0) as u64;
    let steady_s = mon.seconds_to_converge().unwrap_or(f64::NAN);
    let attrs = (|| -> hdf5::Result<()> {
        let root = w.root();
        write_attr_str(root, "steady_turbulence", &model)?;
        write_attr_u64(root, "steady_iterations", rep.iterations as u64)?;
        write_attr_f64(root, "steady_seconds", run.wall_s)?;
        write_attr_f64(
            root,
            "steady_seconds_per_iteration",
            run.wall_s / rep.iterations.max(1) as f64,
        )?;
        write_attr_str(root, "steady_monitor_rule", super::air::STEADY_RULE)?;
        write_attr_u64(root, "steady_monitor_converged_at", steady_at)?;
        write_attr_f64(root, "steady_monitor_seconds", steady_s)?;
        write_attr_f64(root, "drag_n_per_m", drag)?;
        Ok(())
    })();
    attrs.map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", path.display()),
    })?;
    let path = w.commit()?;
    write_field_xdmf(&path, grid)?;
    let frame = air::RoofFrame::from_scene(ls);
    let map = air::write_u_map(
        grid,
        &state,
        &frame,
        &format!("u/U0 without snow ({model})"),
        &dir.join("u-flow0"),
    )?;
    if !quiet {
        println!(
            "steady air: {} iterations in {:.1} s ({:.1} ms/iteration, {model}); steady by the drag/min-u/reattachment/vortex rule at {} ({:.1} s); drag {:.0} N/m, u_max {:.2} m/s -> {}, {}",
            rep.iterations,
            run.wall_s,
            1e3 * run.wall_s / rep.iterations.max(1) as f64,
            mon.converged_at.map_or("-".into(), |n| format!("iteration {n}")),
            steady_s,
            drag,
            state.u.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            path.display(),
            map.png.display()
        );
    }
    Ok((path, state, rep.iterations))
}

fn write_field_xdmf(h5: &Path, grid: &Grid) -> Result<(), StageError> {
    mesh::write_xdmf(
        h5,
        grid,
        &[
            ("alpha_f", "/fluid/alpha_f"),
            ("p", "/fluid/p"),
            ("k", "/fluid/k"),
            ("nu_t", "/fluid/nu_t"),
        ],
    )
    .map(|_| ())
    .map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", h5.display()),
    })
}

/// Where the snow is: bookkeeping regions of the lower roof.
#[derive(Clone, Copy, Debug)]
struct Roof {
    x0: f64,
    x1: f64,
    z_roof: f64,
    z_step: f64,
    resting_speed: f64,
}

impl Roof {
    fn of(ls: &LoadedScene) -> Self {
        let [x0, x1, _] = mesh::building_x(&ls.scene);
        let g = &ls.scene.geometry;
        Roof {
            x0,
            x1,
            z_roof: g.lower_roof_height_m,
            z_step: g.higher_roof_height_m,
            resting_speed: ls.scene.profile.resting_speed_m_s,
        }
    }
    /// On the lower roof: over it, below the higher roof, and either in contact with a grain or
    /// a wall (held in the bed, also while it creeps under the wind) or slower than the resting
    /// speed. A grain in flight over the roof is airborne.
    fn holds(&self, p: [f64; 3], v: [f64; 3], touching: bool) -> bool {
        let speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        p[0] >= self.x0
            && p[0] <= self.x1
            && p[2] > self.z_roof
            && p[2] < self.z_step
            && (touching || speed2 < self.resting_speed * self.resting_speed)
    }
}

/// The coupled state and its reusable buffers.
pub struct CoupledRun {
    pub world: World,
    pub flow: FlowState,
    pub clock: Clock,
    pub series: TimeSeries,
    pub timings: Timings,
    solver: CfdSolver,
    coupler: Coupler,
    inflow: Option<Inflow>,
    inserted: Inserted,
    grid: Grid,
    roof: Roof,
    dt: TimeStep,
    n_sub: u32,
    /// Particles at the start of the coupled run and removed (by the DEM) before it.
    initial: u64,
    removed_before: u64,
    x: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    v: [Vec<f64>; 3],
    /// Grains near the insertion box (reused buffer).
    occupied: Vec<[f64; 4]>,
    /// Turbulent dispersion (discrete random walk), when the scene asks for it.
    dispersion: Option<RandomWalk>,
    turb: TurbulenceAtParticles,
    /// Contact flags for the particle balance (found from positions, so a restart counts alike).
    balance_contacts: ContactFinder,
}

/// k, epsilon, slip speed and relaxation time at each particle, for the random walk, the
/// contact flags that screen the bed from it, and the screened fluctuation (buffers).
#[derive(Default)]
struct TurbulenceAtParticles {
    k: Vec<f64>,
    eps: Vec<f64>,
    slip: Vec<f64>,
    tau_p: Vec<f64>,
    contacts: ContactFinder,
    fluct: [Vec<f64>; 3],
}

impl CoupledRun {
    pub fn dt_cfd(&self) -> f64 {
        self.dt.dt_s * self.n_sub as f64
    }

    /// Coupling configuration from the scene: its models, air, gravity and alpha_F floor.
    fn coupler(ls: &LoadedScene) -> Result<Coupler, StageError> {
        let c = &ls.scene.couple;
        let mut cfg = CouplingConfig::from_names(&c.void_fraction, &c.drag, "secant", c.alpha_min)
            .map_err(|e| StageError::bad_input(format!("{}: [couple]: {e}", ls.path.display())))?;
        cfg.fluid = FluidProps {
            rho: ls.scene.air.density_kg_m3,
            mu: ls.scene.air.viscosity_pa_s,
        };
        cfg.gravity = [0.0, -ls.scene.air.gravity_m_s2];
        cfg.coarse_grain = ls.scene.dem.coarse_grain_factor;
        Ok(Coupler::new(cfg))
    }

    /// The scene's dispersion model: None for "none", a fresh walk keyed from the scene seed.
    fn random_walk(ls: &LoadedScene) -> Result<Option<RandomWalk>, StageError> {
        let model = DispersionModel::from_name(&ls.scene.couple.dispersion).map_err(|e| {
            StageError::bad_input(format!("{}: [couple] dispersion: {e}", ls.path.display()))
        })?;
        Ok(match model {
            DispersionModel::None => None,
            DispersionModel::Drw(p) => Some(RandomWalk::new(
                p,
                ls.scene.particles.seed ^ DISPERSION_SEED_SALT,
            )),
        })
    }

    fn inflow_params(ls: &LoadedScene) -> InflowParams {
        let s = &ls.scene;
        let [x0, _, _] = mesh::building_x(s);
        let h = s.geometry.lower_roof_height_m;
        // Snowfall enters just upwind of the windward edge, above the roof: the wind carries it
        // onto the lower roof (Sect. 4.5, cases 3-4: "inputted at the front of the lower roof").
        InflowParams {
            // Parcels of l d, each for l^3 grains (dem::coarse_grain).
            rate_per_s: dem_setup::coarse_grain(s).parcels_for(s.couple.inflow_rate_per_s),
            box_min: [x0 - 0.25 * h, 0.0, 1.1 * h],
            box_max: [x0, s.geometry.span_m, 1.3 * h],
            d_mean_m: dem_setup::diameters(s).mean_m,
            d_std_m: dem_setup::diameters(s).std_m,
            d_trunc_sigma: s.particles.truncation_sigma,
            velocity: [0.0; 3],
            y_period_m: Some(s.geometry.span_m),
            seed: s.particles.seed,
            stream: 7,
            max_attempts: 1000,
        }
    }

    /// A fresh run from the settled bed and the no-snow air; `flow0` is called only once the
    /// bed has been read and checked, so that a wrong bed is refused before minutes of air.
    pub fn start(
        ls: &LoadedScene,
        grid: &Grid,
        bed: &Path,
        flow0: impl FnOnce() -> Result<FlowState, StageError>,
        opt: &CoupleOptions,
    ) -> Result<Self, StageError> {
        let table = dem_setup::material_table(&ls.scene)?;
        let dt = dem_setup::time_step(ls, &table, opt.dt_fraction, opt.allow_unstable)?;
        let blowup = dem_setup::coupled_blowup_limits(
            &ls.scene,
            &table.materials[PARTICLE_MATERIAL as usize],
            &dt,
        );
        let mut world = dem_setup::empty_world(ls, grid, table, &dt)?;
        world.config.blowup = blowup;
        super::preflight::bed(ls, &mut world, bed)?;
        let flow0 = flow0()?;
        let mode = ls.scene.couple.input_mode;
        let inflow = if mode == 1 {
            None
        } else {
            Some(Inflow::new(Self::inflow_params(ls)).map_err(|e| {
                StageError::bad_input(format!("{}: inflow: {e}", ls.path.display()))
            })?)
        };
        let initial = world.particles.len() as u64;
        let removed_before = world.removed;
        let dispersion = Self::random_walk(ls)?;
        let mut run = CoupledRun {
            clock: Clock {
                step: 0,
                time_s: 0.0,
                dt_s: dt.dt_s,
                coupling_counter: 0,
            },
            series: columns(),
            timings: Timings::default(),
            solver: solver(ls, grid)?,
            coupler: Self::coupler(ls)?,
            dispersion,
            inflow,
            inserted: Inserted::default(),
            grid: grid.clone(),
            roof: Roof::of(ls),
            n_sub: ls.scene.couple.dem_steps_per_cfd_step,
            initial,
            removed_before,
            world,
            flow: flow0,
            dt,
            x: vec![],
            z: vec![],
            r: vec![],
            v: [vec![], vec![], vec![]],
            occupied: vec![],
            turb: Default::default(),
            balance_contacts: ContactFinder::default(),
        };
        run.flow.time = 0.0;
        run.flow.steps = 0;
        run.record(0.0, 0.0, 0.0);
        Ok(run)
    }

    /// Continue from a restart checkpoint written by `write`.
    pub fn resume(
        ls: &LoadedScene,
        grid: &Grid,
        path: &Path,
        opt: &CoupleOptions,
    ) -> Result<Self, StageError> {
        let r = CheckpointReader::open(path, &[Stage::Couple])?;
        r.require_keys(ls, Scope::Run)?;
        let table = dem_setup::material_table(&ls.scene)?;
        let dt = dem_setup::time_step(ls, &table, opt.dt_fraction, opt.allow_unstable)?;
        let clock: Clock = r.restore()?;
        if clock.dt_s.to_bits() != dt.dt_s.to_bits() {
            return Err(StageError::bad_input(format!(
                "{}: written with dt = {:.6e} s, this run would use {:.6e} s; resume with the same --dt-fraction",
                path.display(),
                clock.dt_s,
                dt.dt_s
            )));
        }
        let blowup = dem_setup::coupled_blowup_limits(
            &ls.scene,
            &table.materials[PARTICLE_MATERIAL as usize],
            &dt,
        );
        let mut world = dem_setup::empty_world(ls, grid, table, &dt)?;
        world.config.blowup = blowup;
        world
            .import_state(&restore_dem(&r)?)
            .map_err(|e| StageError::bad_input(format!("{}: {e}", path.display())))?;
        let flow: FlowState = r.restore()?;
        let series: TimeSeries = r.restore()?;
        let g = r.group("coupling")?;
        let inflow = if ls.scene.couple.input_mode == 1 {
            None
        } else {
            let ig = r.group("rng/inflow")?;
            let st = (|| -> hdf5::Result<InflowState> {
                let seed_bytes = read_u8(&ig, "seed_u64_le")?;
                let seed = u64::from_le_bytes(
                    seed_bytes
                        .as_slice()
                        .try_into()
                        .map_err(|_| hdf5::Error::from("seed must be 8 bytes"))?,
                );
                Ok(InflowState {
                    seed,
                    stream: read_attr_u64(&ig, "stream")?,
                    word_pos: ((read_attr_u64(&ig, "word_pos_hi")? as u128) << 64)
                        | read_attr_u64(&ig, "word_pos_lo")? as u128,
                    carry: read_attr_f64(&ig, "carry")?,
                    inserted_total: read_attr_u64(&ig, "inserted_total")?,
                    deferred: read_attr_u64(&ig, "deferred")?,
                })
            })()
            .map_err(|e| r.missing("/rng/inflow", e))?;
            Some(
                Inflow::restore(Self::inflow_params(ls), st)
                    .map_err(|e| StageError::bad_input(format!("{}: {e}", path.display())))?,
            )
        };
        let dispersion = match Self::random_walk(ls)? {
            None => None,
            Some(fresh) => Some(RandomWalk::restore(fresh.params, restore_dispersion(&r)?)),
        };
        let initial = read_attr_u64(&g, "initial_particles")
            .map_err(|e| r.missing("/coupling/initial_particles", e))?;
        let removed_before = read_attr_u64(&g, "removed_before")
            .map_err(|e| r.missing("/coupling/removed_before", e))?;
        Ok(CoupledRun {
            clock,
            series,
            timings: Timings::default(),
            solver: solver(ls, grid)?,
            coupler: Self::coupler(ls)?,
            dispersion,
            inflow,
            inserted: Inserted::default(),
            grid: grid.clone(),
            roof: Roof::of(ls),
            n_sub: ls.scene.couple.dem_steps_per_cfd_step,
            initial,
            removed_before,
            world,
            flow,
            dt,
            x: vec![],
            z: vec![],
            r: vec![],
            v: [vec![], vec![], vec![]],
            occupied: vec![],
            turb: Default::default(),
            balance_contacts: ContactFinder::default(),
        })
    }

    fn gather(&mut self) {
        let p = &self.world.particles;
        let n = p.len();
        let [v0, v1, v2] = &mut self.v;
        for b in [&mut self.x, &mut self.z, &mut self.r, v0, v1, v2] {
            b.resize(n, 0.0);
        }
        for i in 0..n {
            self.x[i] = p.pos[i][0];
            self.z[i] = p.pos[i][2];
            self.r[i] = p.radius[i];
            for c in 0..3 {
                self.v[c][i] = p.vel[i][c];
            }
        }
    }

    /// Air-only steps with the particles held still, so that the no-snow air adapts to the bed's
    /// drag before the grains feel it (`couple.spinup_time_s`). Not counted in the clock.
    pub fn spin_up(&mut self, time_s: f64) -> Result<u64, StageError> {
        let n = (time_s / self.dt_cfd()).round() as u64;
        for _ in 0..n {
            self.coupled_step(false)?;
        }
        // the spin-up is initialisation: the run's clock and diagnostics start after it
        self.series = columns();
        self.flow.time = 0.0;
        self.flow.steps = 0;
        self.record(0.0, 0.0, 0.0);
        Ok(n)
    }

    /// One CFD step and its n DEM sub-steps.
    pub fn advance(&mut self) -> Result<(), StageError> {
        self.coupled_step(true)
    }

    fn coupled_step(&mut self, move_particles: bool) -> Result<(), StageError> {
        let step_no = self.clock.coupling_counter;
        let t_c = Instant::now();
        self.gather();
        let num = |what: &str, e: &dyn std::fmt::Display| {
            StageError::numerical(format!("CFD step {step_no} ({what}): {e}"))
        };
        self.coupler
            .update_void_fraction(&self.grid, &self.x, &self.z, &self.r)
            .map_err(|e| num("void fraction", &e))?;
        self.flow
            .alpha_f
            .copy_from_slice(&self.coupler.void_fraction.alpha_f);
        if self.flow.steps == 0 {
            // The bed was on the roof before the wind: the no-snow precursor's alpha_F = 1 must
            // not enter d(alpha_F)/dt of Eq. (1) as the bed appearing within one step. That
            // mass sink of (1 - 0.44)/dt_cfd in every bed cell drove a cell Courant number of 34
            // at the first spin-up step of Case 1. Later steps see only real changes.
            self.flow.alpha_f_old.copy_from_slice(&self.flow.alpha_f);
        }
        self.coupler
            .update_pressure_gradient(&self.grid, &self.flow.p)
            .map_err(|e| num("pressure gradient", &e))?;
        let ps = ParticleState {
            x: &self.x,
            z: &self.z,
            radius: &self.r,
            v: [&self.v[0], &self.v[1], &self.v[2]],
        };
        self.coupler
            .particle_forces(&self.grid, &self.flow.u, &self.flow.w, &ps, None)
            .map_err(|e| num("particle forces", &e))?;
        let dt_cfd = self.dt_cfd();
        if let (true, Some(drw)) = (move_particles, self.dispersion.as_mut()) {
            // The walk needs k, epsilon and the eddy crossing time at each particle: slip and
            // tau_p = m / beta from the mean-flow forces just computed; then the forces again
            // with the fluctuation held for this CFD step (the DEM sub-steps see it unchanged).
            let p = &self.world.particles;
            let n = p.len();
            let t = &mut self.turb;
            for b in [&mut t.k, &mut t.eps, &mut t.slip, &mut t.tau_p] {
                b.resize(n, 0.0);
            }
            self.coupler.at_particles(&self.flow.k, 0.0, &mut t.k);
            self.coupler.at_particles(&self.flow.eps, 0.0, &mut t.eps);
            let f = &self.coupler.forces;
            for i in 0..n {
                let rel = [
                    f.u_fluid[0][i] - self.v[0][i],
                    -self.v[1][i],
                    f.u_fluid[1][i] - self.v[2][i],
                ];
                t.slip[i] = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
                // no drag (outside the air): no crossing limit
                t.tau_p[i] = if f.beta[i] > 0.0 {
                    p.mass[i] / f.beta[i]
                } else {
                    0.0
                };
            }
            drw.sync_ids(&p.id);
            drw.update(dt_cfd, &t.k, &t.eps, Some((&t.slip, &t.tau_p)))
                .map_err(|e| num("turbulent dispersion", &e))?;
            // grains held in the bed feel no fluctuation (BedScreening)
            t.contacts.update(
                &p.pos,
                &p.radius,
                &self.world.walls,
                self.world.config.domain.span_m,
            );
            drw.screened_fluct(
                &self.coupler.void_fraction.alpha_f_particle,
                &t.contacts.touching,
                &mut t.fluct,
            )
            .map_err(|e| num("turbulent dispersion", &e))?;
            let [fx, fy, fz] = &t.fluct;
            self.coupler
                .particle_forces(
                    &self.grid,
                    &self.flow.u,
                    &self.flow.w,
                    &ps,
                    Some([fx, fy, fz]),
                )
                .map_err(|e| num("particle forces", &e))?;
        }
        let f = &self.coupler.forces;
        if move_particles {
            // Drag held over the n DEM sub-steps overshoots when beta dt_cfd / m is large.
            DragGuard::default()
                .check(&f.beta, &self.world.particles.mass, dt_cfd)
                .into_result(step_no)
                .map_err(|e| num("drag guard", &e))?;
        }
        for (i, fe) in self.world.particles.f_ext.iter_mut().enumerate() {
            *fe = [
                f.drag[0][i] + f.pressure[0][i],
                f.drag[1][i],
                f.drag[2][i] + f.pressure[1][i],
            ];
        }
        let ex = self
            .coupler
            .exchange(&self.grid, &self.flow.u, &self.flow.w)
            .map_err(|e| num("momentum exchange", &e))?;
        self.fill_sources();
        let drag = ex.particle_drag;
        let imbalance = {
            let (dx, dz) = (
                drag[0] + ex.air_source[0] + ex.lost[0],
                drag[1] + ex.air_source[1] + ex.lost[1],
            );
            let scale = drag[0].abs() + drag[1].abs();
            if scale > 0.0 {
                (dx.abs() + dz.abs()) / scale
            } else {
                0.0
            }
        };
        self.timings.coupling_s += t_c.elapsed().as_secs_f64();

        let t_a = Instant::now();
        let rep = self
            .solver
            .step(&mut self.flow, dt_cfd)
            .map_err(|e| num("air", &e))?;
        // The transient air never diverges at large steps, it silently loses accuracy (the
        // stability map, validation/stability/stability-cfd.md): refuse such a step by name.
        check_courant(rep.cfl, MAX_COURANT, step_no, dt_cfd).map_err(|e| num("air", &e))?;
        self.timings.air_s += t_a.elapsed().as_secs_f64();

        if !move_particles {
            return Ok(());
        }
        let t_d = Instant::now();
        for _ in 0..self.n_sub {
            self.world
                .step()
                .map_err(|e| StageError::numerical(format!("{e} (during CFD step {step_no})")))?;
        }
        if let Some(inflow) = self.inflow.as_mut() {
            let (lo, hi) = (inflow.params.box_min, inflow.params.box_max);
            let reach =
                inflow.params.d_mean_m + 2.0 * inflow.params.d_trunc_sigma * inflow.params.d_std_m;
            let p = &self.world.particles;
            self.occupied.clear();
            for i in 0..p.len() {
                let c = p.pos[i];
                if c[0] > lo[0] - reach
                    && c[0] < hi[0] + reach
                    && c[2] > lo[2] - reach
                    && c[2] < hi[2] + reach
                {
                    self.occupied.push([c[0], c[1], c[2], p.radius[i]]);
                }
            }
            inflow.step_clear_of(dt_cfd, &mut self.inserted, &self.occupied);
            let ins = &self.inserted;
            for j in 0..ins.len() {
                let id = self
                    .world
                    .add_particle(
                        [ins.x[j], ins.y[j], ins.z[j]],
                        ins.radius[j],
                        PARTICLE_MATERIAL,
                    )
                    .map_err(|e| num("inflow", &e))?;
                let _ = id;
            }
            if !ins.is_empty() {
                self.world.invalidate();
            }
        }
        self.timings.dem_s += t_d.elapsed().as_secs_f64();
        self.clock.coupling_counter += 1;
        self.clock.step += self.n_sub as u64;
        self.clock.time_s = self.clock.coupling_counter as f64 * dt_cfd;
        self.record(imbalance, drag[0], rep.cfl);
        Ok(())
    }

    /// The air's momentum source per unit volume from the exchange's face forces.
    fn fill_sources(&mut self) {
        let src = &mut self.flow.source;
        self.coupler.exchange.per_unit_volume(
            &self.grid,
            &mut src.u_explicit,
            &mut src.u_beta,
            &mut src.w_explicit,
            &mut src.w_beta,
        );
    }

    /// Counts of the particle balance: (on roof, airborne, removed, inserted); on the roof by
    /// [`Roof::holds`], airborne every other grain still in the domain.
    pub fn balance(&mut self) -> (u64, u64, u64, u64) {
        let p = &self.world.particles;
        self.balance_contacts.update(
            &p.pos,
            &p.radius,
            &self.world.walls,
            self.world.config.domain.span_m,
        );
        let touching = &self.balance_contacts.touching;
        let on_roof = (0..p.len())
            .filter(|&i| self.roof.holds(p.pos[i], p.vel[i], touching[i]))
            .count() as u64;
        let inserted = self.inflow.as_ref().map_or(0, |f| f.inserted_total());
        (
            on_roof,
            p.len() as u64 - on_roof,
            self.world.removed - self.removed_before,
            inserted,
        )
    }

    pub fn initial_particles(&self) -> u64 {
        self.initial
    }

    fn record(&mut self, imbalance: f64, drag_x: f64, cfl: f64) {
        let (on_roof, airborne, removed, inserted) = self.balance();
        let p = &self.world.particles;
        let ke: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.vel[i].iter().map(|v| v * v).sum::<f64>())
            .sum();
        let ke_mean = if p.is_empty() {
            0.0
        } else {
            ke / p.len() as f64
        };
        let u_max = self
            .flow
            .u
            .iter()
            .chain(&self.flow.w)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let a_min = self.flow.alpha_f.iter().fold(1.0f64, |m, &a| m.min(a));
        self.series.push(&[
            self.clock.time_s,
            on_roof as f64,
            airborne as f64,
            removed as f64,
            inserted as f64,
            ke_mean,
            u_max,
            a_min,
            imbalance,
            drag_x,
            cfl,
        ]);
    }

    /// Write the full state (stage couple) or a snapshot (stage snapshot: the same groups).
    pub fn write(
        &mut self,
        path: &Path,
        ls: &LoadedScene,
        stage: Stage,
        parent: Option<&Path>,
    ) -> Result<PathBuf, StageError> {
        let t = Instant::now();
        let mut prov = Provenance::from_scene(ls);
        if let Some(p) = parent {
            prov = prov.with_parent(p);
        }
        let w = CheckpointWriter::create(path, stage, &prov)?;
        w.save(&self.grid)?;
        w.save(&self.clock)?;
        save_dem(&w, &self.world.export_state())?;
        w.save(&self.flow)?;
        w.save(&self.series)?;
        let g = w.group("coupling")?;
        if let Some(drw) = &self.dispersion {
            save_dispersion(&w, &drw.export())?;
        }
        (|| -> hdf5::Result<()> {
            write_attr_u64(&g, "initial_particles", self.initial)?;
            write_attr_u64(&g, "removed_before", self.removed_before)?;
            write_attr_u64(&g, "dem_steps_per_cfd_step", self.n_sub as u64)?;
            write_attr_f64(&g, "dt_cfd_s", self.dt_cfd())?;
            write_attr_f64(&g, "dt_fraction", self.dt.fraction)?;
            if let Some(inflow) = &self.inflow {
                let s = inflow.export();
                let ig = w.root().group("rng")?.create_group("inflow")?;
                write_u8(
                    &ig,
                    "seed_u64_le",
                    &s.seed.to_le_bytes(),
                    "ChaCha8 seed_from_u64 seed, little endian",
                )?;
                write_attr_u64(&ig, "stream", s.stream)?;
                write_attr_u64(&ig, "word_pos_hi", (s.word_pos >> 64) as u64)?;
                write_attr_u64(&ig, "word_pos_lo", s.word_pos as u64)?;
                write_attr_f64(&ig, "carry", s.carry)?;
                write_attr_u64(&ig, "inserted_total", s.inserted_total)?;
                write_attr_u64(&ig, "deferred", s.deferred)?;
            }
            Ok(())
        })()
        .map_err(|e| w.err(e))?;
        if stage == Stage::Snapshot {
            let p = &self.world.particles;
            let view = ParticleView {
                pos: &p.pos,
                vel: &p.vel,
                radius: &p.radius,
            };
            save_view(&w, &self.grid, &self.flow, &view)?;
        }
        let out = w.commit()?;
        if stage == Stage::Snapshot {
            write_snapshot_xdmf(
                &out,
                &self.grid,
                self.world.particles.len(),
                self.clock.time_s,
            )
            .and_then(|_| {
                let dir = out.parent().unwrap_or(Path::new("."));
                crate::checkpoint::write_series_xdmf(dir, SNAP)
            })
            .map_err(|e| StageError {
                code: 1,
                message: format!("{}: {e}", out.display()),
            })?;
        } else {
            write_field_xdmf(&out, &self.grid)?;
        }
        self.timings.io_s += t.elapsed().as_secs_f64();
        Ok(out)
    }
}

/// Append this invocation's stretch of simulated time (from `t0_s`, CFD step `start_counter`)
/// and what it cost to the run's cost log.
fn log_cost(
    dir: &Path,
    run: &CoupledRun,
    t0_s: f64,
    start_counter: u64,
    wall_s: f64,
) -> Result<(), StageError> {
    let t = &run.timings;
    let row = cost::CostRow {
        t_start_s: t0_s,
        t_end_s: run.clock.time_s,
        wall_s,
        dem_s: t.dem_s,
        air_s: t.air_s,
        coupling_s: t.coupling_s,
        io_s: t.io_s,
        dem_steps: (run.clock.coupling_counter - start_counter) * run.n_sub as u64,
        threads: rayon::current_num_threads(),
    };
    cost::append(dir, &row).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", dir.join(cost::COST_LOG).display()),
    })
}

/// Summary of a coupled run.
#[derive(Clone, Debug)]
pub struct CoupleSummary {
    pub cfd_steps: u64,
    /// Simulated time at which this invocation started (0, or the resumed checkpoint's) and
    /// at which it ended [s].
    pub start_time_s: f64,
    pub time_s: f64,
    pub wall_s: f64,
    pub timings: Timings,
    pub balance: (u64, u64, u64, u64),
    pub initial: u64,
    pub last_checkpoint: PathBuf,
    pub dt: TimeStep,
    pub n_sub: u32,
    /// DEM steps taken and neighbour-list rebuilds made by this invocation (a rebuild is due
    /// when any particle moved half its own skin, `dem.skin_horizon_steps`).
    pub dem_steps: u64,
    pub neighbour_rebuilds: u64,
}

/// Load run/flow0.h5, computing it first if absent or written for other [air]/[inlet]/mesh keys
/// (the no-snow air depends on nothing else, so it is recomputed, not refused).
pub fn load_or_compute_flow0(
    ls: &LoadedScene,
    grid: &Grid,
    mesh_path: &Path,
    dir: &Path,
    quiet: bool,
) -> Result<FlowState, StageError> {
    let p = dir.join(FLOW0);
    if p.exists() {
        let r = CheckpointReader::open(&p, &[Stage::Flow])?;
        match r.require_keys(ls, Scope::Flow) {
            Ok(()) => return Ok(r.restore()?),
            Err(e @ crate::checkpoint::CheckpointError::WrongKeys { .. }) => {
                eprintln!("{e}\ncouple: computing the no-snow air again");
            }
            Err(e) => return Err(e.into()),
        }
    }
    Ok(flow_only(ls, grid, mesh_path, dir, quiet)?.1)
}

pub fn run(
    ls: &LoadedScene,
    grid: &Grid,
    mesh_path: &Path,
    bed: &Path,
    opt: &CoupleOptions,
    stop: &AtomicBool,
) -> Result<CoupleSummary, StageError> {
    let dir = &opt.output_dir;
    preflight::output_folder("--output", dir, false)?;
    let resume_from = match opt.resume.as_deref() {
        None => None,
        Some("auto") => {
            let a = super::resume::auto(
                ls,
                dir,
                Stage::Couple,
                Scope::Run,
                &[CKPT, SNAP],
                &["diagnostics.csv", crate::diagnostics::cost::COST_LOG],
            )?;
            super::resume::report("couple", dir, &a);
            a.path()
        }
        Some(p) => Some(PathBuf::from(p)),
    };
    let started = Instant::now();
    let c = &ls.scene.couple;
    let mut parent: PathBuf;
    let mut run = match &resume_from {
        Some(p) => {
            parent = p.clone();
            let r = CoupledRun::resume(ls, grid, p, opt)?;
            preflight::until(opt.until_s, r.clock.time_s, r.dt_cfd())?;
            r
        }
        None => {
            preflight::until(opt.until_s, 0.0, 0.0)?;
            parent = bed.to_path_buf();
            let mut r = CoupledRun::start(
                ls,
                grid,
                bed,
                || load_or_compute_flow0(ls, grid, mesh_path, dir, opt.quiet),
                opt,
            )?;
            r.spin_up(c.spinup_time_s)?;
            r.write(&numbered_path(dir, SNAP, 0), ls, Stage::Snapshot, Some(bed))?;
            r
        }
    };
    let end = opt.until_s.unwrap_or(c.end_time_s);
    let dt_cfd = run.dt_cfd();
    let n_end = (end / dt_cfd - 1e-9).ceil().max(0.0) as u64;
    let every = |interval: f64| ((interval / dt_cfd).round() as u64).max(1);
    let (snap_every, ckpt_every) = (every(c.snapshot_interval_s), every(c.checkpoint_interval_s));
    let bar = Progress::new(n_end, "couple", opt.quiet);
    bar.set_position(run.clock.coupling_counter);
    let start_counter = run.clock.coupling_counter;
    let mut last_ckpt = resume_from.clone().unwrap_or_default();
    let t_sim0 = run.clock.time_s;
    while run.clock.coupling_counter < n_end {
        run.advance()?;
        let n = run.clock.coupling_counter;
        bar.set_position(n);
        let rate = (run.clock.time_s - t_sim0) / started.elapsed().as_secs_f64().max(1e-9);
        bar.set_message(&format!(
            "t = {:.4} s, {:.2e} sim s / wall s",
            run.clock.time_s, rate
        ));
        if n % snap_every == 0 || n == n_end {
            run.write(
                &numbered_path(dir, SNAP, n),
                ls,
                Stage::Snapshot,
                Some(&parent),
            )?;
        }
        let stopping = stop.load(Ordering::Relaxed);
        let budget = opt
            .max_cfd_steps_now
            .is_some_and(|b| n - start_counter >= b);
        if n % ckpt_every == 0 || n == n_end || stopping || budget {
            let p = numbered_path(dir, CKPT, n);
            run.write(&p, ls, Stage::Couple, Some(&parent))?;
            prune_old(dir, CKPT, c.keep_checkpoints as usize).map_err(|e| StageError {
                code: 1,
                message: format!("{}: {e}", dir.display()),
            })?;
            parent = p.clone();
            last_ckpt = p.clone();
            if stopping || budget {
                bar.finish();
                log_cost(
                    dir,
                    &run,
                    t_sim0,
                    start_counter,
                    started.elapsed().as_secs_f64(),
                )?;
                let why = if stopping {
                    "stopped by signal"
                } else {
                    "CFD step budget reached"
                };
                return Err(StageError::signal(format!(
                    "{why} at t = {:.5} s (CFD step {n}); checkpoint {}",
                    run.clock.time_s,
                    p.display()
                )));
            }
        }
    }
    bar.finish();
    log_cost(
        dir,
        &run,
        t_sim0,
        start_counter,
        started.elapsed().as_secs_f64(),
    )?;
    run.series
        .write_csv(&dir.join("diagnostics.csv"))
        .map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", dir.display()),
        })?;
    Ok(CoupleSummary {
        cfd_steps: run.clock.coupling_counter,
        start_time_s: t_sim0,
        time_s: run.clock.time_s,
        wall_s: started.elapsed().as_secs_f64(),
        timings: run.timings,
        balance: run.balance(),
        initial: run.initial,
        last_checkpoint: last_ckpt,
        dt: run.dt.clone(),
        n_sub: run.n_sub,
        dem_steps: (run.clock.coupling_counter - start_counter) * run.n_sub as u64,
        neighbour_rebuilds: run.world.neighbour_rebuilds(),
    })
}
