//! `Gfx`: the device, the frames in flight and the target a frame draws into.

use std::path::Path;
use std::sync::Arc;

use ash::vk;
use bytemuck::Pod;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::material::{Material, MaterialDesc, MaterialUniforms};
use super::mesh::{Mesh, next_id, vertex_streams};
use super::mesh_data::MeshData;
use super::resources::{Buffer, Pipeline};
use super::scene::SceneRenderer;
use super::texture::{Texture, TextureOptions};
use crate::backend::vulkan::barrier::{ImageState, image_barrier, transition};
use crate::backend::vulkan::target::begin_rendering;
use crate::backend::vulkan::{
    Acquire, Attachments, Device, FrameRing, FrameTarget, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget, PresentMode,
    Readback, Surface, Swapchain, ValidationCounts, ValidationMode,
};
use crate::error::{Error, Result, VkResultExt};

/// Samples per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Msaa {
    /// No multisampling.
    #[default]
    X1,
    /// 4× multisampling, resolved at the end of the pass.
    X4,
}

/// What [`Gfx`] is created with (the app layer fills it from `Settings`).
#[derive(Debug, Clone)]
pub struct GfxDesc {
    /// Application name (instance, debug names).
    pub name: String,
    /// Target size in pixels (headless) or the window's initial physical size.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Multisampling.
    pub msaa: Msaa,
    /// Clear colour, sRGB (as colour pickers show it), alpha linear.
    pub clear_color: [f32; 4],
    /// Windowed presentation.
    pub present_mode: PresentMode,
    /// Validation policy.
    pub validation: ValidationMode,
}

impl Default for GfxDesc {
    fn default() -> Self {
        GfxDesc {
            name: "lucerna".into(),
            width: 800,
            height: 600,
            msaa: Msaa::X1,
            clear_color: [0.0, 0.0, 0.0, 1.0],
            present_mode: PresentMode::Vsync,
            validation: ValidationMode::Auto,
        }
    }
}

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

/// A frame being recorded: what `Gfx::begin_frame` hands to `Gfx::end_frame`.
pub(crate) struct Recording {
    pub cmd: vk::CommandBuffer,
    pub target: FrameTarget,
    image_index: Option<u32>,
}

/// The graphics context: device, frames in flight, render target. Create resources with it.
pub struct Gfx {
    // Declared first so they drop before the device: Drop waits and destroys explicitly.
    cache: std::cell::RefCell<std::collections::HashMap<String, std::sync::Weak<dyn std::any::Any + Send + Sync>>>,
    scene: Option<std::cell::RefCell<SceneRenderer>>,
    spare_scene_frame: std::cell::RefCell<super::scene::SceneFrame>,
    text: Option<std::cell::RefCell<super::text::TextRenderer>>,
    spare_text_frame: std::cell::RefCell<super::text::TextFrame>,
    frames: FrameRing,
    target: Option<Target>,
    readback: Option<Readback>,
    samples: vk::SampleCountFlags,
    clear: [f32; 4],
    frames_submitted: u64,
    device: Arc<Device>,
}

