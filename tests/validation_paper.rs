//! The paper's report (`snowdrift-validate paper`, lib/validation/paper.rs) on chains written by
//! hand: T_N, inequality (30), the shape difference and the verdicts against hand-computed
//! values.

use snowdrift::checkpoint::{CheckpointWriter, Clock, Provenance, Stage};
use snowdrift::validation::paper::{paper_rows, write, CaseResult, ReportInputs};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A chain folder with a profile s(x) = scale * shape(x) and diagnostics from `on_roof`
/// (parcels at the start and the end) over `t_end` s.
fn chain(dir: &Path, shape: impl Fn(f64) -> f64, scale: f64, on_roof: (f64, f64), t_end: f64) {
    std::fs::create_dir_all(dir.join("profile")).unwrap();
    std::fs::create_dir_all(dir.join("run")).unwrap();
    let mut csv = String::from("# hand-made\nx_m,x_over_h,s_m,s_over_sd\n");
    let mut peak = (0.0, 0.0);
    for j in 0..30 {
        let x = 0.05 + 0.1 * j as f64;
        let s = scale * shape(x);
        if s > peak.1 {
            peak = (x, s);
        }
        csv.push_str(&format!("{},{x},{s},{}\n", 8.0 + 0.9 * x, s / 0.1));
    }
    std::fs::write(dir.join("profile/profile.csv"), csv).unwrap();
    std::fs::write(
        dir.join("profile/metrics.json"),
        format!(
            "{{\"peak_x_over_h\": {}, \"peak_s_over_sd\": {}, \"stable\": {{\"t_stable_s\": {}}}}}",
            peak.0,
            peak.1 / 0.1,
            0.8 * t_end
        ),
    )
    .unwrap();
    let mut d = String::from("time [s],particles_on_roof [1],ke_mean_j [J]\n");
    for k in 0..=10 {
        let t = t_end * k as f64 / 10.0;
        let n = on_roof.0 + (on_roof.1 - on_roof.0) * k as f64 / 10.0;
        d.push_str(&format!("{t},{n},2e-6\n"));
    }
    std::fs::write(dir.join("run/diagnostics.csv"), d).unwrap();
}

