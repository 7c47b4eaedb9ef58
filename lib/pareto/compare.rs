//! A study's comparison (`snowdrift-pareto compare`): the final depth profiles of the points of
//! a sweep on one chart, and per point the figures a drift is read by, so that readings of a
//! model (the cohesion study of issue 25) are compared with the spread of two bed seeds beside
//! them. Points still running are shown from their partial profile (`profile-partial/`) with
//! the time they have reached.
//!
//! Per point:
//! - the end time and the stable time (the profile stage's window-mean test, `stable.t_stable_s`);
//! - the windward bare length: the leading bins from the windward edge with s/S_d below
//!   [`BARE_S_OVER_SD`], in H;
//! - the end's depth over the last `end_bins` bins against S_d (below 1: eroded below the
//!   initial depth, the paper's Fig. 10 pit);
//! - the peak's x/H and s/S_d;
//! - the grains on the roof at the end (the coupled stage's count of criterion (4),
//!   run/diagnostics.csv, parcels times l^3, scaled to the criteria's slab; for a running point
//!   the profile's resting grains, a stricter count);
//! - the cost of the coupled run per simulated second (run/cost.tsv) and its DEM share;
//! - the L2 and largest-bin difference of s/S_d from the reference point.
//!
//! A study's runs take hours and live in an ignored folder that a new machine does not have, so
//! `write` keeps each finished point's record (its profile.csv, metrics.json and figures.json) in
//! `<report>/points/<id>/`, which is committed; `collect` reads a point from its record when the
//! sweep folder holds nothing of it, and says so in its status.

use super::accuracy::Profile;
use super::output::is_noise;
use super::plan::ParetoPlan;
use crate::report::line_chart::{write_line_chart, LegendCorner, LineChart, Series, SeriesKind};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// s/S_d below which a bin counts as swept bare.
pub const BARE_S_OVER_SD: f64 = 0.1;

/// What the comparison reads of one point.
#[derive(Clone, Debug)]
pub struct PointFigures {
    pub id: String,
    pub knob: String,
    pub change: String,
    /// "finished", or "running" (from the partial profile), or why there is nothing.
    pub status: String,
    pub profile: Option<Profile>,
    pub t_end_s: f64,
    pub t_stable_s: Option<f64>,
    pub final_change: Option<f64>,
    pub bare_length_h: f64,
    pub end_s_over_sd: f64,
    pub grains_on_roof: f64,
    /// Coupled-run wall time per simulated second [s/s] and the DEM's share of it.
    pub wall_per_sim_s: Option<f64>,
    pub dem_share: Option<f64>,
    /// (L2, largest bin) of s/S_d against the reference point.
    pub diff_ref: Option<(f64, f64)>,
}

pub(crate) fn read_json(path: &Path) -> Result<serde_json::Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// `particles_on_roof` of the last row of a coupled run's diagnostics.csv.
fn last_on_roof(csv: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(csv).ok()?;
    let cols = crate::report::csv_columns(&text, &["particles_on_roof"]).ok()?;
    cols[0].last().copied()
}

/// Leading bins below [`BARE_S_OVER_SD`], as a length in H (bins of equal width).
pub fn bare_length_h(p: &Profile) -> f64 {
    let n = p
        .s_over_sd
        .iter()
        .take_while(|&&s| s < BARE_S_OVER_SD)
        .count();
    let w = match p.x_over_h.as_slice() {
        [a, b, ..] => b - a,
        [a] => 2.0 * a,
        [] => 0.0,
    };
    n as f64 * w
}

