//! Checks a stage makes before any expensive work, so that a bad argument costs seconds, not the
//! minutes of a steady air solve or the hours of a run, and so that `--dry-run` can say
//! everything a real start would refuse while writing nothing.

use crate::checkpoint::{restore_dem, CheckpointReader, Stage};
use crate::cli::StageError;
use crate::scene::{LoadedScene, Scope};
use std::path::{Path, PathBuf};

extern "C" {
    // POSIX access(2): whether this process may write into a folder, without writing.
    fn access(path: *const std::ffi::c_char, mode: std::ffi::c_int) -> std::ffi::c_int;
}
const W_OK: std::ffi::c_int = 2;

fn not_writable(what: &str, p: &Path, why: impl std::fmt::Display) -> StageError {
    StageError::bad_input(format!(
        "{what} {}: not writable: {why}; give a folder this user may write into",
        p.display()
    ))
}

/// The nearest folder of `p` (itself or an ancestor) that exists, with `p` relative to the
/// working folder taken as is.
fn existing_ancestor(p: &Path) -> PathBuf {
    let mut a = p.to_path_buf();
    loop {
        if a.exists() {
            return a;
        }
        match a.parent() {
            Some(q) if !q.as_os_str().is_empty() => a = q.to_path_buf(),
            _ => return PathBuf::from("."),
        }
    }
}

/// `dir` can be made (if absent) and written into. With `dry_run` nothing is created: the
/// nearest existing ancestor must be a folder this process may write into. Otherwise the folder
/// is created and a probe file written and removed.
pub fn output_folder(what: &str, dir: &Path, dry_run: bool) -> Result<(), StageError> {
    if dry_run {
        let a = existing_ancestor(dir);
        if !a.is_dir() {
            return Err(not_writable(
                what,
                dir,
                format!("{} is not a folder", a.display()),
            ));
        }
        let c = std::ffi::CString::new(a.as_os_str().as_encoded_bytes())
            .map_err(|e| not_writable(what, dir, e))?;
        // SAFETY: a valid NUL-terminated path; access(2) only reads it.
        if unsafe { access(c.as_ptr(), W_OK) } != 0 {
            return Err(not_writable(
                what,
                dir,
                format!("{}: {}", a.display(), std::io::Error::last_os_error()),
            ));
        }
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| not_writable(what, dir, e))?;
    let probe = dir.join(format!(".snowdrift-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| not_writable(what, dir, e))?;
    std::fs::remove_file(&probe).map_err(|e| not_writable(what, dir, e))?;
    Ok(())
}

/// The folder an output file goes into.
pub fn output_file(what: &str, file: &Path, dry_run: bool) -> Result<(), StageError> {
    let dir = file
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    output_folder(what, dir, dry_run)
}

/// `--until T`: finite, positive, and not before `from_s` (the time a resumed run starts at) by
/// a coupling step `dt_cfd_s` or more: a run stops at the first step at or after its end, so a
/// checkpoint up to one step past T is that run's end, with nothing left to do.
pub fn until(t: Option<f64>, from_s: f64, dt_cfd_s: f64) -> Result<(), StageError> {
    let Some(t) = t else { return Ok(()) };
    if !(t.is_finite() && t > 0.0) {
        return Err(StageError::bad_input(format!(
            "--until {t}: allowed values are a time in seconds above 0"
        )));
    }
    if t <= from_s - dt_cfd_s * (1.0 + 1e-9) {
        return Err(StageError::bad_input(format!(
            "--until {t}: the run would resume at t = {from_s} s, after it; allowed: a time \
             of {from_s} s or later"
        )));
    }
    Ok(())
}

/// The settled bed a coupled run starts from: a settle-stage file of the scene's bed keys whose
/// state imports into the scene's DEM world (every array of one length, the count attribute
/// equal to it, every particle inside the domain).
pub fn bed(ls: &LoadedScene, world: &mut crate::dem::World, path: &Path) -> Result<(), StageError> {
    let r = CheckpointReader::open(path, &[Stage::Settle])?;
    r.require_keys(ls, Scope::Bed)?;
    let st = restore_dem(&r)?;
    world
        .import_state(&st)
        .map_err(|e| StageError::bad_input(format!("{}: {e}", path.display())))
}
