//! The Vulkan side of `Gfx`: the device, the frames in flight and the target a frame draws into.

use std::sync::Arc;

use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::gfx::{GfxDesc, Msaa, Recording, extent_of, srgb_to_linear};
use super::material::MaterialUniforms;
use super::resources::{Buffer, BufferGpu, Pipeline, PipelineGpu};
use super::scene::SceneRenderer;
use super::texture::{Texture, TextureGpu, TextureOptions};
use crate::backend::vulkan::barrier::{ImageState, image_barrier, transition};
use crate::backend::vulkan::descriptor::PooledSet;
use crate::backend::vulkan::target::begin_rendering;
use crate::backend::vulkan::{
    Acquire, Attachments, Device, FrameRing, FrameTarget, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget, Readback, Surface,
    Swapchain,
};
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

/// The Vulkan graphics context: device, frames in flight, render target.
pub(crate) struct VulkanGfx {
    // Declared first so they drop before the device: Drop waits and destroys explicitly.
    scene: Option<std::cell::RefCell<SceneRenderer>>,
    text: Option<std::cell::RefCell<super::text::TextRenderer>>,
    frames: FrameRing,
    target: Option<Target>,
    readback: Option<Readback>,
    samples: vk::SampleCountFlags,
    clear: [f32; 4],
    frames_submitted: u64,
    device: Arc<Device>,
}

