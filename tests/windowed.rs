//! Windowed run under X11 (Xvfb in `make test`): open a window, render, resize it several
//! times (waiting for each new size with a timeout, never sleeping), then a storm of 200 resize
//! requests two per frame without waiting, back to the last size, take a screenshot of the
//! swapchain image, minimise and hide the window for 30 frames (or half a second) and restore
//! it, close; validation must stay clean throughout. Its own process (`harness = false`): winit
//! allows one event loop per process, on the main thread.

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use std::cell::RefCell;
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;
use std::time::{Duration, Instant};

use lucerna::prelude::*;
use lucerna::winit::dpi::PhysicalSize;

const SIZES: [(u32, u32); 4] = [(320, 240), (500, 300), (200, 400), (640, 480)];
const TIMEOUT: Duration = Duration::from_secs(10);
/// Resize requests in the storm (two per frame, each a different size).
const STORM: usize = 200;

#[derive(Default)]
struct Outcome {
    sizes_seen: Vec<(u32, u32)>,
    frames: u64,
    /// How long the storm's requests took, and how many distinct sizes frames saw meanwhile.
    storm: Option<(Duration, usize)>,
    /// Frames rendered while the window was hidden (unmapped), and after it came back.
    hidden: Option<(u64, u64)>,
    error: Option<String>,
    screenshot: Option<PathBuf>,
}

struct Resizer {
    triangle: triangle::Triangle,
    next: usize,
    waiting_since: Option<Instant>,
    screenshot_frame: Option<u64>,
    outcome: Rc<RefCell<Outcome>>,
    screenshot_path: PathBuf,
    /// Requests made in the storm, when it started, and the sizes frames had meanwhile.
    storm: (usize, Option<Instant>, Vec<(u32, u32)>),
    /// The hidden phase: when the window was hidden and shown again (frame index, time).
    hide: (Option<(u64, Instant)>, Option<u64>),
}

/// Frames (at least, and at most this long) the window stays hidden, and frames after showing it.
const HIDDEN_FRAMES: u64 = 30;
const HIDDEN_TIME: Duration = Duration::from_millis(500);
const SHOWN_FRAMES: u64 = 10;

impl App for Resizer {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.triangle.render(frame)?;
        let size = frame.size();
        let index = frame.ctx().frame_index();
        let mut outcome = self.outcome.borrow_mut();
        outcome.frames = index + 1;
        if let Some(since) = self.waiting_since {
            if size == SIZES[self.next] {
                outcome.sizes_seen.push(size);
                self.waiting_since = None;
                self.next += 1;
            } else if since.elapsed() > TIMEOUT {
                outcome.error = Some(format!("no resize to {:?} within {TIMEOUT:?} (still {size:?})", SIZES[self.next]));
                frame.ctx().quit();
            }
        } else if self.next == SIZES.len() && self.storm.0 < STORM {
            let started = *self.storm.1.get_or_insert_with(Instant::now);
            if !self.storm.2.contains(&size) {
                self.storm.2.push(size);
            }
            if let Some(window) = frame.ctx().window() {
                for _ in 0..2 {
                    let k = self.storm.0 as u32;
                    let _ = window.request_inner_size(PhysicalSize::new(160 + (k * 37) % 400, 120 + (k * 53) % 300));
                    self.storm.0 += 1;
                }
            }
            if self.storm.0 >= STORM {
                outcome.storm = Some((started.elapsed(), self.storm.2.len()));
                // Back to the last size, and wait for it as before.
                self.next -= 1;
                outcome.sizes_seen.pop();
            }
        } else if self.next < SIZES.len() {
            let (w, h) = SIZES[self.next];
            if let Some(window) = frame.ctx().window() {
                let _ = window.request_inner_size(PhysicalSize::new(w, h));
            }
            self.waiting_since = Some(Instant::now());
        } else if self.hide.1.is_none_or(|shown| index < shown + SHOWN_FRAMES) {
            // Minimise and restore: a window manager iconifies by unmapping the window; Xvfb has
            // none, so the window is unmapped directly (and asked to minimise, for a real WM).
            if let Some(window) = frame.ctx().window() {
                match self.hide {
                    (None, _) => {
                        window.set_minimized(true);
                        window.set_visible(false);
                        self.hide.0 = Some((index, Instant::now()));
                    }
                    (Some((from, since)), None) if index >= from + HIDDEN_FRAMES || since.elapsed() > HIDDEN_TIME => {
                        window.set_minimized(false);
                        window.set_visible(true);
                        self.hide.1 = Some(index);
                        outcome.hidden = Some((index - from, 0));
                    }
                    (Some(_), Some(shown)) => outcome.hidden = outcome.hidden.map(|(h, _)| (h, index - shown)),
                    _ => {}
                }
            }
        } else if let Some(shot_frame) = self.screenshot_frame {
            if index > shot_frame {
                outcome.screenshot = Some(self.screenshot_path.clone());
                frame.ctx().quit();
            }
        } else {
            frame.screenshot(self.screenshot_path.clone());
            self.screenshot_frame = Some(index);
        }
        Ok(())
    }
}

