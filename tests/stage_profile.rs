//! snowdrift-profile end to end on synthetic checkpoints written through the library (the
//! schema of docs/design.md §5): flat bed, wedge, a run directory with air, and bad inputs.

use snowdrift::checkpoint::{
    save_dem, write_f64, write_u64, write_v3, CheckpointReader, CheckpointWriter, Clock,
    Provenance, Stage,
};
use snowdrift::dem::blowup::KeMonitor;
use snowdrift::dem::{DemRng, DemState, PairContacts, Particles, WallContacts};
use snowdrift::diagnostics::TimeSeries;
use snowdrift::mesh::{self, Grid};
use snowdrift::scene::{LoadedScene, Scene};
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

const D: f64 = 0.003;
const R: f64 = D / 2.0;
/// Seven layers of 3 mm: the scene's h0 is the lattice's depth exactly.
const H0: f64 = 0.021;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_snowdrift-profile")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("stage-profile-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// quick.toml with h0 = 21 mm, written into `dir`.
fn scene_in(dir: &Path, extra_replace: Option<(&str, &str)>) -> LoadedScene {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.toml"))
            .unwrap()
            .replace("initial_depth_m = 0.02", &format!("initial_depth_m = {H0}"));
    let text = match extra_replace {
        Some((a, b)) => text.replace(a, b),
        None => text,
    };
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    Scene::load(&p).unwrap()
}

/// A simple-cubic bed on the lower roof, `layers(x - x0)` layers per column, 3 columns across
/// the slab; plus a saltating particle and a slow particle floating well above the bed (both
/// must be left out).
fn bed(scene: &Scene, layers: impl Fn(f64) -> usize) -> Particles {
    let g = &scene.geometry;
    let mut p = Particles::default();
    let ncol = (g.lower_roof_length_m.unwrap() / D).round() as usize;
    for i in 0..ncol {
        let xr = R + D * i as f64;
        for k in 0..layers(xr) {
            for j in 0..3 {
                p.push(
                    [
                        g.lower_roof_x_m.unwrap() + xr,
                        R + D * j as f64,
                        g.lower_roof_height_m.unwrap() + R + D * k as f64,
                    ],
                    R,
                    30.0,
                    0,
                );
            }
        }
    }
    p.push(
        [
            g.lower_roof_x_m.unwrap() + 0.3,
            R,
            g.lower_roof_height_m.unwrap() + 0.2,
        ],
        R,
        30.0,
        0,
    );
    let n = p.len();
    p.vel[n - 1] = [3.0, 0.0, 0.5];
    p.push(
        [
            g.lower_roof_x_m.unwrap() + 0.5,
            R,
            g.lower_roof_height_m.unwrap() + 0.25,
        ],
        R,
        30.0,
        0,
    );
    p
}

fn dem_state(p: Particles, time_s: f64, step: u64) -> DemState {
    DemState {
        particles: p,
        pair_contacts: PairContacts::default(),
        wall_contacts: WallContacts::default(),
        rng: DemRng::new(7, 0).export(),
        step,
        time_s,
        removed: 0,
        forces_valid: false,
        ke_monitor: KeMonitor::new(),
        neighbour_reference: None,
        neighbour_reference_skin: None,
        neighbour_relisted: 0,
    }
}

/// x-face velocities ((nx+1) nz): `inside` over the lower roof (x/H 0-3, z/H 1-2), U0 elsewhere.
fn u_faces(grid: &Grid, scene: &Scene, u0: f64, inside: f64) -> Vec<f64> {
    let g = &scene.geometry;
    let (nx, nz) = (grid.nx(), grid.nz());
    let mut u = vec![u0; (nx + 1) * nz];
    for k in 0..nz {
        for i in 0..=nx {
            let (x, z) = (grid.xf[i], grid.zc(k));
            if x >= g.lower_roof_x_m.unwrap()
                && x <= g.lower_roof_x_m.unwrap() + g.lower_roof_length_m.unwrap()
                && z >= g.lower_roof_height_m.unwrap()
                && z <= g.higher_roof_height_m.unwrap()
            {
                u[i + (nx + 1) * k] = inside * u0;
            }
        }
    }
    u
}

