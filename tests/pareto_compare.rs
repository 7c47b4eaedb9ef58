//! `snowdrift-pareto compare` on a hand-made sweep: the figures of issue 25's study table
//! (bare length, end depth, grains on the roof, cost per simulated second, difference from the
//! reference) against values computed by hand.

use snowdrift::diagnostics::cost::{self, CostRow};
use snowdrift::pareto::compare::{collect, write};
use snowdrift::pareto::ParetoPlan;
use std::path::Path;

const PLAN: &str = r#"
[sweep]
base_scene = "pipelines/quick.toml"
reference = "base"

[[point]]
id = "base"
knob = "defaults"

[[point]]
id = "seed2"
knob = "noise (bed seed)"
set = { "particles.seed" = 2017 }

[[point]]
id = "other"
knob = "friction cap"
set = { "dem.friction_normal_force" = "contact" }
"#;

/// A finished (or, with `done = false`, a running) point whose profile is `s` on bins of 0.1 H.
fn point(sweep: &Path, plan: &ParetoPlan, id: &str, s: &[f64], done: bool, n_resting: usize) {
    let dir = sweep.join(id);
    let prof = dir.join(if done { "profile" } else { "profile-partial" });
    std::fs::create_dir_all(&prof).unwrap();
    std::fs::create_dir_all(dir.join("run")).unwrap();
    let i = plan.points.iter().position(|p| p.id == id).unwrap();
    std::fs::write(dir.join("scene.toml"), &plan.scenes[i]).unwrap();
    let mut csv = String::from("x_m,x_over_h,s_m,s_over_sd\n");
    for (b, v) in s.iter().enumerate() {
        csv.push_str(&format!(
            "{},{},{},{}\n",
            0.0,
            0.05 + 0.1 * b as f64,
            0.02 * v,
            v
        ));
    }
    std::fs::write(prof.join("profile.csv"), csv).unwrap();
    let (ib, pk) = s
        .iter()
        .enumerate()
        .fold((0, f64::MIN), |a, (b, &v)| if v > a.1 { (b, v) } else { a });
    let m = serde_json::json!({
        "peak_x_over_h": 0.05 + 0.1 * ib as f64, "peak_s_over_sd": pk,
        "evolution_times_s": [0.5, 1.0], "stable": {"t_stable_s": 0.8, "final_change": 0.03},
        "end_s_m": 0.02 * 0.5 * (s[s.len() - 1] + s[s.len() - 2]), "s_d_m": 0.02, "n_resting": n_resting,
    });
    std::fs::write(prof.join("metrics.json"), m.to_string()).unwrap();
    if done {
        std::fs::write(dir.join("run/done"), "").unwrap();
        std::fs::write(
            dir.join("run/diagnostics.csv"),
            "time [s],particles_on_roof [1],particles_airborne [1]\n0.0,1300,0\n1.0,1234,5\n",
        )
        .unwrap();
        for (t0, t1, wall, dem) in [(0.0, 0.5, 100.0, 90.0), (0.5, 1.0, 140.0, 130.0)] {
            let row = CostRow {
                t_start_s: t0,
                t_end_s: t1,
                wall_s: wall,
                dem_s: dem,
                air_s: 5.0,
                coupling_s: 3.0,
                io_s: 1.0,
                dem_steps: 10,
                threads: 2,
            };
            cost::append(&dir.join("run"), &row).unwrap();
        }
    }
}

