//! What the text and debug-draw batches share on GL: a program of two built-in shaders, a
//! vertex array of float attributes from one interleaved stream rewritten every frame, and the
//! push-constant block (a uniform buffer at the GL push-constant binding).

use glow::HasContext;

use super::stream::Stream;
use super::{PUSH_CONSTANT_BINDING, program};
use crate::error::{Error, Result};
use crate::shaders::builtin_gl;

pub(crate) struct StreamedProgram {
    name: &'static str,
    shaders: (&'static str, &'static str),
    stride: i32,
    pub program: glow::Program,
    vao: glow::VertexArray,
    vertices: Stream,
    push: Stream,
}

impl StreamedProgram {
    /// `shaders` (vertex, fragment) linked as `name`, reading `(location, floats, byte offset)`
    /// attributes from vertices `stride` bytes apart.
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(
        gl: &glow::Context,
        name: &'static str,
        shaders: (&'static str, &'static str),
        attributes: &[(u32, i32, u32)],
        stride: u64,
    ) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let program = link(gl, name, shaders)?;
            let vao = gl.create_vertex_array().map_err(|e| Error::Gl(format!("glCreateVertexArray {name}: {e}")))?;
            gl.bind_vertex_array(Some(vao));
            for &(location, components, offset) in attributes {
                gl.enable_vertex_attrib_array(location);
                gl.vertex_attrib_format_f32(location, components, glow::FLOAT, false, offset);
                gl.vertex_attrib_binding(location, 0);
            }
            gl.bind_vertex_array(None);
            Ok(StreamedProgram {
                name,
                shaders,
                stride: stride as i32,
                program,
                vao,
                vertices: Stream::new(gl, &format!("{name}.vertices"), glow::ARRAY_BUFFER)?,
                push: Stream::new(gl, &format!("{name}.push constants"), glow::UNIFORM_BUFFER)?,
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
            let program = link(gl, self.name, self.shaders)?;
            gl.delete_program(std::mem::replace(&mut self.program, program));
        }
        Ok(())
    }

    /// Fills the vertex stream with `len` bytes that `write` packs, uploads `push`, and binds
    /// the program, its vertex array and both buffers for drawing; unbind the vertex array after.
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn bind(&self, gl: &glow::Context, len: usize, write: impl FnOnce(&mut [u8]), push: &[u8]) -> Result<()> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            self.vertices.fill(gl, len, write)?;
            self.push.upload(gl, push);
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, PUSH_CONSTANT_BINDING, Some(self.push.buffer));
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_vertex_buffer(0, Some(self.vertices.buffer), 0, self.stride);
        }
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

/// # Safety
/// `gl` is current on this thread.
unsafe fn link(gl: &glow::Context, name: &str, (vertex, fragment): (&'static str, &'static str)) -> Result<glow::Program> {
    // SAFETY: the caller guarantees a current context.
    unsafe { program::link(gl, name, (vertex, builtin_gl(vertex)?), (fragment, builtin_gl(fragment)?)) }
}
