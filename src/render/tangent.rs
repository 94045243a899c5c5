//! Tangents for normal mapping, made with MikkTSpace (the `bevy_mikktspace` crate, a safe Rust
//! port that gives the C reference's results bit for bit): the tangent frame that Blender,
//! Substance and glTF exporters bake normal maps against, so a baked map shades as it did in
//! the tool that made it.
//!
//! Normal maps follow the OpenGL convention (green up: +Y toward the top of the image), as
//! Blender, glTF and learn-wgpu do. Our texture coordinates run v down, so MikkTSpace is given
//! `1 − v`: its bitangent then points toward the top of the image.

use std::collections::HashMap;

use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use glam::{Vec3, Vec4};

use super::mesh_data::{MeshData, Topology};
use crate::error::{Error, Result};

impl MeshData {
    /// Fills [`MeshData::tangents`] with MikkTSpace tangents, from the normals and texture
    /// coordinates. A vertex whose corners get different tangents (where mirrored halves of a
    /// texture meet on shared vertices) is split into one vertex per tangent; a strip that
    /// needs a split becomes a triangle list. Fails, leaving the mesh as it was, when the mesh
    /// has no normals or no texture coordinates, or is made of lines or points.
    pub fn compute_tangents(&mut self) -> Result<()> {
        let missing = match (&self.normals, &self.uvs) {
            _ if !self.topology.is_triangles() => Some(format!("{:?} primitives", self.topology)),
            (None, _) => Some("no normals".to_string()),
            (_, None) => Some("no texture coordinates".to_string()),
            _ => None,
        };
        if let Some(why) = missing {
            return Err(Error::InvalidArgument(format!(
                "tangents need triangles with normals and texture coordinates; the mesh has {why}"
            )));
        }
        let triangles = self.triangles();
        let mut corners = Corners { mesh: self, triangles: &triangles, tangents: vec![None; triangles.len() * 3] };
        // The crate's error type has no variants: generation cannot fail.
        let _ = generate_tangents(&mut corners);
        let tangents: Vec<Vec4> = corners.tangents.iter().zip(triangles.iter().flatten()).map(|(t, &v)| encode(*t, self, v)).collect();
        self.weld_tangents(&triangles, &tangents);
        Ok(())
    }

    /// Sets one tangent per vertex from the tangents of its corners, splitting vertices whose
    /// corners disagree.
    fn weld_tangents(&mut self, triangles: &[[u32; 3]], corner_tangents: &[Vec4]) {
        let n = self.positions.len();
        let mut per_vertex: Vec<Option<Vec4>> = vec![None; n];
        // (old vertex, tangent), in the order made: new vertex n + i is the i-th.
        let mut splits: Vec<(u32, Vec4)> = Vec::new();
        let mut split_index: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
        let mut corner_index: Vec<u32> = Vec::with_capacity(corner_tangents.len());
        for (&v, &t) in triangles.iter().flatten().zip(corner_tangents) {
            let slot = &mut per_vertex[v as usize];
            match slot {
                None => {
                    *slot = Some(t);
                    corner_index.push(v);
                }
                Some(first) if *first == t => corner_index.push(v),
                Some(_) => {
                    let new = *split_index.entry((v, t.to_array().map(f32::to_bits))).or_insert_with(|| {
                        splits.push((v, t));
                        (n + splits.len() - 1) as u32
                    });
                    corner_index.push(new);
                }
            }
        }
        // Vertices no triangle uses keep a tangent perpendicular to their normal.
        let normals = self.normals.as_deref().unwrap_or(&[]);
        let mut tangents: Vec<Vec4> =
            per_vertex.iter().enumerate().map(|(i, t)| t.unwrap_or_else(|| any_perpendicular(normals.get(i).copied()))).collect();
        if !splits.is_empty() {
            for &(old, tangent) in &splits {
                self.duplicate_vertex(old as usize);
                tangents.push(tangent);
            }
            self.topology = Topology::Triangles;
            self.indices = corner_index;
        }
        self.tangents = Some(tangents);
    }

