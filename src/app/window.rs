//! Windowed runs: winit's event loop on the main thread, a swapchain, real time.

use std::sync::Arc;
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::{DeviceEvent, DeviceId, ElementState, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{CursorGrabMode, Window, WindowId};

use super::clock::FixedStep;
use super::frame::Context;
use super::settings::Settings;
use super::{App, step};
use crate::error::{Error, Result};
use crate::input::Key;
use crate::render::Gfx;

/// Runs `init`'s app in a window until it quits, the window closes or the quit key is pressed.
pub fn run_windowed<A: App, F: FnOnce(&mut Gfx) -> Result<A>>(settings: Settings, init: F) -> Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        return Err(Error::Window("no display (DISPLAY is unset): run under X11/Xvfb, or pass --headless / set LUCERNA_HEADLESS=1".into()));
    }
    let event_loop = EventLoop::new().map_err(|e| Error::Window(format!("cannot start the event loop: {e}")))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut runner = Runner { settings, init: Some(init), running: None, error: None, screenshots: 0 };
    event_loop.run_app(&mut runner).map_err(|e| Error::Window(format!("event loop: {e}")))?;
    // Tear down (app, then Gfx, then the window) before reporting.
    runner.running = None;
    match runner.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Running<A> {
    // Field order is drop order: the app's resources, the context's (UI textures), then Gfx
    // (surface), then the window.
    app: A,
    ctx: Context,
    gfx: Gfx,
    clock: FixedStep,
    start: Instant,
    last_frame: f64,
    window: Arc<Window>,
}

struct Runner<A, F> {
    settings: Settings,
    init: Option<F>,
    running: Option<Running<A>>,
    error: Option<Error>,
    screenshots: u32,
}

impl<A: App, F: FnOnce(&mut Gfx) -> Result<A>> Runner<A, F> {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some(init) = self.init.take() else { return Ok(()) };
        let s = &self.settings;
        let attributes = Window::default_attributes().with_title(s.title.clone()).with_inner_size(LogicalSize::new(s.width, s.height));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| Error::Window(format!("cannot create the window: {e}")))?);
        let size = window.inner_size();
        let mut gfx = Gfx::windowed(&s.gfx_desc(size.width, size.height), &*window)?;
        let app = init(&mut gfx)?;
        let mut ctx = Context::new(Some(window.clone()));
        ctx.overlay = s.overlay.unwrap_or(true);
        ctx.script = s.input.clone();
        if s.hide_cursor {
            capture_cursor(&window, &mut ctx);
        }
        self.running = Some(Running { app, gfx, ctx, clock: FixedStep::new(s.tick_rate), start: Instant::now(), last_frame: 0.0, window });
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn redraw(&mut self) -> Result<bool> {
        let Some(r) = self.running.as_mut() else { return Ok(false) };
        let now = r.start.elapsed().as_secs_f64();
        r.ctx.dt = now - r.last_frame;
        r.last_frame = now;
        step(&mut r.app, &mut r.gfx, &mut r.ctx, &mut r.clock, now, false)?;
        r.ctx.fps.frame(r.start.elapsed().as_secs_f64());
        let done = self.settings.window_frames.is_some_and(|n| r.ctx.frame_index >= u64::from(n));
        Ok(r.ctx.quit || done)
    }
}

/// What a key press does before the app sees it.
#[derive(Debug, PartialEq, Eq)]
enum KeyAction {
    Quit,
    DebugMode,
    Screenshot,
    None,
}

/// The engine's key bindings (each `None` when disabled).
struct Keys {
    quit: Option<Key>,
    debug: Option<Key>,
    screenshot: Option<Key>,
}

fn key_action(key: Key, keys: &Keys) -> KeyAction {
    if Some(key) == keys.quit {
        KeyAction::Quit
    } else if Some(key) == keys.debug {
        KeyAction::DebugMode
    } else if Some(key) == keys.screenshot {
        KeyAction::Screenshot
    } else {
        KeyAction::None
    }
}

