//! The paper report's wind compensation (lib/validation/paper_compensation.rs): the compensated
//! speeds of Cases 2 and 4 from Eq. (34) fits of synthetic sweeps whose law is known, the
//! verdicts on both sides of the band, and the refusals.

use snowdrift::calibration::output::{write_calibration_toml, CalibrationReport};
use snowdrift::calibration::pipeline::{
    calibrate, CalibrationConfig, CompensationTarget, TargetEnergy,
};
use snowdrift::calibration::{fit_power_law, Snowfall, SweepPoint};
use snowdrift::validation::paper::CaseResult;
use snowdrift::validation::paper_compensation::{load, section, CompensationFit};
use std::path::{Path, PathBuf};

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("pipelines/{name}.toml"))
}

/// Sweep points of v = a E^b n^c on the roof sweep's grid (rates per 0.02 m), each speed
/// nudged by +-1 % so that the fit has residuals and a covariance.
fn sweep(a: f64, b: f64, c: f64, mode: u8) -> Vec<SweepPoint> {
    let mut pts = vec![];
    for (k, (v, n)) in [12.0, 18.0, 24.0]
        .iter()
        .flat_map(|&v| [909.1, 18_181.8].map(|n| (v, n)))
        .enumerate()
    {
        let e = (v / (a * f64::powf(n, c))).powf(1.0 / b);
        // Orthogonal to 1, ln v and ln n over the grid: the fit keeps a, b, c exactly.
        let nudge = [0.01, -0.01, -0.01, 0.01, 0.0, 0.0][k];
        pts.push(SweepPoint {
            inlet_speed_m_s: v * f64::exp(nudge),
            inflow_rate_per_s: n,
            mean_ke_j: e,
            input_mode: mode,
        });
    }
    pts
}

fn fit(c: f64, mode: u8) -> CompensationFit {
    CompensationFit {
        path: PathBuf::from(format!("synthetic-mode{mode}.toml")),
        input_mode: mode,
        fit: fit_power_law(&sweep(170.0, 0.23, c, mode)).unwrap(),
        span_m: 0.02,
        target: None,
    }
}

fn cases() -> Vec<CaseResult> {
    let mut cs: Vec<CaseResult> = [
        "tsuchiya2002-cg2",
        "zhao2016-case2-cg2",
        "zhao2016-case3-cg2",
        "zhao2016-case4-cg2",
    ]
    .iter()
    .map(|n| CaseResult::of_scene(&scene(n)).unwrap())
    .collect();
    for (c, e) in cs.iter_mut().zip([1.8e-6, 1.3e-5, 6.9e-5, 3.3e-7]) {
        c.mean_ke_j = e;
    }
    cs
}

#[test]
fn case_4_keeps_case_3s_energy_through_the_rate_exponent_alone() {
    let cs = cases();
    // The scenes: Case 3 at 24 m/s and 9,090.9 /s per 0.02 m, Case 4 at 12 m/s and 909.1 /s
    // (Table 3's 5,000 and 500 per 0.011 m).
    assert_eq!((cs[2].inlet_speed_m_s, cs[3].inlet_speed_m_s), (24.0, 12.0));
    assert!((cs[2].inflow_per_s - 5000.0).abs() < 0.1 && (cs[3].inflow_per_s - 500.0).abs() < 0.1);
    // A rate exponent near zero, as the roof sweep found: v_4 = 24 x 0.1^c ~ 24 m/s.
    let flat = fit(-0.01, 3);
    let md = section(&cs, std::slice::from_ref(&flat));
    println!("{md}");
    let want = 24.0 * f64::powf(909.1 / 9090.9, flat.fit.c);
    assert!((flat.fit.c + 0.01).abs() < 1e-9, "{}", flat.fit.c);
    assert!((want - 24.0 * 10f64.powf(0.01)).abs() < 0.01, "{want}");
    assert!(md.contains("| Case 4 | 3 | 909.1 |"), "{md}");
    assert!(md.contains(&format!("gives v_b {want:.1} m/s")), "{md}");
    assert!(
        md.contains("against the paper's 12 m/s: does not agree"),
        "{md}"
    );
    // The paper's own speeds imply c = ln(12 / 24) / ln(500 / 5000) = 0.301.
    assert!(md.contains("imply a rate exponent c = 0.301"), "{md}");
    assert!(md.contains("0.005 times Case 3's"), "{md}");
    // A law with the paper's exponent agrees.
    let paper_like = fit(0.301, 3);
    let md = section(&cs, &[paper_like]);
    assert!(md.contains("against the paper's 12 m/s: agrees"), "{md}");
    assert!(md.contains("the sweep supports the paper's choice"), "{md}");
    // Case 2 has no mode-2 fit here: said, not judged.
    assert!(
        md.contains("Case 2: not judged: no Eq. (34) fit of input mode 2"),
        "{md}"
    );
    // No fit at all: no section.
    assert!(section(&cs, &[]).is_empty());
}

