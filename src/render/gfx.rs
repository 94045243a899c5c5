//! `Gfx`: the graphics context users create resources with. It drives one backend (Vulkan, or
//! OpenGL with the `opengl` feature) through the [`Backend`] boundary, chosen when it is made;
//! everything here is the same on both.

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::panic::Location;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Weak};

use bytemuck::Pod;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::material::{Material, MaterialDesc, MaterialUniforms};
use super::mesh::{Mesh, next_id, vertex_streams};
use super::mesh_data::MeshData;
use super::pass::Pass;
use super::resources::{Buffer, Pipeline};
use super::text::{ATLAS_OPTIONS, BUILTIN_LAYOUT, BUILTIN_REPLACEMENT, Font, GridLayout, builtin_atlas};
use super::texture::{Texture, TextureAlpha, TextureOptions, check_rgba};
use crate::backend::batch::{DebugBatch, MaterialBinding, SceneBatch, TextBatch, UiBatch};
use crate::backend::select::{self, BackendKind};
use crate::backend::{Backend, BufferUsage, GfxDesc, Msaa, PipelineDesc, ValidationCounter, ValidationCounts};
use crate::error::{Error, Result};

/// The CPU batches one pass fills, reused frame after frame.
#[derive(Default)]
pub(crate) struct FrameBatches {
    pub scene: SceneBatch,
    pub text: TextBatch,
    pub debug: DebugBatch,
    pub ui: UiBatch,
}

type Cache = RefCell<HashMap<String, Weak<dyn std::any::Any + Send + Sync>>>;

/// The graphics context: device, frames in flight, render target. Create resources with it.
pub struct Gfx {
    // Declared first so cached assets, batches and the built-in resources drop before the backend.
    cache: Cache,
    spare_scene: RefCell<SceneBatch>,
    spare_text: RefCell<TextBatch>,
    spare_debug: RefCell<DebugBatch>,
    spare_ui: RefCell<UiBatch>,
    /// Pipelines made from shader files, rebuilt when they change (`render::hot_reload`).
    #[cfg(feature = "hot-reload")]
    pub(crate) reloadable: super::hot_reload::Registry,
    white: Arc<Texture>,
    builtin_font: Arc<Font>,
    text_draws: Cell<u32>,
    /// The last drawn frame's statistics (the app layer adds its CPU time and keeps them).
    frame_stats: Cell<crate::backend::batch::FrameStats>,
    msaa: Msaa,
    pub(crate) backend: Box<dyn Backend>,
}

