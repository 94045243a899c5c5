//! Frames in flight: one [`FrameData`] per frame the CPU may record ahead of the GPU.
//!
//! Frame `n` uses slot `n % FRAMES_IN_FLIGHT`. Before recording into a slot the CPU waits for
//! that slot's fence, i.e. for frame `n − FRAMES_IN_FLIGHT`; garbage dropped up to then is freed.
//! The fence is reset only right before the submit, so a frame that is skipped after the wait
//! (a minimized window) leaves the fence signalled and never deadlocks.
//!
//! When asked (`GfxDesc::gpu_timing`) and the device has timestamps (and `hostQueryReset`),
//! each frame writes one at each [`GpuMark`], read once its fence has signalled:
//! [`FrameRing::gpu_times`] gives the latest finished frame's time per pass.

use std::time::Duration;

use ash::vk;

use super::device::Device;
use crate::backend::batch::{GPU_MARKS, GpuMark, GpuPassTimes};
use crate::error::{Result, VkResultExt};

/// Timestamps per frame slot.
const MARKS: u32 = GPU_MARKS as u32;

/// How many frames the CPU may record while the GPU still works on earlier ones.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// Everything one frame in flight owns.
pub struct FrameData {
    /// Pool of this frame's command buffer (reset each frame).
    pub pool: vk::CommandPool,
    /// The frame's command buffer.
    pub cmd: vk::CommandBuffer,
    /// Signalled by swapchain acquire, waited by the submit.
    pub acquire: vk::Semaphore,
    /// Signalled when the frame's submit has executed.
    pub fence: vk::Fence,
    /// Serial of the frame last recorded in this slot (0: none yet).
    pub serial: u64,
    /// Its commands wrote timestamps that are not read yet.
    timed: bool,
}

/// The ring of frames in flight.
pub struct FrameRing {
    frames: Vec<FrameData>,
    current: usize,
    /// [`MARKS`] timestamp queries per slot, and nanoseconds per tick (`None`: no timestamps).
    timestamps: Option<(vk::QueryPool, f64)>,
    /// The GPU times of the latest frame read back.
    gpu_times: Option<(Duration, GpuPassTimes)>,
}

impl FrameRing {
    /// Creates `FRAMES_IN_FLIGHT` frames, their fences signalled (no GPU timing).
    pub fn new(device: &Device) -> Result<Self> {
        FrameRing::with_timing(device, false)
    }

    /// [`FrameRing::new`], measuring each frame's GPU time when `timed` and the device can.
    pub fn with_timing(device: &Device, timed: bool) -> Result<Self> {
        let mut ring = FrameRing { frames: Vec::new(), current: 0, timestamps: None, gpu_times: None };
        for i in 0..FRAMES_IN_FLIGHT {
            match create_frame(device, i) {
                Ok(f) => ring.frames.push(f),
                Err(e) => {
                    // SAFETY: nothing was submitted with these yet.
                    unsafe { ring.destroy(device) };
                    return Err(e);
                }
            }
        }
        let limits = &device.properties.limits;
        let can = limits.timestamp_compute_and_graphics == vk::TRUE && limits.timestamp_period > 0.0 && device.features.host_query_reset;
        if timed && !can {
            log::warn!("{}: no timestamps (or no hostQueryReset); GPU time is not measured", device.name());
        }
        if timed && can {
            let count = MARKS * FRAMES_IN_FLIGHT as u32;
            let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(count);
            // SAFETY: a valid create info; destroyed with the ring. Queries start reset (host).
            match unsafe { device.raw.create_query_pool(&info, None) } {
                Ok(pool) => {
                    unsafe { device.raw.reset_query_pool(pool, 0, count) };
                    device.set_name(pool, "frame timestamps");
                    ring.timestamps = Some((pool, f64::from(limits.timestamp_period)));
                }
                Err(e) => log::warn!("frame timestamps unavailable ({e}); GPU time is not measured"),
            }
        }
        Ok(ring)
    }

    /// GPU time of the latest frame whose commands have finished (up to
    /// [`FRAMES_IN_FLIGHT`] frames behind the one being recorded), where measured.
    pub fn gpu_time(&self) -> Option<Duration> {
        self.gpu_times.map(|t| t.0)
    }

    /// The same frame's time per pass.
    pub fn gpu_times(&self) -> Option<GpuPassTimes> {
        self.gpu_times.map(|t| t.1)
    }

