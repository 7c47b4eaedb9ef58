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

#[path = "stability/cfd_axis.rs"]
mod cfd_axis;
#[path = "stability/cfd_map.rs"]
mod cfd_map;
#[path = "stability/column.rs"]
mod column;
#[path = "../tests/common/mod.rs"]
mod common;
#[path = "stability/coupling_map.rs"]
mod coupling_map;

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

/// One row of the DEM map: the dashpot scheme and the snow-snow interaction.
#[derive(Clone, Copy, Debug)]
struct DemCase {
    implicit: bool,
    cohesion: bool,
    restitution: f64,
    k_j_m3: f64,
}

impl DemCase {
    fn label(&self) -> String {
        let scheme = if self.implicit {
            "implicit"
        } else {
            "explicit"
        };
        if self.cohesion {
            format!("{scheme}, e {}, K {:.0}", self.restitution, self.k_j_m3)
        } else {
            format!("{scheme}, e {}, no cohesion", self.restitution)
        }
    }
    fn interaction(&self) -> Interaction {
        Interaction {
            restitution: self.restitution,
            cohesion_energy_density_j_m3: self.k_j_m3,
            surface_energy_j_m2: 0.0,
            ..Interaction::snow_snow_zhao2016()
        }
    }
}

/// A bed still moving faster than this (r.m.s.) at the end is agitated: at rest by the map's
/// 1 cm/s, but not quiet (a settled bed of the stable steps sits at 1-5e-4 m/s).
const QUIET_RMS_M_S: f64 = 1e-3;

fn point(fraction: f64, case: DemCase) -> (Outcome, u64) {
    let mut spec = ContactModelSpec::default();
    if !case.cohesion {
        spec.cohesion = CohesionKind::None;
    }
    let mut w = boxed_bed(400, 0.03, 0.011, fraction, spec, 3).unwrap();
    w.config.implicit_damping = case.implicit;
    let it = case.interaction();
    let wall = Interaction::snow_concrete_zhao2016();
    w.materials = snowdrift::dem::MaterialTable::new(
        vec![Material::snow_zhao2016(), Material::concrete()],
        &[(0, 0, it), (0, 1, wall), (1, 1, wall)],
    )
    .unwrap();
    w.invalidate();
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
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let out = PathBuf::from(
        args.iter()
            .find(|a| !a.starts_with("--"))
            .cloned()
            .unwrap_or_else(|| "validation/stability".into()),
    );
    // `--axes dem,cfd,coupling` (default: all)
    let axes: Vec<String> = args
        .iter()
        .position(|a| a == "--axes")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.split(',').map(String::from).collect())
        .unwrap_or_else(|| vec!["dem".into(), "cfd".into(), "coupling".into()]);
    std::fs::create_dir_all(&out).unwrap();
    // `--chart-only`: the whole map's chart re-drawn from the three axes' committed CSVs (after
    // one axis was re-made alone with `--axes`), running nothing.
    if args.iter().any(|a| a == "--chart-only") {
        map_chart(&map_from_csvs(&out), &out);
        println!("wrote {}", out.join("stability-map.png").display());
        return;
    }
    let t0 = std::time::Instant::now();
    let mut map = vec![];
    if axes.iter().any(|a| a == "dem") {
        map.extend(dem_axis(&out));
    }
    if axes.iter().any(|a| a == "cfd") {
        map.extend(cfd_map::run(&out));
    }
    if axes.iter().any(|a| a == "coupling") {
        let (_, rows) = coupling_map::run(&out);
        for r in rows {
            map.push(MapPoint {
                row: coupling_row(r.axis, &r.prm.drag),
                x: r.value,
                class: coupling_class(&r.outcome),
            });
        }
    }
    if axes.len() == 3 {
        map_chart(&map, &out);
    }
    println!("stability map done in {:.0} s", t0.elapsed().as_secs_f64());
}

/// One point of the whole map for the chart.
pub struct MapPoint {
    /// The axis (one chart row).
    pub row: String,
    /// The axis parameter (dt/T_R, CFL, alpha_min, DEM steps per CFD step, U/U_mf).
    pub x: f64,
    /// 0 stable, 1 failure detected, 2 wrong without a detector, 3 physical failure,
    /// 4 detector false alarm.
    pub class: usize,
}

const CLASSES: [&str; 5] = [
    "stable",
    "failure detected (exit 3)",
    "wrong, nothing detected",
    "physical failure (drag law)",
    "false alarm of a detector",
];

/// The map's class of a coupled point's outcome (see [`CLASSES`]).
fn coupling_class(outcome: &str) -> usize {
    match outcome {
        "stable" => 0,
        "detected" => 1,
        "wrong (undetected)" => 2,
        "physical" => 3,
        _ => 4,
    }
}

