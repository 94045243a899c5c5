//! The OpenGL 4.5 core backend (feature `opengl`), for hardware without Vulkan.
//!
//! It implements the same renderer boundary as Vulkan: buffers, textures, materials, the scene
//! and text batches, user pipelines, read-back. Shaders are the same GLSL files in the GL form
//! `lucerna_build` writes (`lucerna_build::gl`). Conventions match the Vulkan backend:
//! `glClipControl(UPPER_LEFT, ZERO_TO_ONE)` gives depth 0..1 and row 0 at the top (so the
//! shaders' +Y-up clip space, made for Vulkan's flipped viewport, lands the same way and
//! read-backs are top-first); colour targets are sRGB framebuffers; front faces are
//! counter-clockwise. Contexts come from EGL: surfaceless on the device platform when
//! headless, a window surface otherwise; frames render into a framebuffer object and are
//! copied (flipped) into the window.
//!
//! GL names are deleted on the GL thread: handles queue them (`resources::GarbageQueue`).
//! Debug output (`KHR_debug`) is on whenever Vulkan validation would be ([`debug`]).

mod context;
pub mod debug;
mod pipeline;
pub mod program;
pub(crate) mod resources;
mod scene;
mod stream;
mod target;
mod text;

use std::cell::RefCell;
use std::collections::VecDeque;
use std::ops::Range;
use std::sync::Arc;

use ash::vk;
use glow::HasContext;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

pub use pipeline::GlPipeline;
pub use resources::{GlBuffer, GlTexture};

use crate::backend::vulkan::{FrameTarget, GraphicsPipelineDesc, PresentMode, ValidationCounter};
use crate::error::{Error, Result};
use crate::render::gfx::{GfxDesc, Msaa, Recording, extent_of, srgb_to_linear};
use crate::render::resources::{Buffer, BufferGpu, Pipeline, PipelineGpu};
use crate::render::scene::SceneFrame;
use crate::render::text::{ATLAS_OPTIONS, BUILTIN_LAYOUT, BUILTIN_REPLACEMENT, Font, TextFrame};
use crate::render::texture::{Texture, TextureAlpha, TextureGpu, TextureOptions, Wrap};
use context::GlContext;
use resources::GarbageQueue;
use target::Target;

/// The uniform-block binding GL push constants are fed through (`lucerna_build::gl`).
pub const PUSH_CONSTANT_BINDING: u32 = 30;

/// Frames the CPU may record ahead of the GPU (as on Vulkan).
const FRAMES_IN_FLIGHT: usize = 2;

/// The GL graphics context: an EGL context, its render target and the renderers.
pub(crate) struct GlGfx {
    scene: RefCell<scene::GlScene>,
    text: RefCell<text::GlText>,
    push_constants: stream::Stream,
    target: Option<Target>,
    window_size: (u32, u32),
    samples: u32,
    clear: [f32; 4],
    frames_submitted: u64,
    fences: VecDeque<glow::Fence>,
    garbage: Arc<GarbageQueue>,
    counter: Arc<ValidationCounter>,
    textures: TextureMaker,
    // Last: dropped after every GL object above was deleted (Drop).
    ctx: GlContext,
}

