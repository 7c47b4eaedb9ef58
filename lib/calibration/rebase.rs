//! Relabel a settled bed for another scene of the sweep. Every checkpoint is bound to the full
//! fingerprint of its scene, yet the settle stage reads only some tables: a bed settled for the
//! base scene is exactly the bed of every mode-2 point, which differ in [inlet] and [couple]
//! alone. Settling it again per point would cost minutes each and give the same particles, so
//! the sweep copies the one bed and rewrites its scene attributes, after checking that every
//! table the stage reads is equal, and records the source file and its SHA-256 as the parent.

use crate::checkpoint::{file_sha256, read_attr_str, write_attr_str, CheckpointReader, Stage};
use crate::scene::{LoadedScene, Scene, Scope};
use std::path::{Path, PathBuf};

/// Tables of the scene the output of `stage` depends on; `None` for stages whose files may not be
/// relabelled (their state depends on every table).
pub fn tables_read_by(stage: Stage) -> Option<&'static [&'static str]> {
    match stage {
        Stage::Settle => Some(Scope::Bed.tables()),
        Stage::Mesh => Some(Scope::Mesh.tables()),
        _ => None,
    }
}

/// The first key of `tables` whose value differs between two scenes, as
/// `[table] key = a (source) vs b (target)`.
pub fn first_difference(a: &Scene, b: &Scene, tables: &[&str]) -> Option<String> {
    let d = a.differences(b, tables).into_iter().next()?;
    let (t, k) = d.key.split_once('.').unwrap_or(("", &d.key));
    Some(format!("[{t}] {k} = {} (source) vs {} (target)", d.a, d.b))
}

/// Copy checkpoint `from` to `out`, relabelled for `scene`. Refuses a stage that may not be
/// relabelled and a scene that differs from the source's in a table the stage reads.
pub fn rebase(from: &Path, scene: &LoadedScene, out: &Path) -> Result<PathBuf, String> {
    let r =
        CheckpointReader::open(from, &[Stage::Settle, Stage::Mesh]).map_err(|e| e.to_string())?;
    let tables = tables_read_by(r.stage).ok_or_else(|| {
        format!(
            "{}: stage {} files may not be relabelled",
            from.display(),
            r.stage.name()
        )
    })?;
    let source = Scene::parse(&r.scene_toml, from).map_err(|e| {
        format!(
            "{}: root attribute scene_toml is not a valid scene: {e}",
            from.display()
        )
    })?;
    if let Some(d) = first_difference(&source, &scene.scene, tables) {
        return Err(format!(
            "{} cannot stand for {}: {d}; a {} file is valid only for scenes equal in [{}]",
            from.display(),
            scene.path.display(),
            r.stage.name(),
            tables.join("], [")
        ));
    }
    drop(r);
    let sha = file_sha256(from).map_err(|e| format!("{}: {e}", from.display()))?;
    let mut tmp = out.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    if let Some(d) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    std::fs::copy(from, &tmp)
        .map_err(|e| format!("{} -> {}: {e}", from.display(), tmp.display()))?;
    let relabel = || -> hdf5::Result<()> {
        let f = hdf5::File::open_rw(&tmp)?;
        let root: &hdf5::Group = &f;
        let old_parent = read_attr_str(root, "parent").unwrap_or_default();
        let parent = format!(
            "{} sha256:{sha} (relabelled by snowdrift-calibrate rebase; equal in [{}]; its parent: {})",
            from.display(),
            tables.join("], ["),
            if old_parent.is_empty() { "none" } else { &old_parent }
        );
        let keys: Vec<(String, String)> = Scope::ALL
            .iter()
            .map(|c| (c.attribute(), scene.scene.scope_hash(*c)))
            .collect();
        let whole = scene.hash();
        let mut attrs: Vec<(&str, &str)> = vec![
            ("scene_name", scene.scene.scene.name.as_str()),
            ("scene_toml", scene.text.as_str()),
            ("scene_hash", whole.as_str()),
            ("parent", parent.as_str()),
        ];
        attrs.extend(keys.iter().map(|(k, v)| (k.as_str(), v.as_str())));
        for (k, v) in attrs {
            if root.attr_names()?.iter().any(|n| n == k) {
                root.delete_attr(k)?;
            }
            write_attr_str(root, k, v)?;
        }
        f.flush()?;
        f.close()
    };
    if let Err(e) = relabel() {
        let _ = std::fs::remove_file(&tmp);
        return Err(format!("{}: relabelling: {e}", tmp.display()));
    }
    std::fs::rename(&tmp, out).map_err(|e| format!("{}: {e}", out.display()))?;
    // The result must now open as a file of this scene, like any stage would check it.
    let check =
        CheckpointReader::open(out, &[Stage::Settle, Stage::Mesh]).map_err(|e| e.to_string())?;
    let scope = if check.stage == Stage::Mesh {
        Scope::Mesh
    } else {
        Scope::Bed
    };
    check
        .require_keys(scene, scope)
        .map_err(|e| e.to_string())?;
    Ok(out.to_path_buf())
}
