//! The raw-Vulkan escape hatch: the one module of the renderer that names Vulkan. From inside
//! a frame, [`Pass::raw`] gives the device, the recording command buffer and the target, and
//! turns lucerna's handles into Vulkan ones; `Gfx::device` gives the device outside frames.
//! Everything is `None` on the GL backend.

use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

use super::gfx::Gfx;
use super::pass::Pass;
use super::resources::{Buffer, Pipeline};
use crate::backend::vulkan::{Device, FrameTarget, Owned, RawPipeline, VulkanGfx};

/// Raw access to the frame being recorded, for users who record Vulkan commands themselves.
/// Rendering is active (dynamic rendering, viewport flipped to +Y up, scissor full).
pub struct RawFrame<'a> {
    /// The backend device (`device.raw` is the `ash::Device`).
    pub device: &'a Device,
    /// The command buffer, recording.
    pub command_buffer: vk::CommandBuffer,
    /// The colour image frames end up in, its view, format and size.
    pub target: &'a FrameTarget,
    /// Samples per pixel of the attachments (pipelines must match).
    pub samples: vk::SampleCountFlags,
}

impl RawFrame<'_> {
    /// The `VkBuffer` of a lucerna buffer.
    pub fn buffer(&self, buffer: &Buffer) -> vk::Buffer {
        vk::Buffer::from_raw(buffer.raw_handle())
    }

    /// The `VkPipeline` and its layout of a lucerna pipeline (`None` for one of another backend).
    pub fn pipeline(&self, pipeline: &Pipeline) -> Option<(vk::Pipeline, vk::PipelineLayout)> {
        pipeline.gpu.object.downcast_ref::<Owned<RawPipeline>>().map(|p| (p.handle, p.layout))
    }
}

fn vulkan(gfx: &Gfx) -> Option<&VulkanGfx> {
    gfx.backend.as_any().downcast_ref::<VulkanGfx>()
}

impl Gfx {
    /// The Vulkan device (escape hatch to raw Vulkan); `None` on the GL backend.
    pub fn device(&self) -> Option<&Arc<Device>> {
        vulkan(self).map(VulkanGfx::device)
    }
}

impl Pass<'_> {
    /// Raw Vulkan access to this frame (the escape hatch); `None` on the GL backend. Bind what
    /// you need: afterwards lucerna assumes nothing about the bound state and rebinds on its next draw.
    pub fn raw(&mut self) -> Option<RawFrame<'_>> {
        let v = vulkan(self.gfx)?;
        let (command_buffer, target) = v.recording()?;
        Some(RawFrame { device: v.device(), command_buffer, target, samples: v.samples() })
    }
}
