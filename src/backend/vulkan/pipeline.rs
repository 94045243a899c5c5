//! Graphics pipelines for dynamic rendering, checked against their shaders' reflection.

use ash::vk;

use super::device::Device;
use crate::backend::desc::{Blend, Cull, RenderState, Topology, VertexFormat, VertexLayout};
use crate::error::{Error, Result, VkResultExt};

/// The Vulkan format of a vertex attribute.
pub fn vertex_format(format: VertexFormat) -> vk::Format {
    match format {
        VertexFormat::Float32 => vk::Format::R32_SFLOAT,
        VertexFormat::Float32x2 => vk::Format::R32G32_SFLOAT,
        VertexFormat::Float32x3 => vk::Format::R32G32B32_SFLOAT,
        VertexFormat::Float32x4 => vk::Format::R32G32B32A32_SFLOAT,
        VertexFormat::Unorm8x4 => vk::Format::R8G8B8A8_UNORM,
        VertexFormat::Uint32 => vk::Format::R32_UINT,
        VertexFormat::Uint32x2 => vk::Format::R32G32_UINT,
        VertexFormat::Uint32x4 => vk::Format::R32G32B32A32_UINT,
    }
}

/// How to make a graphics pipeline in Vulkan terms: shaders, vertex input and lucerna's
/// neutral render state (mapped to Vulkan here, the one place), plus what only Vulkan has —
/// descriptor set layouts and the attachments' formats and samples. The renderer fills it from
/// a `PipelineDesc`; raw-Vulkan users fill it themselves.
#[derive(Debug, Clone)]
pub struct GraphicsPipelineDesc<'a> {
    /// Debug name ("triangle").
    pub name: &'a str,
    /// Vertex shader SPIR-V, entry point `main`.
    pub vertex_spirv: &'a [u8],
    /// Fragment shader SPIR-V, entry point `main`.
    pub fragment_spirv: &'a [u8],
    /// Vertex input.
    pub vertex_layout: VertexLayout,
    /// Topology (strips restart at `RESTART_INDEX`), culling, wireframe (filled on devices
    /// without `fillModeNonSolid`), depth test and write, blending.
    pub state: RenderState,
    /// Bytes of push constants the host pushes (vertex + fragment stages).
    pub push_constant_size: u32,
    /// Specialization constants of both stages, `(constant_id, value)` (a `bool` is 0 or 1;
    /// ids a stage does not declare are ignored).
    pub specialization: &'a [(u32, u32)],
    /// Descriptor set layouts, by set index.
    pub set_layouts: &'a [vk::DescriptorSetLayout],
    /// Colour attachment format; `UNDEFINED`: none (a depth-only pipeline).
    pub color_format: vk::Format,
    /// The depth bias is set per draw (`vkCmdSetDepthBias`, shadow views).
    pub dynamic_depth_bias: bool,
    /// Depth attachment format, or `UNDEFINED` for none.
    pub depth_format: vk::Format,
    /// Samples per pixel of the attachments.
    pub samples: vk::SampleCountFlags,
}

impl Default for GraphicsPipelineDesc<'_> {
    fn default() -> Self {
        GraphicsPipelineDesc {
            name: "pipeline",
            vertex_spirv: &[],
            fragment_spirv: &[],
            vertex_layout: VertexLayout::default(),
            state: RenderState::default(),
            push_constant_size: 0,
            specialization: &[],
            set_layouts: &[],
            color_format: super::image::COLOR_FORMAT,
            depth_format: super::image::DEPTH_FORMAT,
            dynamic_depth_bias: false,
            samples: vk::SampleCountFlags::TYPE_1,
        }
    }
}

