//! The no-snow air over the stepped roof (issue 4 validation; paper Sect. 4.7, Fig. 13): the
//! figures that compare a steady flow with OpenFOAM and the wind tunnel, the steady-state monitor
//! of the issue (drag on the building and min u/U0 over the lower roof each steady to 0.5 % over
//! the last 10 % of iterations), the u/U0 contour map, and the per-turbulence-model report
//! (`snowdrift-air`).
//!
//! Sampling is that of `benches/peers/openfoam/run.py`, so both codes are read the same way:
//! cell-centre velocities, bilinear between fluid cell centres (renormalised over the fluid
//! corners next to a wall), the line z = 1.05 H over x/H = 0..3 (601 points, x from the lower
//! roof's windward wall) and profiles from z = H to 3 H (200 points) at x/H = 0.5, 1, ..., 3.
//!
//! The stage solves and writes; the figures are computed in `cfd::roof_flow`, the monitor in
//! `cfd::steady_monitor`, the OpenFOAM comparison in `cfd::roof_peer` and the report's text in
//! `cfd::roof_report`, all re-exported here under their old paths.

use crate::cfd::roof_report::{opt, report_files};
use crate::cfd::{atmospheric_solver, CfdSolver, FlowState, Settings, SteadyReport};
use crate::cli::StageError;
use crate::mesh::Grid;
use crate::report::{self, FieldMap, Written};
use crate::scene::LoadedScene;
use std::path::Path;
use std::time::Instant;

pub use crate::cfd::roof_flow::*;
pub use crate::cfd::roof_peer::*;
pub use crate::cfd::roof_report::{Agreement, ModelRow, WIND_TUNNEL_MIN_U};
pub use crate::cfd::steady_monitor::*;

/// The models of the report, in order.
pub const MODELS: [&str; 4] = [
    "realizable_ke",
    "standard_ke",
    "kato_launder",
    "k_omega_sst",
];

/// A steady solve with the monitor; `stop_when_steady` ends it at the criterion, otherwise it
/// runs until the residuals are below the tolerance and the criterion holds, or to max_iter
/// (reaching max_iter with neither the residual tolerance nor the criterion met is an error;
/// with the residuals met and the figures still moving, `monitor.converged_at` is None).
pub struct MonitoredSolve {
    pub state: FlowState,
    pub report: SteadyReport,
    pub monitor: SteadyMonitor,
    pub wall_s: f64,
}

pub fn solve_monitored(
    ls: &LoadedScene,
    grid: &Grid,
    model: &str,
    settings: Settings,
    stop_when_steady: bool,
) -> Result<MonitoredSolve, StageError> {
    // k/eps by the settings' scheme: van Leer by default, as OpenFOAM's limitedLinear.
    let conv = settings.turbulence_convection;
    solve_monitored_display(ls, grid, model, settings, stop_when_steady, conv, false)
}

/// The solve with the convection scheme of k and epsilon given; its progress as a bar on a
/// terminal, or with `side_by_side` (solves sharing the terminal, whose bars would draw over
/// each other) as lines only.
fn solve_monitored_display(
    ls: &LoadedScene,
    grid: &Grid,
    model: &str,
    settings: Settings,
    stop_when_steady: bool,
    turbulence_convection: crate::cfd::Convection,
    side_by_side: bool,
) -> Result<MonitoredSolve, StageError> {
    let frame = RoofFrame::from_scene(ls);
    let fluid = super::adapters::fluid(ls);
    let settings = Settings {
        turbulence_convection,
        ..settings
    };
    let mut sv: CfdSolver =
        atmospheric_solver(grid, &super::adapters::inlet(ls), model, fluid, settings)
            .map_err(|e| StageError::bad_input(format!("{}: [air]: {e}", ls.path.display())))?;
    let turbulent = !sv.turbulence.is_laminar();
    let mut state = sv.initial_state();
    let mut mon = SteadyMonitor::default();
    // The residual rule is applied here, together with the monitor: without `stop_when_steady`
    // the solve ends when the residuals are below the tolerance AND the monitored figures are
    // steady (on the Case 1 mesh the residuals reach 1e-5 while the bubble still grows 1 % per
    // window), else at max_iter.
    let tol = sv.settings.tol;
    sv.settings.tol = 0.0;
    let mut residual_ok_at: Option<usize> = None;
    let t0 = Instant::now();
    let (len, what) = (sv.settings.max_iter as u64, format!("air ({model})"));
    let bar = if side_by_side {
        crate::report::Progress::lines(len, &what, false)
    } else {
        crate::report::Progress::new(len, &what, false)
    };
    let mut report = sv
        .solve_steady_monitored(&mut state, |r, st| {
            let s = CellSampler::u(grid, st);
            let (xh, line) = line_u(&s, &frame);
            let drag = building_drag(grid, st, fluid.rho, fluid.nu, turbulent);
            let sample = line_sample(&xh, &line, frame.step_xh(), drag);
            let steady = mon.push(sample, t0.elapsed().as_secs_f64());
            let res_ok = r.iteration > 5 && [r.mass, r.u, r.w, r.k, r.eps].iter().all(|&v| v < tol);
            if res_ok && residual_ok_at.is_none() {
                residual_ok_at = Some(r.iteration);
            }
            if bar.is_shown() {
                bar.set_message(&format!(
                    "residuals mass {:.1e} u {:.1e} w {:.1e} k {:.1e} eps {:.1e} (tolerance {tol:.0e}); {}",
                    r.mass,
                    r.u,
                    r.w,
                    r.k,
                    r.eps,
                    if steady { "steady" } else { "not yet steady" }
                ));
            }
            bar.set_position(r.iteration as u64);
            steady && (stop_when_steady || res_ok)
        })
        .map_err(|e| StageError::numerical(format!("steady air ({model}): {e}")))?;
    bar.finish();
    sv.settings.tol = tol;
    report.converged = residual_ok_at.is_some();
    let wall_s = t0.elapsed().as_secs_f64();
    if !report.converged && !report.stopped_by_monitor {
        let r = report.history.last().copied().unwrap_or_default();
        return Err(StageError::numerical(format!(
            "steady air ({model}) did not converge in {} iterations (residuals mass {:.2e}, u {:.2e}, w {:.2e}; tolerance {:.1e}; steady monitor {})",
            report.iterations, r.mass, r.u, r.w, tol,
            mon.converged_at.map_or("not steady".to_string(), |n| format!("steady at {n}"))
        )));
    }
    Ok(MonitoredSolve {
        state,
        report,
        monitor: mon,
        wall_s,
    })
}