#[test]
fn case_2_is_judged_with_the_calibrations_target_and_its_band() {
    let cs = cases();
    let dir = std::env::temp_dir().join(format!("snowdrift-compensation-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let pts = sweep(1833.0, 0.258, -0.185, 2);
    // The energy whose compensated speed at Case 2's rate is exactly 15 m/s (up to the
    // nudges, which the band must cover), and one for 20 m/s.
    let f = fit_power_law(&pts).unwrap();
    let rate = 10_000.0 * 0.02 / 0.011;
    let write = |v: f64, at_rate: f64, name: &str| -> PathBuf {
        let cfg = CalibrationConfig {
            snowfall: Snowfall::cma_snowstorm_case1(),
            particles_per_m_depth: 1.27e6,
            target: Some(CompensationTarget {
                inflow_rate_per_s: at_rate,
                energy: TargetEnergy::Given {
                    mean_ke_j: f.energy(v, at_rate),
                },
            }),
        };
        let mut r: CalibrationReport = calibrate(&cfg, &[], &pts).unwrap();
        r.span_m = Some(0.02);
        let p = dir.join(name);
        write_calibration_toml(&r, &p).unwrap();
        p
    };
    let fits = load(&write(15.0, rate, "at15.toml")).unwrap();
    assert_eq!(fits.len(), 1);
    let t = fits[0].target.as_ref().unwrap();
    println!(
        "target {:.3} m/s, band {:.3} - {:.3}",
        t.inlet_speed_m_s, t.inlet_speed_low_m_s, t.inlet_speed_high_m_s
    );
    assert!((t.inlet_speed_m_s - 15.0).abs() < 1e-6);
    assert!(t.inlet_speed_low_m_s < 15.0 && 15.0 < t.inlet_speed_high_m_s);
    let md = section(&cs, &fits);
    println!("{md}");
    assert!(md.contains("gives v_b 15.0 m/s"), "{md}");
    assert!(
        md.contains("against the paper's 15 m/s (1.00 times): agrees"),
        "{md}"
    );
    // A target that asks 20 m/s: 15 is outside its band.
    let md = section(&cs, &load(&write(20.0, rate, "at20.toml")).unwrap());
    assert!(
        md.contains("against the paper's 15 m/s (1.33 times): does not agree"),
        "{md}"
    );
    // A target at another rate: not judged, and the remedy named.
    let md = section(&cs, &load(&write(15.0, 909.1, "elsewhere.toml")).unwrap());
    assert!(
        md.contains("Case 2: not judged:") && md.contains("--target-rate 18181.8"),
        "{md}"
    );
    // A file written before the span was kept is refused, naming the file and the key.
    let old = dir.join("old.toml");
    let text = std::fs::read_to_string(dir.join("at15.toml")).unwrap();
    std::fs::write(&old, text.replace("span_m = 0.02\n", "")).unwrap();
    let e = load(&old).err().unwrap();
    assert!(e.contains("old.toml") && e.contains("span_m"), "{e}");
}

#[test]
fn a_bad_calibration_file_is_refused_before_the_report_is_touched() {
    let dir =
        std::env::temp_dir().join(format!("snowdrift-compensation-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("report");
    // The stderr of a run that must be refused with exit 2.
    let refused = |file: &Path| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_snowdrift-validate"))
            .args(["paper", "--case"])
            .arg(format!(
                "{}={}",
                scene("tsuchiya2002-cg2").display(),
                dir.join("none").display()
            ))
            .arg("--compensation")
            .arg(file)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{e}");
        e
    };
    let missing = dir.join("missing.toml");
    let e = refused(&missing);
    assert!(
        e.contains("--compensation") && e.contains("missing.toml"),
        "{e}"
    );
    // A calibration with no fit of a single input mode: named, and why.
    let empty = dir.join("empty.toml");
    std::fs::write(
        &empty,
        "fits_by_mode = []\nfailed_runs = []\nsweep = []\nruns = []\nspan_m = 0.02\n\
         [scenario]\ndepth_rate_mm_per_h = 4.2\nparticles_per_m_depth = 1.27e6\nn_tn_per_s = 1.5\n\
         [scenario.snowfall]\nkind = \"duration\"\ndepth_m = 0.1\nduration_s = 86400.0\n",
    )
    .unwrap();
    let e = refused(&empty);
    assert!(
        e.contains("empty.toml") && e.contains("no Eq. (34) fit"),
        "{e}"
    );
    assert!(
        !out.exists(),
        "the report folder was written before the refusal"
    );
}
