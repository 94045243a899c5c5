//! Sampled textures: upload through a bounded staging buffer (chunks of rows), mipmaps generated
//! with linear blits, samplers.

use ash::vk;

use super::barrier::{ImageState, image_barrier_levels, transition};
use super::buffer::{BufferDesc, MemoryIntent};
use super::device::Device;
use super::image::{ImageDesc, RawImage};
use crate::error::{Error, Result, VkResultExt};

/// Most bytes a texture's staging buffer holds: larger textures go up in chunks of rows.
const STAGING_BYTES: u64 = 64 << 20;

/// The copies of rows `first..first + rows` of a texture whose layers of `height` rows lie one
/// after the other (a copy per layer the rows touch), from the start of the staging buffer.
fn chunk_regions(first: u64, rows: u64, width: u32, height: u32) -> Vec<vk::BufferImageCopy> {
    let height = u64::from(height);
    let mut regions = Vec::new();
    let mut row = first;
    while row < first + rows {
        let (layer, y) = (row / height, row % height);
        let count = (height - y).min(first + rows - row);
        regions.push(vk::BufferImageCopy {
            buffer_offset: (row - first) * u64::from(width) * 4,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: layer as u32,
                layer_count: 1,
            },
            image_offset: vk::Offset3D { x: 0, y: y as i32, z: 0 },
            image_extent: vk::Extent3D { width, height: count as u32, depth: 1 },
            ..Default::default()
        });
        row += count;
    }
    regions
}

/// Mip levels of a full chain for `width × height`.
pub fn mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

impl Device {
    /// Creates a sampled 2D texture from RGBA8 pixels (rows top-first). `srgb` picks
    /// `R8G8B8A8_SRGB` (colour maps) or `R8G8B8A8_UNORM` (data maps); `mipmaps` builds the
    /// whole chain with linear blits when the format allows it.
    pub fn create_texture(&self, name: &str, width: u32, height: u32, rgba: &[u8], srgb: bool, mipmaps: bool) -> Result<RawImage> {
        self.create_texture_layers(name, width, height, rgba, srgb, mipmaps, false)
    }

    /// [`Device::create_texture`] for a cube map: `rgba` holds six `size × size` faces back to
    /// back (+X, −X, +Y, −Y, +Z, −Z).
    pub fn create_cube_texture(&self, name: &str, size: u32, rgba: &[u8], srgb: bool, mipmaps: bool) -> Result<RawImage> {
        self.create_texture_layers(name, size, size, rgba, srgb, mipmaps, true)
    }

    #[allow(clippy::too_many_arguments)]
    fn create_texture_layers(
        &self,
        name: &str,
        width: u32,
        height: u32,
        rgba: &[u8],
        srgb: bool,
        mipmaps: bool,
        cube: bool,
    ) -> Result<RawImage> {
        let layers: u64 = if cube { 6 } else { 1 };
        if rgba.len() as u64 != u64::from(width) * u64::from(height) * 4 * layers {
            return Err(Error::InvalidArgument(format!(
                "texture {name}: {} bytes for {layers} × {width}x{height} RGBA8 (needs {})",
                rgba.len(),
                width as u64 * height as u64 * 4 * layers
            )));
        }
        let format = if srgb { vk::Format::R8G8B8A8_SRGB } else { vk::Format::R8G8B8A8_UNORM };
        // SAFETY: plain query.
        let props = unsafe { self.instance.raw.get_physical_device_format_properties(self.physical, format) };
        let blit =
            vk::FormatFeatureFlags::BLIT_SRC | vk::FormatFeatureFlags::BLIT_DST | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
        let levels = if mipmaps && props.optimal_tiling_features.contains(blit) { mip_count(width, height) } else { 1 };
        let image = self.create_image(&ImageDesc {
            name,
            extent: vk::Extent2D { width, height },
            format,
            usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
            samples: vk::SampleCountFlags::TYPE_1,
            mip_levels: levels,
            layers: None,
            cube,
        })?;
        let staging_name = format!("{name}.staging");
        // Rows go up through a staging buffer of at most STAGING_BYTES, one submission per
        // chunk: a 16384² texture needs 64 MiB of it at once, not a second gigabyte.
        let row_bytes = u64::from(width) * 4;
        let total_rows = u64::from(height) * layers;
        let chunk_rows = (STAGING_BYTES / row_bytes).clamp(1, total_rows);
        let staging = self.create_buffer(&BufferDesc {
            name: &staging_name,
            size: chunk_rows * row_bytes,
            usage: vk::BufferUsageFlags::TRANSFER_SRC,
            intent: MemoryIntent::Upload,
        });
        let mut staging = match staging {
            Ok(s) => s,
            Err(e) => {
                unsafe { self.destroy_image(image) };
                return Err(e);
            }
        };
        let mut result = Ok(());
        let mut row = 0;
        while row < total_rows && result.is_ok() {
            let rows = chunk_rows.min(total_rows - row);
            if let Some(bytes) = staging.mapped_mut() {
                let chunk = &rgba[(row * row_bytes) as usize..((row + rows) * row_bytes) as usize];
                bytes[..chunk.len()].copy_from_slice(chunk);
            }
            let regions = chunk_regions(row, rows, width, height);
            let (first, last) = (row == 0, row + rows == total_rows);
            result = self.one_shot(&staging_name, |cmd| unsafe {
                self.record_upload(cmd, &image, staging.handle, &regions, (first, last), width, height)
            });
            row += rows;
        }
        unsafe { self.destroy_buffer(staging) };
        match result {
            Ok(()) => Ok(image),
            Err(e) => {
                unsafe { self.destroy_image(image) };
                Err(e)
            }
        }
    }

