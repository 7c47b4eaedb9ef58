//! Issue 24: the stages run from any folder. The project is installed with `cargo install` into
//! a temporary root, and the chain (mesh, settle, air and coupled run, profile) runs from an
//! empty folder elsewhere: a relative materials file resolves against the scene file's folder,
//! and a scene that names none gets the paper's library built into the binary.

use snowdrift::checkpoint::{restore_dem, CheckpointReader, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::stages::{run_in, tiny_scene_text};

/// The tiny scene with `materials` as its `[materials]` table's body, if any.
fn tiny_scene(materials: Option<&str>) -> String {
    let t = tiny_scene_text("tiny-anywhere", &[]);
    match materials {
        Some(m) => t.replace("[geometry]", &format!("[materials]\n{m}\n\n[geometry]")),
        None => t,
    }
}

fn run(bin: &Path, cwd: &Path, args: &[&str]) -> (i32, String) {
    run_in(bin, Some(cwd), args)
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `cargo install --path .` into `prefix`, building in a target folder of its own (the test's
/// cargo holds the lock on the usual one), kept between runs so that only the first is slow.
fn install(prefix: &Path) -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(root())
        .args(["install", "--path", ".", "--locked", "--quiet", "--root"])
        .arg(prefix)
        .arg("--target-dir")
        .arg(root().join("target/install"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo install: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    prefix.join("bin")
}

#[test]
fn installed_chain_runs_from_an_empty_folder() {
    let t = std::env::temp_dir().join(format!("snowdrift-anyfolder-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&t);
    let (scenes, work) = (t.join("scenes"), t.join("work"));
    std::fs::create_dir_all(scenes.join("mats")).unwrap();
    std::fs::create_dir_all(&work).unwrap();
    let bin = install(&t.join("prefix"));
    for b in ["mesh", "settle", "couple", "profile", "air", "validate"] {
        assert!(
            bin.join(format!("snowdrift-{b}")).exists(),
            "{b} not installed"
        );
    }
    // A scene with its own materials file beside it, named relatively.
    std::fs::copy(
        root().join("data/materials/zhao2016.toml"),
        scenes.join("mats/snow.toml"),
    )
    .unwrap();
    std::fs::write(
        scenes.join("own.toml"),
        tiny_scene(Some("file = \"mats/snow.toml\"")),
    )
    .unwrap();
    std::fs::write(scenes.join("builtin.toml"), tiny_scene(None)).unwrap();
    std::fs::write(
        scenes.join("missing.toml"),
        tiny_scene(Some("file = \"mats/none.toml\"")),
    )
    .unwrap();
    let b = |n: &str| bin.join(format!("snowdrift-{n}"));

    // From the empty folder, with paths relative to it.
    let (c, o) = run(
        &b("mesh"),
        &work,
        &["--scene", "../scenes/own.toml", "-o", "mesh.h5", "--quiet"],
    );
    assert_eq!(c, 0, "{o}");
    for scene in ["../scenes/own.toml", "../scenes/builtin.toml"] {
        let bed = if scene.contains("own") {
            "bed.h5"
        } else {
            "bed-builtin.h5"
        };
        let (c, o) = run(
            &b("settle"),
            &work,
            &["--scene", scene, "--mesh", "mesh.h5", "-o", bed, "--quiet"],
        );
        assert_eq!(c, 0, "{scene}: {o}");
    }
    // The same library either way: the two beds are the same bed, bit for bit.
    let pos = |f: &str| {
        let r = CheckpointReader::open(work.join(f), &[Stage::Settle]).unwrap();
        let s = restore_dem(&r).unwrap();
        assert!(
            s.particles.pos.len() > 100,
            "{f}: {} grains",
            s.particles.pos.len()
        );
        s.particles
            .pos
            .iter()
            .flatten()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(pos("bed.h5"), pos("bed-builtin.h5"));
    let (c, o) = run(
        &b("couple"),
        &work,
        &[
            "--scene",
            "../scenes/own.toml",
            "--mesh",
            "mesh.h5",
            "--bed",
            "bed.h5",
            "-o",
            "run",
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");
    let (c, o) = run(
        &b("profile"),
        &work,
        &[
            "--scene",
            "../scenes/own.toml",
            "--input",
            "run",
            "-o",
            "profile",
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");
    assert!(work.join("profile/metrics.json").exists());
    assert!(work.join("profile/profile.csv").exists());

    // A materials file that is not there: exit 2, naming the key, the path it was looked for
    // at (beside the scene) and what is allowed.
    let (c, o) = run(
        &b("settle"),
        &work,
        &[
            "--scene",
            "../scenes/missing.toml",
            "--mesh",
            "mesh.h5",
            "-o",
            "bed-missing.h5",
            "--quiet",
        ],
    );
    assert_eq!(c, 2, "{o}");
    assert!(
        o.contains("materials.file")
            && o.contains("scenes/mats/none.toml")
            && o.contains("zhao2016"),
        "{o}"
    );
    assert!(!work.join("bed-missing.h5").exists());
    let _ = std::fs::remove_dir_all(&t);
}
