//! lucerna's neutral render state in GL terms: the one place it is mapped, for the scene's
//! pipelines, the text and user pipelines alike (GL has no pipeline objects: the state is set
//! before the draws that use it).

use glow::HasContext;

use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// The GL primitive mode of a topology.
pub(crate) fn mode(topology: Topology) -> u32 {
    match topology {
        Topology::Triangles => glow::TRIANGLES,
        Topology::TriangleStrip => glow::TRIANGLE_STRIP,
        Topology::Lines => glow::LINES,
        Topology::LineStrip => glow::LINE_STRIP,
        Topology::Points => glow::POINTS,
    }
}

/// Sets `state`: culling, polygon mode, depth test and write, blending. Strips restart at
/// `RESTART_INDEX` through `PRIMITIVE_RESTART_FIXED_INDEX`, on for the whole context.
///
/// # Safety
/// `gl` is current on this thread.
pub(crate) unsafe fn apply(gl: &glow::Context, state: &RenderState) {
    // SAFETY: the caller guarantees a current context.
    unsafe {
        match state.cull {
            Cull::None => gl.disable(glow::CULL_FACE),
            Cull::Back | Cull::Front => {
                gl.enable(glow::CULL_FACE);
                gl.cull_face(if state.cull == Cull::Back { glow::BACK } else { glow::FRONT });
            }
        }
        let lines = state.wireframe && state.topology.is_triangles();
        gl.polygon_mode(glow::FRONT_AND_BACK, if lines { glow::LINE } else { glow::FILL });
        if state.depth_test {
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LESS);
            gl.depth_mask(state.depth_write);
        } else {
            gl.disable(glow::DEPTH_TEST);
        }
        // As the Vulkan pipelines blend: colour `src·α + dst·(1−α)` (premultiplied: `src +
        // dst·(1−α)`), alpha `src + dst·(1−α)`.
        let src_color = match state.blend {
            Blend::Alpha => Some(glow::SRC_ALPHA),
            Blend::Premultiplied => Some(glow::ONE),
            Blend::Opaque => None,
        };
        match src_color {
            Some(src_color) => {
                gl.enable(glow::BLEND);
                gl.blend_equation(glow::FUNC_ADD);
                gl.blend_func_separate(src_color, glow::ONE_MINUS_SRC_ALPHA, glow::ONE, glow::ONE_MINUS_SRC_ALPHA);
            }
            None => gl.disable(glow::BLEND),
        }
    }
}

/// Binds a texture and its sampler (raw names) to a texture unit.
///
/// # Safety
/// `gl` is current on this thread; the names are alive.
pub(crate) unsafe fn bind_texture(gl: &glow::Context, unit: u32, texture: crate::backend::batch::TextureHandle) {
    // SAFETY: the caller guarantees a current context.
    unsafe {
        gl.active_texture(glow::TEXTURE0 + unit);
        gl.bind_texture(glow::TEXTURE_2D, std::num::NonZeroU32::new(texture.image as u32).map(glow::NativeTexture));
        gl.bind_sampler(unit, std::num::NonZeroU32::new(texture.sampler as u32).map(glow::NativeSampler));
    }
}

/// Binds a cube map and its sampler to `unit`.
///
/// # Safety
/// `gl` is current; the names are alive.
pub(crate) unsafe fn bind_cube_texture(gl: &glow::Context, unit: u32, texture: crate::backend::batch::TextureHandle) {
    // SAFETY: the caller guarantees a current context.
    unsafe {
        gl.active_texture(glow::TEXTURE0 + unit);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, std::num::NonZeroU32::new(texture.image as u32).map(glow::NativeTexture));
        gl.bind_sampler(unit, std::num::NonZeroU32::new(texture.sampler as u32).map(glow::NativeSampler));
    }
}

/// A buffer name from its raw handle (`None` for 0).
pub(crate) fn buffer(raw: u64) -> Option<glow::Buffer> {
    std::num::NonZeroU32::new(raw as u32).map(glow::NativeBuffer)
}
