//! Issue 2: bad scenes exit 2 with a message that names the key; the mesh stage writes the schema.

use std::path::{Path, PathBuf};
use std::process::Command;

fn mesh_bin() -> &'static str {
    env!("CARGO_BIN_EXE_snowdrift-mesh")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snowdrift-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn quick_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/quick.toml"))
        .unwrap()
}

/// Run the mesh stage on a scene text; return (exit code, stderr).
fn run_mesh(dir: &Path, text: &str) -> (i32, String) {
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, text).unwrap();
    let out = Command::new(mesh_bin())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "--scene",
            scene.to_str().unwrap(),
            "-o",
            dir.join("mesh.h5").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn negative_roof_height_is_refused_by_key() {
    let d = tmpdir("neg");
    let text = quick_text().replace("lower_roof_height_m = 0.3", "lower_roof_height_m = -0.3");
    let (code, err) = run_mesh(&d, &text);
    assert_eq!(code, 2, "stderr: {err}");
    assert!(err.contains("geometry.lower_roof_height_m"), "{err}");
    assert!(
        err.contains("-0.3") && err.contains("> 0"),
        "value and range named: {err}"
    );
    assert!(err.contains("scene.toml"), "file named: {err}");
    assert!(!d.join("mesh.h5").exists());
}

#[test]
fn missing_required_key_is_named() {
    let d = tmpdir("missing");
    let text = quick_text().replace("higher_roof_length_m = 0.6\n", "");
    let (code, err) = run_mesh(&d, &text);
    assert_eq!(code, 2, "stderr: {err}");
    assert!(
        err.contains("lacks the stepped-roof keys") && err.contains("higher_roof_length_m"),
        "{err}"
    );
    assert!(err.contains("[geometry]"), "table named: {err}");
}

#[test]
fn misspelt_key_lists_the_valid_ones() {
    let d = tmpdir("misspelt");
    let text = quick_text().replace("lower_roof_length_m", "lower_roof_lenght_m");
    let (code, err) = run_mesh(&d, &text);
    assert_eq!(code, 2, "stderr: {err}");
    assert!(
        err.contains("unknown key") && err.contains("lower_roof_lenght_m"),
        "{err}"
    );
    assert!(err.contains("[geometry]"), "table named: {err}");
    assert!(
        err.contains("lower_roof_length_m"),
        "valid keys listed: {err}"
    );
}

#[test]
fn unknown_model_name_lists_valid_names() {
    // (folder, the edit of the quick scene, the key named, a valid name listed)
    let cases = [
        (
            "model",
            ("[inlet]", "[air]\nturbulence = \"k_omega\"\n\n[inlet]"),
            "air.turbulence",
            "realizable_ke",
        ),
        (
            "modulation",
            ("[couple]", "[couple]\nturbulence_modulation = \"damping\""),
            "couple.turbulence_modulation",
            "drag_sink",
        ),
    ];
    for (folder, (from, to), key, valid) in cases {
        let d = tmpdir(folder);
        let (code, err) = run_mesh(&d, &quick_text().replace(from, to));
        assert_eq!(code, 2, "{key}: stderr: {err}");
        assert!(err.contains(key) && err.contains(valid), "{err}");
    }
}

#[test]
fn mesh_file_has_the_schema_and_h5dump_lists_it() {
    let d = tmpdir("schema");
    let (code, err) = run_mesh(&d, &quick_text());
    assert_eq!(code, 0, "{err}");
    let h5 = d.join("mesh.h5");
    let r =
        snowdrift::checkpoint::CheckpointReader::open(&h5, &[snowdrift::checkpoint::Stage::Mesh])
            .unwrap();
    assert_eq!(r.scene_name, "quick");
    for attr in [
        "format",
        "schema_version",
        "stage",
        "producer",
        "created",
        "scene_toml",
        "scene_hash",
        "parent",
        "threads",
    ] {
        assert!(r.root().attr(attr).is_ok(), "root attribute {attr} missing");
    }
    let grid: snowdrift::mesh::Grid = r.restore().unwrap();
    assert_eq!(grid.n_cells(), grid.solid.len());
    assert!(d.join("mesh.xmf").exists(), "XDMF sidecar");
    let xmf = std::fs::read_to_string(d.join("mesh.xmf")).unwrap();
    assert!(xmf.contains("2DRectMesh") && xmf.contains("mesh.h5:/mesh/xf"));
    // h5dump, when installed (the Makefile installs hdf5-tools), sees the same structure.
    if let Ok(out) = Command::new("h5dump")
        .args(["-H", h5.to_str().unwrap()])
        .output()
    {
        let txt = String::from_utf8_lossy(&out.stdout);
        for needle in [
            "ATTRIBUTE \"format\"",
            "ATTRIBUTE \"schema_version\"",
            "ATTRIBUTE \"stage\"",
            "GROUP \"mesh\"",
            "DATASET \"xf\"",
        ] {
            assert!(txt.contains(needle), "h5dump -H lacks {needle}");
        }
    }
    assert!(
        !d.join("mesh.h5.tmp").exists(),
        "temporary file renamed away"
    );
}

