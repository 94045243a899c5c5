//! 10,000 headless frames of the triangle with validation on: no validation message, and
//! resident memory sampled at frames 1,000, 5,500 and 10,000 grows by under 1 MiB.
//! Ignored by default (it takes a while in debug builds); `make test` runs it in release:
//! `cargo test --release --test soak -- --ignored --nocapture`.

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use lucerna::prelude::*;
use lucerna::testing::render_scene;

const FRAMES: u32 = 10_000;
const SAMPLES: [u64; 3] = [1_000, 5_500, 10_000];

/// Resident set size in KiB, from /proc/self/status. A memory figure that cannot be read fails
/// the test: reading it as 0 would measure no growth and pass.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_else(|e| panic!("cannot read /proc/self/status: {e}"));
    let line = status.lines().find_map(|l| l.strip_prefix("VmRSS:"));
    let kib = line.and_then(|v| v.split_whitespace().next()).and_then(|v| v.parse::<u64>().ok());
    match kib {
        Some(kib) if kib > 0 => kib,
        _ => panic!("no resident-set size in /proc/self/status (VmRSS line: {line:?})"),
    }
}

struct Sampler {
    triangle: triangle::Triangle,
    samples: std::rc::Rc<std::cell::RefCell<Vec<(u64, u64)>>>,
}

impl App for Sampler {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.triangle.render(frame)?;
        let n = frame.ctx().frame_index() + 1;
        if SAMPLES.contains(&n) {
            self.samples.borrow_mut().push((n, rss_kib()));
        }
        Ok(())
    }
}

#[test]
#[ignore = "10,000 frames: run in release by make test"]
fn ten_thousand_frames_keep_memory_flat_and_validation_clean() {
    let samples = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let shared = samples.clone();
    let settings = Settings { width: 64, height: 64, frames: FRAMES, ..triangle::settings() };
    let report = render_scene(&settings, move |gfx| Ok(Sampler { triangle: triangle::Triangle::new(gfx)?, samples: shared }));
    let report = report.unwrap_or_else(|e| panic!("soak failed: {e}"));
    let samples = samples.borrow();
    for (frame, kib) in samples.iter() {
        println!("soak: frame {frame}: resident {:.2} MiB", *kib as f64 / 1024.0);
    }
    println!("soak: {} frames in {:.1} s, validation {}", report.frames, report.elapsed.as_secs_f64(), report.validation);
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    assert_eq!(samples.len(), 3, "{samples:?}");
    let growth_kib = samples[2].1.saturating_sub(samples[0].1);
    assert!(growth_kib < 1024, "resident memory grew by {growth_kib} KiB between frames 1,000 and 10,000");
}
