//! A frame's shadow views, below the boundary: each is one depth-only pass of the frame's
//! shadow casters into one layer of the shadow map array, which the lit shaders then sample
//! (`shaders/include/shadow.glsl`). `render::shadow` plans them (cascades, spot cones, cube
//! faces); both backends render and bind them the same way.
//!
//! Layout: every view is a layer of one 2D depth array, as large as the frame's largest view;
//! a smaller view uses the top-left `resolution × resolution` texels of its layer (the shader
//! scales its coordinates), so each light keeps its own resolution in one texture binding.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};

use super::scene::{DrawHeader, PreparedDraw};

/// Lights that cast shadows in one frame: the first ones added with shadows; later ones are
/// lit without (`render::shadow` says so once in the log).
pub const MAX_SHADOWED_LIGHTS: usize = 4;

/// Views (layers) one frame may have: four shadowed point lights of six faces each.
/// `MAX_SHADOW_VIEWS` in `shaders/include/shadow.glsl`.
pub const MAX_SHADOW_VIEWS: usize = 6 * MAX_SHADOWED_LIGHTS;

/// One light's view of the casters: a depth-only pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowView {
    /// World → the light's clip space (depth 0..1, +Y up as the cameras' are).
    pub view_projection: Mat4,
    /// Texels per side.
    pub resolution: u32,
    /// Constant depth bias of the casters, in units of the depth buffer's smallest step.
    pub depth_bias: f32,
    /// Depth bias of the casters per unit of depth slope.
    pub slope_bias: f32,
    /// How far receivers move along their normal before the lookup, in world units (for
    /// perspective views: per unit of distance from the light).
    pub normal_offset: f32,
}

/// A view as the lit shaders read it (std140, 80 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct GpuShadowView {
    view_projection: Mat4,
    /// x layer, y texture coordinate scale (`resolution / map size`), z 1 / resolution, w normal
    /// offset.
    params: Vec4,
}

const _: () = assert!(std::mem::size_of::<GpuShadowView>() == 80);

/// Bytes of the lit shaders' shadow view block (all of it is bound).
pub const SHADOW_VIEWS_SIZE: u64 = (MAX_SHADOW_VIEWS * std::mem::size_of::<GpuShadowView>()) as u64;

/// The side of the frame's shadow map array: its largest view (0: no views).
pub fn shadow_map_size(views: &[ShadowView]) -> u32 {
    views.iter().map(|v| v.resolution).max().unwrap_or(0)
}

/// The views' block for the shaders, every entry past the views zeroed.
pub fn gpu_shadow_views(views: &[ShadowView]) -> [GpuShadowView; MAX_SHADOW_VIEWS] {
    let size = shadow_map_size(views).max(1) as f32;
    let mut out = [GpuShadowView::zeroed(); MAX_SHADOW_VIEWS];
    for (i, (slot, v)) in out.iter_mut().zip(views).enumerate() {
        let res = v.resolution.max(1) as f32;
        *slot = GpuShadowView { view_projection: v.view_projection, params: Vec4::new(i as f32, res / size, 1.0 / res, v.normal_offset) };
    }
    out
}

/// Whether a draw casts shadows: opaque and cut-out triangles of lit materials (blended
/// surfaces, lines, points and unlit materials — markers, skies — do not).
pub fn casts_shadow(header: &DrawHeader) -> bool {
    let key = &header.key;
    key.lit && !key.blend && key.topology.is_triangles()
}

/// The frame's draws that cast shadows.
pub fn shadow_casters(draws: &[PreparedDraw]) -> impl Iterator<Item = &PreparedDraw> {
    draws.iter().filter(|(h, _, _)| casts_shadow(h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shader_holds_as_many_views_as_the_host_thinks() {
        let glsl = include_str!("../../../shaders/include/shadow.glsl");
        assert!(glsl.contains(&format!("#define MAX_SHADOW_VIEWS {MAX_SHADOW_VIEWS}\n")));
    }

    #[test]
    fn smaller_views_use_a_corner_of_the_largest_views_layer() {
        let view =
            |resolution| ShadowView { view_projection: Mat4::IDENTITY, resolution, depth_bias: 1.0, slope_bias: 1.0, normal_offset: 0.5 };
        let views = [view(2048), view(512)];
        assert_eq!(shadow_map_size(&views), 2048);
        assert_eq!(shadow_map_size(&[]), 0);
        let gpu = gpu_shadow_views(&views);
        assert_eq!(gpu[0].params, Vec4::new(0.0, 1.0, 1.0 / 2048.0, 0.5));
        assert_eq!(gpu[1].params, Vec4::new(1.0, 0.25, 1.0 / 512.0, 0.5));
        assert_eq!(gpu[2], GpuShadowView::zeroed());
    }
}
