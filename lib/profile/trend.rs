//! Why a drift is not stable by criterion (3): the change of s/s_max over the last few windows
//! split into a systematic trend and fluctuation about it.
//!
//! The window-mean measure (`super::stable`) sees both. A drift still growing has a trend; one
//! that has stopped growing still has ripples migrating through the bins and grains hopping in
//! and out of them. On the coarse-grained Case 1 these fluctuations stay correlated for about
//! 0.1 s, so a 0.2 s window averages out little of them: the window means then differ by more
//! than 5 % in some bin however long the run goes on. Fitting each bin over several windows
//! separates the two: the slope of the fit is the trend; what a parabola through the bin's
//! values leaves is the fluctuation (so that a trend bending within the span, as a drift still
//! forming or slowing down does, is not taken for fluctuation); and the window-mean measure
//! applied to that remainder alone is the floor the fluctuation gives it. Reported beside the
//! judged measure, never judged: it tells the user whether running on, or smaller fluctuations
//! per bin (more grains in each: a wider span, finer parcels, wider bins), is what the test
//! needs. The fit needs the whole span: over fewer windows it soaks up the fluctuation it is
//! meant to separate.

use super::window::{counted, max_abs_diff, mean_in, median};
use serde::Serialize;

/// Windows the fit spans: five 0.2 s windows hold about twenty snapshots and several
/// fluctuation times, and four window pairs to take the fluctuation floor's median over, while
/// the span stays short against the drift's growth in the paper's first second.
pub const TREND_WINDOWS: usize = 5;

/// Fluctuation floor over the profile's own median change above which the fit is taken not to
/// follow the profile (`Hindrance::Unsettled`).
pub const UNSETTLED_RATIO: f64 = 1.5;

/// Change of the latest two window pairs over the earliest two below which the profile is taken
/// to be still settling (`Hindrance::Unsettled`).
pub const SETTLING_RATIO: f64 = 0.5;

/// The last `TREND_WINDOWS` windows of a series split into a per-bin linear trend and the
/// fluctuation a parabola leaves (the residuals).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrendSplit {
    /// Times of the first and last counted snapshot fitted [s].
    pub from_s: f64,
    pub to_s: f64,
    /// Counted snapshots fitted.
    pub snapshots: usize,
    /// Largest per-bin |slope| of s/s_max (least squares, the straight line's) times the window:
    /// the change a window sees from the trend alone, averaged over the span.
    pub trend_per_window: f64,
    /// Bin of that largest slope.
    pub trend_bin: usize,
    /// Median over the bins of the slope's standard error times the window, with the residuals'
    /// lag-1 autocorrelation r1 taken into account by an effective sample size n (1 - r1) /
    /// (1 + r1) (Santer et al. 2000, J. Geophys. Res. 105, 7337-7356), less the parabola's three
    /// parameters; None when that size is 3 or less. The largest of some 25 slopes exceeds it by two or three times from noise
    /// alone.
    pub trend_standard_error: Option<f64>,
    /// Lag-1 autocorrelation of the residuals from one counted snapshot to the next, pooled
    /// over the bins.
    pub residual_lag1_correlation: f64,
    /// The window-mean measure applied to the residuals, per window pair inside the span,
    /// latest pair first.
    pub fluctuation_changes: Vec<f64>,
    /// Their median: the change the fluctuation alone gives the judged measure.
    pub fluctuation_floor: f64,
    /// The window-mean measure of the profiles themselves over the same pairs, latest first.
    pub profile_changes: Vec<f64>,
    /// Root mean square of the residuals over all bins and fitted snapshots.
    pub residual_rms: f64,
}

/// What keeps the profile from passing, when it does not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Hindrance {
    /// The trend alone exceeds the tolerance; the fluctuation floor does not: run on.
    Growing,
    /// Both exceed it: once the trend ends, the fluctuation still fails the test.
    GrowingAndFluctuating,
    /// The trend is within the tolerance but the fluctuation floor is not: running on is unlikely
    /// to help; smaller fluctuations per bin would.
    Fluctuating,
    /// Neither alone exceeds it: the two add up, or the last pair of windows drew above the
    /// floor of the fluctuation.
    Neither,
    /// The profile's change is not steady over the span (`TrendSplit::unsettled`): it falls,
    /// as while the drift forms, or jumps in a way no fit follows, so the split says nothing:
    /// run on.
    Unsettled,
}

impl TrendSplit {
    /// Which part keeps a window-mean change from falling below `tolerance`.
    pub fn hindrance(&self, tolerance: f64) -> Hindrance {
        if self.unsettled() {
            return Hindrance::Unsettled;
        }
        match (
            self.trend_per_window >= tolerance,
            self.fluctuation_floor >= tolerance,
        ) {
            (true, false) => Hindrance::Growing,
            (true, true) => Hindrance::GrowingAndFluctuating,
            (false, true) => Hindrance::Fluctuating,
            (false, false) => Hindrance::Neither,
        }
    }