    /// # Safety
    /// `cmd` is recording; `image` was created with `mip_levels` levels and is in the
    /// undefined layout when this is the first chunk (else transfer-destination, from the
    /// chunks before); `staging` holds the rows `regions` copy. After the last chunk the mip
    /// chain is made from level 0 and every level left ready for shaders.
    #[allow(clippy::too_many_arguments)]
    unsafe fn record_upload(
        &self,
        cmd: vk::CommandBuffer,
        image: &RawImage,
        staging: vk::Buffer,
        regions: &[vk::BufferImageCopy],
        (first, last): (bool, bool),
        width: u32,
        height: u32,
    ) {
        let levels = image.mip_levels;
        let raw = &self.raw;
        unsafe {
            if first {
                transition(raw, cmd, &[image_barrier_levels(image.handle, ImageState::Undefined, ImageState::TransferDst, 0, levels)]);
            }
            raw.cmd_copy_buffer_to_image(cmd, staging, image.handle, vk::ImageLayout::TRANSFER_DST_OPTIMAL, regions);
            if !last {
                return;
            }
            let (mut w, mut h) = (width as i32, height as i32);
            for level in 1..levels {
                transition(raw, cmd, &[image_barrier_levels(image.handle, ImageState::TransferDst, ImageState::TransferSrc, level - 1, 1)]);
                let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
                let layers = |mip_level| vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level,
                    base_array_layer: 0,
                    layer_count: image.layers,
                };
                let blit = vk::ImageBlit {
                    src_subresource: layers(level - 1),
                    src_offsets: [vk::Offset3D::default(), vk::Offset3D { x: w, y: h, z: 1 }],
                    dst_subresource: layers(level),
                    dst_offsets: [vk::Offset3D::default(), vk::Offset3D { x: nw, y: nh, z: 1 }],
                };
                raw.cmd_blit_image(
                    cmd,
                    image.handle,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    image.handle,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[blit],
                    vk::Filter::LINEAR,
                );
                (w, h) = (nw, nh);
            }
            let mut to_read = vec![image_barrier_levels(image.handle, ImageState::TransferDst, ImageState::ShaderRead, levels - 1, 1)];
            if levels > 1 {
                to_read.push(image_barrier_levels(image.handle, ImageState::TransferSrc, ImageState::ShaderRead, 0, levels - 1));
            }
            transition(raw, cmd, &to_read);
        }
    }

    /// Creates a sampler: `linear` (trilinear mips, and up to `anisotropy` samples where it is
    /// above 1 and the device filters anisotropically) or nearest filtering, and the given wrap
    /// mode.
    pub fn create_sampler(&self, name: &str, linear: bool, wrap: vk::SamplerAddressMode, anisotropy: u8) -> Result<vk::Sampler> {
        let filter = if linear { vk::Filter::LINEAR } else { vk::Filter::NEAREST };
        let mip = if linear { vk::SamplerMipmapMode::LINEAR } else { vk::SamplerMipmapMode::NEAREST };
        let mut info = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(mip)
            .address_mode_u(wrap)
            .address_mode_v(wrap)
            .address_mode_w(wrap)
            .max_lod(vk::LOD_CLAMP_NONE);
        if let (true, true, Some(max)) = (linear, anisotropy > 1, self.features.max_anisotropy) {
            info = info.anisotropy_enable(true).max_anisotropy(max.min(f32::from(anisotropy)));
        }
        // SAFETY: valid create info; anisotropy only when the feature is enabled.
        let sampler = unsafe { self.raw.create_sampler(&info, None) }.vk("vkCreateSampler", name)?;
        self.set_name(sampler, name);
        Ok(sampler)
    }
}

#[cfg(test)]
mod tests {
    use super::{chunk_regions, mip_count};

    #[test]
    fn chunks_of_rows_split_at_layers() {
        // Six faces of 4 rows, rows 2..11: the end of face 0, all of face 1, the start of face 2.
        let regions = chunk_regions(2, 9, 4, 4);
        let spans: Vec<(u32, i32, u32, u64)> = regions
            .iter()
            .map(|r| (r.image_subresource.base_array_layer, r.image_offset.y, r.image_extent.height, r.buffer_offset))
            .collect();
        assert_eq!(spans, vec![(0, 2, 2, 0), (1, 0, 4, 32), (2, 0, 3, 96)]);
        assert_eq!(chunk_regions(0, 4, 8, 4).len(), 1, "a whole 2D texture is one copy");
    }

    #[test]
    fn mip_chains_go_down_to_one_pixel() {
        assert_eq!(mip_count(1, 1), 1);
        assert_eq!(mip_count(2, 1), 2);
        assert_eq!(mip_count(1024, 1024), 11);
        assert_eq!(mip_count(300, 17), 9); // 300 → 150 → … → 1
    }
}
