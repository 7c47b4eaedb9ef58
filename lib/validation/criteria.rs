//! The criteria file of a validation case (`pipelines/<scene>.criteria.toml`): what the paper says
//! the run must show (Sect. 4.3-4.7, Table 3), with the numbers that decide pass or fail.
//!
//! Kept out of the scene file on purpose: the scene is the physics (its hash guards every
//! checkpoint), the criteria are the judgement of a finished run, and changing a tolerance must not
//! invalidate hours of simulation.

use crate::profile::{StableMeasure, StableRule};
use crate::scene::SceneError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One criterion's switch: judged (a failure fails the validation) or reported only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Judgement {
    /// A failure makes `snowdrift-validate` exit non-zero.
    Required,
    /// Measured and shown, never failing (for scenes too small or too short to show the effect).
    Report,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Criteria {
    /// Where the expectations come from (printed at the head of the report).
    pub source: String,
    pub drift_rise: DriftRise,
    pub end_pit: EndPit,
    pub stable_state: StableCriterion,
    pub particles_on_roof: ParticlesOnRoof,
    pub flow: FlowCriterion,
    /// (1.k) The drift on a further snow-covered roof, `[[further_roof]]` (a building of
    /// blocks): none by default.
    #[serde(
        default,
        rename = "further_roof",
        skip_serializing_if = "Vec::is_empty"
    )]
    pub further_roofs: Vec<FurtherRoof>,
}

/// (1.k) On snow-covered roof `roof` (its index in the profile's roofs.csv, 1 the first after
/// the drift roof) s/S_d rises from the roof's windward edge and peaks in a window, x/H counted
/// from that edge with the scene's H, as in roofs.csv and profile/roof-<k>/.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FurtherRoof {
    pub roof: usize,
    pub judgement: Judgement,
    pub to_x_over_h: f64,
    pub peak_window_x_over_h: [f64; 2],
    /// As `drift_rise.reach_window_x_over_h`, on this roof.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach_window_x_over_h: Option<[f64; 2]>,
}

/// (1) s/S_d rises from the windward edge to about x/H = `to_x_over_h` (Sect. 4.4, Fig. 9).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriftRise {
    pub judgement: Judgement,
    /// The rise is measured as the least-squares slope of s/S_d over x/H in [0, to_x_over_h].
    pub to_x_over_h: f64,
    /// The profile's maximum must lie in this x/H window.
    pub peak_window_x_over_h: [f64; 2],
    /// Where the drift may begin: the x/H upwind of the peak where s/S_d last falls to 1
    /// (`profile::reach`) must lie in this window, e.g. inside a design code's drift (None: not
    /// judged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach_window_x_over_h: Option<[f64; 2]>,
}

/// (2) An eroded pit at the end of the lower roof (Sect. 4.3, Fig. 10): the mean depth over the
/// last bins before the step is below the peak by at least `min_depth_over_sd` S_d.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EndPit {
    pub judgement: Judgement,
    pub min_depth_over_sd: f64,
}

/// (3) A stable state (Sect. 3.5, principle 1): s/s_max changes by less than `tolerance` over
/// `window_s` of simulated time, by `measure`. The run is continued in steps of `extend_s` until
/// it is stable or reaches `cap_time_s`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StableCriterion {
    pub judgement: Judgement,
    pub tolerance: f64,
    pub window_s: f64,
    /// `window_mean` (default) or `snapshot` (`crate::profile::stable`).
    #[serde(default)]
    pub measure: StableMeasure,
    /// The paper's time to the stable state (Sect. 4.3: "basically stable after 1.0 s").
    pub paper_time_s: f64,
    pub extend_s: f64,
    pub cap_time_s: f64,
}

impl StableCriterion {
    pub fn rule(&self) -> StableRule {
        StableRule::new(self.tolerance, self.window_s, self.measure)
    }
}

/// (4) Particles left on the lower roof within `relative_tolerance` of `expected` (Table 3, n_C).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesOnRoof {
    pub judgement: Judgement,
    /// None: the scene has no published count; the measured one is reported.
    pub expected: Option<u64>,
    pub relative_tolerance: f64,
    /// Spanwise width of the slab `expected` counts [m] (the count scales with it). None: the
    /// scene's own span.
    #[serde(default)]
    pub span_m: Option<f64>,
}

/// (5) The flow over the lower roof with snow against the flow without it (Sect. 4.7): the step
/// vortex must be no stronger with snow, i.e. its strongest backflow |min u/U0| with snow may
/// exceed the one without by at most `strength_tolerance`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlowCriterion {
    pub judgement: Judgement,
    pub strength_tolerance: f64,
}

