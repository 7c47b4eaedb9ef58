//! snowdrift-calibrate end to end on four synthetic runs whose mean particle energy follows a
//! known power law v = a E^b n^c (Eq. 34): the fit must recover a, b, c, and the stage must
//! write calibration.toml, calibration.csv and the charts; bad runs exit 2.

use snowdrift::checkpoint::{save_dem, CheckpointWriter, Clock, Provenance, Stage};
use snowdrift::dem::blowup::KeMonitor;
use snowdrift::dem::{DemRng, DemState, PairContacts, Particles, WallContacts};
use snowdrift::diagnostics::TimeSeries;
use snowdrift::scene::{LoadedScene, Scene};
use snowdrift::stages::calibrate::{run_name, window_mean};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// libhdf5 opens files without close-on-exec: a stage spawned by one test while another test
/// has a file open would inherit that descriptor and its lock, and the other test's stage
/// could then not open the file. Writing files and running stages take turns on this lock.
static HDF5_TURN: Mutex<()> = Mutex::new(());

fn turn() -> std::sync::MutexGuard<'static, ()> {
    HDF5_TURN.lock().unwrap_or_else(|e| e.into_inner())
}

const A: f64 = 4.0e4;
const B: f64 = 0.5;
const C: f64 = 0.1;
const N0: f64 = 1000.0;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_snowdrift-calibrate")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("stage-calibrate-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.toml")
}

/// quick.toml with another inlet speed, input mode and inflow rate.
fn run_scene(dir: &Path, v: f64, n: f64, mode: u8) -> LoadedScene {
    let mut text = std::fs::read_to_string(quick_path())
        .unwrap()
        .replace(
            "reference_speed_m_s = 24.0",
            &format!("reference_speed_m_s = {v:?}"),
        )
        .replace(
            "input_mode = 1",
            &format!("input_mode = {mode}\ninflow_rate_per_s = {n:?}"),
        );
    if mode == 3 {
        text = text.replace("initial_depth_m = 0.02", "initial_depth_m = 0.0");
    }
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    Scene::load(&p).unwrap()
}

/// Eq. (34) inverted: the energy that gives speed v at rate n.
fn energy(v: f64, n: f64) -> f64 {
    (v / (A * n.powf(C))).powf(1.0 / B)
}

fn write_ckpt(path: &Path, scene: &LoadedScene, e: f64, has_bed: bool, t_end: f64) {
    let _turn = turn();
    let w = CheckpointWriter::create(path, Stage::Couple, &Provenance::from_scene(scene)).unwrap();
    let mut p = Particles::default();
    for i in 0..20 {
        p.push([1.6 + 0.003 * i as f64, 0.0015, 0.3015], 0.0015, 30.0, 0);
    }
    save_dem(
        &w,
        &DemState {
            particles: p,
            pair_contacts: PairContacts::default(),
            wall_contacts: WallContacts::default(),
            rng: DemRng::new(3, 0).export(),
            step: 10_000,
            time_s: t_end,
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
        step: 10_000,
        time_s: t_end,
        dt_s: 1e-5,
        coupling_counter: 200,
    })
    .unwrap();
    let mut ts = TimeSeries::new(&[
        ("time", "s"),
        ("particles_on_roof", "1"),
        ("particles_airborne", "1"),
        ("particles_removed", "1"),
        ("particles_inserted", "1"),
        ("ke_mean_j", "J"),
        ("u_max_m_s", "m/s"),
        ("alpha_f_min", "1"),
        ("momentum_imbalance_rel", "1"),
    ]);
    let n0 = if has_bed { N0 } else { 0.0 };
    for j in 0..=20 {
        let t = t_end * j as f64 / 20.0;
        // A start-up transient (3x the energy) in the first 40 % of the run, left out by the
        // default 50 % analysis window.
        let ke = if t < 0.4 * t_end { 3.0 * e } else { e };
        ts.push(&[t, n0 + 10.0 * j as f64, 5.0, 0.0, 0.0, ke, 20.0, 0.5, 1e-12]);
    }
    w.save(&ts).unwrap();
    w.commit().unwrap();
}

/// (v_b m/s, n_tC 1/s, input mode)
const RUNS: [(f64, f64, u8); 4] = [
    (12.0, 500.0, 3),
    (24.0, 5000.0, 3),
    (15.0, 10000.0, 2),
    (20.0, 2000.0, 2),
];

