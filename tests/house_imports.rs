//! Issue 21: no import circles in `lib/`. Each source file is a module; a file that names
//! another (`use super::x`, `super::x::f`, `crate::a::b`) depends on it. A module may lean on
//! its parent (`super::Error` of a `mod.rs`) and a parent re-exports its children, so edges
//! between a module and its ancestors are not counted; between any other two files a circle
//! means a shared item lives in the wrong file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `lib/profile/depth.rs` -> ["profile", "depth"]; `lib/profile/mod.rs` -> ["profile"].
fn module_of(lib: &Path, f: &Path) -> Vec<String> {
    let rel = f.strip_prefix(lib).unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|l| l == "mod" || l == "lib") {
        parts.pop();
    }
    parts
}

/// Module paths a file names, resolved against its own module.
fn references(text: &str, me: &[String]) -> Vec<Vec<String>> {
    let mut out = vec![];
    // Only code: drop line comments (doc comments cite modules in prose).
    let code: String = text
        .lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n");
    let word = |c: char| c.is_alphanumeric() || c == '_';
    for (start, anchor) in [("crate::", 0usize), ("super::", 1)] {
        let mut rest = code.as_str();
        while let Some(i) = rest.find(start) {
            let before = rest[..i].chars().last();
            rest = &rest[i + start.len()..];
            if before.is_some_and(word) {
                continue;
            }
            // super::super:: ...
            let mut ups = anchor;
            let mut tail = rest;
            while let Some(t) = tail.strip_prefix("super::") {
                ups += 1;
                tail = t;
            }
            let path: Vec<String> = tail
                .split("::")
                .map(|s| s.chars().take_while(|c| word(*c)).collect::<String>())
                .take_while(|s| !s.is_empty())
                .collect();
            let base: Vec<String> = if start == "crate::" {
                vec![]
            } else {
                // A file's `super` is its parent module; in a mod.rs, `super` is one more up.
                me[..me.len().saturating_sub(ups)].to_vec()
            };
            out.push(base.into_iter().chain(path).collect());
        }
    }
    out
}

type Edges = BTreeMap<Vec<String>, BTreeSet<Vec<String>>>;

/// The dependency edges between the files of `lib` and every circle among them.
fn circles_in(lib: &Path) -> (Edges, BTreeSet<Vec<String>>) {
    let mut fs = vec![];
    files(lib, &mut fs);
    let modules: BTreeMap<Vec<String>, PathBuf> =
        fs.iter().map(|f| (module_of(lib, f), f.clone())).collect();
    // The longest module prefix of a path that is a file of ours.
    let resolve = |p: &[String]| -> Option<Vec<String>> {
        (1..=p.len())
            .rev()
            .map(|n| p[..n].to_vec())
            .find(|m| modules.contains_key(m))
    };
    let is_prefix = |a: &[String], b: &[String]| a.len() <= b.len() && b[..a.len()] == *a;
    let mut edges: Edges = BTreeMap::new();
    for (m, f) in &modules {
        let text = std::fs::read_to_string(f).unwrap();
        // `super` of lib/a/b.rs and of lib/a/b/mod.rs is the same module, a.
        let me = m.clone();
        for r in references(&text, &me) {
            if let Some(t) = resolve(&r) {
                if t != *m && !is_prefix(&t, m) && !is_prefix(m, &t) {
                    edges.entry(m.clone()).or_default().insert(t);
                }
            }
        }
    }
    // Every circle, as the files on it.
    let mut circles = BTreeSet::new();
    for start in modules.keys() {
        let mut stack = vec![(start.clone(), vec![start.clone()])];
        while let Some((at, path)) = stack.pop() {
            for n in edges.get(&at).into_iter().flatten() {
                if n == start {
                    let mut c: Vec<String> = path.iter().map(|p| p.join("::")).collect();
                    c.sort();
                    circles.insert(c);
                } else if !path.contains(n) && path.len() < 6 {
                    let mut p = path.clone();
                    p.push(n.clone());
                    stack.push((n.clone(), p));
                }
            }
        }
    }
    (edges, circles)
}

#[test]
fn lib_has_no_import_circles() {
    let (edges, circles) = circles_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("lib"));
    assert!(circles.is_empty(), "import circles in lib/: {circles:?}");
    // The check sees real dependencies: the coupled stage uses the DEM set-up.
    assert!(edges[&vec!["stages".to_string(), "couple".to_string()]]
        .contains(&vec!["stages".to_string(), "dem_setup".to_string()]));
}

#[test]
fn a_circle_between_two_files_is_found() {
    let d = std::env::temp_dir().join(format!("snowdrift-circles-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("profile")).unwrap();
    std::fs::write(d.join("lib.rs"), "pub mod profile;\n").unwrap();
    std::fs::write(
        d.join("profile/mod.rs"),
        "pub mod depth;\npub mod resting;\npub struct E;\n",
    )
    .unwrap();
    std::fs::write(
        d.join("profile/depth.rs"),
        "use super::resting::Rule;\nuse super::E;\npub struct Strip;\n",
    )
    .unwrap();
    std::fs::write(d.join("profile/resting.rs"), "// super::depth in a comment does not count\npub struct Rule(crate::profile::depth::Strip);\n").unwrap();
    let (_, circles) = circles_in(&d);
    assert_eq!(
        circles.into_iter().collect::<Vec<_>>(),
        vec![vec![
            "profile::depth".to_string(),
            "profile::resting".to_string()
        ]]
    );
    let _ = std::fs::remove_dir_all(&d);
}