/// An empty scratch folder of this test process.
fn fresh_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("snowdrift-paper{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Case 1's test form: s/s_max rising from 0.5 to 1 over x/H 0-2.5, then 0.7.
fn rise(x: f64) -> f64 {
    if x < 2.5 {
        0.5 + 0.5 * x / 2.5
    } else {
        0.7
    }
}

/// Case 2's test form: from 0.4 to 1 over x/H 0-2.5, then 0.6.
fn dip(x: f64) -> f64 {
    if x < 2.5 {
        0.4 + 0.6 * x / 2.5
    } else {
        0.6
    }
}

#[test]
fn the_paper_report_computes_t_n_inequality_30_and_the_verdicts() {
    let dir = fresh_dir("");
    let steep = |x: f64| if x < 2.5 { 0.2 + 0.8 * x / 2.5 } else { 0.7 };
    let p = |n: &str| root().join(format!("pipelines/{n}.toml"));
    let case = |n: &str| dir.join(n);
    // Case 1 coarse-grained: 28,000 parcels settle, 27,000 stay; parcels of 8 grains in a
    // 0.02 m slab are 8 x 0.011 / 0.02 = 4.4 grains of Table 3's slab each.
    chain(&case("c1"), rise, 0.1, (28_000.0, 27_000.0), 2.0);
    // Case 2: the same shape at another depth; 17,000 parcels at 1.5 s.
    chain(&case("c2"), rise, 0.07, (14_000.0, 17_000.0), 1.5);
    // Table 4, h0 0.05 m: steeper.
    chain(&case("t4"), steep, 0.05, (14_000.0, 13_000.0), 1.0);
    // Case 2's coupled run in two invocations, 3,600 and 1,800 s of wall: 1.50 h.
    std::fs::write(
        case("c2").join("run/cost.tsv"),
        "t_start_s\tt_end_s\twall_s\tdem_s\tair_s\tcoupling_s\tio_s\tdem_steps\tthreads\n\
         0\t1\t3600\t3000\t500\t50\t50\t1000\t2\n1\t1.5\t1800\t1500\t250\t25\t25\t500\t2\n",
    )
    .unwrap();
    // Cases 3 and 4 (inflow only): the same steep form, at other depths.
    chain(&case("c3"), steep, 0.3, (0.0, 6_000.0), 20.0);
    chain(&case("c4"), steep, 0.4, (0.0, 9_000.0), 100.0);
    let cases: Vec<CaseResult> = [
        ("tsuchiya2002-cg2", "c1"),
        ("zhao2016-case2-cg2", "c2"),
        ("zhao2016-table4-h050-cg2", "t4"),
        ("zhao2016-case3-cg2", "c3"),
        ("zhao2016-case4-cg2", "c4"),
    ]
    .iter()
    .map(|(s, d)| CaseResult::read(&p(s), &case(d)).unwrap())
    .collect();
    let rows = paper_rows(&root().join("data/reference/zhao2016_cases.csv")).unwrap();
    let out = dir.join("report");
    let missing = ["Case 3: still running".to_string()];
    let inputs = ReportInputs {
        scatter: Some(0.05),
        missing: &missing,
        ..Default::default()
    };
    let r = write(&cases, &rows, &inputs, "Test", &out).unwrap();
    println!("{}", r.markdown);
    // By hand: n0 = 28,000 x 4.4 = 123,200 grains over h0 = 0.1 m: 1.232e6 per m; the storm
    // lays 0.1 m in 86,400 s, so n_tN = 1.42593 /s. Case 1: n_C = 27,000 x 4.4 = 118,800,
    // T_N = 83,314 s = 23.14 h; Case 2: n_C = 74,800, T_N = 14.57 h; its inflow per 0.011 m
    // slab 10,000 /s, so lambda_n T_N = n_C / n_tC = 7.48 s against T_C = 1.5 s: fails, -80 %.
    let md = &r.markdown;
    assert!(
        md.contains("| Case 1 | 2.00 | 1.60 | 1.0 | 118800 | 124720 |"),
        "{md}"
    );
    assert!(md.contains("| 23.1 | 24 |"), "{md}");
    assert!(
        md.contains("| Case 2 | 1.50 | 1.20 | 1.5 | 74800 | 75658 |"),
        "{md}"
    );
    assert!(
        md.contains("| 14.6 | 14 | 1.50 vs 7.48: fails (-80 %) | 0.000 / 0.000 | 1.50 |"),
        "{md}"
    );
    assert!(md.contains("Case 2: the paper says the stable form is basically identical to Case 1's; L2 of s/s_max 0.000 against 0.100"), "{md}");
    assert!(
        md.contains("Case 1: T_N 23.1 h against the paper's 24 h (0.96 times): the same order."),
        "{md}"
    );
    assert!(
        md.contains("- Cases 3 and 4: the paper finds the two inflow-only forms similar; L2 of s/s_max between them 0.000 (largest bin 0.000) against 0.100: agrees."),
        "{md}"
    );
    // Table 4: two of three cases, so the gradient is shown, not judged.
    assert!(md.contains("not judged, a case is missing"), "{md}");
    assert!(md.contains("- Case 3: still running"), "{md}");
    for f in [
        "report.md",
        "cases.csv",
        "fig11.png",
        "fig11.svg",
        "fig12.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // Case 2 with another form: the verdict names inequality (30)'s failure as a likely reason,
    // with the inflow's share by hand: 10,000 /s x 1.5 s = 15,000 of its 74,800 grains, and the
    // paper's own t0 = 1.5 s fails (30) too. Where it differs most, by hand: at x/H 0.05 the
    // steep form has 0.216 / 0.984 = 0.220 of its peak and Case 1's 0.51 / 0.99 = 0.515.
    chain(&case("c2b"), steep, 0.07, (14_000.0, 17_000.0), 1.5);
    let c2b = CaseResult::read(&p("zhao2016-case2-cg2"), &case("c2b")).unwrap();
    let other = write(
        &[cases[0].clone(), c2b],
        &rows,
        &inputs,
        "Test",
        &dir.join("report-b"),
    )
    .unwrap();
    assert!(
        other.markdown.contains(": does not agree (s/s_max lower than Case 1's by up to 0.30, at x/H 0.05); inequality (30) fails for it (1.50 s against 7.48 s, as the paper's own 1.5 s does): by its end the inflow had brought at most 15000 of the 74800 grains on the roof"),
        "{}",
        other.markdown
    );
    // A chain in its first coupled segment has no diagnostics yet: its newest checkpoint says
    // how far it got.
    let first = case("first");
    std::fs::create_dir_all(first.join("run")).unwrap();
    for (n, t) in [(20, 0.25), (40, 0.625)] {
        let w = CheckpointWriter::create(
            first.join(format!("run/ckpt-{n:010}.h5")),
            Stage::Couple,
            &Provenance::default(),
        )
        .unwrap();
        w.save(&Clock {
            step: 10 * n,
            time_s: t,
            dt_s: 1e-4,
            coupling_counter: n,
        })
        .unwrap();
        w.commit().unwrap();
    }
    let e = CaseResult::read(&p("zhao2016-case4-cg2"), &first)
        .err()
        .unwrap();
    assert!(
        e.contains(
            "coupled run in its first segment: its newest checkpoint is at t = 0.625 s of 100.00 s"
        ),
        "{e}"
    );
    // A chain whose coupled run is still going says how far it got; once done without a
    // profile, that it left no drift.
    let going = case("going");
    std::fs::create_dir_all(going.join("run")).unwrap();
    std::fs::write(
        going.join("run/diagnostics.csv"),
        "time [s],particles_on_roof [1],particles_airborne [1],particles_removed [1],particles_inserted [1]\n\
         0.25,100,5,0,105\n0.5,180,20,0,200\n",
    )
    .unwrap();
    let refused = || {
        CaseResult::read(&p("zhao2016-case4-cg2"), &going)
            .err()
            .unwrap()
    };
    let e = refused();
    assert!(
        e.contains("coupled run not finished: reached t = 0.500 s of 100.00 s"),
        "{e}"
    );
    assert!(e.contains("180 on the roof, 20 airborne"), "{e}");
    std::fs::write(going.join("run/done"), "").unwrap();
    let e = refused();
    assert!(
        e.contains("ran to t = 0.50 s but left no drift to profile"),
        "{e}"
    );
    // Without Case 1 there is no report.
    let e = write(&cases[1..3], &rows, &ReportInputs::default(), "Test", &out)
        .err()
        .unwrap();
    assert!(e.contains("needs Case 1"), "{e}");
    // The slope of Fig. 12: 0.5 / 2.5 per H for Case 1's shape, over its largest bin, 0.99
    // (at x/H 2.45).
    assert!((cases[0].slope_to(2.5) - 0.2 / 0.99).abs() < 1e-9);
    let _: Vec<PathBuf> = r.files;
}

/// `snowdrift-validate paper` keeps a record of every case it read from a chain, and re-makes
/// the same report from the records when the chains are gone; a record whose scene changed
/// since is refused with the two hashes.
#[test]
fn the_paper_report_is_remade_from_its_records_when_the_chains_are_gone() {
    use std::process::Command;
    let dir = fresh_dir("-rec");
    // The scenes are copied, so that one can be changed after its record is written.
    let scenes = dir.join("pipelines");
    std::fs::create_dir_all(&scenes).unwrap();
    for n in [
        "tsuchiya2002-cg2",
        "zhao2016-case2-cg2",
        "tsuchiya2002-seed2-cg2",
    ] {
        std::fs::copy(
            root().join(format!("pipelines/{n}.toml")),
            scenes.join(format!("{n}.toml")),
        )
        .unwrap();
    }
    chain(&dir.join("c1"), rise, 0.1, (28_000.0, 27_000.0), 2.0);
    chain(&dir.join("c2"), dip, 0.07, (14_000.0, 17_000.0), 1.5);
    let wavy = move |x: f64| rise(x) + 0.03 * (7.0 * x).sin();
    chain(&dir.join("s2"), wavy, 0.11, (28_000.0, 27_500.0), 2.0);
    let report = dir.join("report");
    let run = || {
        let o = Command::new(env!("CARGO_BIN_EXE_snowdrift-validate"))
            .current_dir(root())
            .arg("paper")
            .arg("--case")
            .arg(format!(
                "{}={}",
                scenes.join("tsuchiya2002-cg2.toml").display(),
                dir.join("c1").display()
            ))
            .arg("--case")
            .arg(format!(
                "{}={}",
                scenes.join("zhao2016-case2-cg2.toml").display(),
                dir.join("c2").display()
            ))
            .arg("--scatter-case")
            .arg(format!(
                "{}={}",
                scenes.join("tsuchiya2002-seed2-cg2.toml").display(),
                dir.join("s2").display()
            ))
            .arg("-o")
            .arg(&report)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).to_string(),
            std::fs::read_to_string(report.join("report.md")).unwrap_or_default(),
        )
    };
    let (code, err, first) = run();
    assert_eq!(code, Some(0), "{err}");
    for n in [
        "tsuchiya2002-cg2",
        "zhao2016-case2-cg2",
        "tsuchiya2002-seed2-cg2",
    ] {
        assert!(report.join(format!("cases/{n}.json")).exists(), "{n}");
    }
    assert!(!first.contains("read from their records"), "{first}");
    // The chains are gone: the same table and verdicts, from the records, and the report says so.
    for c in ["c1", "c2", "s2"] {
        std::fs::remove_dir_all(dir.join(c)).unwrap();
    }
    let (code, err, second) = run();
    assert_eq!(code, Some(0), "{err}");
    let table = |md: &str| -> String {
        md.lines()
            .take_while(|l| !l.starts_with("## Cases read"))
            .filter(|l| l.starts_with("| Case") || l.starts_with("- Case"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert!(table(&first).contains("| Case 2 |"), "{first}");
    assert_eq!(table(&first), table(&second));
    // The scatter (seed 2 against Case 1) came through its record as well.
    assert!(!first.contains("twice the 0.000"), "{first}");
    assert!(
        second.contains("## Cases read from their records"),
        "{second}"
    );
    assert!(second.contains("Case 2: from its record"), "{second}");
    // Case 2's scene changes: its record no longer stands for it.
    let p = scenes.join("zhao2016-case2-cg2.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(
        &p,
        text.replace("[scene]", "[scene]\nname = \"changed\"")
            .replacen("\nname = \"zhao2016-case2-cg2\"", "", 1),
    )
    .unwrap();
    let (code, err, third) = run();
    assert_eq!(code, Some(0), "{err}");
    assert!(!third.contains("| Case 2 |"), "{third}");
    assert!(
        err.contains("the scene changed, run the case again"),
        "{err}"
    );
    // `recorded` (what `make paper` asks before running a case): 0 for Case 1, 1 for Case 2.
    let recorded = |n: &str| {
        Command::new(env!("CARGO_BIN_EXE_snowdrift-validate"))
            .args(["recorded", "--scene"])
            .arg(scenes.join(format!("{n}.toml")))
            .arg("-o")
            .arg(&report)
            .output()
            .unwrap()
            .status
            .code()
    };
    assert_eq!(recorded("tsuchiya2002-cg2"), Some(0));
    assert_eq!(recorded("zhao2016-case2-cg2"), Some(1));
}

#[test]
fn the_yardstick_takes_every_pair_of_runs_of_one_case_at_one_end_time() {
    use std::process::Command;
    let dir = fresh_dir("-real");
    chain(&dir.join("c1"), rise, 0.1, (28_000.0, 27_000.0), 2.0);
    chain(&dir.join("c2"), dip, 0.07, (14_000.0, 17_000.0), 1.5);
    let report = dir.join("report");
    let earlier = dir.join("realisations");
    let run = |with: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_snowdrift-validate"));
        c.current_dir(root()).arg("paper");
        for (s, d) in [("tsuchiya2002-cg2", "c1"), ("zhao2016-case2-cg2", "c2")] {
            c.arg("--case")
                .arg(format!("pipelines/{s}.toml={}", dir.join(d).display()));
        }
        if with {
            c.arg("--realisations").arg(&earlier);
        }
        let o = c.arg("-o").arg(&report).output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).to_string(),
            std::fs::read_to_string(report.join("report.md")).unwrap_or_default(),
        )
    };
    let (code, err, plain) = run(false);
    assert_eq!(code, Some(0), "{err}");
    assert!(!plain.contains("Realisation scatter"), "{plain}");
    // An earlier Case 1 run at the same end time, 0.1 higher in every bin: L2 0.1 exactly. An
    // earlier Case 2 run to another time: kept, not compared.
    std::fs::create_dir_all(&earlier).unwrap();
    let edit = |name: &str, f: &dyn Fn(&mut serde_json::Value)| {
        let p = report.join(format!("cases/{name}.json"));
        let mut j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        f(&mut j);
        std::fs::write(earlier.join(format!("{name}@old.json")), j.to_string()).unwrap();
    };
    edit("tsuchiya2002-cg2", &|j| {
        for v in j["s_over_smax"].as_array_mut().unwrap() {
            *v = serde_json::json!(v.as_f64().unwrap() + 0.1);
        }
    });
    edit("zhao2016-case2-cg2", &|j| {
        j["t_end_s"] = serde_json::json!(1.2)
    });
    let (code, err, md) = run(true);
    assert_eq!(code, Some(0), "{err}");
    assert!(md.contains("## Realisation scatter"), "{md}");
    assert!(md.contains("| 2.00 / 2.00 | 0.100 | 0.100 |"), "{md}");
    assert!(md.contains("yardstick 0.200"), "{md}");
    assert!(
        md.contains("twice the 0.100 between two realisations"),
        "{md}"
    );
    assert!(
        md.contains("Case 2 (") && md.contains("the other runs end at 1.50 s"),
        "{md}"
    );
    // A record without a profile is refused before the report is touched.
    std::fs::write(
        earlier.join("bad.json"),
        r#"{"name": "tsuchiya2002-cg2", "scene": "pipelines/tsuchiya2002-cg2.toml"}"#,
    )
    .unwrap();
    let (code, err, after) = run(true);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("bad.json") && err.contains("--realisations"),
        "{err}"
    );
    assert_eq!(after, md);
    std::fs::remove_dir_all(&dir).unwrap();
}