fn make_runs(d: &Path) -> Vec<PathBuf> {
    RUNS.iter()
        .enumerate()
        .map(|(k, &(v, n, mode))| {
            let dir = d.join(format!("run{}", k + 1));
            std::fs::create_dir_all(&dir).unwrap();
            let s = run_scene(&dir, v, n, mode);
            // An older checkpoint with other energies: the latest must be the one used.
            write_ckpt(
                &dir.join("ckpt-0000005000.h5"),
                &s,
                10.0 * energy(v, n),
                mode != 3,
                0.05,
            );
            write_ckpt(
                &dir.join("ckpt-0000010000.h5"),
                &s,
                energy(v, n),
                mode != 3,
                0.1,
            );
            dir
        })
        .collect()
}

fn run(args: &[String]) -> (i32, String, String) {
    let _turn = turn();
    let out = Command::new(bin())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn args(scene: &Path, runs: &[PathBuf], out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a = vec![
        "--scene".to_string(),
        scene.display().to_string(),
        "--runs".into(),
    ];
    a.extend(runs.iter().map(|r| r.display().to_string()));
    a.extend(["-o".to_string(), out.display().to_string()]);
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

#[test]
fn stage_calibrate_window_mean_is_a_time_average() {
    // v = t on [0, 1]: the mean over the last half is 0.75 (trapezoids are exact on a line).
    let t: Vec<f64> = (0..=10).map(|j| j as f64 / 10.0).collect();
    let m = window_mean(&t, &t, 0.5).unwrap();
    assert!((m - 0.75).abs() < 1e-12, "{m}");
    let m = window_mean(&t, &t, 1.0).unwrap();
    assert!((m - 0.5).abs() < 1e-12, "{m}");
    assert!(window_mean(&[0.0, 0.0], &[1.0, 1.0], 0.5).is_err());
}

#[test]
fn stage_calibrate_recovers_power_law() {
    let d = tmpdir("fit");
    let runs = make_runs(&d);
    let out = d.join("out");
    let (code, stdout, stderr) = run(&args(
        &quick_path(),
        &runs,
        &out,
        &["--target-rate", "1000"],
    ));
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    println!("{stdout}");
    let cal: toml::Value =
        toml::from_str(&std::fs::read_to_string(out.join("calibration.toml")).unwrap()).unwrap();
    let fit = &cal["fit"];
    let (a, b, c) = (
        fit["a"].as_float().unwrap(),
        fit["b"].as_float().unwrap(),
        fit["c"].as_float().unwrap(),
    );
    println!("fit a {a:.6e} (true {A:e}), b {b:.8} ({B}), c {c:.8} ({C})");
    assert!((a / A - 1.0).abs() < 1e-6, "a {a}");
    assert!((b - B).abs() < 1e-8, "b {b}");
    assert!((c - C).abs() < 1e-8, "c {c}");
    // Target: keep the energy of the lowest-rate run (12 m/s at 500/s) at 1000/s:
    // v = 12 (1000/500)^0.1.
    let v = cal["target"]["inlet_speed_m_s"].as_float().unwrap();
    let expect = 12.0 * 2.0f64.powf(C);
    println!("compensated v_b {v:.6} m/s, expected {expect:.6}");
    assert!((v - expect).abs() < 1e-6 * expect);
    // Per-run bookkeeping: n_C from the last diagnostics row, T_N from the Case 1 storm with
    // n0/h0 = 1000 / 0.02 m particles per metre: T_N = n_C / (0.1 m / 24 h * 5e4 /m).
    let runs_t = cal["runs"].as_array().unwrap();
    assert_eq!(runs_t.len(), 4);
    let r1 = &runs_t[0];
    let n_c = r1["input"]["n_c"].as_float().unwrap();
    assert_eq!(n_c, 200.0);
    let t_n = r1["t_n_s"].as_float().unwrap();
    let t_n_expect = 200.0 / (0.1 / 86400.0 * N0 / 0.02);
    assert!(
        (t_n / t_n_expect - 1.0).abs() < 1e-9,
        "T_N {t_n} vs {t_n_expect}"
    );
    // calibration.csv: the header and one row per sweep point, fitted speeds equal to the inputs.
    let csv = std::fs::read_to_string(out.join("calibration.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("input_mode"))
        .map(|l| l.split(',').take(6).map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert!(r[0] == 2.0 || r[0] == 3.0, "input mode {}", r[0]);
        assert!(
            (r[4] - r[1]).abs() < 1e-5 * r[1],
            "fitted {} vs {}",
            r[4],
            r[1]
        );
    }
    // Two points per mode: no per-mode fit, and the report says why.
    let by_mode = cal["fits_by_mode"].as_array().unwrap();
    assert_eq!(by_mode.len(), 2);
    assert!(by_mode[0]["note"]
        .as_str()
        .unwrap()
        .contains("need at least 3"));
    for f in [
        "calibration-rate.svg",
        "calibration-rate.png",
        "calibration-speed.svg",
        "calibration-speed.png",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    // The printed scene figures: quick.toml, h0 = 20 mm -> n_C = 1000, T_N = 0.2 x 24 h.
    assert!(stdout.contains("Eq. (25)"), "{stdout}");
    assert!(stdout.contains("n_C = 1000"), "{stdout}");
    assert!(stdout.contains("T_N = n_C/n_tN = 4.80 h"), "{stdout}");
    assert!(stdout.contains("input mode 1 has no inflow"), "{stdout}");
    assert!(
        stdout.contains("Table 3 bookkeeping") && stdout.contains("INCONSISTENT"),
        "{stdout}"
    );
}

#[test]
fn stage_calibrate_bad_runs_exit_2() {
    let d = tmpdir("bad");
    let runs = make_runs(&d);
    let out = d.join("out");
    // Dry run: prints, writes nothing.
    let (code, stdout, stderr) = run(&args(&quick_path(), &runs, &out, &["--dry-run"]));
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("dry run"), "{stdout}");
    assert!(!out.join("calibration.toml").exists());
    // An empty run directory.
    let empty = d.join("empty-run");
    std::fs::create_dir_all(&empty).unwrap();
    let mut with_empty = runs.clone();
    with_empty.push(empty);
    let (code, _, err) = run(&args(&quick_path(), &with_empty, &out, &[]));
    println!("empty: {err}");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("empty-run") && err.contains("ckpt-"), "{err}");
    // A run of another building.
    let other = d.join("other-building");
    std::fs::create_dir_all(&other).unwrap();
    let text = std::fs::read_to_string(quick_path())
        .unwrap()
        .replace("lower_roof_length_m = 0.9", "lower_roof_length_m = 1.2");
    std::fs::write(other.join("scene.toml"), text).unwrap();
    let s = Scene::load(other.join("scene.toml")).unwrap();
    write_ckpt(&other.join("ckpt-0000000010.h5"), &s, 1e-7, true, 0.1);
    let mut with_other = runs.clone();
    with_other.push(other);
    let (code, _, err) = run(&args(&quick_path(), &with_other, &out, &[]));
    println!("other building: {err}");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("lower_roof_length_m") && err.contains("ckpt-0000000010.h5"),
        "{err}"
    );
    // A target with too few runs with inflow to fit Eq. (34).
    let (code, _, err) = run(&args(
        &quick_path(),
        &runs[..2],
        &out,
        &["--target-rate", "100"],
    ));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("at least 3"), "{err}");
    assert!(!out.join("calibration.toml").exists());
}

#[test]
fn stage_calibrate_target_run_and_run_names() {
    assert_eq!(
        run_name(Path::new("out/calibrate/m2-v12-n2000/run")),
        "m2-v12-n2000"
    );
    assert_eq!(run_name(Path::new("out/sweep/run3")), "run3");
    let d = tmpdir("target-run");
    let mut runs = make_runs(&d);
    // A sweep run that blew up: reported and left out, not an error.
    let bad = d.join("m3-v24-n8000").join("run");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(
        bad.join("failed"),
        "\nsnowdrift-couple: error: DEM step 3853: overlap / radius = 1.0087e-1 exceeds the limit\n",
    )
    .unwrap();
    runs.push(bad);
    let out = d.join("out");
    // Keep the energy of run3 (15 m/s at 10,000/s) at 1000/s: v = 15 (1000/10000)^0.1.
    let (code, stdout, stderr) = run(&args(
        &quick_path(),
        &runs,
        &out,
        &["--target-rate", "1000", "--target-run", "run3"],
    ));
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    let cal: toml::Value =
        toml::from_str(&std::fs::read_to_string(out.join("calibration.toml")).unwrap()).unwrap();
    let v = cal["target"]["inlet_speed_m_s"].as_float().unwrap();
    let expect = 15.0 * 0.1f64.powf(C);
    println!("compensated v_b {v:.6} m/s, expected {expect:.6}");
    assert!((v - expect).abs() < 1e-6 * expect);
    assert_eq!(cal["target"]["fit"].as_str(), Some("all points"));
    let failed = cal["failed_runs"].as_array().unwrap();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["name"].as_str(), Some("m3-v24-n8000"));
    assert!(failed[0]["reason"]
        .as_str()
        .unwrap()
        .contains("overlap / radius"));
    assert!(stdout.contains("m3-v24-n8000: LEFT OUT"), "{stdout}");
    assert_eq!(cal["runs"].as_array().unwrap().len(), 4);
    let (code, _, err) = run(&args(
        &quick_path(),
        &runs,
        &out,
        &["--target-rate", "1000", "--target-run", "run9"],
    ));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--target-run run9: no such run (have: run1, run2, run3, run4)"),
        "{err}"
    );
}