impl Gfx {
    /// A context rendering into an offscreen image of `desc.width × desc.height` pixels.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        Gfx::assemble(select::open_headless(desc)?, desc.msaa)
    }

    /// A context presenting to `window`, whose physical size is `desc.width × desc.height`.
    pub fn windowed(desc: &GfxDesc, window: &(impl HasDisplayHandle + HasWindowHandle)) -> Result<Self> {
        Gfx::assemble(select::open_windowed(desc, window)?, desc.msaa)
    }

    /// Adds what every backend's renderer shares: the white texture materials without a map
    /// sample, and the built-in font.
    fn assemble(backend: Box<dyn Backend>, msaa: Msaa) -> Result<Self> {
        let white = Arc::new(texture(&*backend, "white", 1, 1, &[255; 4], TextureOptions { mipmaps: false, ..Default::default() })?);
        let atlas = builtin_atlas();
        let atlas_texture = Arc::new(texture(&*backend, "builtin font", atlas.width(), atlas.height(), atlas.as_raw(), ATLAS_OPTIONS)?);
        let binding = backend.create_atlas_binding("builtin font", &atlas_texture.handle())?;
        let builtin_font = Arc::new(Font::new(atlas_texture, BUILTIN_LAYOUT, BUILTIN_REPLACEMENT, binding));
        Ok(Gfx {
            cache: Default::default(),
            spare_scene: Default::default(),
            spare_text: Default::default(),
            spare_debug: Default::default(),
            spare_ui: Default::default(),
            #[cfg(feature = "hot-reload")]
            reloadable: Default::default(),
            white,
            builtin_font,
            text_draws: Cell::new(0),
            frame_stats: Cell::new(Default::default()),
            msaa,
            backend,
        })
    }

    /// Which backend this context runs on.
    pub fn backend(&self) -> BackendKind {
        self.backend.kind()
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.backend.size()
    }

    /// Multisampling of the target.
    pub fn msaa(&self) -> Msaa {
        self.msaa
    }

    /// This context's validation counts (Vulkan layer or GL debug output; zero when off).
    pub fn validation_counts(&self) -> ValidationCounts {
        self.debug_counter().counts()
    }

    /// The counter of this context's validation (or GL debug) messages.
    pub(crate) fn debug_counter(&self) -> Arc<ValidationCounter> {
        self.backend.validation()
    }

    /// Frames submitted so far.
    pub fn frames_submitted(&self) -> u64 {
        self.backend.frames_submitted()
    }

    /// A GPU-only vertex buffer holding `vertices` (uploaded through a staging buffer). Its
    /// debug name (in validation messages and errors) ends with the caller's file and line.
    #[track_caller]
    pub fn create_vertex_buffer<T: Pod>(&self, name: &str, vertices: &[T]) -> Result<Buffer> {
        let site = Location::caller();
        self.create_buffer(&sited(name, site), BufferUsage::Vertex, bytemuck::cast_slice(vertices), vertices.len(), site)
    }

    /// A GPU-only `u32` index buffer (named with the caller's file and line, as vertex buffers).
    #[track_caller]
    pub fn create_index_buffer(&self, name: &str, indices: &[u32]) -> Result<Buffer> {
        let site = Location::caller();
        self.create_buffer(&sited(name, site), BufferUsage::Index, bytemuck::cast_slice(indices), indices.len(), site)
    }

    fn create_buffer(&self, name: &str, usage: BufferUsage, bytes: &[u8], len: usize, site: &'static Location<'static>) -> Result<Buffer> {
        if bytes.is_empty() {
            return Err(Error::InvalidArgument(format!("buffer {name}: no data (a buffer needs at least one element)")));
        }
        let len = u32::try_from(len).map_err(|_| Error::InvalidArgument(format!("buffer {name}: {len} elements exceed u32")))?;
        Ok(Buffer { gpu: self.backend.create_buffer(name, usage, bytes)?, len, created_at: site })
    }

    /// A graphics pipeline for this target (its formats and sample count). The shaders are
    /// checked against `desc` first, the same way on both backends. The GL backend compiles
    /// the GL form of the shaders that `lucerna_build` embeds in their SPIR-V (or
    /// `desc.vertex_gl` / `fragment_gl`).
    #[track_caller]
    pub fn create_pipeline(&self, desc: &PipelineDesc<'_>) -> Result<Pipeline> {
        self.create_pipeline_at(desc, Location::caller())
    }

    /// [`Gfx::create_pipeline`], named for `site`.
    pub(crate) fn create_pipeline_at(&self, desc: &PipelineDesc<'_>, site: &Location<'_>) -> Result<Pipeline> {
        // The shaders are checked (and named in errors) under the name the caller gave.
        crate::backend::shader::check_pipeline(desc)?;
        let name = sited(desc.name, site);
        Ok(Pipeline { gpu: self.backend.create_pipeline(&PipelineDesc { name: &name, ..desc.clone() })? })
    }

    /// Uploads a mesh (attributes present in `data` only). The data is validated first. Its
    /// name (and its buffers') ends with the caller's file and line.
    #[track_caller]
    pub fn create_mesh(&self, name: &str, data: &MeshData) -> Result<Mesh> {
        let site = Location::caller();
        let name = &sited(name, site);
        data.validate(name)?;
        if data.indices.is_empty() {
            return Err(Error::InvalidArgument(format!("mesh {name}: no indices")));
        }
        let (bytes, offsets) = vertex_streams(data);
        let vertices = self.create_buffer(&format!("{name}.vertices"), BufferUsage::Vertex, &bytes, data.positions.len(), site)?;
        let indices = self.create_buffer(
            &format!("{name}.indices"),
            BufferUsage::Index,
            bytemuck::cast_slice(&data.indices),
            data.indices.len(),
            site,
        )?;
        Ok(Mesh {
            vertices,
            indices,
            offsets,
            index_count: data.indices.len() as u32,
            primitive_count: data.primitive_count() as u32,
            topology: data.topology,
            point_size: data.point_size,
            bounds: data.bounds(),
            name: name.into(),
            created_at: site,
            triangles: data.topology.is_triangles().then(|| Arc::new((data.positions.clone(), data.triangles()))),
            id: next_id(),
        })
    }

    /// A texture from RGBA8 pixels in memory (rows top-first), named with the caller's file and line.
    #[track_caller]
    pub fn create_texture_rgba(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<Texture> {
        texture(&*self.backend, &sited(name, Location::caller()), width, height, rgba, options)
    }

    /// A texture from a decoded image (named as [`Gfx::create_texture_rgba`]).
    #[track_caller]
    pub fn create_texture(&self, name: &str, image: &image::RgbaImage, options: TextureOptions) -> Result<Texture> {
        self.create_texture_rgba(name, image.width(), image.height(), image.as_raw(), options)
    }

    /// Loads a PNG or JPEG colour map (sRGB, mipmapped, repeating), shared with every other
    /// user of the same file while one holds it.
    pub fn load_texture(&self, path: impl AsRef<Path>) -> Result<Arc<Texture>> {
        self.load_texture_with(path, TextureOptions::default())
    }

    /// [`Gfx::load_texture`] with sampling options (`srgb: false` for data maps).
    pub fn load_texture_with(&self, path: impl AsRef<Path>, options: TextureOptions) -> Result<Arc<Texture>> {
        self.load_texture_within(path.as_ref(), options, &mut crate::asset::Budget::new(&crate::asset::LoadLimits::default()))
    }

    /// [`Gfx::load_texture_with`] as part of a load that spends `budget` (a model's textures):
    /// a texture already loaded spends nothing.
    pub(crate) fn load_texture_within(
        &self,
        path: &Path,
        options: TextureOptions,
        budget: &mut crate::asset::Budget,
    ) -> Result<Arc<Texture>> {
        let key = format!("texture:{}:{options:?}", canonical(path).display());
        self.cached(&key, || {
            let image = crate::asset::image::load_budgeted(path, budget)?;
            self.create_texture(&path.display().to_string(), &image, options)
        })
    }

    /// The white 1×1 texture's handle (what absent maps and environments bind).
    pub(crate) fn white_handle(&self) -> crate::backend::batch::TextureHandle {
        self.white.handle()
    }

    /// A material (its uniform block, its maps and the backend's binding of them), named with
    /// the caller's file and line.
    #[track_caller]
    pub fn create_material(&self, name: &str, desc: &MaterialDesc) -> Result<Material> {
        let site = Location::caller();
        let name = &sited(name, site);
        desc.check(name)?;
        let uniforms = MaterialUniforms::from_desc(desc);
        let ubo = self.create_buffer(&format!("{name}.uniforms"), BufferUsage::Uniform, bytemuck::bytes_of(&uniforms), 1, site)?;
        let textures = desc.maps().map(|m| m.cloned().unwrap_or_else(|| self.white.clone()));
        let mut binding = MaterialBinding { set: 0, uniforms: ubo.raw_handle(), maps: textures.each_ref().map(|t| t.handle()) };
        let bind_object = self.backend.create_material_binding(name, &binding)?;
        binding.set = bind_object.handle;
        Ok(Material {
            binding,
            _bind_object: bind_object,
            _uniforms: ubo,
            _textures: textures.into(),
            alpha: desc.alpha,
            double_sided: desc.double_sided,
            diffuse: crate::color::linear_rgb(desc.diffuse.truncate()).extend(desc.diffuse.w),
            maps: desc.maps().map(|m| m.is_some()),
            name: name.into(),
            lit: desc.lit,
            pbr: desc.pbr.is_some(),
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
    pub fn builtin_font(&self) -> Arc<Font> {
        self.builtin_font.clone()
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
        let texture = Arc::new(self.create_texture(name, image, ATLAS_OPTIONS)?);
        let binding = self.backend.create_atlas_binding(name, &texture.handle())?;
        // Code points outside the atlas draw its first glyph: a user atlas has no spare cell.
        Ok(Font::new(texture, layout, 0, binding))
    }

    /// `size` (pixels) within the point sizes the device draws: `largePoints`'s range on
    /// Vulkan (1 without it), `GL_POINT_SIZE_RANGE` on GL. Point meshes and debug points are
    /// clamped by it.
    pub fn clamp_point_size(&self, size: f32) -> f32 {
        let (min, max) = self.backend.point_size_range();
        if size.is_nan() { min } else { size.clamp(min, max) }
    }

    /// Draw calls the text of the last frame took.
    pub fn text_draw_calls(&self) -> u32 {
        self.text_draws.get()
    }

    /// Builds now, before any frame, the pipelines that the scene draws `record` makes will need,
    /// so the first frame that draws them does not stop to build them. `record` is given a pass
    /// that draws nothing: call in it what `render` will call (lights, models, entities; the
    /// camera does not matter). Lights count as well as draws: the lit shaders are specialized
    /// for how many lights of each kind a frame has. Returns how many pipelines were new.
    ///
    /// On drivers that compile at pipeline creation (most GPUs) this moves the compile out of
    /// the first frame. Lavapipe compiles a pipeline's shaders at its first draw instead, so
    /// there it saves only the (small) creation itself.
    pub fn warm_up(&self, record: impl FnOnce(&mut Pass<'_>)) -> Result<usize> {
        let mut pass = Pass::new(self, self.size(), false);
        record(&mut pass);
        pass.warm()
    }

    /// Scene pipelines built so far (GL: linked programs), one per shader variant and render
    /// state in use: what [`Gfx::warm_up`] and the frames so far have needed.
    pub fn scene_pipeline_count(&self) -> usize {
        self.backend.scene_pipeline_count()
    }

    /// Builds the pipelines a pass's scene batch needs, drawing nothing ([`Gfx::warm_up`]).
    pub(crate) fn warm_batch(&self, scene: &mut SceneBatch) -> Result<usize> {
        self.backend.warm_scene(scene)
    }

    /// Draws a finished pass's batches: the scene, the debug shapes, the UI, then the text over
    /// them; counts them ([`Gfx::take_frame_stats`]), `culled` being the draws the app's culling
    /// left out.
    pub(crate) fn draw_batches(&self, batches: &mut FrameBatches, culled: u64) -> Result<()> {
        let FrameBatches { scene, text, debug, ui } = batches;
        let mut stats = scene.stats();
        let pipelines = self.backend.scene_pipeline_count();
        let drawn = self.backend.draw_scene(scene);
        let debug_draws = self.backend.draw_debug(debug);
        stats.debug_draws = u64::from(*debug_draws.as_ref().unwrap_or(&0));
        stats.draw_calls += stats.debug_draws;
        stats.lines += debug.line_count();
        stats.points += debug.point_count();
        stats.bytes_uploaded += debug.vertex_count() as u64 * crate::backend::batch::DEBUG_VERTEX_SIZE;
        let drawn = drawn.and(debug_draws.map(drop));
        let ui_draws = self.backend.draw_ui(ui);
        stats.ui_draws = u64::from(*ui_draws.as_ref().unwrap_or(&0));
        stats.ui_triangles = ui.triangle_count();
        stats.draw_calls += stats.ui_draws;
        stats.bytes_uploaded += ui.vertices.len() as u64 * crate::backend::batch::UI_VERTEX_SIZE;
        let drawn = drawn.and(ui_draws.map(drop));
        let draws = self.backend.draw_text(text);
        let text_draws = *draws.as_ref().unwrap_or(&0);
        self.text_draws.set(text_draws);
        stats.text_draws = u64::from(text_draws);
        stats.draw_calls += stats.text_draws;
        stats.bytes_uploaded += text.vertex_count() as u64 * crate::backend::batch::TEXT_VERTEX_SIZE;
        stats.pipelines_created = self.backend.scene_pipeline_count().saturating_sub(pipelines) as u64;
        stats.culled_draws = culled;
        stats.gpu_time = self.backend.gpu_frame_time();
        stats.gpu_passes = self.backend.gpu_pass_times();
        self.frame_stats.set(stats);
        drawn.and(draws.map(drop))
    }

    /// The statistics of the frame drawn last (its CPU time is the app layer's to add), reset.
    pub(crate) fn take_frame_stats(&self) -> crate::backend::batch::FrameStats {
        self.frame_stats.take()
    }

    /// The batches a pass fills (last frame's, emptied: their allocations are reused). A
    /// frame's pass (`drawn`) has its scene batch write instances straight into the frame's
    /// stream; a warm-up pass draws nothing and writes nowhere.
    pub(crate) fn take_batches(&self, drawn: bool) -> FrameBatches {
        let mut scene = std::mem::take(&mut *self.spare_scene.borrow_mut());
        scene.set_arena(if drawn { self.backend.instance_arena() } else { None });
        let mut text = std::mem::take(&mut *self.spare_text.borrow_mut());
        text.boxes_atlas = self.builtin_font.binding;
        let debug = std::mem::take(&mut *self.spare_debug.borrow_mut());
        let ui = std::mem::take(&mut *self.spare_ui.borrow_mut());
        FrameBatches { scene, text, debug, ui }
    }

    /// Returns a pass's batches for the next frame, emptied.
    pub(crate) fn recycle_batches(&self, batches: FrameBatches) {
        let FrameBatches { mut scene, mut text, mut debug, mut ui } = batches;
        scene.clear();
        text.clear();
        debug.clear();
        ui.clear();
        *self.spare_scene.borrow_mut() = scene;
        *self.spare_text.borrow_mut() = text;
        *self.spare_debug.borrow_mut() = debug;
        *self.spare_ui.borrow_mut() = ui;
    }

    /// Tells the context the window's new physical size (the target follows on the next frame).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.backend.resize(width, height);
    }

    /// Waits for a frame slot, acquires the target and begins rendering (cleared). Returns the
    /// target size; `None`: nothing to draw into this frame (minimized window).
    pub(crate) fn begin_frame(&mut self) -> Result<Option<(u32, u32)>> {
        self.backend.begin_frame()
    }

    /// Ends rendering, submits (and presents). With `capture`, returns the frame's pixels.
    /// The first frame is waited for too, so "first frame finished" is a measured time.
    pub(crate) fn end_frame(&mut self, capture: bool) -> Result<Option<image::RgbaImage>> {
        let image = self.backend.end_frame(capture)?;
        if !capture && self.backend.frames_submitted() == 1 {
            self.backend.wait_idle()?;
        }
        Ok(image)
    }

    /// Waits until the GPU has finished every submitted frame.
    pub fn wait_idle(&self) -> Result<()> {
        self.backend.wait_idle()
    }
}

fn texture(backend: &dyn Backend, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<Texture> {
    check_rgba(name, width, height, rgba)?;
    check_options(name, &options)?;
    let gpu = backend.create_texture(name, width, height, rgba, options)?;
    Ok(Texture { alpha: TextureAlpha::of(rgba), gpu })
}

/// Sampling options the backends can honour: anisotropy 1 (off) ..= 16.
fn check_options(name: &str, options: &TextureOptions) -> Result<()> {
    if !(1..=crate::backend::desc::MAX_ANISOTROPY).contains(&options.anisotropy) {
        return Err(Error::InvalidArgument(format!(
            "texture {name}: anisotropy {} must be 1 (off) ..= {}",
            options.anisotropy,
            crate::backend::desc::MAX_ANISOTROPY
        )));
    }
    Ok(())
}

/// A path made absolute with links resolved, when it exists (cache keys).
pub(crate) fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// `name` followed by where it was created: `"cube (src/main.rs:12)"`, what debug names carry
/// so that validation messages about an object point at the user's code.
fn sited(name: &str, site: &Location<'_>) -> String {
    format!("{name} ({}:{})", site.file(), site.line())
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
