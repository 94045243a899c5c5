//! `Texture`: a sampled, mipmapped GPU image with its sampler.

use crate::backend::batch::TextureHandle;
pub use crate::backend::desc::{TextureOptions, Wrap};
use crate::backend::object::GpuTexture;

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

/// A GPU texture. Share it between materials with `Arc<Texture>`; dropping it releases the
/// image once the frames that used it are done.
pub struct Texture {
    /// What its alpha channel holds (decides cut-out or blending for materials using it).
    pub alpha: TextureAlpha,
    pub(crate) gpu: GpuTexture,
}

impl Texture {
    /// Size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.gpu.width, self.gpu.height)
    }

    /// Mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.gpu.mip_levels
    }

    /// What a draw binds.
    pub(crate) fn handle(&self) -> TextureHandle {
        self.gpu.handle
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
