//! Stage 4: the depth profile of the lower roof from snapshots or checkpoints (Sect. 4.4,
//! Figs. 8, 9 and 13) -> out/ (profile.csv, profile.h5, charts, metrics.json).

use clap::Parser;
use snowdrift::cli::{finish, init_threads};
use snowdrift::stages::profile::{run, ProfileOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Compute the snow depth profile s(x) on the lower roof from the particles of a run: s/S_d
/// against x/H with the ASCE 7 and EN 1991-1-3 shapes (Fig. 9), its evolution s/s_max over time
/// (Fig. 8), the stable-state check, and, when the files hold the air, u/U0 with and without
/// snow (Fig. 13).
#[derive(Parser, Debug)]
#[command(name = "snowdrift-profile", version)]
struct Args {
    /// Scene file (TOML); every input must have been written for it (same scene hash).
    #[arg(long)]
    scene: PathBuf,
    /// A snapshot (snap-<step>.h5), restart checkpoint (ckpt-<step>.h5) or settled bed (bed.h5);
    /// or a run directory: all its snap-*.h5 in step order, else all its ckpt-*.h5.
    #[arg(long)]
    input: PathBuf,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// The converged air without snow (flow stage) for the u/U0 comparison; default: flow0.h5
    /// beside the input, when it exists.
    #[arg(long)]
    flow0: Option<PathBuf>,
    /// The validation's criteria file (pipelines/<scene>.criteria.toml): the stable-state test
    /// uses its tolerance, window and measure (default: 5 % over 0.2 s, by window means).
    #[arg(long)]
    criteria: Option<PathBuf>,
    /// Validate the scene and the inputs, print what would be computed and written, write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
}

fn main() -> ExitCode {
    let a = Args::parse();
    let r = init_threads(a.threads).and_then(|()| {
        run(&ProfileOptions {
            scene: a.scene,
            input: a.input,
            output: a.output,
            flow0: a.flow0,
            criteria: a.criteria,
            quiet: a.quiet,
            dry_run: a.dry_run,
        })
        .map(|_| ())
    });
    finish("snowdrift-profile", r)
}