/// The map's row of a coupled point's axis and drag law.
fn coupling_row(axis: &str, drag: &str) -> String {
    match axis {
        "alpha_min" => format!("alpha_min, {drag} drag"),
        "alpha_min_fine" => format!("alpha_min, 2 mm cells, {drag} drag"),
        "coupling_interval" => "DEM steps per CFD step".into(),
        _ => format!("U / U_mf, {drag} drag"),
    }
}

/// The records of one axis' CSV (comment lines skipped, the header read by name).
fn csv_rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// The map's points from stability-dem.csv, stability-cfd.csv and stability-coupling.csv, with
/// the rows and classes a live run gives them.
fn map_from_csvs(out: &std::path::Path) -> Vec<MapPoint> {
    let mut map = vec![];
    // DEM: dt_over_tr, case, outcome, detail, steps, quiet, stage_refuses. Files written before
    // the case label was quoted split it at its commas: it is what lies between the first
    // field and the last five.
    let (_, rows) = csv_rows(&out.join("stability-dem.csv"));
    for f in rows {
        let n = f.len();
        let class = match f[n - 5].as_str() {
            "rest" => 0,
            "detected" => 1,
            _ => 2,
        };
        map.push(MapPoint {
            row: format!("DEM dt/T_R, {}", f[1..n - 5].join(", ")),
            x: f[0].parse().unwrap(),
            class,
        });
    }
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap();
    let (h, rows) = csv_rows(&out.join("stability-cfd.csv"));
    let (start, cfl, outcome) = (col(&h, "start"), col(&h, "cfl_max"), col(&h, "outcome"));
    for f in rows {
        let class = match f[outcome].as_str() {
            "stable" => 0,
            o if o.starts_with("detected") => 1,
            _ => 2,
        };
        map.push(MapPoint {
            row: format!("CFD CFL ({})", f[start]),
            x: f[cfl].parse().unwrap(),
            class,
        });
    }
    let (h, rows) = csv_rows(&out.join("stability-coupling.csv"));
    let (axis, value, drag, outcome) = (
        col(&h, "axis"),
        col(&h, "value"),
        col(&h, "drag"),
        col(&h, "outcome"),
    );
    for f in rows {
        map.push(MapPoint {
            row: coupling_row(&f[axis], &f[drag]),
            x: f[value].parse().unwrap(),
            class: coupling_class(&f[outcome]),
        });
    }
    map
}

/// All axes in one chart: a row per axis, x = log10 of its parameter.
fn map_chart(map: &[MapPoint], out: &std::path::Path) {
    let mut rows: Vec<String> = vec![];
    for p in map {
        if !rows.contains(&p.row) {
            rows.push(p.row.clone());
        }
    }
    let mut chart = LineChart::new(
        "Stability map (make stability): one row per axis",
        "log10 of the axis parameter (dt/T_R, CFL, alpha_min, DEM steps per CFD step, U/U_mf)",
        "axis (row)",
    );
    chart.size = (1100, 700);
    chart.legend = snowdrift::report::LegendCorner::UpperRight;
    let xs: Vec<f64> = map.iter().map(|p| p.x.log10()).collect();
    let xmin = xs.iter().cloned().fold(f64::MAX, f64::min);
    let xmax = xs.iter().cloned().fold(f64::MIN, f64::max);
    chart.x_range = Some((xmin - 2.2, xmax + 0.3));
    chart.y_range = Some((-0.7, rows.len() as f64 + 1.5));
    for (c, name) in CLASSES.iter().enumerate() {
        let (x, y): (Vec<f64>, Vec<f64>) = map
            .iter()
            .filter(|p| p.class == c)
            .map(|p| {
                let r = rows.iter().position(|q| *q == p.row).unwrap();
                (p.x.log10(), r as f64)
            })
            .unzip();
        if !x.is_empty() {
            chart
                .series
                .push(Series::new(name, x, y, SeriesKind::Points).with_colour(c));
        }
    }
    for (r, name) in rows.iter().enumerate() {
        chart.marks.push(snowdrift::report::MarkedPoint {
            x: xmin - 2.1,
            y: r as f64,
            label: name.clone(),
        });
    }
    write_line_chart(&chart, &out.join("stability-map")).unwrap();
}

