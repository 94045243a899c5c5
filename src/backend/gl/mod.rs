//! The OpenGL 4.5 core backend (feature `opengl`), for hardware without Vulkan.
//!
//! It implements the same renderer boundary ([`Backend`]) as Vulkan: buffers, textures,
//! bindings, the scene and text batches, user pipelines, read-back. Shaders are the same GLSL
//! files in the GL form `lucerna_build` writes (`lucerna_build::gl`). Conventions match the
//! Vulkan backend: `glClipControl(UPPER_LEFT, ZERO_TO_ONE)` gives depth 0..1 and row 0 at the
//! top (so the shaders' +Y-up clip space, made for Vulkan's flipped viewport, lands the same
//! way and read-backs are top-first); colour targets are sRGB framebuffers; front faces are
//! counter-clockwise. Contexts come from EGL: surfaceless on the device platform when
//! headless, a window surface otherwise; frames render into a framebuffer object and are
//! copied (flipped) into the window.
//!
//! GL draws as it goes: user draws, the scene and the text are issued when the renderer hands
//! them over. GL names are deleted on the GL thread: handles queue them
//! (`resources::GarbageQueue`). Debug output (`KHR_debug`) is on whenever Vulkan validation
//! would be ([`debug`]).

mod context;
pub mod debug;
mod debug_draw;
mod pipeline;
pub mod program;
pub(crate) mod resources;
mod scene;
mod shadow;
mod state;
mod stream;
mod streamed;
mod target;
mod text;
mod texture;
mod timing;
mod ui;

use std::any::Any;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::sync::Arc;

use glow::HasContext;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

pub use pipeline::GlPipeline;
pub use resources::{GlBuffer, GlTexture};

use crate::backend::batch::{DebugBatch, GpuMark, GpuPassTimes, MaterialBinding, SceneBatch, TextBatch, TextureHandle, UiBatch};
use crate::backend::desc::{BufferUsage, GfxDesc, PipelineDesc, PresentMode, TextureOptions, check_size};
use crate::backend::object::{GpuBinding, GpuBuffer, GpuPipeline, GpuTexture};
use crate::backend::validation::ValidationCounter;
use crate::backend::{Backend, BackendKind, CustomDraw};
use crate::error::{Error, Result};
use context::GlContext;
use resources::GarbageQueue;
use target::Target;
use texture::TextureMaker;

/// The uniform-block binding GL push constants are fed through (`lucerna_build::gl`).
pub const PUSH_CONSTANT_BINDING: u32 = 30;

/// Frames the CPU may record ahead of the GPU (as on Vulkan).
const FRAMES_IN_FLIGHT: usize = 2;

/// The GL graphics context: an EGL context, its render target and the renderers.
pub struct GlGfx {
    scene: RefCell<scene::GlScene>,
    text: RefCell<text::GlText>,
    debug_draw: RefCell<debug_draw::GlDebugDraw>,
    ui: RefCell<ui::GlUi>,
    push_constants: stream::Stream,
    target: Option<Target>,
    window_size: (u32, u32),
    samples: u32,
    clear: [f32; 4],
    frames_submitted: u64,
    fences: VecDeque<glow::Fence>,
    /// Each frame in flight's timestamp queries (in step with `fences`; `None` where not
    /// timing), read once its fence has signalled.
    timers: VecDeque<Option<timing::FrameTimer>>,
    /// The GPU times of the latest frame read back.
    gpu_times: Option<(std::time::Duration, GpuPassTimes)>,
    /// Timer queries are made (`GfxDesc::gpu_timing`).
    timed: bool,
    garbage: Arc<GarbageQueue>,
    counter: Arc<ValidationCounter>,
    textures: TextureMaker,
    /// `GL_POINT_SIZE_RANGE`.
    point_size_range: (f32, f32),
    // Last: dropped after every GL object above was deleted (Drop).
    ctx: GlContext,
}

