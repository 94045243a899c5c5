//! Input scripts: key presses, mouse motion, wheel turns and clicks at given frames, played into
//! [`Input`] before each frame's ticks, so a headless run (or a test) drives cameras and UI as a
//! user would, the same way every run. Built in Rust or parsed from a small text form:
//!
//! ```text
//! # walk forward for a second, look right, scroll in, click
//! frame 10 press W
//! frame 70 release W
//! frame 12 mouse-move 30 0
//! frame 20 wheel 1
//! frame 30 click left 400 300
//! frame 31 cursor 200 150
//! ```
//!
//! Keys are named as on the keyboard (`W`, `Space`, `ShiftLeft`, `Escape`, `F3`, `Up`, `1`) or
//! by winit's `KeyCode` names (`KeyW`, `Digit1`, `ArrowUp`); buttons `left`, `right`, `middle`.

use std::path::Path;

use super::{Input, Key, MouseButton};
use crate::error::{Error, Result};

/// One scripted event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScriptEvent {
    /// A key goes down (`true`) or up.
    Key(Key, bool),
    /// A mouse button goes down (`true`) or up.
    Button(MouseButton, bool),
    /// The mouse moves by (dx, dy) pixels (the cursor too, when it is in the window).
    MouseMove(f64, f64),
    /// The cursor is put at (x, y) in the window.
    Cursor(f64, f64),
    /// The wheel turns by (x, y) lines.
    Wheel(f32, f32),
}

impl ScriptEvent {
    /// Applies the event to `input`.
    pub fn apply_to(&self, input: &mut Input) {
        match *self {
            ScriptEvent::Key(key, down) => input.key(key, down),
            ScriptEvent::Button(button, down) => input.button(button, down),
            ScriptEvent::MouseMove(dx, dy) => input.mouse_motion(dx, dy),
            ScriptEvent::Cursor(x, y) => input.place_cursor(x, y),
            ScriptEvent::Wheel(x, y) => input.scroll(x, y),
        }
    }
}

/// Events at frames; see the module docs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InputScript {
    /// `(frame, event)`, in frame order (events of one frame in the order given).
    events: Vec<(u64, ScriptEvent)>,
    /// The frame the builder methods add to.
    at: u64,
}

impl InputScript {
    /// An empty script, adding at frame 0.
    pub fn new() -> Self {
        InputScript::default()
    }

    /// The following events happen at frame `frame` (0 is the first frame rendered).
    pub fn at_frame(mut self, frame: u64) -> Self {
        self.at = frame;
        self
    }

    /// Adds `event` at `frame`.
    pub fn push(&mut self, frame: u64, event: ScriptEvent) {
        let at = self.events.partition_point(|(f, _)| *f <= frame);
        self.events.insert(at, (frame, event));
    }

    fn with(mut self, event: ScriptEvent) -> Self {
        let at = self.at;
        self.push(at, event);
        self
    }

    /// `key` goes down.
    pub fn press(self, key: Key) -> Self {
        self.with(ScriptEvent::Key(key, true))
    }

    /// `key` goes up.
    pub fn release(self, key: Key) -> Self {
        self.with(ScriptEvent::Key(key, false))
    }

    /// `button` goes down.
    pub fn button_down(self, button: MouseButton) -> Self {
        self.with(ScriptEvent::Button(button, true))
    }

    /// `button` goes up.
    pub fn button_up(self, button: MouseButton) -> Self {
        self.with(ScriptEvent::Button(button, false))
    }

    /// The mouse moves by (dx, dy) pixels.
    pub fn mouse_move(self, dx: f64, dy: f64) -> Self {
        self.with(ScriptEvent::MouseMove(dx, dy))
    }

    /// The cursor is put at (x, y).
    pub fn cursor(self, x: f64, y: f64) -> Self {
        self.with(ScriptEvent::Cursor(x, y))
    }

    /// The wheel turns `lines` (vertical).
    pub fn wheel(self, lines: f32) -> Self {
        self.with(ScriptEvent::Wheel(0.0, lines))
    }

    /// A click of `button` at (x, y): the cursor goes there and the button down this frame, up
    /// the next.
    pub fn click(mut self, button: MouseButton, x: f64, y: f64) -> Self {
        let at = self.at;
        self.push(at, ScriptEvent::Cursor(x, y));
        self.push(at, ScriptEvent::Button(button, true));
        self.push(at + 1, ScriptEvent::Button(button, false));
        self
    }

    /// The events, in frame order.
    pub fn events(&self) -> &[(u64, ScriptEvent)] {
        &self.events
    }

