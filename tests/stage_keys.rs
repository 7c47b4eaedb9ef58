//! Issue 24: per-stage fingerprints. Each checkpoint records the hash of the scene keys its
//! stage depends on; a downstream stage accepts an upstream file whose keys match its own and
//! names each differing key with both values when they do not; `--resume auto` sets aside a run
//! of other keys and starts fresh; the Makefile chain re-runs only the stages whose keys changed.

use snowdrift::scene::{Scene, Scope};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::stages::{run, tiny_scene_text};

fn scene_text(edits: &[(&str, &str)]) -> String {
    tiny_scene_text("tiny-keys", edits)
}
use std::time::SystemTime;

const MESH: &str = env!("CARGO_BIN_EXE_snowdrift-mesh");
const SETTLE: &str = env!("CARGO_BIN_EXE_snowdrift-settle");
const COUPLE: &str = env!("CARGO_BIN_EXE_snowdrift-couple");
const PROFILE: &str = env!("CARGO_BIN_EXE_snowdrift-profile");

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snowdrift-keys-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const WIND: (&str, &str) = ("reference_speed_m_s = 24.0", "reference_speed_m_s = 20.0");
const BIN: (&str, &str) = ("bin_width_m = 0.02", "bin_width_m = 0.03");
const ROOF: (&str, &str) = ("lower_roof_length_m = 0.12", "lower_roof_length_m = 0.15");

#[test]
fn each_scope_hashes_the_keys_its_stage_reads() {
    let p = Path::new("s.toml");
    let base = Scene::parse(&scene_text(&[]), p).unwrap();
    let wind = Scene::parse(&scene_text(&[WIND]), p).unwrap();
    let bin = Scene::parse(&scene_text(&[BIN]), p).unwrap();
    let roof = Scene::parse(&scene_text(&[ROOF]), p).unwrap();
    let renamed = Scene::parse(
        &scene_text(&[("name = \"tiny-keys\"", "name = \"other\"")]),
        p,
    )
    .unwrap();
    let same = |a: &Scene, c: Scope| a.scope_hash(c) == base.scope_hash(c);
    // The wind: the air and the run, not the mesh or the bed.
    assert!(same(&wind, Scope::Mesh) && same(&wind, Scope::Bed));
    assert!(!same(&wind, Scope::Flow) && !same(&wind, Scope::Run));
    // The bin width and the scene's name: nothing a checkpoint depends on.
    for s in [&bin, &renamed] {
        assert!(Scope::ALL.iter().all(|c| same(s, *c)));
    }
    // The geometry: everything.
    assert!(Scope::ALL.iter().all(|c| !same(&roof, *c)));
    // The whole-scene fingerprint still sees every key.
    assert_ne!(bin.fingerprint(), base.fingerprint());
    let d = base.differences(&wind, Scope::Flow.tables());
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].to_string(), "inlet.reference_speed_m_s = 24.0 vs 20.0");
}