    /// Appends a copy of vertex `i` (every attribute but tangents).
    fn duplicate_vertex(&mut self, i: usize) {
        self.positions.push(self.positions[i]);
        if let Some(n) = &mut self.normals {
            n.push(n[i]);
        }
        if let Some(c) = &mut self.colors {
            c.push(c[i]);
        }
        if let Some(uv) = &mut self.uvs {
            uv.push(uv[i]);
        }
    }
}

/// MikkTSpace's view of a mesh: its triangles' corners, and the tangents it writes back.
struct Corners<'a> {
    mesh: &'a MeshData,
    triangles: &'a [[u32; 3]],
    tangents: Vec<Option<TangentSpace>>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, corner: usize) -> usize {
        self.triangles[face][corner] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals.as_ref().map_or([0.0, 1.0, 0.0], |n| n[self.vertex(face, vert)].to_array())
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.mesh.uvs.as_ref().map_or(glam::Vec2::ZERO, |uv| uv[self.vertex(face, vert)]);
        [uv.x, 1.0 - uv.y] // v up for MikkTSpace: its bitangent toward the image's top
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = tangent_space;
    }
}

/// A corner's tangent as the vertex stream holds it; MikkTSpace leaves none on a degenerate
/// triangle with no neighbour to borrow from.
fn encode(t: Option<TangentSpace>, mesh: &MeshData, vertex: u32) -> Vec4 {
    match t {
        Some(t) => Vec4::from(t.tangent_encoded()),
        None => any_perpendicular(mesh.normals.as_ref().map(|n| n[vertex as usize])),
    }
}

