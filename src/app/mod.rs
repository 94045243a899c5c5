//! The user API: `lucerna::run(settings, |gfx| MyApp::new(gfx))`, the `App` trait, input,
//! the fixed-step clock, headless and windowed loops.
//!
//! A run calls `tick(ctx, time, dt)` at a fixed rate (default 100 Hz: every tick due at or before
//! a frame's time runs first) and `render(frame)` once per displayed frame. Headless runs use
//! virtual time (frame k at k/60 s), so frame N is the same image on every run.

pub mod args;
pub mod clock;
pub mod frame;
pub mod headless;
mod logger;
pub mod settings;
pub mod window;

use std::process::ExitCode;

pub use crate::input::{self, Input, Key, MouseButton};
pub use args::{Args, Cli};
pub use frame::{Context, Frame};
pub use headless::{HeadlessReport, run_headless};
pub use settings::Settings;

use clock::FixedStep;

use crate::error::Result;
use crate::render::{DebugView, Gfx, Pass, save_png};

/// An application: state updated at a fixed rate, drawn once per frame.
pub trait App {
    /// Advances the simulation by `dt` seconds (fixed) at simulation time `time`.
    fn tick(&mut self, ctx: &mut Context, time: f64, dt: f64) {
        let _ = (ctx, time, dt);
    }

    /// Records this frame's draws. An error ends the run with that error.
    fn render(&mut self, frame: &mut Frame<'_>) -> Result<()>;
}

/// A closure is an app that only renders: `lucerna::run_main(settings, |gfx| Ok(move |frame: &mut Frame<'_>| { … }))`.
impl<F: FnMut(&mut Frame<'_>) -> Result<()>> App for F {
    fn render(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        self(frame)
    }
}

/// Runs an app: in a window, or headless when `settings.headless` or `LUCERNA_HEADLESS=1`
/// (then the last of `settings.frames` frames is written to `settings.out`, if set).
pub fn run<A: App, F: FnOnce(&mut Gfx) -> Result<A>>(settings: Settings, init: F) -> Result<()> {
    if settings.is_headless() {
        let report = run_headless(&settings, init)?;
        if let Some(out) = &settings.out {
            save_png(&report.image, out)?;
            let shown = std::fs::canonicalize(out).unwrap_or_else(|_| out.clone());
            println!("lucerna: wrote {} ({}x{}, frame {})", shown.display(), report.image.width(), report.image.height(), report.frames);
        }
        Ok(())
    } else {
        window::run_windowed(settings, init)
    }
}

/// `main` for examples and small programs: parses `--headless --frames N --out PATH --size WxH`
/// into `settings`, runs, and turns any error into a message on stderr and exit code 1.
pub fn run_main<A: App, F: FnOnce(&mut Gfx) -> Result<A>>(settings: Settings, init: F) -> ExitCode {
    run_main_with(settings, Cli::default(), |_| Ok(init))
}

/// [`run_main`] for a program with arguments of its own (`cli`): `setup` reads them from the
/// parsed [`Args`] ([`Args::number`], [`Args::choice`], `positional`) and returns the init
/// closure. `--help` prints the whole usage line; any error exits 1 with a message.
///
/// ```no_run
/// # use lucerna::prelude::*;
/// # struct Terrain;
/// # impl App for Terrain { fn render(&mut self, _: &mut Frame<'_>) -> lucerna::Result<()> { Ok(()) } }
/// fn main() -> std::process::ExitCode {
///     let cli = lucerna::app::Cli { usage: "[--grid N]", options: &["grid"], positional: 0 };
///     lucerna::run_main_with(Settings::default(), cli, |args| {
///         let n: usize = args.number("grid", 150, 2..=4096)?;
///         Ok(move |_gfx: &mut Gfx| { let _ = n; Ok(Terrain) })
///     })
/// }
/// ```
pub fn run_main_with<A: App, F: FnOnce(&mut Gfx) -> Result<A>>(
    mut settings: Settings,
    cli: Cli<'_>,
    setup: impl FnOnce(&Args) -> Result<F>,
) -> ExitCode {
    logger::install();
    let program = args::program_name();
    let usage =
        if cli.usage.is_empty() { format!("{program}: {}", args::USAGE) } else { format!("{program} {}; {}", cli.usage, args::USAGE) };
    let args = match Args::parse_with(std::env::args().skip(1), cli.options) {
        Ok(a) => a,
        Err(e) => return fail(&program, &e),
    };
    if args.help {
        println!("{usage}");
        return ExitCode::SUCCESS;
    }
    if let Some(extra) = args.positional.get(cli.positional) {
        return fail(&program, &crate::Error::InvalidArgument(format!("unknown argument {extra:?}; usage: {usage}")));
    }
    let init = match setup(&args) {
        Ok(init) => init,
        Err(e) => return fail(&program, &e),
    };
    if let Err(e) = args.apply(&mut settings, &program) {
        return fail(&program, &e);
    }
    report(&program, run(settings, init))
}

/// Turns a program's result into its exit code: 0, or 1 with `program: error: …` on stderr.
pub fn report(program: &str, result: Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(program, &e),
    }
}

