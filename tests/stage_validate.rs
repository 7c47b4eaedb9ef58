//! snowdrift-validate end to end on the files the profile and coupled stages write (metrics.json,
//! profile.csv, fluid.json, diagnostics.csv), built here by hand: a drift like the paper's passes,
//! each defect fails with exit 1 and names its criterion, a missing file is exit 2, and the run-on
//! loop's `next` asks for the end time, then extensions, then stops at the cap or when stable.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CASE1_SCENE: &str = "pipelines/tsuchiya2002.toml";
const CASE1_CRITERIA: &str = "pipelines/tsuchiya2002.criteria.toml";

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_snowdrift-validate")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("stage-validate-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("run")).unwrap();
    std::fs::create_dir_all(d.join("profile")).unwrap();
    d
}

/// The drift: s/S_d rising to x/H 2.75, a pit over the last two bins; snapshots every 0.1 s up to
/// `t_end`, identical from 0.8 s on (stable), different before.
fn write_run(dir: &Path, t_end: f64, on_roof_end: u64, vortex_with_snow: f64) {
    let x: Vec<f64> = (0..30).map(|j| 0.05 + 0.1 * j as f64).collect();
    let s: Vec<f64> = x
        .iter()
        .map(|&x| if x < 2.8 { 0.5 + 0.6 * x / 2.5 } else { 0.6 })
        .collect();
    let mut csv = String::from("# synthetic\nx_m,x_over_h,s_m,s_over_sd,surface_m\n");
    for (a, b) in x.iter().zip(&s) {
        csv += &format!("{},{a},{},{b},{}\n", 8.0 + 0.9 * a, 0.1 * b, 0.1 * b);
    }
    std::fs::write(dir.join("profile/profile.csv"), csv).unwrap();
    let smax = s.iter().cloned().fold(0.0, f64::max);
    let final_norm: Vec<f64> = s.iter().map(|v| v / smax).collect();
    let n = (t_end / 0.1).round() as usize;
    let times: Vec<f64> = (0..=n).map(|j| 0.1 * j as f64).collect();
    let evo: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            if t >= 0.8 - 1e-9 {
                final_norm.clone()
            } else {
                vec![1.0; x.len()]
            }
        })
        .collect();
    let metrics = serde_json::json!({
        "end_bins": 2,
        "evolution_times_s": times,
        "evolution_s_over_smax": evo,
        "peak_s_over_sd": 1.16,
    });
    std::fs::write(dir.join("profile/metrics.json"), metrics.to_string()).unwrap();
    let zone = |a: f64, b: f64, m: f64| {
        serde_json::json!({"start_x_over_h": a, "end_x_over_h": b, "min_u_over_u0": m,
                           "min_at_x_over_h": 0.5 * (a + b)})
    };
    let rec = |bubble: serde_json::Value, vortex: serde_json::Value| {
        serde_json::json!({"probe_height_over_h": 0.05, "zones": [bubble.clone(), vortex.clone()],
                           "leading_edge_bubble": bubble, "step_vortex": vortex, "merged": false})
    };
    let fluid = serde_json::json!({
        "recirculation_with_snow": rec(zone(0.1, 0.5, -0.1), zone(2.6, 3.0, vortex_with_snow)),
        "recirculation_without_snow": rec(zone(0.1, 0.8, -0.2), zone(2.4, 3.0, -0.09)),
    });
    std::fs::write(dir.join("profile/fluid.json"), fluid.to_string()).unwrap();
    let n0 = 126_920u64;
    let mut d = String::from(
        "time [s],particles_on_roof [1],particles_airborne [1],particles_removed [1],\
         particles_inserted [1],momentum_imbalance_rel [1]\n",
    );
    d += &format!("0,{n0},0,0,0,0\n");
    d += &format!(
        "{t_end},{on_roof_end},1000,{},0,1e-15\n",
        n0 - on_roof_end - 1000
    );
    std::fs::write(dir.join("run/diagnostics.csv"), d).unwrap();
}

