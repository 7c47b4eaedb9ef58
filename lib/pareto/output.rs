//! The sweep's report: per point its cost and its errors against the reference, the Pareto
//! front, written as pareto.csv, pareto.md and the chart (pareto.svg, pareto.png).

use super::accuracy::{Accuracy, Profile};
use super::chart::{write_pareto_chart, ChartPoint};
use super::front::pareto_front;
use super::plan::ParetoPlan;
use super::timing::{read_log, total};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Stages that make up a point's cost (the profile is post-processing and left out).
pub const COST_STAGES: [&str; 5] = ["mesh", "settle", "rebase", "flow0", "couple"];

/// One row of the report.
#[derive(Clone, Debug)]
pub struct PointResult {
    pub id: String,
    pub knob: String,
    pub change: String,
    /// Wall and CPU time of a standalone run of the point [s]: its own stages, plus the base's
    /// settle stage when its bed is the base's relabelled.
    pub wall_s: f64,
    pub cpu_s: f64,
    /// Wall time of the coupled stage alone [s].
    pub couple_wall_s: f64,
    pub accuracy: Option<Accuracy>,
    pub peak_x_over_h: f64,
    pub peak_s_over_sd: f64,
    /// On the front of wall time against L2 error.
    pub on_front: bool,
    /// On the front of CPU time against L2 error (less disturbed by the other jobs).
    pub on_cpu_front: bool,
    pub reference: bool,
    /// "ok", or why the point has no result.
    pub status: String,
}

/// Collect every point of `plan` from the sweep folder `sweep`.
pub fn collect(plan: &ParetoPlan, sweep: &Path) -> Result<Vec<PointResult>, String> {
    let base_log = read_log(&sweep.join("base").join("timing.tsv"))?;
    let base_settle = total(&base_log, &["settle"]);
    let reference = Profile::read(&sweep.join(&plan.spec.reference).join("profile"))
        .map_err(|e| format!("reference point {}: {e}", plan.spec.reference))?;
    let mut rows = Vec::new();
    for (i, p) in plan.points.iter().enumerate() {
        let dir = sweep.join(&p.id);
        let log = read_log(&dir.join("timing.tsv"))?;
        let (mut wall, mut cpu) = total(&log, &COST_STAGES);
        if plan.shares_base_bed[i] {
            wall += base_settle.0;
            cpu += base_settle.1;
        }
        let couple_wall = total(&log, &["couple"]).0;
        let failed = dir.join("run").join("failed");
        let (status, prof) = if failed.exists() {
            let msg = std::fs::read_to_string(&failed).unwrap_or_default();
            let last = msg
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("");
            (format!("failed: {last}"), None)
        } else {
            match Profile::read(&dir.join("profile")) {
                Ok(pr) => ("ok".to_string(), Some(pr)),
                Err(e) => (format!("no profile: {e}"), None),
            }
        };
        let accuracy = match &prof {
            Some(pr) => Some(
                pr.against(&reference)
                    .map_err(|e| format!("point {}: {e}", p.id))?,
            ),
            None => None,
        };
        let change = if p.set.is_empty() {
            "-".to_string()
        } else {
            p.set
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join("; ")
        };
        rows.push(PointResult {
            id: p.id.clone(),
            knob: p.knob.clone(),
            change,
            wall_s: wall,
            cpu_s: cpu,
            couple_wall_s: couple_wall,
            accuracy,
            peak_x_over_h: prof.as_ref().map_or(f64::NAN, |p| p.peak_x_over_h),
            peak_s_over_sd: prof.as_ref().map_or(f64::NAN, |p| p.peak_s_over_sd),
            on_front: false,
            on_cpu_front: false,
            reference: p.id == plan.spec.reference,
            status,
        });
    }
    // A noise point is not a setting one could choose: it stays off the front.
    let pairs = |cost: fn(&PointResult) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| {
                if is_noise(&r.knob) {
                    (f64::NAN, f64::NAN)
                } else {
                    (cost(r), r.accuracy.map_or(f64::NAN, |a| a.l2_s_over_sd))
                }
            })
            .collect()
    };
    let wall = pareto_front(&pairs(|r| r.wall_s));
    let cpu = pareto_front(&pairs(|r| r.cpu_s));
    for ((r, w), c) in rows.iter_mut().zip(wall).zip(cpu) {
        r.on_front = w;
        r.on_cpu_front = c;
    }
    Ok(rows)
}

/// Points whose knob starts with "noise" repeat the base with another random bed: their error
/// is the run-to-run noise of the measure, drawn as a line on the chart, not a point to choose.
pub fn is_noise(knob: &str) -> bool {
    knob.starts_with("noise")
}

/// The largest L2 error of the noise points, if any finished.
pub fn noise_floor(rows: &[PointResult]) -> Option<f64> {
    rows.iter()
        .filter(|r| is_noise(&r.knob))
        .filter_map(|r| r.accuracy.map(|a| a.l2_s_over_sd))
        .fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else {
        String::new()
    }
}

