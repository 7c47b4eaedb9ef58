//! Profile metrics: peak, erosion at the step, the evolution of s/s_max and its stable state
//! (`super::stable`).

use super::depth::DepthProfile;
use super::stable::{detect_stable, StableRule, StableState};
use super::window::max_abs_diff;
use super::ProfileError;
use serde::Serialize;

/// One snapshot of the evolution: time and s (measure 1) per bin.
#[derive(Clone, Debug, Serialize)]
pub struct Snapshot {
    pub time_s: f64,
    pub s_m: Vec<f64>,
}

/// s/s_max of a profile (zeros if the roof is bare).
pub fn normalised(s: &[f64]) -> Vec<f64> {
    let m = s.iter().cloned().fold(0.0, f64::max);
    s.iter()
        .map(|v| if m > 0.0 { v / m } else { 0.0 })
        .collect()
}

/// Everything metrics.json holds.
#[derive(Clone, Debug, Serialize)]
pub struct ProfileMetrics {
    /// S_d used for s/S_d (the initial depth h0 for simulations, Sect. 4.4), m.
    pub s_d_m: f64,
    pub h0_m: f64,
    pub bin_width_m: f64,
    pub solid_fraction: f64,
    pub n_resting: usize,
    pub peak_s_over_sd: f64,
    pub peak_x_over_h: f64,
    /// Bins averaged at the step end for the erosion figures.
    pub end_bins: usize,
    /// s averaged over the last `end_bins` bins (next to the step wall), m.
    pub end_s_m: f64,
    /// h0 - end_s: positive = eroded below the initial depth (the pit of Fig. 10), m.
    pub end_erosion_depth_m: f64,
    /// Max over bins of |s/s_max(last) - s/s_max(previous)| (None with fewer than 2 snapshots).
    pub last_change_s_over_smax: Option<f64>,
    pub stable: StableState,
    /// x/H of the bin centres (the strip plot's columns).
    pub x_over_h: Vec<f64>,
    pub evolution_times_s: Vec<f64>,
    /// s/s_max per snapshot per bin.
    pub evolution_s_over_smax: Vec<Vec<f64>>,
}

/// Metrics of the final profile and the snapshot series (which should end with it).
pub fn profile_metrics(
    last: &DepthProfile,
    h0_m: f64,
    s_d_m: f64,
    snapshots: &[Snapshot],
    end_bins: usize,
    rule: StableRule,
) -> Result<ProfileMetrics, ProfileError> {
    if !(s_d_m > 0.0) {
        return Err(ProfileError::Input(format!("S_d = {s_d_m} m must be > 0")));
    }
    let nb = last.s_volume_m.len();
    if let Some(j) = snapshots.iter().position(|s| s.s_m.len() != nb) {
        return Err(ProfileError::Input(format!(
            "snapshot {j} has {} bins, the profile {nb}",
            snapshots[j].s_m.len()
        )));
    }
    let xh = last.x_over_h();
    let ratio = last.s_over_sd(s_d_m);
    let (mut ib, mut peak) = (0, f64::NEG_INFINITY);
    for (b, &r) in ratio.iter().enumerate() {
        if r > peak {
            peak = r;
            ib = b;
        }
    }
    let end_bins = end_bins.clamp(1, nb);
    let end_s = last.s_volume_m[nb - end_bins..].iter().sum::<f64>() / end_bins as f64;
    let times: Vec<f64> = snapshots.iter().map(|s| s.time_s).collect();
    let norm: Vec<Vec<f64>> = snapshots.iter().map(|s| normalised(&s.s_m)).collect();
    let last_change =
        (norm.len() >= 2).then(|| max_abs_diff(&norm[norm.len() - 1], &norm[norm.len() - 2]));
    let stable = detect_stable(&times, &norm, rule)?;
    Ok(ProfileMetrics {
        s_d_m,
        h0_m,
        bin_width_m: last.bin_width_m,
        solid_fraction: last.options.solid_fraction,
        n_resting: last.n_resting,
        peak_s_over_sd: peak,
        peak_x_over_h: xh[ib],
        end_bins,
        end_s_m: end_s,
        end_erosion_depth_m: h0_m - end_s,
        last_change_s_over_smax: last_change,
        stable,
        x_over_h: xh,
        evolution_times_s: times,
        evolution_s_over_smax: norm,
    })
}

/// Write metrics.json (pretty-printed).
pub fn write_metrics_json(m: &ProfileMetrics, path: &std::path::Path) -> Result<(), ProfileError> {
    let io = |e: String| ProfileError::Io {
        path: path.display().to_string(),
        message: e,
    };
    let text = serde_json::to_string_pretty(m).map_err(|e| io(e.to_string()))?;
    std::fs::write(path, text).map_err(|e| io(e.to_string()))
}
