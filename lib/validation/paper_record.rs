//! A paper case's record: what the paper report read of one case's chain, kept in git beside the
//! report (`<report>/cases/<name>.json`), so that the report can be re-made when the chain's
//! folder is gone. The chains take hours to days and live in `out/`, which a new machine does
//! not have; the cohesion study keeps its points the same way (`pareto::compare`).
//!
//! A record holds the final s/s_max profile, the end and stable times, the grains on the roof at
//! the start and the end (per 0.011 m slab), the mean particle kinetic energy, the L2 and
//! largest-bin difference from Case 1 when it was measured, the scene's hash, the build that
//! wrote it and where its figures came from. A record is refused when its scene has changed
//! since (another hash): the case must be run again.

use super::paper::CaseResult;
use crate::pareto::compare::read_json;
use crate::scene::Scene;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// A case read back from its record.
#[derive(Clone, Debug)]
pub struct Recorded {
    pub case: CaseResult,
    /// The L2 and largest-bin difference of s/s_max from Case 1 as measured when written. A
    /// record with no profile (an empty `case.x_over_h`) carries only this, for the
    /// realisation scatter.
    pub vs_case1: Option<(f64, f64)>,
    /// Where the figures came from, when and by which build: for the report.
    pub provenance: String,
    /// The build that wrote the record (`snowdrift 0.1.0 (<commit>)`) and when.
    pub producer: String,
    pub written: String,
}

/// `<report>/cases/<scene file stem>.json`.
pub fn path(report: &Path, scene_path: &Path) -> PathBuf {
    let stem = scene_path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    report.join("cases").join(format!("{stem}.json"))
}

fn scene_hash(scene_path: &Path) -> Result<String, String> {
    Scene::load(scene_path)
        .map(|s| s.hash())
        .map_err(|e| e.to_string())
}

fn floats(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| json!(x)).collect())
}

/// Write the record of `c` (read from `source`) for the scene at `scene_path`.
pub fn save(
    c: &CaseResult,
    vs_case1: Option<(f64, f64)>,
    scene_path: &Path,
    source: &str,
    report: &Path,
) -> Result<PathBuf, String> {
    let j = json!({
        "name": c.name,
        "scene": scene_path.display().to_string(),
        "scene_hash": scene_hash(scene_path)?,
        "producer": crate::checkpoint::producer(),
        "written": crate::checkpoint::iso8601_now(),
        "source": source,
        "t_end_s": c.t_end_s,
        "t_stable_s": c.t_stable_s,
        "x_over_h": floats(&c.x_over_h),
        "s_over_smax": floats(&c.s_over_smax),
        "n0_per_0.011m": c.n0,
        "n_c_per_0.011m": c.n_c,
        "mean_ke_j": c.mean_ke_j,
        "coupled_wall_s": c.coupled_wall_s,
        "l2_vs_case1": vs_case1.map(|d| d.0),
        "max_bin_vs_case1": vs_case1.map(|d| d.1),
    });
    let p = path(report, scene_path);
    if let Some(d) = p.parent() {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    let text = serde_json::to_string_pretty(&j).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(p)
}

/// Read the record of the scene at `scene_path` from `report`, refusing one made with another
/// scene.
pub fn load(scene_path: &Path, report: &Path) -> Result<Recorded, String> {
    let p = path(report, scene_path);
    if !p.exists() {
        return Err(format!("no record {}", p.display()));
    }
    load_at(&p, scene_path)
}

/// Read the record file `p`, wherever it is kept (a report's earlier realisation of a case,
/// `realisations`), against the scene its `scene` key names.
pub fn load_file(p: &Path) -> Result<Recorded, String> {
    let j = read_json(p)?;
    let scene = j
        .get("scene")
        .and_then(|v| v.as_str())
        .ok_or_else(|| format!("{}: no key scene (the case's scene file)", p.display()))?;
    load_at(p, Path::new(scene))
}

fn load_at(p: &Path, scene_path: &Path) -> Result<Recorded, String> {
    let j = read_json(p)?;
    let field = |k: &str| {
        j.get(k)
            .ok_or_else(|| format!("{}: no key {k}", p.display()))
    };
    let num = |k: &str| -> Result<f64, String> {
        field(k)?
            .as_f64()
            .ok_or_else(|| format!("{}: {k} is not a number", p.display()))
    };
    let text = |k: &str| -> Result<String, String> {
        Ok(field(k)?.as_str().unwrap_or_default().to_string())
    };
    let list = |k: &str| -> Result<Vec<f64>, String> {
        field(k)?
            .as_array()
            .ok_or_else(|| format!("{}: {k} is not a list", p.display()))?
            .iter()
            .map(|v| {
                v.as_f64()
                    .ok_or_else(|| format!("{}: {k} holds {v}, not a number", p.display()))
            })
            .collect()
    };
    let recorded_hash = text("scene_hash")?;
    let now = scene_hash(scene_path)?;
    // A record recovered from a report holds the 16 hex digits the report printed.
    if recorded_hash.len() < 16 || !now.starts_with(&recorded_hash) {
        return Err(format!(
            "{}: made with scene hash {}, and {} now hashes to {}: the scene changed, run the \
             case again",
            p.display(),
            &recorded_hash[..recorded_hash.len().min(16)],
            scene_path.display(),
            &now[..now.len().min(16)]
        ));
    }
    let (x_over_h, s_over_smax) = (list("x_over_h")?, list("s_over_smax")?);
    if x_over_h.len() != s_over_smax.len() {
        return Err(format!(
            "{}: x_over_h has {} values and s_over_smax {}",
            p.display(),
            x_over_h.len(),
            s_over_smax.len()
        ));
    }
    let mut case = CaseResult::of_scene(scene_path)?;
    // A record with no profile carries only its difference from Case 1.
    let profiled = !x_over_h.is_empty();
    let needed = |k: &str| -> Result<f64, String> {
        if profiled {
            num(k)
        } else {
            Ok(field(k)?.as_f64().unwrap_or(f64::NAN))
        }
    };
    case.t_end_s = needed("t_end_s")?;
    case.t_stable_s = field("t_stable_s")?.as_f64();
    case.x_over_h = x_over_h;
    case.s_over_smax = s_over_smax;
    // Only Case 1's start count is used (n_tN); a recovered record may lack the others'.
    case.n0 = field("n0_per_0.011m")?.as_f64().unwrap_or(f64::NAN);
    case.n_c = needed("n_c_per_0.011m")?;
    case.mean_ke_j = field("mean_ke_j")?.as_f64().unwrap_or(f64::NAN);
    case.coupled_wall_s = j.get("coupled_wall_s").and_then(|v| v.as_f64());
    let vs_case1 = field("l2_vs_case1")?.as_f64().map(|l2| {
        (
            l2,
            field("max_bin_vs_case1")
                .ok()
                .and_then(|v| v.as_f64())
                .unwrap_or(f64::NAN),
        )
    });
    let provenance = format!(
        "{}: from its record {} (written {} by {}; source: {})",
        case.label,
        p.display(),
        text("written")?,
        text("producer")?,
        text("source")?
    );
    Ok(Recorded {
        case,
        vs_case1,
        provenance,
        producer: text("producer")?,
        written: text("written")?,
    })
}