fn dem_axis(out: &std::path::Path) -> Vec<MapPoint> {
    let mut pts = vec![];
    let d = DiameterDistribution::zhao2016();
    let cases = [
        DemCase {
            implicit: true,
            cohesion: true,
            restitution: 0.01,
            k_j_m3: 11000.0,
        },
        DemCase {
            implicit: true,
            cohesion: true,
            restitution: 0.01,
            k_j_m3: 22000.0,
        },
        DemCase {
            implicit: true,
            cohesion: true,
            restitution: 0.5,
            k_j_m3: 11000.0,
        },
        DemCase {
            implicit: true,
            cohesion: false,
            restitution: 0.01,
            k_j_m3: 0.0,
        },
        DemCase {
            implicit: false,
            cohesion: true,
            restitution: 0.01,
            k_j_m3: 11000.0,
        },
        DemCase {
            implicit: false,
            cohesion: true,
            restitution: 0.01,
            k_j_m3: 22000.0,
        },
        DemCase {
            implicit: false,
            cohesion: false,
            restitution: 0.01,
            k_j_m3: 0.0,
        },
    ];
    let fractions = [0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.75, 1.0, 1.5, 2.0];
    let mut csv = String::from(
        "# DEM stability map: 400 grains settled for 0.3 s (bench stability)\n\
         dt_over_tr,case,outcome,detail,steps,quiet,stage_refuses\n",
    );
    let mut md = String::from(
        "dt/T_R at the mean radius. quiet: r.m.s. speed below 1e-3 m/s at 0.3 s; rest: below \
         1e-2 m/s. The stages' critical and default (safe) fractions are the analysis' (T_R at \
         the smallest radius, converted).\n\n\
         | case | critical (analysis) | stage default | dt / T_R | outcome | quiet | stage without --allow-unstable |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut series: Vec<(String, Vec<f64>, Vec<f64>)> = vec![
        ("at rest and quiet".into(), vec![], vec![]),
        ("at rest, agitated (> 1e-3 m/s)".into(), vec![], vec![]),
        ("failure detected (exit 3)".into(), vec![], vec![]),
        ("moving, nothing detected".into(), vec![], vec![]),
    ];
    for (row, case) in cases.iter().enumerate() {
        let a = analyse(&StabilityParams {
            implicit_damping: case.implicit,
            ..StabilityParams::for_bed(
                Material::snow_zhao2016(),
                case.interaction(),
                0.5 * d.min_m(),
                case.cohesion,
                0.02,
            )
        });
        // boxed_bed's T_R is at the mean radius, the analysis' at the smallest (T_R ~ r).
        let to_mean = d.min_m() / d.mean_m;
        let (critical, safe) = (a.critical_fraction * to_mean, a.safe_fraction * to_mean);
        for &f in &fractions {
            let (o, steps) = point(f, *case);
            let refuses = f > critical;
            let (k, name, detail, quiet) = match &o {
                Outcome::Rest(v) => {
                    let q = *v < QUIET_RMS_M_S;
                    (if q { 0 } else { 1 }, "rest", format!("rms {v:.2e} m/s"), q)
                }
                Outcome::Detected(s) => (2, "detected", s.clone(), false),
                Outcome::Undetected(v) => (3, "undetected", format!("rms {v:.2e} m/s"), false),
            };
            eprintln!("dt/T_R {f}, {}: {name} ({detail})", case.label());
            csv += &format!(
                "{f},\"{}\",{name},\"{detail}\",{steps},{quiet},{refuses}\n",
                case.label()
            );
            md += &format!(
                "| {} | {critical:.3} | {safe:.3} | {f} | {name}: {detail} | {} | {} |\n",
                case.label(),
                if quiet { "yes" } else { "no" },
                if refuses { "refused" } else { "runs" }
            );
            series[k].1.push(f);
            series[k].2.push(row as f64);
            pts.push(MapPoint {
                row: format!("DEM dt/T_R, {}", case.label()),
                x: f,
                class: [0, 0, 1, 2][k],
            });
        }
    }
    std::fs::write(out.join("stability-dem.csv"), csv).unwrap();
    std::fs::write(out.join("stability-dem.md"), md).unwrap();
    let mut chart = LineChart::new(
        "DEM stability map: rows 0-3 implicit dashpots (K 11k, K 22k, e 0.5, no cohesion), 4-6 explicit (K 11k, K 22k, none)",
        "dt / T_R",
        "case",
    );
    chart.y_range = Some((-0.5, cases.len() as f64 + 1.0));
    for (j, (name, x, y)) in series.into_iter().enumerate() {
        if !x.is_empty() {
            chart
                .series
                .push(Series::new(&name, x, y, SeriesKind::Points).with_colour(j));
        }
    }
    write_line_chart(&chart, &out.join("stability-dem")).unwrap();
    println!("wrote {}", out.join("stability-dem.md").display());
    pts
}
