//! Validation: the policy ([`ValidationMode`]) and the counting of what a backend's checker
//! says (the Vulkan validation layer, GL's `KHR_debug` output), per context and per process.
//!
//! Each backend classifies its own messages ([`Severity`]) and counts them here. Every process
//! that enabled validation
//! prints `lucerna: validation: E errors, W warnings` as its last stderr line (an `atexit`
//! handler, so error exits print it too) and exits 1 when E > 0. The GL backend's debug output
//! is counted here too, on its own line: `lucerna: gl debug: E errors, W warnings`.

use std::sync::Once;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

static PROCESS_ERRORS: AtomicU64 = AtomicU64::new(0);
static PROCESS_WARNINGS: AtomicU64 = AtomicU64::new(0);
static VULKAN_USED: AtomicBool = AtomicBool::new(false);
// The GL backend's debug output, counted the same way and reported on its own line.
static GL_ERRORS: AtomicU64 = AtomicU64::new(0);
static GL_WARNINGS: AtomicU64 = AtomicU64::new(0);
static GL_USED: AtomicBool = AtomicBool::new(false);
static REPORT_AT_EXIT: Once = Once::new();

/// When validation (the Khronos layer on Vulkan, `KHR_debug` output on GL) is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ValidationMode {
    /// `LUCERNA_VALIDATION=1|0` decides; unset: on in debug builds (`debug_assertions`).
    #[default]
    Auto,
    /// Always on; a missing layer is an error. The test harness uses this.
    On,
    /// Always off.
    Off,
}

impl ValidationMode {
    /// Resolves `Auto` against the environment: `Some(forced)` when validation is wanted.
    pub fn wanted(self) -> Option<bool> {
        match self {
            ValidationMode::On => Some(true),
            ValidationMode::Off => None,
            ValidationMode::Auto => match std::env::var("LUCERNA_VALIDATION").as_deref() {
                Ok("1") | Ok("true") | Ok("on") => Some(true),
                Ok("0") | Ok("false") | Ok("off") => None,
                _ => cfg!(debug_assertions).then_some(false),
            },
        }
    }
}

/// Validation message counts of one context (a Vulkan instance or a GL context).
#[derive(Debug, Default)]
pub struct ValidationCounter {
    errors: AtomicU64,
    warnings: AtomicU64,
    /// Whether this counter also feeds the process totals (false only in unit tests).
    feeds_process: bool,
    /// Counts GL debug messages (the `gl debug` line) instead of Vulkan validation.
    gl: bool,
}

/// A snapshot of a [`ValidationCounter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ValidationCounts {
    /// Validation errors so far.
    pub errors: u64,
    /// Validation warnings so far.
    pub warnings: u64,
}

impl std::fmt::Display for ValidationCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} errors, {} warnings", self.errors, self.warnings)
    }
}

/// How serious a message is, as far as counting goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// Counted as an error.
    Error,
    /// Counted as a warning.
    Warning,
    /// Logged, not counted.
    Info,
}

impl ValidationCounter {
    /// A counter that feeds the process totals printed at exit.
    pub fn for_instance() -> Self {
        VULKAN_USED.store(true, Ordering::Relaxed);
        register_exit_report();
        ValidationCounter { feeds_process: true, ..Default::default() }
    }

    /// A counter for a GL context's debug output, feeding the `lucerna: gl debug:` line.
    pub fn for_gl_context() -> Self {
        GL_USED.store(true, Ordering::Relaxed);
        register_exit_report();
        ValidationCounter { feeds_process: true, gl: true, ..Default::default() }
    }

    /// A GL counter that stays out of the process totals (for tests of the counting itself).
    pub fn detached_gl() -> Self {
        ValidationCounter { gl: true, ..Default::default() }
    }

    /// A counter that stays out of the process totals (for tests of the counting itself).
    pub fn detached() -> Self {
        ValidationCounter::default()
    }

    /// The counts so far.
    pub fn counts(&self) -> ValidationCounts {
        ValidationCounts { errors: self.errors.load(Ordering::Relaxed), warnings: self.warnings.load(Ordering::Relaxed) }
    }

    /// Counts and logs one message already classified. Returns how it was counted.
    pub fn count(&self, counted: Severity, text: &str) -> Severity {
        let (errors, warnings, target, what) = if self.gl {
            (&GL_ERRORS, &GL_WARNINGS, "lucerna::gl", "gl debug")
        } else {
            (&PROCESS_ERRORS, &PROCESS_WARNINGS, "lucerna::validation", "validation")
        };
        let (counter, total) = match counted {
            Severity::Error => (&self.errors, errors),
            Severity::Warning => (&self.warnings, warnings),
            Severity::Info => {
                log::debug!(target: target, "{text}");
                return counted;
            }
        };
        counter.fetch_add(1, Ordering::Relaxed);
        if self.feeds_process {
            total.fetch_add(1, Ordering::Relaxed);
        }
        let label = if counted == Severity::Error { "error" } else { "warning" };
        if log::max_level() == log::LevelFilter::Off {
            // No logger installed: a validation message must never vanish.
            eprintln!("lucerna: {what} {label}: {text}");
        } else if counted == Severity::Error {
            log::error!(target: target, "{text}");
        } else {
            log::warn!(target: target, "{text}");
        }
        counted
    }
}

/// The process-wide totals, over every instance that had validation on.
pub fn process_counts() -> ValidationCounts {
    ValidationCounts { errors: PROCESS_ERRORS.load(Ordering::Relaxed), warnings: PROCESS_WARNINGS.load(Ordering::Relaxed) }
}

fn register_exit_report() {
    REPORT_AT_EXIT.call_once(|| {
        // SAFETY: `report_at_exit` is an `extern "C" fn()` that never unwinds.
        unsafe {
            libc::atexit(report_at_exit);
        }
    });
}

/// The process-wide totals of GL debug output.
pub fn gl_process_counts() -> ValidationCounts {
    ValidationCounts { errors: GL_ERRORS.load(Ordering::Relaxed), warnings: GL_WARNINGS.load(Ordering::Relaxed) }
}

extern "C" fn report_at_exit() {
    use std::io::Write;
    let (counts, gl) = (process_counts(), gl_process_counts());
    let mut err = std::io::stderr().lock();
    if VULKAN_USED.load(Ordering::Relaxed) {
        let _ = writeln!(err, "lucerna: validation: {counts}");
    }
    if GL_USED.load(Ordering::Relaxed) {
        let _ = writeln!(err, "lucerna: gl debug: {gl}");
    }
    let _ = err.flush();
    if counts.errors > 0 || gl.errors > 0 {
        // SAFETY: `_exit` ends the process at once; calling `exit` again from an atexit handler
        // would be undefined behaviour. Rust flushed stdout before the handlers ran.
        unsafe { libc::_exit(1) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_detached_counter_counts_errors_and_warnings_and_stays_out_of_the_totals() {
        let counter = ValidationCounter::detached();
        assert_eq!(counter.count(Severity::Error, "bad"), Severity::Error);
        assert_eq!(counter.count(Severity::Warning, "meh"), Severity::Warning);
        assert_eq!(counter.count(Severity::Info, "fine"), Severity::Info);
        assert_eq!(counter.counts(), ValidationCounts { errors: 1, warnings: 1 });
        assert_eq!(process_counts().errors, 0, "a detached counter must not feed the process totals");
    }
}
