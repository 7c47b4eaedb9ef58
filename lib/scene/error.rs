//! Errors raised while reading a scene: each names the file, the key, the value and what is allowed.

use std::fmt;
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// The file could not be read at all.
    Io { file: PathBuf, message: String },
    /// TOML syntax, a type mismatch, an unknown key or a missing required key.
    Parse { file: PathBuf, message: String },
    /// A value outside its allowed range.
    Range {
        file: PathBuf,
        key: String,
        value: String,
        allowed: String,
    },
    /// A named model or material that does not exist.
    UnknownName {
        file: PathBuf,
        key: String,
        value: String,
        valid: Vec<String>,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { file, message } => {
                write!(f, "{}: cannot read: {message}", file.display())
            }
            SceneError::Parse { file, message } => write!(f, "{}: {message}", file.display()),
            SceneError::Range {
                file,
                key,
                value,
                allowed,
            } => write!(
                f,
                "{}: key `{key}` = {value} is not allowed: {allowed}",
                file.display()
            ),
            SceneError::UnknownName {
                file,
                key,
                value,
                valid,
            } => write!(
                f,
                "{}: key `{key}` = \"{value}\" is unknown; valid values: {}",
                file.display(),
                valid.join(", ")
            ),
        }
    }
}

impl std::error::Error for SceneError {}
