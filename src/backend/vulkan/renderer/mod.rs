//! The Vulkan implementation of the renderer boundary ([`Backend`]): the device, the frames in
//! flight, the target a frame draws into (offscreen image or swapchain), and the scene and
//! text batches recorded with the built-in shaders.

mod debug_draw;
mod map;
mod scene;
mod shadow;
mod stream;
mod text;
mod ui;

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use debug_draw::DebugRenderer;
pub use map::TargetFormat;
use scene::SceneRenderer;
use text::TextRenderer;
use ui::UiRenderer;

use super::barrier::{ImageState, image_barrier, transition};
use super::target::begin_rendering;
use super::{
    Acquire, Attachments, COLOR_FORMAT, Device, FrameRing, FrameTarget, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget,
    Owned, RawImage, RawPipeline, Readback, Surface, Swapchain,
};
use crate::backend::batch::{DebugBatch, InstanceArena, MaterialBinding, SceneBatch, TextBatch, TextureHandle, UiBatch};
use crate::backend::desc::{BufferUsage, GfxDesc, PipelineDesc, TextureOptions, check_size};
use crate::backend::object::{GpuBinding, GpuBuffer, GpuPipeline, GpuTexture};
use crate::backend::validation::ValidationCounter;
use crate::backend::{Backend, BackendKind, CustomDraw, MAX_VERTEX_BUFFERS};
use crate::error::{Error, Result, VkResultExt};

enum Target {
    Offscreen(OffscreenTarget),
    Window(WindowTarget),
}

struct WindowTarget {
    surface: Surface,
    swapchain: Swapchain,
    attachments: Attachments,
    window_extent: vk::Extent2D,
}

/// The frame being recorded, between `begin_frame` and `end_frame`.
struct Recording {
    cmd: vk::CommandBuffer,
    target: FrameTarget,
    image_index: Option<u32>,
}

/// The Vulkan graphics context: device, frames in flight, render target, renderers.
pub struct VulkanGfx {
    // Declared first: their objects are `Owned` (deferred) and go before the device.
    scene: RefCell<SceneRenderer>,
    text: RefCell<TextRenderer>,
    debug: RefCell<DebugRenderer>,
    ui: RefCell<UiRenderer>,
    frames: FrameRing,
    target: Option<Target>,
    readback: Option<Readback>,
    samples: vk::SampleCountFlags,
    clear: [f32; 4],
    frames_submitted: u64,
    recording: Option<Recording>,
    /// The user pipeline bound last in this frame (user draws skip rebinding it).
    bound: Cell<vk::Pipeline>,
    /// This frame's instance arena has been handed out.
    arena_given: Cell<bool>,
    device: Arc<Device>,
}

