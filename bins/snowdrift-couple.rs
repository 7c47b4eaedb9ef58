//! Stage 3: the coupled CFD-DEM run -> run/flow0.h5, run/snap-<n>.h5, run/ckpt-<n>.h5.

use clap::Parser;
use snowdrift::checkpoint::{CheckpointReader, Stage};
use snowdrift::cli::{finish, init_threads, stop_flag, StageError};
use snowdrift::mesh::Grid;
use snowdrift::scene::Scene;
use snowdrift::scene::{LoadedScene, Scope};
use snowdrift::stages::{couple, dem_setup, preflight, resume};
use std::path::PathBuf;
use std::process::ExitCode;

/// Two-way coupled snow drift: the converged no-snow air (run/flow0.h5, computed if absent), then
/// the air and the settled bed together until the end time. Snapshots every
/// couple.snapshot_interval_s, rotating restart checkpoints every couple.checkpoint_interval_s and
/// on SIGTERM/SIGUSR1 (then exit 75; see pipelines/slurm/couple.sbatch).
#[derive(Parser, Debug)]
#[command(name = "snowdrift-couple", version)]
struct Args {
    /// Scene file (TOML).
    #[arg(long)]
    scene: PathBuf,
    /// Mesh checkpoint from snowdrift-mesh.
    #[arg(long)]
    mesh: PathBuf,
    /// Settled bed from snowdrift-settle (not needed with --flow-only).
    #[arg(long)]
    bed: Option<PathBuf>,
    /// Output directory for flow0.h5, snapshots, checkpoints and diagnostics.csv.
    #[arg(short, long, default_value = "run")]
    output: PathBuf,
    /// Simulated end time [s] (overrides couple.end_time_s).
    #[arg(long)]
    until: Option<f64>,
    /// Compute and write the converged no-snow air (flow0.h5) only.
    #[arg(long)]
    flow_only: bool,
    /// Continue from a checkpoint, or `auto` for the latest ckpt-*.h5 in the output directory.
    #[arg(long)]
    resume: Option<String>,
    /// DEM time step as a fraction of the Rayleigh step (default: the stability analysis' safe one).
    #[arg(long)]
    dt_fraction: Option<f64>,
    /// Accept a dt fraction above the critical one.
    #[arg(long)]
    allow_unstable: bool,
    /// Stop after this many CFD steps with a checkpoint and exit 75.
    #[arg(long)]
    max_cfd_steps: Option<u64>,
    /// Validate the inputs, print the time steps and the sizes, and exit.
    #[arg(long)]
    dry_run: bool,
    /// No progress bar or summary.
    #[arg(long)]
    quiet: bool,
    /// Off a terminal (batch jobs, logs): a progress line every this many seconds, with the
    /// position, rate, ETA and state; 0 for none.
    #[arg(long, default_value_t = 60.0, value_name = "SECONDS")]
    log_every: f64,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
}

