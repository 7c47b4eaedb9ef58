//! Issue 2: the checkpoint reader refuses what it cannot trust, with a message and without a panic.

use snowdrift::checkpoint::{
    write_attr_u64, CheckpointError, CheckpointReader, CheckpointWriter, Provenance, Stage,
};
use snowdrift::mesh::{self, Grid};
use snowdrift::scene::Scene;
use std::path::{Path, PathBuf};

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snowdrift-ckpt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick() -> snowdrift::scene::LoadedScene {
    Scene::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.toml")).unwrap()
}

fn write_mesh(path: &Path) -> Grid {
    let s = quick();
    let grid = mesh::build_stepped_roof(&s.scene);
    let w = CheckpointWriter::create(path, Stage::Mesh, &Provenance::from_scene(&s)).unwrap();
    w.save(&grid).unwrap();
    w.commit().unwrap();
    grid
}

#[test]
fn round_trip_is_exact() {
    let d = tmpdir("rt");
    let p = d.join("mesh.h5");
    let grid = write_mesh(&p);
    let r = CheckpointReader::open(&p, &[Stage::Mesh]).unwrap();
    r.require_scene(&quick()).unwrap();
    let back: Grid = r.restore().unwrap();
    assert_eq!(back, grid);
}

#[test]
fn truncated_file_is_refused_without_panic() {
    let d = tmpdir("trunc");
    let p = d.join("mesh.h5");
    write_mesh(&p);
    let bytes = std::fs::read(&p).unwrap();
    for frac in [0.1, 0.5, 0.9] {
        let cut = d.join(format!("cut-{frac}.h5"));
        std::fs::write(&cut, &bytes[..(bytes.len() as f64 * frac) as usize]).unwrap();
        let r = std::panic::catch_unwind(|| {
            CheckpointReader::open(&cut, &[Stage::Mesh]).and_then(|r| r.restore::<Grid>())
        });
        let res = r.expect("no panic on a truncated file");
        let err = res.expect_err("truncated file refused");
        let msg = err.to_string();
        assert!(
            msg.contains(cut.file_name().unwrap().to_str().unwrap()),
            "{msg}"
        );
    }
}

#[test]
fn wrong_stage_version_and_missing_group_are_named() {
    let d = tmpdir("wrong");
    let p = d.join("mesh.h5");
    write_mesh(&p);
    match CheckpointReader::open(&p, &[Stage::Settle]) {
        Err(CheckpointError::WrongStage { found, .. }) => assert_eq!(found, "mesh"),
        other => panic!("expected WrongStage, got {:?}", other.err()),
    }
    let r = CheckpointReader::open(&p, &[Stage::Mesh]).unwrap();
    let e = r
        .group("particles")
        .expect_err("no particles group in a mesh file");
    assert!(e.to_string().contains("/particles"), "{e}");
    drop(r);

    let v2 = d.join("v2.h5");
    let s = quick();
    let w = CheckpointWriter::create(&v2, Stage::Mesh, &Provenance::from_scene(&s)).unwrap();
    w.root().delete_attr("schema_version").unwrap();
    write_attr_u64(w.root(), "schema_version", 2).unwrap();
    w.commit().unwrap();
    match CheckpointReader::open(&v2, &[Stage::Mesh]) {
        Err(CheckpointError::Version {
            found: 2,
            supported: 1,
            ..
        }) => {}
        other => panic!("expected Version error, got {:?}", other.err()),
    }

    let plain = d.join("plain.h5");
    hdf5::File::create(&plain).unwrap();
    let e = CheckpointReader::open(&plain, &[Stage::Mesh])
        .err()
        .unwrap();
    assert!(e.to_string().contains("not a snowdrift checkpoint"), "{e}");
}

#[test]
fn another_scene_is_refused_by_name() {
    let d = tmpdir("scene");
    let p = d.join("mesh.h5");
    write_mesh(&p);
    let other =
        Scene::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml"))
            .unwrap();
    let r = CheckpointReader::open(&p, &[Stage::Mesh]).unwrap();
    let e = r.require_scene(&other).expect_err("refused");
    let msg = e.to_string();
    assert!(
        msg.contains("quick") && msg.contains("tsuchiya2002-case1"),
        "{msg}"
    );
}

#[test]
fn abandoned_writer_leaves_no_file() {
    let d = tmpdir("abandon");
    let p = d.join("x.h5");
    {
        let s = quick();
        let _w = CheckpointWriter::create(&p, Stage::Mesh, &Provenance::from_scene(&s)).unwrap();
    }
    assert!(!p.exists() && !d.join("x.h5.tmp").exists());
}

#[test]
fn clock_and_diagnostics_round_trip() {
    use snowdrift::checkpoint::Clock;
    use snowdrift::diagnostics::TimeSeries;
    let d = tmpdir("diag");
    let p = d.join("c.h5");
    let clock = Clock {
        step: 123_456,
        time_s: 0.123456789,
        dt_s: 6.2e-6,
        coupling_counter: 2469,
    };
    let mut ts = TimeSeries::new(&[("time", "s"), ("kinetic_energy_mean", "J")]);
    ts.push(&[0.0, 1e-9]);
    ts.push(&[0.1, 3.5e-12]);
    let s = quick();
    let w = CheckpointWriter::create(&p, Stage::Settle, &Provenance::from_scene(&s)).unwrap();
    w.save(&clock).unwrap();
    w.save(&ts).unwrap();
    w.commit().unwrap();
    let r = CheckpointReader::open(&p, &[Stage::Settle]).unwrap();
    assert_eq!(r.restore::<Clock>().unwrap(), clock);
    let back: TimeSeries = r.restore().unwrap();
    assert_eq!(back, ts);
    ts.write_csv(&d.join("diag.csv")).unwrap();
    let csv = std::fs::read_to_string(d.join("diag.csv")).unwrap();
    assert!(
        csv.starts_with("time [s],kinetic_energy_mean [J]\n") && csv.lines().count() == 3,
        "{csv}"
    );
}
