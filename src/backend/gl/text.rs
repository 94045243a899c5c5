//! The text batch on GL: the same `text.vert` / `text.frag`, the same packed [`TextBatch`] as
//! Vulkan, one draw per atlas. The vertex shader's push constant (the target size) is a
//! uniform block at the GL push-constant binding.

use glow::HasContext;

use super::state::{self, bind_texture};
use super::streamed::StreamedProgram;
use crate::backend::batch::{TEXT_STATE, TEXT_VERTEX_SIZE, TextBatch, TextDraw};
use crate::error::Result;

/// The texture unit of the atlas (set 0, binding 0).
const ATLAS_UNIT: u32 = 0;

pub(crate) struct GlText {
    pub program: StreamedProgram,
    draws: Vec<TextDraw>,
}

impl GlText {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        let attributes = [(0u32, 2, 0u32), (1, 2, 8), (2, 4, 16)];
        // SAFETY: the caller guarantees a current context.
        let program = unsafe { StreamedProgram::new(gl, "text", ("text.vert", "text.frag"), &attributes, TEXT_VERTEX_SIZE)? };
        Ok(GlText { program, draws: Vec::new() })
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
        let len = batch.vertex_count() * TEXT_VERTEX_SIZE as usize;
        // SAFETY: the caller guarantees a current context; the atlases are alive this frame.
        unsafe {
            self.program.bind(gl, len, |out| batch.pack(out, draws), bytemuck::cast_slice(&[width as f32, height as f32]))?;
            state::apply(gl, &TEXT_STATE);
            for &(binding, first, count) in &self.draws {
                bind_texture(gl, ATLAS_UNIT, binding.texture);
                gl.draw_arrays(glow::TRIANGLES, first as i32, count as i32);
            }
            gl.bind_vertex_array(None);
        }
        Ok(self.draws.len() as u32)
    }
}
