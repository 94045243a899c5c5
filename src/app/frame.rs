//! `Context` (what `tick` and `render` can read and ask for) and `Frame` (one displayed frame).

use std::ops::{Deref, DerefMut};
use std::path::PathBuf;
use std::sync::Arc;

use super::clock::FpsMeter;
use crate::backend::batch::FrameStats;
use crate::input::{Input, InputScript};
use crate::render::{DebugView, Pass};

/// The app's view of the running engine, in `tick` and (through [`Frame`]) in `render`.
pub struct Context {
    pub(crate) input: Input,
    pub(crate) quit: bool,
    pub(crate) fps: FpsMeter,
    pub(crate) window: Option<Arc<winit::window::Window>>,
    pub(crate) frame_index: u64,
    pub(crate) time: f64,
    pub(crate) dt: f64,
    pub(crate) screenshot: Option<PathBuf>,
    pub(crate) debug_mode: bool,
    pub(crate) debug_view: DebugView,
    pub(crate) overlay: bool,
    /// Scripted input, applied at the start of each frame (`Settings::input`).
    pub(crate) script: Option<InputScript>,
    /// The previous finished frame's statistics, and the run's totals.
    pub(crate) stats: (FrameStats, FrameStats),
    /// egui's state (feature `ui`).
    #[cfg(feature = "ui")]
    pub(crate) ui: crate::ui::UiState,
}

impl Context {
    pub(crate) fn new(window: Option<Arc<winit::window::Window>>) -> Self {
        Context {
            input: Input::default(),
            quit: false,
            fps: FpsMeter::default(),
            window,
            frame_index: 0,
            time: 0.0,
            dt: 0.0,
            screenshot: None,
            debug_mode: false,
            debug_view: DebugView::Off,
            overlay: false,
            script: None,
            stats: Default::default(),
            #[cfg(feature = "ui")]
            ui: Default::default(),
        }
    }

    /// Keyboard and mouse state.
    pub fn input(&self) -> &Input {
        &self.input
    }

    /// Ends the run after the current frame.
    pub fn quit(&mut self) {
        self.quit = true;
    }

    /// Frames per second, measured over the last half second of real time.
    pub fn fps(&self) -> f64 {
        self.fps.fps()
    }

    /// Smoothed frame time in milliseconds.
    pub fn frame_ms(&self) -> f64 {
        self.fps.frame_ms()
    }

    /// The window, when not headless (resize it, change its title…).
    pub fn window(&self) -> Option<&winit::window::Window> {
        self.window.as_deref()
    }

    /// True in a headless run.
    pub fn is_headless(&self) -> bool {
        self.window.is_none()
    }

    /// What the previous finished frame drew and cost (zeros during the first frame).
    pub fn stats(&self) -> FrameStats {
        self.stats.0
    }

    /// Number of frames displayed before this one.
    pub fn frame_index(&self) -> u64 {
        self.frame_index
    }

    /// Time of the current frame in seconds since the start (virtual time k/60 when headless).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Seconds since the previous frame (1/60 when headless).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Debug mode (F3): wireframe and the overlay.
    pub fn debug_mode(&self) -> bool {
        self.debug_mode
    }

    /// Turns debug mode on or off from code.
    pub fn set_debug_mode(&mut self, on: bool) {
        self.debug_mode = on;
    }

    /// The debug view every frame shows (F4 cycles them in debug mode).
    pub fn debug_view(&self) -> DebugView {
        self.debug_view
    }

    /// Shows `view` in every frame from now on (see [`DebugView`]).
    pub fn set_debug_view(&mut self, view: DebugView) {
        self.debug_view = view;
    }

    /// Writes the frame being rendered (or the next one, from `tick`) to `path` as PNG.
    pub fn screenshot(&mut self, path: impl Into<PathBuf>) {
        self.screenshot = Some(path.into());
    }

    /// Hands one input event to the frame: the UI first (feature `ui`), then, unless the UI
    /// took it, [`Input`].
    pub(crate) fn feed(&mut self, event: &crate::input::ScriptEvent) {
        #[cfg(feature = "ui")]
        if self.ui.script_event(event) {
            return;
        }
        event.apply_to(&mut self.input);
    }