/// Read every point of `plan` from `sweep`, or from its record under `records` (a report
/// folder written by [`write`]) where the sweep holds nothing of it; `count_span_m` is the slab
/// the roof count is given for (Case 1's 0.011 m).
pub fn collect(
    plan: &ParetoPlan,
    sweep: &Path,
    records: Option<&Path>,
    count_span_m: f64,
) -> Vec<PointFigures> {
    let mut rows: Vec<PointFigures> = plan
        .points
        .iter()
        .map(|p| {
            let dir = sweep.join(&p.id);
            let change = p
                .set
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let mut f = PointFigures {
                id: p.id.clone(),
                knob: p.knob.clone(),
                change,
                status: "not started".into(),
                profile: None,
                t_end_s: f64::NAN,
                t_stable_s: None,
                final_change: None,
                bare_length_h: f64::NAN,
                end_s_over_sd: f64::NAN,
                grains_on_roof: f64::NAN,
                wall_per_sim_s: None,
                dem_share: None,
                diff_ref: None,
            };
            let done = dir.join("run").join("done").exists();
            if !done {
                if let Some(rec) = records.and_then(|r| read_record(&r.join("points").join(&p.id)))
                {
                    return PointFigures {
                        knob: f.knob,
                        change: f.change,
                        ..rec
                    };
                }
            }
            if dir.join("run").join("failed").exists() {
                f.status = "failed (run/failed)".into();
                return f;
            }
            let (pdir, status) = if done {
                (dir.join("profile"), "finished")
            } else {
                (dir.join("profile-partial"), "running")
            };
            let (Ok(m), Ok(prof)) = (read_json(&pdir.join("metrics.json")), Profile::read(&pdir))
            else {
                return f;
            };
            let num = |v: &serde_json::Value| v.as_f64();
            f.status = status.into();
            f.t_end_s = m["evolution_times_s"]
                .as_array()
                .and_then(|a| a.last())
                .and_then(num)
                .unwrap_or(f64::NAN);
            f.t_stable_s = num(&m["stable"]["t_stable_s"]);
            f.final_change = num(&m["stable"]["final_change"]);
            f.end_s_over_sd =
                m["end_s_m"].as_f64().unwrap_or(f64::NAN) / m["s_d_m"].as_f64().unwrap_or(f64::NAN);
            f.bare_length_h = bare_length_h(&prof);
            if let Ok(ls) = crate::scene::Scene::load(dir.join("scene.toml")) {
                let l = ls.scene.dem.coarse_grain_factor;
                let parcels = last_on_roof(&dir.join("run").join("diagnostics.csv"))
                    .filter(|_| status == "finished")
                    .unwrap_or(m["n_resting"].as_f64().unwrap_or(f64::NAN));
                f.grains_on_roof = parcels * l * l * l * count_span_m / ls.scene.geometry.span_m;
            }
            if status == "finished" {
                let rows = crate::diagnostics::cost::read(&dir.join("run"));
                if let Some((w, d)) = crate::diagnostics::cost::per_simulated_second(&rows) {
                    f.wall_per_sim_s = Some(w);
                    f.dem_share = Some(d);
                }
            }
            f.profile = Some(prof);
            f
        })
        .collect();
    let reference = rows
        .iter()
        .find(|r| r.id == plan.spec.reference)
        .and_then(|r| r.profile.clone());
    if let Some(r) = reference {
        for row in &mut rows {
            row.diff_ref = row.profile.as_ref().and_then(|p| p.difference(&r));
        }
    }
    rows
}

/// The figures of a finished point kept beside its profile (figures.json).
fn figures_json(r: &PointFigures) -> serde_json::Value {
    serde_json::json!({
        "id": r.id,
        "t_end_s": r.t_end_s,
        "t_stable_s": r.t_stable_s,
        "final_change": r.final_change,
        "bare_length_h": r.bare_length_h,
        "end_s_over_sd": r.end_s_over_sd,
        "grains_on_roof": r.grains_on_roof,
        "wall_per_sim_s": r.wall_per_sim_s,
        "dem_share": r.dem_share,
    })
}

