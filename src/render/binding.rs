//! What a recorded draw binds, as plain copies of backend handles: the CPU-side frame batches
//! (`SceneFrame`, `TextFrame`) hold these instead of borrows, and each backend reads its own.

use ash::vk;

/// A material's shader inputs: its uniform block and two maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MaterialBinding {
    /// The material's descriptor set (set 1).
    Vulkan(vk::DescriptorSet),
    /// The uniform buffer and the (texture, sampler) names of the diffuse and specular maps.
    #[cfg(feature = "opengl")]
    Gl { uniforms: u32, diffuse: [u32; 2], specular: [u32; 2] },
}

/// A sampled texture (a font atlas).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TextureBinding {
    /// A descriptor set holding it at binding 0.
    Vulkan(vk::DescriptorSet),
    /// Texture and sampler names.
    #[cfg(feature = "opengl")]
    Gl([u32; 2]),
}
