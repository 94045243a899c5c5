//! Rendering backends, and the boundary between them and the renderer above.
//!
//! [`Backend`] is the one interface `render::Gfx` drives. Both implementations — explicit
//! Vulkan ([`vulkan`]) and OpenGL 4.5 (`gl`, feature `opengl`) — take the same neutral
//! descriptions ([`desc`]), return the same neutral objects ([`object`]) and draw the same CPU
//! batches ([`batch`]), so a renderer feature is planned once above and is a few methods here
//! per backend. [`select`] picks one per context. Nothing here imports `render`, `app` or
//! `scene`: dependencies point down.
//!
//! # A frame through the boundary
//! `begin_frame` (wait for a frame slot, acquire and clear the target) → any number of `draw`
//! calls (user pipelines, recorded at once) → `draw_scene` (the scene batch: instanced lit
//! draws, blended ones sorted) → `draw_debug` (debug lines and points) → `draw_ui` (the UI
//! batch: egui's clipped triangles) → `draw_text` (the text batch, over everything) → `end_frame` (submit, present, read back when asked). Resources
//! made in between are usable at once.

pub mod batch;
pub mod desc;
#[cfg(feature = "opengl")]
pub mod gl;
pub mod object;
pub mod select;
pub mod shader;
pub mod validation;
pub mod vulkan;

use std::any::Any;
use std::ops::Range;
use std::sync::Arc;

pub use desc::{
    Blend, BufferUsage, Cull, GfxDesc, Msaa, PipelineDesc, PresentMode, RESTART_INDEX, RenderState, TextureOptions, Topology,
    VertexAttribute, VertexFormat, VertexLayout, Wrap,
};
pub use select::BackendKind;
pub use validation::{ValidationCounter, ValidationCounts, ValidationMode};

use crate::error::Result;
use batch::{DebugBatch, MaterialBinding, SceneBatch, TextBatch, TextureHandle, UiBatch};
use object::{GpuBinding, GpuBuffer, GpuPipeline, GpuTexture};

/// Vertex buffers one user draw may bind (Vulkan's guaranteed minimum of bindings).
pub const MAX_VERTEX_BUFFERS: usize = 16;

/// One draw with a user pipeline, as raw handles.
pub struct CustomDraw<'a> {
    /// The pipeline.
    pub pipeline: &'a GpuPipeline,
    /// Vertex buffers, by binding (at most [`MAX_VERTEX_BUFFERS`]).
    pub vertex_buffers: &'a [u64],
    /// A `u32` index buffer, for an indexed draw.
    pub index_buffer: Option<u64>,
    /// Vertices (or indices) to draw.
    pub range: Range<u32>,
    /// Push-constant bytes (at most the pipeline's `push_constant_size`).
    pub constants: &'a [u8],
}

/// What a rendering backend does for the renderer. Methods that draw take `&self`: a frame
/// may also create resources (the renderer holds the context shared while the app draws), so
/// per-frame state lives in cells inside each backend.
pub trait Backend {
    /// Which backend this is.
    fn kind(&self) -> BackendKind;

    /// Size of the target in pixels.
    fn size(&self) -> (u32, u32);

    /// The counter of this context's validation (or GL debug) messages.
    fn validation(&self) -> Arc<ValidationCounter>;

    /// Frames submitted so far.
    fn frames_submitted(&self) -> u64;

    /// A GPU-only buffer holding `bytes` (not empty).
    fn create_buffer(&self, name: &str, usage: BufferUsage, bytes: &[u8]) -> Result<GpuBuffer>;

