//! GPU resources users hold: RAII handles whose `Drop` defers destruction until the GPU is done.
//! Each holds its backend's object; the backend is chosen once per `Gfx`.

use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

#[cfg(feature = "opengl")]
use crate::backend::gl;
use crate::backend::vulkan::{Device, Garbage, RawBuffer, RawPipeline};

/// A backend's buffer.
pub(crate) enum BufferGpu {
    Vulkan {
        raw: Option<RawBuffer>,
        device: Arc<Device>,
    },
    #[cfg(feature = "opengl")]
    Gl(gl::GlBuffer),
}

/// A GPU buffer (vertices, indices…). Dropping it is safe at any time: destruction waits for the
/// frames that may still use it.
pub struct Buffer {
    pub(crate) gpu: BufferGpu,
    /// Number of elements it was made from (vertices, indices).
    pub len: u32,
}

impl Buffer {
    /// The Vulkan handle (for raw recording); null on the GL backend.
    pub fn handle(&self) -> vk::Buffer {
        match &self.gpu {
            BufferGpu::Vulkan { raw, .. } => raw.as_ref().map_or(vk::Buffer::null(), |b| b.handle),
            #[cfg(feature = "opengl")]
            BufferGpu::Gl(_) => vk::Buffer::null(),
        }
    }

    /// The backend's handle as a number (a `VkBuffer`, or a GL buffer name).
    pub(crate) fn raw_handle(&self) -> u64 {
        match &self.gpu {
            BufferGpu::Vulkan { .. } => self.handle().as_raw(),
            #[cfg(feature = "opengl")]
            BufferGpu::Gl(b) => u64::from(b.name.0.get()),
        }
    }

    /// Size in bytes.
    pub fn size(&self) -> u64 {
        match &self.gpu {
            BufferGpu::Vulkan { raw, .. } => raw.as_ref().map_or(0, |b| b.size),
            #[cfg(feature = "opengl")]
            BufferGpu::Gl(b) => b.size,
        }
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let BufferGpu::Vulkan { raw, device } = &mut self.gpu
            && let Some(raw) = raw.take()
        {
            device.defer_destroy(Garbage::Buffer(raw));
        }
    }
}

/// A backend's pipeline.
pub(crate) enum PipelineGpu {
    Vulkan {
        raw: Option<RawPipeline>,
        device: Arc<Device>,
    },
    #[cfg(feature = "opengl")]
    Gl(gl::GlPipeline),
}

/// A graphics pipeline made for the target it will draw into.
pub struct Pipeline {
    pub(crate) gpu: PipelineGpu,
}

impl Pipeline {
    fn vulkan(&self) -> Option<&RawPipeline> {
        match &self.gpu {
            PipelineGpu::Vulkan { raw, .. } => raw.as_ref(),
            #[cfg(feature = "opengl")]
            PipelineGpu::Gl(_) => None,
        }
    }

    /// The Vulkan pipeline handle (null on the GL backend).
    pub fn handle(&self) -> vk::Pipeline {
        self.vulkan().map_or(vk::Pipeline::null(), |p| p.handle)
    }

    /// The Vulkan pipeline layout (push constants, descriptor sets); null on the GL backend.
    pub fn layout(&self) -> vk::PipelineLayout {
        self.vulkan().map_or(vk::PipelineLayout::null(), |p| p.layout)
    }

    /// Bytes of push constants the layout declares.
    pub fn push_constant_size(&self) -> u32 {
        match &self.gpu {
            PipelineGpu::Vulkan { raw, .. } => raw.as_ref().map_or(0, |p| p.push_constant_size),
            #[cfg(feature = "opengl")]
            PipelineGpu::Gl(p) => p.push_constant_size,
        }
    }

    /// Its debug name.
    pub fn name(&self) -> &str {
        match &self.gpu {
            PipelineGpu::Vulkan { raw, .. } => raw.as_ref().map_or("", |p| p.name.as_str()),
            #[cfg(feature = "opengl")]
            PipelineGpu::Gl(p) => &p.name,
        }
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        if let PipelineGpu::Vulkan { raw, device } = &mut self.gpu
            && let Some(raw) = raw.take()
        {
            device.defer_destroy(Garbage::Pipeline(raw));
        }
    }
}
