//! Profile metrics and the stable-state detector (Sect. 3.5, principle 1: the run is cut when
//! s/s_max "basically remains unchanged"; Sect. 4.3: stable after about 1.0 s).

use super::depth::DepthProfile;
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

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// Result of the stable-state test.
#[derive(Clone, Debug, Serialize)]
pub struct StableState {
    /// Largest allowed change of s/s_max in any bin (default 0.05).
    pub tolerance: f64,
    /// Simulated time the change must stay below the tolerance (default 0.2 s).
    pub window_s: f64,
    /// Earliest snapshot time t from which the profile stays stable: for t and every later
    /// snapshot t', the snapshots in [t', t' + window] differ from the one at t' by less than the
    /// tolerance in every bin (the window after t must be covered by snapshots).
    pub t_stable_s: Option<f64>,
    /// Over the last window of the series: largest change relative to the last snapshot at or
    /// before t_end - window (None if the series is shorter than the window).
    pub final_window_max_change: Option<f64>,
    /// `final_window_max_change < tolerance`.
    pub stable_at_end: bool,
    /// Reported beside the criterion, never judged: the median, over consecutive snapshot pairs
    /// in the last window, of the largest per-bin change from one snapshot to the next. Over one
    /// snapshot interval a steady drift moves least, so this is the floor the per-bin measure
    /// sees from grain-count noise and migrating ripples alone (None without such a pair).
    pub snapshot_noise_floor: Option<f64>,
    /// Reported, never judged: the largest per-bin change between s/s_max averaged over the last
    /// window and averaged over the window before it, which filters what moves faster than the
    /// window (None if the series does not cover two windows).
    pub window_mean_change: Option<f64>,
}

/// Stable-state detector on s/s_max profiles `norm[j]` at `times[j]` (strictly increasing).
pub fn detect_stable(
    times: &[f64],
    norm: &[Vec<f64>],
    tolerance: f64,
    window_s: f64,
) -> Result<StableState, ProfileError> {
    if times.len() != norm.len() {
        return Err(ProfileError::Input(format!(
            "{} snapshot times but {} profiles",
            times.len(),
            norm.len()
        )));
    }
    if times.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(ProfileError::Input(
            "snapshot times must increase strictly".into(),
        ));
    }
    // Float slack so that snapshots every 0.05 s cover a 0.2 s window exactly.
    let eps = 1e-9 * window_s.max(1.0);
    let n = times.len();
    // quiet[k]: every snapshot after t_k up to the first at or beyond t_k + window (or to the end
    // of the series, if it ends first) differs from the one at t_k by less than the tolerance;
    // covered[k]: the series reaches t_k + window.
    let mut quiet = vec![true; n];
    let mut covered = vec![false; n];
    for k in 0..n {
        for j in k + 1..n {
            if max_abs_diff(&norm[j], &norm[k]) >= tolerance {
                quiet[k] = false;
                break;
            }
            if times[j] - times[k] >= window_s - eps {
                covered[k] = true;
                break;
            }
        }
    }
    // Stable from t_k: this and every later window quiet, and at least this one complete, so an
    // early lull before the drift forms does not count.
    let mut t_stable = None;
    for k in (0..n).rev() {
        if !quiet[k] {
            break;
        }
        if covered[k] {
            t_stable = Some(times[k]);
        }
    }
    let final_change = if n > 0 && times[n - 1] - times[0] >= window_s - eps {
        let t_ref = times[n - 1] - window_s + eps;
        let r = (0..n).rev().find(|&j| times[j] <= t_ref).unwrap_or(0);
        Some(
            (r + 1..n)
                .map(|j| max_abs_diff(&norm[j], &norm[r]))
                .fold(0.0, f64::max),
        )
    } else {
        None
    };
    Ok(StableState {
        tolerance,
        window_s,
        t_stable_s: t_stable,
        final_window_max_change: final_change,
        stable_at_end: final_change.is_some_and(|c| c < tolerance),
        snapshot_noise_floor: noise_floor(times, norm, window_s, eps),
        window_mean_change: window_mean_change(times, norm, window_s, eps),
    })
}

/// Median over consecutive pairs ending in the last window (times > t_end - window) of the
/// per-bin max change. Pairs closer than half the median spacing of the series are left out: a
/// resumed run's first snapshot repeats the state its predecessor ended with.
fn noise_floor(times: &[f64], norm: &[Vec<f64>], window_s: f64, eps: f64) -> Option<f64> {
    let n = times.len();
    if n < 2 {
        return None;
    }
    let mut gaps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_by(f64::total_cmp);
    let typical = gaps[gaps.len() / 2];
    let t_from = times[n - 1] - window_s + eps;
    let mut changes: Vec<f64> = (1..n)
        .filter(|&j| times[j] > t_from && times[j] - times[j - 1] >= 0.5 * typical)
        .map(|j| max_abs_diff(&norm[j], &norm[j - 1]))
        .collect();
    if changes.is_empty() {
        return None;
    }
    changes.sort_by(f64::total_cmp);
    let m = changes.len();
    Some(if m % 2 == 1 {
        changes[m / 2]
    } else {
        0.5 * (changes[m / 2 - 1] + changes[m / 2])
    })
}

/// Per-bin max of |mean over (t_end - window, t_end] - mean over (t_end - 2 window, t_end - window]|.
fn window_mean_change(times: &[f64], norm: &[Vec<f64>], window_s: f64, eps: f64) -> Option<f64> {
    let n = times.len();
    if n == 0 || times[n - 1] - times[0] < 2.0 * window_s - eps {
        return None;
    }
    let t1 = times[n - 1] - window_s + eps;
    let t0 = t1 - window_s;
    let mean = |lo: f64, hi: f64| -> Option<Vec<f64>> {
        let rows = (0..n).filter(|&j| times[j] > lo && times[j] <= hi);
        let k = rows.clone().count();
        (k > 0).then(|| {
            let mut m = vec![0.0; norm[n - 1].len()];
            for j in rows {
                m.iter_mut()
                    .zip(&norm[j])
                    .for_each(|(a, v)| *a += v / k as f64);
            }
            m
        })
    };
    let last = mean(t1, f64::INFINITY)?;
    let before = mean(t0, t1)?;
    Some(max_abs_diff(&last, &before))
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
    tolerance: f64,
    window_s: f64,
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
    let stable = detect_stable(&times, &norm, tolerance, window_s)?;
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
