//! 2D images (and 2D arrays) with their views, and their memory.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};

use super::buffer::MemoryIntent;
use super::device::Device;
use crate::error::{Error, Result, VkResultExt};

/// Colour targets (offscreen and textures drawn to): 8-bit sRGB, lighting stays linear.
pub const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
/// Depth targets.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// How to make an image.
#[derive(Debug, Clone)]
pub struct ImageDesc<'a> {
    /// Debug name ("offscreen.color").
    pub name: &'a str,
    /// Width and height in pixels (each at least 1).
    pub extent: vk::Extent2D,
    /// Pixel format.
    pub format: vk::Format,
    /// What it is used as.
    pub usage: vk::ImageUsageFlags,
    /// Samples per pixel (1 or 4).
    pub samples: vk::SampleCountFlags,
    /// Mip levels (1 for attachments).
    pub mip_levels: u32,
    /// `None`: one 2D image. `Some(n)`: an array of `n` layers, viewed whole as a 2D array and
    /// each layer as a 2D image ([`RawImage::layer_views`]).
    pub layers: Option<u32>,
    /// A cube map: six square layers (+X, −X, +Y, −Y, +Z, −Z) viewed as a cube, every mip
    /// level (`layers` is then ignored).
    pub cube: bool,
}

impl Default for ImageDesc<'_> {
    fn default() -> Self {
        ImageDesc {
            name: "image",
            extent: vk::Extent2D { width: 1, height: 1 },
            format: COLOR_FORMAT,
            usage: vk::ImageUsageFlags::SAMPLED,
            samples: vk::SampleCountFlags::TYPE_1,
            mip_levels: 1,
            layers: None,
            cube: false,
        }
    }
}

/// An image, its view and memory; destroyed explicitly or deferred.
pub struct RawImage {
    /// The image handle.
    pub handle: vk::Image,
    /// A view of the whole image (a 2D array view for arrays).
    pub view: vk::ImageView,
    /// Arrays: a 2D view of each layer.
    pub layer_views: Vec<vk::ImageView>,
    /// Size in pixels.
    pub extent: vk::Extent2D,
    /// Pixel format.
    pub format: vk::Format,
    /// Colour or depth.
    pub aspect: vk::ImageAspectFlags,
    /// Samples per pixel.
    pub samples: vk::SampleCountFlags,
    /// Mip levels.
    pub mip_levels: u32,
    /// Array layers (6 for a cube map).
    pub layers: u32,
    /// Debug name.
    pub name: String,
    allocation: Option<Allocation>,
}

/// The aspect of a format: depth for depth formats, colour otherwise.
pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D32_SFLOAT | vk::Format::D16_UNORM | vk::Format::X8_D24_UNORM_PACK32 => vk::ImageAspectFlags::DEPTH,
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