    /// The split describes a steady state of change only if the profile's own change is steady
    /// over the span. Two signs that it is not:
    /// - it falls: the latest two pairs of windows change less than `SETTLING_RATIO` times the
    ///   earliest two (the drift converging, as the coarse-grained Case 1 does up to about
    ///   1.5 s; a steady series' pair changes scatter by some 20-30 %, not by half);
    /// - the fit's remainder changes more than `UNSETTLED_RATIO` times the profile itself
    ///   (under a steady fluctuation the two are about equal, the parabola taking 3 of some 20
    ///   degrees of freedom; a jump inside the span, which no fit follows, goes far beyond).
    fn unsettled(&self) -> bool {
        let c = &self.profile_changes;
        let falling = c.len() == TREND_WINDOWS - 1
            && c[0] + c[1] < SETTLING_RATIO * (c[c.len() - 2] + c[c.len() - 1]);
        // The absolute margin keeps a profile at rest, whose remainder is rounding, settled.
        let unfit =
            median(c.clone()).is_some_and(|m| self.fluctuation_floor > UNSETTLED_RATIO * m + 1e-9);
        falling || unfit
    }

    /// One sentence for reports and logs, figures to `digits` decimals; `x_over_h` names the
    /// trend's bin when it has one for it.
    pub fn describe(
        &self,
        tolerance: f64,
        window_s: f64,
        x_over_h: Option<&[f64]>,
        digits: usize,
    ) -> String {
        let d = digits;
        let at = x_over_h
            .and_then(|x| x.get(self.trend_bin))
            .map_or(format!("bin {}", self.trend_bin), |x| format!("x/H {x:.2}"));
        let error = self.trend_standard_error.map_or(String::new(), |e| {
            format!("; a bin's standard error {e:.d$}")
        });
        let below = self
            .fluctuation_changes
            .iter()
            .filter(|&&c| c < tolerance)
            .count();
        let split = format!(
            "over {:.2}-{:.2} s the mean trend changes s/s_max by {:.d$} per {window_s} s at most \
             ({at}{error}); the fluctuation (what a parabola per bin leaves) alone gives the \
             window-mean measure {:.d$} \
             (median of {} window pairs, {below} below the tolerance; residual r.m.s. {:.d$}, \
             lag-1 correlation {:.2})",
            self.from_s,
            self.to_s,
            self.trend_per_window,
            self.fluctuation_floor,
            self.fluctuation_changes.len(),
            self.residual_rms,
            self.residual_lag1_correlation
        );
        let verdict: String = match self.hindrance(tolerance) {
            Hindrance::Growing => "the drift is still changing: running on may pass".into(),
            Hindrance::GrowingAndFluctuating => {
                "the drift is still changing, and its fluctuation alone exceeds the tolerance \
                 too: running on is unlikely to pass unless the fluctuation falls as well"
                    .into()
            }
            Hindrance::Fluctuating => {
                "the mean trend is within the tolerance but the fluctuation alone exceeds it: \
                 running on is unlikely to pass; smaller fluctuations per bin would (more grains \
                 per bin: a wider span, finer parcels or wider bins)"
                    .into()
            }
            Hindrance::Unsettled => format!(
                "the profile's own change is not steady over the span (its window pairs, latest \
                 first: {}): the drift is still settling; run on",
                self.profile_changes
                    .iter()
                    .map(|c| format!("{c:.d$}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Hindrance::Neither => {
                "neither part alone exceeds the tolerance (they add up, or the last windows drew \
                 above the fluctuation's floor): running on may pass"
                    .into()
            }
        };
        format!("{split}: {verdict}")
    }
}

/// Splits the last `TREND_WINDOWS` windows of s/s_max profiles `norm[j]` at `times[j]` into
/// trend and fluctuation. None if the series does not cover them, holds fewer than four counted
/// snapshots in them, or is not a series of finite profiles of one length.
pub fn split_trend(times: &[f64], norm: &[Vec<f64>], window_s: f64) -> Option<TrendSplit> {
    let bins = norm.first()?.len();
    let well_formed = window_s > 0.0
        && window_s.is_finite()
        && bins > 0
        && norm.len() == times.len()
        && times.iter().all(|t| t.is_finite())
        && norm
            .iter()
            .all(|p| p.len() == bins && p.iter().all(|v| v.is_finite()));
    let t_end = *times.last()?;
    let eps = 1e-9 * window_s.max(1.0);
    let span = TREND_WINDOWS as f64 * window_s;
    if !well_formed || t_end - times[0] < span - eps {
        return None;
    }
    // Window boundaries as `super::stable` draws them: whole windows back from the end, each
    // half-open (lo, hi] with the float slack above the nominal time, so a snapshot on the grid
    // falls in exactly one window.
    let boundary = |k: usize| t_end - k as f64 * window_s + eps;
    let keep = counted(times);
    let rows: Vec<usize> = (0..times.len())
        .filter(|&j| keep[j] && times[j] > boundary(TREND_WINDOWS))
        .collect();
    if rows.len() < 4 {
        return None;
    }
    let t_fit: Vec<f64> = rows.iter().map(|&j| times[j]).collect();
    let m = rows.len() as f64;
    let t_mean = t_fit.iter().sum::<f64>() / m;
    // Polynomials orthogonal over the fitted times: 1, u = t - t_mean, and the part of u^2
    // orthogonal to both. The slope on u is the straight line's whatever else is fitted; the
    // parabola's residuals are the fluctuation, so that a trend bending within the span (a
    // drift still forming, or slowing down) does not count as fluctuation.
    let u: Vec<f64> = t_fit.iter().map(|t| t - t_mean).collect();
    let (s2, s3) = u
        .iter()
        .fold((0.0, 0.0), |(a, b), u| (a + u * u, b + u * u * u));
    if s2 <= 0.0 {
        return None;
    }
    let q: Vec<f64> = u.iter().map(|u| u * u - s2 / m - s3 / s2 * u).collect();
    let sq: f64 = q.iter().map(|q| q * q).sum();

    let mut residual = vec![vec![0.0; bins]; rows.len()];
    let mut slopes = Vec::with_capacity(bins);
    for b in 0..bins {
        let y: Vec<f64> = rows.iter().map(|&j| norm[j][b]).collect();
        let y_mean = y.iter().sum::<f64>() / m;
        let slope = u.iter().zip(&y).map(|(u, y)| u * y).sum::<f64>() / s2;
        let bend = if sq > 1e-12 * s2 * s2 / m {
            q.iter().zip(&y).map(|(q, y)| q * y).sum::<f64>() / sq
        } else {
            0.0
        };
        for r in 0..rows.len() {
            residual[r][b] = y[r] - y_mean - slope * u[r] - bend * q[r];
        }
        slopes.push(slope);
    }
    let (trend_bin, trend_per_window) = slopes
        .iter()
        .map(|s| (s * window_s).abs())
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (b, v)| if v > best.1 { (b, v) } else { best },
        );

    let sum_sq = |b: usize| residual.iter().map(|r| r[b] * r[b]).sum::<f64>();
    let total_sq: f64 = (0..bins).map(sum_sq).sum();
    let lagged: f64 = residual
        .windows(2)
        .map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| a * b).sum::<f64>())
        .sum();
    // Residuals at rounding level (an exact line; s/s_max is of order 1) have no correlation to
    // speak of.
    let residual_lag1_correlation = if total_sq > 1e-24 * (rows.len() * bins) as f64 {
        lagged / total_sq
    } else {
        0.0
    };
    // A negative correlation would claim more independent samples than snapshots.
    let r1 = residual_lag1_correlation.clamp(0.0, 0.99);
    // The parabola spends three of the effective samples.
    let n_eff = m * (1.0 - r1) / (1.0 + r1);
    let trend_standard_error = (n_eff > 3.0)
        .then(|| {
            median(
                (0..bins)
                    .map(|b| window_s * (sum_sq(b) / (n_eff - 3.0) / s2).sqrt())
                    .collect(),
            )
        })
        .flatten();

    // The window-mean measure for each pair of windows inside the span: on the residuals (rows of
    // the fit) and on the counted profiles themselves.
    let pair_changes = |t: &[f64], profiles: &[Vec<f64>], counts: &dyn Fn(usize) -> bool| {
        (0..=TREND_WINDOWS - 2)
            .filter_map(|k| {
                let last = mean_in(t, profiles, counts, boundary(k + 1), boundary(k))?;
                let before = mean_in(t, profiles, counts, boundary(k + 2), boundary(k + 1))?;
                Some(max_abs_diff(&last, &before))
            })
            .collect::<Vec<f64>>()
    };
    let fluctuation_changes = pair_changes(&t_fit, &residual, &|_| true);
    let fluctuation_floor = median(fluctuation_changes.clone())?;
    let profile_changes = pair_changes(times, norm, &|j| keep[j]);
    let residual_rms = (total_sq / (rows.len() * bins) as f64).sqrt();

    Some(TrendSplit {
        from_s: t_fit[0],
        to_s: t_end,
        snapshots: rows.len(),
        trend_per_window,
        trend_bin,
        trend_standard_error,
        residual_lag1_correlation,
        fluctuation_changes,
        fluctuation_floor,
        profile_changes,
        residual_rms,
    })
}
