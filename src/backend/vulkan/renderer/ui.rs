//! The UI batch on Vulkan: one premultiplied-alpha pipeline (`ui.vert` / `ui.frag`, the target
//! size as a push constant) sharing the text renderer's one-texture set layout, a vertex stream
//! per frame in flight, and a scissor per draw.

use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

use super::map::TargetFormat;
use super::stream::{VertexStream, bind_screen_pipeline};
use crate::backend::batch::{UI_STATE, UI_VERTEX_SIZE, UiBatch};
use crate::backend::desc::{VertexFormat, VertexLayout};
use crate::backend::vulkan::{Device, GraphicsPipelineDesc, Owned, RawPipeline};
use crate::error::Result;
use crate::shaders::builtin;

pub(crate) struct UiRenderer {
    device: Arc<Device>,
    /// The text renderer's layout (one combined image sampler): UI textures are bound with the
    /// same sets as font atlases (`create_atlas_binding`).
    set_layout: vk::DescriptorSetLayout,
    pipeline: Owned<RawPipeline>,
    vertices: VertexStream,
    target: TargetFormat,
}

impl UiRenderer {
    pub fn new(device: Arc<Device>, set_layout: vk::DescriptorSetLayout, target: TargetFormat) -> Result<Self> {
        let pipeline = Owned::new(&device, create_pipeline(&device, set_layout, target)?);
        let vertices = VertexStream::new(&device, "ui", UI_VERTEX_SIZE, 4096)?;
        Ok(UiRenderer { device, set_layout, pipeline, vertices, target })
    }

    /// Builds the pipeline again from the built-in shaders as they are now (hot reload).
    pub fn rebuild(&mut self) -> Result<()> {
        self.pipeline = Owned::new(&self.device, create_pipeline(&self.device, self.set_layout, self.target)?);
        Ok(())
    }

    /// Records the frame's UI (inside rendering, after the debug shapes); returns the draw calls.
    /// The scissor is the whole target again afterwards.
    pub fn record(&mut self, cmd: vk::CommandBuffer, slot: usize, extent: vk::Extent2D, batch: &UiBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let (handle, mapped) = self.vertices.map(slot, batch.vertices.len() as u64)?;
        batch.pack(mapped);
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; buffers and sets outlive the frame.
        unsafe {
            bind_screen_pipeline(&self.device, cmd, &self.pipeline, extent, handle);
            for draw in &batch.draws {
                let [x, y, w, h] = draw.clip;
                // Clips are inside the target already (`clip_to_target`); the target may have
                // shrunk since they were made (a resize), so they are clamped again.
                let x = x.min(extent.width);
                let y = y.min(extent.height);
                let scissor = vk::Rect2D {
                    offset: vk::Offset2D { x: x as i32, y: y as i32 },
                    extent: vk::Extent2D { width: w.min(extent.width - x), height: h.min(extent.height - y) },
                };
                if scissor.extent.width == 0 || scissor.extent.height == 0 {
                    continue;
                }
                raw.cmd_set_scissor(cmd, 0, &[scissor]);
                let set = vk::DescriptorSet::from_raw(draw.texture.set);
                raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline.layout, 0, &[set], &[]);
                raw.cmd_draw(cmd, draw.count, 1, draw.first, 0);
            }
            raw.cmd_set_scissor(cmd, 0, &[vk::Rect2D { offset: vk::Offset2D::default(), extent }]);
        }
        Ok(batch.draws.len() as u32)
    }
}

fn create_pipeline(device: &Device, set_layout: vk::DescriptorSetLayout, target: TargetFormat) -> Result<RawPipeline> {
    device.create_graphics_pipeline(&GraphicsPipelineDesc {
        name: "ui",
        vertex_spirv: builtin("ui.vert")?,
        fragment_spirv: builtin("ui.frag")?,
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x2, VertexFormat::Float32x4]),
        state: UI_STATE,
        push_constant_size: 8,
        set_layouts: &[set_layout],
        color_format: target.color,
        samples: target.samples,
        ..Default::default()
    })
}
