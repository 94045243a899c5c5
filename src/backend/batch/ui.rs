//! The UI batch: screen-space triangles of an immediate-mode UI (egui's meshes, feature `ui`),
//! each run clipped to a rectangle and drawn from one texture, in submission order, after the
//! debug shapes and before the text (`shaders/ui.vert` / `ui.frag`).
//!
//! Meshes arrive indexed; they are expanded to plain triangle lists here, so both backends draw
//! them with the vertex stream and the draw-arrays path the text batch already has (a UI frame
//! is a few thousand triangles: the copy is far cheaper than a second stream per backend).

use glam::{Vec2, Vec4};

use super::TextureBinding;
use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// How the UI is drawn, on both backends: triangles, no culling, no depth, premultiplied alpha.
pub const UI_STATE: RenderState = RenderState {
    topology: Topology::Triangles,
    cull: Cull::None,
    wireframe: false,
    depth_test: false,
    depth_write: false,
    blend: Blend::Premultiplied,
};

/// One UI vertex: the text vertex's layout, with the colour in sRGB, alpha premultiplied (as
/// egui gives it; the fragment shader blends it the way egui expects, then writes linear).
pub type UiVertex = super::TextVertex;

/// Bytes of one UI vertex.
pub const UI_VERTEX_SIZE: u64 = super::TEXT_VERTEX_SIZE;

/// A pixel rectangle of the target: x, y from the top-left, width, height.
pub type ClipRect = [u32; 4];

/// One UI draw: its texture, clip rectangle, first vertex and vertex count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UiDraw {
    /// The texture sampled (its descriptor set on Vulkan).
    pub texture: TextureBinding,
    /// Pixels outside it are not drawn.
    pub clip: ClipRect,
    /// First vertex in [`UiBatch::vertices`].
    pub first: u32,
    /// Vertices (three per triangle).
    pub count: u32,
}

/// Every UI triangle of one frame, in drawing order. Its allocations are reused frame after frame.
#[derive(Debug, Default)]
pub struct UiBatch {
    /// Triangle-list vertices of every draw, back to back.
    pub vertices: Vec<UiVertex>,
    /// The draws, in order.
    pub draws: Vec<UiDraw>,
}

impl UiBatch {
    /// Adds an indexed mesh (`indices` into `vertices`; an index past the end is skipped with
    /// its triangle) drawn from `texture` inside `clip`; a mesh of the same texture and clip as
    /// the draw before joins it. Empty clips draw nothing.
    pub fn push_mesh(&mut self, texture: TextureBinding, clip: ClipRect, vertices: &[UiVertex], indices: &[u32]) {
        if clip[2] == 0 || clip[3] == 0 || indices.len() < 3 {
            return;
        }
        let start = self.vertices.len();
        for triangle in indices.chunks_exact(3) {
            let corners = [triangle[0], triangle[1], triangle[2]].map(|i| vertices.get(i as usize).copied());
            if let [Some(a), Some(b), Some(c)] = corners {
                self.vertices.extend([a, b, c]);
            }
        }
        let count = (self.vertices.len() - start) as u32;
        if count == 0 {
            return;
        }
        match self.draws.last_mut() {
            Some(last) if last.texture == texture && last.clip == clip => last.count += count,
            _ => self.draws.push(UiDraw { texture, clip, first: start as u32, count }),
        }
    }

    /// Nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.draws.is_empty()
    }

    /// Empties the batch for reuse, keeping its allocations.
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.draws.clear();
    }

    /// Triangles in all.
    pub fn triangle_count(&self) -> u64 {
        self.vertices.len() as u64 / 3
    }

    /// Writes every vertex into `out` (at least `vertices.len()` × [`UI_VERTEX_SIZE`] bytes).
    pub fn pack(&self, out: &mut [u8]) {
        let bytes: &[u8] = bytemuck::cast_slice(&self.vertices);
        out[..bytes.len()].copy_from_slice(bytes);
    }
}

/// `(x, y, w, h)` in pixels clamped to a `width × height` target (rounded outwards, like egui's
/// own painters).
pub fn clip_to_target(min: Vec2, max: Vec2, (width, height): (u32, u32)) -> ClipRect {
    let x0 = min.x.floor().clamp(0.0, width as f32) as u32;
    let y0 = min.y.floor().clamp(0.0, height as f32) as u32;
    let x1 = max.x.ceil().clamp(0.0, width as f32) as u32;
    let y1 = max.y.ceil().clamp(0.0, height as f32) as u32;
    [x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)]
}

/// A UI vertex from egui's parts: position in pixels, uv, premultiplied sRGB bytes.
pub fn ui_vertex(position: Vec2, uv: Vec2, rgba: [u8; 4]) -> UiVertex {
    UiVertex { position, uv, color: Vec4::from_array(rgba.map(|c| f32::from(c) / 255.0)) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32) -> UiVertex {
        ui_vertex(Vec2::new(x, 0.0), Vec2::ZERO, [255; 4])
    }

    #[test]
    fn meshes_expand_to_triangles_and_join_when_texture_and_clip_match() {
        let texture = |set| TextureBinding { set, ..Default::default() };
        let quad = [vertex(0.0), vertex(1.0), vertex(2.0), vertex(3.0)];
        let mut batch = UiBatch::default();
        batch.push_mesh(texture(1), [0, 0, 10, 10], &quad, &[0, 1, 2, 0, 2, 3]);
        batch.push_mesh(texture(1), [0, 0, 10, 10], &quad, &[1, 2, 3]);
        batch.push_mesh(texture(2), [0, 0, 10, 10], &quad, &[0, 1, 2, 0, 1, 9]);
        batch.push_mesh(texture(2), [0, 0, 0, 10], &quad, &[0, 1, 2]);
        let summary: Vec<(u64, u32, u32)> = batch.draws.iter().map(|d| (d.texture.set, d.first, d.count)).collect();
        assert_eq!(summary, vec![(1, 0, 9), (2, 9, 3)], "the out-of-range triangle and the empty clip draw nothing");
        assert_eq!(batch.triangle_count(), 4);
        let xs: Vec<f32> = batch.vertices[..6].iter().map(|v| v.position.x).collect();
        assert_eq!(xs, vec![0.0, 1.0, 2.0, 0.0, 2.0, 3.0]);
    }

    #[test]
    fn clips_round_outwards_and_stay_inside_the_target() {
        assert_eq!(clip_to_target(Vec2::new(10.4, 5.6), Vec2::new(20.2, 30.0), (100, 100)), [10, 5, 11, 25]);
        assert_eq!(clip_to_target(Vec2::new(-5.0, 90.0), Vec2::new(500.0, 200.0), (100, 100)), [0, 90, 100, 10]);
        assert_eq!(clip_to_target(Vec2::new(150.0, 0.0), Vec2::new(160.0, 10.0), (100, 100))[2], 0);
    }
}
