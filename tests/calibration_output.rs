//! calibration.toml (round trip), calibration.csv and the kinetic-energy charts with the
//! compensated inlet speed marked.

use snowdrift::calibration::output::{
    calibrate_runs, plot_calibration, write_calibration_csv, write_calibration_toml,
    CalibrationReport, CompensatedSpeed, RunInput,
};
use snowdrift::calibration::{fit_power_law, Snowfall, SweepPoint};

#[test]
fn calibration_writers_and_chart() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("calibration_out");
    std::fs::create_dir_all(&dir).unwrap();
    // Synthetic sweep from v = 3000 E^0.45 n^0.12 (E in J).
    let (a, b, c) = (3.0e3, 0.45, 0.12);
    let mut sweep = Vec::new();
    for &v in &[12.0, 18.0, 24.0] {
        for &n in &[500.0, 2000.0, 5000.0, 10_000.0] {
            sweep.push(SweepPoint {
                inlet_speed_m_s: v,
                inflow_rate_per_s: n,
                mean_ke_j: (v / (a * f64::powf(n, c))).powf(1.0 / b),
                input_mode: 3,
            });
        }
    }
    let fit = fit_power_law(&sweep).unwrap();
    // Keep the energy of the 24 m/s, 500/s run at 5000/s: v = 24 (5000/500)^0.12 = 31.64 m/s.
    let e_ref = sweep[8].mean_ke_j;
    let v_comp = fit.inlet_speed(e_ref, 5000.0);
    println!("E_ref {e_ref:.4e} J, compensated v_b at 5000/s: {v_comp:.4} m/s");
    assert!((v_comp - 24.0 * 10f64.powf(0.12)).abs() < 1e-6);
    let per_m = 126_920.0 / 0.1;
    let (scenario, runs) = calibrate_runs(
        &Snowfall::cma_snowstorm_case1(),
        per_m,
        &[RunInput {
            name: "case3".into(),
            n_c: 68_543.0,
            n_tc_per_s: 5000.0,
            t_run_s: 19.8,
            mean_ke_j: e_ref,
            inlet_speed_m_s: 24.0,
            input_mode: 3,
        }],
    )
    .unwrap();
    let report = CalibrationReport {
        scenario,
        runs,
        sweep: sweep.clone(),
        fit: Some(fit),
        fits_by_mode: vec![],
        failed_runs: vec![],
        target: Some(CompensatedSpeed {
            target_rate_per_s: 5000.0,
            target_mean_ke_j: e_ref,
            inlet_speed_m_s: v_comp,
            fit: "all points".into(),
            inlet_speed_low_m_s: 0.95 * v_comp,
            inlet_speed_high_m_s: 1.05 * v_comp,
        }),
        span_m: Some(0.011),
    };
    let toml_path = dir.join("calibration.toml");
    write_calibration_toml(&report, &toml_path).unwrap();
    let back: CalibrationReport =
        toml::from_str(&std::fs::read_to_string(&toml_path).unwrap()).unwrap();
    assert_eq!(back.sweep.len(), 12);
    assert!((back.fit.as_ref().unwrap().b - 0.45).abs() < 1e-9);
    assert!((back.target.as_ref().unwrap().inlet_speed_m_s - v_comp).abs() < 1e-9);
    assert!((back.target.as_ref().unwrap().inlet_speed_high_m_s / v_comp - 1.05).abs() < 1e-12);
    assert_eq!(back.span_m, Some(0.011));
    assert!((back.runs[0].t_n_h - 12.961).abs() < 1e-3);

    let csv_path = dir.join("calibration.csv");
    write_calibration_csv(&report, &csv_path).unwrap();
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let rows: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 13);
    let f: Vec<f64> = rows[1]
        .split(',')
        .take(6)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(f[0], 3.0, "input mode column");
    assert!(
        (f[4] - f[1]).abs() < 1e-5,
        "fitted speed equals the exact one"
    );

    let (wr, ws) = plot_calibration(&report, &dir.join("calibration")).unwrap();
    for w in [&wr, &ws] {
        let svg = std::fs::read_to_string(&w.svg).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let circles = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .count();
        // 12 run markers + one legend marker per group (3 or 4) + the target ring.
        println!("{}: {circles} circles", w.svg.display());
        assert!(circles == 12 + 3 + 1 || circles == 12 + 4 + 1, "{circles}");
        assert!(svg.contains("v_b = 31.64 m/s for n_tC = 5000/s"));
    }
}

#[test]
fn calibration_pipeline_from_toml_config() {
    use snowdrift::calibration::pipeline::{calibrate, write_outputs, CalibrationConfig};
    let cfg: CalibrationConfig = toml::from_str(
        r#"
        particles_per_m_depth = 1269200.0
        snowfall = { kind = "duration", depth_m = 0.1, duration_s = 86400.0 }
        [target]
        inflow_rate_per_s = 5000.0
        energy = { kind = "from_run", run = "ref" }
        "#,
    )
    .unwrap();
    let (a, b, c) = (3.0e3, 0.45, 0.12);
    let mut sweep = Vec::new();
    for &v in &[12.0, 24.0] {
        for &n in &[500.0, 5000.0] {
            sweep.push(SweepPoint {
                inlet_speed_m_s: v,
                inflow_rate_per_s: n,
                mean_ke_j: (v / (a * f64::powf(n, c))).powf(1.0 / b),
                input_mode: 3,
            });
        }
    }
    let runs = vec![RunInput {
        name: "ref".into(),
        n_c: 43_353.0,
        n_tc_per_s: 500.0,
        t_run_s: 100.0,
        mean_ke_j: sweep[2].mean_ke_j,
        inlet_speed_m_s: 24.0,
        input_mode: 3,
    }];
    let report = calibrate(&cfg, &runs, &sweep).unwrap();
    let t = report.target.as_ref().unwrap();
    // Same energy at ten times the rate: v = 24 * 10^0.12.
    assert!((t.inlet_speed_m_s - 24.0 * 10f64.powf(0.12)).abs() < 1e-6);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("calibration_pipeline");
    let files = write_outputs(&report, &dir).unwrap();
    assert_eq!(files.len(), 6);
    // A target naming a missing run is refused with the names available.
    let mut bad = cfg.clone();
    bad.target.as_mut().unwrap().energy =
        snowdrift::calibration::pipeline::TargetEnergy::FromRun { run: "nope".into() };
    let e = calibrate(&bad, &runs, &sweep).unwrap_err().to_string();
    assert!(e.contains("have: ref"), "{e}");
}
