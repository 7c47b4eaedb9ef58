//! Stable-state detector on synthetic series; metrics, CSV, metrics.json and the Fig. 9 /
//! evolution charts from a synthetic drift (rise to x/H = 2.5, eroded pit at the step).

use snowdrift::profile::codes::{
    asce7_step_drift, en1991_step_drift, Asce7Edition, Asce7Input, En1991Input,
};
use snowdrift::profile::metrics::{profile_metrics, write_metrics_json};
use snowdrift::profile::output::{plot_evolution, plot_profile, write_profile_csv};
use snowdrift::profile::{
    depth_profile, detect_stable, last_window_means, split_trend, DepthOptions, Hindrance,
    ParticleView, RestRule, RoofStrip, Snapshot, StableMeasure, StableRule,
};
use std::f64::consts::PI;

fn times(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|j| j as f64 * dt).collect()
}

/// Profiles that change by `rate` per second in bin 0 until `t_stop`, then stay.
fn series(ts: &[f64], rate: f64, t_stop: f64) -> Vec<Vec<f64>> {
    ts.iter()
        .map(|&t| vec![0.2 + rate * t.min(t_stop), 1.0, 0.7])
        .collect()
}

fn snapshot_rule(tolerance: f64) -> StableRule {
    StableRule::new(tolerance, 0.2, StableMeasure::Snapshot)
}

fn mean_rule(tolerance: f64) -> StableRule {
    StableRule::new(tolerance, 0.2, StableMeasure::WindowMean)
}