fn main() -> ExitCode {
    if std::env::var_os("DISPLAY").is_none() {
        if std::env::var("LUCERNA_REQUIRE_DISPLAY").is_ok_and(|v| v == "1") {
            eprintln!("windowed: DISPLAY is unset but LUCERNA_REQUIRE_DISPLAY=1");
            return ExitCode::FAILURE;
        }
        println!("windowed: skipped, no DISPLAY (make test runs this under Xvfb)");
        return ExitCode::SUCCESS;
    }
    let outcome = Rc::new(RefCell::new(Outcome::default()));
    let screenshot_path = std::env::temp_dir().join(format!("lucerna-windowed-{}.png", std::process::id()));
    let settings = Settings {
        title: "lucerna windowed test".into(),
        width: 256,
        height: 192,
        present_mode: PresentMode::Immediate,
        validation: lucerna::ValidationMode::On,
        ..triangle::settings()
    };
    let shared = outcome.clone();
    let path = screenshot_path.clone();
    let result = lucerna::run(settings, move |gfx| {
        Ok(Resizer {
            triangle: triangle::Triangle::new(gfx)?,
            next: 0,
            waiting_since: None,
            screenshot_frame: None,
            outcome: shared,
            screenshot_path: path,
            storm: (0, None, Vec::new()),
            hide: (None, None),
        })
    });

    let outcome = outcome.borrow();
    let mut failures = Vec::new();
    if let Err(e) = result {
        failures.push(format!("run failed: {e}"));
    }
    if let Some(e) = &outcome.error {
        failures.push(e.clone());
    }
    if outcome.sizes_seen != SIZES {
        failures.push(format!("sizes seen {:?}, wanted {SIZES:?}", outcome.sizes_seen));
    }
    match outcome.storm {
        Some((took, _)) if took > Duration::from_secs(2) => failures.push(format!("the storm's {STORM} requests took {took:?}, over 2 s")),
        Some(_) => {}
        None => failures.push("the resize storm did not run".into()),
    }
    match outcome.hidden {
        Some((_, after)) if after + 1 >= SHOWN_FRAMES => {}
        other => failures.push(format!("hide and show: frames (hidden, shown) {other:?}, wanted {SHOWN_FRAMES} after showing")),
    }
    match outcome.screenshot.as_ref().map(|p| lucerna::testing::load_png(p)) {
        Some(Ok(image)) => {
            let (w, h) = SIZES[SIZES.len() - 1];
            let corner = image.get_pixel(0, 0).0;
            let centre = image.get_pixel(w / 2, h / 2).0;
            if image.dimensions() != (w, h) || !(25..=26).contains(&corner[0]) || corner[0] != corner[2] || centre == corner {
                failures.push(format!("screenshot {}x{}: corner {corner:?}, centre {centre:?}", image.width(), image.height()));
            }
        }
        Some(Err(e)) => failures.push(format!("screenshot: {e}")),
        None => failures.push("no screenshot taken".into()),
    }
    let _ = std::fs::remove_file(&screenshot_path);
    let counts = lucerna::backend::validation::process_counts();
    if counts.errors + counts.warnings > 0 {
        failures.push(format!("validation: {counts}"));
    }
    println!("windowed: {} frames, sizes {:?}", outcome.frames, outcome.sizes_seen);
    if let Some((took, seen)) = outcome.storm {
        println!("windowed: resize storm: {STORM} requests in {took:?}, {seen} sizes rendered meanwhile");
    }
    if let Some((hidden, shown)) = outcome.hidden {
        println!("windowed: minimised and hidden for {hidden} frames, {shown} frames after restoring");
    }
    for f in &failures {
        eprintln!("windowed: FAILED: {f}");
    }
    println!("windowed: {} passed, {} failed", usize::from(failures.is_empty()), usize::from(!failures.is_empty()));
    if failures.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}
