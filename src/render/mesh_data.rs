//! `MeshData`: a mesh as plain CPU data (positions, optional normals, colours, texture
//! coordinates, tangents, `u32` indices, topology), and the helpers that work on it without a
//! device (tangents: `render::tangent`).
//! `MeshData::cube` is lucerna's one cube; `procedural` builds the rest (planes, spheres,
//! terrain).

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use crate::error::{Error, Result};

pub use crate::backend::desc::{RESTART_INDEX, Topology};

/// Axis-aligned bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest coordinates.
    pub min: Vec3,
    /// Largest coordinates.
    pub max: Vec3,
}

impl Bounds {
    /// The centre.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the diagonal: the radius of a sphere around the centre that holds the box.
    pub fn radius(&self) -> f32 {
        (self.max - self.min).length() * 0.5
    }

    /// The axis-aligned box holding these bounds moved by `m` (Arvo's: the centre moved, the
    /// half size through |m|).
    pub fn transformed(&self, m: Mat4) -> Bounds {
        let center = m.transform_point3(self.center());
        let half = (self.max - self.min) * 0.5;
        let abs = glam::Mat3::from_cols(m.x_axis.truncate().abs(), m.y_axis.truncate().abs(), m.z_axis.truncate().abs());
        let extent = abs * half;
        Bounds { min: center - extent, max: center + extent }
    }

    /// The smallest bounds holding both.
    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds { min: self.min.min(other.min), max: self.max.max(other.max) }
    }
}

/// A mesh on the CPU. Attribute vectors, when present, have one entry per position.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    /// Vertex positions (required).
    pub positions: Vec<Vec3>,
    /// Unit normals, one per vertex.
    pub normals: Option<Vec<Vec3>>,
    /// Vertex colours, sRGB + alpha (interpolated in linear space).
    pub colors: Option<Vec<Vec4>>,
    /// Texture coordinates (u right, v down, as OBJ after its v flip).
    pub uvs: Option<Vec<Vec2>>,
    /// Unit tangents (xyz, along +u) and the bitangent's sign (w, ±1: the bitangent is
    /// `w · normal × tangent`, toward the top of the texture), as MikkTSpace makes them
    /// ([`MeshData::compute_tangents`]). Normal-mapped materials need them.
    pub tangents: Option<Vec<Vec4>>,
    /// Indices into the vertex arrays.
    pub indices: Vec<u32>,
    /// How the indices form primitives.
    pub topology: Topology,
    /// Diameter of points in pixels, for [`Topology::Points`] (default 1).
    pub point_size: f32,
}

impl Default for MeshData {
    fn default() -> Self {
        MeshData {
            positions: Vec::new(),
            normals: None,
            colors: None,
            uvs: None,
            tangents: None,
            indices: Vec::new(),
            topology: Topology::Triangles,
            point_size: 1.0,
        }
    }
}

impl MeshData {
    /// An axis-aligned cube of edge `size` centred on the origin: 4 vertices per face (so each
    /// face has its own normal and 0..1 texture coordinates), counter-clockwise seen from outside.
    pub fn cube(size: f32) -> MeshData {
        // (outward normal, up) per face; right = up × normal keeps (right, up) counter-clockwise.
        let faces = [
            (Vec3::X, Vec3::Y),
            (Vec3::NEG_X, Vec3::Y),
            (Vec3::Y, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::Z),
            (Vec3::Z, Vec3::Y),
            (Vec3::NEG_Z, Vec3::Y),
        ];
        let mut mesh = MeshData { normals: Some(Vec::new()), uvs: Some(Vec::new()), ..MeshData::default() };
        for (n, u) in faces {
            let r = u.cross(n);
            let base = mesh.positions.len() as u32;
            for (sr, su) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions.push((n + r * sr + u * su) * (size * 0.5));
                if let Some(normals) = mesh.normals.as_mut() {
                    normals.push(n);
                }
                if let Some(uvs) = mesh.uvs.as_mut() {
                    uvs.push(Vec2::new((sr + 1.0) * 0.5, (1.0 - su) * 0.5));
                }
            }
            mesh.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        mesh
    }

    /// Primitives the indices make: triangles, line segments or points (strips counted between
    /// their [`RESTART_INDEX`]es).
    pub fn primitive_count(&self) -> usize {
        let strips = |per: usize| self.indices.split(|&i| i == RESTART_INDEX).map(|s| s.len().saturating_sub(per)).sum();
        match self.topology {
            Topology::Triangles => self.indices.len() / 3,
            Topology::TriangleStrip => strips(2),
            Topology::Lines => self.indices.len() / 2,
            Topology::LineStrip => strips(1),
            Topology::Points => self.indices.len(),
        }
    }