fn write_file(
    path: &Path,
    stage: Stage,
    scene: &LoadedScene,
    p: Option<Particles>,
    time_s: f64,
    fluid: Option<&[f64]>,
) {
    write_file_lean(path, stage, scene, p, time_s, fluid, false)
}

fn write_file_lean(
    path: &Path,
    stage: Stage,
    scene: &LoadedScene,
    p: Option<Particles>,
    time_s: f64,
    fluid: Option<&[f64]>,
    lean: bool,
) {
    let grid = mesh::build_stepped_roof(&scene.scene);
    let _turn = turn();
    let w = CheckpointWriter::create(path, stage, &Provenance::from_scene(scene)).unwrap();
    let step = (time_s * 1e5).round() as u64;
    if let Some(p) = p {
        if stage == Stage::Snapshot && lean {
            // A lean snapshot: /particles only (id, radius, position, velocity), no contacts.
            let g = w.group("particles").unwrap();
            write_u64(&g, "id", &p.id, "1").unwrap();
            write_f64(&g, "radius", &p.radius, "m").unwrap();
            write_v3(&g, "position", &p.pos, "m").unwrap();
            write_v3(&g, "velocity", &p.vel, "m/s").unwrap();
        } else {
            save_dem(&w, &dem_state(p, time_s, step)).unwrap();
        }
    }
    w.save(&Clock {
        step,
        time_s,
        dt_s: 1e-5,
        coupling_counter: step / 50,
    })
    .unwrap();
    w.save(&grid).unwrap();
    if let Some(u) = fluid {
        let g = w.group("fluid").unwrap();
        write_f64(&g, "u", u, "m/s").unwrap();
        let nc = grid.nx() * grid.nz();
        write_f64(&g, "w", &vec![0.0; grid.nx() * (grid.nz() + 1)], "m/s").unwrap();
        for (n, unit) in [
            ("p", "Pa"),
            ("k", "m^2/s^2"),
            ("epsilon", "m^2/s^3"),
            ("nu_t", "m^2/s"),
            ("alpha_f", "1"),
        ] {
            write_f64(
                &g,
                n,
                &vec![if n == "alpha_f" { 1.0 } else { 0.0 }; nc],
                unit,
            )
            .unwrap();
        }
    }
    let mut ts = TimeSeries::new(&[
        ("time", "s"),
        ("particles_on_roof", "1"),
        ("ke_mean_j", "J"),
    ]);
    ts.push(&[time_s, 0.0, 0.0]);
    w.save(&ts).unwrap();
    w.commit().unwrap();
}

fn run(args: &[&str]) -> (i32, String, String) {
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

/// profile.csv rows as (x_over_h, s_over_sd, surface_m, count).
fn read_csv(path: &Path) -> Vec<(f64, f64, f64, usize)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (a, b, c, d) = (
        col("x_over_h"),
        col("s_over_sd"),
        col("surface_m"),
        col("count"),
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[a].parse().unwrap(),
                f[b].parse().unwrap(),
                f[c].parse().unwrap(),
                f[d].parse().unwrap(),
            )
        })
        .collect()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn count_tag(svg: &Path, tag: &str, colour: Option<&str>) -> usize {
    let text = std::fs::read_to_string(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name(tag))
        .filter(|n| {
            colour.is_none_or(|c| {
                n.attribute("stroke")
                    .is_some_and(|s| s.eq_ignore_ascii_case(c))
                    || n.attribute("fill")
                        .is_some_and(|s| s.eq_ignore_ascii_case(c))
            })
        })
        .count()
}

