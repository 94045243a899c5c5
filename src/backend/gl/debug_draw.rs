//! The debug-draw batch on GL: the same `debug.vert` / `debug.frag` and packed [`DebugBatch`]
//! as Vulkan, one draw per non-empty kind with that kind's render state. The push constant
//! (the view-projection matrix) is a uniform block at the GL push-constant binding.

use glow::HasContext;

use super::stream::Stream;
use super::{PUSH_CONSTANT_BINDING, program, state};
use crate::backend::batch::{DEBUG_VERTEX_SIZE, DebugBatch, DebugDraw};
use crate::backend::desc::Topology;
use crate::error::{Error, Result};
use crate::shaders::builtin_gl;

pub(crate) struct GlDebugDraw {
    program: glow::Program,
    vao: glow::VertexArray,
    vertices: Stream,
    push: Stream,
    draws: Vec<DebugDraw>,
}

impl GlDebugDraw {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let program = link(gl)?;
            let vao = gl.create_vertex_array().map_err(|e| Error::Gl(format!("glCreateVertexArray debug draw: {e}")))?;
            gl.bind_vertex_array(Some(vao));
            for (location, components, offset) in [(0u32, 3, 0u32), (1, 1, 12), (2, 4, 16)] {
                gl.enable_vertex_attrib_array(location);
                gl.vertex_attrib_format_f32(location, components, glow::FLOAT, false, offset);
                gl.vertex_attrib_binding(location, 0);
            }
            gl.bind_vertex_array(None);
            Ok(GlDebugDraw {
                program,
                vao,
                vertices: Stream::new(gl, "debug draw.vertices", glow::ARRAY_BUFFER)?,
                push: Stream::new(gl, "debug draw.push constants", glow::UNIFORM_BUFFER)?,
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
            let program = link(gl)?;
            gl.delete_program(std::mem::replace(&mut self.program, program));
        }
        Ok(())
    }

    /// Draws the frame's debug lines and points; returns the draw calls.
    ///
    /// # Safety
    /// `gl` is current on this thread, with the frame's target bound.
    pub unsafe fn record(&mut self, gl: &glow::Context, batch: &DebugBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let draws = &mut self.draws;
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let len = batch.vertex_count() * DEBUG_VERTEX_SIZE as usize;
            self.vertices.fill(gl, len, |out| batch.pack(out, draws))?;
            self.push.upload(gl, bytemuck::bytes_of(&batch.view_projection));
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push.buffer));
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_vertex_buffer(0, Some(self.vertices.buffer), 0, DEBUG_VERTEX_SIZE as i32);
            for &(kind, first, count) in &self.draws {
                let render_state = kind.state();
                state::apply(gl, &render_state);
                let mode = if render_state.topology == Topology::Points { glow::POINTS } else { glow::LINES };
                gl.draw_arrays(mode, first as i32, count as i32);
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

/// # Safety
/// `gl` is current on this thread.
unsafe fn link(gl: &glow::Context) -> Result<glow::Program> {
    // SAFETY: the caller guarantees a current context.
    unsafe { program::link(gl, "debug draw", ("debug.vert", builtin_gl("debug.vert")?), ("debug.frag", builtin_gl("debug.frag")?)) }
}