    /// Checks attribute lengths, index ranges and finite positions; `name` names the mesh in the error.
    pub fn validate(&self, name: &str) -> Result<()> {
        let n = self.positions.len();
        let bad = |why: String| Err(Error::InvalidArgument(format!("mesh {name}: {why}")));
        let lengths = [
            self.normals.as_ref().map(Vec::len),
            self.colors.as_ref().map(Vec::len),
            self.uvs.as_ref().map(Vec::len),
            self.tangents.as_ref().map(Vec::len),
        ];
        if let Some(len) = lengths.into_iter().flatten().find(|&len| len != n) {
            return bad(format!("an attribute has {len} entries for {n} positions"));
        }
        let restart_ok = self.topology.is_strip();
        if let Some(i) = self.indices.iter().find(|&&i| i as usize >= n && !(restart_ok && i == RESTART_INDEX)) {
            return bad(format!("index {i} is out of range for {n} vertices"));
        }
        if let Some(p) = self.positions.iter().find(|p| !p.is_finite()) {
            return bad(format!("position {p} is not finite"));
        }
        let per_primitive = match self.topology {
            Topology::Triangles => 3,
            Topology::Lines => 2,
            _ => 1,
        };
        if self.indices.len() % per_primitive != 0 {
            return bad(format!("{} indices do not make whole primitives of {per_primitive}", self.indices.len()));
        }
        Ok(())
    }

    /// The triangles as index triples, counter-clockwise (strips: winding alternation undone,
    /// restarts honoured, degenerate strip triangles skipped). Empty for lines and points.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        match self.topology {
            Topology::Triangles => self.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
            Topology::TriangleStrip => {
                let mut out = Vec::new();
                for strip in self.indices.split(|&i| i == RESTART_INDEX) {
                    for (k, w) in strip.windows(3).enumerate() {
                        let t = if k % 2 == 0 { [w[0], w[1], w[2]] } else { [w[1], w[0], w[2]] };
                        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                            out.push(t);
                        }
                    }
                }
                out
            }
            Topology::Lines | Topology::LineStrip | Topology::Points => Vec::new(),
        }
    }

    /// Smooth normals: each vertex gets the area-weighted average of its triangles' normals.
    pub fn compute_smooth_normals(&mut self) {
        let mut normals = vec![Vec3::ZERO; self.positions.len()];
        for [a, b, c] in self.triangles() {
            let (pa, pb, pc) = (self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]);
            let face = (pb - pa).cross(pc - pa); // length = twice the area: area weighting
            for i in [a, b, c] {
                normals[i as usize] += face;
            }
        }
        for n in &mut normals {
            *n = n.try_normalize().unwrap_or(Vec3::Y);
        }
        self.normals = Some(normals);
    }

    /// Flat normals: every triangle gets its own three vertices carrying the face normal.
    /// Turns the mesh into an unshared triangle list. Tangents are dropped (they belonged to the
    /// old normals): compute them again if a normal map needs them.
    pub fn compute_flat_normals(&mut self) {
        let triangles = self.triangles();
        let mut out = MeshData { topology: Topology::Triangles, ..MeshData::default() };
        let mut colors = self.colors.as_ref().map(|_| Vec::new());
        let mut uvs = self.uvs.as_ref().map(|_| Vec::new());
        let mut normals = Vec::new();
        for [a, b, c] in triangles {
            let (pa, pb, pc) = (self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]);
            let n = (pb - pa).cross(pc - pa).try_normalize().unwrap_or(Vec3::Y);
            for i in [a, b, c] {
                out.indices.push(out.positions.len() as u32);
                out.positions.push(self.positions[i as usize]);
                normals.push(n);
                if let (Some(dst), Some(src)) = (colors.as_mut(), self.colors.as_ref()) {
                    dst.push(src[i as usize]);
                }
                if let (Some(dst), Some(src)) = (uvs.as_mut(), self.uvs.as_ref()) {
                    dst.push(src[i as usize]);
                }
            }
        }
        out.normals = Some(normals);
        out.colors = colors;
        out.uvs = uvs;
        *self = out;
    }

    /// The bounds of the positions (`None` for an empty mesh).
    pub fn bounds(&self) -> Option<Bounds> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold(Bounds { min: first, max: first }, |b, &p| Bounds { min: b.min.min(p), max: b.max.max(p) }))
    }

    /// Transforms positions by `m`, normals by its inverse transpose and tangents by `m`
    /// (renormalised; a mirroring `m` flips the bitangent sign, as it flips handedness).
    pub fn transform(&mut self, m: Mat4) {
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        if let Some(normals) = &mut self.normals {
            let nm = Mat3::from_mat4(m).inverse().transpose();
            for n in normals {
                *n = (nm * *n).try_normalize().unwrap_or(Vec3::Y);
            }
        }
        if let Some(tangents) = &mut self.tangents {
            let m3 = Mat3::from_mat4(m);
            let sign = m3.determinant().signum();
            for t in tangents {
                *t = (m3 * t.truncate()).try_normalize().unwrap_or(Vec3::X).extend(t.w * sign);
            }
        }
    }

    /// Appends `other` (same topology). An attribute only one side has is filled with a neutral
    /// value on the other (normal +Y, white, uv 0, tangent +X); strips are joined with a
    /// restart index.
    pub fn merge(&mut self, other: &MeshData) -> Result<()> {
        if self.topology != other.topology {
            return Err(Error::InvalidArgument(format!("cannot merge a {:?} mesh into a {:?} mesh", other.topology, self.topology)));
        }
        let (n_self, n_other) = (self.positions.len(), other.positions.len());
        merge_attribute(&mut self.normals, &other.normals, n_self, n_other, Vec3::Y);
        merge_attribute(&mut self.colors, &other.colors, n_self, n_other, Vec4::ONE);
        merge_attribute(&mut self.uvs, &other.uvs, n_self, n_other, Vec2::ZERO);
        merge_attribute(&mut self.tangents, &other.tangents, n_self, n_other, Vec4::new(1.0, 0.0, 0.0, 1.0));
        self.positions.extend_from_slice(&other.positions);
        if self.topology.is_strip() && !self.indices.is_empty() && !other.indices.is_empty() {
            self.indices.push(RESTART_INDEX);
        }
        let base = n_self as u32;
        self.indices.extend(other.indices.iter().map(|&i| if i == RESTART_INDEX { i } else { i + base }));
        Ok(())
    }
}

