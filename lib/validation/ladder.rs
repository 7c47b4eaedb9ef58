//! The verification ladder (docs/design.md §4) as the tests measured it: each rung's test records its
//! figure (measured, reference, tolerance) in `out/ladder/`, and the validation report lists them,
//! so the report shows the accuracy of every physics term beside the case it validates.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One measured figure of a verification test.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rung {
    /// 1 DEM, 2 air, 3 coupling (docs/design.md §4).
    pub rung: u8,
    /// The test that measured it (`file::function`).
    pub test: String,
    /// What was measured, with its unit.
    pub quantity: String,
    pub measured: f64,
    pub reference: f64,
    /// Where the reference comes from.
    pub source: String,
    /// Allowed |measured - reference|, in the quantity's unit (0 for a one-sided bound).
    pub tolerance: f64,
    /// "within" (|measured - reference| <= tolerance) or "at_least" (measured >= reference).
    #[serde(default = "within")]
    pub comparison: String,
    pub pass: bool,
    /// Version of the code (crate version + git hash) that measured it.
    pub producer: String,
}

impl Rung {
    pub fn new(
        rung: u8,
        test: &str,
        quantity: &str,
        measured: f64,
        reference: f64,
        tolerance: f64,
        source: &str,
    ) -> Rung {
        Rung {
            rung,
            test: test.into(),
            quantity: quantity.into(),
            measured,
            reference,
            source: source.into(),
            tolerance,
            comparison: within(),
            pass: (measured - reference).abs() <= tolerance,
            producer: crate::checkpoint::producer(),
        }
    }

    /// A one-sided requirement: measured >= minimum (e.g. an observed order of accuracy).
    pub fn at_least(
        rung: u8,
        test: &str,
        quantity: &str,
        measured: f64,
        minimum: f64,
        source: &str,
    ) -> Rung {
        Rung {
            comparison: "at_least".into(),
            tolerance: 0.0,
            pass: measured >= minimum,
            ..Rung::new(rung, test, quantity, measured, minimum, 0.0, source)
        }
    }
}

fn within() -> String {
    "within".into()
}

/// Where the tests leave their records: `out/ladder/` in the crate root.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("out")
        .join("ladder")
}

fn file_name(r: &Rung) -> String {
    let key: String = format!("{}-{}", r.test, r.quantity)
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("{key}.json")
}

/// Record a figure (write to a temporary file, then rename, so a reader never sees half of one).
/// A test calls this after its assertion inputs are computed; failing to write is not a test
/// failure (the figure is still asserted), so the error is returned for the caller to ignore.
pub fn record(r: &Rung) -> std::io::Result<PathBuf> {
    record_in(&default_dir(), r)
}

pub fn record_in(dir: &Path, r: &Rung) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(file_name(r));
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(r)?)?;
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

/// Every record in `dir`, by rung then test; unreadable files are skipped with their names
/// returned so the report can say so.
pub fn read_all(dir: &Path) -> (Vec<Rung>, Vec<String>) {
    let (mut rungs, mut bad) = (Vec::new(), Vec::new());
    let Ok(entries) = std::fs::read_dir(dir) else {
        return (rungs, bad);
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    for f in files {
        match std::fs::read_to_string(&f)
            .ok()
            .and_then(|t| serde_json::from_str::<Rung>(&t).ok())
        {
            Some(r) => rungs.push(r),
            None => bad.push(f.display().to_string()),
        }
    }
    rungs.sort_by(|a, b| (a.rung, &a.test, &a.quantity).cmp(&(b.rung, &b.test, &b.quantity)));
    (rungs, bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_round_trip_and_judge_their_tolerance() {
        let dir = std::env::temp_dir().join(format!("ladder-{}", std::process::id()));
        let a = Rung::new(3, "t::a", "v_t [m/s]", 1.0959, 1.10, 0.011, "Eq. (8)");
        let b = Rung::new(1, "t::b", "e [-]", 0.5, 0.4, 0.008, "input");
        assert!(a.pass && !b.pass);
        record_in(&dir, &a).unwrap();
        record_in(&dir, &b).unwrap();
        std::fs::write(dir.join("junk.json"), "{").unwrap();
        let (all, bad) = read_all(&dir);
        assert_eq!(all, vec![b, a]);
        assert_eq!(bad.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
