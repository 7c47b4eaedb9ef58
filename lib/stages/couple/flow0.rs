//! The no-snow air of a coupled run: computed and written as run/flow0.h5, or read back.

use super::*;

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
    use crate::checkpoint::write_attr_str;
    use crate::stages::air;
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
        write_attr_str(root, "steady_monitor_rule", crate::stages::air::STEADY_RULE)?;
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

pub(super) fn write_field_xdmf(h5: &Path, grid: &Grid) -> Result<(), StageError> {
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
