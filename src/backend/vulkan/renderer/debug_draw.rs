//! The debug-draw batch on Vulkan: one pipeline per [`DebugKind`] (`debug.vert` / `debug.frag`,
//! the view-projection matrix as a push constant), a vertex stream per frame in flight, one
//! draw per non-empty kind.

use std::sync::Arc;

use ash::vk;

use super::map::TargetFormat;
use super::stream::VertexStream;
use crate::backend::batch::{DEBUG_VERTEX_SIZE, DebugBatch, DebugDraw, DebugKind};
use crate::backend::desc::{VertexFormat, VertexLayout};
use crate::backend::vulkan::{Device, GraphicsPipelineDesc, Owned, RawPipeline};
use crate::error::Result;
use crate::shaders::builtin;

pub(crate) struct DebugRenderer {
    device: Arc<Device>,
    /// By [`DebugKind::ALL`] order.
    pipelines: Vec<Owned<RawPipeline>>,
    vertices: VertexStream,
    draws: Vec<DebugDraw>,
    target: TargetFormat,
}

impl DebugRenderer {
    pub fn new(device: Arc<Device>, target: TargetFormat) -> Result<Self> {
        let pipelines = create_pipelines(&device, target)?;
        let vertices = VertexStream::new(&device, "debug draw", DEBUG_VERTEX_SIZE, 1024)?;
        Ok(DebugRenderer { device, pipelines, vertices, draws: Vec::new(), target })
    }

    /// Builds the pipelines again from the built-in shaders as they are now (hot reload).
    pub fn rebuild(&mut self) -> Result<()> {
        self.pipelines = create_pipelines(&self.device, self.target)?;
        Ok(())
    }

    /// Records the frame's debug lines and points (inside rendering, after the scene); returns
    /// the draw calls.
    pub fn record(&mut self, cmd: vk::CommandBuffer, slot: usize, batch: &DebugBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let (handle, mapped) = self.vertices.map(slot, batch.vertex_count() as u64)?;
        let mut draws = std::mem::take(&mut self.draws);
        batch.pack(mapped, &mut draws);
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; the buffer outlives the frame.
        unsafe {
            raw.cmd_bind_vertex_buffers(cmd, 0, &[handle], &[0]);
            for &(kind, first, count) in &draws {
                let i = DebugKind::ALL.iter().position(|k| *k == kind).unwrap_or(0);
                let pipeline = &self.pipelines[i];
                raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
                raw.cmd_push_constants(
                    cmd,
                    pipeline.layout,
                    vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                    0,
                    bytemuck::bytes_of(&batch.view_projection),
                );
                raw.cmd_draw(cmd, count, 1, first, 0);
            }
        }
        let n = draws.len() as u32;
        self.draws = draws;
        Ok(n)
    }
}

fn create_pipelines(device: &Arc<Device>, target: TargetFormat) -> Result<Vec<Owned<RawPipeline>>> {
    let mut pipelines = Vec::new();
    for kind in DebugKind::ALL {
        let pipeline = device.create_graphics_pipeline(&GraphicsPipelineDesc {
            name: &format!("debug draw {kind:?}"),
            vertex_spirv: builtin("debug.vert")?,
            fragment_spirv: builtin("debug.frag")?,
            vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x3, VertexFormat::Float32, VertexFormat::Float32x4]),
            state: kind.state(),
            push_constant_size: 64,
            color_format: target.color,
            samples: target.samples,
            ..Default::default()
        })?;
        pipelines.push(Owned::new(device, pipeline));
    }
    Ok(pipelines)
}