    /// A sampled texture from `width × height` RGBA8 pixels, rows top-first (already checked:
    /// sizes 1..=16384, `rgba.len() == width × height × 4`).
    fn create_texture(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<GpuTexture>;

    /// A sampled cube map from six `size × size` RGBA8 faces back to back, in the order +X,
    /// −X, +Y, −Y, +Z, −Z, each with rows top-first (already checked, as for textures).
    fn create_cube_texture(&self, name: &str, size: u32, faces: &[u8], options: TextureOptions) -> Result<GpuTexture>;

    /// A pipeline drawing into the target (its colour and depth formats and samples), from
    /// shaders already checked against `desc` (`shader::check_pipeline`).
    fn create_pipeline(&self, desc: &PipelineDesc<'_>) -> Result<GpuPipeline>;

    /// Binds a material's uniform block and maps (`material.set` is 0 on entry) for the lit
    /// shaders' set 1.
    fn create_material_binding(&self, name: &str, material: &MaterialBinding) -> Result<GpuBinding>;

    /// Binds one texture for set 0 of the shaders that sample just one: the text shader's
    /// font atlas, the sky's cube map.
    fn create_atlas_binding(&self, name: &str, atlas: &TextureHandle) -> Result<GpuBinding>;

    /// The window's new physical size (the target follows at the next frame).
    fn resize(&mut self, width: u32, height: u32);

    /// Waits for a frame slot, acquires and clears the target and starts recording. Returns
    /// the target's size, or `None` when there is nothing to draw into (a minimized window).
    fn begin_frame(&mut self) -> Result<Option<(u32, u32)>>;

    /// Records one user-pipeline draw now.
    fn draw(&self, draw: &CustomDraw<'_>) -> Result<()>;

    /// This frame's instance stream, for the scene batch to write into as draws arrive (see
    /// [`batch::InstanceArena`]); `None` outside a frame, or where the backend has no mapped
    /// stream to offer (GL), and the batch copies its instances at `draw_scene` instead.
    fn instance_arena(&self) -> Option<batch::InstanceArena> {
        None
    }

    /// Draws the frame's scene batch (after the user draws).
    fn draw_scene(&self, batch: &mut SceneBatch) -> Result<()>;

    /// Builds the pipelines (GL: programs) the draws of `batch` need, without drawing or
    /// needing a frame; returns how many were new. The frame that then draws the same batch
    /// finds them built.
    fn warm_scene(&self, batch: &mut SceneBatch) -> Result<usize>;

    /// The scene pipelines (GL: programs) built so far: one per shader variant and render state.
    fn scene_pipeline_count(&self) -> usize;

    /// GPU time of the latest frame the device has finished and measured (`None` where it
    /// cannot measure).
    fn gpu_frame_time(&self) -> Option<std::time::Duration> {
        None
    }

    /// The same frame's GPU time per pass (`None` where not measured).
    fn gpu_pass_times(&self) -> Option<batch::GpuPassTimes> {
        None
    }

    /// Draws the frame's debug lines and points (after the scene, before the text); returns the
    /// draw calls it took.
    fn draw_debug(&self, batch: &DebugBatch) -> Result<u32>;

    /// The point sizes the device draws, in pixels (`(1, 1)` where it draws only 1-pixel
    /// points: Vulkan without `largePoints`). Sizes are clamped into it before drawing.
    fn point_size_range(&self) -> (f32, f32);

    /// Builds every pipeline made from the built-in shaders again, from them as they are now
    /// (`shaders::builtin` after a hot reload): the scene's at their next use, the text's and
    /// debug shapes' at once.
    fn rebuild_builtin_pipelines(&self) -> Result<()>;

    /// Draws the frame's UI batch (after the debug shapes, before the text), each draw clipped
    /// to its rectangle; returns the draw calls it took.
    fn draw_ui(&self, batch: &UiBatch) -> Result<u32>;

    /// Draws the frame's text batch over everything; returns the draw calls it took.
    fn draw_text(&self, batch: &TextBatch) -> Result<u32>;

    /// Ends the frame: submits, presents when windowed, and with `capture` returns the frame's
    /// pixels (RGBA8, rows top-first) once the GPU has finished it.
    fn end_frame(&mut self, capture: bool) -> Result<Option<image::RgbaImage>>;

    /// Waits until the GPU has finished every submitted frame.
    fn wait_idle(&self) -> Result<()>;

    /// The backend itself, for the raw escape hatches (`render::raw_vulkan`, `render::raw_gl`).
    fn as_any(&self) -> &dyn Any;
}
