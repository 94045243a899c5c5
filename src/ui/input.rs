//! Scripted and headless input for egui: the input script's events as egui events, and which
//! of them egui takes from the app.

use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Vec2, ViewportId};

use crate::input::{Key, MouseButton, ScriptEvent};

/// egui events gathered between frames, with the state they need (cursor, modifiers).
#[derive(Default)]
pub(crate) struct ScriptedInput {
    events: Vec<Event>,
    /// Cursor in pixels, when in the target.
    cursor: Option<(f64, f64)>,
    modifiers: Modifiers,
    /// Points per pixel used for the events gathered (the scale of the frame before).
    scale: f32,
    /// The part of the screen no UI covered at the end of the frame before (the root UI's
    /// remaining space: the screen less its panels), in points.
    pub free: Option<Rect>,
}

impl ScriptedInput {
    /// The input of the next pass: the target in points, the frame's time, the events so far.
    pub fn take(&mut self, (width, height): (u32, u32), scale: f32, time: f64) -> RawInput {
        self.scale = scale;
        let mut raw = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, Vec2::new(width as f32, height as f32) / scale)),
            time: Some(time),
            events: std::mem::take(&mut self.events),
            max_texture_side: Some(8192),
            focused: true,
            ..Default::default()
        };
        raw.viewports.entry(ViewportId::ROOT).or_default().native_pixels_per_point = Some(scale);
        raw
    }

    fn point(&self, (x, y): (f64, f64)) -> Pos2 {
        let scale = if self.scale > 0.0 { self.scale } else { 1.0 };
        Pos2::new(x as f32 / scale, y as f32 / scale)
    }

    /// Records `event` for egui; returns whether egui takes it from the app, judged by what
    /// egui had on screen and in focus at the end of the frame before.
    pub fn offer(&mut self, ctx: &egui::Context, event: &ScriptEvent) -> bool {
        // A window or area, or the background outside the space panels left free (as egui's
        // own `is_pointer_over_egui` judges it, but at the scripted cursor rather than egui's).
        let free = self.free;
        let over_ui = |at: Option<Pos2>| {
            let over = at.is_some_and(|p| match ctx.layer_id_at(p) {
                Some(layer) if layer.order == egui::Order::Background => free.is_some_and(|f| !f.contains(p)),
                Some(_) => true,
                None => false,
            });
            over || ctx.egui_is_using_pointer()
        };
        match *event {
            ScriptEvent::Cursor(x, y) => {
                self.cursor = Some((x, y));
                self.events.push(Event::PointerMoved(self.point((x, y))));
                false
            }
            ScriptEvent::MouseMove(dx, dy) => {
                let Some((x, y)) = self.cursor else { return false };
                self.cursor = Some((x + dx, y + dy));
                self.events.push(Event::PointerMoved(self.point((x + dx, y + dy))));
                ctx.egui_is_using_pointer()
            }
            ScriptEvent::Button(button, pressed) => {
                let (Some(cursor), Some(button)) = (self.cursor, pointer_button(button)) else { return false };
                let pos = self.point(cursor);
                self.events.push(Event::PointerButton { pos, button, pressed, modifiers: self.modifiers });
                pressed && over_ui(Some(pos))
            }
            ScriptEvent::Wheel(x, y) => {
                let at = self.cursor.map(|c| self.point(c));
                self.events.push(Event::MouseWheel {
                    unit: egui::MouseWheelUnit::Line,
                    delta: Vec2::new(x, y),
                    modifiers: self.modifiers,
                    phase: egui::TouchPhase::Move,
                    source: egui::MouseWheelSource::Wheel,
                });
                over_ui(at)
            }
            ScriptEvent::Key(key, pressed) => {
                self.track_modifiers(key, pressed);
                let wants = ctx.egui_wants_keyboard_input();
                if let Some(egui_key) = egui_key(key) {
                    self.events.push(Event::Key {
                        key: egui_key,
                        physical_key: Some(egui_key),
                        pressed,
                        repeat: false,
                        modifiers: self.modifiers,
                    });
                }
                if pressed && let Some(text) = typed_text(key, self.modifiers.shift) {
                    self.events.push(Event::Text(text));
                }
                pressed && wants
            }
        }
    }

    fn track_modifiers(&mut self, key: Key, pressed: bool) {
        match key {
            Key::ShiftLeft | Key::ShiftRight => self.modifiers.shift = pressed,
            Key::ControlLeft | Key::ControlRight => {
                self.modifiers.ctrl = pressed;
                self.modifiers.command = pressed;
            }
            Key::AltLeft | Key::AltRight => self.modifiers.alt = pressed,
            _ => {}
        }
    }
}

