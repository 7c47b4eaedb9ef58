//! The `make calibrate` sweep: the plan file's grid, the point scenes (the base scene with only
//! the sweep's keys changed), unchanged files left alone on a second write, a clear error for
//! every kind of bad plan, and the relabelling of the shared settled bed for a point.

use snowdrift::calibration::rebase::{first_difference, rebase};
use snowdrift::calibration::sweep::SweepPlan;
use snowdrift::checkpoint::{
    read_attr_str, save_dem, CheckpointReader, CheckpointWriter, Clock, Provenance, Stage,
};
use snowdrift::dem::blowup::KeMonitor;
use snowdrift::dem::{DemRng, DemState, PairContacts, Particles, WallContacts};
use snowdrift::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// libhdf5 opens files without close-on-exec: checkpoint writes and spawned stages take turns.
static HDF5_TURN: Mutex<()> = Mutex::new(());

fn turn() -> std::sync::MutexGuard<'static, ()> {
    HDF5_TURN.lock().unwrap_or_else(|e| e.into_inner())
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("calibration-sweep-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The plan's paths are relative to the repository root, as `make` runs it.
fn in_root<T>(f: impl FnOnce() -> T) -> T {
    static CWD: Mutex<()> = Mutex::new(());
    let _g = CWD.lock().unwrap_or_else(|e| e.into_inner());
    std::env::set_current_dir(root()).unwrap();
    f()
}

const GOOD: &str = r#"
[sweep]
base_scene = "pipelines/quick.toml"
inlet_speeds_m_s = [12.0, 18.0]
inflow_rates_per_s = [2000.0, 8000.0]
input_modes = [2, 3]
end_time_s = 0.03
checkpoint_interval_s = 0.01
target_rate_per_s = 5000.0
"#;

fn parse(text: &str) -> Result<SweepPlan, String> {
    in_root(|| SweepPlan::parse(text, Path::new("plan-under-test.toml")).map_err(|e| e.to_string()))
}

#[test]
fn calibration_sweep_plans_of_make_calibrate_are_valid() {
    // The quick scene's (the default CAL_PLAN) and the paper's roof (issue 26).
    for plan in [
        "pipelines/calibrate/quick.toml",
        "pipelines/calibrate/roof-cg2.toml",
    ] {
        check_plan(plan);
    }
}

fn check_plan(plan: &str) {
    let p = in_root(|| SweepPlan::load(plan)).unwrap();
    for q in &p.points {
        let text = p.point_scene(q).unwrap();
        Scene::parse(&text, Path::new(&q.id)).unwrap_or_else(|e| panic!("{plan} {}: {e}", q.id));
    }
    let s = &p.spec;
    let n = s.inlet_speeds_m_s.len() * s.inflow_rates_per_s.len() * s.input_modes.len();
    assert_eq!(p.points.len(), n);
    assert!(n >= 6, "{n} points: too few for a 3-parameter fit per mode");
    let target = s
        .target_run
        .as_deref()
        .expect("the plan names its target run");
    assert!(p.points.iter().any(|q| q.id == target));
    println!(
        "{plan}: {} points, end {} s, ids {:?}",
        n,
        s.end_time_s,
        p.points.iter().map(|q| &q.id).collect::<Vec<_>>()
    );
}

#[test]
fn calibration_sweep_point_scenes_differ_from_base_only_in_sweep_keys() {
    let p = parse(GOOD).unwrap();
    assert_eq!(p.points.len(), 8);
    assert_eq!(p.points[0].id, "m2-v12-n2000");
    assert_eq!(p.points[7].id, "m3-v18-n8000");
    let base: toml::Value = toml::from_str(&p.base_text).unwrap();
    for q in &p.points {
        let text = p.point_scene(q).unwrap();
        let scene = Scene::parse(&text, Path::new(&q.id)).unwrap();
        assert_eq!(scene.inlet.reference_speed_m_s, q.inlet_speed_m_s);
        assert_eq!(scene.couple.input_mode, q.input_mode);
        assert_eq!(scene.couple.inflow_rate_per_s, q.inflow_rate_per_s);
        assert_eq!(scene.couple.end_time_s, 0.03);
        assert_eq!(scene.couple.checkpoint_interval_s, 0.01);
        // Every other key is the base's: strip the sweep keys from both and compare.
        let mut v: toml::Value = toml::from_str(&text).unwrap();
        let mut b = base.clone();
        for doc in [&mut v, &mut b] {
            let t = doc.as_table_mut().unwrap();
            t.get_mut("inlet")
                .and_then(|x| x.as_table_mut())
                .map(|x| x.remove("reference_speed_m_s"));
            if let Some(c) = t.get_mut("couple").and_then(|x| x.as_table_mut()) {
                for k in [
                    "input_mode",
                    "inflow_rate_per_s",
                    "end_time_s",
                    "checkpoint_interval_s",
                ] {
                    c.remove(k);
                }
            }
            if q.input_mode == 3 {
                t.get_mut("settle")
                    .and_then(|x| x.as_table_mut())
                    .map(|x| x.remove("initial_depth_m"));
            }
        }
        assert_eq!(v, b, "point {} changes a key outside the sweep's", q.id);
        let h0 = scene.settle.initial_depth_m;
        assert_eq!(h0 == 0.0, q.input_mode == 3, "{}: h0 {h0}", q.id);
    }
}

#[test]
fn calibration_sweep_second_write_touches_nothing() {
    let d = tmpdir("write");
    let p = parse(GOOD).unwrap();
    let first = p.write(&d).unwrap();
    // points.mk, the base scene and one scene per point.
    assert_eq!(first.len(), 2 + p.points.len());
    let mk = std::fs::read_to_string(d.join("points.mk")).unwrap();
    assert!(mk.contains("CAL_POINTS_M2 := m2-v12-n2000 m2-v12-n8000 m2-v18-n2000 m2-v18-n8000\n"));
    assert!(mk.contains("CAL_TARGET_RATE := 5000\n"), "{mk}");
    let stamp = std::fs::metadata(d.join("m3-v18-n2000/scene.toml"))
        .unwrap()
        .modified()
        .unwrap();
    let second = p.write(&d).unwrap();
    assert!(second.is_empty(), "rewrote {second:?}");
    let again = std::fs::metadata(d.join("m3-v18-n2000/scene.toml"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(stamp, again);
    // The base copy keeps the base's fingerprint: its bed is the validation chain's.
    let a = Scene::load(d.join("base/scene.toml")).unwrap();
    let b = Scene::load(root().join("pipelines/quick.toml")).unwrap();
    assert_eq!(a.hash(), b.hash());
}

/// Each bad plan and the words its message must hold (file, key, value, what is allowed).
#[test]
fn calibration_sweep_bad_plans_name_file_key_value_and_allowed() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "input_modes = [2, 3]",
            "input_modes = [1, 3]",
            &["input_modes = [1, 3]", "allowed modes are 2", "1 is not"],
        ),
        (
            "inlet_speeds_m_s = [12.0, 18.0]",
            "inlet_speeds_m_s = [12.0, -18.0]",
            &["inlet_speeds_m_s = [12, -18]", "> 0 [m/s]"],
        ),
        (
            "inlet_speeds_m_s = [12.0, 18.0]",
            "inlet_speeds_m_s = [12.0, 12.0]",
            &["inlet_speeds_m_s", "distinct"],
        ),
        (
            "inflow_rates_per_s = [2000.0, 8000.0]",
            "inflow_rates_per_s = [2000.0]",
            &["inflow_rates_per_s = [2000]", "at least 2 rates"],
        ),
        (
            "end_time_s = 0.03",
            "end_time_s = 0.0",
            &["end_time_s = 0", "> 0 [s]"],
        ),
        (
            "checkpoint_interval_s = 0.01",
            "checkpoint_interval_s = 0.5",
            &["checkpoint_interval_s = 0.5", "<= end_time_s = 0.03"],
        ),
        (
            "target_rate_per_s = 5000.0",
            "target_rate_per_s = 5000.0\ntarget_run = \"m4-v12-n2000\"",
            &["target_run = \"m4-v12-n2000\"", "m2-v12-n2000"],
        ),
        (
            "target_rate_per_s = 5000.0",
            "target_rate_per_s = 5000.0\nwindow_fraction = 1.5",
            &["window_fraction = 1.5", "(0, 1]"],
        ),
        (
            "base_scene = \"pipelines/quick.toml\"",
            "base_scene = \"pipelines/nonexistent.toml\"",
            &["base_scene = \"pipelines/nonexistent.toml\"", "valid scene"],
        ),
        (
            "inlet_speeds_m_s = [12.0, 18.0]",
            "inlet_speeds_m_s = [12.0, 180.0]",
            &[
                "inlet_speeds_m_s = [12, 180]",
                "m2-v180-n2000",
                "inlet.reference_speed_m_s",
                "[0, 100]",
            ],
        ),
        (
            "end_time_s = 0.03",
            "end_time = 0.03",
            &["line 7", "unknown key `end_time`", "end_time_s"],
        ),
        (
            "end_time_s = 0.03",
            "end_time_s = \"0.03\"",
            &["line 7", "invalid type"],
        ),
    ];
    for (from, to, words) in cases {
        assert!(GOOD.contains(from), "{from}");
        let e = parse(&GOOD.replace(from, to)).expect_err(to);
        assert!(e.starts_with("plan-under-test.toml: "), "{to}: {e}");
        for w in *words {
            assert!(e.contains(w), "{to}: message lacks {w:?}: {e}");
        }
        println!("{to:?} -> {e}");
    }
}

