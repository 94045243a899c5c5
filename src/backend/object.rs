//! The backend objects behind user handles (`render::Buffer`, `Texture`, `Pipeline`, a
//! material's or font's binding): the raw handles the batches copy, and the backend's own RAII
//! object, type-erased. Dropping a handle drops that object, which releases what it owns the
//! backend's way: Vulkan defers destruction until the frames that may use it have finished;
//! GL queues the names for deletion on the GL thread.

use std::any::Any;

use super::batch::TextureHandle;

/// A backend's owning object, behind the neutral handle that keeps it alive.
pub type Keepalive = Box<dyn Any + Send + Sync>;

/// A buffer.
pub struct GpuBuffer {
    /// `VkBuffer`, or the GL buffer name.
    pub handle: u64,
    /// Size in bytes.
    pub size: u64,
    /// Owns the buffer.
    pub object: Keepalive,
}

/// A sampled texture.
pub struct GpuTexture {
    /// What a draw binds.
    pub handle: TextureHandle,
    /// Size in pixels.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Mip levels.
    pub mip_levels: u32,
    /// Owns the image and sampler.
    pub object: Keepalive,
}

/// A graphics pipeline. Backends find their own pipeline in `object` (a downcast: a pipeline
/// of another backend is an error, not a crash).
pub struct GpuPipeline {
    /// Debug name.
    pub name: String,
    /// Bytes of push constants its layout takes.
    pub push_constant_size: u32,
    /// The backend's pipeline.
    pub object: Keepalive,
}

/// What binds a material's or a font's resources together: Vulkan's descriptor set (`handle`,
/// owned by `object`); nothing on GL (handle 0, no object).
#[derive(Default)]
pub struct GpuBinding {
    /// The descriptor set, or 0.
    pub handle: u64,
    /// Owns it, when there is one.
    pub object: Option<Keepalive>,
}
