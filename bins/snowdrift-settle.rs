//! Stage 2: fill the lower roof to h0 and settle the snow bed in DEM alone -> bed.h5.

use clap::Parser;
use snowdrift::checkpoint::{CheckpointReader, Stage};
use snowdrift::cli::{finish, init_threads, stop_flag, StageError};
use snowdrift::mesh::Grid;
use snowdrift::scene::Scene;
use snowdrift::stages::{dem_setup, settle};
use std::path::PathBuf;
use std::process::ExitCode;

/// Fill the lower roof with snow grains to the scene's initial depth and let them come to rest
/// under gravity (DEM alone). Writes restart files every `settle.checkpoint_every_steps` steps into
/// `<output stem>-restart/`, and one on SIGTERM/SIGUSR1 (then exits 75).
#[derive(Parser, Debug)]
#[command(name = "snowdrift-settle", version)]
struct Args {
    /// Scene file (TOML).
    #[arg(long)]
    scene: PathBuf,
    /// Mesh checkpoint from snowdrift-mesh (its scene must match).
    #[arg(long)]
    mesh: PathBuf,
    /// Output bed checkpoint.
    #[arg(short, long, default_value = "bed.h5")]
    output: PathBuf,
    /// DEM time step as a fraction of the Rayleigh step (overrides dem.dt_fraction; default: the
    /// stability analysis' safe fraction).
    #[arg(long)]
    dt_fraction: Option<f64>,
    /// Accept a dt fraction above the critical one (for stability studies).
    #[arg(long)]
    allow_unstable: bool,
    /// Continue from a restart file, or `auto` for the latest in `<output stem>-restart/`.
    #[arg(long)]
    resume: Option<String>,
    /// Stop after this many steps, writing a restart file and exiting 75 (for tests and for
    /// splitting a run across jobs).
    #[arg(long)]
    max_steps: Option<u64>,
    /// Settle at most to this simulated time [s] instead of settle.max_time_s (not part of the
    /// scene, so a restart of the same scene can take it). On reaching it the state is written
    /// to the output with `converged = 0` and the stage exits 3, as at settle.max_time_s.
    #[arg(long)]
    max_time_s: Option<f64>,
    /// Validate the inputs, print the particle count and the time step, and exit.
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
    let table = dem_setup::material_table(&scene.scene)?;
    let dt = dem_setup::time_step(&scene, &table, a.dt_fraction, a.allow_unstable)?;
    if a.dry_run || !a.quiet {
        println!("{}", settle::describe(&scene, &dt));
    }
    snowdrift::stages::preflight::output_file("-o", &a.output, a.dry_run)?;
    if a.dry_run {
        return Ok(());
    }
    let stop = stop_flag()?;
    let opt = settle::SettleOptions {
        output: a.output.clone(),
        dt_fraction: a.dt_fraction,
        allow_unstable: a.allow_unstable,
        resume: a.resume.clone(),
        quiet: a.quiet,
        max_steps_now: a.max_steps,
        max_time_s: a.max_time_s,
    };
    let started = std::time::Instant::now();
    let s = settle::run(&scene, &grid, &a.mesh, &opt, &stop)?;
    if !a.quiet {
        let secs = started.elapsed().as_secs_f64();
        println!(
            "{} after {} steps ({:.4} s simulated, {:.1} s wall, {:.3e} particle-steps/s): {} particles on the roof \
             ({} filled, {} fell off), surface {:.4} m, solid fraction {:.3} (core {:.3}), coordination {:.2}, \
             KE/particle {:.2e} J -> {}",
            if s.converged { "settled" } else { "NOT settled (max time reached)" },
            s.steps,
            s.time_s,
            secs,
            s.bed.n_particles as f64 * s.steps_this_run as f64 / secs.max(1e-9),
            s.bed.n_particles,
            s.n_filled,
            s.removed_off_roof,
            s.bed.surface_mean_m,
            s.bed.solid_fraction_bulk,
            s.bed.solid_fraction_core,
            s.bed.coordination,
            s.bed.ke_per_particle_j,
            s.output.display()
        );
    }
    if !s.converged {
        return Err(StageError::numerical(format!(
            "the bed did not come to rest within {} = {} s (KE/particle {:.2e} J, threshold {:.2e} J); \
             {} holds the state",
            if a.max_time_s.is_some() { "--max-time-s" } else { "settle.max_time_s" },
            a.max_time_s.unwrap_or(scene.scene.settle.max_time_s), s.bed.ke_per_particle_j,
            scene.scene.settle.ke_threshold_j * snowdrift::stages::dem_setup::coarse_grain(&scene.scene).grains_per_parcel(),
            s.output.display()
        )));
    }
    Ok(())
}

fn main() -> ExitCode {
    finish("snowdrift-settle", run(Args::parse()))
}