/// A point read back from its record folder; `None` if there is none or it is damaged.
fn read_record(dir: &Path) -> Option<PointFigures> {
    let j = read_json(&dir.join("figures.json")).ok()?;
    let prof = Profile::read(dir).ok()?;
    let num = |k: &str| j[k].as_f64();
    Some(PointFigures {
        id: j["id"].as_str()?.to_string(),
        knob: String::new(),
        change: String::new(),
        status: "finished (recorded)".into(),
        profile: Some(prof),
        t_end_s: num("t_end_s")?,
        t_stable_s: num("t_stable_s"),
        final_change: num("final_change"),
        bare_length_h: num("bare_length_h").unwrap_or(f64::NAN),
        end_s_over_sd: num("end_s_over_sd").unwrap_or(f64::NAN),
        grains_on_roof: num("grains_on_roof").unwrap_or(f64::NAN),
        wall_per_sim_s: num("wall_per_sim_s"),
        dem_share: num("dem_share"),
        diff_ref: None,
    })
}

/// Keep each point that finished in this sweep as a record under `out/points/<id>/`.
fn write_records(sweep: &Path, rows: &[PointFigures], out: &Path) -> Result<(), String> {
    for r in rows.iter().filter(|r| r.status == "finished") {
        let dst = out.join("points").join(&r.id);
        std::fs::create_dir_all(&dst).map_err(|e| format!("{}: {e}", dst.display()))?;
        for f in ["profile.csv", "metrics.json"] {
            let src = sweep.join(&r.id).join("profile").join(f);
            std::fs::copy(&src, dst.join(f)).map_err(|e| format!("{}: {e}", src.display()))?;
        }
        let fj = dst.join("figures.json");
        let text = serde_json::to_string_pretty(&figures_json(r)).map_err(|e| e.to_string())?;
        std::fs::write(&fj, text + "\n").map_err(|e| format!("{}: {e}", fj.display()))?;
    }
    Ok(())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// The markdown table and the reading aids.
pub fn markdown(plan: &ParetoPlan, rows: &[PointFigures], title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(
        s,
        "Sweep {} on `{}`; reference point `{}`. Written by `snowdrift-pareto compare`.\n",
        plan.file.display(),
        plan.spec.base_scene,
        plan.spec.reference
    );
    let _ = writeln!(
        s,
        "| point | change | status | t end (s) | stable from (s) | change over the last 0.2 s | \
         windward bare (H) | end s/S_d | peak s/S_d at x/H | grains on roof | wall s per sim s (DEM) | \
         L2 / largest bin vs ref |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let peak = r.profile.as_ref().map_or("-".into(), |p| {
            format!("{:.3} at {:.2}", p.peak_s_over_sd, p.peak_x_over_h)
        });
        let cost = match (r.wall_per_sim_s, r.dem_share) {
            (Some(w), Some(d)) => format!("{w:.0} ({:.0} %)", 100.0 * d),
            _ => "-".into(),
        };
        let diff = r
            .diff_ref
            .map_or("-".into(), |(l2, mx)| format!("{l2:.3} / {mx:.3}"));
        let eroded = if r.end_s_over_sd < 1.0 {
            " (eroded)"
        } else {
            ""
        };
        let num = |v: f64, d: usize| {
            if v.is_finite() {
                format!("{v:.d$}")
            } else {
                "-".into()
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {}{eroded} | {peak} | {} | {cost} | {diff} |",
            r.id,
            if r.change.is_empty() { "-" } else { &r.change },
            r.status,
            num(r.t_end_s, 2),
            opt(r.t_stable_s, 3),
            opt(r.final_change, 3),
            num(r.bare_length_h, 2),
            num(r.end_s_over_sd, 3),
            num(r.grains_on_roof, 0),
        );
    }
    // A running point's profile is not yet a realisation of the final drift.
    let noise: Vec<&PointFigures> = rows
        .iter()
        .filter(|r| seed_only(r) && r.status.starts_with("finished"))
        .collect();
    for n in noise {
        if let Some((l2, mx)) = n.diff_ref {
            let _ = writeln!(
                s,
                "\nThe realisation scatter: `{}` (another bed seed) differs from the reference by L2 \
                 {l2:.3} and {mx:.3} in its largest bin; a reading that differs by no more than that \
                 is within the noise of one realisation.",
                n.id
            );
        }
    }
    s.push_str(&pairwise(rows));
    let runs: Vec<super::realisations::Run> = rows
        .iter()
        .filter(|r| r.status.starts_with("finished"))
        .filter_map(|r| {
            Some(super::realisations::Run {
                id: &r.id,
                change: &r.change,
                profile: r.profile.as_ref()?,
            })
        })
        .collect();
    s.push_str(&super::realisations::section(&runs));
    let _ = writeln!(
        s,
        "\nBare: leading bins with s/S_d < {BARE_S_OVER_SD}. End s/S_d: the last bins before the \
         step (below 1: eroded below the initial depth). Grains on roof: resting parcels x l^3, \
         scaled to the criteria's slab. Cost: run/cost.tsv of the coupled stage.\n\n\
         ![final profiles](profiles.png)"
    );
    if cost_points(rows).len() >= 2 {
        let _ = writeln!(
            s,
            "\nCost against accuracy over the whole drift: each finished point's wall time per \
             simulated second against its L2 difference from the reference, the realisation \
             scatter dashed (the points ran beside other work: their costs carry the machine's \
             load).\n\n![cost against difference](cost-accuracy.png)"
        );
    }
    s
}