pub fn csv(rows: &[PointResult]) -> String {
    crate::report::csv_text(
        &[],
        &[
            "id",
            "knob",
            "change",
            "wall_s",
            "cpu_s",
            "couple_wall_s",
            "l2_s_over_sd",
            "peak_x_error_h",
            "peak_height_error_sd",
            "peak_x_over_h",
            "peak_s_over_sd",
            "on_front",
            "on_cpu_front",
            "reference",
            "status",
        ],
        rows.iter().map(|r| {
            let a = r.accuracy;
            vec![
                r.id.clone(),
                r.knob.clone(),
                r.change.clone(),
                format!("{:.1}", r.wall_s),
                format!("{:.1}", r.cpu_s),
                format!("{:.1}", r.couple_wall_s),
                num(a.map_or(f64::NAN, |a| a.l2_s_over_sd)),
                num(a.map_or(f64::NAN, |a| a.peak_x_error_h)),
                num(a.map_or(f64::NAN, |a| a.peak_height_error_sd)),
                num(r.peak_x_over_h),
                num(r.peak_s_over_sd),
                r.on_front.to_string(),
                r.on_cpu_front.to_string(),
                r.reference.to_string(),
                r.status.clone(),
            ]
        }),
    )
}

pub fn markdown(plan: &ParetoPlan, rows: &[PointResult], notes: &str) -> String {
    let mut s = format!(
        "# Speed against accuracy: the Pareto sweep\n\n\
         Plan `{}` on the base scene `{}`; reference (finest) run `{}`. One knob at a time from \
         the point `base`. Cost = wall time of the point's mesh, settle (or the base's settle \
         when its bed is the base's relabelled), no-snow air and coupled stages on the shared \
         2-core machine; CPU time beside it. Errors of the last snapshot's depth profile against \
         the reference's: L2 of s/S_d over the common x/H bins, |peak x/H - ref| and \
         |peak s/S_d - ref|.\n\n\
         | point | knob | change | wall s | CPU s | couple wall s | L2 s/S_d | peak x err [H] | peak s err [S_d] | peak x/H | peak s/S_d | front (wall) | front (CPU) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        plan.file.display(),
        plan.base_path.display(),
        plan.spec.reference
    );
    let f3 = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            "-".into()
        }
    };
    for r in rows {
        let a = r.accuracy;
        let _ = writeln!(
            s,
            "| {}{} | {} | {} | {:.0} | {:.0} | {:.0} | {} | {} | {} | {} | {} | {} | {} |",
            r.id,
            if r.reference { " (reference)" } else { "" },
            r.knob,
            r.change,
            r.wall_s,
            r.cpu_s,
            r.couple_wall_s,
            a.map_or("-".into(), |a| f3(a.l2_s_over_sd)),
            a.map_or("-".into(), |a| f3(a.peak_x_error_h)),
            a.map_or("-".into(), |a| f3(a.peak_height_error_sd)),
            f3(r.peak_x_over_h),
            f3(r.peak_s_over_sd),
            if r.on_front {
                "**yes**"
            } else if r.status != "ok" {
                r.status.as_str()
            } else {
                ""
            },
            if r.on_cpu_front { "**yes**" } else { "" }
        );
    }
    type Cost = fn(&PointResult) -> f64;
    type On = fn(&PointResult) -> bool;
    let fronts: [(&str, Cost, On, &str); 2] = [
        ("wall time", |r| r.wall_s, |r| r.on_front, "pareto.png"),
        (
            "CPU time",
            |r| r.cpu_s,
            |r| r.on_cpu_front,
            "pareto-cpu.png",
        ),
    ];
    for (what, cost, on, png) in fronts {
        let mut front: Vec<&PointResult> = rows.iter().filter(|r| on(r)).collect();
        front.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
        let _ = writeln!(
            s,
            "\nPareto front of {what} against L2 error, cheapest first: {}.\n\n![{what} against L2 error]({png})\n",
            front
                .iter()
                .map(|r| format!(
                    "`{}` ({:.0} s, L2 {})",
                    r.id,
                    cost(r),
                    r.accuracy.map_or("-".into(), |a| f3(a.l2_s_over_sd))
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if let Some(n) = noise_floor(rows) {
        let _ = writeln!(
            s,
            "Run-to-run noise (the base with another random bed): L2 {n:.3} S_d. A point whose \
             error is below this is as accurate as the measure can tell.\n"
        );
    }
    s.push_str(notes);
    s
}

/// Write pareto.csv, pareto.md and the charts pareto.{svg,png} (wall time) and
/// pareto-cpu.{svg,png} (CPU time) into `out`.
pub fn write_report(
    plan: &ParetoPlan,
    rows: &[PointResult],
    notes: &str,
    out: &Path,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let c = out.join("pareto.csv");
    std::fs::write(&c, csv(rows)).map_err(|e| format!("{}: {e}", c.display()))?;
    let m = out.join("pareto.md");
    std::fs::write(&m, markdown(plan, rows, notes)).map_err(|e| format!("{}: {e}", m.display()))?;
    let mut files = vec![c, m];
    for (cpu, stem, what) in [
        (false, "pareto", "wall time"),
        (true, "pareto-cpu", "CPU time"),
    ] {
        let pts: Vec<ChartPoint> = rows
            .iter()
            .filter(|r| !is_noise(&r.knob))
            .map(|r| ChartPoint {
                label: r.id.clone(),
                knob: r.knob.clone(),
                wall_s: if cpu { r.cpu_s } else { r.wall_s },
                l2: r.accuracy.map_or(f64::NAN, |a| a.l2_s_over_sd),
                on_front: if cpu { r.on_cpu_front } else { r.on_front },
                reference: r.reference,
            })
            .collect();
        let w = write_pareto_chart(
            &pts,
            &format!(
                "Speed against accuracy: {what} vs depth-profile L2 error (Pareto front in red)"
            ),
            &format!("{what} of the point's stages [s] (log)"),
            noise_floor(rows),
            &out.join(stem),
        )
        .map_err(|e| e.to_string())?;
        files.push(w.svg);
        files.push(w.png);
    }
    Ok(files)
}
