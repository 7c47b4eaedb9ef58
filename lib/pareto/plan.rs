//! The sweep plan of `make pareto`: a base scene, keys set on every point (the sweep's own base
//! point), and one-at-a-time points that each change one knob from the base. One point is the
//! reference (the finest run) that every other is judged against.
//!
//! Plan file (`pipelines/pareto/*.toml`):
//! ```toml
//! [sweep]
//! base_scene = "pipelines/quick.toml"
//! reference = "fine"
//!
//! [base]                      # scene keys as "table.key" = value, set on every point
//! "geometry.span_m" = 0.02
//!
//! [[point]]
//! id = "base"
//! knob = "base"
//!
//! [[point]]
//! id = "cg2"
//! knob = "coarse grain l"
//! set = { "dem.coarse_grain_factor" = 2.0, "couple.dem_steps_per_cfd_step" = 25 }
//! ```
//! The point named `base` must exist and set nothing: the others are one knob away from it.

use crate::calibration::rebase::{first_difference, tables_read_by};
pub use crate::calibration::sweep::PlanError;
use crate::checkpoint::Stage;
use crate::scene::Scene;
use crate::textfile::write_if_changed;
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    sweep: SweepSpec,
    #[serde(default)]
    base: toml::Table,
    point: Vec<PointSpec>,
}

/// The `[sweep]` table.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Scene every point derives from, relative to the working directory.
    pub base_scene: String,
    /// Id of the point every error is measured against (the finest run).
    pub reference: String,
}

/// One `[[point]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Directory and Make target name: letters, digits, '.', '-', '_'.
    pub id: String,
    /// The knob this point turns, for the table and the chart (e.g. "coarse grain l").
    pub knob: String,
    /// Scene keys ("table.key" = value) changed from the sweep's base.
    #[serde(default)]
    pub set: toml::Table,
}

/// A checked plan with the scene text of each point.
#[derive(Clone, Debug)]
pub struct ParetoPlan {
    pub file: PathBuf,
    pub spec: SweepSpec,
    pub base_path: PathBuf,
    pub points: Vec<PointSpec>,
    /// Scene text per point, in `points` order.
    pub scenes: Vec<String>,
    /// Per point: true when its settled bed is the base point's (equal in every table the settle
    /// stage reads), so the sweep relabels the base bed instead of settling again.
    pub shares_base_bed: Vec<bool>,
}

/// Set "table.key" in a scene document.
fn set_key(doc: &mut toml::Table, dotted: &str, v: &toml::Value) -> Result<(), String> {
    let (table, key) = dotted
        .split_once('.')
        .filter(|(t, k)| !t.is_empty() && !k.is_empty() && !k.contains('.'))
        .ok_or_else(|| {
            "keys are written \"table.key\" (e.g. \"dem.coarse_grain_factor\")".to_string()
        })?;
    let t = doc
        .entry(table)
        .or_insert_with(|| toml::Value::Table(Default::default()))
        .as_table_mut()
        .ok_or_else(|| format!("[{table}] of the base scene is not a table"))?;
    t.insert(key.to_string(), v.clone());
    Ok(())
}

impl ParetoPlan {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PlanError> {
        let path = path.as_ref();
        let text = PlanError::read_plan(path)?;
        Self::parse(&text, path)
    }