/// A point that differs from the reference only by its bed seed: its difference is the
/// reference's realisation scatter. (A seed of another setting, `change` naming more keys,
/// differs by both; the pairwise table sets it against its own setting.)
fn seed_only(r: &PointFigures) -> bool {
    is_noise(&r.knob) && !r.change.contains(", ")
}

/// (id, L2 from the reference, wall s per simulated second) of the finished points with both.
fn cost_points(rows: &[PointFigures]) -> Vec<(&str, f64, f64)> {
    rows.iter()
        .filter(|r| r.status.starts_with("finished"))
        .filter_map(|r| Some((r.id.as_str(), r.diff_ref?.0, r.wall_per_sim_s?)))
        .collect()
}

/// The Pareto chart of a study over its whole drift: cost against the difference from the
/// reference, one marker per point, the largest realisation scatter as a dashed line.
fn cost_chart(rows: &[PointFigures], title: &str, stem: &Path) -> Result<Vec<PathBuf>, String> {
    let pts = cost_points(rows);
    if pts.len() < 2 {
        return Ok(vec![]);
    }
    let mut chart = LineChart::new(
        &format!("{title}: cost against difference from the reference"),
        "L2 of s/S_d against the reference",
        "coupled run wall s per simulated s",
    );
    chart.legend = LegendCorner::UpperRight;
    let y_max = pts.iter().map(|p| p.2).fold(0.0, f64::max);
    for (k, (id, l2, w)) in pts.iter().enumerate() {
        chart
            .series
            .push(Series::new(id, vec![*l2], vec![*w], SeriesKind::Points).with_colour(k));
    }
    let scatter = rows
        .iter()
        .filter(|r| seed_only(r))
        .filter_map(|r| r.diff_ref.map(|d| d.0))
        .fold(f64::NAN, f64::max);
    if scatter.is_finite() {
        chart.series.push(
            Series::new(
                "realisation scatter",
                vec![scatter, scatter],
                vec![0.0, 1.1 * y_max],
                SeriesKind::Dashed,
            )
            // The reference's colour: the scatter is its own.
            .with_colour(0),
        );
    }
    let w = write_line_chart(&chart, stem).map_err(|e| e.to_string())?;
    Ok(vec![w.svg, w.png])
}

