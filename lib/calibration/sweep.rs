//! The Eq. (34) sweep (Sect. 3.5.2): a plan file naming a base scene and a grid of inlet speeds,
//! inflow rates and input modes, each point a short coupled run. The point scenes are the base
//! scene with [inlet] reference_speed_m_s and [couple] input_mode, inflow_rate_per_s,
//! end_time_s and checkpoint_interval_s set (and, in mode 3, [settle] initial_depth_m = 0,
//! which the scene rules require of an inflow-only run); every other key is the base's.
//!
//! Plan file (`pipelines/calibrate/*.toml`):
//! ```toml
//! [sweep]
//! base_scene = "pipelines/quick.toml"
//! inlet_speeds_m_s = [12.0, 18.0, 24.0]
//! inflow_rates_per_s = [2000.0, 8000.0]
//! input_modes = [2, 3]
//! end_time_s = 0.03
//! checkpoint_interval_s = 0.01
//! target_rate_per_s = 5000.0
//! target_run = "m3-v12-n2000"   # optional: whose mean KE the compensated speed keeps
//! window_fraction = 0.5         # optional
//! ```

use crate::scene::{Scene, SceneError};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// A bad plan file (of a calibration or a pareto sweep): the file, the key (with its table),
/// the value and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanError {
    pub file: PathBuf,
    pub key: String,
    pub value: String,
    pub allowed: String,
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.allowed)
        } else {
            write!(
                f,
                "{}: {} = {}: {}",
                self.file.display(),
                self.key,
                self.value,
                self.allowed
            )
        }
    }
}

impl std::error::Error for PlanError {}

impl PlanError {
    fn whole_file(file: &Path, allowed: String) -> Self {
        PlanError {
            file: file.to_path_buf(),
            key: String::new(),
            value: String::new(),
            allowed,
        }
    }

    /// The text of a plan file.
    pub fn read_plan(path: &Path) -> Result<String, PlanError> {
        std::fs::read_to_string(path)
            .map_err(|e| Self::whole_file(path, format!("cannot read sweep plan: {e}")))
    }

    /// Plan text as TOML into `T`; a syntax or schema error gives its line, in the plan's words
    /// (keys, not fields), and `layout`: what the plan is made of.
    pub fn parse_plan<T: serde::de::DeserializeOwned>(
        text: &str,
        file: &Path,
        layout: &str,
    ) -> Result<T, PlanError> {
        toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| format!("line {}: ", text[..s.start].matches('\n').count() + 1))
                .unwrap_or_default();
            let msg = e
                .message()
                .replace("unknown field", "unknown key")
                .replace("missing field", "missing required key");
            Self::whole_file(file, format!("{line}{msg} ({layout})"))
        })
    }
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    sweep: SweepSpec,
}

/// The `[sweep]` table.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Scene every point derives from, relative to the working directory.
    pub base_scene: String,
    /// Inlet reference speeds v_b, m/s.
    pub inlet_speeds_m_s: Vec<f64>,
    /// Particle inflow rates n_tC, 1/s.
    pub inflow_rates_per_s: Vec<f64>,
    /// Input modes of Fig. 3 with inflow: 2 (bed plus inflow) and/or 3 (inflow only).
    pub input_modes: Vec<u8>,
    /// Simulated time of each run after its air-only spin-up, s.
    pub end_time_s: f64,
    /// Restart checkpoint interval of each run, s: an interrupted run loses at most this much.
    pub checkpoint_interval_s: f64,
    /// Inflow rate for which the compensated inlet speed is computed, 1/s.
    pub target_rate_per_s: f64,
    /// Point whose mean particle energy the compensated speed keeps (default: the stage's, the
    /// run with the lowest inflow rate).
    #[serde(default)]
    pub target_run: Option<String>,
    /// Share of each run (at its end) over which the mean particle energy is averaged.
    #[serde(default)]
    pub window_fraction: Option<f64>,
}

/// One point of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanPoint {
    /// `m<mode>-v<speed>-n<rate>`, e.g. `m2-v18-n2000`: a directory and Make target name.
    pub id: String,
    pub input_mode: u8,
    pub inlet_speed_m_s: f64,
    pub inflow_rate_per_s: f64,
}

/// A checked plan: its file, the base scene's path and text, and the points.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    pub file: PathBuf,
    pub spec: SweepSpec,
    pub base_path: PathBuf,
    pub base_text: String,
    pub points: Vec<PlanPoint>,
}

/// Shortest decimal form of a number, for names (`16`, `12.5`, `2000`).
fn short(x: f64) -> String {
    format!("{x}")
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|x| short(*x)).collect::<Vec<_>>().join(", ")
    )
}

impl SweepPlan {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PlanError> {
        let path = path.as_ref();
        let text = PlanError::read_plan(path)?;
        Self::parse(&text, path)
    }