impl VulkanGfx {
    /// A context rendering into an offscreen image of `desc.width × desc.height` pixels.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        check_size(desc.width, desc.height)?;
        let instance = Instance::new(&InstanceDesc { app_name: &desc.name, validation: desc.validation, surface_extensions: &[] })?;
        let device = Arc::new(Device::new(instance, None)?);
        let samples = map::samples(&device, desc.msaa)?;
        let extent = vk::Extent2D { width: desc.width, height: desc.height };
        let offscreen = OffscreenTarget::new(&device, "offscreen", extent, samples)?;
        VulkanGfx::assemble(device, Target::Offscreen(offscreen), samples, desc)
    }

    /// A context presenting to `window`, whose physical size is `desc.width × desc.height`.
    pub fn windowed(desc: &GfxDesc, window: &(impl HasDisplayHandle + HasWindowHandle)) -> Result<Self> {
        let display = window.display_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let extensions = ash_window::enumerate_required_extensions(display).vk("ash_window::enumerate_required_extensions", "window")?;
        let instance = Instance::new(&InstanceDesc { app_name: &desc.name, validation: desc.validation, surface_extensions: extensions })?;
        // SAFETY: the window outlives the surface (the app layer drops Gfx before the window).
        let surface = unsafe { ash_window::create_surface(&instance.entry, &instance.raw, display, handle, None) }
            .vk("vkCreate*SurfaceKHR", "window surface")?;
        let loader = ash::khr::surface::Instance::new(&instance.entry, &instance.raw);
        let device = Arc::new(Device::new(instance, Some(surface))?);
        let surface = Surface { loader, handle: surface };
        let window_extent = vk::Extent2D { width: desc.width, height: desc.height };
        let built = (|| {
            let samples = map::samples(&device, desc.msaa)?;
            let swapchain = Swapchain::new(&device, &surface, window_extent, desc.present_mode)?;
            let attachments_extent = vk::Extent2D { width: swapchain.extent.width.max(1), height: swapchain.extent.height.max(1) };
            let attachments = Attachments::new(&device, "window", attachments_extent, swapchain.format, samples)?;
            Ok((samples, swapchain, attachments))
        })();
        match built {
            Ok((samples, swapchain, attachments)) => VulkanGfx::assemble(
                device.clone(),
                Target::Window(WindowTarget { surface, swapchain, attachments, window_extent }),
                samples,
                desc,
            ),
            Err(e) => {
                // SAFETY: nothing was submitted.
                unsafe { surface.destroy() };
                Err(e)
            }
        }
    }

    fn assemble(device: Arc<Device>, target: Target, samples: vk::SampleCountFlags, desc: &GfxDesc) -> Result<Self> {
        let color = match &target {
            Target::Window(w) => w.swapchain.format,
            Target::Offscreen(_) => COLOR_FORMAT,
        };
        let format = TargetFormat { color, samples };
        let scene = SceneRenderer::new(device.clone(), format)?;
        let text = TextRenderer::new(device.clone(), format)?;
        let debug = DebugRenderer::new(device.clone(), format)?;
        let ui = UiRenderer::new(device.clone(), text.set_layout(), format)?;
        let frames = FrameRing::with_timing(&device, desc.gpu_timing)?;
        Ok(VulkanGfx {
            scene: RefCell::new(scene),
            text: RefCell::new(text),
            debug: RefCell::new(debug),
            ui: RefCell::new(ui),
            frames,
            target: Some(target),
            readback: None,
            samples,
            clear: crate::color::linear_clear(desc.clear_color),
            frames_submitted: 0,
            recording: None,
            bound: Cell::new(vk::Pipeline::null()),
            arena_given: Cell::new(false),
            device,
        })
    }

    /// The device (the raw-Vulkan escape hatch).
    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    /// Samples per pixel of the target's attachments.
    pub fn samples(&self) -> vk::SampleCountFlags {
        self.samples
    }

    /// The colour format of the target (pipelines are made for it).
    pub fn color_format(&self) -> vk::Format {
        match &self.target {
            Some(Target::Window(w)) => w.swapchain.format,
            _ => COLOR_FORMAT,
        }
    }

    /// The frame being recorded: its command buffer (inside dynamic rendering) and target.
    /// The caller may record anything; user draws rebind their pipeline afterwards.
    pub fn recording(&self) -> Option<(vk::CommandBuffer, &FrameTarget)> {
        self.bound.set(vk::Pipeline::null());
        self.recording.as_ref().map(|r| (r.cmd, &r.target))
    }

    fn extent(&self) -> vk::Extent2D {
        match &self.target {
            Some(Target::Offscreen(o)) => o.color.extent,
            Some(Target::Window(w)) => w.swapchain.extent,
            None => vk::Extent2D::default(),
        }
    }

    fn cmd(&self, what: &str) -> Result<vk::CommandBuffer> {
        self.recording.as_ref().map(|r| r.cmd).ok_or_else(|| Error::InvalidArgument(format!("{what} outside a frame")))
    }
}

impl Backend for VulkanGfx {
    fn kind(&self) -> BackendKind {
        BackendKind::Vulkan
    }

    fn size(&self) -> (u32, u32) {
        let e = self.extent();
        (e.width, e.height)
    }

    fn validation(&self) -> Arc<ValidationCounter> {
        self.device.validation_counter()
    }

    fn frames_submitted(&self) -> u64 {
        self.frames_submitted
    }

    fn create_buffer(&self, name: &str, usage: BufferUsage, bytes: &[u8]) -> Result<GpuBuffer> {
        let raw = self.device.create_buffer_with_data(name, map::usage(usage), bytes)?;
        let (handle, size) = (raw.handle.as_raw(), raw.size);
        Ok(GpuBuffer { handle, size, object: Box::new(Owned::new(&self.device, raw)) })
    }

