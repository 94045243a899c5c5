//! lucerna's neutral descriptions in Vulkan terms, besides render state (mapped where
//! pipelines are built, `vulkan::pipeline`): buffer usage, sampler wrapping, sample counts.

use ash::vk;

use crate::backend::desc::{BufferUsage, Msaa, Wrap};
use crate::backend::vulkan::Device;
use crate::error::{Error, Result};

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

/// What a pipeline draws into: colour format and samples of the target.
#[derive(Debug, Clone, Copy)]
pub struct TargetFormat {
    /// Colour attachment format.
    pub color: vk::Format,
    /// Samples per pixel.
    pub samples: vk::SampleCountFlags,
}
