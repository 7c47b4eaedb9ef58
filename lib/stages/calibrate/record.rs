//! A sweep run's record: what the fit reads of one finished run (`RunSummary`), kept in git
//! (`<records>/<run>.json`), so that a sweep of many hours survives the loss of its run folders:
//! a new machine runs only the points without a record, and the fit reads the others from
//! theirs. The record holds the run's own scene (as text) and hash, its time, counts and mean
//! particle energy, the averaging window that energy was taken over, the build that wrote it and
//! when. It is refused for a fit with another window or another building.

use super::bad;
use super::runs::RunSummary;
use crate::cli::StageError;
use crate::pareto::compare::read_json;
use crate::scene::{LoadedScene, Scene};
use serde_json::json;
use std::path::{Path, PathBuf};

/// `<records>/<name>.json`.
pub fn record_path(records: &Path, name: &str) -> PathBuf {
    records.join(format!("{name}.json"))
}

/// Write the record of `r`, read with `window_fraction`, into `records`.
pub fn save(r: &RunSummary, window_fraction: f64, records: &Path) -> Result<PathBuf, StageError> {
    let scene_toml = toml::to_string(&r.scene)
        .map_err(|e| StageError::bad_input(format!("{}: {e}", r.file.display())))?;
    let j = json!({
        "name": r.name,
        "source": r.file.display().to_string(),
        "producer": crate::checkpoint::producer(),
        "written": crate::checkpoint::iso8601_now(),
        "scene_hash": r.scene_hash,
        "scene_toml": scene_toml,
        "window_fraction": window_fraction,
        "input_mode": r.input_mode,
        "inlet_speed_m_s": r.inlet_speed_m_s,
        "inflow_rate_per_s": r.inflow_rate_per_s,
        "t_run_s": r.t_run_s,
        "n0": r.n0,
        "n_c": r.n_c,
        "n_c_sd": r.n_c_sd,
        "mean_ke_j": r.mean_ke_j,
    });
    std::fs::create_dir_all(records).map_err(|e| bad(records, e))?;
    let p = record_path(records, &r.name);
    let text = serde_json::to_string_pretty(&j).map_err(|e| bad(&p, e))? + "\n";
    std::fs::write(&p, text).map_err(|e| bad(&p, e))?;
    Ok(p)
}

/// Read the record of the run `name` from `records`, for a fit of `base` with
/// `window_fraction`.
pub fn load(
    records: &Path,
    name: &str,
    base: &LoadedScene,
    window_fraction: f64,
) -> Result<RunSummary, StageError> {
    let p = record_path(records, name);
    let j = read_json(&p).map_err(StageError::bad_input)?;
    let num = |k: &str| -> Result<f64, StageError> {
        j.get(k)
            .and_then(|v| v.as_f64())
            .ok_or_else(|| bad(&p, format!("key {k}: missing or not a number")))
    };
    let text = |k: &str| -> Result<String, StageError> {
        j.get(k)
            .and_then(|v| v.as_str())
            .map(str::to_string)
            .ok_or_else(|| bad(&p, format!("key {k}: missing or not text")))
    };
    let w = num("window_fraction")?;
    if w != window_fraction {
        return Err(bad(
            &p,
            format!(
                "window_fraction = {w}: its mean energy was averaged over another share of the \
                 run than this fit's {window_fraction}; run the point again"
            ),
        ));
    }
    let scene = Scene::parse(&text("scene_toml")?, &p)
        .map_err(|e| bad(&p, format!("scene_toml is not a valid scene: {e}")))?;
    if scene.geometry != base.scene.geometry {
        return Err(bad(
            &p,
            format!(
                "a run of another building than scene {}; a sweep must share the roof",
                base.path.display()
            ),
        ));
    }
    let mode = num("input_mode")? as u8;
    Ok(RunSummary {
        name: text("name")?,
        file: p.clone(),
        scene_hash: text("scene_hash")?,
        input_mode: mode,
        inlet_speed_m_s: num("inlet_speed_m_s")?,
        inflow_rate_per_s: num("inflow_rate_per_s")?,
        t_run_s: num("t_run_s")?,
        n0: j.get("n0").and_then(|v| v.as_f64()),
        n_c: num("n_c")?,
        n_c_sd: num("n_c_sd")?,
        mean_ke_j: num("mean_ke_j")?,
        scene,
    })
}