impl GlGfx {
    /// A GL context rendering offscreen.
    pub fn headless(desc: &GfxDesc) -> Result<Self> {
        check_size(desc.width, desc.height)?;
        let debug = desc.validation.wanted().is_some();
        let ctx = GlContext::headless(debug)?;
        GlGfx::assemble(ctx, desc, (desc.width, desc.height), debug)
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
        let samples = desc.msaa.samples();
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
            // Filter across cube-map faces, as Vulkan always does.
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
            gl.front_face(glow::CCW);
            let max_anisotropy = gl
                .supported_extensions()
                .contains("GL_EXT_texture_filter_anisotropic")
                .then(|| gl.get_parameter_f32(glow::MAX_TEXTURE_MAX_ANISOTROPY_EXT));
            log::info!("OpenGL: {} ({})", gl.get_parameter_string(glow::VERSION), ctx.renderer);
            let textures = TextureMaker { garbage: garbage.clone(), max_anisotropy };
            let scene = scene::GlScene::new(gl)?;
            let text = text::GlText::new(gl)?;
            let debug_draw = debug_draw::GlDebugDraw::new(gl)?;
            let ui = ui::GlUi::new(gl)?;
            let mut range = [1.0f32; 2];
            gl.get_parameter_f32_slice(glow::POINT_SIZE_RANGE, &mut range);
            let push_constants = stream::Stream::new(gl, "push constants", glow::UNIFORM_BUFFER)?;
            let target = Target::new(gl, size.0.max(1), size.1.max(1), samples, ctx.is_windowed())?;
            Ok(GlGfx {
                scene: RefCell::new(scene),
                text: RefCell::new(text),
                debug_draw: RefCell::new(debug_draw),
                ui: RefCell::new(ui),
                push_constants,
                target: Some(target),
                window_size: size,
                samples,
                clear: crate::color::linear_clear(desc.clear_color),
                frames_submitted: 0,
                fences: VecDeque::new(),
                timers: VecDeque::new(),
                gpu_times: None,
                timed: desc.gpu_timing,
                garbage,
                counter,
                textures,
                point_size_range: (range[0].max(1.0), range[1].max(1.0)),
                ctx,
            })
        }
    }

    fn gl(&self) -> &glow::Context {
        &self.ctx.gl
    }

    /// The glow context (the raw-GL escape hatch).
    pub fn context(&self) -> &glow::Context {
        &self.ctx.gl
    }

    fn target_size(&self) -> (u32, u32) {
        self.target.as_ref().map_or((0, 0), |t| (t.width, t.height))
    }
}

impl Backend for GlGfx {
    fn kind(&self) -> BackendKind {
        BackendKind::Gl
    }

    fn size(&self) -> (u32, u32) {
        self.target_size()
    }

    fn validation(&self) -> Arc<ValidationCounter> {
        self.counter.clone()
    }

    fn frames_submitted(&self) -> u64 {
        self.frames_submitted
    }

    fn create_buffer(&self, name: &str, _usage: BufferUsage, bytes: &[u8]) -> Result<GpuBuffer> {
        let gl = self.gl();
        // GL sizes are GLsizeiptr, but glow (and many drivers) take them as 32-bit: a larger
        // size would wrap to a negative one (GL_INVALID_VALUE) instead of an error here.
        let size = i32::try_from(bytes.len()).map_err(|_| Error::OutOfMemory {
            object: name.into(),
            bytes: bytes.len() as u64,
            reason: format!("GL buffers here hold at most {} bytes", i32::MAX),
        })?;
        // SAFETY: the context is current on this thread.
        unsafe {
            let buffer = gl.create_buffer().map_err(|e| Error::Gl(format!("glCreateBuffer {name}: {e}")))?;
            // COPY_WRITE_BUFFER: a binding point that disturbs no vertex-array or uniform state.
            gl.bind_buffer(glow::COPY_WRITE_BUFFER, Some(buffer));
            gl.buffer_storage(glow::COPY_WRITE_BUFFER, size, Some(bytes), 0);
            gl.bind_buffer(glow::COPY_WRITE_BUFFER, None);
            gl.object_label(glow::BUFFER, buffer.0.get(), Some(name));
            let object = GlBuffer { name: buffer, garbage: self.garbage.clone() };
            Ok(GpuBuffer { handle: u64::from(buffer.0.get()), size: bytes.len() as u64, object: Box::new(object) })
        }
    }

