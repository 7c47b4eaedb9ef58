//! HDF5 checkpoints (docs/design.md §5, schema version 1): root attributes naming the format, the stage,
//! the producer and the scene; one group per stateful component; `units` on every dataset.
//!
//! Files are written as `name.tmp` in the target folder and renamed on success, so a crash never
//! leaves a half-written file under the final name. The reader refuses a truncated file, another
//! schema version, a missing group or a file of the wrong stage, each with a message and no panic.

mod clock;
mod dem;
mod dispersion;
mod error;
mod fluid;
mod io;
mod rotate;
mod view;

pub use clock::Clock;
pub use dem::{restore_dem, save_dem};
pub use dispersion::{restore_dispersion, save_dispersion, DISPERSION_GROUP};
pub use error::CheckpointError;
pub use io::{
    read_attr_f64, read_attr_str, read_attr_u64, read_f64, read_i64, read_u16, read_u32, read_u64,
    read_u8, read_v3, write_attr_f64, write_attr_str, write_attr_u64, write_f64, write_i64,
    write_u16, write_u32, write_u64, write_u8, write_v3,
};
pub use rotate::{latest_in, numbered, numbered_path, prune_old};
pub use view::{
    save_view, to_view_frame, write_series_xdmf, write_snapshot_xdmf, ParticleView, SERIES_XDMF,
    VIEW_GROUP,
};

use hdf5::types::VarLenUnicode;
use std::path::{Path, PathBuf};

pub const FORMAT: &str = "snowdrift-checkpoint";
pub const SCHEMA_VERSION: u32 = 1;

pub type Result<T> = std::result::Result<T, CheckpointError>;

/// The stage that wrote a file (root attribute `stage`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Mesh,
    Settle,
    Flow,
    Couple,
    Snapshot,
    /// A result file of the depth-profile stage (profile.h5): the same root attributes, no restart state.
    Profile,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Mesh => "mesh",
            Stage::Settle => "settle",
            Stage::Flow => "flow",
            Stage::Couple => "couple",
            Stage::Snapshot => "snapshot",
            Stage::Profile => "profile",
        }
    }
    /// The keys a file of this stage depends on.
    pub fn scope(self) -> crate::scene::Scope {
        use crate::scene::Scope;
        match self {
            Stage::Mesh => Scope::Mesh,
            Stage::Settle => Scope::Bed,
            Stage::Flow => Scope::Flow,
            Stage::Couple | Stage::Snapshot | Stage::Profile => Scope::Run,
        }
    }

    pub fn from_name(s: &str) -> Option<Stage> {
        [
            Stage::Mesh,
            Stage::Settle,
            Stage::Flow,
            Stage::Couple,
            Stage::Snapshot,
            Stage::Profile,
        ]
        .into_iter()
        .find(|st| st.name() == s)
    }
}

/// What a file records about where it came from.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    pub scene_name: String,
    pub scene_toml: String,
    pub scene_hash: String,
    /// Per scope (crate::scene::Scope), its attribute name and the hash of the keys it reads.
    pub keys: Vec<(String, String)>,
    /// The file this one continued from and its SHA-256, or empty.
    pub parent: String,
    pub threads: u64,
}

impl Provenance {
    pub fn from_scene(scene: &crate::scene::LoadedScene) -> Self {
        Provenance {
            scene_name: scene.scene.scene.name.clone(),
            scene_toml: scene.text.clone(),
            scene_hash: scene.hash(),
            keys: crate::scene::Scope::ALL
                .iter()
                .map(|c| (c.attribute(), scene.scene.scope_hash(*c)))
                .collect(),
            parent: String::new(),
            threads: rayon::current_num_threads() as u64,
        }
    }
    pub fn with_parent(mut self, file: &Path) -> Self {
        let hash = file_sha256(file).unwrap_or_else(|_| "unreadable".into());
        self.parent = format!("{} sha256:{hash}", file.display());
        self
    }
}

/// Crate version and git commit of this build.
pub fn producer() -> String {
    format!(
        "snowdrift {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("SNOWDRIFT_GIT_HASH")
    )
}

/// A stateful component that saves itself into, and restores itself from, one HDF5 group.
pub trait Checkpoint: Sized {
    /// The group this component owns, e.g. "particles".
    const GROUP: &'static str;
    fn save(&self, group: &hdf5::Group) -> hdf5::Result<()>;
    fn restore(group: &hdf5::Group) -> hdf5::Result<Self>;
}