#[test]
fn stage_profile_flat_bed_gives_unit_depth() {
    let d = tmpdir("flat");
    let scene = scene_in(&d, None);
    let f = d.join("ckpt-0000000100.h5");
    write_file(
        &f,
        Stage::Couple,
        &scene,
        Some(bed(&scene.scene, |_| 7)),
        0.001,
        None,
    );
    let out = d.join("out");
    let (code, stdout, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        f.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    let rows = read_csv(&out.join("profile.csv"));
    // quick.toml: L = 0.9 m, bins of 0.03 m -> 30 bins, 10 columns x 3 x 7 particles each.
    assert_eq!(rows.len(), 30);
    let (mut worst, mut worst_surf) = (0.0f64, 0.0f64);
    for (xh, s, surf, n) in &rows {
        worst = worst.max((s - 1.0).abs());
        worst_surf = worst_surf.max((surf / H0 - 1.0).abs());
        assert_eq!(*n, 210, "bin at x/H {xh}");
    }
    println!("flat bed: max |s/S_d - 1| = {worst:.2e}, max |surface/h0 - 1| = {worst_surf:.2e}");
    assert!(worst < 0.01, "s/S_d off by {worst}");
    assert!(worst_surf < 0.01, "surface off by {worst_surf}");
    let m = json(&out.join("metrics.json"));
    for key in [
        "s_d_m",
        "h0_m",
        "bin_width_m",
        "solid_fraction",
        "n_resting",
        "peak_s_over_sd",
        "peak_x_over_h",
        "end_erosion_depth_m",
        "stable",
        "x_over_h",
        "evolution_times_s",
        "evolution_s_over_smax",
        "solid_fraction_source",
        "measured_bulk_solid_fraction",
        "rest_rule",
        "asce7",
        "en1991",
    ] {
        assert!(m.get(key).is_some(), "metrics.json lacks '{key}': {m}");
    }
    assert_eq!(m["n_resting"].as_u64().unwrap(), 300 * 3 * 7);
    assert!((m["s_d_m"].as_f64().unwrap() - H0).abs() < 1e-12);
    assert!(m["end_erosion_depth_m"].as_f64().unwrap().abs() < 0.01 * H0);
    // A simple cubic lattice fills pi/6 of a box (span 11 mm holds 3 columns of 3 mm: 9/11 of it).
    let phi = m["solid_fraction"].as_f64().unwrap();
    let expect = std::f64::consts::PI / 6.0 * (3.0 * D / 0.011);
    println!("phi {phi:.5} vs lattice {expect:.5}");
    assert!((phi - expect).abs() < 1e-3 * expect);
    for f in [
        "profile.svg",
        "profile.png",
        "evolution.svg",
        "evolution.png",
        "stable.svg",
        "stable.png",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 500, "{f}");
    }
    // profile.h5: a result file of the scene, stage "profile".
    let turn_guard = turn();
    let r = CheckpointReader::open(out.join("profile.h5"), &[Stage::Profile]).unwrap();
    r.require_scene(&scene).unwrap();
    let g = r.group("profile").unwrap();
    let s = snowdrift::checkpoint::read_f64(&g, "s_over_sd").unwrap();
    assert_eq!(s.len(), 30);
    assert!(s.iter().all(|v| (v - 1.0).abs() < 0.01));
    drop(g);
    drop(r);
    drop(turn_guard);
    // Nothing left behind by the staging.
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(left.is_empty());
}

