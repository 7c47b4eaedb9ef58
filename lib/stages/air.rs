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

use crate::cfd::{atmospheric_solver, CfdSolver, FlowState, Settings, SteadyReport};
use crate::cli::StageError;
use crate::mesh::Grid;
use crate::report::{self, FieldMap, Written};
use crate::scene::LoadedScene;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use crate::cfd::roof_flow::*;
pub use crate::cfd::steady_monitor::*;

/// The wind tunnel's minimum u/U0 over x/H = 1-2.5 (Tsuchiya et al. 2002 via Sect. 4.7).
pub const WIND_TUNNEL_MIN_U: f64 = -0.4;
/// Agreement with OpenFOAM required by the issue: 10 % (of the reattachment length; of U0 for
/// the u/U0 profiles).
pub const AGREEMENT: f64 = 0.10;
/// The models of the report, in order.
pub const MODELS: [&str; 3] = ["realizable_ke", "standard_ke", "kato_launder"];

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
    solve_monitored_with(ls, grid, model, settings, stop_when_steady, conv)
}

/// As `solve_monitored`, with the convection scheme of k and epsilon given.
pub fn solve_monitored_with(
    ls: &LoadedScene,
    grid: &Grid,
    model: &str,
    settings: Settings,
    stop_when_steady: bool,
    turbulence_convection: crate::cfd::Convection,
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
    let bar = crate::report::Progress::new(
        sv.settings.max_iter as u64,
        &format!("air ({model})"),
        false,
    );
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

/// OpenFOAM's figures for one model on the same mesh (`benches/peers/openfoam/results`).
#[derive(Clone, Debug)]
pub struct PeerFigures {
    pub model: String,
    pub reattachment_xh: Option<f64>,
    pub separated: bool,
    pub bubble_start_xh: Option<f64>,
    pub min_u_mid: f64,
    pub mean_u_mid: f64,
    pub vortex_min_u: f64,
    pub vortex_at_xh: f64,
    /// (x/H, [(z/H, u/U0)]) from the profiles CSV.
    pub profiles: Vec<(f64, Vec<(f64, f64)>)>,
    pub source: PathBuf,
}

/// OpenFOAM's model name for ours (v1912 has no Kato-Launder variant).
pub fn openfoam_model(model: &str) -> Option<&'static str> {
    match model {
        "realizable_ke" => Some("realizableKE"),
        "standard_ke" => Some("kEpsilon"),
        _ => None,
    }
}

/// Committed OpenFOAM results for `model` whose mesh matches `grid` (same nx, nz, fluid cells
/// and windward wall), if any.
pub fn find_peer(dir: &Path, grid: &Grid, frame: &RoofFrame, model: &str) -> Option<PeerFigures> {
    let of = openfoam_model(model)?;
    let path = dir.join(format!("{of}.json"));
    let text = std::fs::read_to_string(&path).ok()?;
    let j: serde_json::Value = serde_json::from_str(&text).ok()?;
    let fluid = grid.solid.iter().filter(|s| !**s).count() as u64;
    let dims = j["grid"].as_array()?;
    let same = dims.first()?.as_u64()? == grid.nx() as u64
        && dims.get(1)?.as_u64()? == grid.nz() as u64
        && j["cells"].as_u64()? == fluid
        && (j["x_windward_m"].as_f64()? - frame.x_windward_m).abs() < 1e-9
        && (j["H_m"].as_f64()? - frame.h_m).abs() < 1e-9;
    if !same {
        return None;
    }
    let mut profiles: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    let csv = dir.join(format!("{of}_profiles.csv"));
    if let Ok(t) = std::fs::read_to_string(&csv) {
        for line in t.lines().skip(1) {
            let v: Vec<f64> = line.split(',').filter_map(|x| x.parse().ok()).collect();
            if v.len() < 6 {
                continue;
            }
            let (xh, zh, u) = (v[0], v[1], v[5]);
            match profiles.last_mut() {
                Some((x, pts)) if (*x - xh).abs() < 1e-9 => pts.push((zh, u)),
                _ => profiles.push((xh, vec![(zh, u)])),
            }
        }
    }
    Some(PeerFigures {
        model: of.to_string(),
        reattachment_xh: j["reattachment_x_over_H"].as_f64(),
        separated: j["leading_edge_separation"].as_bool().unwrap_or(false),
        bubble_start_xh: j["bubble_start_x_over_H"].as_f64(),
        min_u_mid: j["min_u_over_U0_xH_1_2.5"].as_f64()?,
        mean_u_mid: j["mean_u_over_U0_xH_1_2.5"].as_f64()?,
        vortex_min_u: j["step_vortex_min_u_over_U0"].as_f64()?,
        vortex_at_xh: j["step_vortex_at_x_over_H"].as_f64()?,
        profiles,
        source: path,
    })
}