#[test]
fn study_figures_against_hand_values() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).unwrap();
    let tmp = std::env::temp_dir().join(format!("snowdrift-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).unwrap();
    let pf = tmp.join("plan.toml");
    std::fs::write(&pf, PLAN).unwrap();
    let plan = ParetoPlan::load(&pf).unwrap();
    let sweep = tmp.join("sweep");
    point(
        &sweep,
        &plan,
        "base",
        &[0.0, 0.05, 0.5, 1.2, 1.4, 0.9],
        true,
        1000,
    );
    point(
        &sweep,
        &plan,
        "seed2",
        &[0.0, 0.0, 0.4, 1.2, 1.5, 1.1],
        true,
        1010,
    );
    point(
        &sweep,
        &plan,
        "other",
        &[0.0, 0.0, 0.0, 1.0, 1.6, 1.3],
        false,
        990,
    );
    let rows = collect(&plan, &sweep, None, 0.011);
    let (b, s2, o) = (&rows[0], &rows[1], &rows[2]);
    assert_eq!(
        (b.status.as_str(), o.status.as_str()),
        ("finished", "running")
    );
    // Bare: 2, 2 and 3 leading bins below 0.1 of 0.1 H each.
    assert!((b.bare_length_h - 0.2).abs() < 1e-12 && (o.bare_length_h - 0.3).abs() < 1e-12);
    // End: the last two bins' mean: (1.4 + 0.9)/2 = 1.15.
    assert!((b.end_s_over_sd - 1.15).abs() < 1e-12);
    // quick.toml: l = 1, span 0.011 m. Finished: the coupled stage's last on-roof count
    // (diagnostics.csv); running: the profile's resting grains.
    assert!(
        (b.grains_on_roof - 1234.0).abs() < 1e-9,
        "{}",
        b.grains_on_roof
    );
    assert!(
        (o.grains_on_roof - 990.0).abs() < 1e-9,
        "{}",
        o.grains_on_roof
    );
    // Cost: 240 s over 1.0 s, DEM 220/240; none for a running point.
    let (w, d) = (b.wall_per_sim_s.unwrap(), b.dem_share.unwrap());
    assert!((w - 240.0).abs() < 1e-9 && (d - 220.0 / 240.0).abs() < 1e-12);
    assert!(o.wall_per_sim_s.is_none());
    // Differences: seed2 - base = (0, -0.05, -0.1, 0, 0.1, 0.2): L2 sqrt(0.0625/6), largest 0.2.
    let (l2, mx) = s2.diff_ref.unwrap();
    assert!((l2 - (0.0625f64 / 6.0).sqrt()).abs() < 1e-12 && (mx - 0.2).abs() < 1e-12);
    assert_eq!(b.diff_ref.unwrap(), (0.0, 0.0));
    let out = tmp.join("out");
    let files = write(&plan, &sweep, &rows, "Test study", &out).unwrap();
    // report, summary, profiles (svg, png) and the cost-accuracy chart of the two finished
    // points (svg, png): one marker each and the scatter dashed at seed2's L2.
    assert_eq!(files.len(), 6);
    let svg = std::fs::read_to_string(out.join("cost-accuracy.svg")).unwrap();
    assert_eq!(
        svg.matches("<circle").count(),
        4,
        "2 markers and 2 legend circles"
    );
    let md = std::fs::read_to_string(tmp.join("out/report.md")).unwrap();
    assert!(
        md.contains("| other |") && md.contains("running") && md.contains("realisation scatter"),
        "{md}"
    );
    assert!(md.contains("240 (92 %)"), "{md}");
    assert!(
        md.contains("![cost against difference](cost-accuracy.png)"),
        "{md}"
    );
    // Every two points: other - seed2 = (0, 0, -0.4, -0.2, 0.1, 0.2): L2 sqrt(0.25/6) = 0.204,
    // largest 0.4; on the row of `other`, before its own (empty) cell.
    assert!(
        md.contains("Differences between every two points") && md.contains("0.204 / 0.400 | - |"),
        "{md}"
    );
    let csv = std::fs::read_to_string(tmp.join("out/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);

    // The finished points are kept as records; a running one is not.
    assert!(out.join("points/base/figures.json").exists());
    assert!(out.join("points/seed2/profile.csv").exists());
    assert!(!out.join("points/other").exists());
    // A new machine without the sweep folder reads the finished points back from their records,
    // with the same figures, and the running point as not started.
    std::fs::remove_dir_all(&sweep).unwrap();
    let again = collect(&plan, &sweep, Some(&out), 0.011);
    let (b2, s22, o2) = (&again[0], &again[1], &again[2]);
    assert_eq!(b2.status, "finished (recorded)");
    assert_eq!(o2.status, "not started");
    assert_eq!(b2.knob, b.knob);
    assert_eq!(
        b2.profile.as_ref().unwrap().s_over_sd,
        b.profile.as_ref().unwrap().s_over_sd
    );
    assert_eq!(
        (b2.grains_on_roof, b2.wall_per_sim_s, b2.end_s_over_sd),
        (b.grains_on_roof, b.wall_per_sim_s, b.end_s_over_sd)
    );
    assert_eq!(s22.diff_ref, s2.diff_ref);
    // Rewriting the report from records alone keeps them.
    write(&plan, &sweep, &again, "Test study", &out).unwrap();
    assert!(out.join("points/base/figures.json").exists());
}