    /// Parse and check plan text; `file` names it in messages. The base scene is read from disk.
    pub fn parse(text: &str, file: &Path) -> Result<Self, PlanError> {
        let err = |key: &str, value: String, allowed: String| PlanError {
            file: file.to_path_buf(),
            key: if key.is_empty() {
                String::new()
            } else {
                format!("[sweep] {key}")
            },
            value,
            allowed,
        };
        let plan: PlanFile = PlanError::parse_plan(text, file, "the plan is one [sweep] table")?;
        let s = plan.sweep;
        let grid = |key: &str, v: &[f64], unit: &str| -> Result<(), PlanError> {
            if v.is_empty() {
                return Err(err(
                    key,
                    "[]".into(),
                    format!("give at least one value [{unit}]"),
                ));
            }
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(err(
                    key,
                    list(v),
                    format!("every value must be finite and > 0 [{unit}]; {x} is not"),
                ));
            }
            let mut sorted = v.to_vec();
            sorted.sort_by(f64::total_cmp);
            if sorted.windows(2).any(|w| w[0] == w[1]) {
                return Err(err(key, list(v), "values must be distinct".into()));
            }
            Ok(())
        };
        grid("inlet_speeds_m_s", &s.inlet_speeds_m_s, "m/s")?;
        grid("inflow_rates_per_s", &s.inflow_rates_per_s, "1/s")?;
        if s.inflow_rates_per_s.len() < 2 {
            return Err(err(
                "inflow_rates_per_s",
                list(&s.inflow_rates_per_s),
                "give at least 2 rates: the exponent of n_tC in Eq. (34) is not identifiable \
                 from one"
                    .into(),
            ));
        }
        let modes = format!("{:?}", s.input_modes);
        if s.input_modes.is_empty() {
            return Err(err(
                "input_modes",
                modes,
                "give 2 (bed plus inflow), 3 (inflow only) or both".into(),
            ));
        }
        if let Some(m) = s.input_modes.iter().find(|m| !(**m == 2 || **m == 3)) {
            return Err(err(
                "input_modes",
                modes,
                format!(
                    "allowed modes are 2 (bed plus inflow) and 3 (inflow only); {m} is not \
                     (mode 1 has no inflow, so no n_tC for Eq. 34)"
                ),
            ));
        }
        if s.input_modes.len() == 2 && s.input_modes[0] == s.input_modes[1] {
            return Err(err("input_modes", modes, "modes must be distinct".into()));
        }
        let positive = |key: &str, v: f64, unit: &str| -> Result<(), PlanError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(err(
                    key,
                    short(v),
                    format!("must be finite and > 0 [{unit}]"),
                ))
            }
        };
        positive("end_time_s", s.end_time_s, "s")?;
        positive("checkpoint_interval_s", s.checkpoint_interval_s, "s")?;
        if s.checkpoint_interval_s > s.end_time_s {
            return Err(err(
                "checkpoint_interval_s",
                short(s.checkpoint_interval_s),
                format!(
                    "must be <= end_time_s = {} s, or an interrupted run restarts from zero",
                    short(s.end_time_s)
                ),
            ));
        }
        positive("target_rate_per_s", s.target_rate_per_s, "1/s")?;
        if let Some(w) = s.window_fraction {
            if !(w > 0.0 && w <= 1.0) {
                return Err(err(
                    "window_fraction",
                    short(w),
                    "must lie in (0, 1]".into(),
                ));
            }
        }
        let mut points = Vec::new();
        for &m in &s.input_modes {
            for &v in &s.inlet_speeds_m_s {
                for &n in &s.inflow_rates_per_s {
                    points.push(PlanPoint {
                        id: format!("m{m}-v{}-n{}", short(v), short(n)),
                        input_mode: m,
                        inlet_speed_m_s: v,
                        inflow_rate_per_s: n,
                    });
                }
            }
        }
        if let Some(r) = &s.target_run {
            if !points.iter().any(|p| &p.id == r) {
                return Err(err(
                    "target_run",
                    format!("{r:?}"),
                    format!(
                        "must name a point of the grid: {}",
                        points
                            .iter()
                            .map(|p| p.id.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        let base_path = PathBuf::from(&s.base_scene);
        let base = Scene::load(&base_path).map_err(|e| {
            err(
                "base_scene",
                format!("{:?}", s.base_scene),
                format!("must be a valid scene file: {e}"),
            )
        })?;
        let plan = SweepPlan {
            file: file.to_path_buf(),
            base_path,
            base_text: base.text,
            points,
            spec: s,
        };
        // Every point scene must pass the scene rules (e.g. the inlet speed's range).
        for p in &plan.points {
            let text = plan.point_scene(p)?;
            Scene::parse(&text, Path::new(&format!("<point {}>", p.id))).map_err(|e| {
                // Name the plan key behind the scene key that was refused, when there is one.
                let (key, value) = match &e {
                    SceneError::Range { key, .. } => match key.as_str() {
                        "inlet.reference_speed_m_s" => {
                            ("inlet_speeds_m_s", list(&plan.spec.inlet_speeds_m_s))
                        }
                        "couple.inflow_rate_per_s" => {
                            ("inflow_rates_per_s", list(&plan.spec.inflow_rates_per_s))
                        }
                        "couple.end_time_s" => ("end_time_s", short(plan.spec.end_time_s)),
                        "couple.checkpoint_interval_s" => (
                            "checkpoint_interval_s",
                            short(plan.spec.checkpoint_interval_s),
                        ),
                        _ => ("", String::new()),
                    },
                    _ => ("", String::new()),
                };
                err(
                    key,
                    value,
                    format!("point {} does not make a valid scene: {e}", p.id),
                )
            })?;
        }
        Ok(plan)
    }

    /// The scene text of one point: the base scene with the point's keys set.
    pub fn point_scene(&self, p: &PlanPoint) -> Result<String, PlanError> {
        let mut doc: toml::Table = toml::from_str(&self.base_text).map_err(|e| PlanError {
            file: self.file.clone(),
            key: "[sweep] base_scene".into(),
            value: format!("{:?}", self.spec.base_scene),
            allowed: format!("must be TOML: {e}"),
        })?;
        let mut set = |table: &str, key: &str, v: toml::Value| {
            doc.entry(table)
                .or_insert_with(|| toml::Value::Table(Default::default()))
                .as_table_mut()
                .map(|t| t.insert(key.to_string(), v))
                .is_some()
        };
        let ok = set("inlet", "reference_speed_m_s", p.inlet_speed_m_s.into())
            && set("couple", "input_mode", i64::from(p.input_mode).into())
            && set("couple", "inflow_rate_per_s", p.inflow_rate_per_s.into())
            && set("couple", "end_time_s", self.spec.end_time_s.into())
            && set(
                "couple",
                "checkpoint_interval_s",
                self.spec.checkpoint_interval_s.into(),
            )
            && (p.input_mode != 3 || set("settle", "initial_depth_m", 0.0.into()));
        if !ok {
            return Err(PlanError {
                file: self.file.clone(),
                key: "[sweep] base_scene".into(),
                value: format!("{:?}", self.spec.base_scene),
                allowed: "its [inlet], [couple] and [settle] must be tables".into(),
            });
        }
        let body = toml::to_string(&doc).map_err(|e| PlanError {
            file: self.file.clone(),
            key: String::new(),
            value: String::new(),
            allowed: format!("point {}: {e}", p.id),
        })?;
        Ok(format!(
            "# Sweep point {} of {} (written by snowdrift-calibrate sweep): the base scene {}\n\
             # with v_b = {} m/s, input mode {}, n_tC = {} /s, end time {} s.\n\n{body}",
            p.id,
            self.file.display(),
            self.base_path.display(),
            short(p.inlet_speed_m_s),
            p.input_mode,
            short(p.inflow_rate_per_s),
            short(self.spec.end_time_s),
        ))
    }

    /// The Make fragment: the point list, the target rate and the target run.
    pub fn points_mk(&self) -> String {
        let ids = |mode: u8| {
            self.points
                .iter()
                .filter(|p| p.input_mode == mode)
                .map(|p| p.id.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        };
        let mut s = format!(
            "# Written by snowdrift-calibrate sweep from {}; do not edit.\n\
             CAL_BASE := {}\n\
             CAL_POINTS_M2 := {}\n\
             CAL_POINTS_M3 := {}\n\
             CAL_POINTS := $(CAL_POINTS_M2) $(CAL_POINTS_M3)\n\
             CAL_TARGET_RATE := {}\n",
            self.file.display(),
            self.base_path.display(),
            ids(2),
            ids(3),
            short(self.spec.target_rate_per_s)
        );
        let mut flags = String::new();
        let mut window = String::new();
        if let Some(r) = &self.spec.target_run {
            flags.push_str(&format!(" --target-run {r}"));
        }
        if let Some(w) = self.spec.window_fraction {
            window = format!(" --window-fraction {}", short(w));
            flags.push_str(&window);
        }
        s.push_str(&format!("CAL_FIT_FLAGS :={flags}\n"));
        s.push_str(&format!("CAL_WINDOW_FLAG :={window}\n"));
        s
    }

    /// Write `<out>/points.mk`, `<out>/base/scene.toml` (the base scene as it is: the shared
    /// settled bed of mode 2) and `<out>/<id>/scene.toml` per point. A file whose content is
    /// unchanged is left alone, so that Make sees nothing new and a sweep resumes.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, String> {
        let mut written = Vec::new();
        let mut put = |path: PathBuf, text: &str| -> Result<(), String> {
            if crate::textfile::write_if_changed(&path, text)? {
                written.push(path);
            }
            Ok(())
        };
        put(out.join("base").join("scene.toml"), &self.base_text)?;
        for p in &self.points {
            let text = self.point_scene(p).map_err(|e| e.to_string())?;
            put(out.join(&p.id).join("scene.toml"), &text)?;
        }
        put(out.join("points.mk"), &self.points_mk())?;
        Ok(written)
    }
}