fn report(dir: &Path) -> Output {
    Command::new(bin())
        .current_dir(root())
        .args([
            "report",
            "--scene",
            CASE1_SCENE,
            "--criteria",
            CASE1_CRITERIA,
        ])
        .arg("--run")
        .arg(dir.join("run"))
        .arg("--profile")
        .arg(dir.join("profile"))
        .arg("--ladder")
        .arg(dir.join("ladder"))
        .arg("-o")
        .arg(dir.join("validation"))
        .output()
        .unwrap()
}

fn next(dir: &Path) -> String {
    let o = Command::new(bin())
        .current_dir(root())
        .args(["next", "--scene", CASE1_SCENE, "--criteria", CASE1_CRITERIA])
        .arg("--profile")
        .arg(dir.join("profile"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap().trim().to_string()
}

#[test]
fn a_paper_like_drift_passes_and_the_report_holds_every_criterion() {
    let d = tmpdir("pass");
    write_run(&d, 1.2, 124_000, -0.05);
    let o = report(&d);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let md = std::fs::read_to_string(d.join("validation/report.md")).unwrap();
    assert!(md.contains("## Result: PASS"), "{md}");
    for id in 0..=5 {
        assert!(
            md.contains(&format!("| {id} | ")),
            "criterion {id} missing:\n{md}"
        );
    }
    assert!(
        md.contains("stable from t = 0.900 s (paper: 1.0 s)"),
        "{md}"
    );
    // The drift appears between the 0.7 s and 0.8 s snapshots. The 0.2 s windows on either side
    // of 0.9 s, (0.7, 0.9] and (0.9, 1.1], are the first pair with the drift in every snapshot
    // (0.8, 0.9 and 1.0, 1.1): stable from 0.9 s, by window means.
    assert!(md.contains("(0.2 s means)"), "{md}");
    assert!(
        !md.contains("Why not"),
        "a passing (3) needs no diagnosis:\n{md}"
    );
    assert!(md.contains("124000 on the roof (-0.6 %)"), "{md}");
    assert!(md.contains("No records"), "empty ladder not said:\n{md}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("validation/criteria.json")).unwrap())
            .unwrap();
    assert_eq!(json.as_array().unwrap().len(), 6);
}

#[test]
fn a_failed_criterion_exits_1_and_is_named() {
    let d = tmpdir("fail");
    // 10 % fewer particles than n_C and a step vortex stronger with snow.
    write_run(&d, 1.2, 112_000, -0.2);
    let o = report(&d);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("(4) particles left on the drift roof") && err.contains("(5) step vortex"),
        "{err}"
    );
    let md = std::fs::read_to_string(d.join("validation/report.md")).unwrap();
    assert!(
        md.contains("## Result: FAIL (2 of the required criteria: 4, 5)"),
        "{md}"
    );
}

#[test]
fn a_drift_still_growing_fails_3_and_the_report_says_why() {
    let d = tmpdir("growing");
    write_run(&d, 1.2, 124_000, -0.05);
    // Bin 12 (x/H 1.25) grows by 0.5 s/s_max per second to the end: 0.1 per 0.2 s window.
    let times: Vec<f64> = (0..=12).map(|j| 0.1 * j as f64).collect();
    let evo: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut p = vec![0.6; 30];
            p[29] = 1.0;
            p[12] = 0.2 + 0.5 * t;
            p
        })
        .collect();
    let metrics = serde_json::json!({
        "end_bins": 2,
        "x_over_h": (0..30).map(|j| 0.05 + 0.1 * j as f64).collect::<Vec<_>>(),
        "evolution_times_s": times,
        "evolution_s_over_smax": evo,
    });
    std::fs::write(d.join("profile/metrics.json"), metrics.to_string()).unwrap();
    let o = report(&d);
    assert_eq!(o.status.code(), Some(1));
    let md = std::fs::read_to_string(d.join("validation/report.md")).unwrap();
    let row = md.lines().find(|l| l.starts_with("| 3 |")).unwrap();
    assert!(row.contains("**FAIL**") && row.contains("Why not"), "{row}");
    assert!(
        row.contains("0.100 per 0.2 s at most (x/H 1.25;") && row.contains("still changing"),
        "{row}"
    );
}

