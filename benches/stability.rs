//! The DEM part of the stability map (issue 8, not run by `make test`): a 400-grain bed of the
//! paper's snow in a concrete box, dropped from its lattice and settled for 0.3 s at dt/T_R (T_R at
//! the mean radius) from 0.05 to 2, with and without cohesion. Each point ends at rest, or its failure is caught by the
//! blow-up detector (the step and the quantity), or - the case the map exists to expose - the bed
//! is still moving without any detector firing. Beside each point: whether the stages would
//! refuse that step (above the critical fraction of `dem::stability`) without --allow-unstable.
//!
//! `cargo bench --bench stability -- OUT_DIR` writes OUT_DIR/stability-dem.csv, .svg/.png, .md.

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::settle::{bed_diagnostics, boxed_bed};
use snowdrift::dem::stability::{analyse, StabilityParams};
use snowdrift::dem::{CohesionKind, DiameterDistribution, Interaction, Material};
use snowdrift::report::{write_line_chart, LineChart, Series, SeriesKind};
use std::path::PathBuf;

/// A bed slower than this (r.m.s., m/s) at the end is at rest; a cohesive bed that "boils"
/// (LIGGGHTS at 0.3 T_R: 0.2 m/s) is far above it, a settling one far below.
const REST_RMS_M_S: f64 = 0.01;
const T_END_S: f64 = 0.3;

#[derive(Clone, Debug)]
enum Outcome {
    Rest(f64),
    Detected(String),
    Undetected(f64),
}

fn point(fraction: f64, cohesion: bool) -> (Outcome, u64) {
    let mut spec = ContactModelSpec::default();
    if !cohesion {
        spec.cohesion = CohesionKind::None;
    }
    let mut w = boxed_bed(400, 0.03, 0.011, fraction, spec, 3).unwrap();
    while w.time_s < T_END_S {
        if let Err(e) = w.step() {
            return (
                Outcome::Detected(format!("{} at step {}", e.quantity, e.step)),
                e.step,
            );
        }
    }
    let b = bed_diagnostics(&w, 0.0, 0.03, 0.0);
    let steps = (T_END_S / w.config.dt_s).ceil() as u64;
    if b.rms_speed_m_s.is_finite() && b.rms_speed_m_s < REST_RMS_M_S {
        (Outcome::Rest(b.rms_speed_m_s), steps)
    } else {
        (Outcome::Undetected(b.rms_speed_m_s), steps)
    }
}

fn main() {
    let out = PathBuf::from(
        std::env::args()
            .skip(1)
            .find(|a| a != "--bench")
            .unwrap_or_else(|| "validation/stability".into()),
    );
    std::fs::create_dir_all(&out).unwrap();
    let d = DiameterDistribution::zhao2016();
    let params = |cohesion: bool| {
        StabilityParams::for_bed(
            Material::snow_zhao2016(),
            Interaction::snow_snow_zhao2016(),
            0.5 * d.min_m(),
            cohesion,
            0.02,
        )
    };
    let fractions = [0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0];
    let mut csv = String::from(
        "# DEM stability map: 400 grains settled for 0.3 s (bench stability)\n\
         dt_over_tr,cohesion,outcome,detail,steps,stage_refuses\n",
    );
    let mut md = String::from(
        "| dt / T_R | cohesion | outcome | stage without --allow-unstable |\n|---|---|---|---|\n",
    );
    let mut series: Vec<(String, Vec<f64>, Vec<f64>)> = vec![
        ("at rest".into(), vec![], vec![]),
        ("failure detected (exit 3)".into(), vec![], vec![]),
        ("moving, nothing detected".into(), vec![], vec![]),
    ];
    for cohesion in [true, false] {
        let critical = analyse(&params(cohesion)).critical_fraction;
        for &f in &fractions {
            let (o, steps) = point(f, cohesion);
            // boxed_bed's T_R is at the mean radius, the analysis' at the smallest (T_R ~ r).
            let refuses = f * d.mean_m / d.min_m() > critical;
            let (k, name, detail) = match &o {
                Outcome::Rest(v) => (0, "rest", format!("rms {v:.2e} m/s")),
                Outcome::Detected(s) => (1, "detected", s.clone()),
                Outcome::Undetected(v) => (2, "undetected", format!("rms {v:.2e} m/s")),
            };
            eprintln!("dt/T_R {f}, cohesion {cohesion}: {name} ({detail})");
            csv += &format!("{f},{cohesion},{name},{detail},{steps},{refuses}\n");
            md += &format!(
                "| {f} | {} | {name}: {detail} | {} |\n",
                if cohesion { "on" } else { "off" },
                if refuses {
                    format!("refused (critical {critical:.3})")
                } else {
                    "runs".into()
                }
            );
            series[k].1.push(f);
            series[k].2.push(if cohesion { 1.0 } else { 0.0 });
        }
    }
    std::fs::write(out.join("stability-dem.csv"), csv).unwrap();
    std::fs::write(out.join("stability-dem.md"), md).unwrap();
    let mut chart = LineChart::new(
        "DEM stability map (y = 1: cohesion on, 0: off)",
        "dt / T_R",
        "cohesion",
    );
    chart.y_range = Some((-0.5, 1.5));
    for (j, (name, x, y)) in series.into_iter().enumerate() {
        if !x.is_empty() {
            chart
                .series
                .push(Series::new(&name, x, y, SeriesKind::Points).with_colour(j));
        }
    }
    write_line_chart(&chart, &out.join("stability-dem")).unwrap();
    println!("wrote {}", out.join("stability-dem.md").display());
}
