//! Records the git commit in the binaries so each checkpoint's `producer` names the code that wrote it.
use std::process::Command;

fn main() {
    let hash = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    // --no-optional-locks: a plain `git status` refreshes and rewrites the index it is about to
    // be watched through (below), so every build would make the next one rebuild the crate.
    let dirty = Command::new("git")
        .args([
            "--no-optional-locks",
            "status",
            "--porcelain",
            "--untracked-files=no",
        ])
        .output()
        .ok()
        .map(|o| !o.stdout.is_empty())
        .unwrap_or(false);
    let tag = if dirty { format!("{hash}-dirty") } else { hash };
    println!("cargo:rustc-env=SNOWDRIFT_GIT_HASH={tag}");
    // In a git worktree `.git` is a file, so watch the real git directory's HEAD and index: a
    // path that does not exist makes cargo rerun this script, and rebuild the crate, every time.
    let git_dir = Command::new("git")
        .args(["rev-parse", "--git-dir"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match git_dir {
        Some(dir) => {
            println!("cargo:rerun-if-changed={dir}/HEAD");
            println!("cargo:rerun-if-changed={dir}/index");
        }
        // Not a git checkout (a source tarball): the hash is "unknown" and never changes.
        None => println!("cargo:rerun-if-changed=build.rs"),
    }
}
