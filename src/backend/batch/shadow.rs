//! A frame's shadow views, below the boundary: each is one depth-only pass of the frame's
//! shadow casters into one layer of the shadow map array, which the lit shaders then sample
//! (`shaders/include/shadow.glsl`). `render::shadow` plans them (cascades, spot cones, cube
//! faces); both backends render and bind them the same way.
//!
//! Layout: every view is a layer of one 2D depth array, as large as the frame's largest view;
//! a smaller view uses the top-left `resolution × resolution` texels of its layer (the shader
//! scales its coordinates), so each light keeps its own resolution in one texture binding.
//!
//! Views sit at fixed slots ([`view_slots`]): the shaders compute a light's views from its rank
//! among the shadowed lights of its kind, a constant in the shader, so a spot light's view and
//! a directional light's cascade ends are at indices known when the pipeline is built
//! (llvmpipe loads such data once). Only the cascade a pixel falls in, and a point light's cube
//! face, are looked up per pixel.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

use super::scene::{DrawHeader, PreparedDraw};
use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// Lights that cast shadows in one frame: the first ones added with shadows; later ones are
/// lit without (`render::shadow` says so once in the log).
pub const MAX_SHADOWED_LIGHTS: usize = 4;

/// Views (layers) one frame may have: four shadowed point lights of six faces each.
/// `MAX_SHADOW_VIEWS` in `shaders/include/shadow.glsl`.
pub const MAX_SHADOW_VIEWS: usize = 6 * MAX_SHADOWED_LIGHTS;

/// Slots a directional light's cascades take, used or not (`CASCADE_SLOTS` in `shadow.glsl`).
pub const CASCADE_SLOTS: usize = 4;

/// Where each kind's views start, given how many lights of each kind cast shadows
/// (directional, point, spot): directional light `d` has slots `CASCADE_SLOTS·d ..`, then come
/// one slot per spot light, then six per point light (`shadow.glsl` computes the same).
pub fn view_slots(shadowed: [u32; 3]) -> [usize; 3] {
    let [directional, _, spot] = shadowed.map(|n| n as usize);
    let spots = CASCADE_SLOTS * directional;
    [0, spots + spot, spots]
}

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
    /// No caster lies in the view: it is not rendered, and the shaders treat it as lit.
    pub empty: bool,
    /// A cascade: xyz the camera's axis, w the distance along it where the cascade ends (the
    /// shaders pick a cascade by it). An unused cascade slot ends at `f32::MAX`; other views
    /// hold zero.
    pub cascade: Vec4,
}

impl ShadowView {
    /// What fills an unused cascade slot: never picked, never drawn.
    pub fn unused_cascade(resolution: u32) -> ShadowView {
        ShadowView {
            view_projection: Mat4::ZERO,
            resolution,
            depth_bias: 0.0,
            slope_bias: 0.0,
            normal_offset: 0.0,
            empty: true,
            cascade: Vec4::new(0.0, 0.0, 0.0, f32::MAX),
        }
    }
}

/// A view as the lit shaders read it (std140, 96 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct GpuShadowView {
    /// World → the view's layer coordinates and depth, before the divide by w: the view's
    /// view-projection followed by clip → layer coordinates (x 0.5 + 0.5·x, y 0.5 − 0.5·y,
    /// both × the share of the layer the view uses), folded here once instead of per pixel.
    lookup: Mat4,
    /// x layer, y texture coordinate scale (`resolution / map size`), z 1 / resolution, w normal
    /// offset.
    params: Vec4,
    /// [`ShadowView::cascade`].
    cascade: Vec4,
}

const _: () = assert!(std::mem::size_of::<GpuShadowView>() == 96);

/// Bytes of the lit shaders' shadow view block (all of it is bound).
pub const SHADOW_VIEWS_SIZE: u64 = (MAX_SHADOW_VIEWS * std::mem::size_of::<GpuShadowView>()) as u64;

/// The side of the frame's shadow map array: its largest view that is drawn (0: none is).
pub fn shadow_map_size(views: &[ShadowView]) -> u32 {
    views.iter().filter(|v| !v.empty).map(|v| v.resolution).max().unwrap_or(0)
}

/// The views that are drawn, each with its layer of the array: only they take one.
pub fn drawn_views(views: &[ShadowView]) -> impl Iterator<Item = (usize, &ShadowView)> {
    views.iter().filter(|v| !v.empty).enumerate()
}

/// Layers the array needs for `views`.
pub fn layer_count(views: &[ShadowView]) -> u32 {
    views.iter().filter(|v| !v.empty).count() as u32
}

