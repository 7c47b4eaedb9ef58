//! Eq. (34) power-law fit: exact recovery on noiseless synthetic sweeps, recovery within stated
//! tolerances with 2 % multiplicative noise, refusal of degenerate sweeps, inversion.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use snowdrift::calibration::{fit_power_law, SweepPoint};

const A: f64 = 3.0e3;
const B: f64 = 0.45;
const C: f64 = 0.12;

fn sweep(noise: Option<(f64, u64)>) -> Vec<SweepPoint> {
    let mut rng = ChaCha8Rng::seed_from_u64(noise.map_or(0, |n| n.1));
    let normal = Normal::new(0.0, noise.map_or(0.0, |n| n.0)).unwrap();
    let mut out = Vec::new();
    for &v in &[12.0, 15.0, 18.0, 24.0, 30.0] {
        for &n in &[500.0, 1000.0, 5000.0, 10_000.0] {
            // E chosen so that v = A E^B n^C exactly, then v perturbed.
            let e: f64 = (v / (A * f64::powf(n, C))).powf(1.0 / B);
            let vn = v * normal.sample(&mut rng).exp();
            out.push(SweepPoint {
                inlet_speed_m_s: vn,
                inflow_rate_per_s: n,
                mean_ke_j: e,
                input_mode: 3,
            });
        }
    }
    out
}

#[test]
fn calibration_fit_exact_recovery() {
    let f = fit_power_law(&sweep(None)).unwrap();
    println!(
        "exact: a {:.6e} b {:.9} c {:.9} R2 {:.12}",
        f.a, f.b, f.c, f.r2_log
    );
    assert!((f.a / A - 1.0).abs() < 1e-9);
    assert!((f.b - B).abs() < 1e-10);
    assert!((f.c - C).abs() < 1e-10);
    assert!(f.rms_residual_log < 1e-10 && (f.r2_log - 1.0).abs() < 1e-12);
    // Inversion round trip: the compensated speed for (E, n) and back.
    let (e, n) = (2.0e-7, 2500.0);
    let v = f.inlet_speed(e, n);
    assert!((v - A * e.powf(B) * n.powf(C)).abs() < 1e-9 * v);
    assert!((f.energy(v, n) / e - 1.0).abs() < 1e-9);
}

#[test]
fn calibration_fit_with_noise() {
    // 2 % log-normal noise on v, 20 points: tolerance 0.03 on b and c, 25 % on a; and each
    // estimate within 4 standard errors of the truth.
    for seed in [1u64, 2, 3] {
        let f = fit_power_law(&sweep(Some((0.02, seed)))).unwrap();
        println!(
            "seed {seed}: a {:.4e} b {:.4} (se {:.4}) c {:.4} (se {:.4}) rms {:.4} R2 {:.5}",
            f.a, f.b, f.se_b, f.c, f.se_c, f.rms_residual_log, f.r2_log
        );
        assert!((f.b - B).abs() < 0.03);
        assert!((f.c - C).abs() < 0.03);
        assert!((f.a / A - 1.0).abs() < 0.25);
        assert!((f.b - B).abs() < 4.0 * f.se_b);
        assert!((f.c - C).abs() < 4.0 * f.se_c);
        assert!(f.r2_log > 0.98 && f.r2_linear > 0.98);
        assert!((f.rms_residual_log - 0.02).abs() < 0.01);
        assert_eq!(f.residuals_log.len(), 20);
    }
}

#[test]
fn calibration_fit_refuses_degenerate_sweeps() {
    let mut one_rate = sweep(None);
    for p in &mut one_rate {
        p.inflow_rate_per_s = 1000.0;
    }
    let e = fit_power_law(&one_rate).unwrap_err();
    assert!(e.to_string().contains("c is not identifiable"), "{e}");
    let e = fit_power_law(&sweep(None)[..2]).unwrap_err();
    assert!(e.to_string().contains("at least 3"), "{e}");
    let mut neg = sweep(None);
    neg[4].mean_ke_j = 0.0;
    assert!(fit_power_law(&neg)
        .unwrap_err()
        .to_string()
        .contains("point 4"));
}