    /// Parse and check plan text; `file` names it in messages. The base scene is read from disk.
    pub fn parse(text: &str, file: &Path) -> Result<Self, PlanError> {
        let err = |key: &str, value: String, allowed: String| PlanError {
            file: file.to_path_buf(),
            key: key.into(),
            value,
            allowed,
        };
        let plan: PlanFile = PlanError::parse_plan(
            text,
            file,
            "the plan is a [sweep] table, a [base] table and [[point]] tables",
        )?;
        let mut seen = std::collections::BTreeSet::new();
        for p in &plan.point {
            let ok = !p.id.is_empty()
                && p.id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'));
            if !ok {
                return Err(err(
                    "point.id",
                    format!("{:?}", p.id),
                    "must be non-empty and use only letters, digits, '.', '-', '_' (it names a \
                     directory and a Make target)"
                        .into(),
                ));
            }
            if !seen.insert(p.id.clone()) {
                return Err(err(
                    "point.id",
                    format!("{:?}", p.id),
                    "ids must be distinct".into(),
                ));
            }
        }
        let ids = || {
            plan.point
                .iter()
                .map(|p| p.id.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        match plan.point.iter().find(|p| p.id == "base") {
            None => {
                return Err(err(
                    "point.id",
                    "(none is \"base\")".into(),
                    "one point must be \"base\": the others are one knob away from it".into(),
                ))
            }
            Some(b) if !b.set.is_empty() => {
                return Err(err(
                    "point.set",
                    format!("{} key(s) on \"base\"", b.set.len()),
                    "the base point sets nothing; put shared keys in [base]".into(),
                ))
            }
            _ => {}
        }
        if !plan.point.iter().any(|p| p.id == plan.sweep.reference) {
            return Err(err(
                "sweep.reference",
                format!("{:?}", plan.sweep.reference),
                format!("must name a point: {}", ids()),
            ));
        }
        let base_path = PathBuf::from(&plan.sweep.base_scene);
        let base = Scene::load(&base_path).map_err(|e| {
            err(
                "sweep.base_scene",
                format!("{:?}", plan.sweep.base_scene),
                format!("must be a valid scene file: {e}"),
            )
        })?;
        let mut doc: toml::Table = toml::from_str(&base.text).map_err(|e| {
            err(
                "sweep.base_scene",
                format!("{:?}", plan.sweep.base_scene),
                format!("must be TOML: {e}"),
            )
        })?;
        for (k, v) in &plan.base {
            set_key(&mut doc, k, v).map_err(|m| err(&format!("base.\"{k}\""), v.to_string(), m))?;
        }
        let mut scenes = Vec::new();
        let mut parsed = Vec::new();
        for p in &plan.point {
            let mut d = doc.clone();
            for (k, v) in &p.set {
                set_key(&mut d, k, v)
                    .map_err(|m| err(&format!("point {} set.\"{k}\"", p.id), v.to_string(), m))?;
            }
            let body = toml::to_string(&d)
                .map_err(|e| err("", String::new(), format!("point {}: {e}", p.id)))?;
            let changed = if p.set.is_empty() {
                "nothing (the sweep's base point)".to_string()
            } else {
                p.set
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let text = format!(
                "# Pareto sweep point {} of {} (written by snowdrift-pareto sweep): the base scene {}\n\
                 # with the plan's [base] keys; knob \"{}\": {changed}.\n\n{body}",
                p.id,
                file.display(),
                base_path.display(),
                p.knob
            );
            let s = Scene::parse(&text, Path::new(&format!("<point {}>", p.id))).map_err(|e| {
                err(
                    &format!("point {}", p.id),
                    changed.clone(),
                    format!("does not make a valid scene: {e}"),
                )
            })?;
            scenes.push(text);
            parsed.push(s);
        }
        let bi = plan.point.iter().position(|p| p.id == "base").unwrap_or(0);
        let settle_tables = tables_read_by(Stage::Settle).unwrap_or(&[]);
        let shares_base_bed = parsed
            .iter()
            .enumerate()
            .map(|(i, s)| i != bi && first_difference(&parsed[bi], s, settle_tables).is_none())
            .collect();
        Ok(ParetoPlan {
            file: file.to_path_buf(),
            spec: plan.sweep,
            base_path,
            points: plan.point,
            scenes,
            shares_base_bed,
        })
    }

    /// The Make fragment: the point lists (own bed / base's bed relabelled) and the reference.
    pub fn points_mk(&self) -> String {
        let pick = |shared: bool| {
            self.points
                .iter()
                .zip(&self.shares_base_bed)
                .filter(|(_, s)| **s == shared)
                .map(|(p, _)| p.id.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!(
            "# Written by snowdrift-pareto sweep from {}; do not edit.\n\
             PARETO_POINTS := {}\n\
             PARETO_OWN_BED := {}\n\
             PARETO_SHARED_BED := {}\n\
             PARETO_REF := {}\n",
            self.file.display(),
            self.points
                .iter()
                .map(|p| p.id.as_str())
                .collect::<Vec<_>>()
                .join(" "),
            pick(false),
            pick(true),
            self.spec.reference
        )
    }

    /// Write `<out>/points.mk` and `<out>/<id>/scene.toml` per point. A file whose content is
    /// unchanged is left alone, so that Make sees nothing new and an interrupted sweep resumes.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, String> {
        let mut written = Vec::new();
        for (p, text) in self.points.iter().zip(&self.scenes) {
            if write_if_changed(&out.join(&p.id).join("scene.toml"), text)? {
                written.push(out.join(&p.id).join("scene.toml"));
            }
        }
        if write_if_changed(&out.join("points.mk"), &self.points_mk())? {
            written.push(out.join("points.mk"));
        }
        Ok(written)
    }
}
