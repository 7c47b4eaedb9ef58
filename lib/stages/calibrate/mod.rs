//! The calibration stage (`snowdrift-calibrate`, Sect. 3.3 and 3.5, Eqs. 25-34): a sweep of short
//! coupled runs -> the Eq. (34) fit v_iC = f(E, n_tC), the per-run time bookkeeping
//! (Eqs. 26-30) and the compensated inlet speed for a target inflow rate.
//!
//! Each run directory contributes its latest restart checkpoint `ckpt-<step>.h5`: the run's own
//! scene (root attribute `scene_toml`) gives its inlet speed v_b, inflow rate n_tC and input
//! mode; `/clock` its simulated time; `/diagnostics` its particles on the roof (first row: the
//! initial bed n0, last row: n_C) and its mean particle kinetic energy, averaged over the last
//! `window_fraction` of the run so that the start-up transient is left out.
//!
//! Outputs in `out/`: calibration.toml, calibration.csv, calibration-rate.svg/png and
//! calibration-speed.svg/png (with a sweep), renamed into place once all are complete.
//!
//! This file drives the stage (`run`: the options, the target, the fit, the outputs); `runs.rs`
//! reads the run directories and `print.rs` says what the scene's figures are. The equations,
//! the fit and the outputs themselves are computed in `crate::calibration`.

use super::staging::Staging;
use crate::calibration::output::RunInput;
use crate::calibration::pipeline::{
    calibrate, write_outputs, CalibrationConfig, CompensationTarget, TargetEnergy,
};
use crate::calibration::scene_figures::scene_figures;
use crate::calibration::{Snowfall, SweepPoint};
use crate::cli::StageError;
use crate::scene::{LoadedScene, Scene};
use std::path::{Path, PathBuf};

mod print;
pub mod record;
mod runs;

pub use crate::diagnostics::window_mean;
use print::{print_scene_figures, print_storm_times, print_table3};
pub use runs::{
    bed_densities, failed_run, particles_per_m_depth, read_run, run_name, RunSummary, FAILED_MARKER,
};

/// Default share of each run (at its end) over which the mean particle energy is averaged.
pub const DEFAULT_WINDOW_FRACTION: f64 = 0.5;

/// What `snowdrift-calibrate` was asked to do.
#[derive(Clone, Debug)]
pub struct CalibrateOptions {
    pub scene: PathBuf,
    pub runs: Vec<PathBuf>,
    pub output: PathBuf,
    /// Inflow rate n_tC for which the compensated speed is wanted, 1/s.
    pub target_rate: Option<f64>,
    /// Mean particle energy to keep, J (default: the run of `scene`, else the sweep run with the
    /// lowest inflow rate).
    pub target_energy: Option<f64>,
    /// Run whose mean particle energy the compensated speed keeps (by directory name).
    pub target_run: Option<String>,
    pub window_fraction: f64,
    /// The storm as (depth [m], duration [h]); (None, None): Case 1's 100 mm in 24 h.
    pub storm: (Option<f64>, Option<f64>),
    pub quiet: bool,
    pub dry_run: bool,
    /// Folder of run records (`record.rs`): a run read from its checkpoint leaves its record
    /// there; a run whose folder holds no checkpoint is read from its record.
    pub records: Option<PathBuf>,
}

/// The storm of `--storm-depth-m` and `--storm-hours`, both or neither.
fn storm(o: &CalibrateOptions) -> Result<Snowfall, StageError> {
    match o.storm {
        (None, None) => Ok(Snowfall::cma_snowstorm_case1()),
        (Some(d), Some(h)) => {
            for (key, v, unit) in [("--storm-depth-m", d, "m"), ("--storm-hours", h, "h")] {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(StageError::bad_input(format!(
                        "{key} {v}: allowed values are > 0 [{unit}]"
                    )));
                }
            }
            Ok(Snowfall::Duration {
                depth_m: d,
                duration_s: h * 3600.0,
            })
        }
        (Some(_), None) => Err(StageError::bad_input(
            "--storm-depth-m needs --storm-hours (the storm is a depth over a duration)",
        )),
        (None, Some(_)) => Err(StageError::bad_input(
            "--storm-hours needs --storm-depth-m (the storm is a depth over a duration)",
        )),
    }
}

