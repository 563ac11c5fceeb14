//! The overall time limit of every command and the clean stop past it or on SIGINT/SIGTERM.
//!
//! A watchdog thread waits for the deadline or a signal. Then, unless the command has already
//! finished, it takes the lock of the registry of temporary output files
//! (`files::temp_files`), removes every registered file, prints one line on stderr and ends
//! the process with the lock still held: status 3 past the time limit (no solution within it,
//! as `plan`'s own `time_limit` failure), 1 on a signal. Writers create and rename their
//! temporary files under that lock, so no half-written file is left and a set of renames made
//! under one lock (`run`'s six files) is either complete or not started. Files that were
//! completely written before the stop are whole and stay.
//!
//! Exactly one of the main thread ([`finish`]) and the watchdog decides how the process ends.
//!
//! The commands that run many independent jobs and write no file (`sweep`, `suite`) start it
//! with [`OnSignal::Finish`] instead: the first signal only sets [`interrupted`], which their
//! loop checks between jobs, so they print what finished (marked as interrupted) and exit 1;
//! a second signal, or the time limit, still stops the process at once as above.

use std::io::Write;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Default limit of the commands that plan a procedure, many motions, or stream (`--stdin`).
pub const LONG_DEFAULT_S: f64 = 600.0;
/// Default limit of the one-shot commands (`cables`, `ik`, `check`, `schema`, `workspace`).
pub const SHORT_DEFAULT_S: f64 = 60.0;

/// Set by whichever of the main thread (finished) and the watchdog (stopping) comes first.
static DECIDED: AtomicBool = AtomicBool::new(false);
/// The signal that arrived (0: none), stored by the signal handler.
static SIGNAL: AtomicUsize = AtomicUsize::new(0);
/// Set by the watchdog on the first signal of an [`OnSignal::Finish`] command.
static INTERRUPTED: AtomicUsize = AtomicUsize::new(0);

/// What the first SIGINT/SIGTERM does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnSignal {
    /// Remove the temporary files and end the process (status 1).
    Exit,
    /// Set [`interrupted`] and let the command finish the jobs under way and report what
    /// finished; a second signal ends the process as [`OnSignal::Exit`] does.
    Finish,
}

/// Why the watchdog stops the program.
#[derive(Clone, Copy, Debug)]
enum Stop {
    Deadline,
    Signal(usize),
}

/// A `--time-limit` that is not a positive, finite number of seconds (clap reports it).
#[derive(Debug, thiserror::Error)]
pub enum SecondsError {
    #[error("expected a number of seconds, got `{text}`")]
    NotANumber {
        text: String,
        #[source]
        source: std::num::ParseFloatError,
    },
    #[error("expected a positive, finite number of seconds, got `{text}`")]
    NotPositive { text: String },
}

/// Parses `--time-limit`: a positive, finite number of seconds.
pub fn parse_seconds(text: &str) -> Result<f64, SecondsError> {
    let seconds: f64 =
        text.trim().parse().map_err(|source| SecondsError::NotANumber { text: text.to_string(), source })?;
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(SecondsError::NotPositive { text: text.to_string() });
    }
    Ok(seconds)
}

/// Starts the watchdog of `command` (its name, for the message) with a limit of `seconds`.
/// A limit too large for the clock is no limit (signals are still handled).
pub fn start(command: &'static str, seconds: f64, on_signal: OnSignal) -> std::io::Result<()> {
    let deadline = Duration::try_from_secs_f64(seconds).ok().and_then(|d| Instant::now().checked_add(d));
    let mut wait = Waiter::new()?;
    std::thread::Builder::new().name("watchdog".into()).spawn(move || loop {
        let why = wait.until(deadline);
        if let (Stop::Signal(s), OnSignal::Finish) = (why, on_signal) {
            if INTERRUPTED.load(Ordering::SeqCst) == 0 && !DECIDED.load(Ordering::SeqCst) {
                // The first signal: the command's loop takes it from here. Cleared, so that a
                // second one is seen as new.
                INTERRUPTED.store(s, Ordering::SeqCst);
                SIGNAL.store(0, Ordering::SeqCst);
                eprintln!(
                    "swabplan: {command}: {}: finishing the runs under way, then printing what finished \
                     (again to stop at once)",
                    signal_name(s)
                );
                continue;
            }
        }
        stop(command, seconds, why);
        return;
    })?;
    Ok(())
}