/// The L2 and largest-bin difference of s/S_d between every two points with a profile, so that
/// a reading can be set against two realisations of another setting, not only against the
/// reference (issue 27: the new step against each of two old-step bed seeds, beside the two
/// seeds against each other). Empty with fewer than three such points.
pub fn pairwise(rows: &[PointFigures]) -> String {
    let with: Vec<(&str, &Profile)> = rows
        .iter()
        .filter_map(|r| r.profile.as_ref().map(|p| (r.id.as_str(), p)))
        .collect();
    if with.len() < 3 {
        return String::new();
    }
    let mut s = String::from(
        "\nDifferences between every two points, L2 / largest bin of s/S_d (row against column):\n\n| |",
    );
    for (id, _) in &with {
        let _ = write!(s, " {id} |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(with.len()));
    s.push('\n');
    for (a, pa) in &with {
        let _ = write!(s, "| {a} |");
        for (b, pb) in &with {
            let cell = if a == b {
                "-".to_string()
            } else {
                pa.difference(pb)
                    .map_or("-".into(), |(l2, mx)| format!("{l2:.3} / {mx:.3}"))
            };
            let _ = write!(s, " {cell} |");
        }
        s.push('\n');
    }
    s
}

/// Write report.md, summary.csv and profiles.svg/png into `out`, and the record of each point
/// that finished in `sweep` into `out/points/`.
pub fn write(
    plan: &ParetoPlan,
    sweep: &Path,
    rows: &[PointFigures],
    title: &str,
    out: &Path,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    write_records(sweep, rows, out)?;
    let md = out.join("report.md");
    std::fs::write(&md, markdown(plan, rows, title))
        .map_err(|e| format!("{}: {e}", md.display()))?;
    let o = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    let csv = crate::report::csv_text(
        &[],
        &[
            "point",
            "status",
            "t_end_s",
            "t_stable_s",
            "final_change",
            "bare_length_h",
            "end_s_over_sd",
            "peak_s_over_sd",
            "peak_x_over_h",
            "grains_on_roof",
            "wall_per_sim_s",
            "dem_share",
            "l2_vs_ref",
            "max_bin_vs_ref",
        ],
        rows.iter().map(|r| {
            let (pk, px) = r.profile.as_ref().map_or((f64::NAN, f64::NAN), |p| {
                (p.peak_s_over_sd, p.peak_x_over_h)
            });
            vec![
                r.id.clone(),
                r.status.clone(),
                format!("{:.4}", r.t_end_s),
                o(r.t_stable_s),
                o(r.final_change),
                format!("{:.4}", r.bare_length_h),
                format!("{:.4}", r.end_s_over_sd),
                format!("{pk:.4}"),
                format!("{px:.4}"),
                format!("{:.0}", r.grains_on_roof),
                o(r.wall_per_sim_s),
                o(r.dem_share),
                o(r.diff_ref.map(|d| d.0)),
                o(r.diff_ref.map(|d| d.1)),
            ]
        }),
    );
    let c = out.join("summary.csv");
    std::fs::write(&c, csv).map_err(|e| format!("{}: {e}", c.display()))?;
    let mut chart = LineChart::new(
        &format!("{title}: s/S_d at the end of each run"),
        "x/H",
        "s/S_d",
    );
    chart.legend = LegendCorner::UpperLeft;
    for r in rows {
        if let Some(p) = &r.profile {
            let kind = if is_noise(&r.knob) {
                SeriesKind::Dashed
            } else {
                SeriesKind::Line
            };
            let label = format!(
                "{} (t = {:.2} s{})",
                r.id,
                r.t_end_s,
                if r.status == "running" {
                    ", running"
                } else {
                    ""
                }
            );
            chart.series.push(Series::new(
                &label,
                p.x_over_h.clone(),
                p.s_over_sd.clone(),
                kind,
            ));
        }
    }
    let mut files = vec![md, c];
    if !chart.series.is_empty() {
        let w = write_line_chart(&chart, &out.join("profiles")).map_err(|e| e.to_string())?;
        files.push(w.svg);
        files.push(w.png);
    }
    files.extend(cost_chart(rows, title, &out.join("cost-accuracy"))?);
    Ok(files)
}
