//! One call from run summaries and a sweep to calibration.toml, calibration.csv and the charts,
//! for `snowdrift-calibrate`. Configuration is serde (a scene's `[calibration]` table).

use super::fit::{fit_power_law, SweepPoint};
use super::output::{
    calibrate_runs, plot_calibration, write_calibration_csv, write_calibration_toml,
    CalibrationReport, CompensatedSpeed, ModeFit, RunInput,
};
use super::scenario::Snowfall;
use super::CalibrationError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Which mean particle energy the compensated speed must keep (principle 3 of Sect. 3.5).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TargetEnergy {
    /// A value in J.
    Given { mean_ke_j: f64 },
    /// The mean energy of the named run (e.g. the reference case at a low inflow rate).
    FromRun { run: String },
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompensationTarget {
    /// Inflow rate n_tC the compensated speed is for, 1/s.
    pub inflow_rate_per_s: f64,
    pub energy: TargetEnergy,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationConfig {
    pub snowfall: Snowfall,
    /// Particles per metre of settled depth on the roof (n0 / h0 of the bed; Table 3:
    /// 126,920 / 0.1 m).
    pub particles_per_m_depth: f64,
    #[serde(default)]
    pub target: Option<CompensationTarget>,
}

/// Compute the report (Eqs. 26-30 per run, Eq. 34 fit when the sweep allows, the compensated
/// speed when a target is set).
pub fn calibrate(
    cfg: &CalibrationConfig,
    runs: &[RunInput],
    sweep: &[SweepPoint],
) -> Result<CalibrationReport, CalibrationError> {
    let (scenario, cal) = calibrate_runs(&cfg.snowfall, cfg.particles_per_m_depth, runs)?;
    let fit = if sweep.is_empty() {
        None
    } else {
        Some(fit_power_law(sweep)?)
    };
    let mut modes: Vec<u8> = sweep.iter().map(|p| p.input_mode).collect();
    modes.sort_unstable();
    modes.dedup();
    let fits_by_mode: Vec<ModeFit> = if modes.len() > 1 {
        modes
            .iter()
            .map(|&m| {
                let pts: Vec<SweepPoint> = sweep
                    .iter()
                    .filter(|p| p.input_mode == m)
                    .copied()
                    .collect();
                match fit_power_law(&pts) {
                    Ok(f) => ModeFit {
                        input_mode: m,
                        fit: Some(f),
                        note: String::new(),
                    },
                    Err(e) => ModeFit {
                        input_mode: m,
                        fit: None,
                        note: e.to_string(),
                    },
                }
            })
            .collect()
    } else {
        vec![]
    };
    let target = match (&cfg.target, &fit) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(CalibrationError::Input(
                "a compensation target needs a sweep to fit Eq. (34)".into(),
            ))
        }
        (Some(t), Some(pooled)) => {
            let (e, mode) = match &t.energy {
                TargetEnergy::Given { mean_ke_j } => (*mean_ke_j, None),
                TargetEnergy::FromRun { run } => runs
                    .iter()
                    .find(|r| &r.name == run)
                    .map(|r| (r.mean_ke_j, Some(r.input_mode)))
                    .ok_or_else(|| {
                        CalibrationError::Input(format!(
                            "target energy from run '{run}': no such run (have: {})",
                            runs.iter()
                                .map(|r| r.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    })?,
            };
            if !(e > 0.0 && t.inflow_rate_per_s > 0.0) {
                return Err(CalibrationError::Input(format!(
                    "compensation target: energy {e} J and rate {} /s must be > 0",
                    t.inflow_rate_per_s
                )));
            }
            // Principle 3 compares energies within one transport mode: use the reference run's
            // mode fit when there is one.
            let (f, which) = match fits_by_mode
                .iter()
                .find(|m| Some(m.input_mode) == mode)
                .and_then(|m| m.fit.as_ref())
            {
                Some(f) => (f, format!("input mode {}", mode.unwrap_or(0))),
                None => (pooled, "all points".to_string()),
            };
            let v = f.inlet_speed(e, t.inflow_rate_per_s);
            let (lo, hi) = f.speed_band(v, [1.0, e.ln(), t.inflow_rate_per_s.ln()], 2.0);
            Some(CompensatedSpeed {
                target_rate_per_s: t.inflow_rate_per_s,
                target_mean_ke_j: e,
                inlet_speed_m_s: v,
                fit: which,
                inlet_speed_low_m_s: lo,
                inlet_speed_high_m_s: hi,
            })
        }
    };
    Ok(CalibrationReport {
        scenario,
        runs: cal,
        sweep: sweep.to_vec(),
        fit,
        fits_by_mode,
        target,
        failed_runs: vec![],
        span_m: None,
    })
}

/// Write calibration.toml, calibration.csv and (with a sweep) calibration-rate/-speed
/// .svg/.png into `out_dir`.
pub fn write_outputs(
    report: &CalibrationReport,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, CalibrationError> {
    std::fs::create_dir_all(out_dir).map_err(|e| CalibrationError::Io {
        path: out_dir.display().to_string(),
        message: e.to_string(),
    })?;
    let toml_path = out_dir.join("calibration.toml");
    write_calibration_toml(report, &toml_path)?;
    let csv_path = out_dir.join("calibration.csv");
    write_calibration_csv(report, &csv_path)?;
    let mut out = vec![toml_path, csv_path];
    if !report.sweep.is_empty() {
        // The target is drawn on the charts of the fit that gave it.
        let pooled_target = report
            .target
            .as_ref()
            .filter(|t| t.fit == "all points" || t.fit.is_empty());
        let pooled = CalibrationReport {
            target: pooled_target.cloned(),
            ..report.clone()
        };
        let (a, b) = plot_calibration(&pooled, &out_dir.join("calibration"))?;
        out.extend([a.svg, a.png, b.svg, b.png]);
        for m in &report.fits_by_mode {
            let label = format!("input mode {}", m.input_mode);
            let sub = CalibrationReport {
                sweep: report
                    .sweep
                    .iter()
                    .filter(|p| p.input_mode == m.input_mode)
                    .copied()
                    .collect(),
                fit: m.fit.clone(),
                fits_by_mode: vec![],
                target: report.target.clone().filter(|t| t.fit == label),
                ..report.clone()
            };
            let (a, b) = plot_calibration(
                &sub,
                &out_dir.join(format!("calibration-m{}", m.input_mode)),
            )?;
            out.extend([a.svg, a.png, b.svg, b.png]);
        }
    }
    Ok(out)
}