/// The signal that interrupted an [`OnSignal::Finish`] command (`SIGINT`...), once it came.
pub fn interrupted() -> Option<String> {
    match INTERRUPTED.load(Ordering::SeqCst) {
        0 => None,
        s => Some(signal_name(s)),
    }
}

/// Called by the main thread when the command has returned, before it reports anything: from
/// then on the watchdog does nothing. If the watchdog has already begun to stop the program,
/// waits for it to end the process.
pub fn finish() {
    if DECIDED.swap(true, Ordering::SeqCst) {
        loop {
            std::thread::park();
        }
    }
}

/// Removes the temporary files, prints the line and ends the process, unless the main thread
/// has finished first.
fn stop(command: &str, seconds: f64, why: Stop) {
    if DECIDED.swap(true, Ordering::SeqCst) {
        return;
    }
    files::temp_files::with_lock(|registry| {
        registry.remove_all();
        let (line, status) = match why {
            Stop::Deadline => (format!("{command}: time limit of {seconds} s exceeded"), crate::exit::NO_SOLUTION),
            Stop::Signal(s) => (format!("{command}: interrupted by {}", signal_name(s)), crate::exit::INTERRUPTED),
        };
        // Holding stderr's lock until the end, so that no progress line of the main thread
        // follows this one.
        let mut stderr = std::io::stderr().lock();
        let _ = writeln!(stderr, "swabplan: {line}");
        std::process::exit(i32::from(status))
    })
}

fn signal_name(signal: usize) -> String {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        match i32::try_from(signal) {
            Ok(SIGINT) => return "SIGINT".into(),
            Ok(SIGTERM) => return "SIGTERM".into(),
            _ => {}
        }
    }
    format!("signal {signal}")
}

/// Waits for the deadline or a signal.
struct Waiter {
    /// Read end of a self-pipe the signal handler writes to, so the timed read wakes at once.
    #[cfg(unix)]
    wake: std::os::unix::net::UnixStream,
}

impl Waiter {
    #[cfg(unix)]
    fn new() -> std::io::Result<Self> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let (wake, tx) = std::os::unix::net::UnixStream::pair()?;
        for signal in [SIGINT, SIGTERM] {
            // Registered in this order, so the flag is set before the pipe wakes the watchdog.
            signal_hook::flag::register_usize(signal, &SIGNAL, signal as usize)?;
            signal_hook::low_level::pipe::register(signal, tx.try_clone()?)?;
        }
        Ok(Self { wake })
    }

    #[cfg(not(unix))]
    fn new() -> std::io::Result<Self> {
        Ok(Self {})
    }

    fn until(&mut self, deadline: Option<Instant>) -> Stop {
        loop {
            if let Some(s) = signal() {
                return Stop::Signal(s);
            }
            let remaining = match deadline {
                Some(d) => d.saturating_duration_since(Instant::now()),
                None => Duration::from_secs(3600),
            };
            if remaining.is_zero() {
                return Stop::Deadline;
            }
            if !self.wait_for_wake(remaining) {
                // The pipe failed: poll instead.
                std::thread::sleep(remaining.min(Duration::from_millis(20)));
            }
        }
    }

    /// Waits up to `timeout` on the self-pipe; false when it cannot be used.
    #[cfg(unix)]
    fn wait_for_wake(&mut self, timeout: Duration) -> bool {
        use std::io::{ErrorKind, Read};
        if self.wake.set_read_timeout(Some(timeout)).is_err() {
            return false;
        }
        let mut buf = [0u8; 16];
        match self.wake.read(&mut buf) {
            Ok(n) => n > 0,
            Err(e) => matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted),
        }
    }

    #[cfg(not(unix))]
    fn wait_for_wake(&mut self, _timeout: Duration) -> bool {
        false
    }
}

fn signal() -> Option<usize> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Test-only hook (`tests/cli_limits.rs`): with `SWABPLAN_TEST_PAUSE_BEFORE_RENAME_MS` set, the
/// writers that rename several temporary files at the end (`run`) sleep that long while their
/// temporary files exist, so a test's interrupt lands mid-write every time. Not for users.
pub fn test_pause_before_rename() {
    let ms = std::env::var("SWABPLAN_TEST_PAUSE_BEFORE_RENAME_MS").ok().and_then(|v| v.trim().parse::<u64>().ok());
    if let Some(ms) = ms {
        std::thread::sleep(Duration::from_millis(ms.min(60_000)));
    }
}
