//! Stage 5: simulation-time and inlet-speed calibration from a sweep of coupled runs
//! (Sect. 3.3 and 3.5, Eqs. 25-34) -> out/calibration.toml, calibration.csv, charts.
//! `snowdrift-calibrate sweep` writes the sweep's point scenes for `make calibrate`;
//! `snowdrift-calibrate rebase` relabels the shared settled bed for a point.

use clap::{Parser, Subcommand};
use snowdrift::calibration::rebase::rebase;
use snowdrift::calibration::sweep::SweepPlan;
use snowdrift::cli::{finish, init_threads, StageError};
use snowdrift::scene::Scene;
use snowdrift::stages::calibrate::{
    read_run, record, run, CalibrateOptions, DEFAULT_WINDOW_FRACTION,
};
use std::path::PathBuf;
use std::process::ExitCode;

/// Fit the inlet speed as a power law of the mean particle kinetic energy and the inflow rate
/// (Eq. 34) over a sweep of short coupled runs, report the physical time each run stands for
/// (Eqs. 25-30, Case 1 storm: 100 mm in 24 h), and give the compensated inlet speed for a target
/// inflow rate. Prints the Eqs. (25)-(30) figures of the scene and the Table 3 bookkeeping.
#[derive(Parser, Debug)]
#[command(
    name = "snowdrift-calibrate",
    version,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Args {
    #[command(subcommand)]
    cmd: Option<Cmd>,
    /// Scene file (TOML) being calibrated; every run must share its geometry.
    #[arg(long, required = true)]
    scene: Option<PathBuf>,
    /// Run directories of the coupled stage; each contributes its latest ckpt-<step>.h5, whose
    /// own scene (root attribute scene_toml) gives its inlet speed, inflow rate and input mode.
    /// A run is named by its directory, or by the parent of a directory named `run`.
    #[arg(long, num_args = 1.., required = true)]
    runs: Vec<PathBuf>,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// Inflow rate n_tC [1/s] for which to compute the compensated inlet speed (Eq. 34).
    #[arg(long)]
    target_rate: Option<f64>,
    /// Mean particle kinetic energy [J] the compensated speed keeps (default: that of the run of
    /// --scene, else of the run with inflow at the lowest rate).
    #[arg(long)]
    target_energy: Option<f64>,
    /// Run (by name) whose mean particle kinetic energy the compensated speed keeps.
    #[arg(long)]
    target_run: Option<String>,
    /// Share of each run, at its end, over which the mean particle energy is time-averaged.
    #[arg(long, default_value_t = DEFAULT_WINDOW_FRACTION)]
    window_fraction: f64,
    /// The storm the runs stand for: its snow depth [m] (with --storm-hours; default Case 1's
    /// 100 mm in 24 h, Sect. 4.5).
    #[arg(long)]
    storm_depth_m: Option<f64>,
    /// The storm's duration [h] (with --storm-depth-m).
    #[arg(long)]
    storm_hours: Option<f64>,
    /// Validate the scene and the runs, print the figures, write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Folder of run records (kept in git): each run read from its checkpoint leaves
    /// <records>/<run>.json there, and a run whose folder holds no checkpoint is read from it.
    #[arg(long)]
    records: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Write the record of one finished run (what the fit reads of it) into a records folder,
    /// so that the sweep's point need not run again on another machine.
    Record {
        /// The scene being calibrated (the sweep's base).
        #[arg(long)]
        scene: PathBuf,
        /// The run directory.
        #[arg(long)]
        run: PathBuf,
        #[arg(long, default_value_t = DEFAULT_WINDOW_FRACTION)]
        window_fraction: f64,
        /// The records folder.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Check a sweep plan (pipelines/calibrate/*.toml) and write <out>/points.mk,
    /// <out>/base/scene.toml and <out>/<point>/scene.toml; unchanged files are left alone.
    Sweep {
        /// The plan file.
        #[arg(long)]
        plan: PathBuf,
        /// Sweep folder.
        #[arg(short, long, default_value = "out/calibrate")]
        output: PathBuf,
        /// List the points and write nothing.
        #[arg(long)]
        dry_run: bool,
    },
    /// Copy a settled bed (or a mesh) relabelled for a scene that agrees with its own in every
    /// table the stage reads.
    Rebase {
        /// The checkpoint to copy (stage settle or mesh).
        #[arg(long)]
        from: PathBuf,
        /// The scene the copy is for.
        #[arg(long)]
        scene: PathBuf,
        /// The copy.
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn sweep(plan: PathBuf, output: PathBuf, dry_run: bool) -> Result<(), StageError> {
    let p = SweepPlan::load(&plan).map_err(StageError::bad_input)?;
    println!(
        "sweep {}: {} points on {} ({} s each after spin-up), target n_tC = {} /s",
        plan.display(),
        p.points.len(),
        p.base_path.display(),
        p.spec.end_time_s,
        p.spec.target_rate_per_s
    );
    for pt in &p.points {
        println!(
            "  {}: mode {}, v_b {} m/s, n_tC {} /s",
            pt.id, pt.input_mode, pt.inlet_speed_m_s, pt.inflow_rate_per_s
        );
    }
    if dry_run {
        return Ok(());
    }
    let written = p.write(&output).map_err(|e| StageError {
        code: 1,
        message: e,
    })?;
    println!(
        "{} file(s) new or changed in {}",
        written.len(),
        output.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let a = Args::parse();
    let r = match a.cmd {
        Some(Cmd::Sweep {
            plan,
            output,
            dry_run,
        }) => sweep(plan, output, dry_run),
        Some(Cmd::Record {
            scene,
            run: dir,
            window_fraction,
            output,
        }) => Scene::load(&scene)
            .map_err(StageError::from)
            .and_then(|s| read_run(&dir, &s, window_fraction))
            .and_then(|r| record::save(&r, window_fraction, &output))
            .map(|p| println!("wrote {}", p.display())),
        Some(Cmd::Rebase {
            from,
            scene,
            output,
        }) => Scene::load(&scene)
            .map_err(StageError::from)
            .and_then(|s| rebase(&from, &s, &output).map_err(StageError::bad_input))
            .map(|p| println!("wrote {} (relabelled from {})", p.display(), from.display())),
        None => init_threads(a.threads).and_then(|()| {
            run(&CalibrateOptions {
                scene: a.scene.unwrap_or_default(),
                runs: a.runs,
                output: a.output,
                target_rate: a.target_rate,
                target_energy: a.target_energy,
                target_run: a.target_run,
                window_fraction: a.window_fraction,
                storm: (a.storm_depth_m, a.storm_hours),
                quiet: a.quiet,
                dry_run: a.dry_run,
                records: a.records,
            })
            .map(|_| ())
        }),
    };
    finish("snowdrift-calibrate", r)
}
