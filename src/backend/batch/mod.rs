//! The CPU batches of one frame, below the boundary: `render` fills them while the app draws,
//! each backend consumes them when the frame's pass finishes. Grouping, back-to-front sorting,
//! and instance and text-vertex packing are written here once.
//!
//! Batches hold plain copies of backend handles (numbers), never borrows: the resources they
//! name outlive the frame through the backends' deferred destruction.

pub mod arena;
pub mod debug_draw;
pub mod scene;
pub mod shadow;
pub mod stats;
pub mod text;
pub mod ui;

pub use arena::InstanceArena;
pub use debug_draw::{DEBUG_VERTEX_SIZE, DebugBatch, DebugDraw, DebugKind, DebugVertex};
pub use scene::{
    ABSENT_COLOR, ABSENT_NORMAL, ABSENT_UV, ATTRIBUTE_SIZES, ATTRIBUTE_STREAMS, DrawHeader, FRAME_UNIFORMS_SIZE, FrameUniforms, GpuFog,
    GpuLight, GpuSky, INSTANCE_SIZE, Instance, LIGHT_SIZE, LightLayout, MAX_FIXED_LIGHTS, MAX_UNIFORM_LIGHTS, PipelineKey, PreparedDraw,
    SKY_STATE, SceneBatch, SceneSpecialization, TANGENT_LOCATION, scene_specialization,
};
pub use shadow::{
    CASCADE_SLOTS, GpuShadowView, INSET_STATE, MAX_SHADOW_VIEWS, MAX_SHADOWED_LIGHTS, SHADOW_STATE, SHADOW_VIEWS_SIZE, ShadowInset,
    ShadowSignature, ShadowView,
};
pub use stats::{FrameStats, GPU_MARKS, GpuMark, GpuPassTimes};
pub use text::{TEXT_STATE, TEXT_VERTEX_SIZE, TextBatch, TextDraw, TextVertex};
pub use ui::{ClipRect, UI_STATE, UI_VERTEX_SIZE, UiBatch, UiDraw, UiVertex};

/// A sampled texture as raw handles: Vulkan's image view and sampler, or GL's texture and
/// sampler names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct TextureHandle {
    /// `VkImageView`, or the GL texture name.
    pub image: u64,
    /// `VkSampler`, or the GL sampler name.
    pub sampler: u64,
}

/// Maps a material binds.
pub const MATERIAL_MAPS: usize = 5;

/// What a material binds: its uniform block and its maps, and the backend's object that binds
/// them together (Vulkan's descriptor set; 0 on GL, which binds each one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MaterialBinding {
    /// The descriptor set (Vulkan), or 0.
    pub set: u64,
    /// The uniform buffer.
    pub uniforms: u64,
    /// Diffuse, specular, normal, emissive and occlusion map (a white texture where the
    /// material has none): set 1, bindings 1–5 of `shaders/include/lit_frag.glsl`.
    pub maps: [TextureHandle; MATERIAL_MAPS],
}

/// What a font atlas or a sky's cube map binds: the texture, and the backend's object binding
/// it (Vulkan's descriptor set; 0 on GL).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct TextureBinding {
    /// The descriptor set (Vulkan), or 0.
    pub set: u64,
    /// The texture.
    pub texture: TextureHandle,
}
