//! Why a drift is not stable by criterion (3): the change of s/s_max over the last few windows
//! split into a systematic trend and fluctuation about it.
//!
//! The window-mean measure (`super::stable`) sees both. A drift still growing has a trend; one
//! that has stopped growing still has ripples migrating through the bins and grains hopping in
//! and out of them. On the coarse-grained Case 1 these fluctuations stay correlated for about
//! 0.15 s, so a 0.2 s window averages out little of them: the window means then differ by more
//! than 5 % in some bin however long the run goes on. Fitting a straight line per bin over
//! several windows separates the two: the slope is the trend, the residuals the fluctuation, and
//! the window-mean measure applied to the residuals alone is the floor that fluctuation gives it.
//! Reported beside the judged measure, never judged: it tells the user whether running on, or
//! smaller fluctuations per bin (more grains in each: a wider span, finer parcels, wider bins),
//! is what the test needs.

use super::stable::{counted, max_abs_diff};
use serde::Serialize;

/// Windows the line is fitted over: five 0.2 s windows hold about twenty snapshots and several
/// fluctuation times, so the slope's own scatter stays well below a 5 % tolerance, while the
/// span stays short against the drift's growth in the paper's first second.
pub const TREND_WINDOWS: usize = 5;

/// The last span of the series split into a per-bin linear trend and the residual fluctuation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrendSplit {
    /// Times of the first and last counted snapshot fitted [s].
    pub from_s: f64,
    pub to_s: f64,
    /// Counted snapshots fitted.
    pub snapshots: usize,
    /// Largest per-bin |slope| of s/s_max times the window: the change a window sees from the
    /// trend alone.
    pub trend_per_window: f64,
    /// Bin of that largest slope.
    pub trend_bin: usize,
    /// Median, over the window pairs inside the span, of the window-mean measure applied to the
    /// residuals: the change the fluctuation alone gives the judged measure.
    pub fluctuation_floor: f64,
    /// Root mean square of the residuals over all bins and fitted snapshots.
    pub residual_rms: f64,
}

/// What keeps the profile from passing, when it does not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Hindrance {
    /// The trend alone exceeds the tolerance: run on.
    Growing,
    /// The trend is within the tolerance but the fluctuation floor is not: running on will not
    /// help; smaller fluctuations per bin would.
    Fluctuating,
    /// Neither alone exceeds the tolerance: the last windows held a change the fit does not
    /// explain (a late event, or the drift just starting to settle).
    Neither,
}

impl TrendSplit {
    /// Which part keeps a window-mean change from falling below `tolerance`.
    pub fn hindrance(&self, tolerance: f64) -> Hindrance {
        if self.trend_per_window >= tolerance {
            Hindrance::Growing
        } else if self.fluctuation_floor >= tolerance {
            Hindrance::Fluctuating
        } else {
            Hindrance::Neither
        }
    }

    /// One sentence for reports and logs; `x_over_h` names the trend's bin when given.
    pub fn describe(&self, tolerance: f64, window_s: f64, x_over_h: Option<&[f64]>) -> String {
        let d = 3;
        let at = x_over_h
            .and_then(|x| x.get(self.trend_bin))
            .map_or(format!("bin {}", self.trend_bin), |x| format!("x/H {x:.2}"));
        let split = format!(
            "over {:.2}-{:.2} s the linear trend changes s/s_max by {:.d$} per {window_s} s at most \
             ({at}); the fluctuation about it alone gives the window-mean measure {:.d$} \
             (residual r.m.s. {:.d$})",
            self.from_s,
            self.to_s,
            self.trend_per_window,
            self.fluctuation_floor,
            self.residual_rms
        );
        let verdict = match self.hindrance(tolerance) {
            Hindrance::Growing => "the drift is still changing: running on may pass",
            Hindrance::Fluctuating => {
                "the drift has stopped changing to the tolerance but its bins fluctuate by more: \
                 running on will not pass; smaller fluctuations per bin would (more grains per \
                 bin: a wider span, finer parcels or wider bins)"
            }
            Hindrance::Neither => "neither part alone exceeds the tolerance",
        };
        format!("{split}: {verdict}")
    }
}