/// `--storm-depth-m` / `--storm-hours`: each run's simulated seconds against hours of the given
/// storm (T_N = n_C / n_tN, Eq. 27, n_tN = depth rate x n0/h0): twice the depth in the same
/// hours halves T_N, twice the hours doubles it; one without the other is refused.
#[test]
fn stage_calibrate_states_the_storm_hours_of_each_run() {
    let d = tmpdir("storm");
    let runs = make_runs(&d);
    let out = d.join("out");
    let hours = |extra: &[&str]| -> f64 {
        let mut a = vec!["--dry-run"];
        a.extend_from_slice(extra);
        let (code, stdout, stderr) = run(&args(&quick_path(), &runs, &out, &a));
        assert_eq!(code, 0, "{stderr}");
        let line = stdout
            .lines()
            .find(|l| l.trim_start().starts_with("run1:") && l.contains("stand for"))
            .unwrap_or_else(|| panic!("{stdout}"));
        println!("{line}");
        let h: f64 = line
            .split("stand for ")
            .nth(1)
            .and_then(|t| t.split(" h").next())
            .and_then(|t| t.trim().parse().ok())
            .unwrap();
        assert!(line.contains("+-"), "{line}");
        h
    };
    let base = hours(&[]);
    let deep = hours(&["--storm-depth-m", "0.2", "--storm-hours", "24"]);
    let long = hours(&["--storm-depth-m", "0.1", "--storm-hours", "48"]);
    assert!(base > 0.0);
    assert!((deep / base - 0.5).abs() < 0.01, "{deep} vs {base}");
    assert!((long / base - 2.0).abs() < 0.01, "{long} vs {base}");
    let (code, _, err) = run(&args(&quick_path(), &runs, &out, &["--storm-hours", "12"]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--storm-hours needs --storm-depth-m"), "{err}");
    let (code, _, err) = run(&args(
        &quick_path(),
        &runs,
        &out,
        &["--storm-depth-m=-1", "--storm-hours", "12"],
    ));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--storm-depth-m -1: allowed values are > 0 [m]"),
        "{err}"
    );
}

/// With --records, every run read from its checkpoint leaves a record; once the run folders
/// are gone the fit reads the records and writes the same calibration; a record of another
/// averaging window is refused with exit 2, naming the file and the key. `record` writes one
/// run's record alone (what `make calibrate CAL_RECORDS=...` does after each point).
#[test]
fn stage_calibrate_reads_runs_from_their_records_when_their_folders_are_gone() {
    let d = tmpdir("records");
    let runs = make_runs(&d);
    let rec = d.join("records");
    let out1 = d.join("out1");
    let rec_arg = ["--records", rec.to_str().unwrap(), "--target-rate", "10000"];
    let (code, _, err) = run(&args(&quick_path(), &runs, &out1, &rec_arg));
    assert_eq!(code, 0, "{err}");
    for k in 1..=RUNS.len() {
        assert!(rec.join(format!("run{k}.json")).exists(), "run{k}");
    }
    let first = std::fs::read_to_string(out1.join("calibration.toml")).unwrap();
    // The folders go, but for the last run's, which is read again from its checkpoint.
    let last = runs.last().unwrap();
    let rec_last = std::fs::read_to_string(rec.join(format!("run{}.json", RUNS.len()))).unwrap();
    for r in &runs[..runs.len() - 1] {
        std::fs::remove_dir_all(r).unwrap();
    }
    std::fs::remove_file(rec.join(format!("run{}.json", RUNS.len()))).unwrap();
    let (code, _, err) = run(&[
        "record".to_string(),
        "--scene".into(),
        quick_path().display().to_string(),
        "--run".into(),
        last.display().to_string(),
        "-o".into(),
        rec.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let again = std::fs::read_to_string(rec.join(format!("run{}.json", RUNS.len()))).unwrap();
    let body = |t: &str| -> String {
        t.lines()
            .filter(|l| !l.contains("\"written\"") && !l.contains("\"producer\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&rec_last), body(&again));
    let out2 = d.join("out2");
    let (code, _, err) = run(&args(&quick_path(), &runs, &out2, &rec_arg));
    assert_eq!(code, 0, "{err}");
    let second = std::fs::read_to_string(out2.join("calibration.toml")).unwrap();
    assert_eq!(first, second, "the fit from the records differs");
    // Another window: the records of the gone runs are refused.
    let (code, _, err) = run(&args(
        &quick_path(),
        &runs,
        &d.join("out3"),
        &[&rec_arg[..], &["--window-fraction", "0.3"]].concat(),
    ));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run1.json") && err.contains("window_fraction = 0.5"),
        "{err}"
    );
}
