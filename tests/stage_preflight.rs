//! Issue 24: checks before expensive work. `--dry-run` reads and checks every input and writes
//! nothing; the output folder is tested for writing at start; the bed is checked before the air
//! is computed; an `--until` in the past or negative is refused; a particle outside the domain
//! and a `count` that disagrees with the arrays are refused. Each with its exit code. And the
//! run's outputs: `snapshots.xdmf` plays every snapshot on disk in ParaView; and the feedback
//! off a terminal: progress lines every `--log-every` seconds, none with `--quiet`.

use std::path::{Path, PathBuf};
use std::time::Instant;

mod common;
use common::stages::{run, tiny_scene_text};

fn scene_text(edits: &[(&str, &str)]) -> String {
    tiny_scene_text("tiny-preflight", edits)
}

const MESH: &str = env!("CARGO_BIN_EXE_snowdrift-mesh");
const SETTLE: &str = env!("CARGO_BIN_EXE_snowdrift-settle");
const COUPLE: &str = env!("CARGO_BIN_EXE_snowdrift-couple");

struct Case {
    dir: PathBuf,
    scene: String,
    mesh: String,
    bed: String,
}

impl Case {
    fn f(&self, n: &str) -> String {
        self.dir.join(n).to_str().unwrap().to_string()
    }
    fn couple(&self, bed: &str, out: &str, extra: &[&str]) -> (i32, String) {
        let mut args = vec![
            "--scene",
            &self.scene,
            "--mesh",
            &self.mesh,
            "--bed",
            bed,
            "-o",
            out,
            "--quiet",
        ];
        args.extend_from_slice(extra);
        run(COUPLE, &args)
    }
}

