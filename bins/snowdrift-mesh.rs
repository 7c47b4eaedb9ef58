//! Stage 1: the graded structured grid of the stepped-roof scene -> mesh.h5 (+ mesh.xmf).

use clap::Parser;
use snowdrift::checkpoint::{CheckpointWriter, Provenance, Stage};
use snowdrift::cli::{finish, init_threads, StageError};
use snowdrift::mesh;
use snowdrift::scene::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

/// Generate the graded 2D grid of a scene's stepped flat roof, with the building masked solid and
/// the boundary patches (inlet, outlet, ground, top, building) tagged.
#[derive(Parser, Debug)]
#[command(name = "snowdrift-mesh", version)]
struct Args {
    /// Scene file (TOML).
    #[arg(long)]
    scene: PathBuf,
    /// Output mesh checkpoint (HDF5); an XDMF sidecar is written beside it.
    #[arg(short, long, default_value = "mesh.h5")]
    output: PathBuf,
    /// Validate the scene, print the cell count and the spacing, and write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
}

fn run(a: Args) -> Result<(), StageError> {
    init_threads(a.threads)?;
    let scene = Scene::load(&a.scene)?;
    let grid = mesh::build_stepped_roof(&scene.scene);
    let st = mesh::stats(&grid);
    if !a.quiet || a.dry_run {
        println!(
            "cells: {} x {} = {} ({} fluid); dx {:.4}..{:.4} m, dz {:.4}..{:.4} m; max adjacent ratio x {:.3}, z {:.3}",
            st.nx, st.nz, st.nx * st.nz, st.fluid_cells, st.min_dx, st.max_dx, st.min_dz, st.max_dz, st.max_ratio_x, st.max_ratio_z
        );
    }
    if st.max_ratio_x > mesh::MAX_ADJACENT_RATIO || st.max_ratio_z > mesh::MAX_ADJACENT_RATIO {
        return Err(StageError::bad_input(format!(
            "{}: the grading cannot keep adjacent cells within a ratio of 1.2 (x {:.3}, z {:.3}); lower mesh.growth_ratio",
            a.scene.display(),
            st.max_ratio_x,
            st.max_ratio_z
        )));
    }
    snowdrift::stages::preflight::output_file("-o", &a.output, a.dry_run)?;
    if a.dry_run {
        return Ok(());
    }
    let w = CheckpointWriter::create(&a.output, Stage::Mesh, &Provenance::from_scene(&scene))?;
    w.save(&grid)?;
    let path = w.commit()?;
    let xmf = mesh::write_xdmf(&path, &grid, &[]).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", path.display()),
    })?;
    if !a.quiet {
        println!("wrote {} and {}", path.display(), xmf.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    finish("snowdrift-mesh", run(Args::parse()))
}
