//! Issue 3: the settle stage on a small roof: restart equals an uninterrupted run bit for bit, the
//! thread count changes nothing, the step is refused above the stability limit, the bed settles.

use snowdrift::checkpoint::{restore_dem, CheckpointReader, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;

const MESH: &str = env!("CARGO_BIN_EXE_snowdrift-mesh");
const SETTLE: &str = env!("CARGO_BIN_EXE_snowdrift-settle");

/// The quick scene shrunk to a 0.12 m lower roof with 8 mm of snow (about 560 particles).
fn tiny_scene(dir: &Path) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("pipelines/quick.toml"))
        .unwrap()
        .replace("name = \"quick\"", "name = \"tiny\"")
        .replace("lower_roof_length_m = 0.9", "lower_roof_length_m = 0.12")
        .replace(
            "initial_depth_m = 0.02",
            "initial_depth_m = 0.008\ncheckpoint_every_steps = 100000",
        )
        .replace("bin_width_m = 0.03", "bin_width_m = 0.02");
    let text = text.replace(
        "[geometry]",
        &format!(
            "[materials]\nfile = \"{}\"\n\n[geometry]",
            root.join("data/materials/zhao2016.toml").display()
        ),
    );
    let p = dir.join("tiny.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snowdrift-settle-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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

/// A tiny scene and its mesh in a fresh folder, for settle runs.
struct Case {
    dir: PathBuf,
    scene: String,
    mesh: String,
}

impl Case {
    fn new(name: &str) -> Self {
        let dir = tmpdir(name);
        let scene = tiny_scene(&dir);
        let mesh = dir.join("mesh.h5");
        let (c, o) = run(
            MESH,
            &[
                "--scene",
                scene.to_str().unwrap(),
                "-o",
                mesh.to_str().unwrap(),
                "--quiet",
            ],
        );
        assert_eq!(c, 0, "{o}");
        Case {
            dir,
            scene: scene.to_str().unwrap().to_string(),
            mesh: mesh.to_str().unwrap().to_string(),
        }
    }

    /// snowdrift-settle on this scene and mesh into `out`, with `extra` arguments.
    fn settle(&self, out: &Path, extra: &[&str]) -> (i32, String) {
        let mut args = vec![
            "--scene",
            &self.scene,
            "--mesh",
            &self.mesh,
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run(SETTLE, &args)
    }
}

fn particles_bits(path: &Path) -> Vec<u64> {
    let r = CheckpointReader::open(path, &[Stage::Settle]).unwrap();
    let s = restore_dem(&r).unwrap();
    let p = &s.particles;
    let mut v: Vec<u64> = p.id.clone();
    for a in [&p.pos, &p.vel, &p.omega, &p.force, &p.torque] {
        v.extend(a.iter().flatten().map(|x| x.to_bits()));
    }
    v.extend(s.pair_contacts.disp.iter().flatten().map(|x| x.to_bits()));
    v.extend(s.pair_contacts.id_i.iter().copied());
    v
}

fn latest(dir: &Path) -> PathBuf {
    snowdrift::checkpoint::latest_in(dir, "settle").expect("a restart file")
}

#[test]
fn resume_equals_uninterrupted_and_threads_do_not_matter() {
    let case = Case::new("resume");
    // Uninterrupted: 3000 steps on 2 threads.
    let a = case.dir.join("a/bed.h5");
    let (c, o) = case.settle(&a, &["--max-steps", "3000", "--threads", "2", "--quiet"]);
    assert_eq!(c, 75, "budget stop exits 75: {o}");
    assert!(
        o.contains("snowdrift-settle: stopped: step budget reached") && !o.contains("error:"),
        "a planned stop is not reported as an error: {o}"
    );
    // Interrupted at 1500 on 1 thread, resumed on 2 threads.
    let b = case.dir.join("b/bed.h5");
    let (c, o) = case.settle(&b, &["--max-steps", "1500", "--threads", "1", "--quiet"]);
    assert_eq!(c, 75, "{o}");
    let (c, o) = case.settle(
        &b,
        &[
            "--max-steps",
            "1500",
            "--threads",
            "2",
            "--resume",
            "auto",
            "--quiet",
        ],
    );
    assert_eq!(c, 75, "{o}");
    let fa = latest(&case.dir.join("a/bed-restart"));
    let fb = latest(&case.dir.join("b/bed-restart"));
    assert_eq!(fa.file_name(), fb.file_name(), "both stopped at step 3000");
    let (ba, bb) = (particles_bits(&fa), particles_bits(&fb));
    assert!(ba.len() > 1000);
    assert!(
        ba == bb,
        "restart on another thread count differs from the uninterrupted run"
    );
}

#[test]
fn step_above_the_stability_limit_is_refused() {
    let case = Case::new("refuse");
    let bed = case.dir.join("bed.h5");
    let (c, o) = case.settle(&bed, &["--dt-fraction", "0.8", "--quiet"]);
    assert_eq!(c, 2, "{o}");
    assert!(
        o.contains("dt_fraction 0.8")
            && o.contains("critical fraction")
            && o.contains("--allow-unstable"),
        "{o}"
    );
    assert!(!bed.exists());
}

#[test]
fn blow_up_is_detected_and_named() {
    let case = Case::new("blowup");
    let bed = case.dir.join("bed.h5");
    let (c, o) = case.settle(&bed, &["--dt-fraction", "6", "--allow-unstable", "--quiet"]);
    assert_eq!(c, 3, "numerical failure exits 3: {o}");
    assert!(o.contains("step"), "names the step: {o}");
    assert!(
        !o.contains("NaN") || o.contains("overlap") || o.contains("kinetic") || o.contains("speed"),
        "{o}"
    );
    assert!(!bed.exists(), "no bed written from a blown-up run");
}

#[test]
fn small_bed_settles_to_h0() {
    let case = Case::new("settle");
    let bed = case.dir.join("bed.h5");
    let (c, o) = case.settle(&bed, &[]);
    assert_eq!(c, 0, "{o}");
    let r = CheckpointReader::open(&bed, &[Stage::Settle]).unwrap();
    let g = r.group("bed").unwrap();
    let get = |n: &str| snowdrift::checkpoint::read_attr_f64(&g, n).unwrap();
    let conv = snowdrift::checkpoint::read_attr_u64(&g, "converged").unwrap();
    assert_eq!(conv, 1);
    let surface = get("surface_mean_m");
    let coord = get("coordination");
    println!("tiny bed: surface {surface:.4} m (h0 0.008), solid fraction {:.3}, core {:.3}, coordination {coord:.2}", get("solid_fraction_bulk"), get("solid_fraction_core"));
    // A cohesive bed settles looser than Table 3's 0.6046 (under the contact-force cap as loose
    // as an adhesive packing, 0.3-0.55: tests/dem_bed.rs), so it stands above h0, by at most
    // 0.6046 / 0.3.
    let phi = get("solid_fraction_bulk");
    assert!(phi > 0.3 && phi < 0.55, "solid fraction {phi}");
    assert!(
        surface > 0.008 && surface < 0.008 * 0.6046 / 0.3,
        "surface {surface}"
    );
    // Connected: a grain of this thin bed (two to three grains deep) touches about two others
    // or a wall, the adhesive packings' limit (tests/dem_bed.rs).
    assert!(
        coord > 1.5,
        "a settled bed is connected: coordination {coord}"
    );
    assert!(get("ke_per_particle_j") < 1e-12);
}