/// The topology, and whether indexed draws restart at `RESTART_INDEX` (strips do).
pub fn topology(t: Topology) -> (vk::PrimitiveTopology, bool) {
    match t {
        Topology::Triangles => (vk::PrimitiveTopology::TRIANGLE_LIST, false),
        Topology::TriangleStrip => (vk::PrimitiveTopology::TRIANGLE_STRIP, true),
        Topology::Lines => (vk::PrimitiveTopology::LINE_LIST, false),
        Topology::LineStrip => (vk::PrimitiveTopology::LINE_STRIP, true),
        Topology::Points => (vk::PrimitiveTopology::POINT_LIST, false),
    }
}

/// Culled faces.
pub fn cull(c: Cull) -> vk::CullModeFlags {
    match c {
        Cull::None => vk::CullModeFlags::NONE,
        Cull::Back => vk::CullModeFlags::BACK,
        Cull::Front => vk::CullModeFlags::FRONT,
    }
}

/// A pipeline and its layout.
pub struct RawPipeline {
    /// The pipeline.
    pub handle: vk::Pipeline,
    /// Its layout (push constants, set layouts).
    pub layout: vk::PipelineLayout,
    /// Push-constant bytes the layout declares.
    pub push_constant_size: u32,
    /// Debug name.
    pub name: String,
}

impl Device {
    /// Creates a graphics pipeline for dynamic rendering, with dynamic viewport and scissor.
    pub fn create_graphics_pipeline(&self, desc: &GraphicsPipelineDesc<'_>) -> Result<RawPipeline> {
        crate::backend::shader::check_shaders(
            desc.name,
            desc.vertex_spirv,
            desc.fragment_spirv,
            &desc.vertex_layout,
            desc.push_constant_size,
        )?;
        let max_push = self.properties.limits.max_push_constants_size;
        if desc.push_constant_size > max_push {
            return Err(Error::InvalidArgument(format!(
                "pipeline {}: {} bytes of push constants exceed the device's {max_push}",
                desc.name, desc.push_constant_size
            )));
        }
        let vs = self.create_shader_module(&format!("{}.vert", desc.name), desc.vertex_spirv)?;
        let fs = match self.create_shader_module(&format!("{}.frag", desc.name), desc.fragment_spirv) {
            Ok(m) => m,
            Err(e) => {
                unsafe { self.raw.destroy_shader_module(vs, None) };
                return Err(e);
            }
        };
        let result = self.build_pipeline(desc, vs, fs);
        // SAFETY: modules may be destroyed once the pipeline exists (or failed).
        unsafe {
            self.raw.destroy_shader_module(vs, None);
            self.raw.destroy_shader_module(fs, None);
        }
        result
    }