    /// The last frame with an event (`None` for an empty script).
    pub fn last_frame(&self) -> Option<u64> {
        self.events.last().map(|(f, _)| *f)
    }

    /// Feeds frame `frame`'s events into `input`.
    pub fn apply(&self, frame: u64, input: &mut Input) {
        for event in self.events_at(frame) {
            event.apply_to(input);
        }
    }

    /// Frame `frame`'s events, in order.
    pub fn events_at(&self, frame: u64) -> impl Iterator<Item = &ScriptEvent> {
        let start = self.events.partition_point(|(f, _)| *f < frame);
        self.events[start..].iter().take_while(move |(f, _)| *f == frame).map(|(_, e)| e)
    }

    /// Parses the text form (module docs); `name` names the script in errors, with the line.
    pub fn parse(name: &str, text: &str) -> Result<Self> {
        let mut script = InputScript::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or_default().trim();
            if line.is_empty() {
                continue;
            }
            let bad = |why: String| Error::InvalidArgument(format!("input script {name}:{}: {why} (in `{line}`)", i + 1));
            let words: Vec<&str> = line.split_whitespace().collect();
            let (frame, rest) = match words.as_slice() {
                ["frame", n, rest @ ..] => (n.parse::<u64>().map_err(|_| bad(format!("frame `{n}` is not a whole number")))?, rest),
                _ => return Err(bad("a line starts with `frame N`".into())),
            };
            let number = |w: &str| w.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| bad(format!("`{w}` is not a number")));
            match rest {
                ["press", k] => script.push(frame, ScriptEvent::Key(key_named(k).ok_or_else(|| bad(format!("unknown key `{k}`")))?, true)),
                ["release", k] => {
                    script.push(frame, ScriptEvent::Key(key_named(k).ok_or_else(|| bad(format!("unknown key `{k}`")))?, false))
                }
                ["mouse-move", dx, dy] => script.push(frame, ScriptEvent::MouseMove(number(dx)?, number(dy)?)),
                ["cursor", x, y] => script.push(frame, ScriptEvent::Cursor(number(x)?, number(y)?)),
                ["wheel", y] => script.push(frame, ScriptEvent::Wheel(0.0, number(y)? as f32)),
                ["wheel", x, y] => script.push(frame, ScriptEvent::Wheel(number(x)? as f32, number(y)? as f32)),
                [action @ ("button-down" | "button-up"), b] => {
                    let button = button_named(b).ok_or_else(|| bad(format!("unknown button `{b}` (left, right, middle)")))?;
                    script.push(frame, ScriptEvent::Button(button, *action == "button-down"));
                }
                ["click", b, x, y] => {
                    let button = button_named(b).ok_or_else(|| bad(format!("unknown button `{b}` (left, right, middle)")))?;
                    script = script.at_frame(frame).click(button, number(x)?, number(y)?);
                }
                _ => {
                    return Err(bad(
                        "expected press KEY, release KEY, mouse-move DX DY, cursor X Y, wheel [X] Y, button-down B, button-up B or click B X Y".into(),
                    ));
                }
            }
        }
        Ok(script)
    }

    /// Reads and parses a script file (errors name the file and line).
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        InputScript::parse(&path.display().to_string(), &text)
    }
}

fn button_named(name: &str) -> Option<MouseButton> {
    match name.to_ascii_lowercase().as_str() {
        "left" => Some(MouseButton::Left),
        "right" => Some(MouseButton::Right),
        "middle" => Some(MouseButton::Middle),
        _ => None,
    }
}

