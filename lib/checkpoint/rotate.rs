//! Rotating restart files `prefix-<step>.h5`: pick the latest by step number, prune the oldest.

use std::path::{Path, PathBuf};

pub fn numbered_path(dir: &Path, prefix: &str, step: u64) -> PathBuf {
    dir.join(format!("{prefix}-{step:010}.h5"))
}

/// `prefix-<step>.h5` files of `dir`, by step number.
pub fn numbered(dir: &Path, prefix: &str) -> Vec<(u64, PathBuf)> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return vec![];
    };
    let mut v: Vec<(u64, PathBuf)> = rd
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let step = name
                .strip_prefix(prefix)?
                .strip_prefix('-')?
                .strip_suffix(".h5")?
                .parse()
                .ok()?;
            Some((step, e.path()))
        })
        .collect();
    v.sort();
    v
}

/// The file with the highest step number, if any.
pub fn latest_in(dir: &Path, prefix: &str) -> Option<PathBuf> {
    numbered(dir, prefix).pop().map(|(_, p)| p)
}

/// Delete all but the `keep` newest files, each with its .xmf sidecar (which would otherwise
/// point ParaView at nothing).
pub fn prune_old(dir: &Path, prefix: &str, keep: usize) -> std::io::Result<()> {
    let v = numbered(dir, prefix);
    let n = v.len().saturating_sub(keep);
    for (_, p) in v.into_iter().take(n) {
        std::fs::remove_file(&p)?;
        match std::fs::remove_file(p.with_extension("xmf")) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pruning_takes_the_sidecars_with_the_files() {
        let d = std::env::temp_dir().join(format!("snowdrift-prune-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        for s in 1..=3 {
            std::fs::write(numbered_path(&d, "ckpt", s), "").unwrap();
            std::fs::write(numbered_path(&d, "ckpt", s).with_extension("xmf"), "").unwrap();
        }
        // One without a sidecar is pruned all the same.
        std::fs::remove_file(numbered_path(&d, "ckpt", 1).with_extension("xmf")).unwrap();
        prune_old(&d, "ckpt", 1).unwrap();
        let mut left: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["ckpt-0000000003.h5", "ckpt-0000000003.xmf"]);
        let _ = std::fs::remove_dir_all(&d);
    }
}
