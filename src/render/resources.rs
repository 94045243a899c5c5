//! GPU buffers and pipelines users hold: neutral handles around their backend's object.
//! Dropping one is safe at any time: the backend releases the object once the frames that
//! may still use it have finished.

use crate::backend::object::{GpuBuffer, GpuPipeline};

/// A GPU buffer (vertices, indices…).
pub struct Buffer {
    pub(crate) gpu: GpuBuffer,
    /// Number of elements it was made from (vertices, indices).
    pub len: u32,
    pub(crate) created_at: &'static std::panic::Location<'static>,
}

impl Buffer {
    /// Size in bytes.
    pub fn size(&self) -> u64 {
        self.gpu.size
    }

    /// Where the program created it (the file and line of the `Gfx::create_*` call).
    pub fn created_at(&self) -> &'static std::panic::Location<'static> {
        self.created_at
    }

    /// The backend's handle as a number (a `VkBuffer`, or a GL buffer name).
    pub(crate) fn raw_handle(&self) -> u64 {
        self.gpu.handle
    }
}

/// A graphics pipeline made for the target it will draw into.
pub struct Pipeline {
    pub(crate) gpu: GpuPipeline,
}

impl Pipeline {
    /// Bytes of push constants the layout declares.
    pub fn push_constant_size(&self) -> u32 {
        self.gpu.push_constant_size
    }

    /// Its debug name.
    pub fn name(&self) -> &str {
        &self.gpu.name
    }
}
