//! The validation layer's messages: logged, counted per instance and per process.
//!
//! Counting rules: messages of *validation* type with severity warning or error are counted;
//! general and performance messages are only logged. Every process that enabled validation
//! prints `lucerna: validation: E errors, W warnings` as its last stderr line (an `atexit`
//! handler, so error exits print it too) and exits 1 when E > 0. The GL backend's debug output
//! is counted here too, on its own line: `lucerna: gl debug: E errors, W warnings`.

use std::ffi::{CStr, c_void};
use std::sync::Once;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use ash::vk;

use super::suppressions;

static PROCESS_ERRORS: AtomicU64 = AtomicU64::new(0);
static PROCESS_WARNINGS: AtomicU64 = AtomicU64::new(0);
static VULKAN_USED: AtomicBool = AtomicBool::new(false);
// The GL backend's debug output, counted the same way and reported on its own line.
static GL_ERRORS: AtomicU64 = AtomicU64::new(0);
static GL_WARNINGS: AtomicU64 = AtomicU64::new(0);
static GL_USED: AtomicBool = AtomicBool::new(false);
static REPORT_AT_EXIT: Once = Once::new();

/// Validation message counts of one instance.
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

    /// Counts and logs one GL debug message already classified.
    pub fn record_gl(&self, counted: Severity, text: &str) -> Severity {
        self.count(counted, text)
    }

    /// A counter that stays out of the process totals (for tests of the counting itself).
    pub fn detached() -> Self {
        ValidationCounter::default()
    }

    /// The counts so far.
    pub fn counts(&self) -> ValidationCounts {
        ValidationCounts { errors: self.errors.load(Ordering::Relaxed), warnings: self.warnings.load(Ordering::Relaxed) }
    }

    /// Classifies one message, logs it and counts it. Returns how it was counted.
    pub fn record(
        &self,
        severity: vk::DebugUtilsMessageSeverityFlagsEXT,
        kind: vk::DebugUtilsMessageTypeFlagsEXT,
        id_name: &str,
        text: &str,
    ) -> Severity {
        let is_validation = kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION);
        if is_validation && suppressions::is_suppressed(id_name) {
            log::debug!(target: "lucerna::validation", "suppressed {id_name}: {text}");
            return Severity::Info;
        }
        let counted = if !is_validation {
            Severity::Info
        } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
            Severity::Error
        } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
            Severity::Warning
        } else {
            Severity::Info
        };
        self.count(counted, text)
    }

    fn count(&self, counted: Severity, text: &str) -> Severity {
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

/// The messenger callback. `user_data` is the instance's `ValidationCounter`.
///
/// # Safety
/// Called by the Vulkan loader with valid pointers; `user_data` points to a live counter.
pub unsafe extern "system" fn messenger_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the loader passes a valid callback-data pointer (or null, which we tolerate).
    let Some(data) = (unsafe { data.as_ref() }) else { return vk::FALSE };
    let id_name = cstr_or_empty(data.p_message_id_name);
    let text = cstr_or_empty(data.p_message);
    // SAFETY: user_data is the counter owned by the Instance, alive as long as the messenger.
    if let Some(counter) = unsafe { (user_data as *const ValidationCounter).as_ref() } {
        counter.record(severity, kind, &id_name, &text);
    }
    vk::FALSE
}

fn cstr_or_empty(ptr: *const std::ffi::c_char) -> String {
    if ptr.is_null() {
        String::new()
    } else {
        // SAFETY: the loader's strings are NUL-terminated and live for the callback.
        unsafe { CStr::from_ptr(ptr) }.to_string_lossy().into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_validation_errors_and_warnings_only() {
        let counter = ValidationCounter::detached();
        let v = vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION;
        let g = vk::DebugUtilsMessageTypeFlagsEXT::GENERAL;
        assert_eq!(counter.record(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR, v, "VUID-x", "bad"), Severity::Error);
        assert_eq!(counter.record(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING, v, "VUID-y", "meh"), Severity::Warning);
        assert_eq!(counter.record(vk::DebugUtilsMessageSeverityFlagsEXT::INFO, g, "Loader", "loader info"), Severity::Info);
        assert_eq!(counter.record(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING, g, "Loader", "general warning"), Severity::Info);
        assert_eq!(counter.counts(), ValidationCounts { errors: 1, warnings: 1 });
        assert_eq!(process_counts().errors, 0, "a detached counter must not feed the process totals");
    }
}