/// The u/U0 contour map of Fig. 13 (x/H from the windward wall, z/H) -> `stem.svg`, `stem.png`.
pub fn write_u_map(
    grid: &Grid,
    state: &FlowState,
    frame: &RoofFrame,
    title: &str,
    stem: &Path,
) -> Result<Written, StageError> {
    let (nx, nz) = (grid.nx(), grid.nz());
    let mut vals = vec![0.0; nx * nz];
    for k in 0..nz {
        for i in 0..nx {
            vals[i + nx * k] = state.cell_velocity(i, k).0 / frame.u0_m_s;
        }
    }
    let mut map = FieldMap::from_grid(grid, &vals);
    map.title = title.to_string();
    map.x_label = "x/H (from the windward wall)".into();
    map.y_label = "z/H".into();
    map.bar_label = "u/U0".into();
    map.length_scale_m = frame.h_m;
    map.origin_m = (frame.x_windward_m, 0.0);
    let x_lo = (-3.0f64).max((grid.xf[0] - frame.x_windward_m) / frame.h_m);
    let x_hi = 12.0f64.min((grid.xf[nx] - frame.x_windward_m) / frame.h_m);
    let z_hi = 4.0f64.min(grid.zf[nz] / frame.h_m);
    map.view = Some(((x_lo, x_hi), (0.0, z_hi)));
    map.range = Some((-0.6, 1.6));
    map.levels = 22;
    report::write_field_map(&map, stem).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", stem.display()),
    })
}

/// One model's steady solve in [`compare_models`]: the flow and its label, or none if even the
/// fallback failed; each failure with its diagnosis.
struct ModelSolve {
    solve: Option<(MonitoredSolve, String)>,
    failures: Vec<(String, String)>,
}

fn solve_model(
    ls: &LoadedScene,
    grid: &Grid,
    m: &str,
    to_residual: bool,
) -> Result<ModelSolve, StageError> {
    let mut failures = Vec::new();
    // Last resort, labelled: a model whose second-order k/epsilon solve still fails is solved
    // again with first-order k/epsilon (none needs it on the Case 1 mesh).
    let settings = Settings::default();
    let ksi = settings.turbulence_convection;
    let solve = match solve_monitored_display(ls, grid, m, settings, !to_residual, ksi, true) {
        Ok(r) => Some((r, m.to_string())),
        Err(e) if e.code == crate::cli::EXIT_NUMERICAL => {
            eprintln!(
                "snowdrift-air: {m}: {}; solving again with upwind k/epsilon",
                e.message
            );
            failures.push((m.to_string(), e.message));
            let upwind = crate::cfd::Convection::Upwind;
            match solve_monitored_display(ls, grid, m, settings, !to_residual, upwind, true) {
                Ok(r) => Some((r, format!("{m} (upwind k/eps)"))),
                Err(e) if e.code == crate::cli::EXIT_NUMERICAL => {
                    eprintln!("snowdrift-air: {m} with upwind k/epsilon: {}", e.message);
                    failures.push((format!("{m} (upwind k/eps)"), e.message));
                    None
                }
                Err(e) => return Err(e),
            }
        }
        Err(e) => return Err(e),
    };
    Ok(ModelSolve { solve, failures })
}

