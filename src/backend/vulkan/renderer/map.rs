//! lucerna's neutral descriptions in Vulkan terms: the one place they are mapped, for user
//! pipelines and the renderer's own alike.

use ash::vk;

use crate::backend::desc::{BufferUsage, Cull, Msaa, RenderState, Topology, VertexLayout, Wrap};
use crate::backend::vulkan::{DEPTH_FORMAT, Device, GraphicsPipelineDesc};
use crate::error::{Error, Result};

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

/// Sampler address mode.
pub fn wrap(w: Wrap) -> vk::SamplerAddressMode {
    match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    }
}

/// Buffer usage.
pub fn usage(u: BufferUsage) -> vk::BufferUsageFlags {
    match u {
        BufferUsage::Vertex => vk::BufferUsageFlags::VERTEX_BUFFER,
        BufferUsage::Index => vk::BufferUsageFlags::INDEX_BUFFER,
        BufferUsage::Uniform => vk::BufferUsageFlags::UNIFORM_BUFFER,
    }
}

/// The sample count of `msaa`, if the device can render with it.
pub fn samples(device: &Device, msaa: Msaa) -> Result<vk::SampleCountFlags> {
    match msaa {
        Msaa::X1 => Ok(vk::SampleCountFlags::TYPE_1),
        Msaa::X4 if device.features.msaa_4x => Ok(vk::SampleCountFlags::TYPE_4),
        Msaa::X4 => Err(Error::InvalidArgument(format!("{} does not support 4x MSAA for colour and depth", device.name()))),
    }
}

/// What a pipeline is drawn into: colour format and samples of the target.
#[derive(Debug, Clone, Copy)]
pub struct TargetFormat {
    /// Colour attachment format.
    pub color: vk::Format,
    /// Samples per pixel.
    pub samples: vk::SampleCountFlags,
}

/// Shaders, inputs and layouts of a pipeline, besides its render state.
pub struct PipelineParts<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Vertex SPIR-V.
    pub vertex_spirv: &'a [u8],
    /// Fragment SPIR-V.
    pub fragment_spirv: &'a [u8],
    /// Vertex input.
    pub vertex_layout: VertexLayout,
    /// Push-constant bytes.
    pub push_constant_size: u32,
    /// Descriptor set layouts.
    pub set_layouts: &'a [vk::DescriptorSetLayout],
}

/// The Vulkan pipeline description of `parts` drawn with `state` into `target`. Wireframe
/// falls back to filled triangles on devices without `fillModeNonSolid`.
pub fn pipeline_desc<'a>(device: &Device, parts: PipelineParts<'a>, state: RenderState, target: TargetFormat) -> GraphicsPipelineDesc<'a> {
    let (topology, primitive_restart) = topology(state.topology);
    let wireframe = state.wireframe && state.topology.is_triangles() && device.features.fill_mode_non_solid;
    GraphicsPipelineDesc {
        name: parts.name,
        vertex_spirv: parts.vertex_spirv,
        fragment_spirv: parts.fragment_spirv,
        vertex_gl: None,
        fragment_gl: None,
        vertex_layout: parts.vertex_layout,
        topology,
        primitive_restart,
        polygon_mode: if wireframe { vk::PolygonMode::LINE } else { vk::PolygonMode::FILL },
        cull_mode: cull(state.cull),
        depth_test: state.depth_test,
        depth_write: state.depth_write,
        blend: state.blend,
        push_constant_size: parts.push_constant_size,
        set_layouts: parts.set_layouts,
        color_format: target.color,
        depth_format: DEPTH_FORMAT,
        samples: target.samples,
    }
}