/// Splits the last `TREND_WINDOWS` windows of s/s_max profiles `norm[j]` at `times[j]` (or all
/// of the series, if shorter) into trend and fluctuation. None if the span holds fewer than two
/// windows or three counted snapshots. Inputs are as `detect_stable` checks them.
pub fn split_trend(times: &[f64], norm: &[Vec<f64>], window_s: f64) -> Option<TrendSplit> {
    let keep = counted(times);
    let t_end = *times.last()?;
    let eps = 1e-9 * window_s.max(1.0);
    // (t_end - span, t_end], as the windows are half-open (`super::stable`).
    let t_from = t_end - TREND_WINDOWS as f64 * window_s + eps;
    let rows: Vec<usize> = (0..times.len())
        .filter(|&j| keep[j] && times[j] > t_from)
        .collect();
    if rows.len() < 3 || t_end - times[rows[0]] < 2.0 * window_s - eps {
        return None;
    }
    let bins = norm[rows[0]].len();
    let m = rows.len() as f64;
    let t_mean = rows.iter().map(|&j| times[j]).sum::<f64>() / m;
    let stt: f64 = rows.iter().map(|&j| (times[j] - t_mean).powi(2)).sum();
    if stt <= 0.0 {
        return None;
    }

    // Least squares per bin: y = mean + slope (t - t_mean).
    let mut residual = vec![vec![0.0; bins]; rows.len()];
    let (mut trend_per_window, mut trend_bin) = (0.0, 0);
    for b in 0..bins {
        let y_mean = rows.iter().map(|&j| norm[j][b]).sum::<f64>() / m;
        let sty: f64 = rows
            .iter()
            .map(|&j| (times[j] - t_mean) * (norm[j][b] - y_mean))
            .sum();
        let slope = sty / stt;
        for (r, &j) in rows.iter().enumerate() {
            residual[r][b] = norm[j][b] - y_mean - slope * (times[j] - t_mean);
        }
        if (slope * window_s).abs() > trend_per_window {
            trend_per_window = (slope * window_s).abs();
            trend_bin = b;
        }
    }

    // The window-mean measure on the residuals, at every window boundary stepping back from the
    // end by whole windows while both windows lie inside the fitted span.
    let mean_in = |lo: f64, hi: f64| -> Option<Vec<f64>> {
        let inside: Vec<usize> = (0..rows.len())
            .filter(|&r| times[rows[r]] > lo && times[rows[r]] <= hi)
            .collect();
        let n = inside.len() as f64;
        (!inside.is_empty()).then(|| {
            (0..bins)
                .map(|b| inside.iter().map(|&r| residual[r][b]).sum::<f64>() / n)
                .collect()
        })
    };
    let t_first = times[rows[0]];
    let mut floors = Vec::new();
    let mut hi = t_end;
    while hi - 2.0 * window_s >= t_first - window_s / 2.0 - eps {
        let mid = hi - window_s + eps;
        if let (Some(before), Some(last)) = (mean_in(mid - window_s, mid), mean_in(mid, hi)) {
            floors.push(max_abs_diff(&last, &before));
        }
        hi -= window_s;
    }
    if floors.is_empty() {
        return None;
    }
    floors.sort_by(f64::total_cmp);
    let k = floors.len();
    let fluctuation_floor = if k % 2 == 1 {
        floors[k / 2]
    } else {
        0.5 * (floors[k / 2 - 1] + floors[k / 2])
    };
    let residual_rms = (residual.iter().flatten().map(|v| v * v).sum::<f64>()
        / (rows.len() * bins).max(1) as f64)
        .sqrt();

    Some(TrendSplit {
        from_s: t_first,
        to_s: t_end,
        snapshots: rows.len(),
        trend_per_window,
        trend_bin,
        fluctuation_floor,
        residual_rms,
    })
}