/// An open checkpoint being written; `commit` makes it appear under its final name.
pub struct CheckpointWriter {
    file: Option<hdf5::File>,
    tmp: PathBuf,
    target: PathBuf,
}

impl CheckpointWriter {
    pub fn create(path: impl AsRef<Path>, stage: Stage, prov: &Provenance) -> Result<Self> {
        let target = path.as_ref().to_path_buf();
        let werr = |e: &dyn std::fmt::Display| CheckpointError::Write {
            file: target.clone(),
            reason: e.to_string(),
        };
        if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| werr(&e))?;
        }
        let mut tmp = target.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let file = hdf5::File::create(&tmp).map_err(|e| werr(&e))?;
        let root: &hdf5::Group = &file;
        (|| -> hdf5::Result<()> {
            write_attr_str(root, "format", FORMAT)?;
            write_attr_u64(root, "schema_version", SCHEMA_VERSION as u64)?;
            write_attr_str(root, "stage", stage.name())?;
            write_attr_str(root, "producer", &producer())?;
            write_attr_str(root, "created", &iso8601_now())?;
            write_attr_str(root, "scene_name", &prov.scene_name)?;
            write_attr_str(root, "scene_toml", &prov.scene_toml)?;
            write_attr_str(root, "scene_hash", &prov.scene_hash)?;
            for (k, v) in &prov.keys {
                write_attr_str(root, k, v)?;
            }
            write_attr_str(root, "parent", &prov.parent)?;
            write_attr_u64(root, "threads", prov.threads)?;
            Ok(())
        })()
        .map_err(|e| werr(&e))?;
        Ok(CheckpointWriter {
            file: Some(file),
            tmp,
            target,
        })
    }

    pub fn root(&self) -> &hdf5::Group {
        self.file.as_ref().expect("open until commit")
    }

    pub fn group(&self, name: &str) -> Result<hdf5::Group> {
        self.root().create_group(name).map_err(|e| self.err(e))
    }

    /// Save a component into its own group.
    pub fn save<C: Checkpoint>(&self, c: &C) -> Result<()> {
        let g = self.group(C::GROUP)?;
        c.save(&g).map_err(|e| self.err(e))
    }

    pub fn err(&self, e: impl std::fmt::Display) -> CheckpointError {
        CheckpointError::Write {
            file: self.target.clone(),
            reason: e.to_string(),
        }
    }

    /// Flush, close and rename into place. Returns the final path.
    pub fn commit(mut self) -> Result<PathBuf> {
        let file = self.file.take().expect("committed once");
        file.flush().map_err(|e| self.err(e))?;
        file.close().map_err(|e| self.err(e))?;
        std::fs::rename(&self.tmp, &self.target).map_err(|e| self.err(e))?;
        Ok(self.target.clone())
    }
}

impl Drop for CheckpointWriter {
    fn drop(&mut self) {
        // Abandoned before commit: never leave a temporary file behind.
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// An open, validated checkpoint.
pub struct CheckpointReader {
    file: hdf5::File,
    pub path: PathBuf,
    pub stage: Stage,
    pub scene_name: String,
    pub scene_hash: String,
    pub scene_toml: String,
}

impl CheckpointReader {
    /// Open `path` and check format, version and stage (one of `expected`).
    pub fn open(path: impl AsRef<Path>, expected: &[Stage]) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            return Err(CheckpointError::Unreadable {
                file: path,
                reason: "no such file".into(),
            });
        }
        let file = hdf5::File::open(&path).map_err(|e| CheckpointError::Unreadable {
            file: path.clone(),
            reason: e.to_string(),
        })?;
        let root: &hdf5::Group = &file;
        let format = read_attr_str(root, "format").unwrap_or_else(|_| "absent".into());
        if format != FORMAT {
            return Err(CheckpointError::NotACheckpoint {
                file: path,
                found: format!("\"{format}\""),
            });
        }
        let missing = |item: &str, e: hdf5::Error| CheckpointError::Missing {
            file: path.clone(),
            item: item.into(),
            reason: e.to_string(),
        };
        let version =
            read_attr_u64(root, "schema_version").map_err(|e| missing("schema_version", e))? as u32;
        if version != SCHEMA_VERSION {
            return Err(CheckpointError::Version {
                file: path,
                found: version,
                supported: SCHEMA_VERSION,
            });
        }
        let stage_name = read_attr_str(root, "stage").map_err(|e| missing("stage", e))?;
        let stage = Stage::from_name(&stage_name)
            .filter(|s| expected.contains(s))
            .ok_or_else(|| CheckpointError::WrongStage {
                file: path.clone(),
                found: stage_name.clone(),
                expected: expected.iter().map(|s| s.name().to_string()).collect(),
            })?;
        let scene_name = read_attr_str(root, "scene_name").map_err(|e| missing("scene_name", e))?;
        let scene_hash = read_attr_str(root, "scene_hash").map_err(|e| missing("scene_hash", e))?;
        let scene_toml = read_attr_str(root, "scene_toml").map_err(|e| missing("scene_toml", e))?;
        Ok(CheckpointReader {
            file,
            path,
            stage,
            scene_name,
            scene_hash,
            scene_toml,
        })
    }