fn capture_cursor(window: &Window, ctx: &mut Context) {
    let grabbed = window.set_cursor_grab(CursorGrabMode::Confined).or_else(|_| window.set_cursor_grab(CursorGrabMode::Locked));
    match grabbed {
        Ok(()) => {
            window.set_cursor_visible(false);
            ctx.input.set_cursor_captured(true);
        }
        Err(e) => log::warn!("could not capture the cursor ({e}); mouse look uses cursor motion instead"),
    }
}

impl<A: App, F: FnOnce(&mut Gfx) -> Result<A>> ApplicationHandler for Runner<A, F> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if let Err(e) = self.start(event_loop) {
            self.fail(event_loop, e);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let keys = Keys { quit: self.settings.quit_key, debug: self.settings.debug_key, screenshot: self.settings.screenshot_key };
        let Some(r) = self.running.as_mut() else { return };
        // What the UI takes (a click on its window, typing into its field) the app does not see.
        #[cfg(feature = "ui")]
        if r.ctx.ui.window_event(&r.window, &event) {
            return;
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => r.gfx.resize(size.width, size.height),
            WindowEvent::Focused(false) => r.ctx.input.release_all(),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(key) = event.physical_key else { return };
                let down = event.state == ElementState::Pressed;
                r.ctx.input.key(key, down);
                if down && !event.repeat {
                    match key_action(key, &keys) {
                        KeyAction::Quit => event_loop.exit(),
                        KeyAction::DebugMode => r.ctx.debug_mode = !r.ctx.debug_mode,
                        KeyAction::Screenshot => {
                            self.screenshots += 1;
                            let path = format!("screenshot-{:03}.png", self.screenshots);
                            log::warn!("F12: writing {path}");
                            r.ctx.screenshot(path);
                        }
                        KeyAction::None => {}
                    }
                }
            }
            WindowEvent::MouseInput { state, button, .. } => r.ctx.input.button(button, state == ElementState::Pressed),
            WindowEvent::CursorMoved { position, .. } => r.ctx.input.cursor_moved(position.x, position.y),
            WindowEvent::CursorLeft { .. } => r.ctx.input.cursor_left(),
            WindowEvent::MouseWheel { delta, .. } => match delta {
                MouseScrollDelta::LineDelta(x, y) => r.ctx.input.scroll(x, y),
                MouseScrollDelta::PixelDelta(p) => r.ctx.input.scroll(p.x as f32 / 20.0, p.y as f32 / 20.0),
            },
            WindowEvent::RedrawRequested => match self.redraw() {
                Ok(true) => event_loop.exit(),
                Ok(false) => {}
                Err(e) => self.fail(event_loop, e),
            },
            _ => {}
        }
    }

    fn device_event(&mut self, _event_loop: &ActiveEventLoop, _id: DeviceId, event: DeviceEvent) {
        if let (Some(r), DeviceEvent::MouseMotion { delta }) = (self.running.as_mut(), event) {
            r.ctx.input.raw_motion(delta.0, delta.1);
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(r) = &self.running {
            r.window.request_redraw();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(r) = &self.running {
            if let Err(e) = r.gfx.wait_idle() {
                self.error.get_or_insert(e);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_keys_can_be_rebound_or_disabled() {
        let defaults = Keys { quit: Some(Key::Escape), debug: Some(Key::F3), screenshot: Some(Key::F12) };
        assert_eq!(key_action(Key::Escape, &defaults), KeyAction::Quit);
        assert_eq!(key_action(Key::F3, &defaults), KeyAction::DebugMode);
        assert_eq!(key_action(Key::F12, &defaults), KeyAction::Screenshot);
        let rebound = Keys { quit: Some(Key::KeyQ), debug: None, screenshot: Some(Key::KeyP) };
        assert_eq!(key_action(Key::Escape, &rebound), KeyAction::None);
        assert_eq!(key_action(Key::KeyQ, &rebound), KeyAction::Quit);
        assert_eq!(key_action(Key::F3, &rebound), KeyAction::None);
        assert_eq!(key_action(Key::KeyP, &rebound), KeyAction::Screenshot);
    }
}
