//! `--resume auto`: find the newest restart file of a folder and say what is done with it. A
//! folder whose restarts were written for other keys (the user edited the wind speed, say) is
//! not an error under `auto`: its files move into `superseded-<hash>/` beside them, so nothing
//! is deleted, and the stage starts fresh. An explicit `--resume FILE` of other keys is refused.

use crate::checkpoint::{latest_in, CheckpointError, CheckpointReader, Stage};
use crate::cli::StageError;
use crate::scene::{LoadedScene, Scope};
use std::path::{Path, PathBuf};

/// What `auto` found.
#[derive(Debug, PartialEq)]
pub enum AutoResume {
    /// The newest restart, written for the scene's keys.
    From(PathBuf),
    /// No restart in the folder.
    Fresh,
    /// The restarts were of other keys and moved into this folder.
    Superseded(PathBuf),
}

/// Files of `dir` that belong to one run: the `prefixes` (`ckpt`, `snap`: numbered checkpoints
/// and their .xmf sidecars) and the `extra` names (its time series).
fn run_files(dir: &Path, prefixes: &[&str], extra: &[&str]) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return vec![];
    };
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .filter(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            prefixes.iter().any(|p| n.starts_with(&format!("{p}-"))) || extra.contains(&n.as_str())
        })
        .map(|e| e.path())
        .collect();
    v.sort();
    v
}

/// What `auto` would do, without moving anything (`--dry-run`); `Superseded` names the folder
/// the restarts would move to.
pub fn peek(
    ls: &LoadedScene,
    dir: &Path,
    stage: Stage,
    scope: Scope,
    prefix: &str,
) -> Result<AutoResume, StageError> {
    Ok(inspect(ls, dir, stage, scope, prefix)?.0)
}

/// The decision for the newest restart `<prefix>-*.h5` of `dir`, with the refusal that makes
/// it `Superseded` (the differing keys, for the log).
fn inspect(
    ls: &LoadedScene,
    dir: &Path,
    stage: Stage,
    scope: Scope,
    prefix: &str,
) -> Result<(AutoResume, Option<CheckpointError>), StageError> {
    let Some(latest) = latest_in(dir, prefix) else {
        return Ok((AutoResume::Fresh, None));
    };
    let r = CheckpointReader::open(&latest, &[stage])?;
    match r.require_keys(ls, scope) {
        Ok(()) => Ok((AutoResume::From(latest), None)),
        Err(e @ (CheckpointError::WrongKeys { .. } | CheckpointError::WrongScene { .. })) => {
            let tag = r.scope_hash(scope).unwrap_or_else(|| r.scene_hash.clone());
            let aside = dir.join(format!("superseded-{}", &tag[..tag.len().min(12)]));
            Ok((AutoResume::Superseded(aside), Some(e)))
        }
        Err(e) => Err(e.into()),
    }
}

/// Decide `--resume auto` for the restarts `<prefix>-*.h5` of `dir`, of `stage`, whose keys of
/// `scope` must match the scene; on a mismatch move the run's files (`prefixes`, `extra`) aside.
pub fn auto(
    ls: &LoadedScene,
    dir: &Path,
    stage: Stage,
    scope: Scope,
    prefixes: &[&str],
    extra: &[&str],
) -> Result<AutoResume, StageError> {
    let (decision, refusal) = inspect(ls, dir, stage, scope, prefixes[0])?;
    let AutoResume::Superseded(aside) = &decision else {
        return Ok(decision);
    };
    let io = |what: String, e: std::io::Error| StageError {
        code: 1,
        message: format!("{what}: {e}"),
    };
    std::fs::create_dir_all(aside).map_err(|e| io(aside.display().to_string(), e))?;
    for f in run_files(dir, prefixes, extra) {
        let to = aside.join(f.file_name().unwrap_or_default());
        std::fs::rename(&f, &to)
            .map_err(|e| io(format!("{} -> {}", f.display(), to.display()), e))?;
    }
    if let Some(e) = refusal {
        eprintln!("{e}");
    }
    Ok(decision)
}

/// Print what `auto` decided, one line on stderr, whatever `--quiet` says: a batch log must show
/// whether a job continued or began again.
pub fn report(stage: &str, dir: &Path, a: &AutoResume) {
    match a {
        AutoResume::From(p) => eprintln!("{stage}: resuming from {}", p.display()),
        AutoResume::Fresh => eprintln!(
            "{stage}: nothing to resume in {}, starting fresh",
            dir.display()
        ),
        AutoResume::Superseded(d) => eprintln!(
            "{stage}: the restarts in {} were written for other keys (above); moved them to {}, starting fresh",
            dir.display(),
            d.display()
        ),
    }
}

impl AutoResume {
    pub fn path(self) -> Option<PathBuf> {
        match self {
            AutoResume::From(p) => Some(p),
            _ => None,
        }
    }
}
