//! A column-oriented time series of named diagnostics (one row per sample), stored in the
//! checkpoint's `/diagnostics` group and written as CSV.

use crate::checkpoint::{read_attr_str, read_f64, write_attr_str, write_f64, Checkpoint};
use std::path::Path;

#[derive(Clone, Debug, PartialEq, Default)]
pub struct TimeSeries {
    /// Column names and units, e.g. ("time", "s").
    pub columns: Vec<(String, String)>,
    /// One vector per column, all of the same length.
    pub values: Vec<Vec<f64>>,
}

impl TimeSeries {
    pub fn new(columns: &[(&str, &str)]) -> Self {
        TimeSeries {
            columns: columns
                .iter()
                .map(|(n, u)| (n.to_string(), u.to_string()))
                .collect(),
            values: vec![Vec::new(); columns.len()],
        }
    }

    pub fn len(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Append one sample; `row` must give every column in order.
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(
            row.len(),
            self.columns.len(),
            "a sample needs one value per column"
        );
        for (col, &v) in self.values.iter_mut().zip(row) {
            col.push(v);
        }
    }

    /// This series with the columns of `template` in its order: a column the series lacks is
    /// added, NaN ("not recorded") for the rows already there.
    pub fn conform_to(mut self, template: &TimeSeries) -> TimeSeries {
        let n = self.len();
        let mut out = TimeSeries {
            columns: template.columns.clone(),
            values: Vec::with_capacity(template.columns.len()),
        };
        for (name, _) in &template.columns {
            match self.columns.iter().position(|(c, _)| c == name) {
                Some(k) => out.values.push(std::mem::take(&mut self.values[k])),
                None => out.values.push(vec![f64::NAN; n]),
            }
        }
        out
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|(n, _)| n == name)
            .map(|i| self.values[i].as_slice())
    }

    pub fn last(&self, name: &str) -> Option<f64> {
        self.column(name).and_then(|c| c.last().copied())
    }

    /// Write as CSV (header `name [unit]`), through a temporary file and a rename.
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let tmp = path.with_extension("csv.tmp");
        {
            let mut w = csv::Writer::from_path(&tmp)?;
            w.write_record(self.columns.iter().map(|(n, u)| format!("{n} [{u}]")))?;
            for r in 0..self.len() {
                w.write_record(self.values.iter().map(|c| format!("{:.9e}", c[r])))?;
            }
            w.flush()?;
        }
        std::fs::rename(tmp, path)
    }
}

impl Checkpoint for TimeSeries {
    const GROUP: &'static str = "diagnostics";

    fn save(&self, g: &hdf5::Group) -> hdf5::Result<()> {
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        write_attr_str(g, "columns", &names.join(","))?;
        for ((n, u), v) in self.columns.iter().zip(&self.values) {
            write_f64(g, n, v, u)?;
        }
        Ok(())
    }

    fn restore(g: &hdf5::Group) -> hdf5::Result<Self> {
        let names = read_attr_str(g, "columns")?;
        let mut ts = TimeSeries::default();
        for n in names.split(',').filter(|s| !s.is_empty()) {
            let ds = g.dataset(n)?;
            let unit = read_attr_str(&ds, "units").unwrap_or_default();
            ts.columns.push((n.to_string(), unit));
            ts.values.push(read_f64(g, n)?);
        }
        if ts.values.windows(2).any(|w| w[0].len() != w[1].len()) {
            return Err("diagnostics columns differ in length".into());
        }
        Ok(ts)
    }
}

/// Index of the first sample of the last `fraction` of the sampled time span of `t`, after
/// checking `t` and `v` (same length, t strictly increasing, fraction in (0, 1]).
fn window_start(t: &[f64], v: &[f64], fraction: f64) -> Result<usize, String> {
    if t.is_empty() || t.len() != v.len() {
        return Err(format!("{} times and {} values", t.len(), v.len()));
    }
    if !(fraction > 0.0 && fraction <= 1.0) {
        return Err(format!("window fraction {fraction} must be in (0, 1]"));
    }
    if t.windows(2).any(|w| !(w[1] > w[0])) {
        return Err("the time column does not increase strictly".into());
    }
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let start = t1 - fraction * (t1 - t0);
    Ok(t.iter()
        .position(|&x| x >= start - 1e-12 * t1.abs().max(1.0))
        .unwrap_or(0))
}

/// Time average of `v(t)` (trapezoidal) over the last `fraction` of the sampled time span; a
/// single sample in the window is returned as it is.
pub fn window_mean(t: &[f64], v: &[f64], fraction: f64) -> Result<f64, String> {
    let first = window_start(t, v, fraction)?;
    if first == t.len() - 1 {
        return Ok(v[first]);
    }
    let (mut area, mut span) = (0.0, 0.0);
    for j in first..t.len() - 1 {
        let dt = t[j + 1] - t[j];
        area += 0.5 * (v[j] + v[j + 1]) * dt;
        span += dt;
    }
    Ok(area / span)
}

/// Sample standard deviation of `v` over the samples of the same window as [`window_mean`]'s
/// (0 for a single sample).
pub fn window_std(t: &[f64], v: &[f64], fraction: f64) -> Result<f64, String> {
    let w = &v[window_start(t, v, fraction)?..];
    if w.len() < 2 {
        return Ok(0.0);
    }
    let m = w.iter().sum::<f64>() / w.len() as f64;
    Ok((w.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (w.len() - 1) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_std_takes_window_means_samples() {
        // t = 0..10 s; the last 20 % holds t = 8, 9, 10 with v = 1, 3, 5: mean 3, sd 2.
        let t: Vec<f64> = (0..=10).map(f64::from).collect();
        let mut v = vec![100.0; 11];
        v[8..].copy_from_slice(&[1.0, 3.0, 5.0]);
        assert_eq!(window_std(&t, &v, 0.2).unwrap(), 2.0);
        assert_eq!(window_mean(&t, &v, 0.2).unwrap(), 3.0);
        assert_eq!(window_std(&t, &v, 0.01).unwrap(), 0.0);
        assert!(window_std(&t, &v[..3], 0.2).is_err());
    }

    #[test]
    fn a_series_conforms_to_new_columns_blank_for_old_rows() {
        let mut old = TimeSeries::new(&[("time", "s"), ("n", "1")]);
        old.push(&[0.0, 5.0]);
        old.push(&[1.0, 6.0]);
        let now = TimeSeries::new(&[("time", "s"), ("owed", "1"), ("n", "1")]);
        let mut c = old.conform_to(&now);
        assert_eq!(c.columns, now.columns);
        assert_eq!(c.column("n").unwrap(), &[5.0, 6.0]);
        assert!(c.column("owed").unwrap().iter().all(|v| v.is_nan()));
        c.push(&[2.0, 0.0, 7.0]);
        assert_eq!(c.len(), 3);
    }
}
