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

use super::profile::Staging;
use crate::calibration::output::{FailedRun, RunInput};
use crate::calibration::pipeline::{
    calibrate, write_outputs, CalibrationConfig, CompensationTarget, TargetEnergy,
};
use crate::calibration::table3::{load_cases, table3_bookkeeping, BookkeepingAssumptions};
use crate::calibration::{
    inequality_30, lambda_n, n_c_from_volume, particle_volume_mean, t_c, Snowfall, SweepPoint,
};
use crate::checkpoint::{latest_in, CheckpointReader, Clock, Stage};
use crate::cli::StageError;
use crate::diagnostics::TimeSeries;
use crate::scene::{LoadedScene, Scene};
use std::path::{Path, PathBuf};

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
    pub quiet: bool,
    pub dry_run: bool,
}

fn bad(path: &Path, what: impl std::fmt::Display) -> StageError {
    StageError::bad_input(format!("{}: {what}", path.display()))
}

/// One run as read from its latest checkpoint.
#[derive(Clone, Debug)]
pub struct RunSummary {
    pub name: String,
    pub file: PathBuf,
    pub scene_hash: String,
    pub scene: Scene,
    pub input_mode: u8,
    pub inlet_speed_m_s: f64,
    /// n_tC, 0 in mode 1, 1/s.
    pub inflow_rate_per_s: f64,
    pub t_run_s: f64,
    /// Particles on the roof at the first diagnostics row (the initial bed; modes 1-2).
    pub n0: Option<f64>,
    /// Particles on the roof at the end.
    pub n_c: f64,
    pub mean_ke_j: f64,
}

/// Time average of `v(t)` (trapezoidal) over the last `fraction` of the sampled time span; a
/// single sample in the window is returned as it is.
pub fn window_mean(t: &[f64], v: &[f64], fraction: f64) -> Result<f64, String> {
    if t.is_empty() || t.len() != v.len() {
        return Err(format!("{} times and {} values", t.len(), v.len()));
    }
    if !(fraction > 0.0 && fraction <= 1.0) {
        return Err(format!("window fraction {fraction} must be in (0, 1]"));
    }
    if t.windows(2).any(|w| !(w[1] > w[0])) {
        return Err("the time column does not increase strictly".into());
    }
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let start = t1 - fraction * (t1 - t0);
    let first = t
        .iter()
        .position(|&x| x >= start - 1e-12 * t1.abs().max(1.0))
        .unwrap_or(0);
    if first == t.len() - 1 {
        return Ok(v[first]);
    }
    let (mut area, mut span) = (0.0, 0.0);
    for j in first..t.len() - 1 {
        let dt = t[j + 1] - t[j];
        area += 0.5 * (v[j] + v[j + 1]) * dt;
        span += dt;
    }
    Ok(area / span)
}