/// Largest |u/U0 ours - peer| over one profile, ours interpolated in z/H at the peer's points.
pub fn profile_difference(ours: &[(f64, f64)], peer: &[(f64, f64)]) -> f64 {
    let interp = |z: f64| {
        let j = ours.partition_point(|p| p.0 < z).clamp(1, ours.len() - 1);
        let (a, b) = (ours[j - 1], ours[j]);
        let t = ((z - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
        a.1 + t * (b.1 - a.1)
    };
    peer.iter()
        .filter(|p| p.1.is_finite())
        .map(|&(z, u)| (interp(z) - u).abs())
        .fold(0.0, f64::max)
}

/// One model's row of the report.
#[derive(Clone, Debug)]
pub struct ModelRow {
    pub model: String,
    pub figures: RoofFigures,
    pub iterations: usize,
    pub steady_at: Option<usize>,
    pub wall_s: f64,
    pub drag_n_per_m: f64,
    pub peer: Option<PeerFigures>,
}

/// A model's agreement with its OpenFOAM peer: the relative reattachment difference, the
/// largest profile difference per x/H, and whether all are within 10 %.
pub type Agreement = (Option<f64>, Vec<(f64, f64)>, bool);

impl ModelRow {
    /// Against the committed OpenFOAM results of the same mesh, if there are any.
    pub fn agreement(&self) -> Option<Agreement> {
        let p = self.peer.as_ref()?;
        let reatt = match (self.figures.reattachment_xh, p.reattachment_xh) {
            (Some(a), Some(b)) => Some((a - b).abs() / b),
            _ => None,
        };
        let reatt_ok = match (self.figures.reattachment_xh, p.reattachment_xh) {
            (Some(_), Some(_)) => reatt.is_some_and(|r| r <= AGREEMENT),
            (None, None) => self.figures.separated == p.separated,
            _ => false,
        };
        let mut profs = Vec::new();
        for (xh, pts) in &p.profiles {
            if let Some((_, ours)) = self
                .figures
                .profiles
                .iter()
                .find(|(x, _)| (x - xh).abs() < 1e-9)
            {
                profs.push((*xh, profile_difference(ours, pts)));
            }
        }
        let ok = reatt_ok && !profs.is_empty() && profs.iter().all(|&(_, d)| d <= AGREEMENT);
        Some((reatt, profs, ok))
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.3}"))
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
    for m in models {
        // Last resort, labelled: a model whose second-order k/epsilon solve still fails is solved
        // again with first-order k/epsilon (none needs it on the Case 1 mesh).
        let (r, label) = match solve_monitored(ls, grid, m, Settings::default(), !to_residual) {
            Ok(r) => (r, m.clone()),
            Err(e) if e.code == crate::cli::EXIT_NUMERICAL => {
                eprintln!(
                    "snowdrift-air: {m}: {}; solving again with upwind k/epsilon",
                    e.message
                );
                failed.push((m.clone(), e.message));
                let upwind = crate::cfd::Convection::Upwind;
                match solve_monitored_with(ls, grid, m, Settings::default(), !to_residual, upwind) {
                    Ok(r) => (r, format!("{m} (upwind k/eps)")),
                    Err(e) if e.code == crate::cli::EXIT_NUMERICAL => {
                        eprintln!("snowdrift-air: {m} with upwind k/epsilon: {}", e.message);
                        failed.push((format!("{m} (upwind k/eps)"), e.message));
                        continue;
                    }
                    Err(e) => return Err(e),
                }
            }
            Err(e) => return Err(e),
        };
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

fn write_report(
    rows: &[ModelRow],
    frame: &RoofFrame,
    grid: &Grid,
    dir: &Path,
    to_residual: bool,
) -> Result<(), StageError> {
    let step = frame.step_xh();
    let mut csv = String::from(
        "model,min_u_over_U0_xH_1_2.5,mean_u_over_U0_xH_1_2.5,wind_tunnel_min_u_over_U0,leading_edge_separation,bubble_start_x_over_H,reattachment_x_over_H,reattaches_on_roof,step_vortex_min_u_over_U0,step_vortex_at_x_over_H,step_vortex_extent_H,drag_N_per_m,iterations,steady_at_iteration,wall_s,openfoam_model,openfoam_reattachment_x_over_H,openfoam_min_u_over_U0_xH_1_2.5,openfoam_step_vortex_min_u_over_U0,reattachment_rel_diff,profile_max_abs_diff,agrees_within_10pct\n",
    );
    let closest = rows
        .iter()
        .min_by(|a, b| {
            let da = (a.figures.min_u_mid - WIND_TUNNEL_MIN_U).abs();
            let db = (b.figures.min_u_mid - WIND_TUNNEL_MIN_U).abs();
            da.total_cmp(&db)
        })
        .map(|r| r.model.clone());
    for r in rows {
        let f = &r.figures;
        let ag = r.agreement();
        let _ =
            writeln!(
            csv,
            "{},{:.4},{:.4},{},{},{},{},{},{:.4},{:.3},{},{:.1},{},{},{:.1},{},{},{},{},{},{},{}",
            r.model,
            f.min_u_mid,
            f.mean_u_mid,
            WIND_TUNNEL_MIN_U,
            f.separated,
            opt(f.bubble_start_xh),
            opt(f.reattachment_xh),
            f.reattachment_xh.is_some(),
            f.vortex_min_u,
            f.vortex_at_xh,
            opt(f.vortex_extent_h(step)),
            r.drag_n_per_m,
            r.iterations,
            r.steady_at.map_or("-".into(), |n| n.to_string()),
            r.wall_s,
            r.peer.as_ref().map_or("-".into(), |p| p.model.clone()),
            opt(r.peer.as_ref().and_then(|p| p.reattachment_xh)),
            r.peer.as_ref().map_or("-".into(), |p| format!("{:.4}", p.min_u_mid)),
            r.peer.as_ref().map_or("-".into(), |p| format!("{:.4}", p.vortex_min_u)),
            ag.as_ref().map_or("-".into(), |a| opt(a.0)),
            ag.as_ref().map_or("-".into(), |a| {
                format!("{:.3}", a.1.iter().map(|p| p.1).fold(0.0, f64::max))
            }),
            ag.as_ref().map_or("-".into(), |a| a.2.to_string()),
        );
    }
    let mut md = String::new();
    let fluid = grid.solid.iter().filter(|s| !**s).count();
    let _ = writeln!(
        md,
        "# No-snow air over the stepped roof, per turbulence model\n"
    );
    let _ = writeln!(
        md,
        "Mesh {} x {} ({} fluid cells). U0 = {:.2} m/s (inlet u at z = H = {} m). Line z = 1.05 H over the lower roof (x/H from its windward wall); each model run {}.\n",
        grid.nx(), grid.nz(), fluid, frame.u0_m_s, frame.h_m,
        if to_residual { format!("to the residual tolerance and until steady: {STEADY_RULE}") } else { format!("until steady: {STEADY_RULE}") }
    );
    let _ = writeln!(md, "| model | min u/U0, x/H 1-2.5 | mean u/U0, x/H 1-2.5 | wind tunnel | LE separation | bubble x/H | reattaches on roof | step vortex min u/U0 (x/H) | vortex extent [H] | drag [N/m] | iterations |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let f = &r.figures;
        let _ = writeln!(
            md,
            "| {} | {:+.3} | {:+.3} | {:+.1} | {} | {} - {} | {} | {:+.3} ({:.2}) | {} | {:.0} | {} |",
            r.model,
            f.min_u_mid,
            f.mean_u_mid,
            WIND_TUNNEL_MIN_U,
            if f.separated { "yes" } else { "no" },
            opt(f.bubble_start_xh),
            opt(f.reattachment_xh),
            if f.reattachment_xh.is_some() { "yes" } else { "no" },
            f.vortex_min_u,
            f.vortex_at_xh,
            opt(f.vortex_extent_h(step)),
            r.drag_n_per_m,
            r.iterations
        );
    }
    if let Some(c) = &closest {
        let _ = writeln!(
            md,
            "\nClosest to the wind tunnel's u/U0 of about {WIND_TUNNEL_MIN_U} over x/H = 1-2.5: **{c}** (reported, no model tuned to it).\n"
        );
    }
    let _ = writeln!(md, "## Against OpenFOAM v1912 on the same mesh (pass: reattachment within 10 %, every u/U0 profile within 0.10 U0)\n");
    let mut any = false;
    for r in rows {
        let (Some(p), Some((reatt, profs, ok))) = (&r.peer, r.agreement()) else {
            let _ = writeln!(
                md,
                "- {}: no OpenFOAM result for this mesh{}.",
                r.model,
                if openfoam_model(&r.model).is_none() {
                    " (v1912 has no such model)"
                } else {
                    ""
                }
            );
            continue;
        };
        any = true;
        let _ = writeln!(
            md,
            "### {} vs OpenFOAM {} ({})\n",
            r.model,
            p.model,
            p.source.display()
        );
        let _ = writeln!(md, "| figure | snowdrift | OpenFOAM | difference |");
        let _ = writeln!(md, "|---|---|---|---|");
        let _ = writeln!(
            md,
            "| LE bubble x/H | {} - {} | {} - {} | reattachment {} |",
            opt(r.figures.bubble_start_xh),
            opt(r.figures.reattachment_xh),
            opt(p.bubble_start_xh),
            opt(p.reattachment_xh),
            reatt.map_or("-".into(), |x| format!("{:.1} %", 100.0 * x))
        );
        let _ = writeln!(
            md,
            "| min u/U0, x/H 1-2.5 | {:+.3} | {:+.3} | {:+.3} |",
            r.figures.min_u_mid,
            p.min_u_mid,
            r.figures.min_u_mid - p.min_u_mid
        );
        let _ = writeln!(
            md,
            "| mean u/U0, x/H 1-2.5 | {:+.3} | {:+.3} | {:+.3} |",
            r.figures.mean_u_mid,
            p.mean_u_mid,
            r.figures.mean_u_mid - p.mean_u_mid
        );
        let _ = writeln!(
            md,
            "| step vortex min u/U0 (x/H) | {:+.3} ({:.2}) | {:+.3} ({:.2}) | {:+.3} |",
            r.figures.vortex_min_u,
            r.figures.vortex_at_xh,
            p.vortex_min_u,
            p.vortex_at_xh,
            r.figures.vortex_min_u - p.vortex_min_u
        );
        for (xh, d) in &profs {
            let _ = writeln!(
                md,
                "| u/U0 profile x/H = {xh} | | | max abs {d:.3} {} |",
                if *d <= AGREEMENT { "ok" } else { "FAIL" }
            );
        }
        let _ = writeln!(md, "\n**{}**\n", if ok { "PASS" } else { "FAIL" });
    }
    if !any {
        let _ = writeln!(md, "\nNo committed OpenFOAM result matches this mesh (keyed by nx, nz, fluid cells, H and the windward wall).");
    }
    for (name, text) in [("air-models.csv", csv), ("air-models.md", md)] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", p.display()),
        })?;
    }
    Ok(())
}
