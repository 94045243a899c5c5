//! Host-visible vertex buffers rewritten every frame (text quads, debug lines): one per frame in
//! flight, grown to the next power of two when a frame needs more.

use std::sync::Arc;

use ash::vk;

use crate::backend::vulkan::{BufferDesc, Device, FRAMES_IN_FLIGHT, MemoryIntent, Owned, RawBuffer, RawPipeline};
use crate::error::{Error, Result};

pub(crate) struct VertexStream {
    device: Arc<Device>,
    name: &'static str,
    vertex_size: u64,
    /// (buffer, capacity in vertices) per frame in flight.
    buffers: Vec<(Owned<RawBuffer>, u64)>,
}

impl VertexStream {
    /// Buffers of `initial` vertices of `vertex_size` bytes, named `"{name}.frame {slot}.vertices"`.
    pub fn new(device: &Arc<Device>, name: &'static str, vertex_size: u64, initial: u64) -> Result<Self> {
        let mut buffers = Vec::new();
        for slot in 0..FRAMES_IN_FLIGHT {
            buffers.push((Owned::new(device, create(device, name, slot, initial * vertex_size)?), initial));
        }
        Ok(VertexStream { device: device.clone(), name, vertex_size, buffers })
    }

    /// The buffer of frame `slot`, holding at least `vertices`, and its mapped bytes.
    pub fn map(&mut self, slot: usize, vertices: u64) -> Result<(vk::Buffer, &mut [u8])> {
        if vertices > self.buffers[slot].1 {
            let capacity = vertices.next_power_of_two();
            let buffer = create(&self.device, self.name, slot, capacity * self.vertex_size)?;
            // The old buffer is deferred: the frame before may still read it.
            self.buffers[slot] = (Owned::new(&self.device, buffer), capacity);
        }
        let buffer = &mut self.buffers[slot].0;
        let (handle, name) = (buffer.handle, buffer.name.clone());
        let mapped = buffer.mapped_mut().ok_or_else(|| Error::InvalidArgument(format!("{name}: not host-visible")))?;
        Ok((handle, mapped))
    }
}

/// Binds a screen-space pipeline (text, UI), pushes the target size as its push constant and
/// binds `vertices` at binding 0: what both batches do before their draws.
///
/// # Safety
/// `cmd` is recording inside rendering; the pipeline and buffer outlive the frame.
pub(crate) unsafe fn bind_screen_pipeline(
    device: &Device,
    cmd: vk::CommandBuffer,
    pipeline: &RawPipeline,
    extent: vk::Extent2D,
    vertices: vk::Buffer,
) {
    let raw = &device.raw;
    let viewport = [extent.width as f32, extent.height as f32];
    // SAFETY: the caller guarantees a recording command buffer and live objects.
    unsafe {
        raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
        raw.cmd_push_constants(
            cmd,
            pipeline.layout,
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            0,
            bytemuck::cast_slice(&viewport),
        );
        raw.cmd_bind_vertex_buffers(cmd, 0, &[vertices], &[0]);
    }
}

fn create(device: &Device, name: &str, slot: usize, size: u64) -> Result<RawBuffer> {
    device.create_buffer(&BufferDesc {
        name: &format!("{name}.frame {slot}.vertices"),
        size,
        usage: vk::BufferUsageFlags::VERTEX_BUFFER,
        intent: MemoryIntent::Upload,
    })
}
