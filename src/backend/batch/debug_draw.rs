//! The debug-draw batch: world-space lines and points of one frame (`shaders/debug.vert`),
//! packed into one vertex stream and drawn as at most one call per kind — lines or points,
//! depth-tested or on top — after the scene and before the text.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3, Vec4};

use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// One end of a debug line, or a debug point.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DebugVertex {
    /// World position.
    pub position: Vec3,
    /// Point size in pixels (already clamped to the device's range; lines ignore it).
    pub size: f32,
    /// Linear colour and alpha.
    pub color: Vec4,
}

/// Bytes of one debug vertex.
pub const DEBUG_VERTEX_SIZE: u64 = std::mem::size_of::<DebugVertex>() as u64;

/// The kinds a debug batch draws, in drawing order: each is one draw call when not empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DebugKind {
    /// Lines hidden by the scene's depth.
    Lines,
    /// Lines over everything.
    LinesOnTop,
    /// Points hidden by the scene's depth.
    Points,
    /// Points over everything.
    PointsOnTop,
}

impl DebugKind {
    /// Every kind, in drawing order (the index of each is its slot in [`DebugBatch::parts`]).
    pub const ALL: [DebugKind; 4] = [DebugKind::Lines, DebugKind::LinesOnTop, DebugKind::Points, DebugKind::PointsOnTop];

    /// How this kind draws: alpha blended, depth tested or not, never writing depth (debug
    /// shapes must not hide each other or what is drawn after them).
    pub fn state(self) -> RenderState {
        let (topology, depth_test) = match self {
            DebugKind::Lines => (Topology::Lines, true),
            DebugKind::LinesOnTop => (Topology::Lines, false),
            DebugKind::Points => (Topology::Points, true),
            DebugKind::PointsOnTop => (Topology::Points, false),
        };
        RenderState { topology, cull: Cull::None, wireframe: false, depth_test, depth_write: false, blend: Blend::Alpha }
    }
}

/// One debug draw: its kind, first vertex and vertex count.
pub type DebugDraw = (DebugKind, u32, u32);

/// Every debug line and point of one frame, seen through `view_projection`. Its allocations are
/// reused frame after frame.
#[derive(Debug, Default)]
pub struct DebugBatch {
    /// The camera's view-projection matrix (the scene's).
    pub view_projection: Mat4,
    /// Vertices per kind, by [`DebugKind::ALL`] order: line parts hold pairs.
    pub parts: [Vec<DebugVertex>; 4],
}

impl DebugBatch {
    /// The vertices of `kind`.
    pub fn part(&mut self, kind: DebugKind) -> &mut Vec<DebugVertex> {
        let i = DebugKind::ALL.iter().position(|k| *k == kind).unwrap_or(0);
        &mut self.parts[i]
    }

    /// Nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.parts.iter().all(Vec::is_empty)
    }

    /// Empties the batch for reuse, keeping its allocations.
    pub fn clear(&mut self) {
        self.parts.iter_mut().for_each(Vec::clear);
    }

    /// Vertices in all.
    pub fn vertex_count(&self) -> usize {
        self.parts.iter().map(Vec::len).sum()
    }

    /// Line segments in all.
    pub fn line_count(&self) -> u64 {
        (self.parts[0].len() / 2 + self.parts[1].len() / 2) as u64
    }

    /// Points in all.
    pub fn point_count(&self) -> u64 {
        (self.parts[2].len() + self.parts[3].len()) as u64
    }

    /// Writes every vertex into `out` (at least [`Self::vertex_count`] × [`DEBUG_VERTEX_SIZE`]
    /// bytes) and lists one draw per non-empty kind.
    pub fn pack(&self, out: &mut [u8], draws: &mut Vec<DebugDraw>) {
        draws.clear();
        let mut offset = 0usize;
        for (kind, verts) in DebugKind::ALL.into_iter().zip(&self.parts) {
            if verts.is_empty() {
                continue;
            }
            let bytes: &[u8] = bytemuck::cast_slice(verts);
            let start = offset * DEBUG_VERTEX_SIZE as usize;
            out[start..start + bytes.len()].copy_from_slice(bytes);
            draws.push((kind, offset as u32, verts.len() as u32));
            offset += verts.len();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_draw_per_non_empty_kind_in_order() {
        let v = DebugVertex { position: Vec3::ONE, size: 1.0, color: Vec4::ONE };
        let mut batch = DebugBatch::default();
        batch.part(DebugKind::PointsOnTop).extend([v; 3]);
        batch.part(DebugKind::Lines).extend([v; 4]);
        let mut out = vec![0u8; batch.vertex_count() * DEBUG_VERTEX_SIZE as usize];
        let mut draws = Vec::new();
        batch.pack(&mut out, &mut draws);
        assert_eq!(draws, vec![(DebugKind::Lines, 0, 4), (DebugKind::PointsOnTop, 4, 3)]);
        assert_eq!((batch.line_count(), batch.point_count()), (2, 3));
        assert_eq!(&out[..12], bytemuck::bytes_of(&Vec3::ONE));
    }

    #[test]
    fn kinds_never_write_depth_and_only_on_top_skips_the_test() {
        for kind in DebugKind::ALL {
            let state = kind.state();
            assert!(!state.depth_write);
            assert_eq!(state.depth_test, matches!(kind, DebugKind::Lines | DebugKind::Points), "{kind:?}");
        }
    }
}
