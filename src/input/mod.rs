//! Keyboard and mouse state, readable in `tick` and `render`. Its own layer, below `scene`:
//! cameras read it, the app loop fills it (from window events, or nothing when headless).
//!
//! "Just pressed" and "just released" hold from the event until the end of the next displayed
//! frame, so both `tick` (possibly several times) and `render` see them.
//!
//! Scripts ([`InputScript`]) feed it in headless runs and tests; an `Input` can also be built by
//! hand for unit tests of code that reads one ([`Input::key`], [`Input::button`],
//! [`Input::mouse_motion`], [`Input::place_cursor`], [`Input::scroll`], [`Input::end_frame`]).

mod script;

use std::collections::HashSet;

pub use script::{InputScript, ScriptEvent, key_named};

pub use winit::event::MouseButton;
pub use winit::keyboard::KeyCode as Key;

/// Input state of the current frame.
#[derive(Debug, Clone, Default)]
pub struct Input {
    keys_down: HashSet<Key>,
    keys_pressed: HashSet<Key>,
    keys_released: HashSet<Key>,
    buttons_down: HashSet<MouseButton>,
    buttons_pressed: HashSet<MouseButton>,
    buttons_released: HashSet<MouseButton>,
    cursor: Option<(f64, f64)>,
    mouse_delta: (f64, f64),
    wheel: (f32, f32),
    cursor_captured: bool,
}

impl Input {
    /// Is `key` held?
    pub fn key_down(&self, key: Key) -> bool {
        self.keys_down.contains(&key)
    }

    /// Was `key` pressed since the last frame?
    pub fn key_pressed(&self, key: Key) -> bool {
        self.keys_pressed.contains(&key)
    }

    /// Was `key` released since the last frame?
    pub fn key_released(&self, key: Key) -> bool {
        self.keys_released.contains(&key)
    }

    /// Is `button` held?
    pub fn button_down(&self, button: MouseButton) -> bool {
        self.buttons_down.contains(&button)
    }

    /// Was `button` pressed since the last frame?
    pub fn button_pressed(&self, button: MouseButton) -> bool {
        self.buttons_pressed.contains(&button)
    }

    /// Was `button` released since the last frame?
    pub fn button_released(&self, button: MouseButton) -> bool {
        self.buttons_released.contains(&button)
    }

    /// Cursor position in physical pixels from the window's top-left, when inside it.
    pub fn cursor(&self) -> Option<(f64, f64)> {
        self.cursor
    }

    /// Mouse motion since the last frame in pixels (raw device motion while the cursor is captured).
    pub fn mouse_delta(&self) -> (f64, f64) {
        self.mouse_delta
    }

    /// Wheel motion since the last frame, in lines (x, y).
    pub fn wheel(&self) -> (f32, f32) {
        self.wheel
    }

    /// Whether the cursor is hidden and captured.
    pub fn cursor_captured(&self) -> bool {
        self.cursor_captured
    }

    pub(crate) fn set_cursor_captured(&mut self, captured: bool) {
        self.cursor_captured = captured;
    }

    /// `key` goes down (`true`) or up, as a window event would say (a repeat is no new press).
    pub fn key(&mut self, key: Key, down: bool) {
        if down {
            if self.keys_down.insert(key) {
                self.keys_pressed.insert(key);
            }
        } else if self.keys_down.remove(&key) {
            self.keys_released.insert(key);
        }
    }

    /// `button` goes down (`true`) or up.
    pub fn button(&mut self, button: MouseButton, down: bool) {
        if down {
            if self.buttons_down.insert(button) {
                self.buttons_pressed.insert(button);
            }
        } else if self.buttons_down.remove(&button) {
            self.buttons_released.insert(button);
        }
    }

    pub(crate) fn cursor_moved(&mut self, x: f64, y: f64) {
        if let (Some((ox, oy)), false) = (self.cursor, self.cursor_captured) {
            self.mouse_delta.0 += x - ox;
            self.mouse_delta.1 += y - oy;
        }
        self.cursor = Some((x, y));
    }

    pub(crate) fn cursor_left(&mut self) {
        self.cursor = None;
    }

    pub(crate) fn raw_motion(&mut self, dx: f64, dy: f64) {
        if self.cursor_captured {
            self.mouse_delta.0 += dx;
            self.mouse_delta.1 += dy;
        }
    }

    /// The wheel turns by (x, y) lines.
    pub fn scroll(&mut self, x: f32, y: f32) {
        self.wheel.0 += x;
        self.wheel.1 += y;
    }

    /// Releases everything held (focus lost: the key-up events will not come).
    pub(crate) fn release_all(&mut self) {
        self.keys_released.extend(self.keys_down.drain());
        self.buttons_released.extend(self.buttons_down.drain());
    }

    /// The mouse moves by (dx, dy) pixels: the delta grows whether or not the cursor is
    /// captured, and a cursor in the window moves with it (what a script or a test means).
    pub fn mouse_motion(&mut self, dx: f64, dy: f64) {
        self.mouse_delta.0 += dx;
        self.mouse_delta.1 += dy;
        if let Some((x, y)) = self.cursor {
            self.cursor = Some((x + dx, y + dy));
        }
    }

    /// Puts the cursor at (x, y) without a delta (a jump, not a drag).
    pub fn place_cursor(&mut self, x: f64, y: f64) {
        self.cursor = Some((x, y));
    }

    /// Ends a displayed frame: edges and deltas start over.
    pub fn end_frame(&mut self) {
        self.keys_pressed.clear();
        self.keys_released.clear();
        self.buttons_pressed.clear();
        self.buttons_released.clear();
        self.mouse_delta = (0.0, 0.0);
        self.wheel = (0.0, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_last_one_frame_and_repeats_are_not_presses() {
        let mut input = Input::default();
        input.key(Key::KeyW, true);
        input.key(Key::KeyW, true); // key repeat
        assert!(input.key_down(Key::KeyW) && input.key_pressed(Key::KeyW));
        input.end_frame();
        assert!(input.key_down(Key::KeyW) && !input.key_pressed(Key::KeyW));
        input.key(Key::KeyW, false);
        assert!(!input.key_down(Key::KeyW) && input.key_released(Key::KeyW));
        input.end_frame();
        assert!(!input.key_released(Key::KeyW));
    }

    #[test]
    fn mouse_delta_from_cursor_or_raw_motion() {
        let mut input = Input::default();
        input.cursor_moved(10.0, 10.0);
        input.cursor_moved(15.0, 7.0);
        assert_eq!(input.mouse_delta(), (5.0, -3.0));
        input.end_frame();
        input.set_cursor_captured(true);
        input.raw_motion(2.0, 1.0);
        input.cursor_moved(100.0, 100.0); // ignored while captured
        assert_eq!(input.mouse_delta(), (2.0, 1.0));
    }
}
