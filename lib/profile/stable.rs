//! The stable-state test of criterion (3) on a series of s/s_max profiles (Sect. 3.5, principle
//! 1: the run is cut when s/s_max "basically remains unchanged"; Sect. 4.3: stable after about
//! 1.0 s).
//!
//! "s/s_max changes by less than the tolerance over the window" is measured in one of two ways,
//! chosen by name (`stable_state.measure` in the criteria file); both are always computed and
//! reported, the named one is judged:
//! - `window_mean` (default): the per-bin change between s/s_max averaged over the last window
//!   and averaged over the window before it. A drift that has stopped growing still has grains
//!   hopping in and out of single bins and ripples migrating along it; the window average filters
//!   what moves faster than the window, so a stationary profile passes however noisy its
//!   snapshots are, while a drift growing at a rate r still shows r x window.
//! - `snapshot`: the per-bin change of every snapshot in the window from the one at its start.
//!   Its floor is the snapshot-to-snapshot noise, which on the 0.09 m bins of Case 1 is 0.05-0.07
//!   of s_max: at or above a 5 % tolerance, so it fails profiles that no longer change.

use super::trend::{split_trend, Hindrance, TrendSplit};
use super::window::{counted, max_abs_diff, mean_in, median};
use super::ProfileError;
use serde::{Deserialize, Serialize};

/// How the change of s/s_max over the window is measured (see the module notes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StableMeasure {
    /// Window-averaged profile against the one of the window before.
    #[default]
    WindowMean,
    /// Every snapshot in the window against the one at its start.
    Snapshot,
}

impl StableMeasure {
    /// The name used in criteria files and reports.
    pub fn name(self) -> &'static str {
        match self {
            StableMeasure::WindowMean => "window_mean",
            StableMeasure::Snapshot => "snapshot",
        }
    }

    /// Simulated time a series must cover before the measure gives a verdict [s].
    pub fn span_needed_s(self, window_s: f64) -> f64 {
        match self {
            StableMeasure::WindowMean => 2.0 * window_s,
            StableMeasure::Snapshot => window_s,
        }
    }
}

/// Criterion (3)'s rule: the tolerance on the change of s/s_max in any bin, the window it is
/// measured over [s] and the measure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StableRule {
    pub tolerance: f64,
    pub window_s: f64,
    pub measure: StableMeasure,
}

impl StableRule {
    pub fn new(tolerance: f64, window_s: f64, measure: StableMeasure) -> Self {
        Self {
            tolerance,
            window_s,
            measure,
        }
    }
}

impl Default for StableRule {
    /// The 5 % over 0.2 s, by window means.
    fn default() -> Self {
        Self::new(0.05, 0.2, StableMeasure::WindowMean)
    }
}

/// Result of the stable-state test.
#[derive(Clone, Debug, Serialize)]
pub struct StableState {
    /// The judged measure.
    pub measure: StableMeasure,
    /// Largest allowed change of s/s_max in any bin (default 0.05).
    pub tolerance: f64,
    /// Simulated time over which the change is measured (default 0.2 s).
    pub window_s: f64,
    /// By the judged measure, the earliest time from which the profile stays stable to the end
    /// of the series. `window_mean`: the boundary t between the two windows of the first
    /// comparison from which every later one is below the tolerance (the profile averaged over
    /// the window after t equals the one averaged over the window before t, to the tolerance).
    /// A drift that stops abruptly at T is placed within a snapshot interval after T; one that
    /// fades out is placed where its change over a window falls below the tolerance, so the
    /// time depends on the tolerance. Windows are spans of time, not counts of snapshots.
    /// `snapshot`: the earliest snapshot t such that, for it and every later snapshot t', the
    /// snapshots in [t', t' + window] differ from the one at t' by less than the tolerance (the
    /// window after t covered by snapshots).
    pub t_stable_s: Option<f64>,
    /// The judged measure over the last window of the series (None if the series is too short:
    /// two windows for `window_mean`, one for `snapshot`).
    pub final_change: Option<f64>,
    /// `final_change < tolerance`.
    pub stable_at_end: bool,
    /// The `snapshot` measure over the last window: the largest change relative to the last
    /// snapshot at or before t_end - window.
    pub snapshot_change: Option<f64>,
    /// The median, over consecutive snapshot pairs in the last window, of the largest per-bin
    /// change from one snapshot to the next. Over one snapshot interval a steady drift moves
    /// least, so this is the floor the `snapshot` measure sees from grain-count noise and
    /// migrating ripples alone (None without such a pair).
    pub snapshot_noise_floor: Option<f64>,
    /// The `window_mean` measure over the last two windows.
    pub window_mean_change: Option<f64>,
    /// The `window_mean` measure at every snapshot that has two windows before it: (t, change),
    /// to show how the drift converges.
    pub window_mean_history: Vec<(f64, f64)>,
    /// The largest per-bin change from each distinct snapshot to the one before: (t, change).
    pub snapshot_step_history: Vec<(f64, f64)>,
    /// The last windows split into trend and fluctuation (`super::trend`), to say what keeps the
    /// profile from passing; None on a series shorter than two windows.
    pub trend: Option<TrendSplit>,
    /// The split as it stood at every counted snapshot with the fitted span behind it, to show
    /// which part the drift's change comes down to.
    pub trend_history: Vec<TrendPoint>,
}

