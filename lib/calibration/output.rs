//! calibration.toml, calibration.csv and the chart of mean particle kinetic energy against
//! inflow rate and inlet speed with the compensated speed for a target rate marked.

use super::equations::{inequality_30, lambda_n, t_c, Inequality30};
use super::fit::{PowerLawFit, SweepPoint};
use super::scenario::Snowfall;
use super::CalibrationError;
use crate::report::{self, LineChart, MarkedPoint, Series, SeriesKind, Written};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One coupled run as the calibration sees it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunInput {
    pub name: String,
    /// Particles on the roof at the end (n_C = n_N, Eq. 26).
    pub n_c: f64,
    /// Inflow rate n_tC, 1/s (0 for mode 1).
    pub n_tc_per_s: f64,
    /// Simulated time of the run, s.
    pub t_run_s: f64,
    /// Mean particle kinetic energy, J (Eq. 32 over the particle count).
    pub mean_ke_j: f64,
    pub inlet_speed_m_s: f64,
    /// Input mode of Fig. 3 (0 unknown).
    #[serde(default)]
    pub input_mode: u8,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunCalibration {
    pub input: RunInput,
    /// Eq. (27), s and h.
    pub t_n_s: f64,
    pub t_n_h: f64,
    /// Eq. (28), when there is inflow.
    pub t_c_eq28_s: Option<f64>,
    /// Eq. (29).
    pub lambda_n: Option<f64>,
    /// Inequality (30) with T_C = the simulated time.
    pub inequality_30: Option<Inequality30>,
    /// T_N / t_run.
    pub acceleration: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ScenarioSummary {
    pub snowfall: Snowfall,
    pub depth_rate_mm_per_h: f64,
    /// Particles per metre of settled depth on the roof (n0/h0).
    pub particles_per_m_depth: f64,
    /// n_tN, 1/s.
    pub n_tn_per_s: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CompensatedSpeed {
    pub target_rate_per_s: f64,
    /// The mean particle energy to keep (principle 3), J.
    pub target_mean_ke_j: f64,
    /// Eq. (34) evaluated with the fit, m/s.
    pub inlet_speed_m_s: f64,
    /// Which fit gave it: "all points" or "input mode <m>".
    #[serde(default)]
    pub fit: String,
    /// The speed within two standard errors of the fitted ln v at the target (the fit's
    /// uncertainty, not a run's scatter about it), m/s; NaN in files written before.
    #[serde(default = "nan")]
    pub inlet_speed_low_m_s: f64,
    #[serde(default = "nan")]
    pub inlet_speed_high_m_s: f64,
}

fn nan() -> f64 {
    f64::NAN
}

/// The Eq. (34) fit of the points of one input mode (when the sweep has several): the mean
/// energy per particle of a bed-plus-inflow run includes the resting bed, that of an
/// inflow-only run does not, so the two follow different laws.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ModeFit {
    pub input_mode: u8,
    pub fit: Option<PowerLawFit>,
    /// Why there is no fit (too few points, no spread).
    #[serde(default)]
    pub note: String,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CalibrationReport {
    pub scenario: ScenarioSummary,
    pub runs: Vec<RunCalibration>,
    pub sweep: Vec<SweepPoint>,
    /// Fit over all points, whatever their mode.
    pub fit: Option<PowerLawFit>,
    /// One fit per input mode, when the sweep has more than one.
    #[serde(default)]
    pub fits_by_mode: Vec<ModeFit>,
    pub target: Option<CompensatedSpeed>,
    /// Runs of the sweep that stopped on a numerical error and are left out of everything above.
    #[serde(default)]
    pub failed_runs: Vec<FailedRun>,
    /// The span of the sweep's slab, m: the rates n_tC are per this span (another scene's rate
    /// must be rescaled to it before the fit is evaluated there).
    #[serde(default)]
    pub span_m: Option<f64>,
}

/// A sweep run that stopped on a numerical error (its `failed` file, written by make calibrate).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailedRun {
    pub name: String,
    pub reason: String,
}

/// Eqs. (26)-(30) for each run under the snowfall scenario.
pub fn calibrate_runs(
    snowfall: &Snowfall,
    particles_per_m_depth: f64,
    runs: &[RunInput],
) -> Result<(ScenarioSummary, Vec<RunCalibration>), CalibrationError> {
    let n_tn = snowfall.natural_rate_per_s(particles_per_m_depth)?;
    let summary = ScenarioSummary {
        snowfall: *snowfall,
        depth_rate_mm_per_h: snowfall.depth_rate_m_per_s()? * 1000.0 * 3600.0,
        particles_per_m_depth,
        n_tn_per_s: n_tn,
    };
    let mut out = Vec::new();
    for r in runs {
        if !(r.t_run_s > 0.0) {
            return Err(CalibrationError::Input(format!(
                "run '{}': simulated time {} s must be > 0",
                r.name, r.t_run_s
            )));
        }
        let t_n_s = super::equations::t_n(r.n_c, n_tn)?;
        let inflow = r.n_tc_per_s > 0.0;
        let lam = inflow.then(|| lambda_n(n_tn, r.n_tc_per_s));
        out.push(RunCalibration {
            input: r.clone(),
            t_n_s,
            t_n_h: t_n_s / 3600.0,
            t_c_eq28_s: if inflow {
                Some(t_c(r.n_c, r.n_tc_per_s)?)
            } else {
                None
            },
            lambda_n: lam,
            inequality_30: lam.map(|l| inequality_30(r.t_run_s, l, t_n_s)),
            acceleration: t_n_s / r.t_run_s,
        });
    }
    Ok((summary, out))
}

fn io_err(path: &Path) -> impl Fn(String) -> CalibrationError + '_ {
    move |m| CalibrationError::Io {
        path: path.display().to_string(),
        message: m,
    }
}

/// calibration.toml.
pub fn write_calibration_toml(r: &CalibrationReport, path: &Path) -> Result<(), CalibrationError> {
    let text = toml::to_string_pretty(r).map_err(|e| io_err(path)(e.to_string()))?;
    let header = "# snowdrift calibration (Zhao et al. 2016, Sect. 3.5, Eqs. 25-34)\n";
    std::fs::write(path, format!("{header}{text}")).map_err(|e| io_err(path)(e.to_string()))
}

/// calibration.csv: one row per sweep point with its input mode, the fitted speed and log
/// residual of the fit over all points and of its mode's fit.
pub fn write_calibration_csv(r: &CalibrationReport, path: &Path) -> Result<(), CalibrationError> {
    let mut comments = Vec::new();
    let head = |label: &str, fit: &PowerLawFit| {
        format!(
            "{label}: {}: a = {:.6e}, b = {:.6}, c = {:.6}, R^2(ln v) = {:.6}, rms ln residual = {:.4e}, condition number = {:.1}",
            fit.form, fit.a, fit.b, fit.c, fit.r2_log, fit.rms_residual_log, fit.condition_number
        )
    };
    if let Some(fit) = &r.fit {
        comments.push(head("all points", fit));
    }
    for m in &r.fits_by_mode {
        match &m.fit {
            Some(f) => comments.push(head(&format!("input mode {}", m.input_mode), f)),
            None => comments.push(format!("input mode {}: no fit: {}", m.input_mode, m.note)),
        }
    }
    let mut rows = Vec::new();
    let cell = |fit: Option<&PowerLawFit>, p: &SweepPoint, k: Option<usize>| match (fit, k) {
        (Some(f), Some(k)) => (
            format!("{:.6}", f.inlet_speed(p.mean_ke_j, p.inflow_rate_per_s)),
            format!("{:.6e}", f.residuals_log.get(k).copied().unwrap_or(0.0)),
        ),
        _ => (String::new(), String::new()),
    };
    for (i, p) in r.sweep.iter().enumerate() {
        let (fv, res) = cell(r.fit.as_ref(), p, Some(i));
        let mode_fit = r
            .fits_by_mode
            .iter()
            .find(|m| m.input_mode == p.input_mode)
            .and_then(|m| m.fit.as_ref());
        // Index of this point among its mode's points, the order the mode fit saw them in.
        let k = r.sweep[..i]
            .iter()
            .filter(|q| q.input_mode == p.input_mode)
            .count();
        let (mfv, mres) = cell(mode_fit, p, Some(k));
        rows.push(vec![
            p.input_mode.to_string(),
            format!("{:.6}", p.inlet_speed_m_s),
            format!("{:.6}", p.inflow_rate_per_s),
            format!("{:.6e}", p.mean_ke_j),
            fv,
            res,
            mfv,
            mres,
        ]);
    }
    let text = crate::report::csv_text(
        &comments,
        &[
            "input_mode",
            "inlet_speed_m_s",
            "inflow_rate_per_s",
            "mean_ke_j",
            "fitted_speed_m_s",
            "residual_log",
            "mode_fitted_speed_m_s",
            "mode_residual_log",
        ],
        rows,
    );
    std::fs::write(path, text).map_err(|e| io_err(path)(e.to_string()))
}

/// Distinct values of `key` (relative tolerance 1e-6), in increasing order.
fn groups(points: &[SweepPoint], key: impl Fn(&SweepPoint) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = points.iter().map(&key).collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-6 * b.abs().max(1e-30));
    v
}