    fn create_texture(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<GpuTexture> {
        let image: Owned<RawImage> =
            Owned::new(&self.device, self.device.create_texture(name, width, height, rgba, options.srgb, options.mipmaps)?);
        let sampler = Owned::new(
            &self.device,
            self.device.create_sampler(&format!("{name}.sampler"), options.linear, map::wrap(options.wrap), options.anisotropy)?,
        );
        let handle = TextureHandle { image: image.view.as_raw(), sampler: sampler.as_raw() };
        let mip_levels = image.mip_levels;
        Ok(GpuTexture { handle, width, height, mip_levels, object: Box::new((image, sampler)) })
    }

    fn create_cube_texture(&self, name: &str, size: u32, faces: &[u8], options: TextureOptions) -> Result<GpuTexture> {
        let image: Owned<RawImage> =
            Owned::new(&self.device, self.device.create_cube_texture(name, size, faces, options.srgb, options.mipmaps)?);
        let sampler = Owned::new(
            &self.device,
            self.device.create_sampler(&format!("{name}.sampler"), options.linear, map::wrap(options.wrap), options.anisotropy)?,
        );
        let handle = TextureHandle { image: image.view.as_raw(), sampler: sampler.as_raw() };
        let mip_levels = image.mip_levels;
        Ok(GpuTexture { handle, width: size, height: size, mip_levels, object: Box::new((image, sampler)) })
    }

    fn create_pipeline(&self, desc: &PipelineDesc<'_>) -> Result<GpuPipeline> {
        let raw = self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
            name: desc.name,
            vertex_spirv: desc.vertex_spirv,
            fragment_spirv: desc.fragment_spirv,
            vertex_layout: desc.vertex_layout.clone(),
            state: desc.state(),
            push_constant_size: desc.push_constant_size,
            specialization: desc.specialization,
            color_format: self.color_format(),
            samples: self.samples,
            ..Default::default()
        })?;
        Ok(GpuPipeline {
            name: desc.name.to_string(),
            push_constant_size: desc.push_constant_size,
            object: Box::new(Owned::new(&self.device, raw)),
        })
    }

    fn create_material_binding(&self, name: &str, material: &MaterialBinding) -> Result<GpuBinding> {
        let set = self.scene.borrow().material_set(name, material)?;
        Ok(GpuBinding { handle: set.set.as_raw(), object: Some(Box::new(set)) })
    }

    fn create_atlas_binding(&self, name: &str, atlas: &TextureHandle) -> Result<GpuBinding> {
        let set = self.text.borrow().atlas_set(&format!("{name}.set"), atlas)?;
        Ok(GpuBinding { handle: set.set.as_raw(), object: Some(Box::new(set)) })
    }

    fn resize(&mut self, width: u32, height: u32) {
        if let Some(Target::Window(w)) = &mut self.target {
            w.window_extent = vk::Extent2D { width, height };
            w.swapchain.mark_stale();
        }
    }

    fn begin_frame(&mut self) -> Result<Option<(u32, u32)>> {
        let device = self.device.clone();
        let acquire_semaphore = self.frames.wait_current(&device)?.acquire;
        let Some(target) = self.target.as_mut() else { return Ok(None) };
        let (frame_target, from, image_index) = match target {
            Target::Offscreen(o) => (o.frame_target(), o.color_state, None),
            Target::Window(w) => {
                let mut recreations = 0;
                let index = loop {
                    match w.swapchain.acquire(&device, &w.surface, w.window_extent, acquire_semaphore)? {
                        Acquire::Ready(i) => break i,
                        Acquire::Skip => return Ok(None),
                        // A surface that keeps changing under us: try again next frame.
                        Acquire::Resized if recreations >= 2 => return Ok(None),
                        Acquire::Resized => {
                            recreations += 1;
                            // The swapchain recreation idled the device: the old attachments are free.
                            let extent = w.swapchain.extent;
                            let fresh = Attachments::new(&device, "window", extent, w.swapchain.format, self.samples)?;
                            let old = std::mem::replace(&mut w.attachments, fresh);
                            // SAFETY: the device is idle (see above).
                            unsafe { old.destroy(&device) };
                        }
                    }
                };
                let i = index as usize;
                let ft = FrameTarget {
                    image: w.swapchain.images[i],
                    view: w.swapchain.views[i],
                    format: w.swapchain.format,
                    extent: w.swapchain.extent,
                };
                (ft, ImageState::Present, Some(index))
            }
        };
        let cmd = self.frames.begin(&device)?;
        let attachments = match target {
            Target::Offscreen(o) => &mut o.attachments,
            Target::Window(w) => &mut w.attachments,
        };
        // SAFETY: cmd is recording; `from` is the state the image was left in.
        unsafe { begin_rendering(&device, cmd, &frame_target, attachments, from, self.clear) };
        self.bound.set(vk::Pipeline::null());
        self.arena_given.set(false);
        let size = (frame_target.extent.width, frame_target.extent.height);
        self.recording = Some(Recording { cmd, target: frame_target, image_index });
        Ok(Some(size))
    }

    fn draw(&self, draw: &CustomDraw<'_>) -> Result<()> {
        let cmd = self.cmd("a draw")?;
        let Some(pipeline) = draw.pipeline.object.downcast_ref::<Owned<RawPipeline>>() else {
            return Err(Error::InvalidArgument(format!("pipeline {} was made by another backend", draw.pipeline.name)));
        };
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; the pipeline and buffers outlive the frame
        // (deferred destruction).
        unsafe {
            if self.bound.get() != pipeline.handle {
                raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
                self.bound.set(pipeline.handle);
            }
            let n = draw.vertex_buffers.len().min(MAX_VERTEX_BUFFERS);
            if n > 0 {
                let mut handles = [vk::Buffer::null(); MAX_VERTEX_BUFFERS];
                for (slot, &buffer) in handles.iter_mut().zip(draw.vertex_buffers) {
                    *slot = vk::Buffer::from_raw(buffer);
                }
                raw.cmd_bind_vertex_buffers(cmd, 0, &handles[..n], &[0; MAX_VERTEX_BUFFERS][..n]);
            }
            if !draw.constants.is_empty() {
                let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
                raw.cmd_push_constants(cmd, pipeline.layout, stages, 0, draw.constants);
            }
            let count = draw.range.len() as u32;
            match draw.index_buffer {
                Some(indices) => {
                    raw.cmd_bind_index_buffer(cmd, vk::Buffer::from_raw(indices), 0, vk::IndexType::UINT32);
                    raw.cmd_draw_indexed(cmd, count, 1, draw.range.start, 0, 0);
                }
                None => raw.cmd_draw(cmd, count, 1, draw.range.start, 0),
            }
        }
        Ok(())
    }

    fn instance_arena(&self) -> Option<InstanceArena> {
        // Only inside a frame (its slot's fence has been waited: the GPU is done with the
        // memory), and once: a second arena would write over the first's instances.
        if self.recording.is_none() || self.arena_given.replace(true) {
            return None;
        }
        self.scene.borrow_mut().instance_arena(self.frames.index())
    }

    fn draw_scene(&self, batch: &mut SceneBatch) -> Result<()> {
        let cmd = self.cmd("the scene")?;
        self.bound.set(vk::Pipeline::null());
        let recorded = self.scene.borrow_mut().record(cmd, self.frames.index(), batch, self.frames.timing_queries());
        self.frames.mark(&self.device, cmd, crate::backend::batch::GpuMark::SceneEnd);
        recorded
    }

    fn warm_scene(&self, batch: &mut SceneBatch) -> Result<usize> {
        self.scene.borrow_mut().warm(batch)
    }

    fn scene_pipeline_count(&self) -> usize {
        self.scene.borrow().pipeline_count()
    }

    fn gpu_pass_times(&self) -> Option<crate::backend::batch::GpuPassTimes> {
        self.frames.gpu_times()
    }

    fn gpu_frame_time(&self) -> Option<std::time::Duration> {
        self.frames.gpu_time()
    }

    fn draw_debug(&self, batch: &DebugBatch) -> Result<u32> {
        let cmd = self.cmd("debug draw")?;
        self.bound.set(vk::Pipeline::null());
        self.debug.borrow_mut().record(cmd, self.frames.index(), batch)
    }

    fn point_size_range(&self) -> (f32, f32) {
        self.device.features.point_size_range
    }

    fn rebuild_builtin_pipelines(&self) -> Result<()> {
        self.bound.set(vk::Pipeline::null());
        self.scene.borrow_mut().forget_pipelines();
        self.text.borrow_mut().rebuild()?;
        self.ui.borrow_mut().rebuild()?;
        self.debug.borrow_mut().rebuild()
    }

    fn draw_ui(&self, batch: &UiBatch) -> Result<u32> {
        let cmd = self.cmd("ui")?;
        let extent = self.recording.as_ref().map(|r| r.target.extent).unwrap_or_default();
        self.bound.set(vk::Pipeline::null());
        self.ui.borrow_mut().record(cmd, self.frames.index(), extent, batch)
    }

    fn draw_text(&self, batch: &TextBatch) -> Result<u32> {
        let cmd = self.cmd("text")?;
        let extent = self.recording.as_ref().map(|r| r.target.extent).unwrap_or_default();
        self.bound.set(vk::Pipeline::null());
        self.text.borrow_mut().record(cmd, self.frames.index(), extent, batch)
    }

    fn end_frame(&mut self, capture: bool) -> Result<Option<image::RgbaImage>> {
        let Some(recording) = self.recording.take() else {
            return Err(Error::InvalidArgument("end_frame without begin_frame".into()));
        };
        let device = self.device.clone();
        let cmd = recording.cmd;
        // SAFETY: cmd is recording inside the rendering begun by begin_frame.
        unsafe { device.raw.cmd_end_rendering(cmd) };
        let mut state = ImageState::ColorAttachment;
        let copyable = match &self.target {
            Some(Target::Window(w)) => w.swapchain.copyable,
            _ => true,
        };
        if capture && !copyable {
            log::warn!("this surface's images cannot be copied (no TRANSFER_SRC usage): screenshot skipped");
        }
        let capture = capture && copyable;
        if capture {
            let extent = recording.target.extent;
            let format = recording.target.format;
            let reuse = self.readback.as_ref().is_some_and(|r| r.extent == extent && r.format == format);
            if !reuse {
                if let Some(old) = self.readback.take() {
                    // SAFETY: read-backs are waited for right after their frame, so it is idle.
                    unsafe { old.destroy(&device) };
                }
                self.readback = Some(Readback::new(&device, "frame readback", extent, format)?);
            }
            if let Some(readback) = &self.readback {
                // SAFETY: cmd is recording outside rendering; the read-back matches the image.
                unsafe { readback.record_copy(&device, cmd, recording.target.image, state) };
            }
            state = ImageState::TransferSrc;
        }
        let fence = self.frames.current().fence;
        let shadows = self.scene.borrow_mut().take_shadow_commands(self.frames.index());
        match (&mut self.target, recording.image_index) {
            (Some(Target::Window(w)), Some(index)) => {
                // SAFETY: cmd is recording; the image is in `state`.
                unsafe {
                    transition(
                        &device.raw,
                        cmd,
                        &[image_barrier(recording.target.image, vk::ImageAspectFlags::COLOR, state, ImageState::Present)],
                    )
                };
                let acquire = self.frames.current().acquire;
                let present = w.swapchain.present_semaphores[index as usize];
                self.frames.submit_after(&device, Some(acquire), Some(present), shadows)?;
                w.swapchain.present(&device, index)?;
            }
            (Some(Target::Offscreen(o)), _) => {
                o.color_state = state;
                self.frames.submit_after(&device, None, None, shadows)?;
            }
            _ => self.frames.submit_after(&device, None, None, shadows)?,
        }
        self.frames_submitted += 1;
        if !capture {
            return Ok(None);
        }
        // SAFETY: the fence belongs to this device.
        unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.vk("vkWaitForFences", "captured frame")?;
        match &self.readback {
            Some(readback) => readback.to_rgba().map(Some),
            None => Ok(None),
        }
    }

    fn wait_idle(&self) -> Result<()> {
        self.frames.wait_all(&self.device)?;
        self.device.wait_idle()
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

impl Drop for VulkanGfx {
    fn drop(&mut self) {
        let device = self.device.clone();
        let _ = device.wait_idle();
        // SAFETY: the device is idle.
        unsafe {
            self.frames.destroy(&device);
            if let Some(r) = self.readback.take() {
                r.destroy(&device);
            }
            match self.target.take() {
                Some(Target::Offscreen(o)) => o.destroy(&device),
                Some(Target::Window(mut w)) => {
                    w.attachments.destroy(&device);
                    w.swapchain.destroy(&device);
                    w.surface.destroy();
                }
                None => {}
            }
        }
    }
}
