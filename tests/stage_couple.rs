//! Issue 5: the coupled stage on a small roof: restart equals an uninterrupted run bit for bit on
//! 1 and 2 threads, the particle balance is exact with inflow, momentum balances to round-off,
//! SIGTERM leaves a loadable checkpoint and exit 75, another scene's checkpoint is refused.

use snowdrift::checkpoint::{latest_in, restore_dem, restore_dispersion, CheckpointReader, Stage};
use snowdrift::diagnostics::TimeSeries;
use std::path::{Path, PathBuf};
use std::process::Command;

const MESH: &str = env!("CARGO_BIN_EXE_snowdrift-mesh");
const SETTLE: &str = env!("CARGO_BIN_EXE_snowdrift-settle");
const COUPLE: &str = env!("CARGO_BIN_EXE_snowdrift-couple");

/// The quick scene shrunk to a 0.12 m roof with 8 mm of snow (about 560 grains), input mode 2
/// (bed plus inflow), a short spin-up.
fn tiny_scene(dir: &Path, name: &str, extra_couple: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The quick scene's own output intervals give way to the tiny run's.
    let quick: String = std::fs::read_to_string(root.join("pipelines/quick.toml"))
        .unwrap()
        .lines()
        .filter(|l| {
            // ... and so do the keys the test sets itself
            let key = l.split('=').next().unwrap_or("").trim();
            let set_here = extra_couple
                .lines()
                .any(|e| e.split('=').next().unwrap_or("").trim() == key);
            key != "snapshot_interval_s" && key != "checkpoint_interval_s" && !set_here
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let text = quick
        .replace("name = \"quick\"", &format!("name = \"{name}\""))
        .replace("lower_roof_length_m = 0.9", "lower_roof_length_m = 0.12")
        .replace("initial_depth_m = 0.02", "initial_depth_m = 0.008")
        .replace("bin_width_m = 0.03", "bin_width_m = 0.02")
        .replace(
            "input_mode = 1",
            &format!(
                "input_mode = 2\n{}snapshot_interval_s = 0.5\n{}{extra_couple}",
                if extra_couple.contains("inflow_rate_per_s") {
                    ""
                } else {
                    "inflow_rate_per_s = 20000.0\n"
                },
                if extra_couple.contains("checkpoint_interval_s") {
                    ""
                } else {
                    "checkpoint_interval_s = 0.5\n"
                }
            ),
        )
        .replace(
            "[geometry]",
            &format!(
                "[materials]\nfile = \"{}\"\n\n[geometry]",
                root.join("data/materials/zhao2016.toml").display()
            ),
        );
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn run(bin: &str, args: &[&str]) -> (i32, String) {
    let out = Command::new(bin).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

struct Case {
    dir: PathBuf,
    scene: String,
    mesh: String,
    bed: String,
}

fn prepare(tag: &str, extra_couple: &str) -> Case {
    let dir = std::env::temp_dir().join(format!("snowdrift-couple-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = tiny_scene(&dir, "tiny-couple", extra_couple)
        .to_str()
        .unwrap()
        .to_string();
    let mesh = dir.join("mesh.h5").to_str().unwrap().to_string();
    let bed = dir.join("bed.h5").to_str().unwrap().to_string();
    let (c, o) = run(MESH, &["--scene", &scene, "-o", &mesh, "--quiet"]);
    assert_eq!(c, 0, "{o}");
    let (c, o) = run(
        SETTLE,
        &["--scene", &scene, "--mesh", &mesh, "-o", &bed, "--quiet"],
    );
    assert_eq!(c, 0, "{o}");
    Case {
        dir,
        scene,
        mesh,
        bed,
    }
}

fn state_bits(path: &Path) -> Vec<u64> {
    let r = CheckpointReader::open(path, &[Stage::Couple]).unwrap();
    let s = restore_dem(&r).unwrap();
    let p = &s.particles;
    let mut v: Vec<u64> = p.id.clone();
    for a in [&p.pos, &p.vel, &p.omega, &p.f_ext] {
        v.extend(a.iter().flatten().map(|x| x.to_bits()));
    }
    let flow: snowdrift::cfd::FlowState = r.restore().unwrap();
    for f in [&flow.u, &flow.w, &flow.p, &flow.k, &flow.eps, &flow.alpha_f] {
        v.extend(f.iter().map(|x| x.to_bits()));
    }
    let d = restore_dispersion(&r).unwrap();
    v.extend(&d.stream);
    v.extend(
        d.word_pos
            .iter()
            .flat_map(|w| [(w >> 64) as u64, *w as u64]),
    );
    for f in d.fluct.iter().chain([&d.time_left]) {
        v.extend(f.iter().map(|x| x.to_bits()));
    }
    v
}

#[test]
fn restart_is_exact_balances_hold_and_signals_checkpoint() {
    // turbulent dispersion on: its generator and eddy state must survive the restart too
    let c = prepare("main", "dispersion = \"drw\"");
    let dir = |n: &str| c.dir.join(n).to_str().unwrap().to_string();
    // flow0 once, shared by the runs (copied so each run directory has its own).
    let (code, o) = run(
        COUPLE,
        &[
            "--scene",
            &c.scene,
            "--mesh",
            &c.mesh,
            "-o",
            &dir("flow"),
            "--flow-only",
            "--quiet",
        ],
    );
    assert_eq!(code, 0, "{o}");
    for d in ["a", "b", "c"] {
        std::fs::create_dir_all(c.dir.join(d)).unwrap();
        std::fs::copy(c.dir.join("flow/flow0.h5"), c.dir.join(d).join("flow0.h5")).unwrap();
    }
    let base = |out: &str| {
        vec![
            "--scene".to_string(),
            c.scene.clone(),
            "--mesh".into(),
            c.mesh.clone(),
            "--bed".into(),
            c.bed.clone(),
            "-o".into(),
            out.to_string(),
            "--quiet".into(),
        ]
    };
    let go = |out: &str, extra: &[&str]| {
        let mut a = base(out);
        a.extend(extra.iter().map(|s| s.to_string()));
        let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        run(COUPLE, &refs)
    };
    // a: 16 CFD steps straight, 2 threads.
    let (code, o) = go(&dir("a"), &["--max-cfd-steps", "16", "--threads", "2"]);
    assert_eq!(code, 75, "{o}");
    // b: 8 steps on 1 thread, resumed for 8 on 2 threads.
    let (code, o) = go(&dir("b"), &["--max-cfd-steps", "8", "--threads", "1"]);
    assert_eq!(code, 75, "{o}");
    let (code, o) = go(
        &dir("b"),
        &["--max-cfd-steps", "8", "--threads", "2", "--resume", "auto"],
    );
    assert_eq!(code, 75, "{o}");
    let fa = latest_in(&c.dir.join("a"), "ckpt").unwrap();
    let fb = latest_in(&c.dir.join("b"), "ckpt").unwrap();
    assert_eq!(fa.file_name(), fb.file_name());
    assert!(
        state_bits(&fa) == state_bits(&fb),
        "resumed run differs from the uninterrupted one"
    );
    // A stopped run leaves its diagnostics up to its checkpoint beside it, as an ended one does:
    // the header, the row of t = 0 and one per CFD step.
    for (d, rows) in [("a", 16), ("b", 16)] {
        let csv = std::fs::read_to_string(c.dir.join(d).join("diagnostics.csv")).unwrap();
        assert_eq!(csv.lines().count(), 2 + rows, "{d}/diagnostics.csv");
    }
    // the walk did run: every particle holds an eddy, drawn from its own stream
    {
        let r = CheckpointReader::open(&fa, &[Stage::Couple]).unwrap();
        let d = restore_dispersion(&r).unwrap();
        let n = d.stream.len();
        let drawn = d.word_pos.iter().filter(|&&w| w > 0).count();
        let rms = (d.fluct[0].iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        println!("dispersion: {drawn} of {n} particles drew eddies, r.m.s. u' {rms:.3} m/s");
        // the walk follows the particles of the last force evaluation (grains inserted after it
        // join at the next CFD step)
        let ids = restore_dem(&r).unwrap().particles.id;
        assert!(d.stream.iter().all(|s| ids.contains(s)) && n + 100 > ids.len());
        assert!(drawn > n / 2 && rms > 0.0);
    }

    // Balances over the run: on roof + airborne + removed == initial + inserted, every CFD step;
    // momentum given to the particles is taken from the air within the scheme's share.
    let r = CheckpointReader::open(&fa, &[Stage::Couple]).unwrap();
    let ts: TimeSeries = r.restore().unwrap();
    let g = r.group("coupling").unwrap();
    let initial = snowdrift::checkpoint::read_attr_u64(&g, "initial_particles").unwrap() as f64;
    let col = |n: &str| ts.column(n).unwrap().to_vec();
    let (roof, air, rem, ins) = (
        col("particles_on_roof"),
        col("particles_airborne"),
        col("particles_removed"),
        col("particles_inserted"),
    );
    assert!(ts.len() >= 17);
    for i in 0..ts.len() {
        assert_eq!(
            roof[i] + air[i] + rem[i],
            initial + ins[i],
            "particle balance at sample {i}"
        );
    }
    assert!(*ins.last().unwrap() > 0.0, "inflow inserted particles");
    let imb = col("momentum_imbalance_rel");
    let worst = imb.iter().cloned().fold(0.0, f64::max);
    println!(
        "initial {initial}, inserted {}, worst momentum imbalance {worst:.2e}",
        ins.last().unwrap()
    );
    // What the air took at its new velocity differs from the grains' drag by the semi-implicit
    // scheme's B (u^{n+1} - u^n): not zero, and within criterion (0).
    assert!(
        worst > 1e-8 && worst < snowdrift::validation::judge::MOMENTUM_IMBALANCE_MAX,
        "momentum exchange imbalance {worst}"
    );
    assert!(
        col("drag_x_n").iter().skip(1).any(|&d| d > 0.0),
        "the wind drags the snow downwind"
    );
    drop(r);

    // every snapshot's XDMF sidecar refers to datasets of the snapshot with the stated shapes
    let mut snaps = 0;
    for e in std::fs::read_dir(c.dir.join("a")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        if name.starts_with("snap-") && name.ends_with(".h5") {
            check_snapshot_xdmf(&p);
            snaps += 1;
        }
    }
    assert!(snaps >= 1, "no snapshot written");

    // SIGTERM mid-run: a checkpoint that loads, and exit 75.
    let mut a = base(&dir("c"));
    a.extend(["--until", "10"].iter().map(|s| s.to_string()));
    let mut child = Command::new(COUPLE).args(&a).spawn().unwrap();
    // signal once the run is under way (its first snapshot, after the spin-up, is on disk), not
    // after a fixed sleep: how far a run gets in a given wall time depends on the machine's load
    let first = c.dir.join("c").join("snap-0000000000.xmf");
    let t0 = std::time::Instant::now();
    while !first.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(first.exists(), "the run wrote no snapshot within 60 s");
    std::thread::sleep(std::time::Duration::from_millis(300));
    unsafe {
        libc_kill(child.id() as i32, 15);
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(75), "SIGTERM exits 75");
    let fc = latest_in(&c.dir.join("c"), "ckpt").expect("a checkpoint after SIGTERM");
    let r = CheckpointReader::open(&fc, &[Stage::Couple]).unwrap();
    restore_dem(&r).unwrap();
    let _: snowdrift::cfd::FlowState = r.restore().unwrap();
}

/// Parse `snap-<n>.xmf` and check it against `snap-<n>.h5`: every HDF DataItem names this file
/// and a dataset whose shape is the stated Dimensions; the mesh grid has (nz+1, nx+1) nodes; the
/// particle grid is a Polyvertex with one element per particle and the particles' diameter and
/// velocity; the viewer-frame positions are (x, z, -y) of /particles/position.
fn check_snapshot_xdmf(h5: &Path) {
    let xmf = h5.with_extension("xmf");
    let text = std::fs::read_to_string(&xmf).unwrap_or_else(|e| panic!("{}: {e}", xmf.display()));
    // write_xdmf writes the customary `<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>`
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(&text, opts).unwrap();
    let file = hdf5::File::open(h5).unwrap();
    let fname = h5.file_name().unwrap().to_str().unwrap();
    let dims = |n: roxmltree::Node| -> Vec<usize> {
        n.attribute("Dimensions")
            .unwrap()
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect()
    };
    let mut items = 0;
    for item in doc.descendants().filter(|n| n.has_tag_name("DataItem")) {
        assert_eq!(item.attribute("Format"), Some("HDF"));
        let (f, path) = item.text().unwrap().trim().split_once(':').unwrap();
        assert_eq!(f, fname, "DataItem names another file");
        let ds = file
            .dataset(path)
            .unwrap_or_else(|e| panic!("{}: {path} is referenced but missing: {e}", xmf.display()));
        assert_eq!(
            ds.shape(),
            dims(item),
            "{path}: shape differs from the stated Dimensions"
        );
        items += 1;
    }
    let grids: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Grid"))
        .collect();
    let grid_named = |name: &str| {
        *grids
            .iter()
            .find(|g| g.attribute("Name") == Some(name))
            .unwrap_or_else(|| panic!("no grid {name}"))
    };
    let mesh = grid_named("snowdrift");
    let nx = file.dataset("mesh/xf").unwrap().shape()[0];
    let nz = file.dataset("mesh/zf").unwrap().shape()[0];
    let topo = mesh
        .children()
        .find(|n| n.has_tag_name("Topology"))
        .unwrap();
    assert_eq!(topo.attribute("TopologyType"), Some("2DRectMesh"));
    assert_eq!(dims(topo), vec![nz, nx]);
    let attr_names = |g: roxmltree::Node| -> Vec<String> {
        g.children()
            .filter(|n| n.has_tag_name("Attribute"))
            .map(|n| n.attribute("Name").unwrap().to_string())
            .collect()
    };
    let mesh_attrs = attr_names(mesh);
    for want in ["alpha_f", "p", "k", "air_velocity"] {
        assert!(mesh_attrs.iter().any(|a| a == want), "mesh lacks {want}");
    }
    let parts = grid_named("particles");
    let n = file.dataset("particles/radius").unwrap().shape()[0];
    let topo = parts
        .children()
        .find(|n| n.has_tag_name("Topology"))
        .unwrap();
    assert_eq!(topo.attribute("TopologyType"), Some("Polyvertex"));
    assert_eq!(
        topo.attribute("NumberOfElements")
            .unwrap()
            .parse::<usize>()
            .unwrap(),
        n
    );
    let pattrs = attr_names(parts);
    assert!(pattrs.iter().any(|a| a == "diameter") && pattrs.iter().any(|a| a == "velocity"));
    let pos = file
        .dataset("particles/position")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    let view = file
        .dataset("view/particle_position")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    let rad = file
        .dataset("particles/radius")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    let dia = file
        .dataset("view/particle_diameter")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    for i in 0..n {
        assert_eq!(
            [view[3 * i], view[3 * i + 1], view[3 * i + 2]],
            [pos[3 * i], pos[3 * i + 2], -pos[3 * i + 1]]
        );
        assert_eq!(dia[i], 2.0 * rad[i]);
    }
    println!(
        "{}: {items} HDF data items checked, {n} particles, {} x {} cells",
        xmf.file_name().unwrap().to_str().unwrap(),
        nx - 1,
        nz - 1
    );
}

extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, sig: i32) -> i32;
}

#[test]
fn checkpoint_of_another_scene_is_refused_by_name() {
    let c = prepare("scene", "");
    // Another [settle] depth: the bed's keys differ (a scene that differs only in [couple]
    // runs on it: tests/stage_keys.rs).
    let other = tiny_scene(&c.dir, "other-scene", "alpha_min = 0.25");
    let text = std::fs::read_to_string(&other)
        .unwrap()
        .replace("initial_depth_m = 0.008", "initial_depth_m = 0.01");
    std::fs::write(&other, text).unwrap();
    let (code, o) = run(
        COUPLE,
        &[
            "--scene",
            other.to_str().unwrap(),
            "--mesh",
            &c.mesh,
            "--bed",
            &c.bed,
            "-o",
            c.dir.join("x").to_str().unwrap(),
            "--quiet",
        ],
    );
    assert_eq!(code, 2, "{o}");
    assert!(
        o.contains("settle.initial_depth_m = 0.008 (file) vs 0.01 (scene)")
            && o.contains("other-scene"),
        "{o}"
    );
}

#[test]
fn a_cfd_step_beyond_the_courant_limit_stops_the_run_by_name() {
    // 1000 DEM steps per CFD step (the scene's upper bound) put the tiny roof's air at a cell
    // Courant number near 12 (0.59 at 50 steps): the guard of the stability map must stop the
    // run with exit 3 and name the quantity, before any particle moves.
    let c = prepare("courant", "dem_steps_per_cfd_step = 1000");
    let (code, o) = couple(&c, &[]);
    assert_eq!(code, 3, "{o}");
    assert!(o.contains("Courant") && o.contains("CFD step 0"), "{o}");
}

#[test]
fn the_bed_does_not_enter_the_first_step_as_a_mass_sink() {
    // No spin-up: the first recorded CFD step is the first one after the no-snow precursor
    // (alpha_F = 1). The bed was there before the wind, so d(alpha_F)/dt of Eq. (1) must see
    // no jump from 1 to the bed's alpha_F (0.53 here): the first step's Courant number equals the next ones'.
    // With the jump the air rushed into the bed (Case 1: cell Courant 34 against 0.6).
    let c = prepare("sink", "spinup_time_s = 0.0");
    let run_dir = c.dir.join("run");
    let (code, o) = couple(&c, &["--max-cfd-steps", "3"]);
    assert_eq!(code, 75, "{o}");
    let (_, ts) = last_checkpoint(&run_dir);
    let cfl = ts.column("cfl").unwrap().to_vec();
    let a_min = ts.column("alpha_f_min").unwrap().to_vec();
    println!("first steps: cell Courant {cfl:?}, min alpha_F {a_min:?}");
    assert!(
        a_min[1] < 0.7,
        "the bed must be in the air's cells: {a_min:?}"
    );
    assert!(
        cfl[1] < 1.1 * cfl[2] && cfl[1] > 0.0,
        "the first step's Courant number jumps: {cfl:?}"
    );
}

#[test]
fn an_inflow_that_cannot_keep_up_says_so() {
    // 5e7 grains/s into the tiny roof's insertion box: far more per CFD step than the box
    // holds. The grains not placed are owed, counted in the diagnostics, and the stage warns;
    // placed + owed is always the n_t t that is due.
    let c = prepare("owed", "inflow_rate_per_s = 50000000.0");
    let run_dir = c.dir.join("run");
    let (code, o) = couple(&c, &["--max-cfd-steps", "3"]);
    assert_eq!(code, 75, "{o}");
    let (_, ts) = last_checkpoint(&run_dir);
    let (t, ins, owed) = (
        ts.last("time").unwrap(),
        ts.last("particles_inserted").unwrap(),
        ts.last("inflow_owed").unwrap(),
    );
    let due = (5e7 * t).floor();
    println!("after {t:.3e} s: inserted {ins}, owed {owed}, due {due}");
    assert!(owed > 0.0 && ins > 0.0, "{ins} {owed}");
    assert!((ins + owed - due).abs() <= 1.0, "{ins} + {owed} != {due}");
    // Ended normally, the stage says it was short.
    let until = format!("{}", t + 1e-9);
    let (code, o) = couple(&c, &["--resume", "auto", "--until", &until]);
    assert_eq!(code, 0, "{o}");
    assert!(
        o.contains("warning: the inflow is") && o.contains("inflow_owed"),
        "{o}"
    );
}

/// The newest checkpoint of a coupled run and its diagnostics.
fn last_checkpoint(run_dir: &Path) -> (CheckpointReader, TimeSeries) {
    let f = latest_in(run_dir, "ckpt").unwrap();
    let r = CheckpointReader::open(&f, &[Stage::Couple]).unwrap();
    let ts = r.restore().unwrap();
    (r, ts)
}

/// The coupled stage's arguments on a prepared case into `<dir>/run`, quiet, with extra ones.
fn couple_args(c: &Case, extra: &[&str]) -> Vec<String> {
    let run_dir = c.dir.join("run");
    let mut args: Vec<String> = [
        "--scene",
        &c.scene,
        "--mesh",
        &c.mesh,
        "--bed",
        &c.bed,
        "-o",
        run_dir.to_str().unwrap(),
        "--quiet",
    ]
    .map(String::from)
    .to_vec();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The coupled stage on a prepared case into `<dir>/run`, quiet, with extra arguments.
fn couple(c: &Case, extra: &[&str]) -> (i32, String) {
    let args = couple_args(c, extra);
    let refs: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    run(COUPLE, &refs)
}

/// Issue 26: `couple.inflow_box_x_m` / `inflow_box_z_m` place the inflow where the scene says,
/// here over the front of the tiny roof (x 1.5-1.62 m, top 0.3 m, bed 8 mm): every parcel
/// inserted in the first CFD steps is in that box (they start at rest and move micrometres).
#[test]
fn the_inflow_enters_in_the_box_the_scene_gives() {
    let (x, z) = ([1.51, 1.55], [0.33, 0.37]);
    let c = prepare(
        "box",
        &format!("inflow_box_x_m = {x:?}\ninflow_box_z_m = {z:?}\nspinup_time_s = 0.0"),
    );
    let run_dir = c.dir.join("run");
    let (code, o) = couple(&c, &["--max-cfd-steps", "3"]);
    assert_eq!(code, 75, "{o}");
    let (r, ts) = last_checkpoint(&run_dir);
    let inserted = ts.last("particles_inserted").unwrap() as usize;
    let p = restore_dem(&r).unwrap().particles;
    let tol = 1e-4;
    let in_box = p
        .pos
        .iter()
        .filter(|q| {
            q[0] > x[0] - tol && q[0] < x[1] + tol && q[2] > z[0] - tol && q[2] < z[1] + tol
        })
        .count();
    let above_bed = p.pos.iter().filter(|q| q[2] > 0.32).count();
    println!("{inserted} inserted, {in_box} in the box, {above_bed} above the bed");
    assert!(inserted > 0, "the inflow inserted nothing: {o}");
    assert_eq!(in_box, inserted, "parcels outside the box");
    assert_eq!(above_bed, inserted, "a parcel entered elsewhere");
}

/// The cost log gets a row at every checkpoint, so a run killed without warning (a session's or
/// a job's hard end) keeps the cost of what it checkpointed; the rows tile the simulated time.
#[test]
fn the_cost_log_keeps_every_checkpointed_stretch() {
    let c = prepare("cost", "checkpoint_interval_s = 1e-9");
    let run_dir = c.dir.join("run");
    let rows = || {
        // Complete rows only: the killed run below is read while it appends.
        let text = std::fs::read_to_string(run_dir.join("cost.tsv")).unwrap_or_default();
        text.split_inclusive('\n')
            .skip(1)
            .filter(|l| l.ends_with('\n'))
            .filter_map(|l| {
                let f: Vec<f64> = l
                    .trim_end()
                    .split('\t')
                    .filter_map(|f| f.parse().ok())
                    .collect();
                (f.len() == 9).then_some(f)
            })
            .collect::<Vec<_>>()
    };
    // A checkpoint every CFD step: 4 steps, 4 rows, end to end.
    let (code, o) = couple(&c, &["--max-cfd-steps", "4"]);
    assert_eq!(code, 75, "{o}");
    let r = rows();
    assert_eq!(r.len(), 4, "{r:?}");
    for w in r.windows(2) {
        assert_eq!(w[0][1], w[1][0], "rows not end to end: {r:?}");
    }
    assert!(r.iter().all(|w| w[2] > 0.0 && w[1] > w[0]), "{r:?}");
    let steps_per_row = r[0][7];
    assert!(steps_per_row >= 1.0 && r.iter().all(|w| w[7] == steps_per_row));
    // Killed (SIGKILL: nothing runs at the end) after a few more checkpoints: the rows still
    // reach the newest checkpoint but for at most the one being written when it died.
    let mut child = Command::new(COUPLE)
        .args(couple_args(&c, &["--resume", "auto", "--until", "10"]))
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while rows().len() < 7 && t0.elapsed().as_secs() < 300 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let r = rows();
    assert!(r.len() >= 7, "{r:?}");
    let (_, ts) = last_checkpoint(&run_dir);
    let t_ckpt = ts.last("time").unwrap();
    let logged = r.last().unwrap()[1];
    let one = r[0][1] - r[0][0];
    assert!(
        // (the log prints times to the microsecond)
        logged <= t_ckpt + 1e-6 && logged >= t_ckpt - one * 1.5,
        "rows end at {logged} s, newest checkpoint {t_ckpt} s"
    );
    // Resumed from that checkpoint, the rows go on from it.
    let (code, o) = couple(&c, &["--resume", "auto", "--max-cfd-steps", "2"]);
    assert_eq!(code, 75, "{o}");
    let r2 = rows();
    assert_eq!(r2.len(), r.len() + 2);
    assert!((r2[r.len()][0] - t_ckpt).abs() < 1e-6, "{r2:?}");
}
