//! `KHR_debug` output: every message is logged; errors and undefined-behaviour, deprecation
//! and portability messages are counted (like the Vulkan validation layer's) and reported at
//! exit as `lucerna: gl debug: E errors, W warnings`. Performance and other notes are only logged.

use std::sync::Arc;

use glow::HasContext;

use crate::backend::validation::{Severity, ValidationCounter};

/// How a debug message counts. Shader-compiler messages are only logged: a failed compile or
/// link is returned as `Error::Shader` with the whole log, so it is not counted twice.
pub fn classify(source: u32, kind: u32, severity: u32) -> Severity {
    if source == glow::DEBUG_SOURCE_SHADER_COMPILER {
        return Severity::Info;
    }
    match kind {
        glow::DEBUG_TYPE_ERROR => Severity::Error,
        glow::DEBUG_TYPE_UNDEFINED_BEHAVIOR | glow::DEBUG_TYPE_DEPRECATED_BEHAVIOR | glow::DEBUG_TYPE_PORTABILITY => Severity::Warning,
        _ if severity == glow::DEBUG_SEVERITY_HIGH => Severity::Warning,
        _ => Severity::Info,
    }
}

/// Installs the callback on `gl` (a debug context), synchronous so a message arrives inside
/// the call that caused it.
///
/// # Safety
/// `gl` is current on this thread.
pub unsafe fn install(gl: &mut glow::Context, counter: Arc<ValidationCounter>) {
    // SAFETY: the caller guarantees a current context.
    unsafe {
        gl.enable(glow::DEBUG_OUTPUT);
        gl.enable(glow::DEBUG_OUTPUT_SYNCHRONOUS);
        gl.debug_message_control(glow::DONT_CARE, glow::DONT_CARE, glow::DONT_CARE, &[], true);
        gl.debug_message_callback(move |source, kind, id, severity, message| {
            counter.count(classify(source, kind, severity), &format!("[{id}] {message}"));
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_and_misuse_count_and_performance_notes_do_not() {
        let api = glow::DEBUG_SOURCE_API;
        assert_eq!(classify(api, glow::DEBUG_TYPE_ERROR, glow::DEBUG_SEVERITY_LOW), Severity::Error);
        assert_eq!(classify(api, glow::DEBUG_TYPE_UNDEFINED_BEHAVIOR, glow::DEBUG_SEVERITY_MEDIUM), Severity::Warning);
        assert_eq!(classify(api, glow::DEBUG_TYPE_PERFORMANCE, glow::DEBUG_SEVERITY_MEDIUM), Severity::Info);
        assert_eq!(classify(api, glow::DEBUG_TYPE_OTHER, glow::DEBUG_SEVERITY_NOTIFICATION), Severity::Info);
        assert_eq!(classify(api, glow::DEBUG_TYPE_OTHER, glow::DEBUG_SEVERITY_HIGH), Severity::Warning);
        let compiler = glow::DEBUG_SOURCE_SHADER_COMPILER;
        assert_eq!(classify(compiler, glow::DEBUG_TYPE_ERROR, glow::DEBUG_SEVERITY_HIGH), Severity::Info, "returned as Error::Shader");
    }
}
