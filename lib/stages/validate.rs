//! The validation stage (`snowdrift-validate`): the criteria of `make validate` (issue 6, docs/design.md
//! §4 rung 4) applied to the outputs of the profile stage and the run's diagnostics, and the
//! report (validation/report.md) with the pictures and the verification ladder.
//!
//! It reads only files other stages wrote (profile/metrics.json, profile.csv, fluid.json and the
//! pictures; run/diagnostics.csv), so any of them can be produced by another program.

use super::staging::Staging;
use crate::cli::StageError;
use crate::profile::recirculation::Recirculation;
use crate::scene::Scene;
use crate::validation::criteria::Criteria;
use crate::validation::judge::{judge, BalanceRow, Evidence, RoofProfile, Verdict};
use crate::validation::ladder;
use crate::validation::report::{failures, render, RunFacts};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug)]
pub struct ValidateOptions {
    pub scene: PathBuf,
    pub criteria: PathBuf,
    /// The coupled run's directory (diagnostics.csv).
    pub run: PathBuf,
    /// The profile stage's output directory.
    pub profile: PathBuf,
    /// Ladder records (default out/ladder).
    pub ladder: PathBuf,
    /// Markdown files appended to the report (e.g. the air-model comparison).
    pub appendices: Vec<PathBuf>,
    /// Where report.md and its pictures go.
    pub output: PathBuf,
    pub quiet: bool,
}

fn bad(path: &Path, what: impl std::fmt::Display) -> StageError {
    StageError::bad_input(format!("{}: {what}", path.display()))
}

fn read(path: &Path) -> Result<String, StageError> {
    std::fs::read_to_string(path).map_err(|e| bad(path, format!("cannot read: {e}")))
}

/// The parts of metrics.json the criteria use.
#[derive(Deserialize)]
struct Metrics {
    end_bins: usize,
    /// Optional, so that another program's metrics.json without it still reads: only the
    /// trend's bin is named by it.
    #[serde(default)]
    x_over_h: Vec<f64>,
    evolution_times_s: Vec<f64>,
    evolution_s_over_smax: Vec<Vec<f64>>,
}

fn metrics(dir: &Path) -> Result<Metrics, StageError> {
    let p = dir.join("metrics.json");
    serde_json::from_str(&read(&p)?)
        .map_err(|e| bad(&p, format!("not a profile metrics file: {e}")))
}

/// A CSV with a header line (after `#` comments): the named columns as numbers.
fn csv_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>, StageError> {
    crate::report::csv_columns(&read(path)?, names).map_err(|e| bad(path, e))
}

fn balance(run: &Path) -> Result<(Vec<BalanceRow>, f64), StageError> {
    let p = run.join("diagnostics.csv");
    let c = csv_columns(
        &p,
        &[
            "time",
            "particles_on_roof",
            "particles_airborne",
            "particles_removed",
            "particles_inserted",
            "momentum_imbalance_rel",
        ],
    )?;
    let rows = (0..c[0].len())
        .map(|j| BalanceRow {
            time_s: c[0][j],
            on_roof: c[1][j],
            airborne: c[2][j],
            removed: c[3][j],
            inserted: c[4][j],
        })
        .collect();
    // A NaN imbalance must fail the check, so it counts as infinite.
    let worst = c[5]
        .iter()
        .map(|v| if v.is_nan() { f64::INFINITY } else { v.abs() })
        .fold(0.0, f64::max);
    Ok((rows, worst))
}

fn flow(dir: &Path) -> Result<Option<(Recirculation, Recirculation)>, StageError> {
    let p = dir.join("fluid.json");
    if !p.exists() {
        return Ok(None);
    }
    #[derive(Deserialize)]
    struct Fluid {
        recirculation_with_snow: Recirculation,
        recirculation_without_snow: Recirculation,
    }
    let f: Fluid = serde_json::from_str(&read(&p)?).map_err(|e| bad(&p, e))?;
    Ok(Some((
        f.recirculation_without_snow,
        f.recirculation_with_snow,
    )))
}

/// The evidence of a finished run, from the profile and run directories.
pub fn gather(
    profile: &Path,
    run: &Path,
    grains_per_particle: f64,
) -> Result<Evidence, StageError> {
    let m = metrics(profile)?;
    let prof = csv_columns(&profile.join("profile.csv"), &["x_over_h", "s_over_sd"])?;
    let (rows, worst) = balance(run)?;
    let fl = flow(profile)?;
    Ok(Evidence {
        x_over_h: prof[0].clone(),
        s_over_sd: prof[1].clone(),
        end_bins: m.end_bins,
        evolution_times_s: m.evolution_times_s,
        evolution_s_over_smax: m.evolution_s_over_smax,
        balance: rows,
        max_momentum_imbalance: worst,
        grains_per_particle,
        flow_without_snow: fl.as_ref().map(|f| f.0.clone()),
        flow_with_snow: fl.map(|f| f.1),
        further_roofs: further_roofs(profile)?,
    })
}

