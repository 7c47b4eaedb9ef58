use std::fmt;
use std::path::PathBuf;

/// Why a checkpoint could not be read or written. Every variant names the file.
#[derive(Debug)]
pub enum CheckpointError {
    /// Not an HDF5 file, truncated, or unreadable.
    Unreadable { file: PathBuf, reason: String },
    /// An HDF5 file that is not a snowdrift checkpoint.
    NotACheckpoint { file: PathBuf, found: String },
    /// Another schema version.
    Version {
        file: PathBuf,
        found: u32,
        supported: u32,
    },
    /// A checkpoint of another stage than the one expected.
    WrongStage {
        file: PathBuf,
        found: String,
        expected: Vec<String>,
    },
    /// Written for another scene.
    WrongScene {
        file: PathBuf,
        found: String,
        expected: String,
    },
    /// Written with other values of the keys a stage reads from it (crate::scene::Scope).
    WrongKeys {
        file: PathBuf,
        scope: String,
        tables: String,
        scene: PathBuf,
        keys: String,
    },
    /// A group, dataset or attribute that the schema requires is absent or malformed.
    Missing {
        file: PathBuf,
        item: String,
        reason: String,
    },
    /// Writing failed.
    Write { file: PathBuf, reason: String },
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use CheckpointError::*;
        match self {
            Unreadable { file, reason } => write!(
                f,
                "{}: not a readable HDF5 checkpoint (truncated, corrupt or not HDF5): {reason}",
                file.display()
            ),
            NotACheckpoint { file, found } => write!(
                f,
                "{}: not a snowdrift checkpoint (root attribute `format` is {found}, expected \"{}\")",
                file.display(),
                super::FORMAT
            ),
            Version { file, found, supported } => write!(
                f,
                "{}: checkpoint schema version {found} is not supported (this build reads version {supported})",
                file.display()
            ),
            WrongStage { file, found, expected } => write!(
                f,
                "{}: checkpoint of stage \"{found}\", expected one of: {}",
                file.display(),
                expected.join(", ")
            ),
            WrongScene { file, found, expected } => write!(
                f,
                "{}: checkpoint was written for scene {found}, not for this scene {expected}",
                file.display()
            ),
            WrongKeys {
                file,
                scope,
                tables,
                scene,
                keys,
            } => write!(
                f,
                "{}: this {scope} file was written for other values of [{tables}] than {} has: {keys}",
                file.display(),
                scene.display()
            ),
            Missing { file, item, reason } => {
                write!(f, "{}: required `{item}` is missing or malformed: {reason}", file.display())
            }
            Write { file, reason } => write!(f, "{}: cannot write checkpoint: {reason}", file.display()),
        }
    }
}

impl std::error::Error for CheckpointError {}
