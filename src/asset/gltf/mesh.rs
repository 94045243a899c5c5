//! glTF mesh primitives as [`ModelMesh`]es: every mode (fans and loops rewritten as lists and
//! strips), indexed or not, any index width, float or normalized-integer texture coordinates and
//! colours, sparse accessors, and the base colour map's texture transform baked into the UVs.

use gltf::Semantic;
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use glam::{Vec2, Vec3, Vec4};

use super::material::PbrMaterialData;
use super::skin::Skinning;
use super::{Located, check};
use crate::asset::ModelMesh;
use crate::color::linear_to_srgb;
use crate::render::{MeshData, Topology};

/// A glTF mesh: one [`ModelMesh`] per primitive (material indices as in the file).
#[derive(Debug, Clone, Default)]
pub struct GltfMesh {
    /// Its name (may be empty).
    pub name: String,
    /// Its primitives.
    pub primitives: Vec<ModelMesh>,
    /// Each primitive's `JOINTS_0` / `WEIGHTS_0`, when it has them (in step with `primitives`).
    pub skinning: Vec<Option<Skinning>>,
}

pub(super) fn mesh(mesh: &gltf::Mesh<'_>, buffers: &[Vec<u8>], materials: &[PbrMaterialData]) -> Result<GltfMesh, Located> {
    let name = mesh.name().unwrap_or_default().to_string();
    let (mut primitives, mut skinning) = (Vec::new(), Vec::new());
    for p in mesh.primitives() {
        let at = format!("meshes[{}].primitives[{}]", mesh.index(), p.index());
        let (data, skin) = primitive(&p, buffers, materials, &at)?;
        primitives.push(ModelMesh { name: format!("{name}#{}", p.index()), data, material: p.material().index() });
        skinning.push(skin);
    }
    Ok(GltfMesh { name, primitives, skinning })
}

fn attribute<'a>(
    p: &gltf::Primitive<'a>,
    semantic: Semantic,
    at: &str,
    types: &[DataType],
    dims: &[Dimensions],
    buffers: &[Vec<u8>],
) -> Result<Option<gltf::Accessor<'a>>, Located> {
    let Some(accessor) = p.get(&semantic) else { return Ok(None) };
    let at = format!("{at}.attributes.{}", semantic.to_string());
    check::shape(&accessor, &at, types, dims)?;
    check::sparse_indices(&accessor, buffers, &at)?;
    Ok(Some(accessor))
}