/// Clip coordinates → layer coordinates of a view using `share` of its layer's side (w kept, so
/// the divide by w comes after).
fn to_layer(share: f32) -> Mat4 {
    let h = 0.5 * share;
    Mat4::from_cols(Vec4::new(h, 0.0, 0.0, 0.0), Vec4::new(0.0, -h, 0.0, 0.0), Vec4::Z, Vec4::new(h, h, 0.0, 1.0))
}

/// The views' block for the shaders, every entry past the views zeroed.
pub fn gpu_shadow_views(views: &[ShadowView]) -> [GpuShadowView; MAX_SHADOW_VIEWS] {
    let size = shadow_map_size(views).max(1) as f32;
    let mut out = [GpuShadowView::zeroed(); MAX_SHADOW_VIEWS];
    let mut next_layer = 0.0;
    for (slot, v) in out.iter_mut().zip(views) {
        let res = v.resolution.max(1) as f32;
        // Layer −1: an empty view, lit everywhere. The others in order, as `drawn_views`.
        let layer = if v.empty { -1.0 } else { next_layer };
        next_layer += if v.empty { 0.0 } else { 1.0 };
        let params = Vec4::new(layer, res / size, 1.0 / res, v.normal_offset);
        *slot = GpuShadowView { lookup: to_layer(res / size) * v.view_projection, params, cascade: v.cascade };
    }
    out
}

/// One shadow map shown small on screen (`DebugView::ShadowMaps`; `shaders/shadow_inset.vert`
/// and `.frag` read it as push constants, 32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct ShadowInset {
    /// Clip-space corners: x, y of the bottom-left, z, w of the top-right.
    pub rect: Vec4,
    /// x the array layer, y the share of the layer the view uses (its resolution over the
    /// array's side).
    pub layer: Vec4,
}

/// The insets' render state (both backends): over everything drawn, no depth.
pub const INSET_STATE: RenderState = RenderState {
    topology: Topology::TriangleStrip,
    cull: Cull::None,
    wireframe: false,
    depth_test: false,
    depth_write: false,
    blend: Blend::Opaque,
};

/// What a frame's shadow maps hold, as a 64-bit hash of its views and of every caster (mesh
/// and transform): a frame whose signature equals the one last drawn reuses the maps instead of
/// clearing and drawing them again (a still scene under still lights pays only the lookups).
/// Meshes are immutable and named by id, so equal inputs mean equal maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ShadowSignature(u64);

impl ShadowSignature {
    /// Folds in one word (a splitmix64 step: every bit of `word` reaches every bit).
    pub fn add(&mut self, word: u64) {
        let mut z = (self.0 ^ word).wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        self.0 = z ^ (z >> 31);
    }

    /// Folds in numbers, two per word.
    pub fn add_floats(&mut self, values: &[f32]) {
        for pair in values.chunks(2) {
            let low = u64::from(pair[0].to_bits());
            let high = pair.get(1).map_or(0, |v| u64::from(v.to_bits()));
            self.add(low | high << 32);
        }
    }

    /// Folds in a caster: its mesh and material (a cut-out one's holes let light through) and
    /// where it stands.
    pub fn add_caster(&mut self, (mesh_id, material_id): (u64, u64), transform: &Mat4) {
        self.add(mesh_id);
        self.add(material_id);
        self.add_floats(&transform.to_cols_array());
    }

    /// The signature of `views` drawn over the casters folded into `self`.
    pub fn with_views(mut self, views: &[ShadowView]) -> ShadowSignature {
        for v in views {
            self.add_floats(&v.view_projection.to_cols_array());
            self.add_floats(&[v.depth_bias, v.slope_bias, v.normal_offset]);
            self.add_floats(&v.cascade.to_array());
            self.add(u64::from(v.resolution) | u64::from(v.empty) << 32);
        }
        self.add(views.len() as u64);
        self
    }
}

/// The render state of every shadow view's casters (both backends): both faces (a
/// single-sided plane still blocks light from behind), depth tested and written.
pub const SHADOW_STATE: RenderState = RenderState {
    topology: Topology::Triangles,
    cull: Cull::None,
    wireframe: false,
    depth_test: true,
    depth_write: true,
    blend: Blend::Opaque,
};

