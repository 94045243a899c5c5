//! `Gfx`: the graphics context users create resources with. It holds one backend (Vulkan, or
//! OpenGL with the `opengl` feature) chosen when it is made; everything above it is shared.

use std::path::Path;
use std::sync::Arc;

use ash::vk;
use bytemuck::Pod;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::binding::MaterialBinding;
use super::material::{Material, MaterialDesc, MaterialUniforms};
use super::mesh::{Mesh, next_id, vertex_streams};
use super::mesh_data::MeshData;
use super::resources::{Buffer, Pipeline};
use super::scene::SceneFrame;
use super::text::{ATLAS_OPTIONS, Font, GridLayout, TextFrame};
use super::texture::{Texture, TextureOptions};
use super::vulkan_gfx::VulkanGfx;
#[cfg(feature = "opengl")]
use crate::backend::gl::GlGfx;
use crate::backend::select::{self, BackendKind};
use crate::backend::vulkan::{Device, FrameTarget, GraphicsPipelineDesc, PresentMode, ValidationCounter, ValidationCounts, ValidationMode};
use crate::error::{Error, Result};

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
    /// Validation policy (the GL backend's debug output follows it too).
    pub validation: ValidationMode,
    /// The backend to use; `None` picks one (see [`crate::backend::select`]). `LUCERNA_BACKEND` overrides it.
    pub backend: Option<BackendKind>,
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
            backend: None,
        }
    }
}

/// A frame being recorded: what `Gfx::begin_frame` hands to `Gfx::end_frame`. On GL the
/// command buffer is null (GL draws as it goes) and the target carries only its size.
pub(crate) struct Recording {
    pub cmd: vk::CommandBuffer,
    pub target: FrameTarget,
    pub image_index: Option<u32>,
}

/// The backend a `Gfx` drives.
pub(crate) enum Core {
    Vulkan(Box<VulkanGfx>),
    #[cfg(feature = "opengl")]
    Gl(Box<GlGfx>),
}

type Cache = std::cell::RefCell<std::collections::HashMap<String, std::sync::Weak<dyn std::any::Any + Send + Sync>>>;

/// The graphics context: device, frames in flight, render target. Create resources with it.
pub struct Gfx {
    // Declared first so cached assets and batches drop before the backend.
    cache: Cache,
    spare_scene_frame: std::cell::RefCell<SceneFrame>,
    spare_text_frame: std::cell::RefCell<TextFrame>,
    pub(crate) core: Core,
}