impl GlGfx {
    /// A GL context rendering offscreen.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        let debug = desc.validation.wanted().is_some();
        let ctx = GlContext::headless(debug)?;
        let size = extent_of(desc.width, desc.height)?;
        GlGfx::assemble(ctx, desc, (size.width, size.height), debug)
    }

    /// A GL context presenting to `window`.
    pub fn windowed(desc: &GfxDesc, window: &(impl HasDisplayHandle + HasWindowHandle)) -> Result<Self> {
        let debug = desc.validation.wanted().is_some();
        let display = window.display_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let vsync = desc.present_mode == PresentMode::Vsync;
        let ctx = GlContext::windowed(debug, display, handle, desc.width, desc.height, vsync)?;
        GlGfx::assemble(ctx, desc, (desc.width, desc.height), debug)
    }

    fn assemble(mut ctx: GlContext, desc: &GfxDesc, size: (u32, u32), debug: bool) -> Result<Self> {
        let counter = Arc::new(if debug { ValidationCounter::for_gl_context() } else { ValidationCounter::detached() });
        let samples = match desc.msaa {
            Msaa::X1 => 1,
            Msaa::X4 => 4,
        };
        let garbage = Arc::new(GarbageQueue::default());
        // SAFETY: the context is current on this thread from here on.
        unsafe {
            if debug {
                debug::install(&mut ctx.gl, counter.clone());
            }
            let gl = &ctx.gl;
            (ctx.clip_control)(glow::UPPER_LEFT, glow::ZERO_TO_ONE);
            gl.enable(glow::PRIMITIVE_RESTART_FIXED_INDEX);
            gl.enable(glow::PROGRAM_POINT_SIZE);
            gl.front_face(glow::CCW);
            let max_anisotropy = gl
                .supported_extensions()
                .contains("GL_EXT_texture_filter_anisotropic")
                .then(|| gl.get_parameter_f32(glow::MAX_TEXTURE_MAX_ANISOTROPY_EXT));
            log::info!("OpenGL: {} ({})", gl.get_parameter_string(glow::VERSION), ctx.renderer);
            let c = desc.clear_color;
            let textures = TextureMaker { garbage: garbage.clone(), max_anisotropy };
            let white = textures.texture(gl, "white", 1, 1, &[255; 4], TextureOptions { mipmaps: false, ..Default::default() })?;
            let scene = scene::GlScene::new(gl, white)?;
            let atlas = crate::render::text::builtin_atlas();
            let font_texture = textures.texture(gl, "builtin font", atlas.width(), atlas.height(), atlas.as_raw(), ATLAS_OPTIONS)?;
            let builtin = Font::new(Arc::new(font_texture), BUILTIN_LAYOUT, BUILTIN_REPLACEMENT, None);
            let text = text::GlText::new(gl, builtin)?;
            let push_constants = stream::Stream::new(gl, "push constants", glow::UNIFORM_BUFFER)?;
            let target = Target::new(gl, size.0.max(1), size.1.max(1), samples, ctx.is_windowed())?;
            Ok(GlGfx {
                scene: RefCell::new(scene),
                text: RefCell::new(text),
                push_constants,
                target: Some(target),
                window_size: size,
                samples,
                clear: [srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), c[3]],
                frames_submitted: 0,
                fences: VecDeque::new(),
                garbage,
                counter,
                textures,
                ctx,
            })
        }
    }

    fn gl(&self) -> &glow::Context {
        &self.ctx.gl
    }

    /// The glow context (the GL escape hatch).
    pub fn context(&self) -> &glow::Context {
        &self.ctx.gl
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.target.as_ref().map_or((0, 0), |t| (t.width, t.height))
    }

    /// Samples per pixel.
    pub fn samples(&self) -> vk::SampleCountFlags {
        if self.samples == 4 { vk::SampleCountFlags::TYPE_4 } else { vk::SampleCountFlags::TYPE_1 }
    }

    /// The debug-output counter.
    pub fn counter(&self) -> Arc<ValidationCounter> {
        self.counter.clone()
    }

    /// Frames submitted so far.
    pub fn frames_submitted(&self) -> u64 {
        self.frames_submitted
    }

    /// A buffer holding `bytes`.
    pub fn create_buffer(&self, name: &str, bytes: &[u8], len: u32) -> Result<Buffer> {
        let gl = self.gl();
        // SAFETY: the context is current on this thread.
        unsafe {
            let buffer = gl.create_buffer().map_err(|e| Error::Gl(format!("glCreateBuffer {name}: {e}")))?;
            // COPY_WRITE_BUFFER: a binding point that disturbs no vertex-array or uniform state.
            gl.bind_buffer(glow::COPY_WRITE_BUFFER, Some(buffer));
            gl.buffer_storage(glow::COPY_WRITE_BUFFER, bytes.len() as i32, Some(bytes), 0);
            gl.bind_buffer(glow::COPY_WRITE_BUFFER, None);
            gl.object_label(glow::BUFFER, buffer.0.get(), Some(name));
            let gpu = BufferGpu::Gl(GlBuffer { name: buffer, size: bytes.len() as u64, garbage: self.garbage.clone() });
            Ok(Buffer { gpu, len })
        }
    }

    /// A texture from RGBA8 pixels.
    pub fn create_texture_rgba(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<Texture> {
        // SAFETY: the context is current on this thread.
        unsafe { self.textures.texture(self.gl(), name, width, height, rgba, options) }
    }

    /// The 1×1 white texture of materials without maps.
    pub fn white(&self) -> Arc<Texture> {
        self.scene.borrow().white.clone()
    }

    /// The built-in font.
    pub fn builtin_font(&self) -> Arc<Font> {
        self.text.borrow().builtin.clone()
    }

    /// Draw calls the text of the last frame took.
    pub fn text_draw_calls(&self) -> u32 {
        self.text.borrow().last_draws
    }

    /// A user pipeline.
    pub fn create_pipeline(&self, desc: &GraphicsPipelineDesc<'_>) -> Result<Pipeline> {
        // SAFETY: the context is current on this thread.
        let p = unsafe { pipeline::create(self.gl(), desc, &self.garbage)? };
        Ok(Pipeline { gpu: PipelineGpu::Gl(p) })
    }

    /// Draws the scene batch.
    pub fn record_scene(&self, frame: &mut SceneFrame) -> Result<()> {
        // SAFETY: the context is current; the target is bound (begin_frame).
        unsafe { self.scene.borrow_mut().record(self.gl(), frame) }
    }

    /// Draws the text batch.
    pub fn record_text(&self, extent: vk::Extent2D, frame: &TextFrame) -> Result<()> {
        // SAFETY: as record_scene.
        unsafe { self.text.borrow_mut().record(self.gl(), extent.width, extent.height, frame) }
    }

    /// A user pipeline's draw, now (GL draws as it goes).
    pub fn draw_custom(
        &self,
        pipeline: &Pipeline,
        vertex_buffers: &[&Buffer],
        index_buffer: Option<&Buffer>,
        range: Range<u32>,
        constants: &[u8],
    ) {
        let PipelineGpu::Gl(p) = &pipeline.gpu else {
            log::error!("pipeline {} was made by another backend", pipeline.name());
            return;
        };
        let gl = self.gl();
        // SAFETY: the context is current; the target is bound.
        unsafe {
            p.bind(gl);
            if !constants.is_empty() {
                self.push_constants.upload(gl, constants);
                gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push_constants.buffer));
            }
            for (binding, buffer) in vertex_buffers.iter().enumerate() {
                let stride = p.strides.get(binding).copied().unwrap_or(0) as i32;
                gl.bind_vertex_buffer(binding as u32, scene::name_of(buffer.raw_handle()), 0, stride);
            }
            let count = range.len() as i32;
            match index_buffer {
                Some(indices) => {
                    gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, scene::name_of(indices.raw_handle()));
                    gl.draw_elements(p.mode, count, glow::UNSIGNED_INT, range.start as i32 * 4);
                }
                None => gl.draw_arrays(p.mode, range.start as i32, count),
            }
            gl.bind_vertex_array(None);
        }
    }

    /// The window's new size (the target follows at the next frame).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.window_size = (width, height);
    }

    /// Starts a frame: waits for the frame two back, collects garbage, binds and clears the target.
    pub fn begin_frame(&mut self) -> Result<Option<Recording>> {
        // SAFETY: the context is current on this thread.
        unsafe {
            if self.fences.len() >= FRAMES_IN_FLIGHT
                && let Some(fence) = self.fences.pop_front()
            {
                self.gl().client_wait_sync(fence, glow::SYNC_FLUSH_COMMANDS_BIT, i32::MAX);
                self.gl().delete_sync(fence);
            }
            self.garbage.collect(self.gl());
            let (w, h) = self.window_size;
            if w == 0 || h == 0 {
                return Ok(None);
            }
            if self.ctx.is_windowed() && self.size() != (w, h) {
                self.ctx.resize(w, h);
                if let Some(old) = self.target.take() {
                    old.destroy(self.gl());
                }
                self.target = Some(Target::new(self.gl(), w, h, self.samples, true)?);
            }
            let Some(target) = &self.target else { return Ok(None) };
            target.begin(self.gl(), self.clear);
            let extent = vk::Extent2D { width: target.width, height: target.height };
            let target =
                FrameTarget { image: vk::Image::null(), view: vk::ImageView::null(), format: crate::backend::vulkan::COLOR_FORMAT, extent };
            Ok(Some(Recording { cmd: vk::CommandBuffer::null(), target, image_index: None }))
        }
    }

    /// Ends a frame: read-back when `capture`, presentation when windowed.
    pub fn end_frame(&mut self, capture: bool) -> Result<Option<image::RgbaImage>> {
        let gl = &self.ctx.gl;
        let Some(target) = &self.target else { return Ok(None) };
        // SAFETY: the context is current on this thread.
        let image = unsafe {
            let image = target.end(gl, capture, self.ctx.is_windowed());
            if let Ok(fence) = gl.fence_sync(glow::SYNC_GPU_COMMANDS_COMPLETE, 0) {
                self.fences.push_back(fence);
            }
            if self.frames_submitted == 0 && !capture {
                // The first frame is waited for too, so "first frame finished" is a measured time.
                gl.finish();
            }
            image
        };
        self.ctx.swap_buffers()?;
        self.frames_submitted += 1;
        match (capture, image) {
            (true, None) => Err(Error::Gl("glReadPixels returned no frame".into())),
            (_, image) => Ok(image),
        }
    }

    /// Waits for every queued command.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the context is current on this thread.
        unsafe { self.gl().finish() };
        Ok(())
    }
}

