//! `Mesh`: `MeshData` uploaded to the GPU. Only the attributes present are stored; the scene
//! pipelines read absent ones as defaults (`backend::batch::ABSENT_*`).

use std::sync::atomic::{AtomicU64, Ordering};

use glam::{Vec2, Vec3, Vec4};

use crate::backend::batch::ATTRIBUTE_STREAMS;

use super::mesh_data::{Bounds, MeshData, Topology};
use super::resources::Buffer;

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

pub(crate) fn next_id() -> u64 {
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

/// Vertex attributes, in shader-location order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attribute {
    /// `vec3` position, location 0.
    Position = 0,
    /// `vec3` normal, location 1.
    Normal = 1,
    /// `vec4` sRGB colour, location 2.
    Color = 2,
    /// `vec2` texture coordinate, location 3.
    Uv = 3,
    /// `vec4` tangent and bitangent sign, location 10 (normal-mapped variants only).
    Tangent = 4,
}

/// A mesh's positions and the vertex indices of its triangles, in model space (kept for
/// picking).
pub type Triangles = (Vec<glam::Vec3>, Vec<[u32; 3]>);

/// A mesh on the GPU: one vertex buffer holding each present attribute as its own stream, and
/// an index buffer.
pub struct Mesh {
    pub(crate) vertices: Buffer,
    pub(crate) indices: Buffer,
    /// Byte offset of each attribute's stream in `vertices`, by [`Attribute`].
    pub(crate) offsets: [Option<u64>; ATTRIBUTE_STREAMS],
    /// Number of indices.
    pub index_count: u32,
    /// Primitives one instance draws (triangles, line segments or points; strips counted
    /// between their restarts).
    pub primitive_count: u32,
    /// How indices form primitives.
    pub topology: Topology,
    /// Diameter of points in pixels (point meshes).
    pub point_size: f32,
    /// Bounds of the positions.
    pub bounds: Option<Bounds>,
    /// Its debug name (named in errors about its draws), ending with where it was created.
    pub(crate) name: String,
    pub(crate) created_at: &'static std::panic::Location<'static>,
    /// Its positions and triangles on the CPU, for picking (`None` for lines and points).
    pub(crate) triangles: Option<std::sync::Arc<Triangles>>,
    pub(crate) id: u64,
}

impl Mesh {
    /// Where the program created it (the file and line of the `Gfx::create_mesh` call, or of
    /// the model loader's call it came through).
    pub fn created_at(&self) -> &'static std::panic::Location<'static> {
        self.created_at
    }

    /// Its positions and triangles (model space), kept on the CPU for picking; `None` for line
    /// and point meshes.
    pub fn triangles(&self) -> Option<&Triangles> {
        self.triangles.as_deref()
    }

    /// Whether it has tangents (normal-mapped materials need them).
    pub fn has_tangents(&self) -> bool {
        self.offsets[Attribute::Tangent as usize].is_some()
    }

    /// Bit `a` set for each attribute present.
    pub fn attribute_mask(&self) -> u8 {
        self.offsets.iter().enumerate().filter(|(_, o)| o.is_some()).fold(0, |m, (i, _)| m | (1 << i))
    }
}

/// The vertex streams of `data` back to back, and the offset of each.
pub(crate) fn vertex_streams(data: &MeshData) -> (Vec<u8>, [Option<u64>; ATTRIBUTE_STREAMS]) {
    let mut bytes = Vec::new();
    let mut offsets = [None; ATTRIBUTE_STREAMS];
    let mut push = |slot: usize, stream: &[u8]| {
        offsets[slot] = Some(bytes.len() as u64);
        bytes.extend_from_slice(stream);
    };
    push(0, bytemuck::cast_slice::<Vec3, u8>(&data.positions));
    if let Some(n) = &data.normals {
        push(1, bytemuck::cast_slice::<Vec3, u8>(n));
    }
    if let Some(c) = &data.colors {
        // Linear from here on: converted once per vertex at upload instead of per fragment, and
        // interpolated across triangles in linear space (as GPUs and glTF interpolate colours).
        let linear: Vec<Vec4> = c.iter().map(|&c| crate::color::linear_rgba(c)).collect();
        push(2, bytemuck::cast_slice::<Vec4, u8>(&linear));
    }
    if let Some(uv) = &data.uvs {
        push(3, bytemuck::cast_slice::<Vec2, u8>(uv));
    }
    if let Some(t) = &data.tangents {
        push(4, bytemuck::cast_slice::<Vec4, u8>(t));
    }
    (bytes, offsets)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_present_attributes_are_stored() {
        let data =
            MeshData { positions: vec![Vec3::ZERO; 3], uvs: Some(vec![Vec2::ZERO; 3]), indices: vec![0, 1, 2], ..Default::default() };
        let (bytes, offsets) = vertex_streams(&data);
        assert_eq!(bytes.len(), 3 * 12 + 3 * 8);
        assert_eq!(offsets, [Some(0), None, None, Some(36), None]);
    }
}