impl VulkanGfx {
    /// A context rendering into an offscreen image of `desc.width × desc.height` pixels.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        let instance = Instance::new(&InstanceDesc { app_name: &desc.name, validation: desc.validation, surface_extensions: &[] })?;
        let device = Arc::new(Device::new(instance, None)?);
        let samples = sample_count(&device, desc.msaa)?;
        let extent = extent_of(desc.width, desc.height)?;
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
            let samples = sample_count(&device, desc.msaa)?;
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
        let frames = FrameRing::new(&device)?;
        let c = desc.clear_color;
        let clear = [srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), c[3]];
        let mut gfx = VulkanGfx {
            scene: None,
            text: None,
            frames,
            target: Some(target),
            readback: None,
            samples,
            clear,
            frames_submitted: 0,
            device,
        };
        let white = gfx.create_texture_rgba("white", 1, 1, &[255; 4], TextureOptions { mipmaps: false, ..Default::default() })?;
        let scene = SceneRenderer::new(gfx.device.clone(), gfx.color_format(), samples, white)?;
        gfx.scene = Some(std::cell::RefCell::new(scene));
        let atlas = super::text::builtin_atlas();
        let font_texture =
            gfx.create_texture_rgba("builtin font", atlas.width(), atlas.height(), atlas.as_raw(), super::text::ATLAS_OPTIONS)?;
        let text = super::text::TextRenderer::new(gfx.device.clone(), gfx.color_format(), samples, font_texture)?;
        gfx.text = Some(std::cell::RefCell::new(text));
        Ok(gfx)
    }

    /// The backend device (escape hatch to raw Vulkan).
    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        let e = self.extent();
        (e.width, e.height)
    }

    fn extent(&self) -> vk::Extent2D {
        match &self.target {
            Some(Target::Offscreen(o)) => o.color.extent,
            Some(Target::Window(w)) => w.swapchain.extent,
            None => vk::Extent2D::default(),
        }
    }

    /// The colour format pipelines must be made for.
    pub fn color_format(&self) -> vk::Format {
        match &self.target {
            Some(Target::Window(w)) => w.swapchain.format,
            _ => crate::backend::vulkan::COLOR_FORMAT,
        }
    }

    /// Samples per pixel of the target.
    pub fn samples(&self) -> vk::SampleCountFlags {
        self.samples
    }

    /// Frames submitted so far.
    pub fn frames_submitted(&self) -> u64 {
        self.frames_submitted
    }

    /// A GPU-only buffer holding `bytes` (`len` elements; checked by `Gfx`).
    pub fn create_buffer(&self, name: &str, usage: vk::BufferUsageFlags, bytes: &[u8], len: u32) -> Result<Buffer> {
        let raw = self.device.create_buffer_with_data(name, usage, bytes)?;
        Ok(Buffer { gpu: BufferGpu::Vulkan { raw: Some(raw), device: self.device.clone() }, len })
    }

    /// A graphics pipeline for this target. `color_format`, `depth_format` and `samples` of
    /// `desc` are replaced by the target's.
    pub fn create_pipeline(&self, desc: &GraphicsPipelineDesc<'_>) -> Result<Pipeline> {
        let desc = GraphicsPipelineDesc {
            color_format: self.color_format(),
            depth_format: crate::backend::vulkan::DEPTH_FORMAT,
            samples: self.samples,
            ..desc.clone()
        };
        let raw = self.device.create_graphics_pipeline(&desc)?;
        Ok(Pipeline { gpu: PipelineGpu::Vulkan { raw: Some(raw), device: self.device.clone() } })
    }

    /// A texture from RGBA8 pixels in memory (rows top-first).
    pub fn create_texture_rgba(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<Texture> {
        let image = self.device.create_texture(name, width, height, rgba, options.srgb, options.mipmaps)?;
        let sampler = match self.device.create_sampler(&format!("{name}.sampler"), options.linear, options.wrap.vk()) {
            Ok(s) => s,
            Err(e) => {
                self.device.defer_destroy(crate::backend::vulkan::Garbage::Image(image));
                return Err(e);
            }
        };
        let gpu = TextureGpu::Vulkan { image: Some(image), sampler, device: self.device.clone() };
        Ok(Texture { alpha: super::texture::TextureAlpha::of(rgba), gpu })
    }

    /// The 1×1 white texture materials without a map sample.
    pub fn white(&self) -> Result<Arc<Texture>> {
        Ok(self.scene()?.white.clone())
    }

    /// The descriptor set of a material: its uniform block and two maps.
    pub fn material_set(&self, name: &str, uniforms: &Buffer, diffuse: &Texture, specular: &Texture) -> Result<PooledSet> {
        let scene = self.scene()?;
        let set = self.device.descriptors.lock().unwrap_or_else(|e| e.into_inner()).allocate(
            &self.device,
            scene.material_layout,
            &format!("{name}.set"),
        )?;
        let buffer_info =
            [vk::DescriptorBufferInfo { buffer: uniforms.handle(), offset: 0, range: std::mem::size_of::<MaterialUniforms>() as u64 }];
        let (d, s) = ([diffuse.descriptor()], [specular.descriptor()]);
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_set(set.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&buffer_info),
            vk::WriteDescriptorSet::default()
                .dst_set(set.set)
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(&d),
            vk::WriteDescriptorSet::default()
                .dst_set(set.set)
                .dst_binding(2)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(&s),
        ];
        // SAFETY: the set is new and unused.
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
        Ok(set)
    }

    fn scene(&self) -> Result<std::cell::Ref<'_, SceneRenderer>> {
        self.scene.as_ref().map(|s| s.borrow()).ok_or_else(|| Error::InvalidArgument("the scene renderer is gone".into()))
    }

    /// Records the scene draws a pass collected (called when the pass finishes).
    pub(crate) fn record_scene(&self, cmd: vk::CommandBuffer, frame: &mut super::scene::SceneFrame) -> Result<()> {
        let Some(scene) = &self.scene else { return Ok(()) };
        scene.borrow_mut().record(cmd, self.frames.index(), frame)
    }

    /// The built-in 8 × 8 bitmap font (ASCII and Latin-1).
    pub fn builtin_font(&self) -> Result<Arc<super::text::Font>> {
        self.text.as_ref().map(|t| t.borrow().builtin.clone()).ok_or_else(|| Error::InvalidArgument("the text renderer is gone".into()))
    }

    /// The descriptor set a user font atlas is drawn with.
    pub fn atlas_set(&self, texture: &Texture, name: &str) -> Result<(PooledSet, Arc<Device>)> {
        let text = self.text.as_ref().ok_or_else(|| Error::InvalidArgument("the text renderer is gone".into()))?;
        text.borrow().atlas_set(texture, name)
    }

    /// Draw calls the text of the last frame took.
    pub fn text_draw_calls(&self) -> u32 {
        self.text.as_ref().map_or(0, |t| t.borrow().last_draws)
    }

    pub(crate) fn record_text(&self, cmd: vk::CommandBuffer, extent: vk::Extent2D, frame: &super::text::TextFrame) -> Result<()> {
        let Some(text) = &self.text else { return Ok(()) };
        text.borrow_mut().record(cmd, self.frames.index(), extent, frame)
    }

    /// Tells the context the window's new physical size (the swapchain follows on the next frame).
    pub fn resize(&mut self, width: u32, height: u32) {
        if let Some(Target::Window(w)) = &mut self.target {
            w.window_extent = vk::Extent2D { width, height };
            w.swapchain.mark_stale();
        }
    }

    /// Waits for a frame slot, acquires the target and begins rendering (cleared).
    /// `None`: nothing to draw into this frame (minimized window).
    pub(crate) fn begin_frame(&mut self) -> Result<Option<Recording>> {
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
        Ok(Some(Recording { cmd, target: frame_target, image_index }))
    }

    /// Ends rendering, submits (and presents). With `capture`, copies the frame to the CPU and
    /// returns it once the GPU has finished it.
    pub(crate) fn end_frame(&mut self, recording: Recording, capture: bool) -> Result<Option<image::RgbaImage>> {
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
                    // Read-backs are waited for right after their frame, so it is idle.
                    unsafe { old.destroy(&device) };
                }
                self.readback = Some(Readback::new(&device, "frame readback", extent, format)?);
            }
            if let Some(readback) = &self.readback {
                unsafe { readback.record_copy(&device, cmd, recording.target.image, state) };
            }
            state = ImageState::TransferSrc;
        }
        let fence = self.frames.current().fence;
        match (&mut self.target, recording.image_index) {
            (Some(Target::Window(w)), Some(index)) => {
                unsafe {
                    transition(
                        &device.raw,
                        cmd,
                        &[image_barrier(recording.target.image, vk::ImageAspectFlags::COLOR, state, ImageState::Present)],
                    )
                };
                let acquire = self.frames.current().acquire;
                let present = w.swapchain.present_semaphores[index as usize];
                self.frames.submit(&device, Some(acquire), Some(present))?;
                w.swapchain.present(&device, index)?;
            }
            (Some(Target::Offscreen(o)), _) => {
                o.color_state = state;
                self.frames.submit(&device, None, None)?;
            }
            _ => self.frames.submit(&device, None, None)?,
        }
        self.frames_submitted += 1;
        if !capture && self.frames_submitted > 1 {
            return Ok(None);
        }
        // The first frame is waited for too, so "first frame finished" is a measured time.
        unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.vk("vkWaitForFences", "captured frame")?;
        match (&self.readback, capture) {
            (Some(readback), true) => readback.to_rgba().map(Some),
            _ => Ok(None),
        }
    }

    /// Waits until the GPU has finished every submitted frame.
    pub fn wait_idle(&self) -> Result<()> {
        self.frames.wait_all(&self.device)?;
        self.device.wait_idle()
    }
}

impl Drop for VulkanGfx {
    fn drop(&mut self) {
        let device = self.device.clone();
        let _ = device.wait_idle();
        drop(self.scene.take());
        drop(self.text.take());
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

fn sample_count(device: &Device, msaa: Msaa) -> Result<vk::SampleCountFlags> {
    match msaa {
        Msaa::X1 => Ok(vk::SampleCountFlags::TYPE_1),
        Msaa::X4 if device.features.msaa_4x => Ok(vk::SampleCountFlags::TYPE_4),
        Msaa::X4 => Err(Error::InvalidArgument(format!("{} does not support 4x MSAA for colour and depth", device.name()))),
    }
}
