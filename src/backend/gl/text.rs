//! The text batch on GL: the same `text.vert` / `text.frag`, the same packed [`TextBatch`] as
//! Vulkan, one draw per atlas. The vertex shader's push constant (the target size) is a
//! uniform block at the GL push-constant binding.

use glow::HasContext;

use super::state::{self, bind_texture};
use super::stream::Stream;
use super::{PUSH_CONSTANT_BINDING, program};
use crate::backend::batch::{TEXT_STATE, TEXT_VERTEX_SIZE, TextBatch, TextDraw};
use crate::error::{Error, Result};
use crate::shaders::builtin_gl;

/// The texture unit of the atlas (set 0, binding 0).
const ATLAS_UNIT: u32 = 0;

pub(crate) struct GlText {
    program: glow::Program,
    vao: glow::VertexArray,
    vertices: Stream,
    push: Stream,
    draws: Vec<TextDraw>,
}

impl GlText {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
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
                draws: Vec::new(),
            })
        }
    }

    /// Links the program again from the built-in shaders as they are now (hot reload).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn relink(&mut self, gl: &glow::Context) -> Result<()> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let program = program::link(gl, "text", ("text.vert", builtin_gl("text.vert")?), ("text.frag", builtin_gl("text.frag")?))?;
            gl.delete_program(std::mem::replace(&mut self.program, program));
        }
        Ok(())
    }

    /// Draws the frame's text over the scene; returns the draw calls.
    ///
    /// # Safety
    /// `gl` is current on this thread; every name drawn with is alive until the frame's
    /// garbage collection.
    pub unsafe fn record(&mut self, gl: &glow::Context, width: u32, height: u32, batch: &TextBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let draws = &mut self.draws;
        // SAFETY: the caller guarantees a current context; the atlases are alive this frame.
        unsafe {
            let len = batch.vertex_count() * TEXT_VERTEX_SIZE as usize;
            self.vertices.fill(gl, len, |out| batch.pack(out, draws))?;
            self.push.upload(gl, bytemuck::cast_slice(&[width as f32, height as f32]));
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push.buffer));
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_vertex_buffer(0, Some(self.vertices.buffer), 0, TEXT_VERTEX_SIZE as i32);
            state::apply(gl, &TEXT_STATE);
            for &(binding, first, count) in &self.draws {
                bind_texture(gl, ATLAS_UNIT, binding.texture);
                gl.draw_arrays(glow::TRIANGLES, first as i32, count as i32);
            }
            gl.bind_vertex_array(None);
        }
        Ok(self.draws.len() as u32)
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
