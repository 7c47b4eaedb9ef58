//! The cost log of a run folder (`cost.tsv`): one row per stretch between checkpoints of the
//! coupled stage, appended as each checkpoint is written, so that a run resumed across sessions
//! and machines (or killed without warning) keeps the wall time of each stretch of simulated
//! time and where it went.

use std::io::Write;
use std::path::Path;

/// File name of the log inside a run folder.
pub const COST_LOG: &str = "cost.tsv";

const HEADER: &str =
    "t_start_s\tt_end_s\twall_s\tdem_s\tair_s\tcoupling_s\tio_s\tdem_steps\tthreads\n";

/// One stretch of simulated time and its wall time per phase [s]. The air's step
/// runs beside the DEM sub-steps (`stages::couple::step`), so `air_s` and `dem_s` overlap and
/// the phases may sum to more than `wall_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostRow {
    pub t_start_s: f64,
    pub t_end_s: f64,
    pub wall_s: f64,
    pub dem_s: f64,
    pub air_s: f64,
    pub coupling_s: f64,
    pub io_s: f64,
    pub dem_steps: u64,
    pub threads: usize,
}

/// Append `row` to `dir/cost.tsv` (with the header when the file is new).
pub fn append(dir: &Path, row: &CostRow) -> std::io::Result<()> {
    let path = dir.join(COST_LOG);
    let new = !path.exists();
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)?;
    let mut text = String::new();
    if new {
        text.push_str(HEADER);
    }
    text.push_str(&format!(
        "{:.6}\t{:.6}\t{:.3}\t{:.3}\t{:.3}\t{:.3}\t{:.3}\t{}\t{}\n",
        row.t_start_s,
        row.t_end_s,
        row.wall_s,
        row.dem_s,
        row.air_s,
        row.coupling_s,
        row.io_s,
        row.dem_steps,
        row.threads
    ));
    f.write_all(text.as_bytes())
}

/// The rows of `dir/cost.tsv` (empty if absent; malformed rows are skipped).
pub fn read(dir: &Path) -> Vec<CostRow> {
    let Ok(text) = std::fs::read_to_string(dir.join(COST_LOG)) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let x = |i: usize| f.get(i)?.parse::<f64>().ok();
            Some(CostRow {
                t_start_s: x(0)?,
                t_end_s: x(1)?,
                wall_s: x(2)?,
                dem_s: x(3)?,
                air_s: x(4)?,
                coupling_s: x(5)?,
                io_s: x(6)?,
                dem_steps: f.get(7)?.parse().ok()?,
                threads: f.get(8)?.parse().ok()?,
            })
        })
        .collect()
}

/// Wall time per simulated second over all rows and the DEM's share of it (None without a
/// stretch of simulated time).
pub fn per_simulated_second(rows: &[CostRow]) -> Option<(f64, f64)> {
    let sim: f64 = rows.iter().map(|r| r.t_end_s - r.t_start_s).sum();
    let wall: f64 = rows.iter().map(|r| r.wall_s).sum();
    let dem: f64 = rows.iter().map(|r| r.dem_s).sum();
    (sim > 0.0 && wall > 0.0).then(|| (wall / sim, dem / wall))
}
