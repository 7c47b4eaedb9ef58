//! Accuracy of a sweep point against the reference (finest) run: the depth profile s/S_d of the
//! last snapshot (the profile stage's profile.csv) compared bin by bin.
//!
//! * L2 error: sqrt(mean over the common x/H bins of (s/S_d - s_ref/S_d)^2) [-, in S_d]. Bins are
//!   common when their centres agree to 1e-6 H (the bin width is a scene key, equal across the
//!   sweep; a point whose bins differ is compared on the reference's bins by linear
//!   interpolation inside its own range).
//! * Peak: |x/H of the peak - the reference's| [H] and |peak s/S_d - the reference's| [S_d], from
//!   metrics.json (peak_x_over_h, peak_s_over_sd).

use std::path::Path;

/// The final depth profile of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub x_over_h: Vec<f64>,
    pub s_over_sd: Vec<f64>,
    pub peak_x_over_h: f64,
    pub peak_s_over_sd: f64,
}

/// Errors of one profile against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accuracy {
    pub l2_s_over_sd: f64,
    pub peak_x_error_h: f64,
    pub peak_height_error_sd: f64,
    /// Bins compared.
    pub bins: usize,
}

impl Profile {
    /// Read `<dir>/profile.csv` and `<dir>/metrics.json` of the profile stage.
    pub fn read(dir: &Path) -> Result<Self, String> {
        let csv = dir.join("profile.csv");
        let text = std::fs::read_to_string(&csv).map_err(|e| format!("{}: {e}", csv.display()))?;
        let mut lines = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| format!("{}: no header", csv.display()))?
            .split(',')
            .collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| format!("{}: no column {name}", csv.display()))
        };
        let (ix, is) = (col("x_over_h")?, col("s_over_sd")?);
        let (mut x, mut s) = (vec![], vec![]);
        for (i, l) in lines.enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            let num = |k: usize| -> Result<f64, String> {
                f.get(k)
                    .and_then(|v| v.trim().parse().ok())
                    .ok_or_else(|| format!("{}: data row {}: bad number", csv.display(), i + 1))
            };
            x.push(num(ix)?);
            s.push(num(is)?);
        }
        let mpath = dir.join("metrics.json");
        let m: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(&mpath).map_err(|e| format!("{}: {e}", mpath.display()))?,
        )
        .map_err(|e| format!("{}: {e}", mpath.display()))?;
        let get = |k: &str| {
            m.get(k)
                .and_then(|v| v.as_f64())
                .ok_or_else(|| format!("{}: no number {k}", mpath.display()))
        };
        Ok(Profile {
            x_over_h: x,
            s_over_sd: s,
            peak_x_over_h: get("peak_x_over_h")?,
            peak_s_over_sd: get("peak_s_over_sd")?,
        })
    }

    /// s/S_d at x/H: the bin value where a centre matches, else linear between the neighbours;
    /// None outside the profile.
    fn at(&self, x: f64) -> Option<f64> {
        let n = self.x_over_h.len();
        if let Some(i) = self.x_over_h.iter().position(|c| (c - x).abs() < 1e-6) {
            return Some(self.s_over_sd[i]);
        }
        (1..n).find_map(|i| {
            let (a, b) = (self.x_over_h[i - 1], self.x_over_h[i]);
            (x > a && x < b).then(|| {
                let t = (x - a) / (b - a);
                self.s_over_sd[i - 1] + t * (self.s_over_sd[i] - self.s_over_sd[i - 1])
            })
        })
    }

    /// Errors of this profile against `reference`.
    /// (L2, largest bin difference) of s/S_d from `r` over their common bins.
    pub fn difference(&self, r: &Profile) -> Option<(f64, f64)> {
        let l2 = self.against(r).ok()?.l2_s_over_sd;
        let max = self
            .x_over_h
            .iter()
            .zip(&self.s_over_sd)
            .filter_map(|(x, s)| {
                let j = r.x_over_h.iter().position(|c| (c - x).abs() < 1e-6)?;
                Some((s - r.s_over_sd[j]).abs())
            })
            .fold(0.0, f64::max);
        Some((l2, max))
    }

    pub fn against(&self, reference: &Profile) -> Result<Accuracy, String> {
        let mut sum = 0.0;
        let mut bins = 0;
        for (x, sr) in reference.x_over_h.iter().zip(&reference.s_over_sd) {
            if let Some(s) = self.at(*x) {
                sum += (s - sr) * (s - sr);
                bins += 1;
            }
        }
        if bins == 0 {
            return Err("no x/H bin in common with the reference profile".into());
        }
        Ok(Accuracy {
            l2_s_over_sd: (sum / bins as f64).sqrt(),
            peak_x_error_h: (self.peak_x_over_h - reference.peak_x_over_h).abs(),
            peak_height_error_sd: (self.peak_s_over_sd - reference.peak_s_over_sd).abs(),
            bins,
        })
    }
}
