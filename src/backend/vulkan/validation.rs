//! The Vulkan validation layer's messages: classified here, counted by the neutral
//! [`ValidationCounter`].
//!
//! Counting rules: messages of *validation* type with severity warning or error are counted
//! (unless suppressed by VUID in [`suppressions`]); general and performance messages are only
//! logged.

use std::ffi::{CStr, c_void};

use ash::vk;

use super::suppressions;
use crate::backend::validation::{Severity, ValidationCounter};

/// How a layer message counts.
pub fn classify(severity: vk::DebugUtilsMessageSeverityFlagsEXT, kind: vk::DebugUtilsMessageTypeFlagsEXT, id_name: &str) -> Severity {
    let is_validation = kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION);
    if is_validation && suppressions::is_suppressed(id_name) {
        return Severity::Info;
    }
    if !is_validation {
        Severity::Info
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        Severity::Error
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        Severity::Warning
    } else {
        Severity::Info
    }
}

/// Classifies one layer message, logs it and counts it on `counter` (a suppressed one is
/// logged at debug level only).
pub fn record(
    counter: &ValidationCounter,
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    id_name: &str,
    text: &str,
) -> Severity {
    counter.count(classify(severity, kind, id_name), text)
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
        record(counter, severity, kind, &id_name, &text);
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
    use crate::backend::validation::{ValidationCounts, process_counts};

    #[test]
    fn counts_validation_errors_and_warnings_only() {
        let counter = ValidationCounter::detached();
        let v = vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION;
        let g = vk::DebugUtilsMessageTypeFlagsEXT::GENERAL;
        assert_eq!(record(&counter, vk::DebugUtilsMessageSeverityFlagsEXT::ERROR, v, "VUID-x", "bad"), Severity::Error);
        assert_eq!(record(&counter, vk::DebugUtilsMessageSeverityFlagsEXT::WARNING, v, "VUID-y", "meh"), Severity::Warning);
        assert_eq!(record(&counter, vk::DebugUtilsMessageSeverityFlagsEXT::INFO, g, "Loader", "loader info"), Severity::Info);
        assert_eq!(record(&counter, vk::DebugUtilsMessageSeverityFlagsEXT::WARNING, g, "Loader", "general warning"), Severity::Info);
        assert_eq!(counter.counts(), ValidationCounts { errors: 1, warnings: 1 });
        assert_eq!(process_counts().errors, 0, "a detached counter must not feed the process totals");
    }
}