#[test]
fn stages_accept_matching_keys_and_name_the_ones_that_differ() {
    let d = tmp("stages");
    let s = |name: &str, edits: &[(&str, &str)]| {
        let p = d.join(name);
        std::fs::write(&p, scene_text(edits)).unwrap();
        p.to_str().unwrap().to_string()
    };
    let (base, wind, roof, bin) = (
        s("base.toml", &[]),
        s("wind.toml", &[WIND]),
        s("roof.toml", &[ROOF]),
        s("bin.toml", &[BIN]),
    );
    let f = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (c, o) = run(MESH, &["--scene", &base, "-o", &f("mesh.h5"), "--quiet"]);
    assert_eq!(c, 0, "{o}");
    // Another wind speed settles on the same mesh.
    let (c, o) = run(
        SETTLE,
        &[
            "--scene",
            &wind,
            "--mesh",
            &f("mesh.h5"),
            "-o",
            &f("bed.h5"),
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");
    // Another roof does not, and says which key and both values.
    let (c, o) = run(
        SETTLE,
        &[
            "--scene",
            &roof,
            "--mesh",
            &f("mesh.h5"),
            "-o",
            &f("bed-roof.h5"),
            "--quiet",
        ],
    );
    assert_eq!(c, 2, "{o}");
    assert!(
        o.contains("geometry.lower_roof_length_m = 0.12 (file) vs 0.15 (scene)"),
        "{o}"
    );
    assert!(!d.join("bed-roof.h5").exists());
    // A file from before the per-scope hashes (none of the keys_* attributes) is judged by its
    // stored scene text: accepted for the wind scene, refused by key for the other roof.
    std::fs::copy(f("mesh.h5"), f("mesh-old.h5")).unwrap();
    {
        let h = hdf5::File::open_rw(f("mesh-old.h5")).unwrap();
        for c in Scope::ALL {
            h.delete_attr(&c.attribute()).unwrap();
        }
    }
    let (c, o) = run(
        SETTLE,
        &[
            "--scene",
            &wind,
            "--mesh",
            &f("mesh-old.h5"),
            "-o",
            &f("bed-old.h5"),
            "--quiet",
            "--dry-run",
        ],
    );
    assert_eq!(c, 0, "{o}");
    let (c, o) = run(
        SETTLE,
        &[
            "--scene",
            &roof,
            "--mesh",
            &f("mesh-old.h5"),
            "-o",
            &f("bed-old.h5"),
            "--quiet",
            "--dry-run",
        ],
    );
    assert_eq!(c, 2, "{o}");
    assert!(
        o.contains("geometry.lower_roof_length_m = 0.12 (file) vs 0.15 (scene)"),
        "{o}"
    );

    // A bed settled under the wind scene is the base scene's bed too; the run of the base
    // scene profiles under another bin width.
    let (c, o) = run(
        COUPLE,
        &[
            "--scene",
            &base,
            "--mesh",
            &f("mesh.h5"),
            "--bed",
            &f("bed.h5"),
            "-o",
            &f("run"),
            "--resume",
            "auto",
        ],
    );
    assert_eq!(c, 0, "{o}");
    assert!(o.contains("nothing to resume"), "{o}");
    let (c, o) = run(
        PROFILE,
        &[
            "--scene",
            &bin,
            "--input",
            &f("run"),
            "-o",
            &f("profile"),
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");

    // The wind edited: an explicit restart of the old run is refused by key ...
    let ckpt = snowdrift::checkpoint::latest_in(&d.join("run"), "ckpt").unwrap();
    let (c, o) = run(
        COUPLE,
        &[
            "--scene",
            &wind,
            "--mesh",
            &f("mesh.h5"),
            "--bed",
            &f("bed.h5"),
            "-o",
            &f("run"),
            "--resume",
            ckpt.to_str().unwrap(),
        ],
    );
    assert_eq!(c, 2, "{o}");
    assert!(
        o.contains("inlet.reference_speed_m_s = 24.0 (file) vs 20.0 (scene)"),
        "{o}"
    );
    // ... and `auto` moves the old run aside (nothing deleted), recomputes the air and starts
    // fresh.
    let old: Vec<String> = std::fs::read_dir(d.join("run"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("ckpt-") || n.starts_with("snap-"))
        .collect();
    assert!(!old.is_empty());
    let (c, o) = run(
        COUPLE,
        &[
            "--scene",
            &wind,
            "--mesh",
            &f("mesh.h5"),
            "--bed",
            &f("bed.h5"),
            "-o",
            &f("run"),
            "--resume",
            "auto",
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");
    assert!(
        o.contains("written for other keys") && o.contains("starting fresh"),
        "{o}"
    );
    assert!(o.contains("computing the no-snow air again"), "{o}");
    let aside: Vec<PathBuf> = std::fs::read_dir(d.join("run"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.is_dir()
                && p.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with("superseded-")
        })
        .collect();
    assert_eq!(aside.len(), 1, "{aside:?}");
    for n in &old {
        assert!(aside[0].join(n).exists(), "{n} not kept");
    }
    // The new run's files are of the new keys: the wind scene profiles them.
    let (c, o) = run(
        PROFILE,
        &[
            "--scene",
            &wind,
            "--input",
            &f("run"),
            "-o",
            &f("profile-wind"),
            "--quiet",
        ],
    );
    assert_eq!(c, 0, "{o}");
    let _ = std::fs::remove_dir_all(&d);
}

fn mtime(p: &Path) -> SystemTime {
    std::fs::metadata(p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .modified()
        .unwrap()
}

#[test]
fn make_chain_reruns_only_the_stages_whose_keys_changed() {
    let d = tmp("make");
    let scene = d.join("tiny.toml");
    let criteria = d.join("tiny.criteria.toml");
    std::fs::write(&scene, scene_text(&[])).unwrap();
    // The quick criteria with a cap at the scene's end: one coupled leg per chain.
    let c = std::fs::read_to_string(root().join("pipelines/quick.criteria.toml"))
        .unwrap()
        .replace("cap_time_s = 0.02", "cap_time_s = 0.005");
    std::fs::write(&criteria, c).unwrap();
    let out = d.join("out");
    let bin = Path::new(MESH).parent().unwrap();
    let make = || {
        let o = Command::new("make")
            .current_dir(root())
            .arg("--no-print-directory")
            .arg(format!("SCENE={}", scene.display()))
            .arg(format!("CRITERIA={}", criteria.display()))
            .arg(format!("OUT={}", out.display()))
            .arg(format!("BIN={}", bin.display()))
            .arg(out.join("profile/metrics.json"))
            .output()
            .unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(o.status.success(), "{text}");
        text
    };
    let files = [
        "mesh.h5",
        "bed.h5",
        "run/flow0.h5",
        "run/done",
        "profile/metrics.json",
    ];
    let times = || files.map(|f| mtime(&out.join(f)));
    make();
    let t0 = times();
    // Nothing edited: nothing runs.
    std::thread::sleep(std::time::Duration::from_millis(1100));
    make();
    assert_eq!(times(), t0);
    // The wind: the air, the run and the profile; the mesh and the bed stay.
    std::fs::write(&scene, scene_text(&[WIND])).unwrap();
    let log = make();
    let t1 = times();
    assert_eq!((t1[0], t1[1]), (t0[0], t0[1]), "{log}");
    assert!(t1[2] > t0[2] && t1[3] > t0[3] && t1[4] > t0[4], "{log}");
    assert!(log.contains("starting fresh"), "{log}");
    // The bin width: the profile alone.
    std::thread::sleep(std::time::Duration::from_millis(1100));
    std::fs::write(&scene, scene_text(&[WIND, BIN])).unwrap();
    let log = make();
    let t2 = times();
    assert_eq!(&t2[..4], &t1[..4], "{log}");
    assert!(t2[4] > t1[4], "{log}");
    let _ = std::fs::remove_dir_all(&d);
}