fn any_perpendicular(normal: Option<Vec3>) -> Vec4 {
    normal.unwrap_or(Vec3::Y).any_orthonormal_vector().extend(1.0)
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;

    /// A unit quad in the plane through `origin` spanned by `right` and `up`, uv (0,0) at the
    /// top-left corner, normal `right × up`.
    fn quad(right: Vec3, up: Vec3, uvs: [Vec2; 4]) -> MeshData {
        let n = right.cross(up).normalize();
        MeshData {
            positions: vec![Vec3::ZERO, right, right + up, up],
            normals: Some(vec![n; 4]),
            uvs: Some(uvs.to_vec()),
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        }
    }

    const UPRIGHT: [Vec2; 4] = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];

    fn close(a: Vec4, b: Vec4) -> bool {
        (a - b).abs().max_element() < 1e-5
    }

    #[test]
    fn a_quad_gets_the_frame_of_its_texture() {
        // u along +X, the image's top along +Y: tangent +X, bitangent +Y = +Z × +X, sign +1.
        let mut q = quad(Vec3::X, Vec3::Y, UPRIGHT);
        assert!(q.compute_tangents().is_ok());
        let t = q.tangents.clone().unwrap_or_default();
        assert_eq!(t.len(), 4);
        assert!(t.iter().all(|&t| close(t, Vec4::new(1.0, 0.0, 0.0, 1.0))), "{t:?}");
        assert_eq!(q.indices, vec![0, 1, 2, 0, 2, 3], "nothing split");
    }

    #[test]
    fn a_rotated_quad_turns_its_tangents_with_it() {
        // The quad lying on the ground, its image's top toward −Z: tangent +X, bitangent −Z.
        let mut q = quad(Vec3::X, Vec3::NEG_Z, UPRIGHT);
        assert!(q.compute_tangents().is_ok());
        let (n, t) = (q.normals.clone().unwrap_or_default()[0], q.tangents.clone().unwrap_or_default()[0]);
        assert!((n - Vec3::Y).length() < 1e-6);
        assert!(close(t, Vec4::new(1.0, 0.0, 0.0, 1.0)), "{t:?}");
        assert!((n.cross(t.truncate()) * t.w - Vec3::NEG_Z).length() < 1e-5, "bitangent toward the image's top");
    }

    #[test]
    fn a_mirrored_texture_flips_the_sign_and_the_tangent() {
        // u runs −X: the tangent follows it and the frame is left-handed (sign −1), so the
        // bitangent still points toward the image's top (+Y).
        let mirrored = [Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)];
        let mut q = quad(Vec3::X, Vec3::Y, mirrored);
        assert!(q.compute_tangents().is_ok());
        let t = q.tangents.clone().unwrap_or_default()[0];
        assert!(close(t, Vec4::new(-1.0, 0.0, 0.0, -1.0)), "{t:?}");
        assert!((Vec3::Z.cross(t.truncate()) * t.w - Vec3::Y).length() < 1e-5);
    }

    #[test]
    fn shared_vertices_between_mirrored_halves_are_split() {
        // Two quads side by side sharing an edge, the right one's texture mirrored in u: the
        // shared vertices need a tangent of each sign.
        let mut m = MeshData {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, Vec3::new(2.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 0.0)],
            normals: Some(vec![Vec3::Z; 6]),
            uvs: Some(vec![
                Vec2::new(0.0, 1.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, 0.0),
                Vec2::new(0.0, 1.0),
                Vec2::new(0.0, 0.0),
            ]),
            indices: vec![0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2],
            ..Default::default()
        };
        assert!(m.compute_tangents().is_ok());
        assert!(m.validate("halves").is_ok());
        assert_eq!(m.positions.len(), 8, "vertices 1 and 2 split");
        let t = m.tangents.clone().unwrap_or_default();
        for (k, tri) in m.indices.chunks(3).enumerate() {
            let sign = if k < 2 { 1.0 } else { -1.0 };
            for &v in tri {
                assert_eq!(t[v as usize].w, sign, "triangle {k} vertex {v}");
                assert!((t[v as usize].x - sign).abs() < 1e-5, "tangent along +u: {:?}", t[v as usize]);
            }
        }
    }

    #[test]
    fn strips_keep_their_topology_when_nothing_splits() {
        let mut s = quad(Vec3::X, Vec3::Y, UPRIGHT);
        s.indices = vec![0, 1, 3, 2];
        s.topology = Topology::TriangleStrip;
        assert!(s.compute_tangents().is_ok());
        assert_eq!((s.topology, s.indices.len()), (Topology::TriangleStrip, 4));
        assert!(s.tangents.as_ref().is_some_and(|t| t.iter().all(|&t| close(t, Vec4::new(1.0, 0.0, 0.0, 1.0)))));
    }

    #[test]
    fn tangents_need_normals_uvs_and_triangles() {
        let mut q = quad(Vec3::X, Vec3::Y, UPRIGHT);
        q.uvs = None;
        let e = q.compute_tangents().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("no texture coordinates"), "{e}");
        assert!(q.tangents.is_none());
        let mut q = quad(Vec3::X, Vec3::Y, UPRIGHT);
        q.normals = None;
        assert!(q.compute_tangents().is_err());
        let mut l = quad(Vec3::X, Vec3::Y, UPRIGHT);
        l.topology = Topology::Lines;
        l.indices = vec![0, 1];
        assert!(l.compute_tangents().err().is_some_and(|e| e.to_string().contains("Lines")));
    }

    #[test]
    fn transforms_carry_tangents_and_mirrors_flip_their_sign() {
        let mut q = quad(Vec3::X, Vec3::Y, UPRIGHT);
        assert!(q.compute_tangents().is_ok());
        q.transform(glam::Mat4::from_scale(Vec3::new(-2.0, 1.0, 1.0)));
        let t = q.tangents.clone().unwrap_or_default()[0];
        assert!(close(t, Vec4::new(-1.0, 0.0, 0.0, -1.0)), "{t:?}");
    }
}