    pub fn root(&self) -> &hdf5::Group {
        &self.file
    }

    /// A required group; its absence is an error that names it.
    pub fn group(&self, name: &str) -> Result<hdf5::Group> {
        self.file
            .group(name)
            .map_err(|e| self.missing(&format!("/{name}"), e))
    }

    pub fn has_group(&self, name: &str) -> bool {
        self.file.link_exists(name)
    }

    /// Restore a component from its group.
    pub fn restore<C: Checkpoint>(&self) -> Result<C> {
        let g = self.group(C::GROUP)?;
        C::restore(&g).map_err(|e| self.missing(&format!("/{}", C::GROUP), e))
    }

    pub fn missing(&self, item: &str, e: impl std::fmt::Display) -> CheckpointError {
        CheckpointError::Missing {
            file: self.path.clone(),
            item: item.into(),
            reason: e.to_string(),
        }
    }

    /// Refuse a file written for another scene (any key differs).
    pub fn require_scene(&self, scene: &crate::scene::LoadedScene) -> Result<()> {
        let hash = scene.hash();
        if self.scene_hash != hash {
            return Err(CheckpointError::WrongScene {
                file: self.path.clone(),
                found: format!(
                    "\"{}\" ({})",
                    self.scene_name,
                    &self.scene_hash[..self.scene_hash.len().min(12)]
                ),
                expected: format!("\"{}\" ({})", scene.scene.scene.name, &hash[..12]),
            });
        }
        Ok(())
    }

    /// The hash this file records for `scope`'s keys; `None` for files written before the
    /// per-stage fingerprints.
    pub fn scope_hash(&self, scope: crate::scene::Scope) -> Option<String> {
        read_attr_str(self.root(), &scope.attribute()).ok()
    }

    /// Refuse a file whose keys of `scope` differ from the scene's, naming each differing key
    /// with both values. A file written before the per-scope hashes is judged by its stored
    /// scene text, read again (or, if that no longer reads, by the whole scene's hash).
    pub fn require_keys(
        &self,
        scene: &crate::scene::LoadedScene,
        scope: crate::scene::Scope,
    ) -> Result<()> {
        let found = match self.scope_hash(scope) {
            Some(h) => h,
            None => match crate::scene::Scene::parse(&self.scene_toml, &self.path) {
                Ok(old) => old.scope_hash(scope),
                Err(_) => return self.require_scene(scene),
            },
        };
        if found == scene.scene.scope_hash(scope) {
            return Ok(());
        }
        let keys = match crate::scene::Scene::parse(&self.scene_toml, &self.path) {
            Ok(mine) => mine
                .differences(&scene.scene, scope.tables())
                .iter()
                .map(|d| format!("{} (file) vs {} (scene)", d.key_and_file_value(), d.b))
                .collect::<Vec<_>>(),
            Err(_) => vec![],
        };
        Err(CheckpointError::WrongKeys {
            file: self.path.clone(),
            scope: scope.name().into(),
            tables: scope.tables().join("], ["),
            scene: scene.path.clone(),
            keys: if keys.is_empty() {
                "its scene_toml cannot be read back to say which".into()
            } else {
                keys.join("; ")
            },
        })
    }
}

/// SHA-256 of a file's bytes, hex.
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    use sha2::{Digest, Sha256};
    let bytes = std::fs::read(path)?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The current UTC time as ISO 8601 (no external clock crate needed for one format).
pub fn iso8601_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

#[allow(dead_code)]
fn _assert_varlen(_: VarLenUnicode) {}
