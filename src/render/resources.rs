//! GPU resources users hold: RAII handles whose `Drop` defers destruction until the GPU is done.

use std::sync::Arc;

use ash::vk;

use crate::backend::vulkan::{Device, Garbage, RawBuffer, RawPipeline};

/// A GPU buffer (vertices, indices…). Dropping it is safe at any time: destruction waits for the
/// frames that may still use it.
pub struct Buffer {
    pub(crate) raw: Option<RawBuffer>,
    pub(crate) device: Arc<Device>,
    /// Number of elements it was made from (vertices, indices).
    pub len: u32,
}

impl Buffer {
    /// The Vulkan handle (for raw recording).
    pub fn handle(&self) -> vk::Buffer {
        self.raw.as_ref().map_or(vk::Buffer::null(), |b| b.handle)
    }

    /// Size in bytes.
    pub fn size(&self) -> u64 {
        self.raw.as_ref().map_or(0, |b| b.size)
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(raw) = self.raw.take() {
            self.device.defer_destroy(Garbage::Buffer(raw));
        }
    }
}

/// A graphics pipeline made for the target it will draw into.
pub struct Pipeline {
    pub(crate) raw: Option<RawPipeline>,
    pub(crate) device: Arc<Device>,
}

impl Pipeline {
    /// The Vulkan pipeline handle.
    pub fn handle(&self) -> vk::Pipeline {
        self.raw.as_ref().map_or(vk::Pipeline::null(), |p| p.handle)
    }

    /// The pipeline layout (push constants, descriptor sets).
    pub fn layout(&self) -> vk::PipelineLayout {
        self.raw.as_ref().map_or(vk::PipelineLayout::null(), |p| p.layout)
    }

    /// Bytes of push constants the layout declares.
    pub fn push_constant_size(&self) -> u32 {
        self.raw.as_ref().map_or(0, |p| p.push_constant_size)
    }

    /// Its debug name.
    pub fn name(&self) -> &str {
        self.raw.as_ref().map_or("", |p| p.name.as_str())
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        if let Some(raw) = self.raw.take() {
            self.device.defer_destroy(Garbage::Pipeline(raw));
        }
    }
}