/// Run each model's steady no-snow flow on `grid`, write `dir/air-models.csv`, `.md` and a u/U0
/// map per model; compare with the OpenFOAM results in `peers` when they are for this mesh.
/// `to_residual`: run each solve until the residual tolerance is met as well as the steady
/// criterion (default: stop at the criterion). Each model's per-iteration residuals and monitored
/// figures go to `dir/monitor-<model>.csv`.
pub fn compare_models(
    ls: &LoadedScene,
    grid: &Grid,
    models: &[String],
    peers: &Path,
    dir: &Path,
    quiet: bool,
    to_residual: bool,
) -> Result<Vec<ModelRow>, StageError> {
    std::fs::create_dir_all(dir).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", dir.display()),
    })?;
    let frame = RoofFrame::from_scene(ls);
    let fluid = super::adapters::fluid(ls);
    let mut rows = Vec::new();
    // A model whose steady solve diverges is a finding of the comparison, not a reason to drop
    // the others: it is named with its diagnosis in the report and on stderr.
    let mut failed: Vec<(String, String)> = Vec::new();
    // The solves are independent and each runs on one thread, so they share the machine's
    // threads; every solve's arithmetic is its own, so its bits do not depend on the thread
    // count. Files and lines follow in the models' order.
    use rayon::prelude::*;
    let solved: Vec<Result<ModelSolve, StageError>> = models
        .par_iter()
        .map(|m| solve_model(ls, grid, m, to_residual))
        .collect();
    for (m, solve) in models.iter().zip(solved) {
        let ModelSolve { solve, failures } = solve?;
        failed.extend(failures);
        let Some((r, label)) = solve else { continue };
        write_monitor_csv(&r, &dir.join(format!("monitor-{m}.csv")))?;
        let figures = roof_figures(grid, &r.state, &frame);
        let turbulent = m != "laminar";
        let drag = building_drag(grid, &r.state, fluid.rho, fluid.nu, turbulent);
        write_u_map(
            grid,
            &r.state,
            &frame,
            &format!("u/U0 without snow, {m}"),
            &dir.join(format!("u-{m}")),
        )?;
        if !quiet {
            println!(
                "{label}: {} iterations in {:.1} s (steady by the drag/min-u/reattachment/vortex criterion at {}), min u/U0 over x/H 1-2.5 {:+.3}, reattachment x/H {}",
                r.report.iterations,
                r.wall_s,
                r.monitor.converged_at.map_or("-".into(), |n| n.to_string()),
                figures.min_u_mid,
                opt(figures.reattachment_xh)
            );
        }
        rows.push(ModelRow {
            model: label,
            iterations: r.report.iterations,
            steady_at: r.monitor.converged_at,
            wall_s: r.wall_s,
            drag_n_per_m: drag,
            peer: find_peer(peers, grid, &frame, m),
            figures,
        });
    }
    write_report(&rows, &frame, grid, dir, to_residual)?;
    if !failed.is_empty() {
        let md = dir.join("air-models.md");
        let mut text = std::fs::read_to_string(&md).unwrap_or_default();
        text.push_str(
            "\nSolves that failed on this mesh (numerical failure, exit 3 in a stage); a model \
             marked (upwind k/eps) above was solved again with first-order k and epsilon:\n\n",
        );
        for (m, why) in &failed {
            text.push_str(&format!("- {m}: {why}\n"));
        }
        std::fs::write(&md, text).map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", md.display()),
        })?;
    }
    Ok(rows)
}

/// Per-iteration residuals and monitored figures of one steady solve.
pub fn write_monitor_csv(r: &MonitoredSolve, path: &Path) -> Result<(), StageError> {
    let m = &r.monitor;
    let t = crate::report::csv_text(
        &[],
        &[
            "iteration",
            "mass",
            "u",
            "w",
            "k",
            "epsilon",
            "drag_n_per_m",
            "min_u_over_u0",
            "reattachment_x_over_h",
            "step_vortex_min_u_over_u0",
            "elapsed_s",
        ],
        r.report.history.iter().enumerate().map(|(j, h)| {
            vec![
                (j + 1).to_string(),
                format!("{:.4e}", h.mass),
                format!("{:.4e}", h.u),
                format!("{:.4e}", h.w),
                format!("{:.4e}", h.k),
                format!("{:.4e}", h.eps),
                format!("{:.3}", m.drag[j]),
                format!("{:.5}", m.min_u[j]),
                format!("{:.5}", m.reattachment_xh[j]),
                format!("{:.5}", m.vortex_min_u[j]),
                format!("{:.3}", m.elapsed_s[j]),
            ]
        }),
    );
    std::fs::write(path, t).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", path.display()),
    })
}

/// air-models.csv and air-models.md of the rows, into `dir`.
fn write_report(
    rows: &[ModelRow],
    frame: &RoofFrame,
    grid: &Grid,
    dir: &Path,
    to_residual: bool,
) -> Result<(), StageError> {
    for (name, text) in report_files(rows, frame, grid, to_residual) {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", p.display()),
        })?;
    }
    Ok(())
}