/// The final profile of every further snow roof the profile stage wrote (roof-1/, roof-2/, ...).
fn further_roofs(profile: &Path) -> Result<Vec<RoofProfile>, StageError> {
    let mut out = Vec::new();
    for roof in 1.. {
        let p = profile.join(format!("roof-{roof}/profile.csv"));
        if !p.exists() {
            break;
        }
        let c = csv_columns(&p, &["x_over_h", "s_over_sd"])?;
        out.push(RoofProfile {
            roof,
            x_over_h: c[0].clone(),
            s_over_sd: c[1].clone(),
        });
    }
    Ok(out)
}

/// The criteria file for `scene`: parsed, checked, and naming only roofs the scene has.
pub fn criteria_for(scene: &Scene, path: &Path) -> Result<Criteria, StageError> {
    let c = Criteria::load(path)?;
    c.check_roofs(path, scene.geometry.snow_surfaces().len())?;
    Ok(c)
}

/// Whether the run's last snapshots are stable by the criteria (for the run-on loop).
pub fn is_stable(criteria: &Criteria, profile: &Path) -> Result<(bool, String), StageError> {
    stable_in(criteria, &metrics(profile)?, profile)
}

fn stable_in(
    criteria: &Criteria,
    m: &Metrics,
    profile: &Path,
) -> Result<(bool, String), StageError> {
    let s = &criteria.stable_state;
    let st =
        crate::profile::detect_stable(&m.evolution_times_s, &m.evolution_s_over_smax, s.rule())
            .map_err(|e| bad(&profile.join("metrics.json"), e))?;
    let t = m.evolution_times_s.last().copied().unwrap_or(0.0);
    let text = match st.final_change {
        Some(_) => {
            let (judged, other) = st.describe(4);
            let floor = st
                .snapshot_noise_floor
                .map_or("n/a".into(), |v| format!("{v:.4}"));
            let why = st
                .why_not(Some(&m.x_over_h), 4)
                .map_or(String::new(), |w| format!("; {w}"));
            format!(
                "t = {t:.4} s: {judged} (tolerance {}); beside it: {other}, snapshot to snapshot {floor}{why}",
                s.tolerance
            )
        }
        None => format!(
            "t = {t:.4} s: no verdict yet: the snapshots do not cover the {} s the {} measure needs, or a window holds none",
            st.measure.span_needed_s(s.window_s),
            st.measure.name()
        ),
    };
    Ok((st.stable_at_end, text))
}

/// Pictures of the profile stage copied beside the report, with their captions.
const PICTURES: [(&str, &str); 6] = [
    (
        "profile.png",
        "Depth profile s/S_d against x/H with the ASCE 7 and EN 1991-1-3 shapes (cf. Fig. 9)",
    ),
    (
        "evolution.png",
        "s/s_max against x/H over time (cf. Fig. 8)",
    ),
    (
        "stable.png",
        "s/s_max of the last snapshots and, dashed, the two window means compared by the stable-state test",
    ),
    (
        "convergence.png",
        "Stable-state test against time: change of the window means and from snapshot to snapshot",
    ),
    ("u-nosnow.png", "u/U0 without snow (cf. Fig. 13)"),
    (
        "u-snow.png",
        "u/U0 with snow at the last snapshot (cf. Fig. 13)",
    ),
];

/// profile/roofs.csv as a Markdown section: one row per snow-covered roof, its comments above.
fn roofs_table(csv: &str) -> String {
    let mut notes = vec![];
    let mut rows = vec![];
    for l in csv.lines().filter(|l| !l.trim().is_empty()) {
        match l.strip_prefix('#') {
            Some(c) => notes.push(c.trim().to_string()),
            None => rows.push(l.split(',').map(str::trim).collect::<Vec<_>>()),
        }
    }
    let mut s = String::from("## Every snow-covered roof (profile/roofs.csv)\n\n");
    for n in notes {
        s.push_str(&format!("{n}.\n"));
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        s.push_str(&format!("| {} |\n", r.join(" | ")));
        if i == 0 {
            s.push_str(&format!("|{}\n", "---|".repeat(r.len())));
        }
    }
    s
}