fn prepare(tag: &str) -> Case {
    let dir =
        std::env::temp_dir().join(format!("snowdrift-preflight-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("tiny.toml");
    std::fs::write(&scene, scene_text(&[])).unwrap();
    let c = Case {
        scene: scene.to_str().unwrap().into(),
        mesh: dir.join("mesh.h5").to_str().unwrap().into(),
        bed: dir.join("bed.h5").to_str().unwrap().into(),
        dir,
    };
    let (code, o) = run(MESH, &["--scene", &c.scene, "-o", &c.mesh, "--quiet"]);
    assert_eq!(code, 0, "{o}");
    let (code, o) = run(
        SETTLE,
        &[
            "--scene", &c.scene, "--mesh", &c.mesh, "-o", &c.bed, "--quiet",
        ],
    );
    assert_eq!(code, 0, "{o}");
    c
}

/// A copy of the bed with one change made through HDF5.
fn damaged_bed(c: &Case, name: &str, change: impl FnOnce(&hdf5::File)) -> String {
    let p = c.f(name);
    std::fs::copy(&c.bed, &p).unwrap();
    let f = hdf5::File::open_rw(&p).unwrap();
    change(&f);
    f.close().unwrap();
    p
}

#[test]
fn bad_inputs_are_refused_before_any_work_and_dry_run_writes_nothing() {
    let c = prepare("bad");
    let out = c.f("never");
    let refused = |r: (i32, String), needle: &str| {
        assert_eq!(r.0, 2, "{}", r.1);
        assert!(r.1.contains(needle), "wanted {needle:?} in: {}", r.1);
        assert!(!Path::new(&out).exists(), "{out} was created: {}", r.1);
    };

    // A good dry run says so, reads the bed, and creates nothing.
    let (code, o) = c.couple(&c.bed, &out, &["--dry-run", "--resume", "auto"]);
    assert_eq!(code, 0, "{o}");
    assert!(o.contains("nothing to resume"), "{o}");
    assert!(!Path::new(&out).exists());

    // A bed of another scene's keys; a mesh given as the bed; a truncated file.
    let other = c.f("other.toml");
    std::fs::write(
        &other,
        scene_text(&[("initial_depth_m = 0.008", "initial_depth_m = 0.01")]),
    )
    .unwrap();
    let (code, o) = run(
        SETTLE,
        &[
            "--scene",
            &other,
            "--mesh",
            &c.mesh,
            "-o",
            &c.f("bed-other.h5"),
            "--quiet",
        ],
    );
    assert_eq!(code, 0, "{o}");
    refused(
        c.couple(&c.f("bed-other.h5"), &out, &["--dry-run"]),
        "settle.initial_depth_m = 0.01 (file) vs 0.008 (scene)",
    );
    refused(c.couple(&c.mesh, &out, &["--dry-run"]), "mesh");
    let bytes = std::fs::read(&c.bed).unwrap();
    std::fs::write(c.f("bed-cut.h5"), &bytes[..bytes.len() / 2]).unwrap();
    refused(
        c.couple(&c.f("bed-cut.h5"), &out, &["--dry-run"]),
        "bed-cut.h5",
    );

    // A particle far outside the domain, and a count that disagrees with the arrays.
    let far = damaged_bed(&c, "bed-far.h5", |f| {
        let ds = f.dataset("particles/position").unwrap();
        let mut v = ds.read_raw::<f64>().unwrap();
        v[0] = 1.0e3;
        ds.write_raw(&v).unwrap();
    });
    refused(c.couple(&far, &out, &["--dry-run"]), "outside the domain");
    let count = damaged_bed(&c, "bed-count.h5", |f| {
        let g = f.group("particles").unwrap();
        let n = g.attr("count").unwrap().read_scalar::<u64>().unwrap();
        g.attr("count").unwrap().write_scalar(&(n + 5)).unwrap();
    });
    refused(c.couple(&count, &out, &["--dry-run"]), "attribute count");

    // Without flow0.h5 a real start refuses the wrong bed before computing the air: no flow0
    // is written and it takes no time to say so.
    let t = Instant::now();
    let r = c.couple(&far, &c.f("run-far"), &[]);
    assert_eq!(r.0, 2, "{}", r.1);
    assert!(r.1.contains("outside the domain"), "{}", r.1);
    assert!(!Path::new(&c.f("run-far/flow0.h5")).exists());
    assert!(t.elapsed().as_secs_f64() < 5.0, "{:?}", t.elapsed());

    // An output folder that cannot be made (its parent is a file): every stage, at start.
    std::fs::write(c.f("a-file"), "").unwrap();
    let blocked = c.f("a-file/run");
    for (code, o) in [
        c.couple(&c.bed, &blocked, &["--dry-run"]),
        c.couple(&c.bed, &blocked, &[]),
        run(
            SETTLE,
            &[
                "--scene",
                &c.scene,
                "--mesh",
                &c.mesh,
                "-o",
                &c.f("a-file/bed.h5"),
                "--quiet",
            ],
        ),
        run(
            MESH,
            &["--scene", &c.scene, "-o", &c.f("a-file/mesh.h5"), "--quiet"],
        ),
    ] {
        assert_eq!(code, 2, "{o}");
        assert!(o.contains("not writable") && o.contains("a-file"), "{o}");
    }

    // --until: negative refused; a short run, then a time before its checkpoint refused, the
    // checkpoint's own time accepted (nothing left to do).
    refused(c.couple(&c.bed, &out, &["--until=-1"]), "--until -1");
    let run_dir = c.f("run");
    let (code, o) = c.couple(&c.bed, &run_dir, &["--until", "0.004"]);
    assert_eq!(code, 0, "{o}");
    for extra in [&["--dry-run"][..], &[]] {
        let mut args = vec!["--resume", "auto", "--until", "0.001"];
        args.extend_from_slice(extra);
        let (code, o) = c.couple(&c.bed, &run_dir, &args);
        assert_eq!(code, 2, "{o}");
        assert!(o.contains("--until 0.001") && o.contains("after it"), "{o}");
    }
    let (code, o) = c.couple(&c.bed, &run_dir, &["--resume", "auto", "--until", "0.004"]);
    assert_eq!(code, 0, "{o}");
    let _ = std::fs::remove_dir_all(&c.dir);
}

#[test]
fn snapshots_xdmf_lists_every_snapshot_and_each_dataset_it_names_exists() {
    let c = prepare("series");
    let run_dir = c.dir.join("run");
    let (code, o) = c.couple(&c.bed, run_dir.to_str().unwrap(), &["--until", "0.005"]);
    assert_eq!(code, 0, "{o}");
    let series = std::fs::read_to_string(run_dir.join("snapshots.xdmf")).unwrap();
    assert!(series.contains("CollectionType=\"Temporal\""), "{series}");
    let snaps = snowdrift::checkpoint::numbered(&run_dir, "snap");
    // One step per snapshot, in time order (the step's own Time comes first in each).
    let steps: Vec<&str> = series.split("CollectionType=\"Spatial\"").skip(1).collect();
    assert_eq!(steps.len(), snaps.len(), "{series}");
    assert!(snaps.len() >= 2);
    let times: Vec<f64> = steps
        .iter()
        .map(|s| {
            s.split("<Time Value=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    // Every HDF reference resolves to a dataset with as many values as it declares.
    let mut checked = 0;
    for item in series.split("<DataItem ").skip(1) {
        let dims: usize = item
            .split("Dimensions=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|d| d.parse::<usize>().unwrap())
            .product();
        let r = item.split('>').nth(1).unwrap().split('<').next().unwrap();
        let (file, path) = r.split_once(':').unwrap();
        let f = hdf5::File::open(run_dir.join(file)).unwrap();
        let ds = f
            .dataset(path.trim_start_matches('/'))
            .unwrap_or_else(|e| panic!("{r}: {e}"));
        assert_eq!(ds.size(), dims, "{r}");
        checked += 1;
    }
    assert!(checked >= 10 * snaps.len(), "{checked}");
    // A pruned checkpoint takes its sidecar with it.
    for e in std::fs::read_dir(&run_dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "xmf") {
            assert!(
                p.with_extension("h5").exists(),
                "{} points at nothing",
                p.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&c.dir);
}

#[test]
fn off_a_terminal_long_work_prints_progress_lines_unless_quiet() {
    let c = prepare("feedback");
    let (code, o) = run(
        SETTLE,
        &[
            "--scene",
            &c.scene,
            "--mesh",
            &c.mesh,
            "-o",
            &c.f("bed2.h5"),
            "--log-every",
            "0.001",
        ],
    );
    assert_eq!(code, 0, "{o}");
    // The bar follows the energy test, per mille, with the time and the target.
    assert!(
        o.lines().any(|l| l.starts_with("settle: ")
            && l.contains("/1000 (")
            && l.contains("ETA")
            && l.contains("stop below")),
        "{o}"
    );
    let (code, o) = c.couple(&c.bed, &c.f("run"), &["--until", "0.003"]);
    assert_eq!(code, 0, "{o}");
    assert!(
        !o.contains("couple: ") && !o.contains("residuals"),
        "quiet: {o}"
    );
    let r = run(
        COUPLE,
        &[
            "--scene",
            &c.scene,
            "--mesh",
            &c.mesh,
            "--bed",
            &c.bed,
            "-o",
            &c.f("run2"),
            "--until",
            "0.003",
            "--log-every",
            "0.001",
        ],
    );
    assert_eq!(r.0, 0, "{}", r.1);
    // The steady air solve, then the coupled steps with the simulated time.
    assert!(
        r.1.lines()
            .any(|l| l.starts_with("air (") && l.contains("residuals mass")),
        "{}",
        r.1
    );
    assert!(
        r.1.lines()
            .any(|l| l.starts_with("couple: ") && l.contains("ETA") && l.contains("t = ")),
        "{}",
        r.1
    );
    assert!(
        r.1.contains("nothing to resume") || !r.1.contains("resuming"),
        "{}",
        r.1
    );
    let _ = std::fs::remove_dir_all(&c.dir);
}
