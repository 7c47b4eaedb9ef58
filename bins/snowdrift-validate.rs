//! Stage 5: judge a finished run against its criteria file and write validation/report.md.

use clap::{Parser, Subcommand};
use snowdrift::cli::{finish, StageError};
use snowdrift::scene::Scene;
use snowdrift::stages::validate::{
    criteria_for, failure_message, is_stable, next_step, run, Next, ValidateOptions,
};
use snowdrift::validation::{ladder, Criteria};
use std::path::PathBuf;
use std::process::ExitCode;

/// Validation of a coupled run: the criteria of pipelines/<scene>.criteria.toml (the paper's
/// Case 1: drift rising to x/H 2.5, the pit at the step, a stable state, n_C, the step vortex
/// with and without snow) with pass/fail, and the report with the pictures and the verification
/// ladder. Exit 0 when every required criterion holds, 1 when one fails, 2 on bad input.
#[derive(Parser, Debug)]
#[command(name = "snowdrift-validate", version)]
struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Subcommand, Debug)]
enum What {
    /// Judge the run and write report.md, criteria.json and the pictures into the output folder.
    Report {
        #[arg(long)]
        scene: PathBuf,
        /// Criteria file (TOML), e.g. pipelines/tsuchiya2002.criteria.toml.
        #[arg(long)]
        criteria: PathBuf,
        /// The coupled run's folder (diagnostics.csv).
        #[arg(long)]
        run: PathBuf,
        /// The profile stage's output folder (metrics.json, profile.csv, fluid.json, pictures).
        #[arg(long)]
        profile: PathBuf,
        /// Folder of the verification ladder's records (written by `make test`).
        #[arg(long)]
        ladder: Option<PathBuf>,
        /// Markdown file appended to the report (repeatable), e.g. the air-model comparison.
        #[arg(long)]
        append: Vec<PathBuf>,
        #[arg(short, long, default_value = "validation")]
        output: PathBuf,
        #[arg(long)]
        quiet: bool,
    },
    /// For the run-on loop: print the simulated time to run the coupled stage on to, or `done`
    /// (stable, or the criteria's cap reached; the reason on stderr).
    Next {
        #[arg(long)]
        scene: PathBuf,
        #[arg(long)]
        criteria: PathBuf,
        #[arg(long)]
        profile: PathBuf,
    },
    /// Exit 0 if the paper report in `output` holds a record of the scene's case made with the
    /// scene as it is now (`make paper` then does not run the case again), 1 if not (why, on
    /// stderr).
    Recorded {
        #[arg(long)]
        scene: PathBuf,
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Exit 0 if the profile's last snapshots are stable by the criteria, 1 if not yet.
    Stable {
        #[arg(long)]
        criteria: PathBuf,
        #[arg(long)]
        profile: PathBuf,
    },
    /// Print how long the chain (mesh, settle, air, coupled run to the criteria's cap) will
    /// take on a machine like the one data/cost-model.toml was measured on.
    Estimate {
        #[arg(long)]
        scene: PathBuf,
        /// The criteria file whose cap the run goes to (else the scene's end time).
        #[arg(long)]
        criteria: Option<PathBuf>,
    },
    /// The paper's set of cases (make paper): Fig. 11 and 12 charts, the table per case and the
    /// verdicts into the output folder, from each case's chain. A case whose chain has not
    /// finished is listed as such.
    Paper {
        /// SCENE=OUT: a case's scene and its chain's folder (repeatable; Case 1 required).
        #[arg(long = "case", value_name = "SCENE=OUT")]
        cases: Vec<String>,
        /// SCENE=OUT of a second realisation of Case 1: their difference is the yardstick.
        #[arg(long)]
        scatter_case: Option<String>,
        /// A folder of earlier records of the cases (`<case>@<build>.json`): each is paired
        /// with the runs of its case that end at the same time, and the yardstick becomes the
        /// r.m.s. over all pairs (lib/validation/realisations.rs).
        #[arg(long, value_name = "DIR")]
        realisations: Option<PathBuf>,
        /// The published rows of Tables 3-4.
        #[arg(long, default_value = "data/reference/zhao2016_cases.csv")]
        table: PathBuf,
        #[arg(long, default_value = "The paper's cases")]
        title: String,
        /// A calibration.toml of an Eq. (34) sweep on the paper's roof (repeatable, one per
        /// input mode): the report then judges the paper's compensated speeds with it.
        #[arg(long = "compensation", value_name = "CALIBRATION_TOML")]
        compensation: Vec<PathBuf>,
        #[arg(short, long, default_value = "validation/paper")]
        output: PathBuf,
    },
    /// Write the hash of the scene keys one stage reads (mesh, bed, flow, run; profile: run plus
    /// [profile]) into a file, rewriting it only when it changes: the Makefile's stages depend
    /// on these files instead of the scene, so editing one key re-runs only what reads it.
    Keys {
        #[arg(long)]
        scene: PathBuf,
        /// mesh, bed, flow, run or profile.
        #[arg(long)]
        scope: String,
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let r = match Args::parse().what {
        What::Report {
            scene,
            criteria,
            run: run_dir,
            profile,
            ladder: l,
            append,
            output,
            quiet,
        } => run(&ValidateOptions {
            scene,
            criteria,
            run: run_dir,
            profile,
            ladder: l.unwrap_or_else(ladder::default_dir),
            appendices: append,
            output,
            quiet,
        })
        .and_then(|v| match failure_message(&v) {
            None => Ok(()),
            Some(m) => Err(StageError {
                code: 1,
                message: m,
            }),
        }),
        What::Next {
            scene,
            criteria,
            profile,
        } => Scene::load(&scene).map_err(StageError::from).and_then(|s| {
            let c = criteria_for(&s.scene, &criteria)?;
            match next_step(&s.scene, &c, &profile)? {
                Next::RunUntil(t) => println!("{t}"),
                Next::Done(why) => {
                    eprintln!("snowdrift-validate: {why}");
                    println!("done");
                }
            }
            Ok(())
        }),
        What::Estimate { scene, criteria } => {
            Scene::load(&scene).map_err(StageError::from).and_then(|s| {
                let until = match criteria.filter(|c| c.exists()) {
                    Some(c) => criteria_for(&s.scene, &c)?.stable_state.cap_time_s,
                    None => s.scene.couple.end_time_s,
                };
                let m = snowdrift::stages::estimate::CostModel::builtin();
                let rows = snowdrift::stages::estimate::estimate(&s, until, &m)?;
                println!("{}", snowdrift::stages::estimate::describe(&rows, &m));
                Ok(())
            })
        }
        What::Paper {
            cases,
            scatter_case,
            realisations,
            table,
            title,
            compensation,
            output,
        } => paper(
            &cases,
            scatter_case.as_deref(),
            realisations.as_deref(),
            &table,
            &compensation,
            &title,
            &output,
        ),
        What::Keys {
            scene,
            scope,
            output,
        } => Scene::load(&scene)
            .map_err(StageError::from)
            .and_then(|s| keys_file(&s.scene, &scope, &output)),
        What::Recorded { scene, output } => {
            snowdrift::validation::paper_record::load(&scene, &output)
                .map(|r| println!("{}", r.provenance))
                .map_err(|e| StageError {
                    code: 1,
                    message: e,
                })
        }
        What::Stable { criteria, profile } => Criteria::load(&criteria)
            .map_err(StageError::from)
            .and_then(|c| is_stable(&c, &profile))
            .and_then(|(stable, text)| {
                println!("{} {text}", if stable { "stable:" } else { "not stable:" });
                if stable {
                    Ok(())
                } else {
                    Err(StageError {
                        code: 1,
                        message: "not stable yet".into(),
                    })
                }
            }),
    };
    finish("snowdrift-validate", r)
}

#[allow(clippy::too_many_arguments)] // one per flag of the subcommand
fn paper(
    cases: &[String],
    scatter_case: Option<&str>,
    realisations: Option<&std::path::Path>,
    table: &std::path::Path,
    compensation: &[PathBuf],
    title: &str,
    output: &std::path::Path,
) -> Result<(), StageError> {
    use snowdrift::validation::{
        paper::{paper_rows, write, CaseResult, ReportInputs},
        paper_compensation, paper_record, realisations as rl,
    };
    // Read before any case: a bad calibration file or realisation record is refused before the
    // report is touched.
    let mut fits = vec![];
    for f in compensation {
        fits.extend(
            paper_compensation::load(f)
                .map_err(|e| StageError::bad_input(format!("--compensation {e}")))?,
        );
    }
    let earlier = match realisations {
        Some(d) => rl::load_dir(d)
            .map_err(|e| StageError::bad_input(format!("--realisations {}: {e}", d.display())))?,
        None => vec![],
    };
    let split = |arg: &str| -> Result<(PathBuf, PathBuf), StageError> {
        arg.split_once('=')
            .map(|(a, b)| (PathBuf::from(a), PathBuf::from(b)))
            .ok_or_else(|| {
                StageError::bad_input(format!(
                    "--case {arg}: expected SCENE=OUT, e.g. \
                     pipelines/zhao2016-case2-cg2.toml=out/zhao2016-case2-cg2"
                ))
            })
    };
    let rows = paper_rows(table).map_err(StageError::bad_input)?;
    // A case is read from its chain and its record re-written; a case whose chain is not here
    // is read from its record (kept in git beside the report), if the scene is unchanged.
    let (mut read, mut missing, mut sources) = (vec![], vec![], vec![]);
    let mut fresh = vec![];
    for arg in cases {
        let (scene, out) = split(arg)?;
        match CaseResult::read(&scene, &out) {
            Ok(c) => {
                fresh.push((read.len(), scene.clone(), out.clone()));
                read.push(c);
            }
            Err(e) => match paper_record::load(&scene, output) {
                Ok(r) if !r.case.x_over_h.is_empty() => {
                    sources.push(r.provenance);
                    read.push(r.case);
                }
                Ok(_) => missing.push(format!(
                    "{}: {e}; its record holds no profile",
                    scene.display()
                )),
                Err(re) => missing.push(format!("{}: {e}; {re}", scene.display())),
            },
        }
    }
    let first = read.iter().find(|c| c.table == 3 && c.case == 1).cloned();
    let seed = match scatter_case {
        None => None,
        Some(arg) => {
            let (scene, out) = split(arg)?;
            let first = first
                .as_ref()
                .ok_or_else(|| StageError::bad_input("--scatter-case needs Case 1 among --case"))?;
            match CaseResult::read(&scene, &out) {
                Ok(second) => {
                    let d = second.shape_difference(first);
                    let p =
                        paper_record::save(&second, d, &scene, &out.display().to_string(), output)
                            .map_err(StageError::bad_input)?;
                    println!("wrote {}", p.display());
                    d.map(|d| rl::SeedPair {
                        l2: d.0,
                        max_bin: d.1,
                        t_end_s: second.t_end_s,
                        case1_t_end_s: Some(first.t_end_s),
                    })
                }
                Err(e) => {
                    let r = paper_record::load(&scene, output).map_err(|re| {
                        StageError::bad_input(format!("--scatter-case {arg}: {e}; {re}"))
                    })?;
                    sources.push(r.provenance.clone());
                    let now = r
                        .case
                        .shape_difference(first)
                        .map(|d| (d, Some(first.t_end_s)));
                    now.or(r.vs_case1.map(|d| (d, None)))
                        .map(|(d, case1_t_end_s)| rl::SeedPair {
                            l2: d.0,
                            max_bin: d.1,
                            t_end_s: r.case.t_end_s,
                            case1_t_end_s,
                        })
                }
            }
        }
    };
    let sc = rl::scatter(seed, &earlier, &read);
    let mut appendix = String::new();
    if !earlier.is_empty() {
        appendix.push_str(&sc.section());
    }
    appendix.push_str(&paper_compensation::section(&read, &fits));
    let inputs = ReportInputs {
        scatter: sc.rms,
        scatter_pairs: sc.pairs.len(),
        missing: &missing,
        sources: &sources,
        appendix: &appendix,
    };
    let r = write(&read, &rows, &inputs, title, output).map_err(StageError::bad_input)?;
    for f in &r.files {
        println!("wrote {}", f.display());
    }
    for (k, scene, out) in fresh {
        let d = first
            .as_ref()
            .filter(|f| f.name != read[k].name)
            .and_then(|f| read[k].shape_difference(f));
        let p = paper_record::save(&read[k], d, &scene, &out.display().to_string(), output)
            .map_err(StageError::bad_input)?;
        println!("wrote {}", p.display());
    }
    for m in &missing {
        eprintln!("snowdrift-validate paper: not yet: {m}");
    }
    Ok(())
}

/// The hash of `scope`'s keys into `output`, untouched (mtime kept) when it is already there.
fn keys_file(s: &Scene, scope: &str, output: &std::path::Path) -> Result<(), StageError> {
    use snowdrift::scene::Scope;
    let text = match (Scope::from_name(scope), scope) {
        (Some(c), _) => format!("{}\n", s.scope_hash(c)),
        // The profile stage reads the run and the [profile] table.
        (None, "profile") => format!(
            "{}\n{}\n",
            s.scope_hash(Scope::Run),
            toml::to_string(&s.profile).unwrap_or_default()
        ),
        _ => {
            return Err(StageError::bad_input(format!(
                "--scope {scope}: allowed values are mesh, bed, flow, run, profile"
            )))
        }
    };
    if std::fs::read_to_string(output).ok().as_deref() == Some(text.as_str()) {
        return Ok(());
    }
    if let Some(d) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| StageError {
            code: 1,
            message: format!("{}: {e}", d.display()),
        })?;
    }
    std::fs::write(output, text).map_err(|e| StageError {
        code: 1,
        message: format!("{}: {e}", output.display()),
    })
}
