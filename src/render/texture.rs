//! `Texture`: a sampled, mipmapped GPU image with its sampler.

use std::sync::Arc;

use ash::vk;

use crate::backend::vulkan::{Device, Garbage, RawImage};

/// How a texture is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextureOptions {
    /// Colour map (sRGB, decoded to linear when sampled) or data map (linear, e.g. specular).
    pub srgb: bool,
    /// Build mipmaps and filter trilinearly (with anisotropy where the device has it).
    pub mipmaps: bool,
    /// Linear filtering; `false` for nearest (pixel art, lookup tables).
    pub linear: bool,
    /// What happens outside 0..1.
    pub wrap: Wrap,
}

impl Default for TextureOptions {
    fn default() -> Self {
        TextureOptions { srgb: true, mipmaps: true, linear: true, wrap: Wrap::Repeat }
    }
}

/// Texture coordinate wrapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// Tile.
    #[default]
    Repeat,
    /// Tile, mirrored every other time.
    Mirror,
    /// Hold the edge pixel.
    Clamp,
}

impl Wrap {
    pub(crate) fn vk(self) -> vk::SamplerAddressMode {
        match self {
            Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
            Wrap::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
            Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        }
    }
}

/// What a texture's alpha channel holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextureAlpha {
    /// All 255.
    Opaque,
    /// Only 0 and 255: cut-out.
    CutOut,
    /// Values in between: blending.
    Translucent,
}

impl TextureAlpha {
    /// Classifies RGBA8 pixels.
    pub fn of(rgba: &[u8]) -> Self {
        let mut kind = TextureAlpha::Opaque;
        for a in rgba.iter().skip(3).step_by(4) {
            match a {
                255 => {}
                0 => kind = TextureAlpha::CutOut,
                _ => return TextureAlpha::Translucent,
            }
        }
        kind
    }
}

/// A backend's texture.
pub(crate) enum TextureGpu {
    Vulkan {
        image: Option<RawImage>,
        sampler: vk::Sampler,
        device: Arc<Device>,
    },
    #[cfg(feature = "opengl")]
    Gl(crate::backend::gl::GlTexture),
}

/// A GPU texture. Share it between materials with `Arc<Texture>`; dropping it defers
/// destruction until the frames that used it are done.
pub struct Texture {
    /// What its alpha channel holds (decides cut-out or blending for materials using it).
    pub alpha: TextureAlpha,
    pub(crate) gpu: TextureGpu,
}

impl Texture {
    /// Size in pixels.
    pub fn size(&self) -> (u32, u32) {
        match &self.gpu {
            TextureGpu::Vulkan { image, .. } => image.as_ref().map_or((0, 0), |i| (i.extent.width, i.extent.height)),
            #[cfg(feature = "opengl")]
            TextureGpu::Gl(t) => (t.width, t.height),
        }
    }

    /// Mip levels.
    pub fn mip_levels(&self) -> u32 {
        match &self.gpu {
            TextureGpu::Vulkan { image, .. } => image.as_ref().map_or(0, |i| i.mip_levels),
            #[cfg(feature = "opengl")]
            TextureGpu::Gl(t) => t.mip_levels,
        }
    }

    /// The Vulkan descriptor (null handles on the GL backend).
    pub(crate) fn descriptor(&self) -> vk::DescriptorImageInfo {
        let (sampler, image_view) = match &self.gpu {
            TextureGpu::Vulkan { image, sampler, .. } => (*sampler, image.as_ref().map_or(vk::ImageView::null(), |i| i.view)),
            #[cfg(feature = "opengl")]
            TextureGpu::Gl(_) => (vk::Sampler::null(), vk::ImageView::null()),
        };
        vk::DescriptorImageInfo { sampler, image_view, image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL }
    }

    /// The GL texture and sampler names.
    #[cfg(feature = "opengl")]
    pub(crate) fn gl_names(&self) -> [u32; 2] {
        match &self.gpu {
            TextureGpu::Gl(t) => [t.texture.0.get(), t.sampler.0.get()],
            TextureGpu::Vulkan { .. } => [0, 0],
        }
    }
}

impl Drop for Texture {
    #[allow(irrefutable_let_patterns)] // one variant without the opengl feature
    fn drop(&mut self) {
        if let TextureGpu::Vulkan { image, sampler, device } = &mut self.gpu {
            if let Some(image) = image.take() {
                device.defer_destroy(Garbage::Image(image));
            }
            device.defer_destroy(Garbage::Sampler(*sampler));
        }
    }
}

/// Checks that `rgba` is `width × height` RGBA8 pixels of a size GPUs take (1..=16384 per side).
pub(crate) fn check_rgba(name: &str, width: u32, height: u32, rgba: &[u8]) -> crate::Result<()> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(crate::Error::InvalidArgument(format!("texture {name}: {width}x{height}: each side must be 1..=16384 pixels")));
    }
    if rgba.len() as u64 != u64::from(width) * u64::from(height) * 4 {
        return Err(crate::Error::InvalidArgument(format!(
            "texture {name}: {} bytes for {width}x{height} RGBA8 (needs {})",
            rgba.len(),
            u64::from(width) * u64::from(height) * 4
        )));
    }
    Ok(())
}