    /// The UI's state: whether it wants the keyboard or pointer, its egui context (feature `ui`).
    #[cfg(feature = "ui")]
    pub fn ui_state(&self) -> &crate::ui::UiState {
        &self.ui
    }

    /// Opens or closes the scene inspector (`Frame::inspector`).
    #[cfg(feature = "ui")]
    pub fn set_inspector_open(&mut self, open: bool) {
        self.ui.inspector.open = open;
    }

    /// Pixels per UI point in headless runs (a window uses its own scale factor): 2.0 draws
    /// the UI as on a hi-DPI screen, twice as large.
    #[cfg(feature = "ui")]
    pub fn set_ui_scale(&mut self, pixels_per_point: f32) {
        self.ui.set_scale(pixels_per_point.max(0.25));
    }
}

/// One displayed frame: draw calls (through [`Pass`], which it dereferences to) plus the context.
pub struct Frame<'a> {
    pub(crate) pass: Pass<'a>,
    pub(crate) ctx: &'a mut Context,
}

impl<'a> Frame<'a> {
    /// The context (input, fps, window, quit).
    pub fn ctx(&mut self) -> &mut Context {
        self.ctx
    }

    /// Keyboard and mouse state.
    pub fn input(&self) -> &Input {
        &self.ctx.input
    }

    /// Time of this frame in seconds (virtual k/60 when headless).
    pub fn time(&self) -> f64 {
        self.ctx.time
    }

    /// What the previous finished frame drew and cost (zeros during the first frame): draw
    /// calls, instances, primitives, binds, bytes uploaded, culled draws, CPU time.
    pub fn stats(&self) -> FrameStats {
        self.ctx.stats.0
    }

    /// Seconds since the previous frame.
    pub fn dt(&self) -> f64 {
        self.ctx.dt
    }

    /// Frames per second.
    pub fn fps(&self) -> f64 {
        self.ctx.fps()
    }

    /// Writes this frame to `path` as PNG once the GPU has finished it.
    pub fn screenshot(&mut self, path: impl Into<PathBuf>) {
        self.ctx.screenshot(path);
    }
}

#[cfg(feature = "ui")]
impl Frame<'_> {
    /// The frame's egui context (feature `ui`): build windows and panels with it; they are
    /// drawn over the scene when `render` returns. Cheap to call more than once per frame.
    pub fn ui(&mut self) -> egui::Context {
        let size = self.pass.size();
        let (window, time) = (self.ctx.window.clone(), self.ctx.time);
        self.ctx.ui.begin(window.as_deref(), size, time)
    }

    /// The scene inspector (feature `ui`), when open: frame statistics with a frame-time graph,
    /// the debug views, the camera, `graph`'s node tree, and the selected node's transform,
    /// tint, light and lens, editable. [`INSPECTOR_KEY`](crate::ui::INSPECTOR_KEY) (F2) opens
    /// and closes it, as does [`Context::set_inspector_open`]. Call it once per frame, after
    /// the camera is set; it costs a frame-time sample while closed.
    pub fn inspector(&mut self, graph: Option<&mut crate::scene::SceneGraph>) {
        if self.ctx.input.key_pressed(crate::ui::INSPECTOR_KEY) {
            self.ctx.ui.inspector.open = !self.ctx.ui.inspector.open;
        }
        let frame_ms = (self.ctx.dt * 1000.0) as f32;
        self.ctx.ui.inspector.record(frame_ms);
        if !self.ctx.ui.inspector.open {
            return;
        }
        let ui = self.ui();
        let camera_position = self.pass.camera_position();
        let fps = if self.ctx.is_headless() { 1.0 / super::headless::HEADLESS_DT } else { self.ctx.fps() };
        let ctx = &mut *self.ctx;
        let shown = crate::ui::inspector::Shown {
            stats: ctx.stats.0,
            frame_ms,
            fps,
            debug_mode: &mut ctx.debug_mode,
            debug_view: &mut ctx.debug_view,
            camera_position,
        };
        ctx.ui.inspector.show(&ui, graph, shown);
    }
}

impl<'a> Deref for Frame<'a> {
    type Target = Pass<'a>;
    fn deref(&self) -> &Pass<'a> {
        &self.pass
    }
}

impl DerefMut for Frame<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.pass
    }
}
