//! Progress of long work: a bar over indicatif on a terminal; off a terminal (batch jobs, logs)
//! a plain line every `--log-every` seconds with the position, the rate, the ETA and the
//! caller's status (the simulated time, the kinetic energy); nothing when the caller asks for
//! quiet.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Seconds between progress lines off a terminal (f64 bits); 0 turns them off. Set once by a
/// stage's `--log-every`.
static LOG_EVERY_S: AtomicU64 = AtomicU64::new(0x404E_0000_0000_0000); // 60.0

/// The interval of the progress lines written off a terminal; 0 for none.
pub fn set_log_every(seconds: f64) {
    LOG_EVERY_S.store(seconds.max(0.0).to_bits(), Ordering::Relaxed);
}

static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A stage's `--quiet`, for displays made deep in the library (the steady air solve).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Both settings from a stage's flags.
pub fn configure(quiet: bool, log_every_s: f64) {
    set_quiet(quiet);
    set_log_every(log_every_s);
}

fn log_every() -> f64 {
    f64::from_bits(LOG_EVERY_S.load(Ordering::Relaxed))
}

/// `1h 02m`, `7m 05s`, `12s`.
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let s = s.max(0.0).round() as u64;
    match (s / 3600, (s % 3600) / 60, s % 60) {
        (0, 0, sec) => format!("{sec}s"),
        (0, m, sec) => format!("{m}m {sec:02}s"),
        (h, m, _) => format!("{h}h {m:02}m"),
    }
}

struct LogLines {
    what: String,
    every_s: f64,
    start: Instant,
    /// Position when the work (re)started, for the rate; time of the last line; status.
    state: Mutex<(Option<u64>, Instant, String)>,
}

impl LogLines {
    fn new(what: &str, every_s: f64) -> Self {
        let now = Instant::now();
        LogLines {
            what: what.into(),
            every_s,
            start: now,
            state: Mutex::new((None, now, String::new())),
        }
    }
}

/// A progress display for a known amount of work (steps, snapshots, runs).
pub struct Progress {
    bar: ProgressBar,
    log: Option<LogLines>,
}

impl Progress {
    /// `len` units of work labelled `what`: a bar on a terminal, lines every `--log-every`
    /// seconds off one, nothing if `quiet`.
    pub fn new(len: u64, what: &str, quiet: bool) -> Self {
        let quiet = quiet || QUIET.load(Ordering::Relaxed);
        if !quiet && std::io::stderr().is_terminal() {
            Self::with_visibility(len, what, true)
        } else {
            Self::lines(len, what, quiet)
        }
    }

    /// As `new`, but lines every `--log-every` seconds even on a terminal: for displays that
    /// run side by side, whose bars would draw over each other.
    pub fn lines(len: u64, what: &str, quiet: bool) -> Self {
        let quiet = quiet || QUIET.load(Ordering::Relaxed);
        let mut p = Self::with_visibility(len, what, false);
        if !quiet && log_every() > 0.0 {
            p.log = Some(LogLines::new(what, log_every()));
        }
        p
    }

    /// Log lines every `every_s` seconds whatever stderr is (tests, forced logging).
    pub fn logging(len: u64, what: &str, every_s: f64) -> Self {
        let mut p = Self::with_visibility(len, what, false);
        p.log = Some(LogLines::new(what, every_s));
        p
    }

    /// As `new`, with the visibility decided by the caller (tests, forced display).
    pub fn with_visibility(len: u64, what: &str, visible: bool) -> Self {
        let target = if visible {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = ProgressBar::with_draw_target(Some(len), target);
        // The template is a literal known to parse; fall back to the default style if a future
        // indicatif rejects it rather than failing a simulation over a cosmetic detail.
        let style = ProgressStyle::with_template(
            "{msg:>10} [{elapsed_precise}] {bar:40} {pos}/{len} ({per_sec}, ETA {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar.set_message(what.to_string());
        Self { bar, log: None }
    }

    pub fn is_hidden(&self) -> bool {
        self.bar.is_hidden()
    }
    /// Whether anything is shown (a bar or log lines): callers skip building a status nobody
    /// reads.
    pub fn is_shown(&self) -> bool {
        !self.bar.is_hidden() || self.log.is_some()
    }
    pub fn inc(&self, n: u64) {
        self.bar.inc(n);
        self.maybe_log(false);
    }
    pub fn set_position(&self, pos: u64) {
        self.bar.set_position(pos);
        self.maybe_log(false);
    }
    pub fn position(&self) -> u64 {
        self.bar.position()
    }
    /// The status shown beside the position (bar message, or the log line's tail).
    pub fn set_message(&self, msg: &str) {
        self.bar.set_message(msg.to_string());
        if let Some(l) = &self.log {
            if let Ok(mut s) = l.state.lock() {
                s.2 = msg.to_string();
            }
        }
    }
    pub fn finish(&self) {
        self.bar.finish();
        self.maybe_log(true);
    }

    /// The log line for the current position, if one is due (or `force`d at the end).
    pub fn log_line(&self, force: bool) -> Option<String> {
        let l = self.log.as_ref()?;
        let mut s = l.state.lock().ok()?;
        let pos = self.bar.position();
        let len = self.bar.length().unwrap_or(0);
        let pos0 = *s.0.get_or_insert(pos);
        let now = Instant::now();
        if !force && now.duration_since(s.1).as_secs_f64() < l.every_s {
            return None;
        }
        s.1 = now;
        let el = now.duration_since(l.start).as_secs_f64();
        let rate = (pos - pos0.min(pos)) as f64 / el.max(1e-9);
        let eta = if rate > 0.0 {
            duration(len.saturating_sub(pos) as f64 / rate)
        } else {
            "?".into()
        };
        let pct = 100.0 * pos as f64 / len.max(1) as f64;
        Some(format!(
            "{}: {pos}/{len} ({pct:.1} %), {rate:.3} /s, elapsed {}, ETA {eta}{}{}",
            l.what,
            duration(el),
            if s.2.is_empty() { "" } else { "; " },
            s.2
        ))
    }

    fn maybe_log(&self, force: bool) {
        if let Some(line) = self.log_line(force) {
            eprintln!("{line}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_people_write_them() {
        assert_eq!(duration(12.4), "12s");
        assert_eq!(duration(425.0), "7m 05s");
        assert_eq!(duration(3720.0), "1h 02m");
        assert_eq!(duration(f64::INFINITY), "?");
    }

    #[test]
    fn a_log_line_gives_position_rate_eta_and_status() {
        let p = Progress::logging(200, "couple", 1e9);
        p.set_position(50);
        // Not due yet (the interval is long); forced, it is written.
        assert!(p.log_line(false).is_none());
        std::thread::sleep(std::time::Duration::from_millis(50));
        p.set_position(100);
        p.set_message("t = 0.5000 s");
        let line = p.log_line(true).unwrap();
        assert!(
            line.starts_with("couple: 100/200 (50.0 %), ") && line.ends_with("; t = 0.5000 s"),
            "{line}"
        );
        // 50 units in about 50 ms: about 1,000 /s, 100 left: an ETA of a fraction of a second.
        assert!(line.contains("ETA 0s"), "{line}");
    }
}
