//! Text on GL: the same `text.vert` / `text.frag`, the same packed `TextFrame` as Vulkan, one
//! draw per font. The vertex shader's push constant (the target size) is a uniform block at
//! the GL push-constant binding.

use std::sync::Arc;

use glow::HasContext;

use super::scene::{bind_texture, set_blend};
use super::stream::Stream;
use super::{PUSH_CONSTANT_BINDING, program};
use crate::error::{Error, Result};
use crate::render::binding::TextureBinding;
use crate::render::shaders::builtin_gl;
use crate::render::text::{Font, TEXT_VERTEX_SIZE, TextDraw, TextFrame};

/// The texture unit of the atlas (set 0, binding 0).
const ATLAS_UNIT: u32 = 0;

pub(crate) struct GlText {
    program: glow::Program,
    vao: glow::VertexArray,
    vertices: Stream,
    push: Stream,
    pub builtin: Arc<Font>,
    pub last_draws: u32,
    draws: Vec<TextDraw>,
}

impl GlText {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context, builtin: Font) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let program = program::link(gl, "text", ("text.vert", builtin_gl("text.vert")?), ("text.frag", builtin_gl("text.frag")?))?;
            let vao = gl.create_vertex_array().map_err(|e| Error::Gl(format!("glCreateVertexArray text: {e}")))?;
            gl.bind_vertex_array(Some(vao));
            for (location, components, offset) in [(0u32, 2, 0u32), (1, 2, 8), (2, 4, 16)] {
                gl.enable_vertex_attrib_array(location);
                gl.vertex_attrib_format_f32(location, components, glow::FLOAT, false, offset);
                gl.vertex_attrib_binding(location, 0);
            }
            gl.bind_vertex_array(None);
            Ok(GlText {
                program,
                vao,
                vertices: Stream::new(gl, "text.vertices", glow::ARRAY_BUFFER)?,
                push: Stream::new(gl, "text.push constants", glow::UNIFORM_BUFFER)?,
                builtin: Arc::new(builtin),
                last_draws: 0,
                draws: Vec::new(),
            })
        }
    }

    /// Draws the frame's text over the scene.
    ///
    /// # Safety
    /// `gl` is current on this thread; every name drawn with is alive until the frame's
    /// garbage collection.
    pub unsafe fn record(&mut self, gl: &glow::Context, width: u32, height: u32, frame: &TextFrame) -> Result<()> {
        self.last_draws = 0;
        if frame.is_empty() {
            return Ok(());
        }
        let (builtin, draws) = (self.builtin.binding, &mut self.draws);
        // SAFETY: the caller guarantees a current context; the atlases are alive this frame.
        unsafe {
            let len = frame.vertex_count() * TEXT_VERTEX_SIZE as usize;
            self.vertices.fill(gl, len, |out| frame.pack(builtin, out, draws))?;
            self.push.upload(gl, bytemuck::cast_slice(&[width as f32, height as f32]));
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push.buffer));
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_vertex_buffer(0, Some(self.vertices.buffer), 0, TEXT_VERTEX_SIZE as i32);
            gl.disable(glow::DEPTH_TEST);
            gl.disable(glow::CULL_FACE);
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
            set_blend(gl, true);
            for &(binding, first, count) in &self.draws {
                let TextureBinding::Gl(names) = binding else { continue };
                bind_texture(gl, ATLAS_UNIT, names);
                gl.draw_arrays(glow::TRIANGLES, first as i32, count as i32);
            }
            gl.bind_vertex_array(None);
        }
        self.last_draws = self.draws.len() as u32;
        Ok(())
    }

    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; nothing uses
    /// them afterwards (call once).
    pub unsafe fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.delete_program(self.program);
            gl.delete_vertex_array(self.vao);
            self.vertices.destroy(gl);
            self.push.destroy(gl);
        }
    }
}