    /// The current slot's timestamp query pool and its first query (see [`GpuMark`]), for
    /// command buffers recorded elsewhere (the shadow views'); `None` when not timing.
    pub fn timing_queries(&self) -> Option<(vk::QueryPool, u32)> {
        self.timestamps.map(|(pool, _)| (pool, MARKS * self.current as u32))
    }

    /// Writes `mark`'s timestamp into `cmd` (recording, for the current slot) when timing.
    pub fn mark(&self, device: &Device, cmd: vk::CommandBuffer, mark: GpuMark) {
        write_mark(device, cmd, self.timing_queries(), mark);
    }

    /// Waits for the current slot's previous frame, frees garbage up to it, starts a new serial.
    pub fn wait_current(&mut self, device: &Device) -> Result<&mut FrameData> {
        let frame = &mut self.frames[self.current];
        // SAFETY: the fence belongs to this device.
        unsafe { device.raw.wait_for_fences(&[frame.fence], true, u64::MAX) }.vk("vkWaitForFences", "frame fence")?;
        device.collect_garbage(frame.serial);
        if let (true, Some((pool, period))) = (frame.timed, self.timestamps) {
            // (ticks, available) per mark: frames without shadow commands leave those two unwritten.
            let mut ticks = [[0u64; 2]; MARKS as usize];
            let first = MARKS * self.current as u32;
            let flags = vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY;
            // SAFETY: the queries were written by the slot's last submit, whose fence has signalled;
            // they are reset (host) for the slot's next frame once read.
            let read = unsafe { device.raw.get_query_pool_results(pool, first, &mut ticks, flags) };
            unsafe { device.raw.reset_query_pool(pool, first, MARKS) };
            // NOT_READY: some query is unavailable (the shadow marks of a frame without shadow
            // commands); the others are written with their availability all the same.
            if matches!(read, Ok(()) | Err(vk::Result::NOT_READY)) {
                self.gpu_times = pass_times(&ticks, period);
            }
            frame.timed = false;
        }
        Ok(frame)
    }

    /// Resets the current slot's command buffer and begins recording. Returns the command buffer.
    pub fn begin(&mut self, device: &Device) -> Result<vk::CommandBuffer> {
        let frame = &mut self.frames[self.current];
        frame.serial = device.begin_frame_serial();
        // SAFETY: the slot's previous submit finished (wait_current).
        unsafe {
            device.raw.reset_command_pool(frame.pool, vk::CommandPoolResetFlags::empty()).vk("vkResetCommandPool", "frame pool")?;
            let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.raw.begin_command_buffer(frame.cmd, &info).vk("vkBeginCommandBuffer", "frame command buffer")?;
        }
        let cmd = frame.cmd;
        self.mark(device, cmd, GpuMark::MainStart);
        Ok(cmd)
    }

    /// Index of the current slot (0..FRAMES_IN_FLIGHT), for per-frame resources.
    pub fn index(&self) -> usize {
        self.current
    }

    /// The current slot.
    pub fn current(&self) -> &FrameData {
        &self.frames[self.current]
    }

    /// Ends recording and submits: waits `wait` (at colour output), signals `signal` and the fence,
    /// then moves to the next slot.
    pub fn submit(&mut self, device: &Device, wait: Option<vk::Semaphore>, signal: Option<vk::Semaphore>) -> Result<()> {
        self.submit_after(device, wait, signal, None)
    }