#[test]
fn calibration_fit_reports_conditioning() {
    // A 2x2 factorial in ln E = +/-1, ln n = +/-1: the centred regressors are orthogonal, so
    // the condition number is exactly 1.
    let mut fact = Vec::new();
    for (le, ln, v) in [
        (-1.0, -1.0, 10.0),
        (1.0, -1.0, 14.0),
        (-1.0, 1.0, 11.0),
        (1.0, 1.0, 16.0),
    ] {
        fact.push(SweepPoint {
            inlet_speed_m_s: v,
            inflow_rate_per_s: f64::exp(ln),
            mean_ke_j: f64::exp(le),
            input_mode: 3,
        });
    }
    let f = fit_power_law(&fact).unwrap();
    println!(
        "factorial: condition {:.12}, dof {}, warnings {:?}",
        f.condition_number, f.dof, f.warnings
    );
    assert!((f.condition_number - 1.0).abs() < 1e-9);
    assert_eq!(f.dof, 1);
    assert!(
        f.warnings
            .iter()
            .any(|w| w.contains("only 1 residual degree")),
        "{:?}",
        f.warnings
    );
    // The 20-point synthetic sweep is well conditioned and exact: no warning.
    let good = fit_power_law(&sweep(None)).unwrap();
    println!("20 points: condition {:.2}", good.condition_number);
    // Correlation r of ln E and ln n over the grid gives sqrt((1+|r|)/(1-|r|)).
    let pts = sweep(None);
    let le: Vec<f64> = pts.iter().map(|p| p.mean_ke_j.ln()).collect();
    let ln: Vec<f64> = pts.iter().map(|p| p.inflow_rate_per_s.ln()).collect();
    let m = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (me, mn) = (m(&le), m(&ln));
    let sxy: f64 = le.iter().zip(&ln).map(|(a, b)| (a - me) * (b - mn)).sum();
    let sxx: f64 = le.iter().map(|a| (a - me).powi(2)).sum();
    let syy: f64 = ln.iter().map(|b| (b - mn).powi(2)).sum();
    let r = (sxy / (sxx * syy).sqrt()).abs();
    let expect = ((1.0 + r) / (1.0 - r)).sqrt();
    println!(
        "20 points: r {r:.4}, condition {:.6} (expected {expect:.6})",
        good.condition_number
    );
    assert!((good.condition_number - expect).abs() < 1e-9 * expect);
    assert!(good.condition_number < 10.0);
    assert_eq!(good.dof, 17);
    assert!(good.warnings.is_empty(), "{:?}", good.warnings);
    // Three points: the fit interpolates, which it must say.
    let three = fit_power_law(&fact[..3]).unwrap();
    assert_eq!(three.dof, 0);
    assert!(
        three.warnings[0].contains("passes through every point"),
        "{:?}",
        three.warnings
    );
    // ln E almost proportional to ln n: ill-conditioned, and said so.
    let coll: Vec<SweepPoint> = [500.0, 1000.0, 2000.0, 4000.0, 8000.0]
        .iter()
        .enumerate()
        .map(|(i, &n)| SweepPoint {
            inlet_speed_m_s: 10.0 + i as f64,
            inflow_rate_per_s: n,
            mean_ke_j: 1e-9 * n * (1.0 + 1e-3 * (i % 2) as f64),
            input_mode: 2,
        })
        .collect();
    let c = fit_power_law(&coll).unwrap();
    println!(
        "collinear: condition {:.1}, warnings {:?}",
        c.condition_number, c.warnings
    );
    assert!(c.condition_number > 10.0);
    assert!(
        c.warnings.iter().any(|w| w.starts_with("ill-conditioned")),
        "{:?}",
        c.warnings
    );
}

#[test]
fn calibration_fit_speed_band_follows_least_squares() {
    // The band of a compensated speed comes from the covariance of (ln a, b, c). Two identities
    // of least squares fix it: at the centroid of the regressors the fitted mean has variance
    // s^2 / n (s^2 = SS_res / (n - 3)), and its diagonal holds the standard errors. Its
    // coverage is checked too: the true speed lies within 2 standard errors for about 95 % of
    // noisy sweeps (Student t with 17 degrees of freedom: 94 %).
    let f = fit_power_law(&sweep(Some((0.02, 7)))).unwrap();
    let pts = sweep(Some((0.02, 7)));
    let n = pts.len() as f64;
    let mean = |g: &dyn Fn(&SweepPoint) -> f64| pts.iter().map(g).sum::<f64>() / n;
    let centroid = [
        1.0,
        mean(&|p| p.mean_ke_j.ln()),
        mean(&|p| p.inflow_rate_per_s.ln()),
    ];
    let s = f.rms_residual_log * (n / (n - 3.0)).sqrt();
    let at_centroid = f.ln_speed_se(centroid);
    println!(
        "se at the centroid {at_centroid:.6e}, s / sqrt(n) {:.6e}",
        s / n.sqrt()
    );
    assert!((at_centroid / (s / n.sqrt()) - 1.0).abs() < 1e-9);
    assert!((f.ln_speed_se([0.0, 1.0, 0.0]) / f.se_b - 1.0).abs() < 1e-12);
    assert!((f.ln_speed_se([0.0, 0.0, 1.0]) / f.se_c - 1.0).abs() < 1e-12);
    let (lo, hi) = f.speed_band(10.0, [0.0, 0.0, 1.0], 2.0);
    assert!((hi / 10.0).ln() > 0.0 && ((hi / lo).ln() - 4.0 * f.se_c).abs() < 1e-12);

    // Coverage at a point off the centroid (low energy, high rate: the band is wider there).
    let (e, rate): (f64, f64) = (
        (12.0 / (A * f64::powf(10_000.0, C))).powf(1.0 / B),
        10_000.0,
    );
    let truth = A * e.powf(B) * rate.powf(C);
    let seeds = 400;
    let inside = (100..100 + seeds)
        .filter(|&seed| {
            let f = fit_power_law(&sweep(Some((0.02, seed)))).unwrap();
            let x = [1.0, e.ln(), rate.ln()];
            let (lo, hi) = f.speed_band(f.inlet_speed(e, rate), x, 2.0);
            (lo..=hi).contains(&truth)
        })
        .count();
    let share = inside as f64 / seeds as f64;
    println!("true speed within 2 se in {inside} of {seeds} noisy sweeps ({share:.3})");
    assert!((0.90..=0.98).contains(&share), "coverage {share}");
}
