//! The text batch on Vulkan: one alpha-blended pipeline (`text.vert` / `text.frag`, the target
//! size as a push constant), a vertex buffer per frame in flight, one draw per atlas.

use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

use super::map::TargetFormat;
use super::stream::{VertexStream, bind_screen_pipeline};
use crate::backend::batch::{TEXT_VERTEX_SIZE, TextBatch, TextDraw, TextureHandle};
use crate::backend::desc::{VertexFormat, VertexLayout};
use crate::backend::vulkan::descriptor::PooledSet;
use crate::backend::vulkan::{Device, GraphicsPipelineDesc, Owned, RawPipeline};
use crate::error::Result;
use crate::shaders::builtin;

pub(crate) struct TextRenderer {
    device: Arc<Device>,
    set_layout: vk::DescriptorSetLayout,
    pipeline: Owned<RawPipeline>,
    vertices: VertexStream,
    draws: Vec<TextDraw>,
    target: TargetFormat,
}

impl TextRenderer {
    pub fn new(device: Arc<Device>, target: TargetFormat) -> Result<Self> {
        let set_layout =
            device.create_set_layout("text.layout", &[(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT)])?;
        let pipeline = Owned::new(&device, create_pipeline(&device, set_layout, target)?);
        let vertices = VertexStream::new(&device, "text", TEXT_VERTEX_SIZE, 4096)?;
        Ok(TextRenderer { device, set_layout, pipeline, vertices, draws: Vec::new(), target })
    }

    /// Builds the pipeline again from the built-in shaders as they are now (hot reload); the
    /// old one is released once the frames using it have finished.
    pub fn rebuild(&mut self) -> Result<()> {
        self.pipeline = Owned::new(&self.device, create_pipeline(&self.device, self.set_layout, self.target)?);
        Ok(())
    }

    /// Records the frame's text (inside rendering, after the scene); returns the draw calls.
    pub fn record(&mut self, cmd: vk::CommandBuffer, slot: usize, extent: vk::Extent2D, batch: &TextBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let (handle, mapped) = self.vertices.map(slot, batch.vertex_count() as u64)?;
        let mut draws = std::mem::take(&mut self.draws);
        batch.pack(mapped, &mut draws);
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; buffers and sets outlive the frame.
        unsafe {
            bind_screen_pipeline(&self.device, cmd, &self.pipeline, extent, handle);
            for (binding, first, count) in &draws {
                let set = vk::DescriptorSet::from_raw(binding.set);
                raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline.layout, 0, &[set], &[]);
                raw.cmd_draw(cmd, *count, 1, *first, 0);
            }
        }
        let n = draws.len() as u32;
        self.draws = draws;
        Ok(n)
    }

    /// The layout of the sets [`Self::atlas_set`] makes (the UI renderer binds the same ones).
    pub fn set_layout(&self) -> vk::DescriptorSetLayout {
        self.set_layout
    }

    /// The descriptor set an atlas is drawn with.
    pub fn atlas_set(&self, name: &str, atlas: &TextureHandle) -> Result<Owned<PooledSet>> {
        let set = Owned::new(&self.device, self.device.allocate_set(self.set_layout, name)?);
        let info = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::from_raw(atlas.sampler),
            image_view: vk::ImageView::from_raw(atlas.image),
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let write = [vk::WriteDescriptorSet::default()
            .dst_set(set.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&info)];
        // SAFETY: a new, unused set.
        unsafe { self.device.raw.update_descriptor_sets(&write, &[]) };
        Ok(set)
    }
}

fn create_pipeline(device: &Device, set_layout: vk::DescriptorSetLayout, target: TargetFormat) -> Result<RawPipeline> {
    device.create_graphics_pipeline(&GraphicsPipelineDesc {
        name: "text",
        vertex_spirv: builtin("text.vert")?,
        fragment_spirv: builtin("text.frag")?,
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x2, VertexFormat::Float32x4]),
        state: crate::backend::batch::TEXT_STATE,
        push_constant_size: 8,
        set_layouts: &[set_layout],
        color_format: target.color,
        samples: target.samples,
        ..Default::default()
    })
}

impl Drop for TextRenderer {
    fn drop(&mut self) {
        // SAFETY: no set is allocated from the layout after this (see SceneRenderer's drop).
        unsafe { self.device.raw.destroy_descriptor_set_layout(self.set_layout, None) };
    }
}