#[test]
fn calibration_sweep_cli_refuses_a_bad_plan_with_exit_2() {
    let d = tmpdir("cli");
    let plan = d.join("bad.toml");
    std::fs::write(
        &plan,
        GOOD.replace("input_modes = [2, 3]", "input_modes = [1]"),
    )
    .unwrap();
    let _t = turn();
    let out = Command::new(env!("CARGO_BIN_EXE_snowdrift-calibrate"))
        .current_dir(root())
        .args(["sweep", "--plan"])
        .arg(&plan)
        .arg("-o")
        .arg(d.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.toml: [sweep] input_modes = [1]"), "{err}");
    assert!(!d.join("out").exists(), "a refused plan must write nothing");
}

fn write_bed(path: &Path, scene: &snowdrift::scene::LoadedScene, stage: Stage) {
    let _t = turn();
    let w = CheckpointWriter::create(path, stage, &Provenance::from_scene(scene)).unwrap();
    let mut p = Particles::default();
    for i in 0..30 {
        p.push([1.6 + 0.003 * i as f64, 0.0015, 0.3015], 0.0015, 30.0, 0);
    }
    save_dem(
        &w,
        &DemState {
            particles: p,
            pair_contacts: PairContacts::default(),
            wall_contacts: WallContacts::default(),
            rng: DemRng::new(3, 0).export(),
            step: 4000,
            time_s: 0.018,
            removed: 0,
            forces_valid: false,
            ke_monitor: KeMonitor::new(),
            neighbour_reference: None,
            neighbour_reference_skin: None,
            neighbour_relisted: 0,
        },
    )
    .unwrap();
    w.save(&Clock {
        step: 4000,
        time_s: 0.018,
        dt_s: 4.5e-6,
        coupling_counter: 0,
    })
    .unwrap();
    w.commit().unwrap();
}

#[test]
fn calibration_sweep_rebase_relabels_the_base_bed_for_a_mode2_point_only() {
    let d = tmpdir("rebase");
    let p = parse(GOOD).unwrap();
    p.write(&d).unwrap();
    let base = Scene::load(d.join("base/scene.toml")).unwrap();
    let bed = d.join("base/bed.h5");
    write_bed(&bed, &base, Stage::Settle);
    let m2 = Scene::load(d.join("m2-v18-n8000/scene.toml")).unwrap();
    let out = d.join("m2-v18-n8000/bed.h5");
    {
        let _t = turn();
        rebase(&bed, &m2, &out).unwrap();
        let r = CheckpointReader::open(&out, &[Stage::Settle]).unwrap();
        r.require_scene(&m2).unwrap();
        assert!(r.require_scene(&base).is_err());
        let parent = read_attr_str(r.root(), "parent").unwrap();
        assert!(parent.contains("base/bed.h5 sha256:"), "{parent}");
        // The particles are the source's, bit for bit.
        let a = snowdrift::checkpoint::restore_dem(&r).unwrap();
        let src = CheckpointReader::open(&bed, &[Stage::Settle]).unwrap();
        let b = snowdrift::checkpoint::restore_dem(&src).unwrap();
        assert_eq!(a.particles.pos, b.particles.pos);
        assert_eq!(a.particles.len(), 30);
    }
    // Mode 3 has no bed: its h0 = 0 differs in [settle], which the settle stage reads.
    let m3 = Scene::load(d.join("m3-v18-n8000/scene.toml")).unwrap();
    let e = {
        let _t = turn();
        rebase(&bed, &m3, &d.join("m3-v18-n8000/bed.h5")).unwrap_err()
    };
    assert!(
        e.contains("[settle] initial_depth_m = 0.02 (source) vs 0.0 (target)"),
        "{e}"
    );
    assert!(!d.join("m3-v18-n8000/bed.h5").exists());
    assert_eq!(
        first_difference(&base.scene, &m2.scene, &["inlet"]).unwrap(),
        "[inlet] reference_speed_m_s = 24.0 (source) vs 18.0 (target)"
    );
    // A coupled run's state depends on [couple] too: never relabelled.
    let ck = d.join("ckpt.h5");
    write_bed(&ck, &base, Stage::Couple);
    let e = {
        let _t = turn();
        rebase(&ck, &m2, &d.join("x.h5")).unwrap_err()
    };
    assert!(e.contains("stage couple") || e.contains("expected"), "{e}");
}