/// A key by its keyboard name or winit's `KeyCode` name (case-insensitive).
pub fn key_named(name: &str) -> Option<Key> {
    let upper = name.to_ascii_uppercase();
    let letters = [
        Key::KeyA,
        Key::KeyB,
        Key::KeyC,
        Key::KeyD,
        Key::KeyE,
        Key::KeyF,
        Key::KeyG,
        Key::KeyH,
        Key::KeyI,
        Key::KeyJ,
        Key::KeyK,
        Key::KeyL,
        Key::KeyM,
        Key::KeyN,
        Key::KeyO,
        Key::KeyP,
        Key::KeyQ,
        Key::KeyR,
        Key::KeyS,
        Key::KeyT,
        Key::KeyU,
        Key::KeyV,
        Key::KeyW,
        Key::KeyX,
        Key::KeyY,
        Key::KeyZ,
    ];
    let digits =
        [Key::Digit0, Key::Digit1, Key::Digit2, Key::Digit3, Key::Digit4, Key::Digit5, Key::Digit6, Key::Digit7, Key::Digit8, Key::Digit9];
    let f_keys = [Key::F1, Key::F2, Key::F3, Key::F4, Key::F5, Key::F6, Key::F7, Key::F8, Key::F9, Key::F10, Key::F11, Key::F12];
    let single = |s: &str| -> Option<Key> {
        let c = s.chars().next()?;
        if s.len() != 1 {
            return None;
        }
        match c {
            'A'..='Z' => Some(letters[(c as u8 - b'A') as usize]),
            '0'..='9' => Some(digits[(c as u8 - b'0') as usize]),
            _ => None,
        }
    };
    let stripped = upper.strip_prefix("KEY").or_else(|| upper.strip_prefix("DIGIT")).unwrap_or(&upper);
    if let Some(k) = single(stripped) {
        return Some(k);
    }
    if let Some(n) = upper.strip_prefix('F').and_then(|n| n.parse::<usize>().ok()).filter(|n| (1..=12).contains(n)) {
        return Some(f_keys[n - 1]);
    }
    Some(match upper.as_str() {
        "SPACE" => Key::Space,
        "ENTER" | "RETURN" => Key::Enter,
        "ESCAPE" | "ESC" => Key::Escape,
        "TAB" => Key::Tab,
        "BACKSPACE" => Key::Backspace,
        "SHIFT" | "SHIFTLEFT" | "LSHIFT" => Key::ShiftLeft,
        "SHIFTRIGHT" | "RSHIFT" => Key::ShiftRight,
        "CONTROL" | "CTRL" | "CONTROLLEFT" => Key::ControlLeft,
        "CONTROLRIGHT" => Key::ControlRight,
        "ALT" | "ALTLEFT" => Key::AltLeft,
        "ALTRIGHT" => Key::AltRight,
        "UP" | "ARROWUP" => Key::ArrowUp,
        "DOWN" | "ARROWDOWN" => Key::ArrowDown,
        "LEFT" | "ARROWLEFT" => Key::ArrowLeft,
        "RIGHT" | "ARROWRIGHT" => Key::ArrowRight,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_form_and_the_builder_agree() {
        let text =
            "# walk\nframe 10 press W\nframe 40 release KeyW\nframe 12 mouse-move 30 0\nframe 20 wheel 1\nframe 30 click left 400 300\n";
        let parsed = InputScript::parse("walk", text).unwrap();
        let built = InputScript::new()
            .at_frame(10)
            .press(Key::KeyW)
            .at_frame(12)
            .mouse_move(30.0, 0.0)
            .at_frame(20)
            .wheel(1.0)
            .at_frame(30)
            .click(MouseButton::Left, 400.0, 300.0)
            .at_frame(40)
            .release(Key::KeyW);
        assert_eq!(parsed.events(), built.events());
        assert_eq!(parsed.last_frame(), Some(40));
    }

    #[test]
    fn events_reach_the_input_at_their_frame_only() {
        let script =
            InputScript::new().at_frame(2).press(Key::Space).mouse_move(5.0, -2.0).at_frame(3).click(MouseButton::Right, 10.0, 20.0);
        let mut input = Input::default();
        for frame in 0..2 {
            script.apply(frame, &mut input);
            assert!(!input.key_down(Key::Space));
            input.end_frame();
        }
        script.apply(2, &mut input);
        assert!(input.key_pressed(Key::Space) && input.mouse_delta() == (5.0, -2.0));
        input.end_frame();
        script.apply(3, &mut input);
        assert!(input.key_down(Key::Space) && !input.key_pressed(Key::Space) && input.button_pressed(MouseButton::Right));
        assert_eq!(input.cursor(), Some((10.0, 20.0)));
        input.end_frame();
        script.apply(4, &mut input);
        assert!(input.button_released(MouseButton::Right));
    }

    #[test]
    fn bad_lines_name_the_script_the_line_and_the_problem() {
        let e = |text: &str| InputScript::parse("s.txt", text).unwrap_err().to_string();
        assert!(e("frame 1 press Flurb").contains("s.txt:1: unknown key `Flurb`"));
        assert!(e("\nframe x press W").contains("s.txt:2: frame `x` is not a whole number"));
        assert!(e("press W").contains("starts with `frame N`"));
        assert!(e("frame 3 click sideways 1 2").contains("unknown button `sideways`"));
        assert!(e("frame 3 mouse-move 1 nan").contains("`nan` is not a number"));
        assert!(e("frame 3 jump").contains("expected press KEY"));
        assert_eq!(key_named("f3"), Some(Key::F3));
        assert_eq!(key_named("Digit7"), Some(Key::Digit7));
        assert_eq!(key_named("shiftleft"), Some(Key::ShiftLeft));
    }
}