#[test]
fn stage_profile_wedge_peak_position() {
    let d = tmpdir("wedge");
    let scene = scene_in(&d, None);
    // A triangular drift peaking at 0.615 m from the windward edge (x/H 2.05, a bin centre).
    let layers = |xr: f64| {
        let tri = (1.0 - (xr - 0.615).abs() / 0.3).max(0.0);
        (7.0 * (0.5 + 2.0 * tri)).round() as usize
    };
    let f = d.join("snap-0000000100.h5");
    // A lean snapshot (/particles only): the stage must not need the contact history.
    write_file_lean(
        &f,
        Stage::Snapshot,
        &scene,
        Some(bed(&scene.scene, layers)),
        0.001,
        None,
        true,
    );
    let out = d.join("out");
    let (code, stdout, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        f.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    assert!(stdout.is_empty(), "--quiet prints nothing: {stdout}");
    let m = json(&out.join("metrics.json"));
    let (px, ps) = (
        m["peak_x_over_h"].as_f64().unwrap(),
        m["peak_s_over_sd"].as_f64().unwrap(),
    );
    // phi comes from this bed with h0 = 21 mm, so s/S_d = (layers in the bin) / (mean layers).
    let cols: Vec<usize> = (0..300).map(|i| layers(R + D * i as f64)).collect();
    let mean = cols.iter().sum::<usize>() as f64 / 300.0;
    let peak_bin = cols[200..210].iter().sum::<usize>() as f64 / 10.0;
    let expect = peak_bin / mean;
    println!("wedge: peak s/S_d {ps:.4} at x/H {px:.4}; expected {expect:.4} at 2.05");
    assert!((px - 2.05).abs() < 0.05, "peak at x/H {px}");
    assert!((ps - expect).abs() < 0.01 * expect, "peak {ps} vs {expect}");
}

#[test]
fn stage_profile_run_directory_evolution_and_air() {
    let d = tmpdir("dir");
    let scene = scene_in(&d, None);
    let run_dir = d.join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    let grid = mesh::build_stepped_roof(&scene.scene);
    let u0 = snowdrift::stages::profile::inlet_u0(&scene.scene);
    // Flat at t = 0, then a ramp of 5..9 layers that stays: stable from t = 0.1 s (window 0.2 s).
    let ramp = |xr: f64| 5 + (4.0 * xr / 0.9).floor() as usize;
    type Layers<'a> = &'a dyn Fn(f64) -> usize;
    let snaps: [(f64, Layers, f64); 3] =
        [(0.0, &|_| 7, 1.0), (0.1, &ramp, -0.2), (0.3, &ramp, -0.2)];
    for (t, layers, inside) in snaps {
        let step = (t * 1e5).round() as u64;
        let u = u_faces(&grid, &scene.scene, u0, inside);
        write_file(
            &run_dir.join(format!("snap-{step:010}.h5")),
            Stage::Snapshot,
            &scene,
            Some(bed(&scene.scene, layers)),
            t,
            Some(&u),
        );
    }
    // A restart checkpoint of another scene: ignored, since snapshots are preferred.
    let other = scene_in(
        &tmpdir("dir-other"),
        Some(("name = \"quick\"", "name = \"other\"")),
    );
    write_file(
        &run_dir.join("ckpt-0000099999.h5"),
        Stage::Couple,
        &other,
        Some(bed(&other.scene, |_| 3)),
        0.5,
        None,
    );
    write_file(
        &run_dir.join("flow0.h5"),
        Stage::Flow,
        &scene,
        None,
        0.0,
        Some(&u_faces(&grid, &scene.scene, u0, -0.3)),
    );
    let out = d.join("out");
    // Dry run: validates, prints the plan, writes nothing.
    let (code, stdout, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        run_dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--dry-run",
    ]);
    assert_eq!(code, 0, "stderr {stderr}");
    assert!(
        stdout.contains("dry run") && stdout.contains("u-snow"),
        "{stdout}"
    );
    assert!(!out.join("profile.csv").exists());

    let (code, stdout, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        run_dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    println!("{stdout}");
    let m = json(&out.join("metrics.json"));
    let times: Vec<f64> = m["evolution_times_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(times, vec![0.0, 0.1, 0.3]);
    // 0.3 s of snapshots: too short for the default window means (two windows of 0.2 s), so no
    // verdict; the snapshot measure beside it sees the bed unchanged from 0.1 s on.
    assert_eq!(m["stable"]["measure"], "window_mean");
    assert!(m["stable"]["t_stable_s"].is_null(), "{}", m["stable"]);
    assert!(m["stable"]["final_change"].is_null(), "{}", m["stable"]);
    let snap = m["stable"]["snapshot_change"].as_f64().unwrap();
    assert!(snap < 0.05, "snapshot change {snap}");
    // The strip: one rectangle per (snapshot, bin) band cell at least.
    let rects = count_tag(&out.join("evolution.svg"), "rect", None);
    println!("evolution.svg: {rects} rects for 3 x 30 cells");
    assert!(rects >= 3 * 30, "rects {rects}");
    // The stable-state figure without a stable state: the last snapshots (all three), each a
    // line plus its legend, and no window means.
    for i in 0..3 {
        let n = count_tag(
            &out.join("stable.svg"),
            "polyline",
            Some(&snowdrift::report::series_colour_hex(i)),
        );
        assert_eq!(n, 2, "stable.svg series {i}");
    }
    assert_eq!(
        count_tag(
            &out.join("stable.svg"),
            "polyline",
            Some(&snowdrift::report::series_colour_hex(3))
        ),
        0
    );
    // With a criteria file, its stable-state rule is the one used: pipelines/quick.criteria.toml
    // has a window of 0.005 s. Snapshots 0.1 s apart leave the window before each one empty,
    // so there is no verdict (rather than a verdict from one snapshot).
    let out_c = d.join("out-criteria");
    let criteria =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.criteria.toml");
    let (code, stdout, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        run_dir.to_str().unwrap(),
        "--criteria",
        criteria.to_str().unwrap(),
        "-o",
        out_c.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "stdout {stdout}\nstderr {stderr}");
    let mc = json(&out_c.join("metrics.json"));
    assert_eq!(
        mc["stable"]["window_s"].as_f64(),
        Some(0.005),
        "{}",
        mc["stable"]
    );
    assert!(mc["stable"]["final_change"].is_null(), "{}", mc["stable"]);
    assert_eq!(
        mc["stable"]["window_mean_history"]
            .as_array()
            .map(|a| a.len()),
        Some(0)
    );
    // A criteria file that is not there: exit 2, naming it.
    let (code, _, stderr) = run(&[
        "--scene",
        scene.path.to_str().unwrap(),
        "--input",
        run_dir.to_str().unwrap(),
        "--criteria",
        "no-such.criteria.toml",
        "-o",
        out_c.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("no-such.criteria.toml"), "{stderr}");
    // Fig. 13 maps and the step-box minimum of u/U0 (cell centres average two faces).
    for f in ["u-snow.svg", "u-snow.png", "u-nosnow.svg", "u-nosnow.png"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    let fl = json(&out.join("fluid.json"));
    let (ws, wo) = (
        fl["min_u_over_u0_step_box_with_snow"].as_f64().unwrap(),
        fl["min_u_over_u0_step_box_without_snow"].as_f64().unwrap(),
    );
    println!("step box min u/U0: with snow {ws}, without {wo}; U0 {u0:.4} m/s");
    assert!((ws + 0.2).abs() < 1e-9 && (wo + 0.3).abs() < 1e-9);
    // U0 = 24 (0.3/10)^0.16 for quick.toml.
    assert!((u0 - 24.0 * 0.03f64.powf(0.16)).abs() < 1e-12);
    assert!((fl["u0_m_s"].as_f64().unwrap() - u0).abs() < 1e-12);
}

#[test]
fn stage_profile_bad_inputs_exit_2() {
    let d = tmpdir("bad");
    let scene = scene_in(&d, None);
    let f = d.join("snap-0000000001.h5");
    write_file(
        &f,
        Stage::Snapshot,
        &scene,
        Some(bed(&scene.scene, |_| 7)),
        0.01,
        None,
    );
    let out = d.join("out");
    let args = |scene: &Path, input: &Path| {
        run(&[
            "--scene",
            scene.to_str().unwrap(),
            "--input",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
    };
    // Another scene: one key the run depends on changed (another bin width would be accepted:
    // the profile's own keys are not the run's, tests/stage_keys.rs).
    let other_dir = tmpdir("bad-other");
    let other = scene_in(
        &other_dir,
        Some(("reference_speed_m_s = 24.0", "reference_speed_m_s = 20.0")),
    );
    let (code, _, err) = args(&other.path, &f);
    println!("wrong scene: {err}");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("snap-0000000001.h5")
            && err.contains("inlet.reference_speed_m_s = 24.0 (file) vs 20.0 (scene)"),
        "{err}"
    );
    // Missing file.
    let (code, _, err) = args(&scene.path, &d.join("nope.h5"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nope.h5"), "{err}");
    // Wrong stage: a mesh file.
    let m = d.join("mesh.h5");
    let turn_guard = turn();
    let w = CheckpointWriter::create(&m, Stage::Mesh, &Provenance::from_scene(&scene)).unwrap();
    w.save(&mesh::build_stepped_roof(&scene.scene)).unwrap();
    w.commit().unwrap();
    drop(turn_guard);
    let (code, _, err) = args(&scene.path, &m);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("mesh.h5") && err.contains("mesh"), "{err}");
    // Empty run directory.
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, _, err) = args(&scene.path, &empty);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("empty") && err.contains("snap-"), "{err}");
    // No particles on the roof: the bed lies on the ground upwind.
    let mut p = Particles::default();
    for i in 0..50 {
        p.push([0.2 + D * i as f64, R, R], R, 30.0, 0);
    }
    let g = d.join("ground.h5");
    write_file(&g, Stage::Snapshot, &scene, Some(p), 0.01, None);
    let (code, _, err) = args(&scene.path, &g);
    println!("no particles on the roof: {err}");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("ground.h5") && err.contains("no particles rest on the roof"),
        "{err}"
    );
    assert!(!out.join("profile.csv").exists());
}