fn pointer_button(button: MouseButton) -> Option<PointerButton> {
    match button {
        MouseButton::Left => Some(PointerButton::Primary),
        MouseButton::Right => Some(PointerButton::Secondary),
        MouseButton::Middle => Some(PointerButton::Middle),
        _ => None,
    }
}

/// egui's key for a physical key, by name: `KeyA` → `A`, `Digit1` → `1`, `ArrowUp`, `Enter`…
fn egui_key(key: Key) -> Option<egui::Key> {
    let name = format!("{key:?}");
    let short = name.strip_prefix("Key").or_else(|| name.strip_prefix("Digit")).filter(|s| s.len() == 1);
    egui::Key::from_name(short.unwrap_or(&name))
}

/// The text a key types on a US layout (letters, digits, space), as a keyboard would send.
fn typed_text(key: Key, shift: bool) -> Option<String> {
    let name = format!("{key:?}");
    let c = if let Some(letter) = name.strip_prefix("Key").filter(|s| s.len() == 1) {
        let c = letter.chars().next()?;
        if shift { c } else { c.to_ascii_lowercase() }
    } else if let Some(digit) = name.strip_prefix("Digit").filter(|s| s.len() == 1) {
        digit.chars().next()?
    } else if key == Key::Space {
        ' '
    } else {
        return None;
    };
    Some(c.to_string())
}

/// A key or button coming up.
pub(crate) fn is_release(event: &winit::event::WindowEvent) -> bool {
    use winit::event::{ElementState, WindowEvent};
    match event {
        WindowEvent::KeyboardInput { event, .. } => event.state == ElementState::Released,
        WindowEvent::MouseInput { state, .. } => *state == ElementState::Released,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_map_to_egui_keys_and_type_their_text() {
        assert_eq!(egui_key(Key::KeyW), Some(egui::Key::W));
        assert_eq!(egui_key(Key::Digit1), Some(egui::Key::Num1));
        assert_eq!(egui_key(Key::ArrowUp), Some(egui::Key::ArrowUp));
        assert_eq!(egui_key(Key::Enter), Some(egui::Key::Enter));
        assert_eq!(typed_text(Key::KeyW, false).as_deref(), Some("w"));
        assert_eq!(typed_text(Key::KeyW, true).as_deref(), Some("W"));
        assert_eq!(typed_text(Key::Digit7, false).as_deref(), Some("7"));
        assert_eq!(typed_text(Key::Space, false).as_deref(), Some(" "));
        assert_eq!(typed_text(Key::Enter, false), None);
    }

    #[test]
    fn pointer_events_are_in_points() {
        let mut input = ScriptedInput::default();
        let raw = input.take((800, 600), 2.0, 0.0);
        assert_eq!(raw.screen_rect.map(|r| r.size()), Some(Vec2::new(400.0, 300.0)));
        let ctx = egui::Context::default();
        assert!(!input.offer(&ctx, &ScriptEvent::Cursor(100.0, 50.0)));
        assert!(matches!(input.events[0], Event::PointerMoved(p) if p == Pos2::new(50.0, 25.0)));
    }
}