/// Relative standard deviation of the runs' n0/h0 (0 with fewer than two beds).
fn per_m_spread(runs: &[RunSummary]) -> f64 {
    let v = bed_densities(runs);
    if v.len() < 2 {
        return 0.0;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64;
    var.sqrt() / m
}

fn bad(path: &Path, what: impl std::fmt::Display) -> StageError {
    StageError::bad_input(format!("{}: {what}", path.display()))
}

/// The stage: returns the files written (empty for a dry run).
pub fn run(o: &CalibrateOptions) -> Result<Vec<PathBuf>, StageError> {
    let scene = Scene::load(&o.scene)?;
    if o.runs.is_empty() {
        return Err(StageError::bad_input(
            "--runs: give at least one run directory",
        ));
    }
    if !(o.window_fraction > 0.0 && o.window_fraction <= 1.0) {
        return Err(StageError::bad_input(format!(
            "--window-fraction {}: allowed values are in (0, 1]",
            o.window_fraction
        )));
    }
    if let Some(n) = o.target_rate {
        if !(n > 0.0 && n.is_finite()) {
            return Err(StageError::bad_input(format!(
                "--target-rate {n}: allowed values are > 0 [1/s]"
            )));
        }
    }
    if let Some(e) = o.target_energy {
        if !(e > 0.0 && e.is_finite()) {
            return Err(StageError::bad_input(format!(
                "--target-energy {e}: allowed values are > 0 [J]"
            )));
        }
        if o.target_rate.is_none() {
            return Err(StageError::bad_input(
                "--target-energy needs --target-rate (the rate the energy is to be kept at)",
            ));
        }
        if o.target_run.is_some() {
            return Err(StageError::bad_input(
                "--target-energy and --target-run both give the energy to keep; give one",
            ));
        }
    }
    if o.target_run.is_some() && o.target_rate.is_none() {
        return Err(StageError::bad_input(
            "--target-run needs --target-rate (the rate its energy is to be kept at)",
        ));
    }
    let mut runs = Vec::with_capacity(o.runs.len());
    let mut failed = Vec::new();
    for d in &o.runs {
        if let Some(f) = failed_run(d) {
            failed.push(f);
            continue;
        }
        let name = run_name(d);
        let has_ckpt = d.is_dir() && crate::checkpoint::latest_in(d, "ckpt").is_some();
        let r = match &o.records {
            Some(rec) if !has_ckpt && record::record_path(rec, &name).exists() => {
                record::load(rec, &name, &scene, o.window_fraction)?
            }
            _ => {
                let r = read_run(d, &scene, o.window_fraction)?;
                // A run already recorded keeps its record (and the date it was written);
                // `snowdrift-calibrate record` rewrites one.
                if let (Some(rec), false) = (&o.records, o.dry_run) {
                    if !record::record_path(rec, &name).exists() {
                        record::save(&r, o.window_fraction, rec)?;
                    }
                }
                r
            }
        };
        if let Some(prev) = runs.iter().find(|p: &&RunSummary| p.name == r.name) {
            return Err(bad(
                d,
                format!(
                    "a second run named '{}' (first: {})",
                    r.name,
                    prev.file.display()
                ),
            ));
        }
        runs.push(r);
    }
    let snowfall = storm(o)?;
    let (per_m, per_m_src) = particles_per_m_depth(&scene.scene, &runs)?;
    let figs =
        scene_figures(&scene.scene, per_m, &per_m_src, &snowfall).map_err(StageError::bad_input)?;
    let sweep: Vec<SweepPoint> = runs
        .iter()
        .filter(|r| r.inflow_rate_per_s > 0.0 && r.mean_ke_j > 0.0)
        .map(|r| SweepPoint {
            inlet_speed_m_s: r.inlet_speed_m_s,
            inflow_rate_per_s: r.inflow_rate_per_s,
            mean_ke_j: r.mean_ke_j,
            input_mode: r.input_mode,
        })
        .collect();
    let target = match o.target_rate {
        None => None,
        Some(rate) => Some(CompensationTarget {
            inflow_rate_per_s: rate,
            energy: match o.target_energy {
                Some(e) => TargetEnergy::Given { mean_ke_j: e },
                None if o.target_run.is_some() => {
                    let name = o.target_run.clone().unwrap_or_default();
                    if !runs.iter().any(|r| r.name == name) {
                        return Err(StageError::bad_input(format!(
                            "--target-run {name}: no such run (have: {})",
                            runs.iter()
                                .map(|r| r.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )));
                    }
                    TargetEnergy::FromRun { run: name }
                }
                None => TargetEnergy::FromRun {
                    run: reference_run(&scene, &runs)
                        .ok_or_else(|| {
                            StageError::bad_input(
                                "--target-rate: no run of the scene and no run with inflow to \
                                 take the target energy from; give --target-energy",
                            )
                        })?
                        .name
                        .clone(),
                },
            },
        }),
    };
    if o.dry_run || !o.quiet {
        println!(
            "snowdrift-calibrate: scene '{}', {} run(s), mean KE over the last {:.0} % of each run",
            scene.scene.scene.name,
            runs.len(),
            100.0 * o.window_fraction
        );
        for r in &runs {
            println!(
                "  {} ({}): mode {}, v_b {} m/s, n_tC {} /s, t {:.4} s, n0 {}, n_C {:.0}, mean KE {:.4e} J",
                r.name,
                r.file.display(),
                r.input_mode,
                r.inlet_speed_m_s,
                r.inflow_rate_per_s,
                r.t_run_s,
                r.n0.map(|n| format!("{n:.0}")).unwrap_or_else(|| "-".into()),
                r.n_c,
                r.mean_ke_j
            );
        }
        for f in &failed {
            println!(
                "  {}: LEFT OUT, the coupled run failed: {}",
                f.name, f.reason
            );
        }
        print_storm_times(&snowfall, per_m, per_m_spread(&runs), &runs)?;
        print_scene_figures(
            &scene.scene.scene.name,
            &figs,
            scene.scene.couple.input_mode,
            scene.scene.couple.end_time_s,
            &snowfall,
        );
        print_table3()?;
        if let Some(t) = &target {
            match &t.energy {
                TargetEnergy::Given { mean_ke_j } => println!(
                    "  target: keep mean KE {mean_ke_j:.4e} J (given) at n_tC = {} /s",
                    t.inflow_rate_per_s
                ),
                TargetEnergy::FromRun { run } => println!(
                    "  target: keep the mean KE of run '{run}' at n_tC = {} /s",
                    t.inflow_rate_per_s
                ),
            }
        }
    }
    let use_sweep = if sweep.len() >= 3 {
        sweep
    } else {
        if !o.quiet || o.dry_run {
            println!(
                "  no Eq. (34) fit: {} run(s) with inflow, the power law v = a E^b n^c needs 3",
                sweep.len()
            );
        }
        if o.target_rate.is_some() {
            return Err(StageError::bad_input(format!(
                "--target-rate needs the Eq. (34) fit, which needs at least 3 runs with inflow \
                 (have {})",
                sweep.len()
            )));
        }
        vec![]
    };
    if o.dry_run {
        println!(
            "dry run: would write calibration.toml, calibration.csv{} into {}",
            if use_sweep.is_empty() {
                ""
            } else {
                ", calibration-rate.svg/png, calibration-speed.svg/png"
            },
            o.output.display()
        );
        return Ok(vec![]);
    }
    let cfg = CalibrationConfig {
        snowfall,
        particles_per_m_depth: per_m,
        target,
    };
    let inputs: Vec<RunInput> = runs
        .iter()
        .map(|r| RunInput {
            name: r.name.clone(),
            n_c: r.n_c,
            n_tc_per_s: r.inflow_rate_per_s,
            t_run_s: r.t_run_s,
            mean_ke_j: r.mean_ke_j,
            inlet_speed_m_s: r.inlet_speed_m_s,
            input_mode: r.input_mode,
        })
        .collect();
    let mut report = calibrate(&cfg, &inputs, &use_sweep).map_err(StageError::bad_input)?;
    report.failed_runs = failed;
    report.span_m = Some(scene.scene.geometry.span_m);
    let staging = Staging::new(&o.output, "calibrate")?;
    let staged = write_outputs(&report, staging.path()).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", o.output.display()),
    })?;
    let written = staging.publish(&staged)?;
    if !o.quiet {
        let show = |label: &str, f: &crate::calibration::PowerLawFit| {
            println!(
                "Eq. (34) fit, {label}: v = {:.6e} E^{:.4} n^{:.4} (+/- {:.4}, {:.4}; R^2 of ln v {:.5}, rms log residual {:.3e}, {} points, condition number {:.1})",
                f.a, f.b, f.c, f.se_b, f.se_c, f.r2_log, f.rms_residual_log, f.n_points, f.condition_number
            );
            for w in &f.warnings {
                println!("  warning: {w}");
            }
        };
        if let Some(f) = &report.fit {
            show("all points", f);
        }
        for m in &report.fits_by_mode {
            match &m.fit {
                Some(f) => show(&format!("input mode {}", m.input_mode), f),
                None => println!(
                    "Eq. (34) fit, input mode {}: none ({})",
                    m.input_mode, m.note
                ),
            }
        }
        if let Some(t) = &report.target {
            println!(
                "compensated inlet speed for n_tC = {} /s keeping {:.4e} J ({} fit): v_b = {:.3} m/s (2 standard errors of the fit: {:.3} - {:.3} m/s)",
                t.target_rate_per_s, t.target_mean_ke_j, t.fit, t.inlet_speed_m_s,
                t.inlet_speed_low_m_s, t.inlet_speed_high_m_s
            );
        }
        for f in &written {
            println!("wrote {}", f.display());
        }
    }
    Ok(written)
}

/// The run whose energy the compensated speed keeps: the run of the scene itself, else the
/// run with inflow at the lowest rate (the closest to natural deposition).
fn reference_run<'a>(scene: &LoadedScene, runs: &'a [RunSummary]) -> Option<&'a RunSummary> {
    let hash = scene.hash();
    runs.iter()
        .find(|r| r.scene_hash == hash && r.mean_ke_j > 0.0)
        .or_else(|| {
            runs.iter()
                .filter(|r| r.inflow_rate_per_s > 0.0 && r.mean_ke_j > 0.0)
                .min_by(|a, b| a.inflow_rate_per_s.total_cmp(&b.inflow_rate_per_s))
        })
}
