//! The one-shot command helper: record, submit, wait. Used for uploads and read-backs.

use ash::vk;

use crate::error::{Result, VkResultExt};

/// A command pool, buffer and fence reserved for immediate submits.
pub struct OneShot {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
}

impl OneShot {
    pub(crate) fn new(device: &ash::Device, queue_family: u32) -> Result<Self> {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER | vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device and create infos; partial failures destroy what was made.
        unsafe {
            let pool = device.create_command_pool(&pool_info, None).vk("vkCreateCommandPool", "one-shot pool")?;
            let alloc =
                vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
            let cmd = match device.allocate_command_buffers(&alloc) {
                Ok(c) => c[0],
                Err(r) => {
                    device.destroy_command_pool(pool, None);
                    return Err(r).vk("vkAllocateCommandBuffers", "one-shot pool");
                }
            };
            let fence = match device.create_fence(&vk::FenceCreateInfo::default(), None) {
                Ok(f) => f,
                Err(r) => {
                    device.destroy_command_pool(pool, None);
                    return Err(r).vk("vkCreateFence", "one-shot fence");
                }
            };
            Ok(OneShot { pool, cmd, fence })
        }
    }

    /// Its pool, command buffer and fence (to name them).
    pub(crate) fn handles(&self) -> (vk::CommandPool, vk::CommandBuffer, vk::Fence) {
        (self.pool, self.cmd, self.fence)
    }

    /// # Safety
    /// No submit of the one-shot command buffer may still execute; call once.
    pub(crate) unsafe fn destroy(&mut self, device: &ash::Device) {
        unsafe {
            device.destroy_fence(self.fence, None);
            device.destroy_command_pool(self.pool, None);
        }
    }

    /// Records commands with `record`, submits them on `queue` and waits until they have
    /// executed. `what` names the work in error messages. The caller holds the `OneShot`
    /// exclusively (the device keeps it behind a lock).
    pub(crate) fn submit<R>(
        &self,
        raw: &ash::Device,
        queue: vk::Queue,
        what: &str,
        record: impl FnOnce(vk::CommandBuffer) -> R,
    ) -> Result<R> {
        let cmd = self.cmd;
        // SAFETY: the command buffer is used by this submit only, and waited for before return.
        unsafe {
            raw.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty()).vk("vkResetCommandBuffer", what)?;
            let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            raw.begin_command_buffer(cmd, &begin).vk("vkBeginCommandBuffer", what)?;
            let out = record(cmd);
            raw.end_command_buffer(cmd).vk("vkEndCommandBuffer", what)?;
            let cmd_info = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmd_info)];
            raw.queue_submit2(queue, &submit, self.fence).vk("vkQueueSubmit2", what)?;
            raw.wait_for_fences(&[self.fence], true, u64::MAX).vk("vkWaitForFences", what)?;
            raw.reset_fences(&[self.fence]).vk("vkResetFences", what)?;
            Ok(out)
        }
    }
}
