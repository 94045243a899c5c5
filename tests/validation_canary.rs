//! Proves the validation plumbing is live: a child process makes a deliberately invalid call
//! (a zero-sized buffer, VUID-VkBufferCreateInfo-size-00912) with validation on; the parent
//! checks that the child counted it in-process, printed the summary as its last stderr line,
//! and exited 1 although its `main` returned success.

use std::process::{Command, ExitCode};

use lucerna::backend::vulkan::{Device, Instance, InstanceDesc, ValidationMode, vk};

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

fn main() -> ExitCode {
    if std::env::var_os(CHILD).is_some() {
        return child();
    }
    let exe = std::env::current_exe().unwrap_or_default();
    let out = match Command::new(exe).env(CHILD, "1").output() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("validation_canary: cannot spawn itself: {e}");
            return ExitCode::FAILURE;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let last = stderr.lines().last().unwrap_or_default();
    let mut failures = Vec::new();
    if out.status.code() != Some(1) {
        failures.push(format!("child exit code {:?}, wanted 1", out.status.code()));
    }
    if !stdout.contains("in-process counts 1 errors, 0 warnings") {
        failures.push(format!("child stdout {stdout:?} lacks the in-process count"));
    }
    if last != "lucerna: validation: 1 errors, 0 warnings" {
        failures.push(format!("child's last stderr line {last:?}"));
    }
    if !stderr.contains("VUID-VkBufferCreateInfo-size-00912") {
        failures.push("the layer's message (with its VUID) was not shown".into());
    }
    for f in &failures {
        eprintln!("validation_canary: FAILED: {f}\n--- child stderr ---\n{stderr}");
    }
    println!("validation_canary: {} passed, {} failed", usize::from(failures.is_empty()), usize::from(!failures.is_empty()));
    if failures.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}
