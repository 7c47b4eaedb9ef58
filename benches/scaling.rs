//! Scaling (issue 8, not run by `make test`): cost per particle-step of the DEM from 10,000 to
//! 1,000,000 grains (the Case 1 slab lengthened) and per cell-step of the transient air solver
//! from 10,000 to 1,000,000 cells (the Case 1 stepped-roof mesh refined), with the peak memory per
//! particle and per cell, a log-log chart and the fitted exponent (goal: at most 1.1).
//!
//! `cargo bench --bench scaling -- all OUT_DIR` runs every point in its own process (so the peak
//! resident memory, VmHWM, is that point's) and writes OUT_DIR/scaling.csv, scaling.svg/png and
//! scaling.md. `-- dem N STEPS` and `-- cfd CELLS STEPS` run one point and print one CSV line.

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::settle::boxed_bed;
use snowdrift::dem::DiameterDistribution;
use snowdrift::report::{write_line_chart, LineChart, Series, SeriesKind};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

#[path = "shared/case1_air.rs"]
mod case1_air;

/// Peak and current resident memory of this process, bytes (from /proc/self/status).
fn memory() -> (f64, f64) {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = |key: &str| {
        s.lines()
            .find(|l| l.starts_with(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
            * 1024.0
    };
    (kb("VmHWM:"), kb("VmRSS:"))
}

/// A resting bed of `n` grains of the mean diameter: a simple cubic packing at 0.998 of it
/// (overlaps of 0.4 % of a radius, about those of a settled bed; six contacts a grain), 33
/// layers (0.1 m, Case 1's h0) deep and lengthened in x, in the 11 mm periodic slab, cohesion
/// on, at the stage's safe step. One size keeps every overlap equal, so no pair starts beyond the
/// blow-up detector's limit; the cost per contact does not depend on the sizes.
fn dem_point(n: usize, steps: u64) -> String {
    let d = DiameterDistribution::zhao2016();
    let a = 0.998 * d.mean_m;
    let (ny, nz) = (3usize, 33usize);
    let nx = n.div_ceil(ny * nz);
    let width = nx as f64 * a;
    let mut w = boxed_bed(
        0,
        width,
        ny as f64 * a,
        0.058,
        ContactModelSpec::default(),
        7,
    )
    .expect("an empty box is valid");
    for k in 0..n {
        let (ix, rem) = (k / (ny * nz), k % (ny * nz));
        let (iy, iz) = (rem % ny, rem / ny);
        let r = 0.5 * d.mean_m;
        let pos = [
            (ix as f64 + 0.5) * a,
            (iy as f64 + 0.5) * a,
            r + iz as f64 * a,
        ];
        w.add_particle(pos, r, 0).expect("inside the domain");
    }
    w.run(20).expect("warm-up");
    let t = Instant::now();
    w.run(steps).expect("the packed bed is stable");
    let s = t.elapsed().as_secs_f64();
    let (peak, _) = memory();
    format!(
        "dem,{n},{steps},{s:.6},{:.6e},{peak:.0},{:.3},{}",
        s / (steps as f64 * n as f64),
        peak / n as f64,
        w.n_pairs()
    )
}

/// The Case 1 stepped-roof mesh with every cell size divided by `refine`.
fn cfd_point(refine: f64, steps: u64) -> String {
    let case1_air::RefinedAir {
        grid,
        mut solver,
        mut state,
        dt_s: dt,
    } = case1_air::refined_case1_air(refine);
    let cells = grid.n_cells();
    let t = Instant::now();
    for _ in 0..steps {
        solver.step(&mut state, dt).expect("transient step");
    }
    let s = t.elapsed().as_secs_f64();
    let (peak, _) = memory();
    format!(
        "cfd,{cells},{steps},{s:.6},{:.6e},{peak:.0},{:.3},0",
        s / (steps as f64 * cells as f64),
        peak / cells as f64
    )
}

/// Least-squares slope of log(time per step) against log(size): the cost exponent.
fn exponent(size: &[f64], per_step: &[f64]) -> f64 {
    let x: Vec<f64> = size.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = per_step.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn all(out: &Path) {
    std::fs::create_dir_all(out).unwrap();
    let me = std::env::current_exe().unwrap();
    let mut rows: Vec<Vec<String>> = Vec::new();
    let points: Vec<(&str, String, u64)> = [10_000usize, 31_623, 100_000, 316_228, 1_000_000]
        .iter()
        .map(|&n| ("dem", n.to_string(), (2_000_000 / n as u64).clamp(10, 200)))
        .chain(
            // Case 1 is 18,450 cells; the graded mesh grows about as refine^1.3: 1e4 .. 1e6 cells.
            [0.6, 1.5, 3.7, 9.0, 20.0]
                .iter()
                .map(|&r: &f64| ("cfd", r.to_string(), 10)),
        )
        .collect();
    for (kind, arg, steps) in points {
        eprintln!("scaling: {kind} {arg} x {steps} steps");
        let o = Command::new(&me)
            .args([kind, &arg, &steps.to_string()])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        match text.lines().find(|l| l.starts_with(kind)) {
            Some(l) if o.status.success() => {
                eprintln!("  {l}");
                rows.push(l.split(',').map(String::from).collect());
            }
            _ => panic!(
                "{kind} {arg} failed: {}",
                String::from_utf8_lossy(&o.stderr)
            ),
        }
    }
    let mut csv = String::from(
        "# time per item-step on this machine (threads: RAYON_NUM_THREADS or all cores; the air \
         solver is single-threaded)\nkind,size,steps,seconds,seconds_per_item_step,peak_rss_bytes,\
         peak_bytes_per_item,pairs\n",
    );
    for r in &rows {
        csv += &(r.join(",") + "\n");
    }
    std::fs::write(out.join("scaling.csv"), csv).unwrap();
    let mut chart = LineChart::new(
        "Cost per step against size (log-log)",
        "log10 size (particles or cells)",
        "log10 wall seconds per step",
    );
    let mut md = String::from(
        "| model | sizes | fitted exponent of time per step | time per item-step (smallest / largest) | peak memory per item (largest) |\n|---|---|---|---|---|\n",
    );
    for (j, kind) in ["dem", "cfd"].iter().enumerate() {
        let sel: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == *kind).collect();
        let size: Vec<f64> = sel.iter().map(|r| r[1].parse().unwrap()).collect();
        let per_step: Vec<f64> = sel
            .iter()
            .map(|r| r[3].parse::<f64>().unwrap() / r[2].parse::<f64>().unwrap())
            .collect();
        let b = exponent(&size, &per_step);
        let label = if *kind == "dem" { "DEM" } else { "air" };
        chart.series.push(
            Series::new(
                &format!("{label}: exponent {b:.3}"),
                size.iter().map(|v| v.log10()).collect(),
                per_step.iter().map(|v| v.log10()).collect(),
                SeriesKind::Line,
            )
            .with_colour(j),
        );
        md += &format!(
            "| {label} | {:.0} - {:.0} | {b:.3} | {} / {} s | {} B |\n",
            size[0],
            size[size.len() - 1],
            sel[0][4],
            sel[sel.len() - 1][4],
            sel[sel.len() - 1][6]
        );
        println!("{label}: time per step ~ size^{b:.3}");
    }
    write_line_chart(&chart, &out.join("scaling")).unwrap();
    std::fs::write(out.join("scaling.md"), md).unwrap();
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    match args.first().map(String::as_str) {
        Some("dem") => println!(
            "{}",
            dem_point(args[1].parse().unwrap(), args[2].parse().unwrap())
        ),
        Some("cfd") => println!(
            "{}",
            cfd_point(args[1].parse().unwrap(), args[2].parse().unwrap())
        ),
        Some("all") => all(&PathBuf::from(
            args.get(1).map_or("validation/scaling", String::as_str),
        )),
        _ => eprintln!("usage: scaling all [OUT_DIR] | dem N STEPS | cfd REFINE STEPS"),
    }
}