impl Gfx {
    /// A context rendering into an offscreen image of `desc.width × desc.height` pixels.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        let forced = select::requested(desc.backend)?;
        let (_, core) = select::choose(forced, cfg!(feature = "opengl"), |kind| match kind {
            BackendKind::Vulkan => VulkanGfx::headless(desc).map(|v| Core::Vulkan(Box::new(v))),
            #[cfg(feature = "opengl")]
            BackendKind::Gl => GlGfx::headless(desc).map(|g| Core::Gl(Box::new(g))),
            #[cfg(not(feature = "opengl"))]
            BackendKind::Gl => Err(select::not_compiled()),
        })?;
        Ok(Gfx::wrap(core))
    }

    /// A context presenting to `window`, whose physical size is `desc.width × desc.height`.
    pub fn windowed(desc: &GfxDesc, window: &(impl HasDisplayHandle + HasWindowHandle)) -> Result<Self> {
        let forced = select::requested(desc.backend)?;
        let (_, core) = select::choose(forced, cfg!(feature = "opengl"), |kind| match kind {
            BackendKind::Vulkan => VulkanGfx::windowed(desc, window).map(|v| Core::Vulkan(Box::new(v))),
            #[cfg(feature = "opengl")]
            BackendKind::Gl => GlGfx::windowed(desc, window).map(|g| Core::Gl(Box::new(g))),
            #[cfg(not(feature = "opengl"))]
            BackendKind::Gl => Err(select::not_compiled()),
        })?;
        Ok(Gfx::wrap(core))
    }

    fn wrap(core: Core) -> Self {
        Gfx { cache: Default::default(), spare_scene_frame: Default::default(), spare_text_frame: Default::default(), core }
    }

    /// Which backend this context runs on.
    pub fn backend(&self) -> BackendKind {
        match &self.core {
            Core::Vulkan(_) => BackendKind::Vulkan,
            #[cfg(feature = "opengl")]
            Core::Gl(_) => BackendKind::Gl,
        }
    }

    /// The Vulkan device (escape hatch to raw Vulkan); `None` on the GL backend.
    pub fn device(&self) -> Option<&Arc<Device>> {
        match &self.core {
            Core::Vulkan(v) => Some(v.device()),
            #[cfg(feature = "opengl")]
            Core::Gl(_) => None,
        }
    }

    /// The GL context (escape hatch to raw GL through `glow`, current on this thread while
    /// the app runs); `None` on Vulkan. The engine sets again, before its own draws, the state
    /// it uses (program, vertex array, buffers, textures, blend, depth, cull, polygon mode);
    /// leave anything else (scissor, colour mask, framebuffer binding) as you found it.
    #[cfg(feature = "opengl")]
    pub fn gl(&self) -> Option<&glow::Context> {
        match &self.core {
            Core::Gl(g) => Some(g.context()),
            Core::Vulkan(_) => None,
        }
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        match &self.core {
            Core::Vulkan(v) => v.size(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.size(),
        }
    }

    /// The Vulkan colour format pipelines must be made for (GL targets are the same sRGB RGBA8).
    pub fn color_format(&self) -> vk::Format {
        match &self.core {
            Core::Vulkan(v) => v.color_format(),
            #[cfg(feature = "opengl")]
            Core::Gl(_) => crate::backend::vulkan::COLOR_FORMAT,
        }
    }

    /// Samples per pixel of the target.
    pub fn samples(&self) -> vk::SampleCountFlags {
        match &self.core {
            Core::Vulkan(v) => v.samples(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.samples(),
        }
    }

    /// This context's validation counts (Vulkan layer or GL debug output; zero when off).
    pub fn validation_counts(&self) -> ValidationCounts {
        self.debug_counter().counts()
    }

    /// The counter of this context's validation (or GL debug) messages.
    pub(crate) fn debug_counter(&self) -> Arc<ValidationCounter> {
        match &self.core {
            Core::Vulkan(v) => v.device().validation_counter(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.counter(),
        }
    }

    /// Frames submitted so far.
    pub fn frames_submitted(&self) -> u64 {
        match &self.core {
            Core::Vulkan(v) => v.frames_submitted(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.frames_submitted(),
        }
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
        match &self.core {
            Core::Vulkan(v) => v.create_buffer(name, usage, bytes, len),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.create_buffer(name, bytes, len),
        }
    }

    /// A graphics pipeline for this target. `color_format`, `depth_format` and `samples` of
    /// `desc` are replaced by the target's. The GL backend compiles the GL form of the shaders
    /// that `lucerna_build` embeds in their SPIR-V (or `desc.vertex_gl` / `fragment_gl`).
    pub fn create_pipeline(&self, desc: &GraphicsPipelineDesc<'_>) -> Result<Pipeline> {
        // The shaders are checked against the description before either backend sees them, so
        // a mismatch is the same error on both (GL-only GLSL, given without SPIR-V, is not).
        if !(desc.vertex_spirv.is_empty() && desc.vertex_gl.is_some() && desc.fragment_spirv.is_empty() && desc.fragment_gl.is_some()) {
            crate::backend::vulkan::pipeline::check_shaders(desc)?;
        }
        match &self.core {
            Core::Vulkan(v) => v.create_pipeline(desc),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.create_pipeline(desc),
        }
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
        super::texture::check_rgba(name, width, height, rgba)?;
        match &self.core {
            Core::Vulkan(v) => v.create_texture_rgba(name, width, height, rgba, options),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.create_texture_rgba(name, width, height, rgba, options),
        }
    }

    /// A texture from a decoded image.
    pub fn create_texture(&self, name: &str, image: &image::RgbaImage, options: TextureOptions) -> Result<Texture> {
        self.create_texture_rgba(name, image.width(), image.height(), image.as_raw(), options)
    }

    /// A material (its uniform block and, on Vulkan, its descriptor set).
    pub fn create_material(&self, name: &str, desc: &MaterialDesc) -> Result<Material> {
        let white = match &self.core {
            Core::Vulkan(v) => v.white()?,
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.white(),
        };
        let uniforms = MaterialUniforms::from_desc(desc);
        let ubo =
            self.create_buffer(&format!("{name}.uniforms"), vk::BufferUsageFlags::UNIFORM_BUFFER, bytemuck::bytes_of(&uniforms), 1)?;
        let diffuse = desc.diffuse_map.clone().unwrap_or_else(|| white.clone());
        let specular = desc.specular_map.clone().unwrap_or(white);
        let (binding, set) = match &self.core {
            Core::Vulkan(v) => {
                let set = v.material_set(name, &ubo, &diffuse, &specular)?;
                (MaterialBinding::Vulkan(set.set), Some((set, v.device().clone())))
            }
            #[cfg(feature = "opengl")]
            Core::Gl(_) => {
                let uniforms = ubo.raw_handle() as u32;
                (MaterialBinding::Gl { uniforms, diffuse: diffuse.gl_names(), specular: specular.gl_names() }, None)
            }
        };
        Ok(Material {
            binding,
            set,
            _uniforms: ubo,
            _textures: vec![diffuse, specular],
            alpha: desc.alpha,
            double_sided: desc.double_sided,
            id: next_id(),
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

    /// The built-in 8 × 8 bitmap font (ASCII and Latin-1).
    pub fn builtin_font(&self) -> Result<Arc<Font>> {
        match &self.core {
            Core::Vulkan(v) => v.builtin_font(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => Ok(g.builtin_font()),
        }
    }

    /// Loads a bitmap font from a PNG atlas and its grid; cells outside the image are an error.
    pub fn load_font(&self, path: impl AsRef<Path>, layout: GridLayout) -> Result<Font> {
        let path = path.as_ref();
        let image = crate::asset::load_image(path)?;
        self.font_from_image(&path.display().to_string(), &image, layout)
    }

    /// A bitmap font from an atlas image in memory (coverage in alpha) and its grid.
    pub fn font_from_image(&self, name: &str, image: &image::RgbaImage, layout: GridLayout) -> Result<Font> {
        layout.validate(name, image.width(), image.height())?;
        let texture = self.create_texture(name, image, ATLAS_OPTIONS)?;
        let set = match &self.core {
            Core::Vulkan(v) => Some(v.atlas_set(&texture, name)?),
            #[cfg(feature = "opengl")]
            Core::Gl(_) => None,
        };
        // Code points outside the atlas draw its first glyph: a user atlas has no spare cell.
        Ok(Font::new(Arc::new(texture), layout, 0, set))
    }

    /// Draw calls the text of the last frame took.
    pub fn text_draw_calls(&self) -> u32 {
        match &self.core {
            Core::Vulkan(v) => v.text_draw_calls(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.text_draw_calls(),
        }
    }

    /// Records the scene draws a pass collected (called when the pass finishes).
    pub(crate) fn record_scene(&self, cmd: vk::CommandBuffer, frame: &mut SceneFrame) -> Result<()> {
        match &self.core {
            Core::Vulkan(v) => v.record_scene(cmd, frame),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.record_scene(frame),
        }
    }

    pub(crate) fn record_text(&self, cmd: vk::CommandBuffer, extent: vk::Extent2D, frame: &TextFrame) -> Result<()> {
        match &self.core {
            Core::Vulkan(v) => v.record_text(cmd, extent, frame),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.record_text(extent, frame),
        }
    }

    pub(crate) fn take_text_frame(&self) -> TextFrame {
        std::mem::take(&mut *self.spare_text_frame.borrow_mut())
    }

    pub(crate) fn recycle_text_frame(&self, mut frame: TextFrame) {
        frame.clear();
        *self.spare_text_frame.borrow_mut() = frame;
    }

    /// The scene frame a pass fills (last frame's, emptied: its allocations are reused).
    pub(crate) fn take_scene_frame(&self) -> SceneFrame {
        std::mem::take(&mut *self.spare_scene_frame.borrow_mut())
    }

    pub(crate) fn recycle_scene_frame(&self, mut frame: SceneFrame) {
        frame.clear();
        *self.spare_scene_frame.borrow_mut() = frame;
    }

    /// Tells the context the window's new physical size (the target follows on the next frame).
    pub fn resize(&mut self, width: u32, height: u32) {
        match &mut self.core {
            Core::Vulkan(v) => v.resize(width, height),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.resize(width, height),
        }
    }

    /// Waits for a frame slot, acquires the target and begins rendering (cleared).
    /// `None`: nothing to draw into this frame (minimized window).
    pub(crate) fn begin_frame(&mut self) -> Result<Option<Recording>> {
        match &mut self.core {
            Core::Vulkan(v) => v.begin_frame(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.begin_frame(),
        }
    }

    /// Ends rendering, submits (and presents). With `capture`, returns the frame's pixels.
    pub(crate) fn end_frame(&mut self, recording: Recording, capture: bool) -> Result<Option<image::RgbaImage>> {
        match &mut self.core {
            Core::Vulkan(v) => v.end_frame(recording, capture),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.end_frame(capture),
        }
    }

    /// Waits until the GPU has finished every submitted frame.
    pub fn wait_idle(&self) -> Result<()> {
        match &self.core {
            Core::Vulkan(v) => v.wait_idle(),
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.wait_idle(),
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

pub(crate) fn extent_of(width: u32, height: u32) -> Result<vk::Extent2D> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(Error::InvalidArgument(format!("target size {width}x{height}: each side must be 1..=16384 pixels")));
    }
    Ok(vk::Extent2D { width, height })
}

/// The sRGB transfer function, inverse (IEC 61966-2-1).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}
