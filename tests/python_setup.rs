//! Issue 24: every make target that runs a Python script sets up what it needs on a fresh
//! machine. `make pyenv` makes the shared virtual environment in a clean folder (no packages of
//! the machine's own Python visible), and each benchmark driver then imports all it uses
//! (`--help` runs every import, then exits).

use std::path::Path;
use std::process::Command;

#[test]
fn pyenv_gives_every_script_its_imports() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let env = std::env::temp_dir().join(format!("snowdrift-pyenv-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&env);
    let o = Command::new("make")
        .current_dir(root)
        .args(["--no-print-directory", "pyenv"])
        .arg(format!("PYENV={}", env.display()))
        .env_remove("PYTHONPATH")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "make pyenv: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let py = env.join("bin/python");
    for script in [
        "benches/bench_dem.py",
        "benches/bench_cfd.py",
        "benches/bench_case1.py",
        "benches/compare_runs.py",
        "benches/bed_motion.py",
        "benches/peers/liggghts/deep_bed.py",
    ] {
        let o = Command::new(&py)
            .current_dir(root)
            .args([script, "--help"])
            .env_remove("PYTHONPATH")
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{script}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // A second make is a no-op: the environment is made once.
    let o = Command::new("make")
        .current_dir(root)
        .args(["--no-print-directory", "-q", "pyenv"])
        .arg(format!("PYENV={}", env.display()))
        .status()
        .unwrap();
    assert!(
        o.success(),
        "make -q pyenv says the environment is out of date"
    );
    let _ = std::fs::remove_dir_all(&env);
}
