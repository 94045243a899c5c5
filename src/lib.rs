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
//! Layers, each using only the ones below: [`app`] (loop, settings, arguments) → [`input`] →
//! [`scene`] (cameras, transforms, models, entities) → [`asset`] and [`procedural`] (CPU data)
//! → [`render`] (the backend-neutral renderer: `Gfx`, handles, the frame plan) →
//! [`backend`] (the boundary, the CPU batches, and the Vulkan and — feature `opengl` — GL
//! implementations, chosen by [`backend::select`]). [`testing`] renders scenes headless and
//! compares them with reference images.
#![warn(missing_docs)]

pub mod app;
pub mod asset;
pub mod backend;
pub mod color;
pub mod error;
pub mod input;
#[cfg(feature = "physics")]
pub mod physics;
pub mod procedural;
pub mod render;
pub mod scene;
pub mod shaders;
pub mod testing;
#[cfg(feature = "ui")]
pub mod ui;

pub use app::{App, Context, Frame, Settings, run, run_headless, run_main, run_main_with};
pub use backend::{
    BackendKind, Blend, Cull, Msaa, PipelineDesc, PresentMode, Topology, ValidationMode, VertexAttribute, VertexFormat, VertexLayout,
};
pub use error::{Error, Result};
/// The GL bindings the GL backend uses (for `Gfx::gl`, the raw GL escape hatch).
#[cfg(feature = "opengl")]
pub use glow;
pub use input::{Input, Key, MouseButton};
pub use render::{Buffer, Gfx, Pipeline};
pub use {ash, bytemuck, glam, image, log, winit};

/// The names most programs need: `use lucerna::prelude::*;`.
pub mod prelude {
    pub use crate::app::{App, Context, Frame, Settings};
    pub use crate::backend::{Blend, Cull, Msaa, PipelineDesc, PresentMode, Topology, VertexFormat, VertexLayout};
    pub use crate::input::{Input, InputScript, Key, MouseButton};
    pub use crate::render::{
        AlphaMode, Bounds, Buffer, Fog, Gfx, Light, Material, MaterialDesc, Mesh, MeshData, MetallicRoughness, Pass, Pipeline,
        ShadowFilter, ShadowSettings, Sky, Texture, TextureOptions, Tonemap,
    };
    pub use crate::scene::{Camera, Entity, FpsCamera, GltfScene, LocalTransform, Model, NodeId, OrbitCamera, SceneGraph, Transform};
    pub use glam::{EulerRot, Mat4, Quat, Vec2, Vec3, Vec4};
}
