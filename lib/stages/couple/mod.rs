//! The coupled CFD-DEM run (Sect. 2.3, 3.6, Fig. 4): the converged no-snow air, then per CFD step
//! (1) void fraction from the particles (Eqs. 13-14), (2) drag, pressure-gradient force and
//! buoyancy on each particle (Eqs. 6-9) from the air of this step, (3) the reaction on the air from
//! the same kernel weights (Eq. 5), (4) one transient air step with alpha_F in its equations
//! (Eqs. 1, 3), (5) n DEM steps with the fluid forces held, (6) inflow (input modes 2 and 3).
//! Forces on both sides are those of one instant, so momentum balances to round-off over the step.
//!
//! This file drives a run (`run`: resume or start, step to the end, snapshots, checkpoints, the
//! cost log); `flow0.rs` computes or reads the no-snow air, `setup.rs` makes, restores and writes
//! the run's state, `step.rs` is the coupled step itself.

use super::dem_setup::{self, TimeStep, PARTICLE_MATERIAL};
use super::preflight;
use crate::cfd::error::{check_courant, MAX_COURANT};
use crate::cfd::{atmospheric_solver, CfdSolver, FlowState, Settings, TurbulenceModulation};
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

mod flow0;
mod setup;
mod step;

use flow0::write_field_xdmf;
pub use flow0::{flow_only, load_or_compute_flow0};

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
        // Inflow particles due by n_t t but not yet placed, the insertion box being full: a
        // case whose inflow cannot keep up shows it here rather than inserting fewer silently.
        ("inflow_owed", "1"),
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
            modulation: TurbulenceModulation::from_name(&ls.scene.couple.turbulence_modulation)
                .map_err(|e| {
                    StageError::bad_input(format!(
                        "{}: [couple] turbulence_modulation: {e}",
                        ls.path.display()
                    ))
                })?,
            ..Settings::default()
        },
    )
    .map_err(|e| StageError::bad_input(format!("{}: [air]: {e}", ls.path.display())))
}

/// Where the snow is: the snow-covered roof surfaces, for the particle balance.
#[derive(Clone, Debug)]
struct Roof {
    /// (x0, x1, z, ceiling) of each snow-covered surface [m]: over it and below the top of
    /// what rises at its leeward end (the higher roof, a parapet; no limit past an open edge).
    surfaces: Vec<[f64; 4]>,
    resting_speed: f64,
}

impl Roof {
    fn of(ls: &LoadedScene) -> Self {
        Roof {
            surfaces: ls
                .scene
                .geometry
                .snow_surfaces()
                .iter()
                .map(|r| [r.x0_m, r.x1_m, r.z_m, r.ceiling_m])
                .collect(),
            resting_speed: ls.scene.profile.resting_speed_m_s,
        }
    }
    /// On a snow-covered roof: over it, below its ceiling, and either in contact with a grain or
    /// a wall (held in the bed, also while it creeps under the wind) or slower than the resting
    /// speed. A grain in flight over the roof is airborne.
    fn holds(&self, p: [f64; 3], v: [f64; 3], touching: bool) -> bool {
        let speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        self.surfaces
            .iter()
            .any(|&[x0, x1, z, top]| p[0] >= x0 && p[0] <= x1 && p[2] > z && p[2] < top)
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

/// Where the cost log's last row of this invocation ended: simulated time, wall time since the
/// invocation started, the phase timings and the CFD step counter then.
struct CostMark {
    t_s: f64,
    wall_s: f64,
    timings: Timings,
    counter: u64,
}

impl CostMark {
    /// The mark at `run`'s present state, `wall_s` into the invocation, its phases at `timings`.
    fn at(run: &CoupledRun, wall_s: f64, timings: Timings) -> Self {
        CostMark {
            t_s: run.clock.time_s,
            wall_s,
            timings,
            counter: run.clock.coupling_counter,
        }
    }
}

/// Append to the cost log the stretch of simulated time since `mark` (nothing if none), and
/// move the mark. Called right after every checkpoint, so that a run killed without warning (a
/// session's or a job's hard end) keeps the cost of everything up to the checkpoint it resumes
/// from, but for a kill between the checkpoint's rename and its row (one stretch unlogged, never
/// one logged twice).
fn log_cost(
    dir: &Path,
    run: &CoupledRun,
    mark: &mut CostMark,
    wall_s: f64,
) -> Result<(), StageError> {
    if run.clock.coupling_counter == mark.counter {
        return Ok(());
    }
    let (t, m) = (&run.timings, &mark.timings);
    let row = cost::CostRow {
        t_start_s: mark.t_s,
        t_end_s: run.clock.time_s,
        wall_s: wall_s - mark.wall_s,
        dem_s: t.dem_s - m.dem_s,
        air_s: t.air_s - m.air_s,
        coupling_s: t.coupling_s - m.coupling_s,
        io_s: t.io_s - m.io_s,
        dem_steps: (run.clock.coupling_counter - mark.counter) * run.n_sub as u64,
        threads: rayon::current_num_threads(),
    };
    cost::append(dir, &row).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", dir.join(cost::COST_LOG).display()),
    })?;
    *mark = CostMark::at(run, wall_s, run.timings);
    Ok(())
}

/// What a run leaves beside its last checkpoint, whether it ended or was stopped: the cost of
/// the stretch since the last logged one, and the diagnostics up to that checkpoint (a batch
/// job's log and the folder agree).
fn close_out(
    dir: &Path,
    run: &CoupledRun,
    mark: &mut CostMark,
    wall_s: f64,
) -> Result<(), StageError> {
    log_cost(dir, run, mark, wall_s)?;
    run.series
        .write_csv(&dir.join("diagnostics.csv"))
        .map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", dir.display()),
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
    /// Inflow particles due but not placed at the end (the insertion box was full).
    pub inflow_owed: u64,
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
    // The phase clocks start at zero with the invocation, so the first row holds the spin-up
    // and the first snapshot in its phases as in its wall time.
    let mut mark = CostMark::at(&run, 0.0, Timings::default());
    while run.clock.coupling_counter < n_end {
        run.advance()?;
        let n = run.clock.coupling_counter;
        bar.set_position(n);
        if bar.is_shown() {
            let rate = (run.clock.time_s - t_sim0) / started.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(&format!(
                "t = {:.4} s, {:.2e} sim s / wall s",
                run.clock.time_s, rate
            ));
        }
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
            log_cost(dir, &run, &mut mark, started.elapsed().as_secs_f64())?;
            if stopping || budget {
                bar.finish();
                close_out(dir, &run, &mut mark, started.elapsed().as_secs_f64())?;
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
    close_out(dir, &run, &mut mark, started.elapsed().as_secs_f64())?;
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
        inflow_owed: run.inflow.as_ref().map_or(0, |i| i.deferred()),
    })
}