    fn create_texture(&self, name: &str, width: u32, height: u32, rgba: &[u8], options: TextureOptions) -> Result<GpuTexture> {
        // SAFETY: the context is current on this thread.
        unsafe { self.textures.texture(self.gl(), name, width, height, rgba, options) }
    }

    fn create_cube_texture(&self, name: &str, size: u32, faces: &[u8], options: TextureOptions) -> Result<GpuTexture> {
        // SAFETY: the context is current on this thread.
        unsafe { self.textures.cube_texture(self.gl(), name, size, faces, options) }
    }

    fn create_pipeline(&self, desc: &PipelineDesc<'_>) -> Result<GpuPipeline> {
        // SAFETY: the context is current on this thread.
        let p = unsafe { pipeline::create(self.gl(), desc, &self.garbage)? };
        Ok(GpuPipeline { name: desc.name.to_string(), push_constant_size: desc.push_constant_size, object: Box::new(p) })
    }

    fn create_material_binding(&self, _name: &str, _material: &MaterialBinding) -> Result<GpuBinding> {
        // GL binds the uniform block and the maps one by one (`scene::bind_material`).
        Ok(GpuBinding::default())
    }

    fn create_atlas_binding(&self, _name: &str, _atlas: &TextureHandle) -> Result<GpuBinding> {
        Ok(GpuBinding::default())
    }

    fn resize(&mut self, width: u32, height: u32) {
        self.window_size = (width, height);
    }

    fn begin_frame(&mut self) -> Result<Option<(u32, u32)>> {
        // SAFETY: the context is current on this thread.
        unsafe {
            if self.fences.len() >= FRAMES_IN_FLIGHT
                && let Some(fence) = self.fences.pop_front()
            {
                self.gl().client_wait_sync(fence, glow::SYNC_FLUSH_COMMANDS_BIT, i32::MAX);
                self.gl().delete_sync(fence);
                // The frame is done, so its timestamps are available.
                if let Some(Some(timer)) = self.timers.pop_front() {
                    self.gpu_times = GpuPassTimes::from_marks(&timer.read(self.gl()));
                }
            }
            self.garbage.collect(self.gl());
            let (w, h) = self.window_size;
            if w == 0 || h == 0 {
                return Ok(None);
            }
            if self.ctx.is_windowed() && self.target_size() != (w, h) {
                self.ctx.resize(w, h);
                if let Some(old) = self.target.take() {
                    old.destroy(self.gl());
                }
                self.target = Some(Target::new(self.gl(), w, h, self.samples, true)?);
            }
            let Some(target) = &self.target else { return Ok(None) };
            let timer = if self.timed { timing::FrameTimer::new(self.gl()) } else { None };
            if let Some(timer) = &timer {
                timer.mark(self.gl(), GpuMark::MainStart);
            }
            self.timers.push_back(timer);
            target.begin(self.gl(), self.clear);
            Ok(Some((target.width, target.height)))
        }
    }

