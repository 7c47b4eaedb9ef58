//! How far a drift reaches upwind along its roof: the measure that stands beside the design
//! codes' drift widths (ASCE 7-16 Sect. 7.7-7.8: the triangle of width w ends at the step or
//! parapet; EN 1991-1-3 Sect. 5.3.6 and 6.2: the drift length l_s), read the same way from a
//! simulated profile and judged by the validation criteria.

/// How far the drift reaches upwind: the x/H, upwind of the peak, where s/S_d last falls to 1
/// (interpolated between bin centres; the windward edge if it never does; nan when nothing is
/// deeper than S_d, so there is no drift to measure).
pub fn drift_from_x_over_h(x_over_h: &[f64], s_over_sd: &[f64]) -> f64 {
    let Some(peak) = (0..s_over_sd.len()).max_by(|&a, &b| s_over_sd[a].total_cmp(&s_over_sd[b]))
    else {
        return f64::NAN;
    };
    if !(s_over_sd[peak] > 1.0) {
        return f64::NAN;
    }
    for j in (0..peak).rev() {
        if s_over_sd[j] <= 1.0 {
            let (a, b) = (s_over_sd[j], s_over_sd[j + 1]);
            let t = if b > a {
                ((1.0 - a) / (b - a)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return x_over_h[j] + t * (x_over_h[j + 1] - x_over_h[j]);
        }
    }
    0.0
}

#[cfg(test)]
mod tests {
    use super::drift_from_x_over_h;

    #[test]
    fn the_drift_reaches_to_where_the_depth_last_falls_to_s_d() {
        let x = [0.1, 0.2, 0.3, 0.4, 0.5];
        // Peak at 0.4; upwind, 1.1 at 0.3 and 0.9 at 0.2: the crossing half way, x/H 0.25.
        let got = drift_from_x_over_h(&x, &[0.8, 0.9, 1.1, 1.5, 1.2]);
        assert!((got - 0.25).abs() < 1e-12, "{got}");
        // Nothing deeper than S_d: no drift; a peak of 0.9 gives no reach past it.
        assert!(drift_from_x_over_h(&x, &[0.5, 0.8, 0.7, 0.6, 0.5]).is_nan());
        // Deeper than S_d from the windward edge: the drift spans the roof.
        assert_eq!(drift_from_x_over_h(&x, &[1.2, 1.3, 1.5, 1.4, 1.0]), 0.0);
        // A peak in the first bin: nothing upwind of it, the windward edge.
        assert_eq!(drift_from_x_over_h(&x, &[2.0, 1.0, 0.5, 0.5, 0.5]), 0.0);
    }
}
