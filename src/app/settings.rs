//! `Settings`: everything `lucerna::run` is configured with.

use std::path::PathBuf;

use crate::backend::{BackendKind, GfxDesc, Msaa, PresentMode, ValidationMode};
use crate::input::{InputScript, Key};

/// How to run an app. Start from `Settings { title: "…".into(), ..Default::default() }`.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Window title (and the instance's application name).
    pub title: String,
    /// Window width in logical pixels (scaled by the window's scale factor), or the headless
    /// target's width in pixels.
    pub width: u32,
    /// Window height, see `width`.
    pub height: u32,
    /// Hide and capture the cursor (mouse look): `Confined` grab plus raw motion.
    pub hide_cursor: bool,
    /// Render offscreen with a virtual clock; no window or event loop is created.
    /// `LUCERNA_HEADLESS=1` forces it.
    pub headless: bool,
    /// Headless: frames to render (frame k at virtual time k/60 s); the last one is written to `out`.
    pub frames: u32,
    /// Windowed: close after this many frames (`--frames N` given to a windowed run; `None`:
    /// run until closed). Lets scripts and tests run a windowed app to completion.
    pub window_frames: Option<u32>,
    /// Headless: where the last frame is written as PNG (`None`: nowhere).
    pub out: Option<PathBuf>,
    /// Clear colour, sRGB, alpha.
    pub clear_color: [f32; 4],
    /// Multisampling (1× or 4×).
    pub msaa: Msaa,
    /// Presentation (windowed).
    pub present_mode: PresentMode,
    /// Fixed-step `tick` rate in Hz (the thesis engine used 100).
    pub tick_rate: f64,
    /// The key that closes the window (default Escape; `None` disables it).
    pub quit_key: Option<Key>,
    /// The key that toggles debug mode: wireframe and the overlay (default F3).
    pub debug_key: Option<Key>,
    /// The key that writes a screenshot (default F12).
    pub screenshot_key: Option<Key>,
    /// The debug overlay (FPS, frame time, `debug_text` lines): `None` shows it in a window and
    /// hides it headless (so reference images stay stable); `--overlay` turns it on headless,
    /// with virtual-clock figures.
    pub overlay: Option<bool>,
    /// Validation policy (default: `LUCERNA_VALIDATION`, else on in debug builds).
    pub validation: ValidationMode,
    /// The backend: `None` picks Vulkan, then OpenGL (with the `opengl` feature) when Vulkan
    /// cannot start. `LUCERNA_BACKEND=vulkan|gl` overrides this.
    pub backend: Option<BackendKind>,
    /// Input played into the run, frame by frame (`--input FILE`): keys, mouse, wheel and
    /// clicks at given frames, before each frame's ticks. In a window it adds to the real input.
    pub input: Option<InputScript>,
    /// Measure each frame's GPU time into the frame statistics (`FrameStats::gpu_time`; off by
    /// default: see `GfxDesc::gpu_timing` for its cost on lavapipe).
    pub gpu_timing: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            title: "lucerna".into(),
            width: 800,
            height: 600,
            hide_cursor: false,
            headless: false,
            frames: 1,
            window_frames: None,
            out: None,
            clear_color: [0.0, 0.0, 0.0, 1.0],
            msaa: Msaa::X1,
            present_mode: PresentMode::Vsync,
            tick_rate: 100.0,
            quit_key: Some(Key::Escape),
            debug_key: Some(Key::F3),
            screenshot_key: Some(Key::F12),
            overlay: None,
            validation: ValidationMode::Auto,
            backend: None,
            input: None,
            gpu_timing: false,
        }
    }
}

impl Settings {
    /// True when this run is headless (`headless`, or `LUCERNA_HEADLESS=1`).
    pub fn is_headless(&self) -> bool {
        self.headless || std::env::var("LUCERNA_HEADLESS").is_ok_and(|v| v == "1" || v == "true")
    }

    pub(crate) fn gfx_desc(&self, width: u32, height: u32) -> GfxDesc {
        GfxDesc {
            name: self.title.clone(),
            width,
            height,
            msaa: self.msaa,
            clear_color: self.clear_color,
            present_mode: self.present_mode,
            validation: self.validation,
            backend: self.backend,
            gpu_timing: self.gpu_timing,
        }
    }
}