impl StableState {
    /// The judged measure's figure and the other measure's, each as "what it compares: value"
    /// to `digits` decimals, for reports and logs.
    pub fn describe(&self, digits: usize) -> (String, String) {
        let or_na = |v: Option<f64>| v.map_or("n/a".into(), |v| format!("{v:.digits$}"));
        let by_means = format!(
            "change of the {w} s-averaged s/s_max from the window before: {}",
            or_na(self.window_mean_change),
            w = self.window_s
        );
        let by_snapshots = format!(
            "largest change of a snapshot within the last {w} s: {}",
            or_na(self.snapshot_change),
            w = self.window_s
        );
        match self.measure {
            StableMeasure::WindowMean => (by_means, by_snapshots),
            StableMeasure::Snapshot => (by_snapshots, by_means),
        }
    }

    /// Why the judged window-mean measure fails at the end (`super::trend`), to `digits`
    /// decimals; None when it passes, when the series is too short for the split, or under the
    /// `snapshot` measure, whose failures the split does not explain.
    pub fn why_not(&self, x_over_h: Option<&[f64]>, digits: usize) -> Option<String> {
        if self.stable_at_end || self.measure != StableMeasure::WindowMean {
            return None;
        }
        let split = self.trend.as_ref()?;
        Some(split.describe(self.tolerance, self.window_s, x_over_h, digits))
    }
}

/// The trend/fluctuation split at one snapshot (`super::trend`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrendPoint {
    pub t_s: f64,
    pub trend_per_window: f64,
    pub fluctuation_floor: f64,
    /// What kept the profile from passing, or would have (by the rule's tolerance).
    pub hindrance: Hindrance,
}

/// s/s_max averaged over the snapshots in (from_s, to_s].
#[derive(Clone, Debug, PartialEq)]
pub struct WindowMean {
    pub from_s: f64,
    pub to_s: f64,
    pub s_over_smax: Vec<f64>,
}

/// The two window means the `window_mean` measure compares at the end of the series, earlier
/// first (None if the series does not cover two windows).
pub fn last_window_means(
    times: &[f64],
    norm: &[Vec<f64>],
    window_s: f64,
) -> Option<[WindowMean; 2]> {
    let n = times.len();
    if n == 0 || norm.len() != n {
        return None;
    }
    Series::new(times, norm, window_s).window_pair(n - 1)
}

/// Stable-state test on s/s_max profiles `norm[j]` at `times[j]` (strictly increasing).
pub fn detect_stable(
    times: &[f64],
    norm: &[Vec<f64>],
    rule: StableRule,
) -> Result<StableState, ProfileError> {
    let StableRule {
        tolerance,
        window_s,
        measure,
    } = rule;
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
    // A NaN bin would drop out of every max and read as "no change".
    if let Some(j) = norm
        .iter()
        .position(|p| p.len() != norm[0].len() || p.iter().any(|v| !v.is_finite()))
    {
        return Err(ProfileError::Input(format!(
            "profile {j} (t = {} s) has {} bins, the first {}, or a non-finite s/s_max",
            times[j],
            norm[j].len(),
            norm[0].len()
        )));
    }
    let series = Series::new(times, norm, window_s);
    let means = series.window_mean_changes();
    let steps = series.step_changes();
    let window_mean_change = means.last().copied().flatten();
    let snapshot_change = series.snapshot_final_change();
    let (t_stable_s, final_change) = match measure {
        StableMeasure::WindowMean => (
            series.window_mean_stable_from(&means, tolerance),
            window_mean_change,
        ),
        StableMeasure::Snapshot => (series.snapshot_stable_from(tolerance), snapshot_change),
    };
    Ok(StableState {
        measure,
        tolerance,
        window_s,
        t_stable_s,
        final_change,
        stable_at_end: final_change.is_some_and(|c| c < tolerance),
        snapshot_change,
        snapshot_noise_floor: series.noise_floor(&steps),
        window_mean_change,
        window_mean_history: times
            .iter()
            .zip(&means)
            .filter_map(|(&t, c)| c.map(|c| (t, c)))
            .collect(),
        snapshot_step_history: steps,
        trend: split_trend(times, norm, window_s),
        trend_history: (0..times.len())
            .filter(|&j| series.keep[j])
            .filter_map(|j| {
                split_trend(&times[..=j], &norm[..=j], window_s).map(|s| TrendPoint {
                    t_s: times[j],
                    trend_per_window: s.trend_per_window,
                    fluctuation_floor: s.fluctuation_floor,
                    hindrance: s.hindrance(tolerance),
                })
            })
            .collect(),
    })
}

struct Series<'a> {
    times: &'a [f64],
    norm: &'a [Vec<f64>],
    window_s: f64,
    /// Float slack so that snapshots every 0.05 s cover a 0.2 s window exactly.
    eps: f64,
    /// Snapshots that count (see [`counted`]).
    keep: Vec<bool>,
}

