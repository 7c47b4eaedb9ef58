//! Scene files: TOML with serde, unknown keys refused, every value range-checked.
//!
//! `Scene::load` returns the parsed scene together with its text and fingerprint, which every
//! checkpoint records so that a file written for another scene is refused by name.

pub mod building;
mod error;
mod materials;
pub mod reference;
mod scope;
mod types;
mod validate;

pub use error::SceneError;
pub use materials::{
    InteractionProps, MaterialLibrary, MaterialProps, BUILTIN as BUILTIN_MATERIALS,
};
pub use scope::{KeyDifference, Scope};
pub use types::*;

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Names accepted by the model slots: each family's registry table (`crate::registry`), so the
/// scene is refused before any stage starts by the same list the physics module dispatches on.
pub mod names {
    pub const TURBULENCE: &[&str] = crate::cfd::Turbulence::NAMES;
    pub const CONTACT: &[&str] = crate::dem::contact::NormalKind::NAMES;
    pub const COHESION: &[&str] = crate::dem::contact::CohesionKind::NAMES;
    pub const ROLLING: &[&str] = crate::dem::contact::RollingKind::NAMES;
    pub const COHESION_AREA: &[&str] = crate::dem::CohesionArea::NAMES;
    pub const DAMPING: &[&str] = &["implicit", "explicit"];
    pub const FRICTION_NORMAL_FORCE: &[&str] = crate::dem::FrictionNormalForce::NAMES;
    pub const DRAG: &[&str] = crate::coupling::DragModel::NAMES;
    pub const VOID_FRACTION: &[&str] = crate::coupling::VoidFractionModel::NAMES;
    pub const DISPERSION: &[&str] = crate::coupling::dispersion::DispersionModel::NAMES;
    pub const TURBULENCE_MODULATION: &[&str] = crate::cfd::TurbulenceModulation::NAMES;
}

/// A scene as read from disk.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    pub path: PathBuf,
    /// The file's text, stored verbatim in every checkpoint (`scene_toml`).
    pub text: String,
    pub scene: Scene,
}

impl LoadedScene {
    /// SHA-256 of the canonical serialisation of the parsed scene, so that comments and key order
    /// do not change it but any value does.
    pub fn hash(&self) -> String {
        self.scene.fingerprint()
    }
}

impl Scene {
    /// Read, parse and validate a scene file.
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedScene, SceneError> {
        let path = path.as_ref().to_path_buf();
        let text = std::fs::read_to_string(&path).map_err(|e| SceneError::Io {
            file: path.clone(),
            message: e.to_string(),
        })?;
        let mut scene = Self::parse(&text, &path)?;
        scene.folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(LoadedScene { path, text, scene })
    }

    /// Parse and validate scene text; `file` is used in messages only.
    pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: file.to_path_buf(),
            message: describe_toml_error(text, &e),
        })?;
        validate::check(&scene, file)?;
        Ok(scene)
    }

    /// The inflow's insertion box [m] (min, max corners, x y z) across the slab: the scene's
    /// `couple.inflow_box_x_m` and `inflow_box_z_m` where given, else the default just upwind
    /// of the windward block (coupling::inflow::insertion_box).
    pub fn inflow_box(&self) -> ([f64; 3], [f64; 3]) {
        let span = self.geometry.span_m;
        match (self.couple.inflow_box_x_m, self.couple.inflow_box_z_m) {
            (Some([x0, x1]), Some([z0, z1])) => ([x0, 0.0, z0], [x1, span, z1]),
            _ => {
                let building = self.geometry.building();
                let w = building.windward_block();
                crate::coupling::inflow::insertion_box(w.x0_m, w.height_m, span)
            }
        }
    }

    pub fn fingerprint(&self) -> String {
        let canonical = toml::to_string(self).expect("a scene always serialises");
        let digest = Sha256::digest(canonical.as_bytes());
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// The toml error names the key and, for an unknown one, the valid keys; add the table it is in,
/// which the message alone does not say.
pub(crate) fn describe_toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().to_string();
    let table = e
        .span()
        .map(|s| enclosing_table(text, s.start))
        .unwrap_or_default();
    let place = match e.span() {
        Some(s) => {
            let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}")
        }
        None => "".into(),
    };
    let key_prefix = if table.is_empty() {
        "top level".to_string()
    } else {
        format!("table [{table}]")
    };
    let msg = msg
        .replace("unknown field", "unknown key")
        .replace("missing field", "missing required key");
    format!("{place}, {key_prefix}: {msg}")
}

fn enclosing_table(text: &str, offset: usize) -> String {
    // Include the line holding the offset: a missing-key error points at its table's header.
    let end = text[offset.min(text.len())..]
        .find('\n')
        .map(|n| offset + n)
        .unwrap_or(text.len());
    let head = &text[..end];
    head.lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        // An array of tables keeps one pair of its brackets: "table [[geometry.block]]".
        .map(|l| {
            let name = l.trim_matches(|c| c == '[' || c == ']').trim();
            if l.starts_with("[[") {
                format!("[{name}]")
            } else {
                name.to_string()
            }
        })
        .unwrap_or_default()
}
