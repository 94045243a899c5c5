//! The UI batch on GL: the same `ui.vert` / `ui.frag` and packed [`UiBatch`] as Vulkan, one
//! draw per texture and clip rectangle, each under its scissor.

use glow::HasContext;

use super::state::{self, bind_texture};
use super::streamed::StreamedProgram;
use crate::backend::batch::{UI_STATE, UI_VERTEX_SIZE, UiBatch};
use crate::error::Result;

/// The texture unit of the UI texture (set 0, binding 0).
const TEXTURE_UNIT: u32 = 0;

pub(crate) struct GlUi {
    pub program: StreamedProgram,
}

impl GlUi {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        let attributes = [(0u32, 2, 0u32), (1, 2, 8), (2, 4, 16)];
        // SAFETY: the caller guarantees a current context.
        let program = unsafe { StreamedProgram::new(gl, "ui", ("ui.vert", "ui.frag"), &attributes, UI_VERTEX_SIZE)? };
        Ok(GlUi { program })
    }

    /// Draws the frame's UI; returns the draw calls. Scissoring is off again afterwards.
    ///
    /// # Safety
    /// `gl` is current on this thread; every name drawn with is alive until the frame's
    /// garbage collection.
    pub unsafe fn record(&mut self, gl: &glow::Context, width: u32, height: u32, batch: &UiBatch) -> Result<u32> {
        if batch.is_empty() {
            return Ok(0);
        }
        let len = batch.vertices.len() * UI_VERTEX_SIZE as usize;
        // SAFETY: the caller guarantees a current context; the textures are alive this frame.
        unsafe {
            self.program.bind(gl, len, |out| batch.pack(out), bytemuck::cast_slice(&[width as f32, height as f32]))?;
            state::apply(gl, &UI_STATE);
            gl.enable(glow::SCISSOR_TEST);
            for draw in &batch.draws {
                // The clip-control origin is the upper left (as Vulkan's), so window rows count
                // from the top, as the clip rectangles do.
                let [x, y, w, h] = draw.clip;
                gl.scissor(x as i32, y as i32, w as i32, h as i32);
                bind_texture(gl, TEXTURE_UNIT, draw.texture.texture);
                gl.draw_arrays(glow::TRIANGLES, draw.first as i32, draw.count as i32);
            }
            gl.disable(glow::SCISSOR_TEST);
            gl.bind_vertex_array(None);
        }
        Ok(batch.draws.len() as u32)
    }
}