/// Deterministic uniform noise in [-a, a] (a 64-bit LCG, Knuth's MMIX constants).
fn noise(seed: &mut u64, a: f64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    a * (2.0 * ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
}

/// A fixed profile of 30 bins (0.3 rising by 0.02 per bin) under uniform noise of +-`a` per bin
/// and snapshot.
fn noisy_fixed_profile(ts: &[f64], mut seed: u64, a: f64) -> Vec<Vec<f64>> {
    let base: Vec<f64> = (0..30).map(|b| 0.3 + 0.02 * b as f64).collect();
    ts.iter()
        .map(|_| base.iter().map(|v| v + noise(&mut seed, a)).collect())
        .collect()
}

/// `profiles` with bin `bin` growing by `rate` per second.
fn with_growing_bin(profiles: &[Vec<f64>], ts: &[f64], bin: usize, rate: f64) -> Vec<Vec<f64>> {
    profiles
        .iter()
        .zip(ts)
        .map(|(p, &t)| {
            let mut p = p.clone();
            p[bin] += rate * t;
            p
        })
        .collect()
}

#[test]
fn profile_stable_snapshot_measure_synthetic() {
    let ts = times(25, 0.05); // 0 .. 1.2 s
                              // Converges at 0.6 s.
    let st = detect_stable(&ts, &series(&ts, 0.4, 0.6), snapshot_rule(0.05)).unwrap();
    println!("converging at 0.6 s: {st:?}");
    // At 0.4 per second: from t = 0.50 the change up to 0.6 is 0.04 (< 0.05) and then nil, so
    // 0.50 qualifies; from 0.45 it is 0.06.
    assert!((st.t_stable_s.unwrap() - 0.5).abs() < 1e-12);
    assert!(st.stable_at_end);
    assert_eq!(st.final_change, Some(0.0));

    // Still drifting at 0.5 per second: a 0.2 s window sees 0.1.
    let st = detect_stable(&ts, &series(&ts, 0.5, 10.0), snapshot_rule(0.05)).unwrap();
    assert_eq!(st.t_stable_s, None);
    assert!((st.final_change.unwrap() - 0.1).abs() < 1e-12);
    assert!(!st.stable_at_end);

    // Just below and just above the tolerance over the window (rate * 0.2 s = 0.049 / 0.051).
    let below = detect_stable(&ts, &series(&ts, 0.245, 10.0), snapshot_rule(0.05)).unwrap();
    let above = detect_stable(&ts, &series(&ts, 0.255, 10.0), snapshot_rule(0.05)).unwrap();
    assert_eq!(below.t_stable_s, Some(0.0));
    assert_eq!(above.t_stable_s, None);

    // An early lull does not count: quiet until 0.3 s, then changing until 0.8 s, then fixed.
    let lull: Vec<Vec<f64>> = ts
        .iter()
        .map(|&t| vec![0.2 + 0.6 * (t.clamp(0.3, 0.8) - 0.3), 1.0, 0.7])
        .collect();
    let st = detect_stable(&ts, &lull, snapshot_rule(0.05)).unwrap();
    // From 0.70 the change to 0.8 is 0.06, from 0.75 it is 0.03.
    assert!((st.t_stable_s.unwrap() - 0.75).abs() < 1e-12, "{st:?}");

    // A series shorter than the window cannot be declared stable.
    let short = times(3, 0.05);
    let st = detect_stable(&short, &series(&short, 0.0, 0.0), snapshot_rule(0.05)).unwrap();
    assert_eq!(st.t_stable_s, None);
    assert_eq!(st.final_change, None);

    // Bad input is refused.
    assert!(detect_stable(
        &[0.0, 0.0],
        &series(&[0.0, 0.0], 0.0, 0.0),
        snapshot_rule(0.05)
    )
    .is_err());
}

/// The `window_mean` measure: a ramp that stops at T is stable from T; an early lull does not
/// count; a stationary profile whose snapshots are noisier than the tolerance passes (where the
/// `snapshot` measure fails it) and the same noise on a growing drift fails; a resumed run's
/// repeated snapshot does not weigh twice in a mean.
/// A segment's last snapshot, off the grid one step after a grid snapshot, is the one of the
/// close pair that counts: its change shows, and the history has one point per moment. Bad
/// profiles are refused.
#[test]
fn profile_stable_window_mean_close_pairs_and_bad_input() {
    let mut ts = times(25, 0.05);
    let mut p = series(&ts, 0.0, 0.0);
    // The run's end, 0.0002 s after the 1.2 s snapshot, with bin 0 up by 0.4.
    ts.push(1.2002);
    let mut last = p[24].clone();
    last[0] += 0.4;
    p.push(last);
    let st = detect_stable(&ts, &p, mean_rule(0.05)).unwrap();
    // (1.0002, 1.2002] holds 1.05, 1.1, 1.15 and the end (1.2 does not count): mean +0.1.
    assert!((st.final_change.unwrap() - 0.1).abs() < 1e-12, "{st:?}");
    assert!(!st.stable_at_end);
    let hist_t: Vec<f64> = st.window_mean_history.iter().map(|h| h.0).collect();
    assert_eq!(hist_t.last(), Some(&1.2002));
    assert!(!hist_t.contains(&1.2), "{hist_t:?}");
    let step_t: Vec<f64> = st.snapshot_step_history.iter().map(|h| h.0).collect();
    assert!(!step_t.contains(&1.2) && step_t.last() == Some(&1.2002));
    // The last step runs from the 1.15 s snapshot (the 1.2 s one does not count), not from 1.2 s:
    // a step of one CFD step would pull the floor towards nothing.
    let mut q = p.clone();
    q[24][0] += 0.3;
    let st = detect_stable(&ts, &q, mean_rule(0.05)).unwrap();
    assert!((st.snapshot_step_history.last().unwrap().1 - 0.4).abs() < 1e-12);

    let mut nan = series(&ts, 0.0, 0.0);
    nan[3][1] = f64::NAN;
    let e = detect_stable(&ts, &nan, mean_rule(0.05))
        .unwrap_err()
        .to_string();
    assert!(e.contains("profile 3") && e.contains("non-finite"), "{e}");
    let mut short = series(&ts, 0.0, 0.0);
    short[5].pop();
    let e = detect_stable(&ts, &short, mean_rule(0.05))
        .unwrap_err()
        .to_string();
    assert!(e.contains("profile 5") && e.contains("2 bins"), "{e}");
}

#[test]
fn profile_stable_window_mean_measure_synthetic() {
    let ts = times(25, 0.05); // 0 .. 1.2 s, 4 snapshots per 0.2 s window
                              // Ramp at 0.4 per second to 0.6 s. The comparison ending at 0.8 s sets (0.4, 0.6] (the
                              // last 0.06, 0.04, 0.02, 0 below the end value: mean 0.03) against (0.6, 0.8] (0): 0.03;
                              // the one ending at 0.75 s gives 0.05, over a tolerance of 0.045. Stable from the boundary
                              // of the 0.8 s comparison, 0.6 s: the time the ramp stopped.
    let st = detect_stable(&ts, &series(&ts, 0.4, 0.6), mean_rule(0.045)).unwrap();
    println!("ramp to 0.6 s: {st:?}");
    assert!((st.t_stable_s.unwrap() - 0.6).abs() < 1e-9, "{st:?}");
    assert!(st.stable_at_end);
    assert_eq!(st.final_change, Some(0.0));
    assert_eq!(st.measure, StableMeasure::WindowMean);

    // Still growing at 0.5 per second: the window means differ by 0.5 x 0.2.
    let st = detect_stable(&ts, &series(&ts, 0.5, 10.0), mean_rule(0.05)).unwrap();
    assert_eq!(st.t_stable_s, None);
    assert!((st.final_change.unwrap() - 0.1).abs() < 1e-12);
    assert!(!st.stable_at_end);

    // Quiet to 0.3 s, growing at 0.6 per second to 0.8 s, then fixed. The comparison ending at
    // 0.4 s is quiet (0.0225), the one at 0.5 s is not (0.075): the lull does not count. At
    // 1.0 s: 0.045, at 0.95 s: 0.0975. Stable from 0.8 s.
    let lull: Vec<Vec<f64>> = ts
        .iter()
        .map(|&t| vec![0.2 + 0.6 * (t.clamp(0.3, 0.8) - 0.3), 1.0, 0.7])
        .collect();
    let st = detect_stable(&ts, &lull, mean_rule(0.05)).unwrap();
    assert!((st.t_stable_s.unwrap() - 0.8).abs() < 1e-9, "{st:?}");

    // Shorter than two windows: no verdict.
    let short = times(8, 0.05);
    let st = detect_stable(&short, &series(&short, 0.0, 0.0), mean_rule(0.05)).unwrap();
    assert_eq!(st.final_change, None);
    assert!(!st.stable_at_end);
    assert!(last_window_means(&short, &series(&short, 0.0, 0.0), 0.2).is_none());

    // A fixed profile of 30 bins under uniform noise of +-0.04 per bin and snapshot (the Case 1
    // runs show 0.05-0.07 from one snapshot to the next). One snapshot to the next differs by
    // up to 0.08 in some bin; window means of 4 by about 0.04 at most.
    let noisy = noisy_fixed_profile(&ts, 2016, 0.04);
    let by_mean = detect_stable(&ts, &noisy, mean_rule(0.05)).unwrap();
    let by_snap = detect_stable(&ts, &noisy, snapshot_rule(0.05)).unwrap();
    println!("stationary, noise +-0.04: window_mean {by_mean:?}\nsnapshot {by_snap:?}");
    assert!(by_mean.stable_at_end && by_mean.final_change.unwrap() < 0.045);
    assert!(!by_snap.stable_at_end && by_snap.final_change.unwrap() > 0.05);
    assert_eq!(by_snap.t_stable_s, None);
    assert!(by_mean.snapshot_noise_floor.unwrap() > 0.05);

    // The same noise on a bin growing at 0.5 per second: about 0.1 between window means.
    let growing = with_growing_bin(&noisy, &ts, 5, 0.5);
    let st = detect_stable(&ts, &growing, mean_rule(0.05)).unwrap();
    println!("growing under the same noise: {st:?}");
    assert!(!st.stable_at_end && (st.final_change.unwrap() - 0.1).abs() < 0.03);

    // A resumed run repeats its last state 1 us later: left out of the mean.
    let mut tr = ts.clone();
    tr.insert(23, ts[22] + 1e-6);
    let mut gr = growing.clone();
    gr.insert(23, growing[22].clone());
    let resumed = detect_stable(&tr, &gr, mean_rule(0.05)).unwrap();
    assert_eq!(resumed.final_change, st.final_change);
    // The same comparisons, the one at 1.1 s now labelled by the later snapshot of the pair.
    assert_eq!(
        resumed.window_mean_history.len(),
        st.window_mean_history.len()
    );
    for (a, b) in resumed
        .window_mean_history
        .iter()
        .zip(&st.window_mean_history)
    {
        assert!((a.0 - b.0).abs() < 1e-5 && a.1 == b.1, "{a:?} {b:?}");
    }
    let [a, b] = last_window_means(&tr, &gr, 0.2).unwrap();
    assert!((a.from_s - 0.8).abs() < 1e-9 && (b.to_s - 1.2).abs() < 1e-9);
    assert_eq!(
        st.final_change.unwrap(),
        b.s_over_smax
            .iter()
            .zip(&a.s_over_smax)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    );
    // Nor does it break a stable stretch: the ramp to 0.6 s, resumed at 0.9 s.
    let ramp = series(&ts, 0.4, 0.6);
    let mut rr = ramp.clone();
    rr.insert(19, ramp[18].clone());
    let mut tq = ts.clone();
    tq.insert(19, ts[18] + 1e-6);
    let resumed_ramp = detect_stable(&tq, &rr, mean_rule(0.045)).unwrap();
    assert!(
        (resumed_ramp.t_stable_s.unwrap() - 0.6).abs() < 1e-9,
        "{resumed_ramp:?}"
    );
}

/// The two figures reported beside criterion (3): ripple-like noise of +-a on a fixed profile
/// shows a snapshot-to-snapshot floor of 2a and no change of the window mean; a steady drift
/// at rate r shows r dt from snapshot to snapshot and r x window between window means.
#[test]
fn profile_stable_noise_floor_and_window_mean() {
    let ts = times(25, 0.05); // 0 .. 1.2 s, 4 snapshots per 0.2 s window
    let a = 0.04;
    let noisy: Vec<Vec<f64>> = (0..ts.len())
        .map(|j| {
            let e = if j % 2 == 0 { a } else { -a };
            vec![0.5 + e, 1.0, 0.7 - e]
        })
        .collect();
    let st = detect_stable(&ts, &noisy, snapshot_rule(0.05)).unwrap();
    println!("ripples +-{a}: {st:?}");
    assert!(!st.stable_at_end, "0.08 per snapshot is over the 5 %");
    assert!(
        detect_stable(&ts, &noisy, mean_rule(0.05))
            .unwrap()
            .stable_at_end
    );
    assert!((st.snapshot_noise_floor.unwrap() - 2.0 * a).abs() < 1e-12);
    assert!(st.window_mean_change.unwrap() < 1e-12);

    let drift = series(&ts, 0.5, 10.0);
    let st = detect_stable(&ts, &drift, mean_rule(0.05)).unwrap();
    assert!((st.snapshot_noise_floor.unwrap() - 0.5 * 0.05).abs() < 1e-12);
    assert!((st.window_mean_change.unwrap() - 0.5 * 0.2).abs() < 1e-12);

    // A resumed run's repeated snapshot (1 us after the last) does not pull the floor down.
    let mut tr = ts.clone();
    tr.insert(23, ts[22] + 1e-6);
    let mut dr = drift.clone();
    dr.insert(23, drift[22].clone());
    let st = detect_stable(&tr, &dr, mean_rule(0.05)).unwrap();
    assert!(
        (st.snapshot_noise_floor.unwrap() - 0.025).abs() < 1e-12,
        "{st:?}"
    );

    // Shorter than two windows: no window-mean figure.
    let short = times(6, 0.05);
    let st = detect_stable(&short, &series(&short, 0.5, 10.0), mean_rule(0.05)).unwrap();
    assert_eq!(st.window_mean_change, None);
    assert!(st.snapshot_noise_floor.is_some());
}

const D: f64 = 0.003;
const R: f64 = D / 2.0;

#[test]
fn profile_trend_split_synthetic() {
    // A bin growing at exactly 0.5 per second: the trend is 0.5 x 0.2 per window, nothing is
    // left about it, over the last five windows (0.25-1.2 s, 20 snapshots, 4 window pairs).
    let ts = times(25, 0.05);
    let tr = split_trend(&ts, &series(&ts, 0.5, 10.0), 0.2).unwrap();
    println!("ramp: {tr:?}");
    assert!((tr.trend_per_window - 0.1).abs() < 1e-12 && tr.trend_bin == 0);
    assert!(tr.fluctuation_floor < 1e-12 && tr.residual_rms < 1e-12);
    assert_eq!(tr.fluctuation_changes.len(), 4);
    assert_eq!(tr.snapshots, 20);
    assert!((tr.from_s - 0.25).abs() < 1e-9 && (tr.to_s - 1.2).abs() < 1e-9);
    assert_eq!(tr.hindrance(0.05), Hindrance::Growing);
    assert!(tr
        .describe(0.05, 0.2, None, 3)
        .contains("still changing: running on may pass"));

    // The series must cover the five windows: to 0.95 s it does not, to 1.0 s it does.
    assert!(split_trend(&ts[..20], &series(&ts[..20], 0.5, 10.0), 0.2).is_none());
    assert_eq!(
        split_trend(&ts[..21], &series(&ts[..21], 0.5, 10.0), 0.2)
            .unwrap()
            .snapshots,
        20
    );

    // Snapshots on the 0.05 s grid to 3.0 s. Bin 0 grows at 0.5 per second; bin 1 steps with
    // each 0.2 s window back from the end through a (1, -4, 6, -4, 1): a pattern orthogonal to
    // any parabola over the span, so all of it is fluctuation, and adjacent window means differ
    // by exactly 5a, 10a, 10a, 5a, if and only if every snapshot falls in its own window. Bin 2
    // bends (0.3 t^2): the parabola takes it, leaving no fluctuation, and the trend is its mean
    // slope 0.6 t over 2.05-3.0 s, 0.6 x 2.525 x 0.2 = 0.303 per window.
    let ts = times(61, 0.05);
    let a = 0.01;
    let step = [1.0, -4.0, 6.0, -4.0, 1.0];
    let wave: Vec<Vec<f64>> = (0..ts.len())
        .map(|j| {
            let window_back = (60 - j) / 4; // snapshots 60 - 4k .. 57 - 4k: window k
            let v = step.get(window_back).copied().unwrap_or(0.0);
            vec![0.2 + 0.5 * ts[j], 0.6 + a * v, 0.3 * ts[j] * ts[j]]
        })
        .collect();
    let tr = split_trend(&ts, &wave, 0.2).unwrap();
    println!("stepped pattern, ramp and bend: {tr:?}");
    let expected = [5.0 * a, 10.0 * a, 10.0 * a, 5.0 * a];
    assert_eq!(tr.fluctuation_changes.len(), 4);
    for (c, e) in tr.fluctuation_changes.iter().zip(expected) {
        assert!((c - e).abs() < 1e-12, "{tr:?}");
    }
    assert!((tr.fluctuation_floor - 7.5 * a).abs() < 1e-12);
    // Only bin 1 leaves a remainder, the pattern itself (4 snapshots per window over 3 bins);
    // a straight line alone would leave bin 2's bend too.
    assert!(
        (tr.residual_rms - a * (14.0f64 / 3.0).sqrt()).abs() < 1e-12,
        "{tr:?}"
    );
    let mean_t: f64 = ts[41..].iter().sum::<f64>() / 20.0;
    assert!((tr.trend_per_window - 0.6 * mean_t * 0.2).abs() < 1e-9 && tr.trend_bin == 2);
    assert_eq!(tr.hindrance(0.05), Hindrance::GrowingAndFluctuating);
    assert_eq!(tr.hindrance(0.08), Hindrance::Growing);

    // A fixed profile of 30 bins under uniform noise of +-0.04 (s.d. 0.023) to 3 s. The slope
    // of 20 snapshots over 0.95 s (sum of squared time offsets 1.6625 s^2) scatters by
    // 0.023 / 1.29 = 0.018 per second, 0.0036 per window: that is the standard error, and the
    // largest of 30 slopes stays below 0.015. Window means of 4 differ by 0.023 x sqrt(2/4) =
    // 0.0163 per bin; the largest of 30 such half-normal differences has a median of 2.27 of
    // that, 0.037 (0.035 for residuals, which keep 17 of 20 degrees of freedom): the floor, as a
    // median of 4, within 0.01 of it.
    let noisy = noisy_fixed_profile(&ts, 1997, 0.04);
    let still = split_trend(&ts, &noisy, 0.2).unwrap();
    println!("stationary, noise +-0.04: {still:?}");
    assert!(still.trend_per_window < 0.015, "{still:?}");
    assert!((still.trend_standard_error.unwrap() - 0.0036).abs() < 0.0012);
    assert!(still.residual_lag1_correlation.abs() < 0.15);
    assert!((still.residual_rms - 0.04 / 3f64.sqrt()).abs() < 0.004);
    assert!((still.fluctuation_floor - 0.035).abs() < 0.01, "{still:?}");
    let st = detect_stable(&ts, &noisy, mean_rule(0.05)).unwrap();
    assert_eq!(st.trend.as_ref(), Some(&still));
    // Against a tolerance below its floor, only smaller fluctuations would pass it.
    assert_eq!(still.hindrance(0.03), Hindrance::Fluctuating);
    assert!(still
        .describe(0.03, 0.2, None, 3)
        .contains("running on is unlikely to pass"));
    assert_eq!(still.hindrance(0.08), Hindrance::Neither);

    // The same noise on bin 5 growing at 0.5 per second. Least squares is linear, so the
    // residuals are the noise's to rounding: the same floor and r.m.s., and a trend of
    // 0.1 per window plus the noise's slope in that bin (within 0.015, as above).
    let growing = with_growing_bin(&noisy, &ts, 5, 0.5);
    let grow = split_trend(&ts, &growing, 0.2).unwrap();
    println!("growing under the same noise: {grow:?}");
    assert_eq!(grow.trend_bin, 5);
    assert!((grow.trend_per_window - 0.1).abs() < 0.015);
    assert!((grow.fluctuation_floor - still.fluctuation_floor).abs() < 1e-12);
    assert!((grow.residual_rms - still.residual_rms).abs() < 1e-12);
    let x: Vec<f64> = (0..30).map(|b| 0.05 + 0.1 * b as f64).collect();
    assert!(grow.describe(0.05, 0.2, Some(&x), 3).contains("x/H 0.55"));

    // Fluctuation correlated from one snapshot to the next (AR(1), factor 0.6, as the
    // coarse-grained Case 1 shows): the pooled lag-1 correlation of the residuals finds it, though
    // 20 residuals of a parabola bias it low (white noise above reads about -0.15, Kendall's
    // -(p + 1)/n, and an AR(1) loses a further (1 + 4 x 0.6) / 20 or so), and the standard error
    // grows with it.
    let mut seed = 77;
    let mut state = vec![0.0; 30];
    let ar: Vec<Vec<f64>> = ts
        .iter()
        .map(|_| {
            state
                .iter_mut()
                .map(|r| {
                    *r = 0.6 * *r + noise(&mut seed, 0.04);
                    0.5 + *r
                })
                .collect()
        })
        .collect();
    let corr = split_trend(&ts, &ar, 0.2).unwrap();
    println!("AR(1) 0.6: {corr:?}");
    assert!(
        (0.15..0.6).contains(&corr.residual_lag1_correlation)
            && corr.residual_lag1_correlation - still.residual_lag1_correlation > 0.25,
        "{corr:?}"
    );
    let white_equivalent = 0.2 * corr.residual_rms * (20.0f64 / 17.0).sqrt() / 1.6625f64.sqrt();
    assert!(corr.trend_standard_error.unwrap() > 1.2 * white_equivalent);

    // A drift that forms in one jump inside the span (bin 0 from 0.2 to 0.8 between the third
    // and the second window back): only the pair straddling it changes, the median of the
    // profile's 4 pair changes is nil, while no parabola follows a step: the split is unsettled.
    let jump: Vec<Vec<f64>> = (0..ts.len())
        .map(|j| vec![if j > 52 { 0.8 } else { 0.2 }, 1.0, 0.5])
        .collect();
    let tr = split_trend(&ts, &jump, 0.2).unwrap();
    println!("jump: {tr:?}");
    assert!(tr.profile_changes.iter().filter(|&&c| c > 0.5).count() == 1);
    assert!(tr.fluctuation_floor > 0.01);
    assert_eq!(tr.hindrance(0.05), Hindrance::Unsettled);
    assert!(tr.describe(0.05, 0.2, None, 3).ends_with("run on"));

    // A drift settling: bin 0 closes on its final value as 0.6 exp(-(t - 2) / 0.25) from 2 s
    // on, so each window changes about 0.55 times the one before: the latest two pairs change
    // less than half the earliest two, and the split waits.
    let settling: Vec<Vec<f64>> = ts
        .iter()
        .map(|&t| vec![0.9 - 0.6 * (-(t - 2.0).max(0.0) / 0.25).exp(), 1.0, 0.5])
        .collect();
    let tr = split_trend(&ts, &settling, 0.2).unwrap();
    println!("settling: {tr:?}");
    assert_eq!(tr.hindrance(0.05), Hindrance::Unsettled);
    assert!(tr.describe(0.05, 0.2, None, 3).contains("still settling"));

    // At rest: the remainder is rounding and nothing is unsettled.
    let rest: Vec<Vec<f64>> = ts.iter().map(|_| vec![0.3, 1.0, 0.7]).collect();
    let tr = split_trend(&ts, &rest, 0.2).unwrap();
    assert_eq!(tr.hindrance(0.05), Hindrance::Neither, "{tr:?}");

    // Not a well-formed series: nothing to split.
    let mut bad = noisy.clone();
    bad[50][3] = f64::NAN;
    assert!(split_trend(&ts, &bad, 0.2).is_none());
    assert!(split_trend(&ts[..60], &noisy, 0.2).is_none());
    let short = times(8, 0.05);
    assert!(
        detect_stable(&short, &series(&short, 0.5, 10.0), mean_rule(0.05))
            .unwrap()
            .trend
            .is_none()
    );

    // The diagnosis goes with the window-mean measure when it fails, only.
    let fails = detect_stable(&ts, &growing, mean_rule(0.05)).unwrap();
    assert!(fails
        .why_not(Some(&x), 3)
        .unwrap()
        .contains("still changing"));
    assert!(detect_stable(&ts, &growing, snapshot_rule(0.05))
        .unwrap()
        .why_not(None, 3)
        .is_none());
    assert!(detect_stable(&ts, &noisy, mean_rule(0.08))
        .unwrap()
        .why_not(None, 3)
        .is_none());
}

/// Lattice bed of the drift shape at time fraction `f` (0 = flat h0, 1 = final drift).
fn drift_bed(s: &RoofStrip, h0: f64, f: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let final_h = |xr: f64| {
        let xh = xr / s.h_m;
        if xh < 2.5 {
            h0 * (0.6 + 0.6 * xh / 2.5)
        } else {
            h0 * (1.2 - 1.4 * (xh - 2.5))
        }
    };
    let (mut x, mut y, mut z, mut r) = (vec![], vec![], vec![], vec![]);
    let ncol = (s.length_m / D).round() as usize;
    for i in 0..ncol {
        let xc = s.x0_m + R + D * i as f64;
        let h = (1.0 - f) * h0 + f * final_h(xc - s.x0_m);
        for k in 0..(h / D).round() as usize {
            for j in 0..3 {
                x.push(xc);
                y.push(R + D * j as f64);
                z.push(s.z_roof_m + R + D * k as f64);
                r.push(R);
            }
        }
    }
    (x, y, z, r)
}

#[test]
fn profile_metrics_outputs_synthetic_drift() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("profile_metrics");
    std::fs::create_dir_all(&dir).unwrap();
    let s = RoofStrip {
        x0_m: 8.0,
        length_m: 2.7,
        z_roof_m: 0.9,
        span_m: 3.0 * D,
        h_m: 0.9,
    };
    let h0 = 0.099;
    let opt = DepthOptions {
        bin_width_m: 0.045,
        solid_fraction: PI / 6.0,
        rest: RestRule::default(),
    };
    let mut snaps = Vec::new();
    let mut last = None;
    // Drift forms over 0.8 s, then holds to 1.2 s (snapshots every 0.1 s).
    for j in 0..=12 {
        let t = j as f64 * 0.1;
        let (x, y, z, r) = drift_bed(&s, h0, (t / 0.8).min(1.0));
        let speed = vec![0.0; x.len()];
        let pv = ParticleView {
            x: &x,
            z: &z,
            radius: &r,
            y: Some(&y),
            speed: Some(&speed),
        };
        let p = depth_profile(&pv, &s, &opt).unwrap();
        snaps.push(Snapshot {
            time_s: t,
            s_m: p.s_volume_m.clone(),
        });
        last = Some(p);
    }
    let p = last.unwrap();
    let m = profile_metrics(&p, h0, h0, &snaps, 2, snapshot_rule(0.05)).unwrap();
    println!(
        "peak s/S_d {:.3} at x/H {:.3}; end s {:.4} m, erosion {:.4} m; last change {:?}; stable {:?}",
        m.peak_s_over_sd,
        m.peak_x_over_h,
        m.end_s_m,
        m.end_erosion_depth_m,
        m.last_change_s_over_smax,
        m.stable.t_stable_s
    );
    // Peak 1.2 h0 at x/H 2.5 (bins of 0.05 H; lattice rounding of one diameter = 0.03 h0).
    assert!((m.peak_s_over_sd - 1.2).abs() < 0.04);
    assert!((m.peak_x_over_h - 2.5).abs() < 0.06);
    // Last two bins (x/H 2.925, 2.975): 1.2 - 1.4 * 0.45 = 0.57 h0 -> erosion 0.43 h0 = 42.6 mm.
    assert!((m.end_erosion_depth_m - 0.43 * h0).abs() < 0.004);
    assert_eq!(m.last_change_s_over_smax, Some(0.0));
    // Shape fixed from 0.8 s; 0.7 qualifies if its last 1/8 of the change is below 5 %.
    let ts = m.stable.t_stable_s.unwrap();
    assert!((0.7 - 1e-9..=0.8 + 1e-9).contains(&ts), "stable from {ts}");

    write_profile_csv(&p, h0, 30.0, 150.0, &dir.join("profile.csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("profile.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(
        rows[0],
        "x_m,x_over_h,s_m,s_over_sd,surface_m,load_dem_kn_m2,load_real_kn_m2,count"
    );
    assert_eq!(rows.len(), 1 + 60);
    let f: Vec<f64> = rows[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((f[5] - f[2] * PI / 6.0 * 30.0 * 9.81 / 1000.0).abs() < 1e-9);
    assert!((f[6] - f[2] * 150.0 * 9.81 / 1000.0).abs() < 1e-9);

    write_metrics_json(&m, &dir.join("metrics.json")).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(v["evolution_s_over_smax"].as_array().unwrap().len(), 13);
    assert!((v["peak_s_over_sd"].as_f64().unwrap() - m.peak_s_over_sd).abs() < 1e-12);

    let asce = asce7_step_drift(&Asce7Input {
        edition: Asce7Edition::Asce7_16,
        pg_kn_m2: 1.0,
        lower_roof_m: 2.7,
        upper_roof_m: 1.8,
        step_m: 0.9,
        ce: 1.0,
        ct: 1.0,
        is: 1.0,
    })
    .unwrap();
    let en = en1991_step_drift(&En1991Input {
        sk_kn_m2: 1.0,
        b1_m: 1.8,
        b2_m: 2.7,
        h_m: 0.9,
        upper_slope_deg: 0.0,
        mu_s_sliding: 0.0,
        ce: 1.0,
        ct: 1.0,
    })
    .unwrap();
    let codes = [asce.shape(0.9), en.shape(0.9)];
    let w = plot_profile(&p, h0, &codes, Some(&m), &dir.join("profile")).unwrap();
    assert!(std::fs::metadata(&w.png).unwrap().len() > 10_000);
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    assert!(svg.contains("ASCE 7-16 windward drift") && svg.contains("EN 1991-1-3 case (ii)"));
    let w = plot_evolution(&p, &m, &dir.join("evolution")).unwrap();
    let svg = std::fs::read_to_string(&w.svg).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let rects = doc.descendants().filter(|n| n.has_tag_name("rect")).count();
    assert!(rects >= 13 * 60 + 10, "strip cells + colour bands: {rects}");
}