impl Drop for GlGfx {
    fn drop(&mut self) {
        let gl = &self.ctx.gl;
        // SAFETY: the context is still current; nothing uses these names after this.
        unsafe {
            gl.finish();
            for fence in self.fences.drain(..) {
                gl.delete_sync(fence);
            }
            self.scene.borrow().destroy(gl);
            self.text.borrow().destroy(gl);
            self.push_constants.destroy(gl);
            if let Some(t) = self.target.take() {
                t.destroy(gl);
            }
            self.garbage.collect(gl);
        }
    }
}

/// Makes textures; usable while `GlGfx` is being assembled (the white texture, the font).
struct TextureMaker {
    garbage: Arc<GarbageQueue>,
    max_anisotropy: Option<f32>,
}

impl TextureMaker {
    /// A texture from RGBA8 pixels already checked (`render::texture::check_rgba`).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    unsafe fn texture(
        &self,
        gl: &glow::Context,
        name: &str,
        width: u32,
        height: u32,
        rgba: &[u8],
        options: TextureOptions,
    ) -> Result<Texture> {
        let levels = if options.mipmaps { 32 - width.max(height).leading_zeros() } else { 1 };
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let texture = gl.create_texture().map_err(|e| Error::Gl(format!("glCreateTexture {name}: {e}")))?;
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_2D, Some(texture));
            let format = if options.srgb { glow::SRGB8_ALPHA8 } else { glow::RGBA8 };
            gl.tex_storage_2d(glow::TEXTURE_2D, levels as i32, format, width as i32, height as i32);
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            gl.tex_sub_image_2d(
                glow::TEXTURE_2D,
                0,
                0,
                0,
                width as i32,
                height as i32,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(rgba)),
            );
            if levels > 1 {
                gl.generate_mipmap(glow::TEXTURE_2D);
            }
            gl.bind_texture(glow::TEXTURE_2D, None);
            gl.object_label(glow::TEXTURE, texture.0.get(), Some(name));
            let sampler = match gl.create_sampler() {
                Ok(s) => s,
                Err(e) => {
                    gl.delete_texture(texture);
                    return Err(Error::Gl(format!("glCreateSampler {name}: {e}")));
                }
            };
            let (min, mag) = match (options.linear, options.mipmaps) {
                (true, true) => (glow::LINEAR_MIPMAP_LINEAR, glow::LINEAR),
                (true, false) => (glow::LINEAR, glow::LINEAR),
                (false, true) => (glow::NEAREST_MIPMAP_NEAREST, glow::NEAREST),
                (false, false) => (glow::NEAREST, glow::NEAREST),
            };
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_MIN_FILTER, min as i32);
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_MAG_FILTER, mag as i32);
            let wrap = match options.wrap {
                Wrap::Repeat => glow::REPEAT,
                Wrap::Mirror => glow::MIRRORED_REPEAT,
                Wrap::Clamp => glow::CLAMP_TO_EDGE,
            } as i32;
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_WRAP_S, wrap);
            gl.sampler_parameter_i32(sampler, glow::TEXTURE_WRAP_T, wrap);
            if let (true, Some(max)) = (options.linear, self.max_anisotropy) {
                gl.sampler_parameter_f32(sampler, glow::TEXTURE_MAX_ANISOTROPY_EXT, max.min(16.0));
            }
            let gpu = TextureGpu::Gl(GlTexture { texture, sampler, width, height, mip_levels: levels, garbage: self.garbage.clone() });
            Ok(Texture { alpha: TextureAlpha::of(rgba), gpu })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gl_error_reaches_the_debug_counter_with_its_text() {
        let mut ctx = match GlContext::headless(true) {
            Ok(c) => c,
            Err(e) => panic!("a headless GL context (EGL device platform) must start here: {e}"),
        };
        let counter = Arc::new(ValidationCounter::detached_gl());
        // SAFETY: the context is current on this thread.
        unsafe {
            debug::install(&mut ctx.gl, counter.clone());
            ctx.gl.enable(0xDEAD); // GL_INVALID_ENUM
        }
        assert_eq!(counter.counts().errors, 1, "the invalid enum must be reported as one error");
        assert_eq!(crate::backend::vulkan::validation::gl_process_counts().errors, 0, "a detached counter stays out of the exit line");
    }

    #[test]
    fn a_bad_shader_names_its_file_and_line() {
        let ctx = GlContext::headless(false).unwrap_or_else(|e| panic!("{e}"));
        let vert = "#version 450\n// lucerna-gl-files: 0=shaders/bad.vert\n#line 2 0\nvoid main() {\n  gl_Position = nothing;\n}\n";
        let frag = "#version 450\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n";
        // SAFETY: the context is current on this thread.
        let e = unsafe { program::link(&ctx.gl, "bad", ("bad.vert", vert), ("bad.frag", frag)) }
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("bad.vert") && e.contains("shaders/bad.vert:3:") && e.contains("nothing"), "{e}");
    }
}
