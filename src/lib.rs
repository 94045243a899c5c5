//! # lucerna
//!
//! A small 3D engine on raw Vulkan: open a window (or a headless target), get `tick` and
//! `render` callbacks, draw. The same app renders headless to PNG on a machine without a GPU
//! (Mesa lavapipe), deterministically, which is how its reference-image tests run.
//!
//! ```no_run
//! use lucerna::prelude::*;
//!
//! struct Hello;
//!
//! impl App for Hello {
//!     fn render(&mut self, _frame: &mut Frame<'_>) -> lucerna::Result<()> {
//!         Ok(()) // the target is cleared to `Settings::clear_color`
//!     }
//! }
//!
//! fn main() -> std::process::ExitCode {
//!     let settings = Settings { title: "hello".into(), clear_color: [0.1, 0.2, 0.3, 1.0], ..Default::default() };
//!     lucerna::run_main(settings, |_gfx| Ok(Hello))
//! }
//! ```
//!
//! Layers (each uses only the one below): [`app`] (loop, input, settings) → [`render`] (GPU
//! resources, the graphics context, draw recording) → [`backend::vulkan`] (explicit Vulkan), or
//! `backend::gl` (OpenGL 4.5, feature `opengl`) as [`backend::select`] decides.
//! [`testing`] renders scenes headless and compares them with reference images.
#![warn(missing_docs)]

pub mod app;
pub mod asset;
pub mod backend;
pub mod error;
pub mod procedural;
pub mod render;
pub mod scene;
pub mod testing;

pub use app::{App, Context, Frame, Input, Key, MouseButton, Settings, run, run_headless, run_main};
pub use backend::vulkan::{GraphicsPipelineDesc, PresentMode, ValidationMode, VertexLayout, vk};
pub use error::{Error, Result};
/// The GL bindings the GL backend uses (for `Gfx::gl`, the raw GL escape hatch).
#[cfg(feature = "opengl")]
pub use glow;
pub use render::{Buffer, Gfx, Msaa, Pipeline};
pub use {ash, bytemuck, glam, image, log, winit};

/// The names most programs need: `use lucerna::prelude::*;`.
pub mod prelude {
    pub use crate::app::{App, Context, Frame, Input, Key, MouseButton, Settings};
    pub use crate::backend::vulkan::{GraphicsPipelineDesc, PresentMode, VertexLayout, vk};
    pub use crate::render::{Buffer, Gfx, Msaa, Pipeline};
    pub use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
}