#[test]
fn dry_run_prints_cells_and_writes_nothing() {
    let d = tmpdir("dry");
    let scene = d.join("scene.toml");
    std::fs::write(&scene, quick_text()).unwrap();
    let out = Command::new(mesh_bin())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "--scene",
            scene.to_str().unwrap(),
            "-o",
            d.join("mesh.h5").to_str().unwrap(),
            "--dry-run",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains("cells:") && s.contains("dx") && s.contains("ratio"),
        "{s}"
    );
    assert!(!d.join("mesh.h5").exists());
}

/// Issue 26, bad input: an inflow whose insertion box (x0 - 0.25 H .. x0, 1.1-1.3 H) would
/// start outside the domain or reach above it is refused before any work, naming the key;
/// the same geometry without inflow (input mode 1) is accepted.
#[test]
fn inflow_box_outside_the_domain_is_refused_by_key() {
    let inflow = |text: String| {
        text.replace(
            "input_mode = 1",
            "input_mode = 2\ninflow_rate_per_s = 5000.0",
        )
    };
    // Windward wall at 0.05 m: the box would start at 0.05 - 0.075 m.
    let near = quick_text().replace("lower_roof_x_m = 1.5", "lower_roof_x_m = 0.05");
    let d = tmpdir("inflow-x");
    let (code, err) = run_mesh(&d, &inflow(near.clone()));
    assert_eq!(code, 2, "stderr: {err}");
    assert!(
        err.contains("geometry.lower_roof_x_m") && err.contains("0.05") && err.contains("0.075"),
        "key, value and limit named: {err}"
    );
    assert!(!d.join("mesh.h5").exists());
    let d = tmpdir("inflow-x-mode1");
    let (code, err) = run_mesh(&d, &near);
    assert_eq!(code, 0, "input mode 1 has no box: {err}");
    // A domain lower than the box's top (1.3 x 0.3 m = 0.39 m); the higher roof 0.35 m fits.
    let low = quick_text()
        .replace("domain_height_m = 2.5", "domain_height_m = 0.38")
        .replace("higher_roof_height_m = 0.6", "higher_roof_height_m = 0.35");
    let d = tmpdir("inflow-z");
    let (code, err) = run_mesh(&d, &inflow(low));
    assert_eq!(code, 2, "stderr: {err}");
    assert!(
        err.contains("geometry.domain_height_m") && err.contains("0.39"),
        "{err}"
    );
}

/// Issue 26, bad input: a given insertion box (`couple.inflow_box_x_m`, `inflow_box_z_m`) is
/// refused when it reaches into the building, leaves the domain, comes alone, is too thin for
/// a parcel or is given without inflow; one over the roof's front is accepted.
#[test]
fn a_given_inflow_box_is_checked_by_key() {
    let with_box = |x: &str, z: &str, mode: &str| {
        let keys = [x, z]
            .iter()
            .zip(["inflow_box_x_m", "inflow_box_z_m"])
            .filter(|(v, _)| !v.is_empty())
            .map(|(v, k)| format!("{k} = {v}\n"))
            .collect::<String>();
        quick_text().replace(
            "input_mode = 1",
            &format!("input_mode = {mode}\ninflow_rate_per_s = 5000.0\n{keys}"),
        )
    };
    let cases = [
        // (x, z, mode, what stderr must name)
        (
            "[1.4, 1.6]",
            "[0.25, 0.4]",
            "2",
            vec!["couple.inflow_box_x_m", "[1.4, 1.6]", "the lower roof"],
        ),
        (
            "[2.3, 2.5]",
            "[0.5, 0.8]",
            "2",
            vec!["couple.inflow_box_x_m", "the higher roof"],
        ),
        (
            "[1.5, 1.6]",
            "[0.32, 2.6]",
            "2",
            vec!["couple.inflow_box_z_m", "[0.32, 2.6]", "2.5"],
        ),
        (
            "[1.5, 1.6]",
            "[0.32, 0.325]",
            "2",
            vec!["couple.inflow_box_z_m", "two of the largest parcel"],
        ),
        (
            "[1.5, 1.6]",
            "",
            "2",
            vec!["couple.inflow_box_x_m", "only with couple.inflow_box_z_m"],
        ),
        (
            "[1.5, 1.6]",
            "[0.32, 0.4]",
            "1",
            vec!["couple.inflow_box_x_m", "couple.input_mode 2 or 3"],
        ),
        // A value that is not a number is the range rule's, not the presence rule's.
        (
            "[nan, 1.6]",
            "[0.32, 0.4]",
            "2",
            vec!["couple.inflow_box_x_m", "[NaN, 1.6]", "must be [x0, x1]"],
        ),
    ];
    for (i, (x, z, mode, names)) in cases.iter().enumerate() {
        let mut text = with_box(x, z, mode);
        if *mode == "1" {
            text = text.replace("inflow_rate_per_s = 5000.0\n", "");
        }
        let d = tmpdir(&format!("inflow-box-{i}"));
        let (code, err) = run_mesh(&d, &text);
        assert_eq!(code, 2, "case {i}: stderr: {err}");
        for n in names {
            assert!(err.contains(n), "case {i}: {n:?} not named: {err}");
        }
        assert!(!d.join("mesh.h5").exists());
    }
    let d = tmpdir("inflow-box-ok");
    let (code, err) = run_mesh(&d, &with_box("[1.5, 1.6]", "[0.32, 0.4]", "2"));
    assert_eq!(code, 0, "a box over the roof's front: {err}");
}
