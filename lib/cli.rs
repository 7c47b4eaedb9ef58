//! What every stage binary shares: exit codes, thread-pool set-up and error reporting.
//!
//! Exit codes (docs/design.md §1): 0 done, 2 bad input, 3 numerical failure, 75 stopped by a signal after
//! writing a checkpoint (EX_TEMPFAIL, so a Slurm script can requeue).

use std::fmt::Display;
use std::process::ExitCode;

pub const EXIT_BAD_INPUT: u8 = 2;
pub const EXIT_NUMERICAL: u8 = 3;
pub const EXIT_SIGNAL: u8 = 75;

/// A stage's failure: the exit code and the message printed on stderr.
#[derive(Debug)]
pub struct StageError {
    pub code: u8,
    pub message: String,
}

impl StageError {
    pub fn bad_input(e: impl Display) -> Self {
        StageError {
            code: EXIT_BAD_INPUT,
            message: e.to_string(),
        }
    }
    pub fn numerical(e: impl Display) -> Self {
        StageError {
            code: EXIT_NUMERICAL,
            message: e.to_string(),
        }
    }
    pub fn signal(e: impl Display) -> Self {
        StageError {
            code: EXIT_SIGNAL,
            message: e.to_string(),
        }
    }
}

impl From<crate::scene::SceneError> for StageError {
    fn from(e: crate::scene::SceneError) -> Self {
        StageError::bad_input(e)
    }
}

impl From<crate::checkpoint::CheckpointError> for StageError {
    fn from(e: crate::checkpoint::CheckpointError) -> Self {
        match e {
            crate::checkpoint::CheckpointError::Write { .. } => StageError {
                code: 1,
                message: e.to_string(),
            },
            _ => StageError::bad_input(e),
        }
    }
}

/// Configure rayon's global pool; `None` keeps rayon's default (one thread per core).
pub fn init_threads(threads: Option<usize>) -> Result<(), StageError> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(StageError::bad_input(
                "--threads 0: allowed values are 1 or more",
            ));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| StageError::bad_input(format!("--threads {n}: {e}")))?;
    }
    Ok(())
}

/// Run a stage body and turn its result into the process exit code, printing the error.
pub fn finish(name: &str, r: Result<(), StageError>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        // A signal or a step budget is a planned stop with its checkpoint written, not a
        // failure: batch logs should not read it as one.
        Err(e) if e.code == EXIT_SIGNAL => {
            eprintln!("{name}: stopped: {}", e.message);
            ExitCode::from(e.code)
        }
        Err(e) => {
            eprintln!("{name}: error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}

/// A flag raised by SIGTERM or SIGUSR1 (Slurm's early warning), polled by long stages between
/// steps so that they finish the step, write a checkpoint and exit 75.
pub fn stop_flag() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>, StageError> {
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGUSR1,
        signal_hook::consts::SIGINT,
    ] {
        signal_hook::flag::register(sig, flag.clone()).map_err(|e| StageError {
            code: 1,
            message: format!("cannot install the signal handler: {e}"),
        })?;
    }
    Ok(flag)
}
