//! Image layout transitions through synchronization2, from a small table of image states.
//!
//! The renderer never writes stage or access masks by hand: it says which state an image is in
//! and which it goes to, and [`transition`] looks up layout, stage and access for both.

use ash::vk;

/// What an image is being used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageState {
    /// Contents do not matter (first use, or about to be cleared).
    Undefined,
    /// Written as a colour attachment (also covers MSAA resolve writes).
    ColorAttachment,
    /// Read and written as the depth attachment.
    DepthAttachment,
    /// Copied from (read-back, screenshots).
    TransferSrc,
    /// Copied into (uploads).
    TransferDst,
    /// Sampled by fragment shaders.
    ShaderRead,
    /// Handed to the presentation engine.
    Present,
}

impl ImageState {
    /// Layout, the stages that touch the image in this state, and their accesses.
    pub fn info(self) -> (vk::ImageLayout, vk::PipelineStageFlags2, vk::AccessFlags2) {
        use vk::{AccessFlags2 as A, ImageLayout as L, PipelineStageFlags2 as S};
        match self {
            ImageState::Undefined => (L::UNDEFINED, S::NONE, A::NONE),
            ImageState::ColorAttachment => {
                (L::COLOR_ATTACHMENT_OPTIMAL, S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE | A::COLOR_ATTACHMENT_READ)
            }
            ImageState::DepthAttachment => (
                L::DEPTH_ATTACHMENT_OPTIMAL,
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_READ,
            ),
            ImageState::TransferSrc => (L::TRANSFER_SRC_OPTIMAL, S::COPY | S::BLIT, A::TRANSFER_READ),
            ImageState::TransferDst => (L::TRANSFER_DST_OPTIMAL, S::COPY | S::BLIT | S::CLEAR, A::TRANSFER_WRITE),
            ImageState::ShaderRead => (L::SHADER_READ_ONLY_OPTIMAL, S::FRAGMENT_SHADER, A::SHADER_SAMPLED_READ),
            ImageState::Present => (L::PRESENT_SRC_KHR, S::NONE, A::NONE),
        }
    }
}

/// One image transition, to be recorded with others in a single `vkCmdPipelineBarrier2`.
pub fn image_barrier(image: vk::Image, aspect: vk::ImageAspectFlags, from: ImageState, to: ImageState) -> vk::ImageMemoryBarrier2<'static> {
    let (old_layout, mut src_stage, src_access) = from.info();
    let (new_layout, dst_stage, dst_access) = to.info();
    if from == ImageState::Undefined || from == ImageState::Present {
        // Nothing to make visible, but order after any earlier use of the memory (the previous
        // frame's writes to a shared target, or the acquire semaphore's wait stage).
        src_stage = dst_stage;
    }
    vk::ImageMemoryBarrier2::default()
        .image(image)
        .old_layout(old_layout)
        .new_layout(new_layout)
        .src_stage_mask(src_stage)
        .src_access_mask(src_access)
        .dst_stage_mask(if to == ImageState::Present { vk::PipelineStageFlags2::NONE } else { dst_stage })
        .dst_access_mask(dst_access)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: aspect,
            base_mip_level: 0,
            level_count: vk::REMAINING_MIP_LEVELS,
            base_array_layer: 0,
            layer_count: vk::REMAINING_ARRAY_LAYERS,
        })
}

/// A transition of mip levels `base..base + count` only (mipmap generation).
pub fn image_barrier_levels(image: vk::Image, from: ImageState, to: ImageState, base: u32, count: u32) -> vk::ImageMemoryBarrier2<'static> {
    image_barrier(image, vk::ImageAspectFlags::COLOR, from, to).subresource_range(vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: base,
        level_count: count,
        base_array_layer: 0,
        // Every layer: one for 2D textures, the six faces of a cube map.
        layer_count: vk::REMAINING_ARRAY_LAYERS,
    })
}

/// Records image transitions.
///
/// # Safety
/// `cmd` must be recording and the images alive.
pub unsafe fn transition(device: &ash::Device, cmd: vk::CommandBuffer, barriers: &[vk::ImageMemoryBarrier2<'_>]) {
    let info = vk::DependencyInfo::default().image_memory_barriers(barriers);
    unsafe { device.cmd_pipeline_barrier2(cmd, &info) };
}

/// Makes transfer writes to a buffer visible to host reads (before mapping a read-back).
///
/// # Safety
/// `cmd` must be recording.
pub unsafe fn transfer_to_host(device: &ash::Device, cmd: vk::CommandBuffer) {
    let (stage, access) = (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ);
    unsafe { after_transfer_writes(device, cmd, stage, access) };
}

/// Makes transfer writes (uploads) available and visible to every later GPU read, whichever
/// submission it comes in.
///
/// # Safety
/// `cmd` must be recording.
pub unsafe fn transfer_to_all_reads(device: &ash::Device, cmd: vk::CommandBuffer) {
    let (stage, access) = (vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::MEMORY_READ);
    unsafe { after_transfer_writes(device, cmd, stage, access) };
}

/// # Safety
/// `cmd` is a command buffer of `device`, recording.
unsafe fn after_transfer_writes(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    dst_stage: vk::PipelineStageFlags2,
    dst_access: vk::AccessFlags2,
) {
    let barrier = [vk::MemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(dst_stage)
        .dst_access_mask(dst_access)];
    let info = vk::DependencyInfo::default().memory_barriers(&barrier);
    unsafe { device.cmd_pipeline_barrier2(cmd, &info) };
}