fn fail(program: &str, error: &crate::Error) -> ExitCode {
    eprintln!("{program}: error: {error}");
    ExitCode::FAILURE
}

/// One frame: due ticks, then render into the target, then submit. Returns the frame's pixels
/// when `capture` is set or a screenshot was asked for (written to its path here).
pub(crate) fn step<A: App>(
    app: &mut A,
    gfx: &mut Gfx,
    ctx: &mut Context,
    clock: &mut FixedStep,
    time: f64,
    capture: bool,
) -> Result<Option<image::RgbaImage>> {
    if let Some(script) = ctx.script.take() {
        for event in script.events_at(ctx.frame_index) {
            ctx.feed(event);
        }
        ctx.script = Some(script);
    }
    clock.advance(time, |t, dt| app.tick(ctx, t, dt));
    ctx.time = time;
    // Between frames: a pipeline rebuilt from an edited shader draws from this frame on.
    #[cfg(feature = "hot-reload")]
    gfx.reload_shaders();
    let Some(size) = gfx.begin_frame()? else {
        return Ok(None); // minimized: nothing to draw into
    };
    let record_start = std::time::Instant::now();
    let rendered = {
        let mut pass = Pass::new(gfx, size, true);
        pass.overlay_on = ctx.overlay || ctx.debug_mode;
        if ctx.debug_mode {
            pass.set_wireframe(true);
            pass.debug_scene = true;
            if ctx.input.key_pressed(crate::input::Key::F4) {
                ctx.debug_view = match ctx.debug_view {
                    DebugView::Off => DebugView::ShadowCascades,
                    DebugView::ShadowCascades => DebugView::ShadowMaps,
                    DebugView::ShadowMaps => DebugView::Off,
                };
            }
        }
        pass.set_debug_view(ctx.debug_view);
        if pass.overlay_on {
            // Headless: virtual-clock figures, so frame N is still the same image every run.
            let (fps, ms) =
                if ctx.is_headless() { (1.0 / headless::HEADLESS_DT, headless::HEADLESS_DT * 1000.0) } else { (ctx.fps(), ctx.frame_ms()) };
            pass.debug_text(format!("{fps:.0} fps  {ms:.2} ms{}", if ctx.debug_mode { "  [debug]" } else { "" }));
            if ctx.debug_mode {
                pass.debug_text(ctx.stats.0.overlay_line(!ctx.is_headless()));
            }
        }
        let mut frame = Frame { pass, ctx: &mut *ctx };
        let rendered = app.render(&mut frame);
        // The UI built during `render` joins the frame's batches (after the app's draws).
        #[cfg(feature = "ui")]
        let rendered = {
            let window = frame.ctx.window.clone();
            let ui = frame.ctx.ui.end(window.as_deref(), &mut frame.pass);
            rendered.and(ui)
        };
        // Scene draws are recorded even after a render error, so the pass ends consistently.
        let finished = frame.pass.finish();
        rendered.and(finished)
    };
    let mut stats = gfx.take_frame_stats();
    stats.cpu_record = record_start.elapsed();
    ctx.stats.1.add(&stats);
    ctx.stats.0 = stats;
    let screenshot = ctx.screenshot.take();
    // The frame is always submitted, even after a render error, so the frame ring stays valid.
    let image = gfx.end_frame(capture || screenshot.is_some())?;
    rendered?;
    if let (Some(path), Some(image)) = (&screenshot, &image) {
        save_png(image, path)?;
    }
    ctx.input.end_frame();
    ctx.frame_index += 1;
    Ok(image)
}
