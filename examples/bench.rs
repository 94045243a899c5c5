//! The scene benchmark: `cargo run --release --example bench -- --scene NAME --frames N`.
//!
//! Headless, 800×600 by default, validation off. One line per measurement:
//! `scene=NAME path=engine|raw backend=vulkan fps=F ms_per_frame=F cpu_ms_per_frame=F first_frame_ms=F`
//! then, for scenes with a raw path, `scene=NAME ratio=R` (engine fps / raw fps, same run).
//!
//! fps and ms_per_frame are over frames 2..=N (steady state); cpu_ms_per_frame is the calling
//! thread's CPU time per frame (recording and submitting, waits excluded); first_frame_ms is from
//! the start of that path's run (instance creation included) until its first frame had finished.
//! For `triangle`, a last line gives the time from starting a fresh process until its first
//! frame has finished: `scene=NAME process_start_to_first_frame_ms=F`.
//! Each path runs three times, interleaved (raw, engine, raw, engine, …), and the fastest run is reported,
//! so a burst of machine noise hurts neither side alone.

#[allow(dead_code)]
#[path = "triangle.rs"]
mod triangle;

#[allow(dead_code)]
#[path = "triangle_raw.rs"]
mod triangle_raw;

#[allow(dead_code)]
#[path = "showcase.rs"]
mod showcase;

use std::process::ExitCode;
use std::time::Duration;

use lucerna::app::Args;
use lucerna::{Settings, ValidationMode};

const SCENES: &str = "triangle, showcase";

/// Interleaved runs per path; the fastest of each is reported.
const ROUNDS: usize = 3;

/// One path's figures.
#[derive(Clone, Copy)]
struct Figures {
    fps: f64,
    cpu_ms_per_frame: f64,
    first_frame_ms: f64,
}

impl Figures {
    fn new(frames: u32, steady: Duration, steady_cpu: Duration, first_frame: Duration) -> Self {
        let steady_frames = f64::from(frames.saturating_sub(1).max(1));
        let secs = steady.as_secs_f64().max(1e-9);
        Figures {
            fps: steady_frames / secs,
            cpu_ms_per_frame: steady_cpu.as_secs_f64() * 1000.0 / steady_frames,
            first_frame_ms: first_frame.as_secs_f64() * 1000.0,
        }
    }

    fn line(&self, scene: &str, path: &str) -> String {
        format!(
            "scene={scene} path={path} backend=vulkan fps={:.1} ms_per_frame={:.3} cpu_ms_per_frame={:.3} first_frame_ms={:.1}",
            self.fps,
            1000.0 / self.fps,
            self.cpu_ms_per_frame,
            self.first_frame_ms
        )
    }
}

fn best(a: Option<Figures>, b: Figures) -> Figures {
    match a {
        Some(a) if a.fps >= b.fps => a,
        _ => b,
    }
}

fn engine<A: lucerna::App>(settings: &Settings, init: impl FnOnce(&mut lucerna::Gfx) -> lucerna::Result<A>) -> lucerna::Result<Figures> {
    let r = lucerna::run_headless(settings, init)?;
    Ok(Figures::new(r.frames, r.steady_time, r.steady_cpu_time, r.first_frame))
}

fn run() -> lucerna::Result<()> {
    let args = Args::parse_with(std::env::args().skip(1), &["scene"])?;
    if args.help {
        println!("bench: --scene {{{SCENES}}} --frames N (default 1000) --size WxH (default 800x600)");
        return Ok(());
    }
    let scene = args.extra("scene").unwrap_or("triangle").to_string();
    let frames = args.frames.unwrap_or(1000);
    let (width, height) = args.size.unwrap_or((800, 600));
    let base = Settings { width, height, frames, headless: true, validation: ValidationMode::Off, ..Settings::default() };
    match scene.as_str() {
        "triangle" => {
            let settings = Settings { clear_color: triangle::CLEAR, ..base };
            let (mut raw, mut eng) = (None, None);
            for _ in 0..ROUNDS {
                let r = triangle_raw::render(width, height, frames, ValidationMode::Off)?;
                raw = Some(best(raw, Figures::new(r.frames, r.steady_time, r.steady_cpu_time, r.first_frame)));
                eng = Some(best(eng, engine(&settings, triangle::Triangle::new)?));
            }
            if let (Some(raw), Some(eng)) = (raw, eng) {
                println!("{}", eng.line(&scene, "engine"));
                println!("{}", raw.line(&scene, "raw"));
                println!("scene={scene} ratio={:.3}", eng.fps / raw.fps);
                println!("scene={scene} process_start_to_first_frame_ms={:.1}", process_start_to_first_frame()?.as_secs_f64() * 1000.0);
            }
        }
        "showcase" => {
            let settings = Settings { clear_color: showcase::settings().clear_color, msaa: showcase::settings().msaa, ..base };
            let first = engine(&settings, showcase::Showcase::new)?;
            let second = engine(&settings, showcase::Showcase::new)?;
            println!("{}", best(Some(first), second).line(&scene, "engine"));
        }
        other => return Err(lucerna::Error::InvalidArgument(format!("unknown scene {other:?}; scenes: {SCENES}"))),
    }
    Ok(())
}

/// Argument that makes the bench a first-frame probe (see [`process_start_to_first_frame`]).
const PROBE: &str = "--first-frame-probe";

/// Wraps the triangle: when frame 2 starts rendering, frame 1 has finished on the GPU (headless
/// runs wait for their first frame), so that is when the probe reports.
struct Probe(triangle::Triangle);

impl lucerna::App for Probe {
    fn render(&mut self, frame: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
        if frame.ctx().frame_index() == 1 {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "first-frame-done");
            let _ = out.flush();
        }
        self.0.render(frame)
    }
}

/// Time from spawning a fresh process (this binary as a probe, engine path, 800×600, validation
/// off) until it reports its first finished frame: exec, loader, instance, device and pipeline
/// creation included.
fn process_start_to_first_frame() -> lucerna::Result<Duration> {
    use std::io::BufRead;
    let exe = std::env::current_exe().map_err(|e| lucerna::Error::io_error("current executable", e))?;
    let start = std::time::Instant::now();
    let mut child = std::process::Command::new(&exe)
        .arg(PROBE)
        .env("LUCERNA_VALIDATION", "0")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| lucerna::Error::io_error(&exe, e))?;
    let mut line = String::new();
    if let Some(stdout) = child.stdout.take() {
        let _ = std::io::BufReader::new(stdout).read_line(&mut line);
    }
    let elapsed = start.elapsed();
    let status = child.wait().map_err(|e| lucerna::Error::io_error(&exe, e))?;
    if line.trim() != "first-frame-done" || !status.success() {
        return Err(lucerna::Error::InvalidArgument(format!("the first-frame probe failed ({status}, said {line:?})")));
    }
    Ok(elapsed)
}

fn probe() -> lucerna::Result<()> {
    let settings =
        Settings { frames: 2, headless: true, validation: ValidationMode::Off, clear_color: triangle::CLEAR, ..Settings::default() };
    lucerna::run_headless(&settings, |gfx| triangle::Triangle::new(gfx).map(Probe)).map(drop)
}

fn main() -> ExitCode {
    let result = if std::env::args().nth(1).as_deref() == Some(PROBE) { probe() } else { run() };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bench: error: {e}");
            ExitCode::FAILURE
        }
    }
}