/// Two charts: `stem-rate` (E against n_tC, one series per inlet speed, fitted curves) and
/// `stem-speed` (E against v_b, one series per inflow rate, fitted curves); the target's
/// compensated speed is marked on both.
pub fn plot_calibration(
    r: &CalibrationReport,
    stem: &Path,
) -> Result<(Written, Written), CalibrationError> {
    let name = stem
        .file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "calibration".into());
    let rate_stem = stem.with_file_name(format!("{name}-rate"));
    let speed_stem = stem.with_file_name(format!("{name}-speed"));
    let mut modes: Vec<u8> = r.sweep.iter().map(|p| p.input_mode).collect();
    modes.sort_unstable();
    modes.dedup();
    let which = match modes.as_slice() {
        [0] => String::new(),
        [m] => format!(", input mode {m}"),
        ms => format!(
            ", input modes {} pooled",
            ms.iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join("+")
        ),
    };
    let mut by_rate = LineChart::new(
        &format!("Mean particle kinetic energy vs inflow rate{which}"),
        "inflow rate n_tC (1/s)",
        "mean particle KE (J)",
    );
    let mut by_speed = LineChart::new(
        &format!("Mean particle kinetic energy vs inlet speed{which}"),
        "inlet speed v_b (m/s)",
        "mean particle KE (J)",
    );
    if r.sweep.is_empty() {
        return Err(CalibrationError::Input(
            "calibration chart: empty sweep".into(),
        ));
    }
    by_rate.legend = report::LegendCorner::UpperRight;
    by_speed.legend = report::LegendCorner::UpperLeft;
    let speeds = groups(&r.sweep, |p| p.inlet_speed_m_s);
    let rates = groups(&r.sweep, |p| p.inflow_rate_per_s);
    // Fitted curves span the sweep and the target, so the mark sits on its curve.
    let (mut nmin, mut nmax) = (rates[0], rates[rates.len() - 1]);
    let (mut vmin, mut vmax) = (speeds[0], speeds[speeds.len() - 1]);
    if let Some(t) = &r.target {
        nmin = nmin.min(t.target_rate_per_s);
        nmax = nmax.max(t.target_rate_per_s);
        vmin = vmin.min(t.inlet_speed_m_s);
        vmax = vmax.max(t.inlet_speed_m_s);
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-30);
    for (gi, &v) in speeds.iter().enumerate() {
        let pts: Vec<&SweepPoint> = r
            .sweep
            .iter()
            .filter(|p| close(p.inlet_speed_m_s, v))
            .collect();
        by_rate.series.push(
            Series::new(
                &format!("runs, v_b = {v:.1} m/s"),
                pts.iter().map(|p| p.inflow_rate_per_s).collect(),
                pts.iter().map(|p| p.mean_ke_j).collect(),
                SeriesKind::Points,
            )
            .with_colour(gi),
        );
    }
    for (gi, &n) in rates.iter().enumerate() {
        let pts: Vec<&SweepPoint> = r
            .sweep
            .iter()
            .filter(|p| close(p.inflow_rate_per_s, n))
            .collect();
        by_speed.series.push(
            Series::new(
                &format!("runs, n_tC = {n:.0}/s"),
                pts.iter().map(|p| p.inlet_speed_m_s).collect(),
                pts.iter().map(|p| p.mean_ke_j).collect(),
                SeriesKind::Points,
            )
            .with_colour(gi),
        );
    }
    if let Some(fit) = &r.fit {
        for (gi, &v) in speeds.iter().enumerate() {
            let ns: Vec<f64> = (0..=60)
                .map(|i| nmin + (nmax - nmin) * i as f64 / 60.0)
                .collect();
            by_rate.series.push(
                Series::new(
                    &format!("fit, v_b = {v:.1} m/s"),
                    ns.clone(),
                    ns.iter().map(|&n| fit.energy(v, n)).collect(),
                    SeriesKind::Line,
                )
                .with_colour(gi),
            );
        }
        for (gi, &n) in rates.iter().enumerate() {
            let vs: Vec<f64> = (0..=60)
                .map(|i| vmin + (vmax - vmin) * i as f64 / 60.0)
                .collect();
            by_speed.series.push(
                Series::new(
                    &format!("fit, n_tC = {n:.0}/s"),
                    vs.clone(),
                    vs.iter().map(|&v| fit.energy(v, n)).collect(),
                    SeriesKind::Line,
                )
                .with_colour(gi),
            );
        }
    }
    if let (Some(t), Some(fit)) = (&r.target, &r.fit) {
        // The compensated speed's curve passes through the target: energy kept at the new rate.
        let ns: Vec<f64> = (0..=60)
            .map(|i| nmin + (nmax - nmin) * i as f64 / 60.0)
            .collect();
        by_rate.series.push(
            Series::new(
                &format!("fit, compensated v_b = {:.2} m/s", t.inlet_speed_m_s),
                ns.clone(),
                ns.iter()
                    .map(|&n| fit.energy(t.inlet_speed_m_s, n))
                    .collect(),
                SeriesKind::Dashed,
            )
            .with_colour(6),
        );
        by_rate.series.push(
            Series::new(
                "target mean KE",
                vec![nmin, nmax],
                vec![t.target_mean_ke_j, t.target_mean_ke_j],
                SeriesKind::Dashed,
            )
            .with_colour(3),
        );
    }
    if let Some(t) = &r.target {
        let label = format!(
            "v_b = {:.2} m/s for n_tC = {:.0}/s",
            t.inlet_speed_m_s, t.target_rate_per_s
        );
        by_rate.marks.push(MarkedPoint {
            x: t.target_rate_per_s,
            y: t.target_mean_ke_j,
            label: label.clone(),
        });
        by_speed.marks.push(MarkedPoint {
            x: t.inlet_speed_m_s,
            y: t.target_mean_ke_j,
            label,
        });
    }
    let map = |e: report::ReportError| CalibrationError::Io {
        path: stem.display().to_string(),
        message: e.to_string(),
    };
    Ok((
        report::write_line_chart(&by_rate, &rate_stem).map_err(map)?,
        report::write_line_chart(&by_speed, &speed_stem).map_err(map)?,
    ))
}