impl Device {
    /// Creates a GPU-only 2D image with a view.
    pub fn create_image(&self, desc: &ImageDesc<'_>) -> Result<RawImage> {
        if desc.extent.width == 0 || desc.extent.height == 0 {
            return Err(Error::InvalidArgument(format!(
                "image {}: size {}x{} must be at least 1x1",
                desc.name, desc.extent.width, desc.extent.height
            )));
        }
        let layers = if desc.cube { 6 } else { desc.layers.unwrap_or(1).max(1) };
        let flags = if desc.cube { vk::ImageCreateFlags::CUBE_COMPATIBLE } else { vk::ImageCreateFlags::empty() };
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.extent.width, height: desc.extent.height, depth: 1 })
            .mip_levels(desc.mip_levels.max(1))
            .array_layers(layers)
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info; partial failures destroy what was made.
        let handle = unsafe { self.raw.create_image(&info, None) }.vk("vkCreateImage", desc.name)?;
        self.set_name(handle, desc.name);
        let requirements = unsafe { self.raw.get_image_memory_requirements(handle) };
        let allocation = match self.allocator().allocate(&AllocationCreateDesc {
            name: desc.name,
            requirements,
            location: MemoryIntent::GpuOnly.location(),
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        }) {
            Ok(a) => a,
            Err(source) => {
                unsafe { self.raw.destroy_image(handle, None) };
                return Err(Error::Allocation { object: desc.name.into(), source });
            }
        };
        let mut image = RawImage {
            handle,
            view: vk::ImageView::null(),
            layer_views: Vec::new(),
            extent: desc.extent,
            format: desc.format,
            aspect: aspect_of(desc.format),
            samples: desc.samples,
            mip_levels: desc.mip_levels.max(1),
            layers,
            name: desc.name.to_string(),
            allocation: None,
        };
        let bound = unsafe { self.raw.bind_image_memory(handle, allocation.memory(), allocation.offset()) };
        image.allocation = Some(allocation);
        if let Err(result) = bound {
            unsafe { self.destroy_image(image) };
            return Err(Error::Vulkan { call: "vkBindImageMemory", object: desc.name.into(), result });
        }
        let levels = desc.mip_levels.max(1);
        let views = match desc.layers {
            _ if desc.cube => self.create_cube_view(handle, desc.format, levels, &format!("{}.view", desc.name)).map(|v| image.view = v),
            None => self.create_view_levels(handle, desc.format, levels, &format!("{}.view", desc.name)).map(|v| image.view = v),
            Some(n) => (|| {
                let all = vk::ImageViewType::TYPE_2D_ARRAY;
                image.view = self.create_layer_view(handle, desc.format, all, 0..n.max(1), &format!("{}.view", desc.name))?;
                for layer in 0..n.max(1) {
                    let name = format!("{}.layer {layer}", desc.name);
                    let view = self.create_layer_view(handle, desc.format, vk::ImageViewType::TYPE_2D, layer..layer + 1, &name)?;
                    image.layer_views.push(view);
                }
                Ok(())
            })(),
        };
        if let Err(e) = views {
            unsafe { self.destroy_image(image) };
            return Err(e);
        }
        Ok(image)
    }

    /// A view of `layers` of a single-level image.
    fn create_layer_view(
        &self,
        image: vk::Image,
        format: vk::Format,
        view_type: vk::ImageViewType,
        layers: std::ops::Range<u32>,
        name: &str,
    ) -> Result<vk::ImageView> {
        let range = vk::ImageSubresourceRange {
            aspect_mask: aspect_of(format),
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: layers.start,
            layer_count: layers.len() as u32,
        };
        let info = vk::ImageViewCreateInfo::default().image(image).view_type(view_type).format(format).subresource_range(range);
        // SAFETY: `image` is a live image of this device with these layers.
        let view = unsafe { self.raw.create_image_view(&info, None) }.vk("vkCreateImageView", name)?;
        self.set_name(view, name);
        Ok(view)
    }

    /// A cube view of the six layers and first `levels` mip levels of a cube-compatible image.
    fn create_cube_view(&self, image: vk::Image, format: vk::Format, levels: u32, name: &str) -> Result<vk::ImageView> {
        let range = vk::ImageSubresourceRange {
            aspect_mask: aspect_of(format),
            base_mip_level: 0,
            level_count: levels,
            base_array_layer: 0,
            layer_count: 6,
        };
        let info =
            vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::CUBE).format(format).subresource_range(range);
        // SAFETY: `image` is a live cube-compatible image of this device with six layers.
        let view = unsafe { self.raw.create_image_view(&info, None) }.vk("vkCreateImageView", name)?;
        self.set_name(view, name);
        Ok(view)
    }

    /// Creates a 2D view of a whole single-level image.
    pub fn create_view(&self, image: vk::Image, format: vk::Format, name: &str) -> Result<vk::ImageView> {
        self.create_view_levels(image, format, 1, name)
    }

    /// Creates a 2D view of the first `levels` mip levels of an image.
    pub fn create_view_levels(&self, image: vk::Image, format: vk::Format, levels: u32, name: &str) -> Result<vk::ImageView> {
        let info = vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format).subresource_range(
            vk::ImageSubresourceRange {
                aspect_mask: aspect_of(format),
                base_mip_level: 0,
                level_count: levels,
                base_array_layer: 0,
                layer_count: 1,
            },
        );
        // SAFETY: `image` is a live image of this device.
        let view = unsafe { self.raw.create_image_view(&info, None) }.vk("vkCreateImageView", name)?;
        self.set_name(view, name);
        Ok(view)
    }

    /// Destroys an image, its view and memory now.
    ///
    /// # Safety
    /// The GPU must be done with it.
    pub unsafe fn destroy_image(&self, mut image: RawImage) {
        unsafe {
            if image.view != vk::ImageView::null() {
                self.raw.destroy_image_view(image.view, None);
            }
            for view in image.layer_views.drain(..) {
                self.raw.destroy_image_view(view, None);
            }
            self.raw.destroy_image(image.handle, None);
        }
        if let Some(allocation) = image.allocation.take() {
            if let Err(e) = self.allocator().free(allocation) {
                log::warn!("freeing {}: {e}", image.name);
            }
        }
    }
}
