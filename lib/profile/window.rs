//! Statistics over a run's profiles in time windows, shared by the stable-state test
//! (`stable.rs`) and the trend split (`trend.rs`): which snapshots count, the mean of a
//! window, the median, the largest per-bin difference.

/// Snapshots that count. A run's segment ends with a snapshot off the snapshot grid, often one
/// CFD step before the next segment's first grid snapshot; of two snapshots closer than half the
/// median spacing only the later counts, so that one moment of the run does not weigh twice in
/// a mean or pull the snapshot-to-snapshot floor down, and the run's last state always counts.
pub(crate) fn counted(times: &[f64]) -> Vec<bool> {
    let n = times.len();
    if n < 2 {
        return vec![true; n];
    }
    let mut gaps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_by(f64::total_cmp);
    let typical = gaps[gaps.len() / 2];
    (0..n)
        .map(|j| j == n - 1 || times[j + 1] - times[j] >= 0.5 * typical)
        .collect()
}

/// Mean of the profiles `norm[j]` with `lo < times[j] <= hi` and `counts(j)`, the one rule of a
/// window's membership (None if no profile is in it).
pub(crate) fn mean_in(
    times: &[f64],
    norm: &[Vec<f64>],
    counts: impl Fn(usize) -> bool,
    lo: f64,
    hi: f64,
) -> Option<Vec<f64>> {
    let rows: Vec<usize> = (0..times.len())
        .filter(|&j| counts(j) && times[j] > lo && times[j] <= hi)
        .collect();
    let first = *rows.first()?;
    let mut m = vec![0.0; norm[first].len()];
    for &j in &rows {
        m.iter_mut()
            .zip(&norm[j])
            .for_each(|(a, v)| *a += v / rows.len() as f64);
    }
    Some(m)
}

/// Median (the mean of the middle two for an even count; None if empty).
pub(crate) fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let m = values.len();
    Some(if m % 2 == 1 {
        values[m / 2]
    } else {
        0.5 * (values[m / 2 - 1] + values[m / 2])
    })
}

/// Largest per-bin difference of two profiles.
pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}