fn run(a: Args) -> Result<(), StageError> {
    init_threads(a.threads)?;
    if !(a.log_every >= 0.0 && a.log_every.is_finite()) {
        return Err(StageError::bad_input(format!(
            "--log-every {}: allowed values are seconds, 0 or more",
            a.log_every
        )));
    }
    snowdrift::report::progress::configure(a.quiet, a.log_every);
    let scene = Scene::load(&a.scene)?;
    let r = CheckpointReader::open(&a.mesh, &[Stage::Mesh])?;
    r.require_keys(&scene, snowdrift::scene::Scope::Mesh)?;
    let grid: Grid = r.restore()?;
    drop(r);
    preflight::until(a.until, 0.0, 0.0)?;
    let table = dem_setup::material_table(&scene.scene)?;
    let dt = dem_setup::time_step(&scene, &table, a.dt_fraction, a.allow_unstable)?;
    let n_sub = scene.scene.couple.dem_steps_per_cfd_step;
    if a.dry_run {
        dry_run(&a, &scene, &grid, table, &dt)?;
    }
    if a.dry_run || !a.quiet {
        println!(
            "cells {} x {}; DEM dt {:.3e} s ({:.4} T_R, {}); CFD dt {:.3e} s ({} DEM steps); end {} s",
            grid.nx(),
            grid.nz(),
            dt.dt_s,
            dt.fraction,
            dt.origin,
            dt.dt_s * n_sub as f64,
            n_sub,
            a.until.unwrap_or(scene.scene.couple.end_time_s)
        );
    }
    if a.dry_run {
        return Ok(());
    }
    if a.flow_only {
        preflight::output_folder("--output", &a.output, false)?;
        couple::flow_only(&scene, &grid, &a.mesh, &a.output, a.quiet)?;
        return Ok(());
    }
    let bed = a
        .bed
        .clone()
        .ok_or_else(|| StageError::bad_input("--bed is required unless --flow-only is given"))?;
    let stop = stop_flag()?;
    let opt = couple::CoupleOptions {
        output_dir: a.output.clone(),
        until_s: a.until,
        resume: a.resume.clone(),
        dt_fraction: a.dt_fraction,
        allow_unstable: a.allow_unstable,
        quiet: a.quiet,
        max_cfd_steps_now: a.max_cfd_steps,
    };
    let s = couple::run(&scene, &grid, &a.mesh, &bed, &opt, &stop)?;
    if s.inflow_owed > 0 {
        eprintln!(
            "couple: warning: the inflow is {} particles short of couple.inflow_rate_per_s x t \
             (its insertion box was full; they are placed as room appears, column inflow_owed \
             of diagnostics.csv)",
            s.inflow_owed
        );
    }
    if !a.quiet {
        let t = s.timings;
        let (on_roof, airborne, removed, inserted) = s.balance;
        println!(
            "coupled run from t = {:.4} s to t = {:.4} s (CFD step {}) in {:.1} s wall ({:.1} wall s per simulated s): DEM {:.1} s ({} steps, {} neighbour rebuilds), air {:.1} s, \
             coupling {:.1} s, I/O {:.1} s; particles on roof {on_roof}, airborne {airborne}, removed {removed}, inserted {inserted} \
             (initial {}); last checkpoint {}",
            s.start_time_s,
            s.time_s,
            s.cfd_steps,
            s.wall_s,
            s.wall_s / (s.time_s - s.start_time_s).max(1e-12),
            t.dem_s,
            s.dem_steps,
            s.neighbour_rebuilds,
            t.air_s,
            t.coupling_s,
            t.io_s,
            s.initial,
            s.last_checkpoint.display()
        );
    }
    Ok(())
}

/// Everything a start would check, writing nothing: the bed (read in full), the restart that
/// `--resume` would take and `--until` against it, and the output folder.
fn dry_run(
    a: &Args,
    scene: &LoadedScene,
    grid: &Grid,
    table: snowdrift::dem::MaterialTable,
    dt: &dem_setup::TimeStep,
) -> Result<(), StageError> {
    preflight::output_folder("--output", &a.output, true)?;
    if a.flow_only {
        return Ok(());
    }
    let bed = a
        .bed
        .as_ref()
        .ok_or_else(|| StageError::bad_input("--bed is required unless --flow-only is given"))?;
    let mut world = dem_setup::empty_world(scene, grid, table, dt)?;
    preflight::bed(scene, &mut world, bed)?;
    let dt_cfd = dt.dt_s * scene.scene.couple.dem_steps_per_cfd_step as f64;
    let from = match a.resume.as_deref() {
        None => None,
        Some("auto") => {
            let r = resume::peek(scene, &a.output, Stage::Couple, Scope::Run, "ckpt")?;
            match &r {
                resume::AutoResume::Superseded(d) => eprintln!(
                    "couple --dry-run: the restarts in {} are of other keys; a start would move them to {} and start fresh",
                    a.output.display(),
                    d.display()
                ),
                other => resume::report("couple --dry-run", &a.output, other),
            }
            r.path()
        }
        Some(p) => Some(PathBuf::from(p)),
    };
    // The restart it would take: of the run's keys (auto has checked that already), and its time.
    let t0 = match &from {
        Some(p) => {
            let r = CheckpointReader::open(p, &[Stage::Couple])?;
            r.require_keys(scene, Scope::Run)?;
            r.restore::<snowdrift::checkpoint::Clock>()?.time_s
        }
        None => 0.0,
    };
    preflight::until(a.until, t0, dt_cfd)
}

fn main() -> ExitCode {
    finish("snowdrift-couple", run(Args::parse()))
}