    /// [`FrameRing::submit`], with `before` (already ended: the frame's shadow views) submitted
    /// ahead of the frame's commands in the same batch.
    pub fn submit_after(
        &mut self,
        device: &Device,
        wait: Option<vk::Semaphore>,
        signal: Option<vk::Semaphore>,
        before: Option<vk::CommandBuffer>,
    ) -> Result<()> {
        let queries = self.timing_queries();
        let current = self.current;
        let frame = &mut self.frames[current];
        let waits: Vec<_> = wait
            .iter()
            .map(|&s| vk::SemaphoreSubmitInfo::default().semaphore(s).stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT))
            .collect();
        let signals: Vec<_> = signal
            .iter()
            .map(|&s| vk::SemaphoreSubmitInfo::default().semaphore(s).stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS))
            .collect();
        let cmds: Vec<_> =
            before.into_iter().chain([frame.cmd]).map(|c| vk::CommandBufferSubmitInfo::default().command_buffer(c)).collect();
        let submit = [vk::SubmitInfo2::default().wait_semaphore_infos(&waits).signal_semaphore_infos(&signals).command_buffer_infos(&cmds)];
        // SAFETY: the command buffer is recording-complete after end; the fence is unsignalled
        // only between reset and submit.
        unsafe {
            if queries.is_some() {
                write_mark(device, frame.cmd, queries, GpuMark::FrameEnd);
                frame.timed = true;
            }
            device.raw.end_command_buffer(frame.cmd).vk("vkEndCommandBuffer", "frame command buffer")?;
            device.raw.reset_fences(&[frame.fence]).vk("vkResetFences", "frame fence")?;
            device.raw.queue_submit2(device.queue, &submit, frame.fence).vk("vkQueueSubmit2", "frame")?;
        }
        self.current = (self.current + 1) % self.frames.len();
        Ok(())
    }

    /// Waits for every frame in flight.
    pub fn wait_all(&self, device: &Device) -> Result<()> {
        let fences: Vec<_> = self.frames.iter().map(|f| f.fence).collect();
        // SAFETY: the fences belong to this device.
        unsafe { device.raw.wait_for_fences(&fences, true, u64::MAX) }.vk("vkWaitForFences", "frames in flight")
    }

    /// Destroys the frames.
    ///
    /// # Safety
    /// No frame may still execute (call [`FrameRing::wait_all`] first).
    pub unsafe fn destroy(&mut self, device: &Device) {
        if let Some((pool, _)) = self.timestamps.take() {
            // SAFETY: no frame executes (the caller's promise).
            unsafe { device.raw.destroy_query_pool(pool, None) };
        }
        for f in self.frames.drain(..) {
            unsafe {
                device.raw.destroy_fence(f.fence, None);
                device.raw.destroy_semaphore(f.acquire, None);
                device.raw.destroy_command_pool(f.pool, None);
            }
        }
    }
}

/// Writes `mark`'s timestamp into `cmd` at the slot's `queries` (none: not timing). Starts are
/// taken at the top of the pipe, ends once all earlier work has completed.
pub fn write_mark(device: &Device, cmd: vk::CommandBuffer, queries: Option<(vk::QueryPool, u32)>, mark: GpuMark) {
    let Some((pool, first)) = queries else { return };
    let stage = match mark {
        GpuMark::ShadowStart | GpuMark::MainStart => vk::PipelineStageFlags2::TOP_OF_PIPE,
        _ => vk::PipelineStageFlags2::ALL_COMMANDS,
    };
    // SAFETY: cmd is recording for the slot whose queries these are; they were reset (host)
    // after the slot's previous frame was read, and each mark is written once per frame.
    unsafe { device.raw.cmd_write_timestamp2(cmd, stage, pool, first + mark as u32) };
}

/// The frame's total and per-pass times from its marks' `(ticks, available)`.
fn pass_times(ticks: &[[u64; 2]; MARKS as usize], period: f64) -> Option<(Duration, GpuPassTimes)> {
    GpuPassTimes::from_marks(&ticks.map(|[t, available]| (available != 0).then_some((t as f64 * period) as u64)))
}

fn create_frame(device: &Device, i: usize) -> Result<FrameData> {
    let raw = &device.raw;
    let pool_info =
        vk::CommandPoolCreateInfo::default().queue_family_index(device.queue_family).flags(vk::CommandPoolCreateFlags::TRANSIENT);
    // SAFETY: valid create infos; the caller destroys a partially built ring.
    unsafe {
        let pool = raw.create_command_pool(&pool_info, None).vk("vkCreateCommandPool", "frame pool")?;
        device.set_name(pool, &format!("frame {i} pool"));
        let alloc =
            vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
        let cmd = match raw.allocate_command_buffers(&alloc) {
            Ok(c) => c[0],
            Err(r) => {
                raw.destroy_command_pool(pool, None);
                return Err(r).vk("vkAllocateCommandBuffers", "frame command buffer");
            }
        };
        device.set_name(cmd, &format!("frame {i} commands"));
        let acquire = match raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) {
            Ok(s) => s,
            Err(r) => {
                raw.destroy_command_pool(pool, None);
                return Err(r).vk("vkCreateSemaphore", "frame acquire semaphore");
            }
        };
        device.set_name(acquire, &format!("frame {i} acquire"));
        let fence = match raw.create_fence(&vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED), None) {
            Ok(f) => f,
            Err(r) => {
                raw.destroy_semaphore(acquire, None);
                raw.destroy_command_pool(pool, None);
                return Err(r).vk("vkCreateFence", "frame fence");
            }
        };
        device.set_name(fence, &format!("frame {i} fence"));
        Ok(FrameData { pool, cmd, acquire, fence, serial: 0, timed: false })
    }
}