fn column<'a>(ts: &'a TimeSeries, name: &str, file: &Path) -> Result<&'a [f64], StageError> {
    ts.column(name).ok_or_else(|| {
        bad(
            file,
            format!(
                "/diagnostics has no column '{name}' (columns: {})",
                ts.columns
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// First key of two TOML tables whose values differ (for naming what differs).
fn first_difference(a: &toml::Value, b: &toml::Value) -> Option<String> {
    let (ta, tb) = (a.as_table()?, b.as_table()?);
    ta.iter()
        .find(|(k, v)| tb.get(*k) != Some(v))
        .map(|(k, v)| {
            format!(
                "geometry.{k} = {v} (scene: {})",
                tb.get(k)
                    .map(|x| x.to_string())
                    .unwrap_or_else(|| "absent".into())
            )
        })
}

/// A run's name: its directory's, or for the chain's usual `<case>/run` layout the case's.
pub fn run_name(dir: &Path) -> String {
    let base = |p: &Path| p.file_name().map(|s| s.to_string_lossy().into_owned());
    match base(dir) {
        Some(n) if n == "run" => dir.parent().and_then(base).unwrap_or(n),
        Some(n) => n,
        None => dir.display().to_string(),
    }
}

/// File a sweep run holds when its coupled stage stopped on a numerical error (`make calibrate`
/// writes the stage's message there); such a run is reported and left out.
pub const FAILED_MARKER: &str = "failed";

/// The failure of a run directory that holds a `failed` marker: its name and the error line.
pub fn failed_run(dir: &Path) -> Option<FailedRun> {
    let text = std::fs::read_to_string(dir.join(FAILED_MARKER)).ok()?;
    let reason = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .find(|l| l.contains("error"))
        .or_else(|| text.lines().map(str::trim).find(|l| !l.is_empty()))
        .unwrap_or("stopped on a numerical error (empty message)")
        .to_string();
    Some(FailedRun {
        name: run_name(dir),
        reason,
    })
}

/// Read one run directory: its latest checkpoint, its scene and its diagnostics.
pub fn read_run(
    dir: &Path,
    base: &LoadedScene,
    window_fraction: f64,
) -> Result<RunSummary, StageError> {
    if !dir.is_dir() {
        return Err(bad(dir, "run directory does not exist"));
    }
    let file = latest_in(dir, "ckpt").ok_or_else(|| {
        bad(
            dir,
            "run directory holds no restart checkpoint ckpt-<step>.h5",
        )
    })?;
    let r = CheckpointReader::open(&file, &[Stage::Couple])?;
    let scene = Scene::parse(&r.scene_toml, &file).map_err(|e| {
        bad(
            &file,
            format!("root attribute scene_toml is not a valid scene: {e}"),
        )
    })?;
    if scene.geometry != base.scene.geometry {
        let a = toml::Value::try_from(&scene.geometry).ok();
        let b = toml::Value::try_from(&base.scene.geometry).ok();
        let what = a
            .zip(b)
            .and_then(|(a, b)| first_difference(&a, &b))
            .unwrap_or_else(|| "geometry differs".into());
        return Err(bad(
            &file,
            format!(
                "run of another building than scene {}: {what}; a sweep must share the roof",
                base.path.display()
            ),
        ));
    }
    let clock: Clock = r.restore()?;
    let ts: TimeSeries = r.restore()?;
    if ts.is_empty() {
        return Err(bad(&file, "/diagnostics holds no samples"));
    }
    let t = column(&ts, "time", &file)?;
    let ke = column(&ts, "ke_mean_j", &file)?;
    let on_roof = column(&ts, "particles_on_roof", &file)?;
    if let Some(j) = (0..ke.len()).find(|&j| !(ke[j].is_finite() && ke[j] >= 0.0)) {
        return Err(bad(
            &file,
            format!(
                "/diagnostics/ke_mean_j row {j} is {} J (need finite, >= 0)",
                ke[j]
            ),
        ));
    }
    let mean_ke_j = window_mean(t, ke, window_fraction)
        .map_err(|e| bad(&file, format!("/diagnostics: {e}")))?;
    let mode = scene.couple.input_mode;
    let name = run_name(dir);
    let t_run_s = if clock.time_s > 0.0 {
        clock.time_s
    } else {
        t[t.len() - 1]
    };
    Ok(RunSummary {
        name,
        file: file.clone(),
        scene_hash: r.scene_hash.clone(),
        input_mode: mode,
        inlet_speed_m_s: scene.inlet.reference_speed_m_s,
        inflow_rate_per_s: if mode == 1 {
            0.0
        } else {
            scene.couple.inflow_rate_per_s
        },
        t_run_s,
        n0: (mode != 3).then_some(on_roof[0]),
        n_c: on_roof[on_roof.len() - 1],
        mean_ke_j,
        scene,
    })
}

/// Eqs. (25)-(30) for the scene's own bed and inflow under the Case 1 storm.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SceneFigures {
    pub roof_length_m: f64,
    pub span_m: f64,
    pub h0_m: f64,
    /// Mean particle volume V_p, m^3.
    pub v_p_m3: f64,
    /// V_s = L W h0, m^3.
    pub v_s_m3: f64,
    /// Eq. (25) as printed, gaps ignored: V_s / V_p.
    pub n_c_eq25_no_gaps: f64,
    /// Bed solid fraction phi used for the count (measured from the runs' n0, else Table 3's).
    pub solid_fraction: f64,
    pub solid_fraction_source: String,
    /// phi V_s / V_p.
    pub n_c: f64,
    pub particles_per_m_depth: f64,
    /// n_tN of the Case 1 storm, 1/s.
    pub n_tn_per_s: f64,
    /// Eq. (27), h.
    pub t_n_h: f64,
    /// Scene's n_tC (0 in mode 1), 1/s.
    pub n_tc_per_s: f64,
    /// Eq. (28), s.
    pub t_c_s: Option<f64>,
    /// Eq. (29).
    pub lambda_n: Option<f64>,
    /// Inequality (30) with T_C = the scene's end time.
    pub inequality_30: Option<crate::calibration::Inequality30>,
}

/// Particles per metre of settled depth: the mean n0/h0 of the runs with an initial bed, else
/// Table 3 case 1's implied phi over V_p per unit roof area (L W).
pub fn particles_per_m_depth(
    scene: &Scene,
    runs: &[RunSummary],
) -> Result<(f64, String), StageError> {
    let measured: Vec<f64> = runs
        .iter()
        .filter_map(|r| {
            let h0 = r.scene.settle.initial_depth_m;
            r.n0.filter(|&n| n > 0.0 && h0 > 0.0).map(|n| n / h0)
        })
        .collect();
    if !measured.is_empty() {
        return Ok((
            measured.iter().sum::<f64>() / measured.len() as f64,
            format!("n0/h0 of {} run(s) with an initial bed", measured.len()),
        ));
    }
    let g = &scene.geometry;
    let v_p = particle_volume_mean(
        scene.particles.diameter_mean_m,
        scene.particles.diameter_std_m,
    );
    let phi = table3_phi()?;
    Ok((
        phi * g.lower_roof_length_m * g.span_m / v_p,
        format!("Table 3 case 1's implied solid fraction {phi:.4} (no run has an initial bed)"),
    ))
}

fn table3_phi() -> Result<f64, StageError> {
    let f = load_cases()
        .and_then(|rows| table3_bookkeeping(&rows, &BookkeepingAssumptions::default()))
        .map_err(StageError::bad_input)?;
    f.cases
        .first()
        .and_then(|c| c.implied_solid_fraction)
        .ok_or_else(|| StageError::bad_input("Table 3 case 1 has no implied solid fraction"))
}

pub fn scene_figures(
    scene: &Scene,
    per_m_depth: f64,
    per_m_source: &str,
    snowfall: &Snowfall,
) -> Result<SceneFigures, StageError> {
    let g = &scene.geometry;
    let h0 = scene.settle.initial_depth_m;
    let v_p = particle_volume_mean(
        scene.particles.diameter_mean_m,
        scene.particles.diameter_std_m,
    );
    let v_s = g.lower_roof_length_m * g.span_m * h0;
    let phi = per_m_depth * v_p / (g.lower_roof_length_m * g.span_m);
    // Eq. (25) with the bed's solid fraction.
    let n_c = n_c_from_volume(v_s, v_p, phi);
    let n_tn = snowfall
        .natural_rate_per_s(per_m_depth)
        .map_err(StageError::bad_input)?;
    // Eq. (27) with n_N = n_C (Eq. 26).
    let t_n_s = crate::calibration::t_n(n_c, n_tn).map_err(StageError::bad_input)?;
    let n_tc = if scene.couple.input_mode == 1 {
        0.0
    } else {
        scene.couple.inflow_rate_per_s
    };
    let (t_c_s, lam, ineq) = if n_tc > 0.0 {
        let tc = t_c(n_c, n_tc).map_err(StageError::bad_input)?;
        let l = lambda_n(n_tn, n_tc);
        (
            Some(tc),
            Some(l),
            Some(inequality_30(scene.couple.end_time_s, l, t_n_s)),
        )
    } else {
        (None, None, None)
    };
    Ok(SceneFigures {
        roof_length_m: g.lower_roof_length_m,
        span_m: g.span_m,
        h0_m: h0,
        v_p_m3: v_p,
        v_s_m3: v_s,
        n_c_eq25_no_gaps: n_c_from_volume(v_s, v_p, 1.0),
        solid_fraction: phi,
        solid_fraction_source: per_m_source.to_string(),
        n_c,
        particles_per_m_depth: per_m_depth,
        n_tn_per_s: n_tn,
        t_n_h: t_n_s / 3600.0,
        n_tc_per_s: n_tc,
        t_c_s,
        lambda_n: lam,
        inequality_30: ineq,
    })
}

fn print_scene_figures(name: &str, f: &SceneFigures, mode: u8, end_time_s: f64) {
    println!("Eqs. (25)-(30) for scene '{name}' under the Case 1 storm (100 mm = 24 h, CMA):");
    println!(
        "  V_s = L W h0 = {:.4} x {:.4} x {:.4} = {:.4e} m^3; V_p = {:.4e} m^3",
        f.roof_length_m, f.span_m, f.h0_m, f.v_s_m3, f.v_p_m3
    );
    println!(
        "  Eq. (25): n_C = V_s/V_p = {:.0} (gaps ignored); with phi = {:.4} ({}): n_C = {:.0}",
        f.n_c_eq25_no_gaps, f.solid_fraction, f.solid_fraction_source, f.n_c
    );
    println!(
        "  Eq. (27): n_tN = {:.4} /s ({:.1} particles per mm of depth), T_N = n_C/n_tN = {:.2} h",
        f.n_tn_per_s,
        f.particles_per_m_depth / 1000.0,
        f.t_n_h
    );
    match (f.t_c_s, f.lambda_n, f.inequality_30) {
        (Some(tc), Some(l), Some(i)) => {
            println!(
                "  Eq. (28): T_C = n_C/n_tC = {tc:.3} s (n_tC = {} /s); Eq. (29): lambda_n = {l:.4e}",
                f.n_tc_per_s
            );
            println!(
                "  Ineq. (30) with T_C = end time {end_time_s} s: lambda_n T_N = {:.3} s, margin {:+.3} s ({:+.1} %), {}",
                i.lambda_n_t_n_s,
                i.margin_s,
                100.0 * i.margin_fraction,
                if i.holds { "holds" } else { "VIOLATED" }
            );
        }
        _ => println!(
            "  Eqs. (28)-(30): input mode {mode} has no inflow (n_tC = 0): T_C is the stable time, \
             lambda_n and inequality (30) are undefined"
        ),
    }
}

fn print_table3() -> Result<(), StageError> {
    let f = load_cases()
        .and_then(|rows| table3_bookkeeping(&rows, &BookkeepingAssumptions::default()))
        .map_err(StageError::bad_input)?;
    println!(
        "Table 3 bookkeeping (L = {} m, W = {} m assumed; V_p = {:.4e} m^3):",
        f.assumptions.roof_length_m, f.assumptions.span_m, f.v_p_m3
    );
    for x in &f.findings {
        println!(
            "  [{}] {}{}",
            if x.consistent {
                "consistent"
            } else {
                "INCONSISTENT"
            },
            x.case.map(|c| format!("case {c}: ")).unwrap_or_default(),
            x.text
        );
    }
    Ok(())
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
        let r = read_run(d, &scene, o.window_fraction)?;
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
    let (per_m, per_m_src) = particles_per_m_depth(&scene.scene, &runs)?;
    let snowfall = Snowfall::cma_snowstorm_case1();
    let figs = scene_figures(&scene.scene, per_m, &per_m_src, &snowfall)?;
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
        print_scene_figures(
            &scene.scene.scene.name,
            &figs,
            scene.scene.couple.input_mode,
            scene.scene.couple.end_time_s,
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
                "compensated inlet speed for n_tC = {} /s keeping {:.4e} J ({} fit): v_b = {:.3} m/s",
                t.target_rate_per_s, t.target_mean_ke_j, t.fit, t.inlet_speed_m_s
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
