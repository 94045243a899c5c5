//! The debug-draw batch on GL: the same `debug.vert` / `debug.frag` and packed [`DebugBatch`]
//! as Vulkan, one draw per non-empty kind with that kind's render state. The push constant
//! (the view-projection matrix) is a uniform block at the GL push-constant binding.

use glow::HasContext;

use super::state;
use super::streamed::StreamedProgram;
use crate::backend::batch::{DEBUG_VERTEX_SIZE, DebugBatch, DebugDraw};
use crate::backend::desc::Topology;
use crate::error::Result;

pub(crate) struct GlDebugDraw {
    pub program: StreamedProgram,
    draws: Vec<DebugDraw>,
}

impl GlDebugDraw {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        let attributes = [(0u32, 3, 0u32), (1, 1, 12), (2, 4, 16)];
        // SAFETY: the caller guarantees a current context.
        let program = unsafe { StreamedProgram::new(gl, "debug draw", ("debug.vert", "debug.frag"), &attributes, DEBUG_VERTEX_SIZE)? };
        Ok(GlDebugDraw { program, draws: Vec::new() })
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
        let len = batch.vertex_count() * DEBUG_VERTEX_SIZE as usize;
        // SAFETY: the caller guarantees a current context.
        unsafe {
            self.program.bind(gl, len, |out| batch.pack(out, draws), bytemuck::bytes_of(&batch.view_projection))?;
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
}