    fn draw(&self, draw: &CustomDraw<'_>) -> Result<()> {
        let Some(p) = draw.pipeline.object.downcast_ref::<GlPipeline>() else {
            return Err(Error::InvalidArgument(format!("pipeline {} was made by another backend", draw.pipeline.name)));
        };
        let gl = self.gl();
        // SAFETY: the context is current; the target is bound; the names are alive this frame.
        unsafe {
            p.bind(gl);
            if !draw.constants.is_empty() {
                self.push_constants.upload(gl, draw.constants);
                gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push_constants.buffer));
            }
            for (binding, &buffer) in draw.vertex_buffers.iter().enumerate() {
                let stride = p.strides.get(binding).copied().unwrap_or(0) as i32;
                gl.bind_vertex_buffer(binding as u32, state::buffer(buffer), 0, stride);
            }
            let count = draw.range.len() as i32;
            match draw.index_buffer {
                Some(indices) => {
                    gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, state::buffer(indices));
                    gl.draw_elements(p.mode, count, glow::UNSIGNED_INT, draw.range.start as i32 * 4);
                }
                None => gl.draw_arrays(p.mode, draw.range.start as i32, count),
            }
            gl.bind_vertex_array(None);
        }
        Ok(())
    }

    fn draw_scene(&self, batch: &mut SceneBatch) -> Result<()> {
        let Some(target) = &self.target else { return Ok(()) };
        let timer = self.timers.back().and_then(Option::as_ref);
        // SAFETY: the context is current; the target is bound (begin_frame).
        unsafe {
            let recorded = self.scene.borrow_mut().record(self.gl(), batch, target, timer);
            if let Some(timer) = timer {
                timer.mark(self.gl(), GpuMark::SceneEnd);
            }
            recorded
        }
    }

    fn warm_scene(&self, batch: &mut SceneBatch) -> Result<usize> {
        // SAFETY: the context is current on this thread.
        unsafe { self.scene.borrow_mut().warm(self.gl(), batch) }
    }

    fn scene_pipeline_count(&self) -> usize {
        self.scene.borrow().program_count()
    }

    fn gpu_frame_time(&self) -> Option<std::time::Duration> {
        self.gpu_times.map(|t| t.0)
    }

    fn gpu_pass_times(&self) -> Option<GpuPassTimes> {
        self.gpu_times.map(|t| t.1)
    }

    fn draw_debug(&self, batch: &DebugBatch) -> Result<u32> {
        // SAFETY: as draw_scene.
        unsafe { self.debug_draw.borrow_mut().record(self.gl(), batch) }
    }

    fn point_size_range(&self) -> (f32, f32) {
        self.point_size_range
    }

    fn rebuild_builtin_pipelines(&self) -> Result<()> {
        let gl = self.gl();
        // SAFETY: the context is current on this thread.
        unsafe {
            self.scene.borrow_mut().forget_programs(gl);
            self.text.borrow_mut().program.relink(gl)?;
            self.ui.borrow_mut().program.relink(gl)?;
            self.debug_draw.borrow_mut().program.relink(gl)
        }
    }

    fn draw_ui(&self, batch: &UiBatch) -> Result<u32> {
        let (w, h) = self.target_size();
        // SAFETY: as draw_scene.
        unsafe { self.ui.borrow_mut().record(self.gl(), w, h, batch) }
    }

    fn draw_text(&self, batch: &TextBatch) -> Result<u32> {
        let (w, h) = self.target_size();
        // SAFETY: as draw_scene.
        unsafe { self.text.borrow_mut().record(self.gl(), w, h, batch) }
    }

    fn end_frame(&mut self, capture: bool) -> Result<Option<image::RgbaImage>> {
        let gl = &self.ctx.gl;
        let Some(target) = &self.target else { return Ok(None) };
        // SAFETY: the context is current on this thread.
        let image = unsafe {
            if let Some(Some(timer)) = self.timers.back() {
                timer.mark(gl, GpuMark::FrameEnd);
            }
            let image = target.end(gl, capture, self.ctx.is_windowed());
            match gl.fence_sync(glow::SYNC_GPU_COMMANDS_COMPLETE, 0) {
                Ok(fence) => self.fences.push_back(fence),
                // No fence to wait on: the frame's timer could never be read in step.
                Err(_) => {
                    if let Some(Some(timer)) = self.timers.pop_back() {
                        timer.delete(gl);
                    }
                }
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

    fn wait_idle(&self) -> Result<()> {
        // SAFETY: the context is current on this thread.
        unsafe { self.gl().finish() };
        Ok(())
    }

    fn as_any(&self) -> &dyn Any {
        self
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
            for timer in self.timers.drain(..).flatten() {
                timer.delete(gl);
            }
            self.scene.borrow().destroy(gl);
            self.text.borrow().program.destroy(gl);
            self.debug_draw.borrow().program.destroy(gl);
            self.ui.borrow().program.destroy(gl);
            self.push_constants.destroy(gl);
            if let Some(t) = self.target.take() {
                t.destroy(gl);
            }
            self.garbage.collect(gl);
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
        assert_eq!(crate::backend::validation::gl_process_counts().errors, 0, "a detached counter stays out of the exit line");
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
