//! What the stage tests share: the quick scene shrunk to a few hundred grains and the running
//! of a stage binary with its exit code and its output.

use std::path::Path;
use std::process::Command;

/// The quick scene on a 0.12 m roof with 8 mm of snow, 0.02 m bins and 5 ms of coupled time,
/// named `name`, with `edits` (old, new) applied to its text (each must be found).
pub fn tiny_scene_text(name: &str, edits: &[(&str, &str)]) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut t = std::fs::read_to_string(root.join("pipelines/quick.toml"))
        .unwrap()
        .replace("name = \"quick\"", &format!("name = \"{name}\""))
        .replace("lower_roof_length_m = 0.9", "lower_roof_length_m = 0.12")
        .replace("initial_depth_m = 0.02", "initial_depth_m = 0.008")
        .replace("bin_width_m = 0.03", "bin_width_m = 0.02")
        .replace("end_time_s = 0.015", "end_time_s = 0.005");
    for (a, b) in edits {
        assert!(t.contains(a), "{a}");
        t = t.replace(a, b);
    }
    t
}

/// Run `bin` with `args` in `cwd` (None: the test's own): (exit code, stdout and stderr).
pub fn run_in(bin: &Path, cwd: Option<&Path>, args: &[&str]) -> (i32, String) {
    let mut c = Command::new(bin);
    if let Some(d) = cwd {
        c.current_dir(d);
    }
    let out = c
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", bin.display()));
    (
        out.status.code().unwrap_or(-1),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

/// `run_in` from the test's own folder.
pub fn run(bin: &str, args: &[&str]) -> (i32, String) {
    run_in(Path::new(bin), None, args)
}