impl<'a> Series<'a> {
    fn new(times: &'a [f64], norm: &'a [Vec<f64>], window_s: f64) -> Self {
        Self {
            times,
            norm,
            window_s,
            eps: 1e-9 * window_s.max(1.0),
            keep: counted(times),
        }
    }

    /// Mean of the counted profiles with lo < t <= hi (None if there is none).
    fn mean(&self, lo: f64, hi: f64) -> Option<Vec<f64>> {
        mean_in(self.times, self.norm, |j| self.keep[j], lo, hi)
    }

    /// The two windows ending at snapshot j, earlier first, where the series covers 2w before
    /// t_j: ((lo, hi], mean) each.
    fn window_pair(&self, j: usize) -> Option<[WindowMean; 2]> {
        let (times, w, eps) = (self.times, self.window_s, self.eps);
        if times[j] - times[0] < 2.0 * w - eps {
            return None;
        }
        let t1 = times[j] - w + eps;
        let last = self.mean(t1, times[j])?;
        let before = self.mean(t1 - w, t1)?;
        Some([
            WindowMean {
                from_s: times[j] - 2.0 * w,
                to_s: times[j] - w,
                s_over_smax: before,
            },
            WindowMean {
                from_s: times[j] - w,
                to_s: times[j],
                s_over_smax: last,
            },
        ])
    }

    /// Per snapshot j: the per-bin max of |mean over (t_j - w, t_j] - mean over
    /// (t_j - 2w, t_j - w]| (None where the series does not cover 2w before t_j, where a window
    /// holds no snapshot, and at a snapshot that does not count).
    fn window_mean_changes(&self) -> Vec<Option<f64>> {
        (0..self.times.len())
            .map(|j| {
                self.keep[j]
                    .then(|| self.window_pair(j))
                    .flatten()
                    .map(|[a, b]| max_abs_diff(&b.s_over_smax, &a.s_over_smax))
            })
            .collect()
    }

    /// The boundary between the windows of the earliest comparison from which every later one
    /// is quiet.
    fn window_mean_stable_from(&self, changes: &[Option<f64>], tolerance: f64) -> Option<f64> {
        let mut from = None;
        for j in (0..changes.len()).rev().filter(|&j| self.keep[j]) {
            match changes[j] {
                Some(c) if c < tolerance => from = Some(self.times[j] - self.window_s),
                _ => break,
            }
        }
        from
    }

    /// The `snapshot` measure's earliest stable time (see `StableState::t_stable_s`).
    fn snapshot_stable_from(&self, tolerance: f64) -> Option<f64> {
        let (times, norm, n) = (self.times, self.norm, self.times.len());
        // quiet[k]: every snapshot after t_k up to the first at or beyond t_k + window (or to
        // the end of the series, if it ends first) differs from the one at t_k by less than the
        // tolerance; covered[k]: the series reaches t_k + window.
        let mut quiet = vec![true; n];
        let mut covered = vec![false; n];
        for k in 0..n {
            for j in k + 1..n {
                if max_abs_diff(&norm[j], &norm[k]) >= tolerance {
                    quiet[k] = false;
                    break;
                }
                if times[j] - times[k] >= self.window_s - self.eps {
                    covered[k] = true;
                    break;
                }
            }
        }
        // Stable from t_k: this and every later window quiet, and at least this one complete,
        // so an early lull before the drift forms does not count.
        let mut t_stable = None;
        for k in (0..n).rev() {
            if !quiet[k] {
                break;
            }
            if covered[k] {
                t_stable = Some(times[k]);
            }
        }
        t_stable
    }

    /// The `snapshot` measure over the last window.
    fn snapshot_final_change(&self) -> Option<f64> {
        let (times, norm, n) = (self.times, self.norm, self.times.len());
        if n == 0 || times[n - 1] - times[0] < self.window_s - self.eps {
            return None;
        }
        let t_ref = times[n - 1] - self.window_s + self.eps;
        let r = (0..n).rev().find(|&j| times[j] <= t_ref).unwrap_or(0);
        Some(
            (r + 1..n)
                .map(|j| max_abs_diff(&norm[j], &norm[r]))
                .fold(0.0, f64::max),
        )
    }

    /// (t_j, per-bin max change from the counted snapshot before) for each counted j but the
    /// first.
    fn step_changes(&self) -> Vec<(f64, f64)> {
        let counted: Vec<usize> = (0..self.times.len()).filter(|&j| self.keep[j]).collect();
        counted
            .windows(2)
            .map(|w| {
                (
                    self.times[w[1]],
                    max_abs_diff(&self.norm[w[1]], &self.norm[w[0]]),
                )
            })
            .collect()
    }

    /// Median, over the steps between counted snapshots (`steps`, from [`Self::step_changes`])
    /// ending in the last window (times > t_end - window), of the per-bin max change.
    fn noise_floor(&self, steps: &[(f64, f64)]) -> Option<f64> {
        let t_from = *self.times.last()? - self.window_s + self.eps;
        let changes: Vec<f64> = steps
            .iter()
            .copied()
            .filter(|&(t, _)| t > t_from)
            .map(|(_, c)| c)
            .collect();
        median(changes)
    }
}