impl Gfx {
    /// A context rendering into an offscreen image of `desc.width × desc.height` pixels.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        let instance = Instance::new(&InstanceDesc { app_name: &desc.name, validation: desc.validation, surface_extensions: &[] })?;
        let device = Arc::new(Device::new(instance, None)?);
        let samples = sample_count(&device, desc.msaa)?;
        let extent = extent_of(desc.width, desc.height)?;
        let offscreen = OffscreenTarget::new(&device, "offscreen", extent, samples)?;
        Gfx::assemble(device, Target::Offscreen(offscreen), samples, desc)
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
            Ok((samples, swapchain, attachments)) => Gfx::assemble(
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
        let mut gfx = Gfx {
            cache: Default::default(),
            scene: None,
            spare_scene_frame: Default::default(),
            text: None,
            spare_text_frame: Default::default(),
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
        let font_texture = gfx.create_texture(
            "builtin font",
            &atlas,
            TextureOptions { srgb: true, mipmaps: false, linear: false, wrap: super::texture::Wrap::Clamp },
        )?;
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

    /// This context's validation counts (zero when validation is off).
    pub fn validation_counts(&self) -> ValidationCounts {
        self.device.validation_counts()
    }

    /// Frames submitted so far.
    pub fn frames_submitted(&self) -> u64 {
        self.frames_submitted
    }

    /// A GPU-only vertex buffer holding `vertices` (uploaded through a staging buffer).
    pub fn create_vertex_buffer<T: Pod>(&self, name: &str, vertices: &[T]) -> Result<Buffer> {
        self.create_buffer(name, vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(vertices), vertices.len())
    }

    /// A GPU-only `u32` index buffer.
    pub fn create_index_buffer(&self, name: &str, indices: &[u32]) -> Result<Buffer> {
        self.create_buffer(name, vk::BufferUsageFlags::INDEX_BUFFER, bytemuck::cast_slice(indices), indices.len())
    }

    fn create_buffer(&self, name: &str, usage: vk::BufferUsageFlags, bytes: &[u8], len: usize) -> Result<Buffer> {
        if bytes.is_empty() {
            return Err(Error::InvalidArgument(format!("buffer {name}: no data (a buffer needs at least one element)")));
        }
        let len = u32::try_from(len).map_err(|_| Error::InvalidArgument(format!("buffer {name}: {len} elements exceed u32")))?;
        let raw = self.device.create_buffer_with_data(name, usage, bytes)?;
        Ok(Buffer { raw: Some(raw), device: self.device.clone(), len })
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
        Ok(Pipeline { raw: Some(raw), device: self.device.clone() })
    }

    /// Uploads a mesh (attributes present in `data` only). The data is validated first.
    pub fn create_mesh(&self, name: &str, data: &MeshData) -> Result<Mesh> {
        data.validate(name)?;
        if data.indices.is_empty() {
            return Err(Error::InvalidArgument(format!("mesh {name}: no indices")));
        }
        let (bytes, offsets) = vertex_streams(data);
        let vertices =
            self.create_buffer(&format!("{name}.vertices"), vk::BufferUsageFlags::VERTEX_BUFFER, &bytes, data.positions.len())?;
        let indices = self.create_index_buffer(&format!("{name}.indices"), &data.indices)?;
        Ok(Mesh {
            vertices,
            indices,
            offsets,
            index_count: data.indices.len() as u32,
            topology: data.topology,
            bounds: data.bounds(),
            id: next_id(),
        })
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
        Ok(Texture { alpha: super::texture::TextureAlpha::of(rgba), image: Some(image), sampler, device: self.device.clone() })
    }

    /// A texture from a decoded image.
    pub fn create_texture(&self, name: &str, image: &image::RgbaImage, options: TextureOptions) -> Result<Texture> {
        self.create_texture_rgba(name, image.width(), image.height(), image.as_raw(), options)
    }

    /// A material (its uniform block and descriptor set).
    pub fn create_material(&self, name: &str, desc: &MaterialDesc) -> Result<Material> {
        let scene = self.scene()?;
        let uniforms = MaterialUniforms::from_desc(desc);
        let ubo =
            self.create_buffer(&format!("{name}.uniforms"), vk::BufferUsageFlags::UNIFORM_BUFFER, bytemuck::bytes_of(&uniforms), 1)?;
        let diffuse = desc.diffuse_map.clone().unwrap_or_else(|| scene.white.clone());
        let specular = desc.specular_map.clone().unwrap_or_else(|| scene.white.clone());
        let set = self.device.descriptors.lock().unwrap_or_else(|e| e.into_inner()).allocate(
            &self.device,
            scene.material_layout,
            &format!("{name}.set"),
        )?;
        let buffer_info =
            [vk::DescriptorBufferInfo { buffer: ubo.handle(), offset: 0, range: std::mem::size_of::<MaterialUniforms>() as u64 }];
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
        Ok(Material {
            set: Some(set),
            _uniforms: ubo,
            _textures: vec![diffuse, specular],
            alpha: desc.alpha,
            double_sided: desc.double_sided,
            id: next_id(),
            device: self.device.clone(),
        })
    }

    /// The asset cache: the live `T` stored under `key`, or a new one from `make` (kept weakly:
    /// when every user drops it, the next request makes it again).
    pub fn cached<T: std::any::Any + Send + Sync>(&self, key: &str, make: impl FnOnce() -> Result<T>) -> Result<Arc<T>> {
        if let Some(hit) = self.cache.borrow().get(key).and_then(|w| w.upgrade()).and_then(|a| a.downcast::<T>().ok()) {
            return Ok(hit);
        }
        let value = Arc::new(make()?);
        let erased: Arc<dyn std::any::Any + Send + Sync> = value.clone();
        let mut cache = self.cache.borrow_mut();
        cache.retain(|_, w| w.strong_count() > 0);
        cache.insert(key.to_string(), Arc::downgrade(&erased));
        Ok(value)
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

    /// Loads a bitmap font from a PNG atlas and its grid; cells outside the image are an error.
    pub fn load_font(&self, path: impl AsRef<Path>, layout: super::text::GridLayout) -> Result<super::text::Font> {
        let text = self.text.as_ref().ok_or_else(|| Error::InvalidArgument("the text renderer is gone".into()))?;
        text.borrow().load_font(self, path.as_ref(), layout)
    }

    /// A bitmap font from an atlas image in memory (coverage in alpha) and its grid.
    pub fn font_from_image(&self, name: &str, image: &image::RgbaImage, layout: super::text::GridLayout) -> Result<super::text::Font> {
        let text = self.text.as_ref().ok_or_else(|| Error::InvalidArgument("the text renderer is gone".into()))?;
        text.borrow().font_from_image(self, name, image, layout)
    }

    /// Draw calls the text of the last frame took.
    pub fn text_draw_calls(&self) -> u32 {
        self.text.as_ref().map_or(0, |t| t.borrow().last_draws)
    }

    pub(crate) fn record_text(&self, cmd: vk::CommandBuffer, extent: vk::Extent2D, frame: &super::text::TextFrame) -> Result<()> {
        let Some(text) = &self.text else { return Ok(()) };
        text.borrow_mut().record(cmd, self.frames.index(), extent, frame)
    }

    pub(crate) fn take_text_frame(&self) -> super::text::TextFrame {
        std::mem::take(&mut *self.spare_text_frame.borrow_mut())
    }

    pub(crate) fn recycle_text_frame(&self, mut frame: super::text::TextFrame) {
        frame.clear();
        *self.spare_text_frame.borrow_mut() = frame;
    }

    /// The scene frame a pass fills (last frame's, emptied: its allocations are reused).
    pub(crate) fn take_scene_frame(&self) -> super::scene::SceneFrame {
        std::mem::take(&mut *self.spare_scene_frame.borrow_mut())
    }

    pub(crate) fn recycle_scene_frame(&self, mut frame: super::scene::SceneFrame) {
        frame.clear();
        *self.spare_scene_frame.borrow_mut() = frame;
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

impl Drop for Gfx {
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

/// Writes an RGBA8 image as a PNG (sRGB, alpha forced to 255), naming the file on failure.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<()> {
    let mut opaque = image.clone();
    for px in opaque.pixels_mut() {
        px.0[3] = 255;
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    opaque.save_with_format(path, image::ImageFormat::Png).map_err(|source| Error::Image { path: path.to_path_buf(), source })
}

fn sample_count(device: &Device, msaa: Msaa) -> Result<vk::SampleCountFlags> {
    match msaa {
        Msaa::X1 => Ok(vk::SampleCountFlags::TYPE_1),
        Msaa::X4 if device.features.msaa_4x => Ok(vk::SampleCountFlags::TYPE_4),
        Msaa::X4 => Err(Error::InvalidArgument(format!("{} does not support 4x MSAA for colour and depth", device.name()))),
    }
}

fn extent_of(width: u32, height: u32) -> Result<vk::Extent2D> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(Error::InvalidArgument(format!("target size {width}x{height}: each side must be 1..=16384 pixels")));
    }
    Ok(vk::Extent2D { width, height })
}

/// The sRGB transfer function, inverse (IEC 61966-2-1).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}
