//! Render targets: the attachments a frame draws into, offscreen or around a swapchain image.

use ash::vk;

use super::barrier::{ImageState, image_barrier, transfer_to_host, transition};
use super::buffer::{BufferDesc, MemoryIntent, RawBuffer};
use super::device::Device;
use super::image::{COLOR_FORMAT, DEPTH_FORMAT, ImageDesc, RawImage};
use crate::error::{Error, Result};

/// The depth attachment and, with MSAA, the multisampled colour attachment of a target.
pub struct Attachments {
    /// Multisampled colour, resolved into the target image (None at 1×).
    pub msaa_color: Option<RawImage>,
    /// Depth (`D32_SFLOAT`), with the target's sample count.
    pub depth: RawImage,
    /// State the depth image was left in.
    pub depth_state: ImageState,
    /// State the MSAA colour image was left in.
    pub msaa_state: ImageState,
}

impl Attachments {
    /// Creates depth (and MSAA colour) for a target of `extent` and `color_format`.
    pub fn new(device: &Device, name: &str, extent: vk::Extent2D, color_format: vk::Format, samples: vk::SampleCountFlags) -> Result<Self> {
        let depth = device.create_image(&ImageDesc {
            name: &format!("{name}.depth"),
            extent,
            format: DEPTH_FORMAT,
            usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            samples,
            mip_levels: 1,
            layers: None,
            cube: false,
        })?;
        let msaa_color = if samples == vk::SampleCountFlags::TYPE_1 {
            None
        } else {
            match device.create_image(&ImageDesc {
                name: &format!("{name}.msaa_color"),
                extent,
                format: color_format,
                usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                samples,
                mip_levels: 1,
                layers: None,
                cube: false,
            }) {
                Ok(i) => Some(i),
                Err(e) => {
                    unsafe { device.destroy_image(depth) };
                    return Err(e);
                }
            }
        };
        Ok(Attachments { msaa_color, depth, depth_state: ImageState::Undefined, msaa_state: ImageState::Undefined })
    }

    /// Destroys the attachments now.
    ///
    /// # Safety
    /// The GPU must be done with them.
    pub unsafe fn destroy(self, device: &Device) {
        unsafe {
            device.destroy_image(self.depth);
            if let Some(c) = self.msaa_color {
                device.destroy_image(c);
            }
        }
    }
}

/// The colour image one frame ends up in.
#[derive(Debug, Clone, Copy)]
pub struct FrameTarget {
    /// The final colour image (swapchain image or offscreen colour).
    pub image: vk::Image,
    /// Its view.
    pub view: vk::ImageView,
    /// Its format.
    pub format: vk::Format,
    /// Its size.
    pub extent: vk::Extent2D,
}

/// Records the start of rendering: transitions the attachments (discarding old contents) and
/// begins dynamic rendering with `clear` colour and depth 1.0. Viewport (flipped so +Y is up)
/// and scissor cover the whole target.
///
/// # Safety
/// `cmd` must be recording; `from` is the state `target.image` was left in.
pub unsafe fn begin_rendering(
    device: &Device,
    cmd: vk::CommandBuffer,
    target: &FrameTarget,
    attachments: &mut Attachments,
    from: ImageState,
    clear: [f32; 4],
) {
    let color_aspect = vk::ImageAspectFlags::COLOR;
    let mut barriers = vec![
        image_barrier(target.image, color_aspect, from, ImageState::ColorAttachment).old_layout(vk::ImageLayout::UNDEFINED),
        image_barrier(attachments.depth.handle, vk::ImageAspectFlags::DEPTH, attachments.depth_state, ImageState::DepthAttachment)
            .old_layout(vk::ImageLayout::UNDEFINED),
    ];
    if let Some(msaa) = &attachments.msaa_color {
        barriers.push(
            image_barrier(msaa.handle, color_aspect, attachments.msaa_state, ImageState::ColorAttachment)
                .old_layout(vk::ImageLayout::UNDEFINED),
        );
    }
    attachments.depth_state = ImageState::DepthAttachment;
    attachments.msaa_state = ImageState::ColorAttachment;
    unsafe { transition(&device.raw, cmd, &barriers) };

    let clear_color = vk::ClearValue { color: vk::ClearColorValue { float32: clear } };
    let mut color = vk::RenderingAttachmentInfo::default()
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(clear_color);
    color = match &attachments.msaa_color {
        Some(msaa) => color
            .image_view(msaa.view)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .resolve_mode(vk::ResolveModeFlags::AVERAGE)
            .resolve_image_view(target.view)
            .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
        None => color.image_view(target.view),
    };
    let depth = vk::RenderingAttachmentInfo::default()
        .image_view(attachments.depth.view)
        .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::DONT_CARE)
        .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
    let colors = [color];
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: target.extent };
    let info = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colors).depth_attachment(&depth);
    unsafe {
        device.raw.cmd_begin_rendering(cmd, &info);
        set_full_viewport(device, cmd, target.extent);
    }
}

