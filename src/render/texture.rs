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

/// A GPU texture. Share it between materials with `Arc<Texture>`; dropping it defers
/// destruction until the frames that used it are done.
pub struct Texture {
    /// What its alpha channel holds (decides cut-out or blending for materials using it).
    pub alpha: TextureAlpha,
    pub(crate) image: Option<RawImage>,
    pub(crate) sampler: vk::Sampler,
    pub(crate) device: Arc<Device>,
}

impl Texture {
    /// Size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.image.as_ref().map_or((0, 0), |i| (i.extent.width, i.extent.height))
    }

    /// Mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.image.as_ref().map_or(0, |i| i.mip_levels)
    }

    pub(crate) fn descriptor(&self) -> vk::DescriptorImageInfo {
        vk::DescriptorImageInfo {
            sampler: self.sampler,
            image_view: self.image.as_ref().map_or(vk::ImageView::null(), |i| i.view),
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        if let Some(image) = self.image.take() {
            self.device.defer_destroy(Garbage::Image(image));
        }
        self.device.defer_destroy(Garbage::Sampler(self.sampler));
    }
}
