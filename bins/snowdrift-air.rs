//! The no-snow air per turbulence model (issue 4 validation): for a scene and mesh, the steady
//! flow with each model -> DIR/air-models.csv, DIR/air-models.md, DIR/u-<model>.svg/png, with the
//! wind tunnel's -0.4 and, when committed OpenFOAM results exist for this mesh, the comparison.

use clap::Parser;
use snowdrift::checkpoint::{CheckpointReader, Stage};
use snowdrift::cli::{finish, init_threads, StageError};
use snowdrift::mesh::Grid;
use snowdrift::scene::Scene;
use snowdrift::stages::air;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(name = "snowdrift-air", version)]
struct Args {
    /// Scene file (TOML).
    #[arg(long)]
    scene: PathBuf,
    /// Mesh checkpoint from snowdrift-mesh.
    #[arg(long)]
    mesh: PathBuf,
    /// Output directory.
    #[arg(short, long, default_value = "air")]
    output: PathBuf,
    /// Comma-separated turbulence models.
    #[arg(
        long,
        default_value = "realizable_ke,standard_ke,kato_launder,k_omega_sst"
    )]
    models: String,
    /// Folder of committed OpenFOAM results (<Model>.json, <Model>_profiles.csv).
    #[arg(long, default_value = "benches/peers/openfoam/results")]
    peers: PathBuf,
    /// Exit 1 when a model with an OpenFOAM result on this mesh is not within 10 % of it.
    #[arg(long)]
    strict: bool,
    /// Run each model until its residuals are below the tolerance as well as steady by the
    /// criterion (drag, min u/U0, reattachment and step vortex each within 0.5 % over the last
    /// 10 % of iterations); by default a solve stops at the criterion.
    #[arg(long)]
    to_residual: bool,
    /// Validate the inputs, print the models and cells, and exit.
    #[arg(long)]
    dry_run: bool,
    #[arg(long)]
    quiet: bool,
    /// Off a terminal (batch jobs, logs): a progress line every this many seconds, with the
    /// position, rate, ETA and state; 0 for none.
    #[arg(long, default_value_t = 60.0, value_name = "SECONDS")]
    log_every: f64,
    /// Worker threads (default: one per core).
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
    let models: Vec<String> = a.models.split(',').map(|m| m.trim().to_string()).collect();
    for m in &models {
        snowdrift::cfd::Turbulence::from_name(m).map_err(StageError::bad_input)?;
    }
    if a.dry_run || !a.quiet {
        println!(
            "cells {} x {}; models {}",
            grid.nx(),
            grid.nz(),
            models.join(", ")
        );
    }
    snowdrift::stages::preflight::output_folder("-o", &a.output, a.dry_run)?;
    if a.dry_run {
        return Ok(());
    }
    let rows = air::compare_models(
        &scene,
        &grid,
        &models,
        &a.peers,
        &a.output,
        a.quiet,
        a.to_residual,
    )?;
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.agreement().is_some_and(|(_, _, ok)| !ok))
        .map(|r| r.model.as_str())
        .collect();
    if !a.quiet {
        println!(
            "wrote {}/air-models.csv and air-models.md{}",
            a.output.display(),
            if failed.is_empty() {
                String::new()
            } else {
                format!("; not within 10 % of OpenFOAM: {}", failed.join(", "))
            }
        );
    }
    if a.strict && !failed.is_empty() {
        return Err(StageError {
            code: 1,
            message: format!("not within 10 % of OpenFOAM: {}", failed.join(", ")),
        });
    }
    Ok(())
}

fn main() -> ExitCode {
    finish("snowdrift-air", run(Args::parse()))
}
