//! `make pareto`: the speed-accuracy sweep (issue 8). `sweep` writes the point scenes and
//! points.mk from a plan; `time` runs one stage of a point and logs its wall and CPU time;
//! `report` gathers the finished points into pareto.csv, pareto.md and the chart; `compare`
//! sets a study's points side by side (issue 25's cohesion study).

use clap::{Parser, Subcommand};
use snowdrift::cli::{finish, StageError};
use snowdrift::pareto::compare;
use snowdrift::pareto::output::{collect, write_report};
use snowdrift::pareto::timing::run_timed;
use snowdrift::pareto::ParetoPlan;
use std::path::PathBuf;
use std::process::ExitCode;

/// The speed-accuracy Pareto sweep: one-at-a-time points from a base scene, each a resumable
/// chain of stages, judged by wall time and depth-profile error against the finest run.
#[derive(Parser, Debug)]
#[command(name = "snowdrift-pareto", version)]
struct Args {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Check a plan (pipelines/pareto/*.toml) and write <out>/points.mk and
    /// <out>/<point>/scene.toml; unchanged files are left alone.
    Sweep {
        #[arg(long)]
        plan: PathBuf,
        #[arg(short, long, default_value = "out/pareto")]
        output: PathBuf,
        /// List the points and write nothing.
        #[arg(long)]
        dry_run: bool,
    },
    /// Run a command and append "stage, wall s, CPU s, exit code" to a log; exits with the
    /// command's code.
    Time {
        #[arg(long)]
        log: PathBuf,
        #[arg(long)]
        stage: String,
        #[arg(last = true, required = true)]
        cmd: Vec<String>,
    },
    /// Gather the sweep into pareto.csv, pareto.md, pareto.svg and pareto.png.
    Report {
        #[arg(long)]
        plan: PathBuf,
        /// The sweep folder.
        #[arg(long, default_value = "out/pareto")]
        sweep: PathBuf,
        /// Markdown appended to pareto.md (the reading of the front, the machine).
        #[arg(long)]
        notes: Option<PathBuf>,
        #[arg(short, long, default_value = "validation/pareto")]
        output: PathBuf,
    },
    /// Compare the points of a study: their final (or, while running, partial) depth profiles
    /// on one chart and per point the stable time, bare length, end depth, peak, grains on
    /// the roof and cost -> report.md, summary.csv, profiles.svg/png.
    Compare {
        #[arg(long)]
        plan: PathBuf,
        #[arg(long, default_value = "out/pareto")]
        sweep: PathBuf,
        /// The report's title.
        #[arg(long, default_value = "Study")]
        title: String,
        /// Slab width the grains on the roof are counted for [m] (Case 1's 0.011 m).
        #[arg(long, default_value_t = 0.011)]
        count_span_m: f64,
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let a = Args::parse();
    let r = match a.cmd {
        Cmd::Sweep {
            plan,
            output,
            dry_run,
        } => ParetoPlan::load(&plan)
            .map_err(StageError::bad_input)
            .and_then(|p| {
                println!(
                    "pareto sweep {}: {} points on {}, reference {}",
                    plan.display(),
                    p.points.len(),
                    p.base_path.display(),
                    p.spec.reference
                );
                for (pt, shared) in p.points.iter().zip(&p.shares_base_bed) {
                    println!(
                        "  {:<10} {:<28} {}{}",
                        pt.id,
                        pt.knob,
                        pt.set
                            .iter()
                            .map(|(k, v)| format!("{k} = {v}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        if *shared { "  (base bed)" } else { "" }
                    );
                }
                if dry_run {
                    return Ok(());
                }
                let w = p.write(&output).map_err(|e| StageError {
                    code: 1,
                    message: e,
                })?;
                println!("{} file(s) new or changed in {}", w.len(), output.display());
                Ok(())
            }),
        Cmd::Time { log, stage, cmd } => match run_timed(&log, &stage, &cmd) {
            Ok(0) => Ok(()),
            Ok(c) => return ExitCode::from(c.clamp(1, 255) as u8),
            Err(e) => Err(StageError {
                code: 1,
                message: e,
            }),
        },
        Cmd::Compare {
            plan,
            sweep,
            title,
            count_span_m,
            output,
        } => ParetoPlan::load(&plan)
            .map_err(StageError::bad_input)
            .and_then(|p| {
                let rows = compare::collect(&p, &sweep, Some(&output), count_span_m);
                let files =
                    compare::write(&p, &sweep, &rows, &title, &output).map_err(|e| StageError {
                        code: 1,
                        message: e,
                    })?;
                for r in &rows {
                    println!("{:<18} {:<12} t = {:.2} s", r.id, r.status, r.t_end_s);
                }
                for f in files {
                    println!("wrote {}", f.display());
                }
                Ok(())
            }),
        Cmd::Report {
            plan,
            sweep,
            notes,
            output,
        } => ParetoPlan::load(&plan)
            .map_err(StageError::bad_input)
            .and_then(|p| {
                let notes = match notes {
                    Some(n) => std::fs::read_to_string(&n)
                        .map_err(|e| StageError::bad_input(format!("{}: {e}", n.display())))?,
                    None => String::new(),
                };
                let rows = collect(&p, &sweep).map_err(StageError::bad_input)?;
                let files = write_report(&p, &rows, &notes, &output).map_err(|e| StageError {
                    code: 1,
                    message: e,
                })?;
                for r in &rows {
                    println!(
                        "  {:<10} wall {:>7.0} s  L2 {:>8}  {}{}",
                        r.id,
                        r.wall_s,
                        r.accuracy
                            .map_or("-".into(), |a| format!("{:.4}", a.l2_s_over_sd)),
                        if r.on_front { "front " } else { "" },
                        r.status
                    );
                }
                for f in files {
                    println!("wrote {}", f.display());
                }
                Ok(())
            }),
    };
    finish("snowdrift-pareto", r)
}