fn primitive(
    p: &gltf::Primitive<'_>,
    buffers: &[Vec<u8>],
    materials: &[PbrMaterialData],
    at: &str,
) -> Result<(MeshData, Option<Skinning>), Located> {
    use DataType::{F32, U8, U16, U32};
    let normalized = [F32, U8, U16];
    let position = attribute(p, Semantic::Positions, at, &[F32], &[Dimensions::Vec3], buffers)?
        .ok_or_else(|| Located::new(format!("{at}.attributes"), "has no POSITION"))?;
    let count = position.count();
    let material = p.material().index().and_then(|i| materials.get(i));
    let base = material.and_then(|m| m.base_color_texture);
    let uv_set = base.map_or(0, |t| t.tex_coord);
    let others = [
        (Semantic::Normals, &[F32][..], &[Dimensions::Vec3][..]),
        (Semantic::Tangents, &[F32], &[Dimensions::Vec4]),
        (Semantic::TexCoords(uv_set), &normalized, &[Dimensions::Vec2]),
        (Semantic::Colors(0), &normalized, &[Dimensions::Vec3, Dimensions::Vec4]),
        (Semantic::Joints(0), &[U8, U16], &[Dimensions::Vec4]),
        (Semantic::Weights(0), &normalized, &[Dimensions::Vec4]),
    ];
    for (semantic, types, dims) in others {
        if let Some(a) = attribute(p, semantic.clone(), at, types, dims, buffers)?
            && a.count() != count
        {
            return Err(Located::new(
                format!("{at}.attributes.{}", semantic.to_string()),
                format!("has {} elements for {count} positions", a.count()),
            ));
        }
    }
    if let Some(indices) = p.indices() {
        check::shape(&indices, &format!("{at}.indices"), &[U8, U16, U32], &[Dimensions::Scalar])?;
        check::sparse_indices(&indices, buffers, &format!("{at}.indices"))?;
    }
    let reader = p.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let missing = |what: &str| Located::new(format!("{at}.attributes.{what}"), "its data cannot be read");
    let positions: Vec<Vec3> = reader.read_positions().ok_or_else(|| missing("POSITION"))?.map(Vec3::from).collect();
    if let Some(bad) = positions.iter().position(|v| !v.is_finite()) {
        return Err(Located::new(format!("{at}.attributes.POSITION"), format!("position {bad} is not finite")));
    }
    let normals = reader.read_normals().map(|n| n.map(|n| Vec3::from(n).try_normalize().unwrap_or(Vec3::Y)).collect());
    let tangents = reader.read_tangents().map(|t| t.map(Vec4::from).collect());
    let uvs = reader.read_tex_coords(uv_set).map(|uv| {
        uv.into_f32().map(|uv| base.filter(|b| !b.is_identity()).map_or(Vec2::from(uv), |b| b.transform_uv(Vec2::from(uv)))).collect()
    });
    // glTF colours are linear; MeshData's are sRGB (as OBJ files and colour pickers give them).
    let colors =
        reader.read_colors(0).map(|c| c.into_rgba_f32().map(|c| linear_to_srgb(Vec3::new(c[0], c[1], c[2])).extend(c[3])).collect());
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..count as u32).collect(),
    };
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= count) {
        return Err(Located::new(format!("{at}.indices"), format!("index {bad} is past the {count} vertices")));
    }
    let mut skinning = match (reader.read_joints(0), reader.read_weights(0)) {
        (Some(j), Some(w)) => Some(Skinning { joints: j.into_u16().collect(), weights: w.into_f32().map(Vec4::from).collect() }),
        _ => None,
    };
    let (topology, indices) = topology(p.mode(), indices);
    let mut data = MeshData { positions, normals, colors, uvs, tangents, indices, topology, point_size: 1.0 };
    if data.topology.is_triangles() && data.normals.is_none() {
        // The spec: without normals, flat shading (vertices unshared: the weights follow).
        let corners: Vec<u32> = data.triangles().concat();
        data.compute_flat_normals();
        skinning = skinning.map(|s| s.remapped(&corners));
    }
    data.validate(at).map_err(|e| Located::new(at, e.to_string()))?;
    Ok((data, skinning))
}

/// lucerna's topology for a glTF mode; fans become lists and loops closed strips.
fn topology(mode: Mode, indices: Vec<u32>) -> (Topology, Vec<u32>) {
    match mode {
        Mode::Points => (Topology::Points, indices),
        Mode::Lines => (Topology::Lines, indices[..indices.len() / 2 * 2].to_vec()),
        Mode::LineStrip => (Topology::LineStrip, indices),
        Mode::LineLoop => {
            let mut closed = indices;
            if let Some(&first) = closed.first() {
                closed.push(first);
            }
            (Topology::LineStrip, closed)
        }
        Mode::Triangles => (Topology::Triangles, indices[..indices.len() / 3 * 3].to_vec()),
        Mode::TriangleStrip => (Topology::TriangleStrip, indices),
        Mode::TriangleFan => {
            let fan = (1..indices.len().saturating_sub(1)).flat_map(|i| [indices[0], indices[i], indices[i + 1]]).collect();
            (Topology::Triangles, fan)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fans_become_lists_and_loops_close() {
        assert_eq!(topology(Mode::TriangleFan, vec![0, 1, 2, 3]), (Topology::Triangles, vec![0, 1, 2, 0, 2, 3]));
        assert_eq!(topology(Mode::LineLoop, vec![4, 5, 6]), (Topology::LineStrip, vec![4, 5, 6, 4]));
        assert_eq!(topology(Mode::Triangles, vec![0, 1, 2, 3]).1, vec![0, 1, 2], "a partial triangle is dropped");
    }
}