/// Judge the run and write the report; Ok(verdicts) even when criteria fail (the caller decides
/// the exit code), Err only for missing or unreadable inputs.
pub fn run(o: &ValidateOptions) -> Result<Vec<Verdict>, StageError> {
    let scene = Scene::load(&o.scene)?;
    let criteria = criteria_for(&scene.scene, &o.criteria)?;
    let span = scene.scene.geometry.span_m;
    let cg = super::dem_setup::coarse_grain(&scene.scene).grains_per_parcel()
        * criteria.particles_on_roof.span_m.unwrap_or(span)
        / span;
    let evidence = gather(&o.profile, &o.run, cg)?;
    let verdicts = judge(&criteria, &evidence);
    let (rungs, problems) = ladder::read_all(&o.ladder);
    let staging = Staging::new(&o.output, "validate")?;
    let mut files = Vec::new();
    let mut images = Vec::new();
    for (name, caption) in PICTURES {
        let src = o.profile.join(name);
        if src.exists() {
            let dst = staging.path().join(name);
            std::fs::copy(&src, &dst).map_err(|e| bad(&dst, e))?;
            files.push(dst);
            images.push((name.to_string(), caption.to_string()));
        }
    }
    // A building of several snow-covered roofs: each further roof's profile, and the table of
    // every roof (profile/roofs.csv) as an appendix.
    let roofs_csv = o.profile.join("roofs.csv");
    let roofs = if roofs_csv.exists() {
        read(&roofs_csv)?
    } else {
        String::new()
    };
    let n_roofs = roofs
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .count()
        .saturating_sub(1);
    for k in 1..n_roofs {
        let src = o.profile.join(format!("roof-{k}/profile.png"));
        if src.exists() {
            let name = format!("roof-{k}-profile.png");
            let dst = staging.path().join(&name);
            std::fs::copy(&src, &dst).map_err(|e| bad(&dst, e))?;
            files.push(dst);
            images.push((
                name,
                format!("Depth profile of snow-covered roof {k} (profile/roof-{k}/) with its code shapes"),
            ));
        }
    }
    let mut appendices = o
        .appendices
        .iter()
        .map(|p| read(p))
        .collect::<Result<Vec<_>, _>>()?;
    if n_roofs > 1 {
        appendices.insert(0, roofs_table(&roofs));
    }
    let facts = RunFacts {
        scene_name: scene.scene.scene.name.clone(),
        scene_description: scene.scene.scene.description.clone(),
        scene_file: o.scene.display().to_string(),
        scene_hash: scene.hash(),
        criteria_file: o.criteria.display().to_string(),
        criteria_source: criteria.source.clone(),
        producer: crate::checkpoint::producer(),
        created: crate::checkpoint::iso8601_now(),
        simulated_s: evidence.balance.last().map_or(0.0, |r| r.time_s),
        cfd_steps: evidence.balance.len().saturating_sub(1),
        snapshots: evidence.evolution_times_s.len(),
        images,
        appendices,
    };
    let flow = evidence
        .flow_without_snow
        .as_ref()
        .zip(evidence.flow_with_snow.as_ref());
    let text = render(&facts, &verdicts, flow, &rungs, &problems);
    let md = staging.path().join("report.md");
    std::fs::write(&md, text).map_err(|e| bad(&md, e))?;
    files.push(md);
    let json = staging.path().join("criteria.json");
    let body = serde_json::to_string_pretty(&verdicts).map_err(|e| bad(&json, e))?;
    std::fs::write(&json, body).map_err(|e| bad(&json, e))?;
    files.push(json);
    staging.publish(&files)?;
    if !o.quiet {
        for v in &verdicts {
            println!(
                "({}) {:<4} {}: {}",
                v.id,
                v.status.label(),
                v.title,
                v.measured
            );
        }
        println!("wrote {}", o.output.join("report.md").display());
    }
    Ok(verdicts)
}

/// The failure message for the exit code, or None when every required criterion holds.
pub fn failure_message(v: &[Verdict]) -> Option<String> {
    let f = failures(v);
    (!f.is_empty()).then(|| {
        format!(
            "validation failed: {}",
            f.iter()
                .map(|v| format!("({}) {}", v.id, v.title))
                .collect::<Vec<_>>()
                .join("; ")
        )
    })
}

/// What the run-on loop of `make validate` does next (issue 6 (3): from the scene's end time on
/// until stable, within the criteria's cap).
#[derive(Clone, Debug, PartialEq)]
pub enum Next {
    /// Run the coupled stage on to this simulated time, s.
    RunUntil(f64),
    /// Stop: the reason (stable, or the cap reached).
    Done(String),
}

/// No profile yet: run to the scene's end time. Else stop when stable or at the cap, otherwise
/// extend by `extend_s` (not beyond the cap).
pub fn next_step(scene: &Scene, criteria: &Criteria, profile: &Path) -> Result<Next, StageError> {
    let s = &criteria.stable_state;
    let end = scene.couple.end_time_s;
    if !profile.join("metrics.json").exists() {
        return Ok(Next::RunUntil(end));
    }
    let m = metrics(profile)?;
    let (stable, text) = stable_in(criteria, &m, profile)?;
    let t = m.evolution_times_s.last().copied().unwrap_or(0.0);
    // Snapshots land on whole CFD steps, so the last one may fall a fraction of a step short of
    // the requested time: 1e-6 s is far below any CFD step.
    let slack = 1e-6;
    Ok(if t + slack < end {
        Next::RunUntil(end)
    } else if stable {
        Next::Done(format!("stable: {text}"))
    } else if t + slack >= s.cap_time_s {
        Next::Done(format!(
            "cap of {} s reached without a stable state: {text}",
            s.cap_time_s
        ))
    } else {
        // On a 1 ns grid, so that 1.2 + 0.2 reads 1.4 in the loop's log, not 1.4000000000000001.
        Next::RunUntil(((t + s.extend_s).min(s.cap_time_s) * 1e9).round() / 1e9)
    })
}