fn merge_attribute<T: Copy>(dst: &mut Option<Vec<T>>, src: &Option<Vec<T>>, n_dst: usize, n_src: usize, neutral: T) {
    match (dst.as_mut(), src) {
        (Some(d), Some(s)) => d.extend_from_slice(s),
        (Some(d), None) => d.extend(std::iter::repeat_n(neutral, n_src)),
        (None, Some(s)) => {
            let mut d = vec![neutral; n_dst];
            d.extend_from_slice(s);
            *dst = Some(d);
        }
        (None, None) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> MeshData {
        MeshData {
            positions: vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        }
    }

    #[test]
    fn the_cube_winds_outward_with_unit_normals() {
        let cube = MeshData::cube(2.0);
        assert!(cube.validate("cube").is_ok());
        assert_eq!((cube.positions.len(), cube.indices.len()), (24, 36));
        for [a, b, c] in cube.triangles() {
            let (pa, pb, pc) = (cube.positions[a as usize], cube.positions[b as usize], cube.positions[c as usize]);
            let n = (pb - pa).cross(pc - pa);
            assert!(n.dot(pa) > 0.0, "triangle {a},{b},{c} faces inward");
        }
        assert_eq!(cube.bounds().map(|b| (b.min, b.max)), Some((Vec3::splat(-1.0), Vec3::ONE)));
    }

    #[test]
    fn smooth_normals_of_a_ccw_quad_face_plus_z() {
        let mut q = quad();
        q.compute_smooth_normals();
        assert!(q.normals.as_ref().is_some_and(|n| n.iter().all(|n| (*n - Vec3::Z).length() < 1e-6)));
    }

    #[test]
    fn flat_normals_unshare_vertices() {
        let mut q = quad();
        q.uvs = Some(vec![Vec2::ZERO; 4]);
        q.compute_flat_normals();
        assert_eq!((q.positions.len(), q.indices.len()), (6, 6));
        assert_eq!(q.uvs.as_ref().map(Vec::len), Some(6));
        assert!(q.validate("quad").is_ok());
    }

    #[test]
    fn strips_yield_ccw_triangles_and_honour_restarts() {
        let mut s = MeshData {
            positions: vec![Vec3::ZERO; 6],
            indices: vec![0, 1, 2, 3, RESTART_INDEX, 3, 4, 5],
            topology: Topology::TriangleStrip,
            ..Default::default()
        };
        assert_eq!(s.triangles(), vec![[0, 1, 2], [2, 1, 3], [3, 4, 5]]);
        assert!(s.validate("strip").is_ok());
        s.topology = Topology::Triangles;
        assert!(s.validate("list").is_err(), "restart is out of range in a list");
    }

    #[test]
    fn validation_names_the_mesh_and_the_problem() {
        let mut q = quad();
        q.indices.push(9);
        q.indices.extend([0, 1]);
        let e = q.validate("bad quad").err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("bad quad") && e.contains("index 9"), "{e}");
        let mut q = quad();
        q.uvs = Some(vec![Vec2::ZERO; 3]);
        assert!(q.validate("q").is_err());
    }

    #[test]
    fn bounds_transform_and_merge() {
        let mut q = quad();
        q.compute_smooth_normals();
        q.transform(Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)) * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2));
        let b = q.bounds().map(|b| (b.min, b.max));
        assert!(
            b.is_some_and(
                |(min, max)| (min - Vec3::new(2.0, 0.0, -1.0)).length() < 1e-5 && (max - Vec3::new(3.0, 0.0, 0.0)).length() < 1e-5
            ),
            "{b:?}"
        );
        assert!(q.normals.as_ref().is_some_and(|n| (n[0] - Vec3::Y).length() < 1e-5), "rotated -90° about X, +Z turns to +Y");
        let mut m = quad();
        assert!(m.merge(&q).is_ok());
        assert_eq!(m.positions.len(), 8);
        assert_eq!(m.indices[6..], [4, 5, 6, 4, 6, 7]);
        assert_eq!(m.normals.as_ref().map(|n| (n.len(), n[0])), Some((8, Vec3::Y)), "missing normals filled with +Y");
    }
}
