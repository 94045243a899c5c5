//! Headless runs: an offscreen target, a virtual clock, no window and no event loop.

use std::time::{Duration, Instant};

use super::clock::{FixedStep, thread_cpu_time};
use super::frame::Context;
use super::settings::Settings;
use super::{App, step};
use crate::backend::ValidationCounts;
use crate::backend::batch::FrameStats;
use crate::error::{Error, Result};
use crate::render::Gfx;

/// Seconds of virtual time between two headless frames.
pub const HEADLESS_DT: f64 = 1.0 / 60.0;

/// What a headless run produced.
pub struct HeadlessReport {
    /// The last frame, RGBA8, rows top-first.
    pub image: image::RgbaImage,
    /// Validation counts of the run's instance.
    pub validation: ValidationCounts,
    /// From the call until the first frame had finished on the GPU.
    pub first_frame: Duration,
    /// The whole run (context creation included).
    pub elapsed: Duration,
    /// Frames rendered.
    pub frames: u32,
    /// Wall time of frames 2..=N (after the first had finished, until all had): the steady state.
    pub steady_time: Duration,
    /// CPU time of the calling thread over the same frames (recording and submitting; waits excluded).
    pub steady_cpu_time: Duration,
    /// What the frames drew and cost, summed over the run ([`FrameStats::frames`] of them):
    /// divide by the frame count for per-frame figures.
    pub stats: FrameStats,
    /// The last frame's statistics alone.
    pub last_stats: FrameStats,
}

impl HeadlessReport {
    /// Steady-state frames per second (frames after the first); 0 for a one-frame run.
    pub fn fps(&self) -> f64 {
        let secs = self.steady_time.as_secs_f64();
        if self.frames > 1 && secs > 0.0 { f64::from(self.frames - 1) / secs } else { 0.0 }
    }
}

/// Renders `settings.frames` frames offscreen (frame k at virtual time k/60 s) and returns the last.
pub fn run_headless<A: App>(settings: &Settings, init: impl FnOnce(&mut Gfx) -> Result<A>) -> Result<HeadlessReport> {
    let start = Instant::now();
    if settings.frames == 0 {
        return Err(Error::InvalidArgument("headless runs need at least one frame".into()));
    }
    let mut gfx = Gfx::headless(&settings.gfx_desc(settings.width, settings.height))?;
    let mut app = init(&mut gfx)?;
    let mut ctx = Context::new(None);
    ctx.overlay = settings.overlay.unwrap_or(false);
    ctx.script = settings.input.clone();
    let mut clock = FixedStep::new(settings.tick_rate);
    let mut first_frame = None;
    let mut steady_start = None;
    let mut last = None;
    for k in 0..settings.frames {
        let time = f64::from(k) * HEADLESS_DT;
        ctx.dt = if k == 0 { 0.0 } else { HEADLESS_DT };
        let capture = k + 1 == settings.frames;
        let image = step(&mut app, &mut gfx, &mut ctx, &mut clock, time, capture)?;
        first_frame.get_or_insert_with(|| start.elapsed());
        steady_start.get_or_insert_with(|| (Instant::now(), thread_cpu_time()));
        if capture {
            last = image;
        }
        if ctx.quit {
            break;
        }
    }
    gfx.wait_idle()?;
    let (steady_wall, steady_cpu) = steady_start.unwrap_or_else(|| (Instant::now(), thread_cpu_time()));
    let steady_time = steady_wall.elapsed();
    let steady_cpu_time = thread_cpu_time().saturating_sub(steady_cpu);
    let counter = gfx.debug_counter();
    let frames = (ctx.frame_index as u32).max(1);
    let (last_stats, stats) = ctx.stats;
    drop(app);
    // The context's GPU resources (UI textures) go before the device.
    drop(ctx);
    drop(gfx);
    // Read after teardown, so messages from destruction (leaks) are counted too.
    let validation = counter.counts();
    let image = last.ok_or_else(|| {
        Error::InvalidArgument(format!("the app quit after {frames} of {} frames, before the frame to write", settings.frames))
    })?;
    Ok(HeadlessReport {
        image,
        validation,
        first_frame: first_frame.unwrap_or_default(),
        elapsed: start.elapsed(),
        frames,
        steady_time,
        steady_cpu_time,
        stats,
        last_stats,
    })
}