    fn build_pipeline(&self, desc: &GraphicsPipelineDesc<'_>, vs: vk::ShaderModule, fs: vk::ShaderModule) -> Result<RawPipeline> {
        let ranges = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: desc.push_constant_size,
        }];
        let mut layout_info = vk::PipelineLayoutCreateInfo::default().set_layouts(desc.set_layouts);
        if desc.push_constant_size > 0 {
            layout_info = layout_info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid create info.
        let layout = unsafe { self.raw.create_pipeline_layout(&layout_info, None) }.vk("vkCreatePipelineLayout", desc.name)?;
        self.set_name(layout, &format!("{}.layout", desc.name));

        let entries: Vec<vk::SpecializationMapEntry> = (0..desc.specialization.len() as u32)
            .map(|i| vk::SpecializationMapEntry { constant_id: desc.specialization[i as usize].0, offset: i * 4, size: 4 })
            .collect();
        let data: Vec<u8> = desc.specialization.iter().flat_map(|(_, v)| v.to_le_bytes()).collect();
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let stage = |flags: vk::ShaderStageFlags, module: vk::ShaderModule| {
            let info = vk::PipelineShaderStageCreateInfo::default().stage(flags).module(module).name(c"main");
            if entries.is_empty() { info } else { info.specialization_info(&specialization) }
        };
        let stages = [stage(vk::ShaderStageFlags::VERTEX, vs), stage(vk::ShaderStageFlags::FRAGMENT, fs)];
        let bindings: Vec<_> = desc
            .vertex_layout
            .strides
            .iter()
            .enumerate()
            .map(|(i, &stride)| {
                let rate = if desc.vertex_layout.instance_bindings.contains(&(i as u32)) {
                    vk::VertexInputRate::INSTANCE
                } else {
                    vk::VertexInputRate::VERTEX
                };
                vk::VertexInputBindingDescription { binding: i as u32, stride, input_rate: rate }
            })
            .collect();
        let attributes: Vec<_> = desc
            .vertex_layout
            .attributes
            .iter()
            .map(|a| vk::VertexInputAttributeDescription {
                location: a.location,
                binding: a.binding,
                format: vertex_format(a.format),
                offset: a.offset,
            })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attributes);
        let state = desc.state;
        let (topology, restart) = topology(state.topology);
        let input_assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(topology).primitive_restart_enable(restart);
        let wireframe = state.wireframe && state.topology.is_triangles() && self.features.fill_mode_non_solid;
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(if wireframe { vk::PolygonMode::LINE } else { vk::PolygonMode::FILL })
            .cull_mode(cull(state.cull))
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .depth_bias_enable(desc.dynamic_depth_bias)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(desc.samples);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(state.depth_test)
            .depth_write_enable(state.depth_test && state.depth_write)
            .depth_compare_op(vk::CompareOp::LESS);
        // Alpha and premultiplied differ only in how the source colour is weighted: by its alpha,
        // or as it is (already multiplied). Alpha is `src + dst·(1−α)` for both.
        let blended = |src_color: vk::BlendFactor| {
            vk::PipelineColorBlendAttachmentState::default()
                .color_write_mask(vk::ColorComponentFlags::RGBA)
                .blend_enable(true)
                .src_color_blend_factor(src_color)
                .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .color_blend_op(vk::BlendOp::ADD)
                .src_alpha_blend_factor(vk::BlendFactor::ONE)
                .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .alpha_blend_op(vk::BlendOp::ADD)
        };
        let attachment = match state.blend {
            Blend::Opaque => vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA),
            Blend::Alpha => blended(vk::BlendFactor::SRC_ALPHA),
            Blend::Premultiplied => blended(vk::BlendFactor::ONE),
        };
        let depth_only = desc.color_format == vk::Format::UNDEFINED;
        let attachments = [attachment];
        let attachments = if depth_only { &attachments[..0] } else { &attachments[..] };
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR, vk::DynamicState::DEPTH_BIAS];
        let dynamic_states = if desc.dynamic_depth_bias { &dynamic_states[..] } else { &dynamic_states[..2] };
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(dynamic_states);
        let color_formats = [desc.color_format];
        let color_formats = if depth_only { &color_formats[..0] } else { &color_formats[..] };
        let mut rendering =
            vk::PipelineRenderingCreateInfo::default().color_attachment_formats(color_formats).depth_attachment_format(desc.depth_format);
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout)
            .push_next(&mut rendering);
        // SAFETY: every pointer in `info` outlives the call.
        match unsafe { self.raw.create_graphics_pipelines(self.pipeline_cache(), &[info], None) } {
            Ok(pipelines) => {
                self.set_name(pipelines[0], desc.name);
                Ok(RawPipeline { handle: pipelines[0], layout, push_constant_size: desc.push_constant_size, name: desc.name.to_string() })
            }
            Err((_, result)) => {
                unsafe { self.raw.destroy_pipeline_layout(layout, None) };
                Err(Error::Vulkan { call: "vkCreateGraphicsPipelines", object: desc.name.into(), result })
            }
        }
    }

    /// Destroys a pipeline and its layout now.
    ///
    /// # Safety
    /// The GPU must be done with it.
    pub unsafe fn destroy_pipeline(&self, pipeline: RawPipeline) {
        unsafe {
            self.raw.destroy_pipeline(pipeline.handle, None);
            self.raw.destroy_pipeline_layout(pipeline.layout, None);
        }
    }
}
