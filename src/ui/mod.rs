//! Immediate-mode UI with [egui](https://docs.rs/egui) (feature `ui`): `frame.ui()` gives the
//! frame's `egui::Context`; what is built with it is drawn over the scene (before the text) by
//! lucerna itself on both backends, through the renderer boundary's UI batch.
//!
//! ```no_run
//! # use lucerna::prelude::*;
//! # struct App { light: bool }
//! # impl lucerna::App for App {
//! fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
//!     let ui = frame.ui();
//!     lucerna::ui::egui::Window::new("Lights").show(&ui, |ui| ui.checkbox(&mut self.light, "sun"));
//!     Ok(())
//! }
//! # }
//! ```
//!
//! Input: in a window, egui-winit turns window events into egui's (keyboard layouts, the
//! clipboard, the window's scale factor). Headless, the input script's events are translated
//! here (a pressed letter also types it), so UI can be clicked and typed into by tests. Either
//! way an event egui takes — a click on one of its windows, a key while a text field has focus —
//! does not reach [`Input`](crate::input::Input): typing in a field does not walk the camera.
//! Releases always reach it, so nothing stays held.

mod input;
pub(crate) mod inspector;
mod paint;

pub use inspector::INSPECTOR_KEY;

pub use egui;

use std::collections::HashMap;

use input::ScriptedInput;
use paint::UiTexture;

use crate::input::ScriptEvent;
use crate::render::Pass;

/// The UI state of a run: egui's context, its input and its textures on the GPU.
pub struct UiState {
    ctx: egui::Context,
    /// Window input (created on the first frame that uses the UI in a window).
    winit: Option<egui_winit::State>,
    /// Headless (and scripted) input.
    scripted: ScriptedInput,
    textures: HashMap<egui::TextureId, UiTexture>,
    /// A pass has begun this frame.
    in_pass: bool,
    /// Some frame has used the UI: its input capture is on from then on.
    used: bool,
    /// Points per pixel headless (a window has its own scale factor).
    scale: f32,
    pub(crate) inspector: inspector::InspectorState,
}

impl Default for UiState {
    fn default() -> Self {
        UiState {
            ctx: egui::Context::default(),
            winit: None,
            scripted: ScriptedInput::default(),
            textures: HashMap::new(),
            in_pass: false,
            used: false,
            scale: 1.0,
            inspector: Default::default(),
        }
    }
}

impl UiState {
    /// The frame's egui context, its pass begun on first use in the frame (`size` is the
    /// target's, `time` the frame's).
    pub(crate) fn begin(&mut self, window: Option<&winit::window::Window>, size: (u32, u32), time: f64) -> egui::Context {
        if !self.in_pass {
            let raw = match window {
                Some(window) => {
                    let ctx = self.ctx.clone();
                    let state = self.winit.get_or_insert_with(|| {
                        egui_winit::State::new(ctx, egui::ViewportId::ROOT, window, Some(window.scale_factor() as f32), None, Some(8192))
                    });
                    state.take_egui_input(window)
                }
                None => self.scripted.take(size, self.scale, time),
            };
            self.ctx.begin_pass(raw);
            self.in_pass = true;
            self.used = true;
        }
        self.ctx.clone()
    }

    /// Sets the points-per-pixel scale of headless runs (a window uses its scale factor).
    pub(crate) fn set_scale(&mut self, scale: f32) {
        self.scale = scale;
    }

    /// Ends the frame's pass (when one began): uploads egui's texture changes and adds its
    /// meshes to the pass's UI batch. Window output (clipboard, cursor) goes to the window.
    pub(crate) fn end(&mut self, window: Option<&winit::window::Window>, pass: &mut Pass<'_>) -> crate::Result<()> {
        if !self.in_pass {
            return Ok(());
        }
        self.in_pass = false;
        // The root UI's space left after the app's panels: where the pointer is the app's. (egui
        // makes the root UI lazily; without one it counts the whole background as its own.)
        self.scripted.free = Some(self.ctx.root_ui(|ui| ui.available_rect_before_wrap()));
        let mut output = self.ctx.end_pass();
        if let (Some(window), Some(state)) = (window, self.winit.as_mut()) {
            state.handle_platform_output(window, std::mem::take(&mut output.platform_output));
        }
        let mut delta = std::mem::take(&mut output.textures_delta);
        let uploaded = delta
            .set
            .iter()
            .flat_map(|(id, deltas)| deltas.iter().map(move |d| (*id, d)))
            .try_for_each(|(id, d)| paint::apply_delta(&mut self.textures, pass.gfx, id, d));
        let primitives = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        let painted = uploaded.and_then(|()| paint::add_meshes(&self.textures, pass, &primitives, output.pixels_per_point));
        // Freed textures go after this frame's draws were batched (the backend defers their
        // destruction past the frames that use them).
        for id in &delta.free {
            self.textures.remove(id);
        }
        // Handled (or failed, and reported): egui checks that nothing is dropped unseen.
        delta.clear();
        painted
    }

    /// Offers a scripted (or headless) event to the UI: `true` when the UI takes it, so the
    /// app's input must not see it.
    pub(crate) fn script_event(&mut self, event: &ScriptEvent) -> bool {
        self.used && self.scripted.offer(&self.ctx, event)
    }

    /// Offers a window event to egui-winit: `true` when egui takes it (releases never are, so
    /// the app's held keys and buttons come up).
    pub(crate) fn window_event(&mut self, window: &winit::window::Window, event: &winit::event::WindowEvent) -> bool {
        let Some(state) = self.winit.as_mut() else { return false };
        let consumed = state.on_window_event(window, event).consumed;
        consumed && !input::is_release(event)
    }

    /// Whether egui wants the keyboard now (a text field has focus).
    pub fn wants_keyboard(&self) -> bool {
        self.ctx.egui_wants_keyboard_input()
    }

    /// Whether the pointer is over an egui window or dragging one of its widgets.
    pub fn wants_pointer(&self) -> bool {
        self.ctx.egui_wants_pointer_input()
    }

    /// The egui context (outside a frame: for settings, fonts, styles).
    pub fn context(&self) -> &egui::Context {
        &self.ctx
    }

    /// Whether the inspector is open.
    pub fn inspector_open(&self) -> bool {
        self.inspector.open
    }

    /// Textures egui has on the GPU now.
    pub fn texture_count(&self) -> usize {
        self.textures.len()
    }
}