/// Whether any part of the box `min..max` can lie inside the view of `view_projection` (depth
/// 0..1): false only when all eight corners are outside the same clip plane.
pub fn box_in_view(view_projection: &Mat4, min: Vec3, max: Vec3) -> bool {
    let corners: [Vec4; 8] = std::array::from_fn(|i| {
        let pick = |bit: usize, a: f32, b: f32| if i & bit == 0 { a } else { b };
        *view_projection * Vec4::new(pick(1, min.x, max.x), pick(2, min.y, max.y), pick(4, min.z, max.z), 1.0)
    });
    let planes: [fn(&Vec4) -> bool; 6] = [|c| c.x > c.w, |c| c.x < -c.w, |c| c.y > c.w, |c| c.y < -c.w, |c| c.z > c.w, |c| c.z < 0.0];
    !planes.iter().any(|outside| corners.iter().all(outside))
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
        let view = |resolution| ShadowView {
            view_projection: Mat4::IDENTITY,
            resolution,
            depth_bias: 1.0,
            slope_bias: 1.0,
            normal_offset: 0.5,
            empty: false,
            cascade: Vec4::ZERO,
        };
        let views = [view(2048), view(512)];
        assert_eq!(shadow_map_size(&views), 2048);
        let with_gap = [view(64), ShadowView { empty: true, ..view(64) }, view(64)];
        assert_eq!(drawn_views(&with_gap).map(|(layer, _)| layer).collect::<Vec<_>>(), [0, 1], "empty views take no layer");
        assert_eq!(gpu_shadow_views(&with_gap)[2].params.x, 1.0);
        assert_eq!(layer_count(&with_gap), 2);
        assert_eq!(shadow_map_size(&[]), 0);
        let gpu = gpu_shadow_views(&views);
        assert_eq!(gpu[0].params, Vec4::new(0.0, 1.0, 1.0 / 2048.0, 0.5));
        assert_eq!(gpu[1].params, Vec4::new(1.0, 0.25, 1.0 / 512.0, 0.5));
        assert_eq!(gpu[2], GpuShadowView::zeroed());
        let empty = gpu_shadow_views(&[ShadowView { empty: true, ..view(64) }]);
        assert_eq!(empty[0].params.x, -1.0, "an empty view has no layer");
    }

    #[test]
    fn signatures_change_with_any_caster_or_view() {
        let view = ShadowView {
            view_projection: Mat4::IDENTITY,
            resolution: 1024,
            depth_bias: 1.0,
            slope_bias: 1.0,
            normal_offset: 0.5,
            empty: false,
            cascade: Vec4::ZERO,
        };
        let casters = |moved: f32| {
            let mut s = ShadowSignature::default();
            s.add_caster((7, 1), &Mat4::IDENTITY);
            s.add_caster((8, 1), &Mat4::from_translation(Vec3::new(moved, 0.0, 0.0)));
            s
        };
        let base = casters(1.0).with_views(&[view]);
        assert_eq!(base, casters(1.0).with_views(&[view]), "the same inputs, the same signature");
        assert_ne!(base, casters(1.0 + 1e-6).with_views(&[view]), "a caster moved");
        assert_ne!(base, casters(1.0).with_views(&[ShadowView { depth_bias: 2.0, ..view }]), "a bias changed");
        assert_ne!(base, casters(1.0).with_views(&[view, view]), "a view more");
        assert_eq!(view_slots([2, 3, 1]), [0, 9, 8], "two directional lights' 8 slots, a spot, then the points");
        let mut other_mesh = ShadowSignature::default();
        other_mesh.add_caster((9, 1), &Mat4::IDENTITY);
        other_mesh.add_caster((8, 1), &Mat4::from_translation(Vec3::X));
        assert_ne!(base, other_mesh.with_views(&[view]), "another mesh");
    }

    #[test]
    fn boxes_are_in_a_view_unless_wholly_outside_one_plane() {
        let ortho = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0);
        assert!(!box_in_view(&ortho, Vec3::new(-0.5, -0.5, 0.5), Vec3::splat(0.9)), "in front of the near plane");
        assert!(box_in_view(&ortho, Vec3::new(-0.5, -0.5, -5.0), Vec3::new(0.5, 0.5, -4.0)));
        assert!(box_in_view(&ortho, Vec3::new(0.9, 0.9, -5.0), Vec3::new(3.0, 3.0, -4.0)), "a corner inside");
        assert!(!box_in_view(&ortho, Vec3::new(1.1, -0.5, -5.0), Vec3::new(3.0, 0.5, -4.0)), "right of it");
        let perspective = Mat4::perspective_rh(1.0, 1.0, 0.1, 10.0);
        assert!(!box_in_view(&perspective, Vec3::new(-1.0, -1.0, 1.0), Vec3::new(1.0, 1.0, 2.0)), "behind the eye");
        assert!(!box_in_view(&perspective, Vec3::new(-1.0, -1.0, -30.0), Vec3::new(1.0, 1.0, -20.0)), "past the far plane");
        assert!(box_in_view(&perspective, Vec3::new(-1.0, -1.0, -3.0), Vec3::new(1.0, 1.0, 3.0)), "around the eye");
    }
}
