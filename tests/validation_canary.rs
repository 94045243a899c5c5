//! Proves the validation plumbing is live: a child process makes a deliberately invalid call
//! (a zero-sized buffer, VUID-VkBufferCreateInfo-size-00912) with validation on; the parent
//! checks that the child counted it in-process, printed the summary as its last stderr line,
//! and exited 1 although its `main` returned success. With the `opengl` feature a second child
//! does the same on the GL backend (an invalid enum, GL_INVALID_ENUM) through `Gfx::gl`, and
//! must end with `lucerna: gl debug: 1 errors, 0 warnings`.
//!
//! A third child makes the mistake a user makes through the public API — an index buffer bound
//! as a vertex buffer — and the parent checks that the validation message names the buffer and
//! the line of this file that created it (debug names carry the caller's file and line).

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use std::process::{Command, ExitCode};

use lucerna::backend::ValidationMode;
use lucerna::backend::vulkan::{Device, Instance, InstanceDesc, vk};

const CHILD: &str = "LUCERNA_CANARY_CHILD";

fn child() -> ExitCode {
    let instance = match Instance::new(&InstanceDesc { app_name: "canary", validation: ValidationMode::On, surface_extensions: &[] }) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("canary: {e}");
            return ExitCode::from(3);
        }
    };
    let device = match Device::new(instance, None) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("canary: {e}");
            return ExitCode::from(3);
        }
    };
    let info = vk::BufferCreateInfo::default().size(0).usage(vk::BufferUsageFlags::VERTEX_BUFFER);
    // SAFETY: deliberately invalid but harmless: the layer reports it; any buffer made is destroyed.
    if let Ok(buffer) = unsafe { device.raw.create_buffer(&info, None) } {
        unsafe { device.raw.destroy_buffer(buffer, None) };
    }
    println!("canary: in-process counts {}", device.validation_counts());
    ExitCode::SUCCESS // the atexit summary must turn this into exit code 1
}

/// Draws the triangle's pipeline with an index buffer in the vertex slot; prints the line that
/// created the buffer.
fn call_site_child() -> ExitCode {
    struct Misuse {
        triangle: triangle::Triangle,
        indices: lucerna::Buffer,
    }
    impl lucerna::App for Misuse {
        fn render(&mut self, frame: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
            frame.draw(&self.triangle.pipeline, &[&self.indices], 0..3);
            Ok(())
        }
    }
    let settings = lucerna::Settings { width: 16, height: 16, headless: true, validation: ValidationMode::On, ..Default::default() };
    let mut created = 0;
    let report = lucerna::run_headless(&settings, |gfx| {
        let triangle = triangle::Triangle::new(gfx)?;
        let (indices, line) = (gfx.create_index_buffer("canary.indices", &[0, 1, 2]), line!());
        created = line;
        Ok(Misuse { triangle, indices: indices? })
    });
    println!("canary: created at line {created}; run {}", if report.is_ok() { "ok" } else { "failed" });
    ExitCode::SUCCESS
}

/// The call-site child: its validation output names the buffer and the line that made it.
fn check_call_site() -> Vec<String> {
    let exe = std::env::current_exe().unwrap_or_default();
    let out = match Command::new(exe).env(CHILD, "call-site").output() {
        Ok(o) => o,
        Err(e) => return vec![format!("cannot spawn itself: {e}")],
    };
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    let Some(line) = stdout.split("created at line ").nth(1).and_then(|s| s.split(';').next()).and_then(|l| l.parse::<u32>().ok()) else {
        return vec![format!("call-site child printed no line: {stdout}")];
    };
    let site = format!("canary.indices (tests/validation_canary.rs:{line})");
    let mut failures = Vec::new();
    if out.status.code() != Some(1) {
        failures.push(format!("call-site child exit code {:?}, wanted 1 (a validation error)", out.status.code()));
    }
    if !stderr.lines().any(|l| l.contains("VUID-vkCmdBindVertexBuffers") && l.contains(&site)) {
        failures.push(format!("no vkCmdBindVertexBuffers message naming {site}\n--- call-site child stderr ---\n{stderr}"));
    }
    failures
}

#[cfg(feature = "opengl")]
fn gl_child() -> ExitCode {
    use lucerna::glow::HasContext;
    let desc = lucerna::render::GfxDesc {
        validation: ValidationMode::On,
        backend: Some(lucerna::backend::select::BackendKind::Gl),
        width: 8,
        height: 8,
        ..Default::default()
    };
    let gfx = match lucerna::Gfx::headless(&desc) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("canary: {e}");
            return ExitCode::from(3);
        }
    };
    if let Some(gl) = gfx.gl() {
        // SAFETY: deliberately invalid but harmless: GL ignores the call and reports GL_INVALID_ENUM.
        unsafe { gl.enable(0xDEAD) };
    }
    println!("canary: in-process counts {}", gfx.validation_counts());
    ExitCode::SUCCESS
}

/// Runs this binary as a child in `mode` and checks what it reported.
fn check(mode: &str, line: &str, message: &str) -> Vec<String> {
    let exe = std::env::current_exe().unwrap_or_default();
    let out = match Command::new(exe).env(CHILD, mode).output() {
        Ok(o) => o,
        Err(e) => return vec![format!("cannot spawn itself: {e}")],
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let last = stderr.lines().last().unwrap_or_default();
    let mut failures = Vec::new();
    if out.status.code() != Some(1) {
        failures.push(format!("{mode} child exit code {:?}, wanted 1", out.status.code()));
    }
    if !stdout.contains("in-process counts 1 errors, 0 warnings") {
        failures.push(format!("{mode} child stdout {stdout:?} lacks the in-process count"));
    }
    if last != line {
        failures.push(format!("{mode} child's last stderr line {last:?}, wanted {line:?}"));
    }
    if !stderr.contains(message) {
        failures.push(format!("{mode}: the message ({message}) was not shown"));
    }
    if !failures.is_empty() {
        failures.push(format!("--- {mode} child stderr ---\n{stderr}"));
    }
    failures
}

fn main() -> ExitCode {
    match std::env::var(CHILD).as_deref() {
        Ok("vulkan") => return child(),
        Ok("call-site") => return call_site_child(),
        #[cfg(feature = "opengl")]
        Ok("gl") => return gl_child(),
        _ => {}
    }
    let mut failures = check("vulkan", "lucerna: validation: 1 errors, 0 warnings", "VUID-VkBufferCreateInfo-size-00912");
    let mut runs = 1;
    if lucerna::testing::active_backend() == lucerna::backend::select::BackendKind::Vulkan {
        failures.extend(check_call_site());
        runs += 1;
    }
    if cfg!(feature = "opengl") {
        failures.extend(check("gl", "lucerna: gl debug: 1 errors, 0 warnings", "GL_INVALID_ENUM"));
        runs += 1;
    }
    for f in &failures {
        eprintln!("validation_canary: FAILED: {f}");
    }
    let failed = if failures.is_empty() { 0 } else { 1 };
    println!("validation_canary: {} of {runs} children checked, {failed} failed", runs);
    if failures.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}
