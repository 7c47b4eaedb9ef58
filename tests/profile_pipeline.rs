//! The profile stage end to end on synthetic snapshots: phi sources, outputs written, config
//! parsed from TOML.

use snowdrift::profile::pipeline::{analyse, write_outputs, ProfileConfig, SolidFractionSource};
use snowdrift::profile::{ParticleView, StableMeasure};
use std::f64::consts::PI;

const D: f64 = 0.003;
const R: f64 = D / 2.0;

struct Bed {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    v: Vec<f64>,
}

/// Simple cubic lattice, depth h(x) rounded to layers, plus one saltating particle.
fn bed(cfg: &ProfileConfig, h: impl Fn(f64) -> f64) -> Bed {
    let s = cfg.strip;
    let mut b = Bed {
        x: vec![],
        y: vec![],
        z: vec![],
        r: vec![],
        v: vec![],
    };
    for i in 0..(s.length_m / D).round() as usize {
        let x = s.x0_m + R + D * i as f64;
        for k in 0..(h(x - s.x0_m) / D).round() as usize {
            for j in 0..3 {
                b.x.push(x);
                b.y.push(R + D * j as f64);
                b.z.push(s.z_roof_m + R + D * k as f64);
                b.r.push(R);
                b.v.push(0.0);
            }
        }
    }
    b.x.push(s.x0_m + 1.0);
    b.y.push(R);
    b.z.push(s.z_roof_m + 0.3);
    b.r.push(R);
    b.v.push(3.0);
    b
}

fn view(b: &Bed) -> ParticleView<'_> {
    ParticleView {
        x: &b.x,
        z: &b.z,
        radius: &b.r,
        y: Some(&b.y),
        speed: Some(&b.v),
    }
}

#[test]
fn profile_pipeline_end_to_end() {
    let mut cfg = ProfileConfig::zhao2016_case1();
    cfg.strip.span_m = 3.0 * D;
    cfg.h0_m = 0.099;
    // Snapshots 0.1 s apart are too coarse for the default window means (two per window) to
    // place the end of a drift that stops at 0.3 s; the snapshot measure's 0.3 s is exact.
    cfg.stable_measure = StableMeasure::Snapshot;
    let h0 = cfg.h0_m;
    let beds: Vec<(f64, Bed)> = (0..=6)
        .map(|j| {
            let t = 0.1 * j as f64;
            let f = (t / 0.3).min(1.0);
            (t, bed(&cfg, |xr| h0 * (1.0 + f * 0.4 * (xr / 2.7 - 0.5))))
        })
        .collect();
    let snaps: Vec<(f64, ParticleView)> = beds.iter().map(|(t, b)| (*t, view(b))).collect();

    let run = analyse(&cfg, &snaps).unwrap();
    let m = &run.metrics;
    println!(
        "from_initial_depth: initial s/h0 {:?}, bulk phi {:?}, peak {:.3} at {:.3}, stable {:?}",
        m.initial_mean_s_over_h0,
        m.measured_bulk_solid_fraction,
        m.metrics.peak_s_over_sd,
        m.metrics.peak_x_over_h,
        m.metrics.stable.t_stable_s
    );
    assert!((m.initial_mean_s_over_h0.unwrap() - 1.0).abs() < 1e-12);
    assert!((m.measured_bulk_solid_fraction.unwrap() - PI / 6.0).abs() < 1e-5);
    // Final: s = h0 (0.8 + 0.4 x/L); last bin centre x/H = 2.975 -> 1.1967 (lattice rounding).
    assert!((m.metrics.peak_s_over_sd - 1.1967).abs() < 0.02);
    assert!(m.metrics.peak_x_over_h > 2.9);
    assert!((m.metrics.stable.t_stable_s.unwrap() - 0.3).abs() < 1e-9);
    assert_eq!(run.codes.len(), 2);

    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("profile_pipeline");
    let files = write_outputs(&run, &cfg, &dir).unwrap();
    for f in &files {
        assert!(std::fs::metadata(f).unwrap().len() > 100, "{}", f.display());
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(v["solid_fraction_source"]["kind"], "from_initial_depth");
    assert!(v["asce7"]["hd_m"].as_f64().unwrap() > 0.28);

    // Measured bulk phi: the lattice is uniform, so the same answer.
    cfg.solid_fraction = SolidFractionSource::MeasuredInBox {
        margin_diameters: 3.0,
    };
    let run2 = analyse(&cfg, &snaps).unwrap();
    assert!((run2.metrics.initial_mean_s_over_h0.unwrap() - 1.0).abs() < 1e-4);

    // No initial bed: from_initial_depth is refused with a hint.
    cfg.solid_fraction = SolidFractionSource::FromInitialDepth;
    cfg.h0_m = 0.0;
    let e = analyse(&cfg, &snaps).unwrap_err();
    assert!(e.to_string().contains("kind = \"given\""), "{e}");
}

#[test]
fn profile_pipeline_config_from_toml() {
    let text = r#"
        h0_m = 0.1
        bin_width_m = 0.09
        solid_fraction = { kind = "given", value = 0.6 }
        [strip]
        x0_m = 8.0
        length_m = 2.7
        z_roof_m = 0.9
        span_m = 0.011
        h_m = 0.9
        [rest]
        max_speed_m_per_s = 0.05
        gap_fraction = 0.02
    "#;
    let cfg: ProfileConfig = toml::from_str(text).unwrap();
    assert_eq!(cfg.bin_width_m, 0.09);
    assert_eq!(cfg.end_bins, 2);
    assert!(cfg.asce7.is_none());
    let bad = format!("bin_widht = 1.0\n{text}");
    let e = toml::from_str::<ProfileConfig>(&bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bin_widht"), "{e}");
    let bad_rest = format!("{text}\nmax_sped = 1.0\n");
    let e = toml::from_str::<ProfileConfig>(&bad_rest)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_sped"), "{e}");
    assert!(SolidFractionSource::from_name("guess")
        .unwrap_err()
        .contains("from_initial_depth"));
}