#[test]
fn a_missing_input_is_exit_2_naming_the_file() {
    let d = tmpdir("missing");
    write_run(&d, 1.2, 124_000, -0.05);
    std::fs::remove_file(d.join("run/diagnostics.csv")).unwrap();
    let o = report(&d);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("diagnostics.csv"), "{err}");
    assert!(!d.join("validation/report.md").exists());
}

#[test]
fn the_run_on_loop_goes_to_the_end_time_then_on_until_stable_or_the_cap() {
    let d = tmpdir("next");
    std::fs::remove_dir_all(d.join("profile")).unwrap();
    // No profile yet: the scene's end time (Case 1: 1.0 s).
    assert_eq!(next(&d), "1");
    std::fs::create_dir_all(d.join("profile")).unwrap();
    // At 1.0 s the window before the last (0.6-0.8 s) still holds the snapshot of 0.7 s, from
    // before the drift: on by extend_s = 0.2 s.
    write_run(&d, 1.0, 124_000, -0.05);
    assert_eq!(next(&d), "1.2");
    // At 1.2 s both windows (0.8-1.0, 1.0-1.2 s) hold the drift: done.
    write_run(&d, 1.2, 124_000, -0.05);
    assert_eq!(next(&d), "done");
    // Not stable at 1.2 s, one bin of the last snapshot off: on to 1.4 s.
    let m = d.join("profile/metrics.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap();
    v["evolution_s_over_smax"][12][3] = serde_json::json!(0.9);
    std::fs::write(&m, v.to_string()).unwrap();
    assert_eq!(next(&d), "1.4");
    // At the cap (3.0 s) and still moving: done (criterion 3 then fails in the report).
    write_run(&d, 3.0, 124_000, -0.05);
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap();
    v["evolution_s_over_smax"][30][3] = serde_json::json!(0.9);
    std::fs::write(&m, v.to_string()).unwrap();
    assert_eq!(next(&d), "done");
}

/// Issue 23: a criteria file judging a further roof the scene does not have is refused before
/// any run (the chain's first step, `estimate`), and by `next` and `report`, exit 2 naming the
/// criteria file, the key and the value; the three-level roof's own file is accepted.
#[test]
fn a_further_roof_the_scene_lacks_is_refused_before_the_run() {
    let d = tmpdir("further-roof");
    let crit = d.join("case1-with-roof1.criteria.toml");
    let text = std::fs::read_to_string(root().join("pipelines/tsuchiya2002.criteria.toml")).unwrap()
        + "\n[[further_roof]]\nroof = 1\njudgement = \"required\"\nto_x_over_h = 1.0\npeak_window_x_over_h = [1.0, 2.0]\n";
    std::fs::write(&crit, text).unwrap();
    let scene = root().join("pipelines/tsuchiya2002.toml");
    let run = |args: &[&str]| Command::new(bin()).args(args).output().unwrap();
    let (s, c) = (scene.to_str().unwrap(), crit.to_str().unwrap());
    let profile = d.join("profile");
    let p = profile.to_str().unwrap();
    for args in [
        vec!["estimate", "--scene", s, "--criteria", c],
        vec!["next", "--scene", s, "--criteria", c, "--profile", p],
        vec![
            "report",
            "--scene",
            s,
            "--criteria",
            c,
            "--run",
            p,
            "--profile",
            p,
            "-o",
            p,
        ],
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", args[0]);
        assert!(
            err.contains("case1-with-roof1.criteria.toml")
                && err.contains("further_roof[0].roof")
                && err.contains("1 snow-covered roof"),
            "{}: {err}",
            args[0]
        );
    }
    let three = root().join("pipelines/three-level-roof-cg2.toml");
    let three_c = root().join("pipelines/three-level-roof-cg2.criteria.toml");
    let o = run(&[
        "estimate",
        "--scene",
        three.to_str().unwrap(),
        "--criteria",
        three_c.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
