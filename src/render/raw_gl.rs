//! The raw-GL escape hatch (feature `opengl`): the one module of the renderer that names GL.

use super::gfx::Gfx;
use crate::backend::gl::GlGfx;

impl Gfx {
    /// The GL context (escape hatch to raw GL through `glow`, current on this thread while
    /// the app runs); `None` on Vulkan. The engine sets again, before its own draws, the state
    /// it uses (program, vertex array, buffers, textures, blend, depth, cull, polygon mode);
    /// leave anything else (scissor, colour mask, framebuffer binding) as you found it.
    pub fn gl(&self) -> Option<&glow::Context> {
        self.backend.as_any().downcast_ref::<GlGfx>().map(GlGfx::context)
    }
}