/// Sets a viewport covering `extent` with +Y up (negative height, Vulkan 1.1 core) and depth
/// 0..1, plus a matching scissor.
///
/// # Safety
/// `cmd` must be recording.
pub unsafe fn set_full_viewport(device: &Device, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: extent.height as f32,
        width: extent.width as f32,
        height: -(extent.height as f32),
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let scissor = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    unsafe {
        device.raw.cmd_set_viewport(cmd, 0, &[viewport]);
        device.raw.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}

/// An offscreen colour image (`R8G8B8A8_SRGB`, copyable) with its attachments.
pub struct OffscreenTarget {
    /// The colour image frames end up in.
    pub color: RawImage,
    /// Depth and MSAA colour.
    pub attachments: Attachments,
    /// State `color` was left in by the last frame.
    pub color_state: ImageState,
}

impl OffscreenTarget {
    /// Creates an offscreen target.
    pub fn new(device: &Device, name: &str, extent: vk::Extent2D, samples: vk::SampleCountFlags) -> Result<Self> {
        let color = device.create_image(&ImageDesc {
            name: &format!("{name}.color"),
            extent,
            format: COLOR_FORMAT,
            usage: vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            samples: vk::SampleCountFlags::TYPE_1,
            mip_levels: 1,
            layers: None,
            cube: false,
        })?;
        match Attachments::new(device, name, extent, COLOR_FORMAT, samples) {
            Ok(attachments) => Ok(OffscreenTarget { color, attachments, color_state: ImageState::Undefined }),
            Err(e) => {
                unsafe { device.destroy_image(color) };
                Err(e)
            }
        }
    }

    /// The frame target view of the colour image.
    pub fn frame_target(&self) -> FrameTarget {
        FrameTarget { image: self.color.handle, view: self.color.view, format: self.color.format, extent: self.color.extent }
    }

    /// Destroys the target now.
    ///
    /// # Safety
    /// The GPU must be done with it.
    pub unsafe fn destroy(self, device: &Device) {
        unsafe {
            device.destroy_image(self.color);
            self.attachments.destroy(device);
        }
    }
}

/// A host-visible buffer a target is copied into, and the copy's pixel format.
pub struct Readback {
    /// The buffer (width·height·4 bytes).
    pub buffer: RawBuffer,
    /// Size of the copied image.
    pub extent: vk::Extent2D,
    /// Format of the copied image (RGBA or BGRA, 8 bits per channel).
    pub format: vk::Format,
}

impl Readback {
    /// Creates a read-back buffer for an image of `extent` and `format`.
    pub fn new(device: &Device, name: &str, extent: vk::Extent2D, format: vk::Format) -> Result<Self> {
        let size = extent.width as u64 * extent.height as u64 * 4;
        let buffer =
            device.create_buffer(&BufferDesc { name, size, usage: vk::BufferUsageFlags::TRANSFER_DST, intent: MemoryIntent::Readback })?;
        Ok(Readback { buffer, extent, format })
    }

    /// Records the copy of `image` (in state `from`, left in `TransferSrc`) into the buffer,
    /// and makes it visible to the host.
    ///
    /// # Safety
    /// `cmd` must be recording outside a render pass; `image` matches the read-back's size.
    pub unsafe fn record_copy(&self, device: &Device, cmd: vk::CommandBuffer, image: vk::Image, from: ImageState) {
        let aspect = vk::ImageAspectFlags::COLOR;
        let region = vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: 0,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers { aspect_mask: aspect, mip_level: 0, base_array_layer: 0, layer_count: 1 },
            image_offset: vk::Offset3D::default(),
            image_extent: vk::Extent3D { width: self.extent.width, height: self.extent.height, depth: 1 },
        };
        unsafe {
            transition(&device.raw, cmd, &[image_barrier(image, aspect, from, ImageState::TransferSrc)]);
            device.raw.cmd_copy_image_to_buffer(cmd, image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, self.buffer.handle, &[region]);
            transfer_to_host(&device.raw, cmd);
        }
    }

    /// The copied pixels as RGBA8, rows top-first. Call after the copy's submit has finished.
    pub fn to_rgba(&self) -> Result<image::RgbaImage> {
        let bytes =
            self.buffer.mapped().ok_or_else(|| Error::InvalidArgument(format!("{}: read-back memory is not mapped", self.buffer.name)))?;
        let mut pixels = bytes.to_vec();
        if matches!(self.format, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM) {
            for px in pixels.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        image::RgbaImage::from_raw(self.extent.width, self.extent.height, pixels).ok_or_else(|| {
            Error::InvalidArgument(format!(
                "{}: read-back size does not match {}x{}",
                self.buffer.name, self.extent.width, self.extent.height
            ))
        })
    }

    /// Destroys the buffer now.
    ///
    /// # Safety
    /// The GPU must be done with it.
    pub unsafe fn destroy(self, device: &Device) {
        unsafe { device.destroy_buffer(self.buffer) };
    }
}