fn range(file: &Path, key: &str, value: f64, allowed: &str) -> SceneError {
    SceneError::Range {
        file: file.to_path_buf(),
        key: key.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

fn window(file: &Path, key: &str, [a, b]: [f64; 2]) -> Result<(), SceneError> {
    if a.is_finite() && b.is_finite() && a < b {
        return Ok(());
    }
    Err(SceneError::Range {
        file: file.to_path_buf(),
        key: key.into(),
        value: format!("[{a}, {b}]"),
        allowed: "two finite x/H values, the first below the second".into(),
    })
}

impl Criteria {
    /// The criteria judge roofs the scene has: every `[[further_roof]]` names one of its
    /// snow-covered roofs after the drift roof (`n_snow_roofs` of them in all).
    pub fn check_roofs(&self, file: &Path, n_snow_roofs: usize) -> Result<(), SceneError> {
        for (i, f) in self.further_roofs.iter().enumerate() {
            if f.roof >= n_snow_roofs {
                return Err(range(
                    file,
                    &format!("further_roof[{i}].roof"),
                    f.roof as f64,
                    &format!(
                        "must name a roof of the scene: it has {n_snow_roofs} snow-covered \
                         roof(s), numbered from 0 (the drift roof) as in profile/roofs.csv"
                    ),
                ));
            }
        }
        Ok(())
    }

    pub fn load(path: &Path) -> Result<Criteria, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Criteria::parse(&text, path)
    }

    pub fn parse(text: &str, file: &Path) -> Result<Criteria, SceneError> {
        let c: Criteria = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: file.to_path_buf(),
            message: crate::scene::describe_toml_error(text, &e),
        })?;
        c.check(file)?;
        Ok(c)
    }

    fn check(&self, file: &Path) -> Result<(), SceneError> {
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(range(file, key, v, "must be > 0"))
            }
        };
        let r = &self.drift_rise;
        positive("drift_rise.to_x_over_h", r.to_x_over_h)?;
        window(
            file,
            "drift_rise.peak_window_x_over_h",
            r.peak_window_x_over_h,
        )?;
        if let Some(w) = r.reach_window_x_over_h {
            window(file, "drift_rise.reach_window_x_over_h", w)?;
        }
        for (i, f) in self.further_roofs.iter().enumerate() {
            if f.roof == 0 {
                return Err(range(
                    file,
                    &format!("further_roof[{i}].roof"),
                    0.0,
                    "must be >= 1: roof 0 is the drift roof, which [drift_rise] judges",
                ));
            }
            if self.further_roofs[..i].iter().any(|g| g.roof == f.roof) {
                return Err(range(
                    file,
                    &format!("further_roof[{i}].roof"),
                    f.roof as f64,
                    "must name each roof once",
                ));
            }
            positive(&format!("further_roof[{i}].to_x_over_h"), f.to_x_over_h)?;
            window(
                file,
                &format!("further_roof[{i}].peak_window_x_over_h"),
                f.peak_window_x_over_h,
            )?;
            if let Some(w) = f.reach_window_x_over_h {
                window(file, &format!("further_roof[{i}].reach_window_x_over_h"), w)?;
            }
        }
        positive("end_pit.min_depth_over_sd", self.end_pit.min_depth_over_sd)?;
        let s = &self.stable_state;
        if !(s.tolerance > 0.0 && s.tolerance < 1.0) {
            return Err(range(
                file,
                "stable_state.tolerance",
                s.tolerance,
                "must be in (0, 1): a change of s/s_max",
            ));
        }
        positive("stable_state.window_s", s.window_s)?;
        positive("stable_state.paper_time_s", s.paper_time_s)?;
        positive("stable_state.extend_s", s.extend_s)?;
        positive("stable_state.cap_time_s", s.cap_time_s)?;
        let p = &self.particles_on_roof;
        if let Some(w) = p.span_m {
            positive("particles_on_roof.span_m", w)?;
        }
        if !(p.relative_tolerance > 0.0 && p.relative_tolerance < 1.0) {
            return Err(range(
                file,
                "particles_on_roof.relative_tolerance",
                p.relative_tolerance,
                "must be in (0, 1)",
            ));
        }
        if p.expected == Some(0) {
            return Err(range(
                file,
                "particles_on_roof.expected",
                0.0,
                "must be > 0, or left out when the scene has no published count",
            ));
        }
        let t = self.flow.strength_tolerance;
        if !(t.is_finite() && t >= 0.0) {
            return Err(range(file, "flow.strength_tolerance", t, "must be >= 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE1: &str = include_str!("../../pipelines/tsuchiya2002.criteria.toml");

    #[test]
    fn the_case1_file_parses() {
        let c = Criteria::parse(CASE1, Path::new("case1")).unwrap();
        assert_eq!(c.particles_on_roof.expected, Some(124_720));
        assert_eq!(c.stable_state.paper_time_s, 1.0);
    }

    #[test]
    fn bad_values_name_the_file_key_value_and_range() {
        let text = CASE1.replace("tolerance = 0.05", "tolerance = 1.5");
        let e = Criteria::parse(&text, Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("c.toml") && e.contains("stable_state.tolerance") && e.contains("1.5"),
            "{e}"
        );
        let text = CASE1.replace("judgement = \"required\"", "judgement = \"maybe\"");
        let e = Criteria::parse(&text, Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("maybe") || e.contains("unknown variant"), "{e}");
        let text = CASE1.replace("measure = \"window_mean\"", "measure = \"median\"");
        let e = Criteria::parse(&text, Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("c.toml") && e.contains("median") && e.contains("window_mean"),
            "{e}"
        );
        let text = CASE1.replace("[end_pit]", "[end_pit]\ndepth = 3");
        let e = Criteria::parse(&text, Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("depth"), "{e}");
    }
}
