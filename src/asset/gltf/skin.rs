//! glTF skins: joints, inverse bind matrices, per-vertex joint weights, and skinning a mesh on
//! the CPU (linear blend of up to four joints per vertex). On lavapipe the vertex stage runs on
//! the same CPU, so deforming here and uploading costs about what a skinning shader would for
//! the small skinned models this is for.

use glam::{Mat3, Mat4, Vec4};

use super::{Located, check};
use crate::render::MeshData;

/// A skin: the nodes that are its joints and the matrices that take the mesh into each joint's
/// space in the bind pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinData {
    /// Its name (may be empty).
    pub name: String,
    /// Joint node indices.
    pub joints: Vec<usize>,
    /// One per joint (identity where the file gives none).
    pub inverse_bind: Vec<Mat4>,
}

/// A primitive's `JOINTS_0` and `WEIGHTS_0`: up to four joints (indices into its skin's joint
/// list) and their weights per vertex.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Skinning {
    /// Joint indices per vertex.
    pub joints: Vec<[u16; 4]>,
    /// Their weights per vertex (summing to 1 in a well-formed file; normalised here).
    pub weights: Vec<Vec4>,
}

impl Skinning {
    /// The same weights for the vertices of a mesh rebuilt from `corners` (the old vertex of
    /// each new one, as [`MeshData::compute_flat_normals`] rebuilds).
    pub(super) fn remapped(&self, corners: &[u32]) -> Skinning {
        Skinning {
            joints: corners.iter().map(|&c| self.joints[c as usize]).collect(),
            weights: corners.iter().map(|&c| self.weights[c as usize]).collect(),
        }
    }
}

/// `data` deformed by `joint_matrices` (each joint's matrix: the mesh node's inverse world ×
/// the joint's world × its inverse bind matrix, so the result stays in the mesh node's space).
/// Positions and normals (and tangents' directions) are blended; a joint index past the list
/// fails naming it.
pub fn skin_mesh(data: &MeshData, skinning: &Skinning, joint_matrices: &[Mat4]) -> crate::Result<MeshData> {
    let mut out = data.clone();
    for (i, (joints, weights)) in skinning.joints.iter().zip(&skinning.weights).enumerate() {
        let total = weights.x + weights.y + weights.z + weights.w;
        let weights = if total > 0.0 { *weights / total } else { Vec4::X };
        let mut m = Mat4::ZERO;
        for k in 0..4 {
            if weights[k] == 0.0 {
                continue;
            }
            let joint = joint_matrices.get(joints[k] as usize).ok_or_else(|| {
                crate::Error::InvalidArgument(format!(
                    "skinning: vertex {i} names joint {} of a skin with {}",
                    joints[k],
                    joint_matrices.len()
                ))
            })?;
            m += *joint * weights[k];
        }
        if let Some(p) = out.positions.get_mut(i) {
            *p = m.transform_point3(*p);
        }
        let turn = Mat3::from_mat4(m);
        let normal_matrix = turn.inverse().transpose();
        if let Some(n) = out.normals.as_mut().and_then(|n| n.get_mut(i)) {
            *n = (normal_matrix * *n).try_normalize().unwrap_or(*n);
        }
        if let Some(t) = out.tangents.as_mut().and_then(|t| t.get_mut(i)) {
            *t = (turn * t.truncate()).try_normalize().unwrap_or(t.truncate()).extend(t.w);
        }
    }
    Ok(out)
}

pub(super) fn skin(skin: &gltf::Skin<'_>, buffers: &[Vec<u8>]) -> Result<SkinData, Located> {
    let at = format!("skins[{}]", skin.index());
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let inverse_bind = match skin.inverse_bind_matrices() {
        Some(accessor) => {
            let at = format!("{at}.inverseBindMatrices");
            check::shape(&accessor, &at, &[gltf::accessor::DataType::F32], &[gltf::accessor::Dimensions::Mat4])?;
            check::sparse_indices(&accessor, buffers, &at)?;
            if accessor.count() < joints.len() {
                return Err(Located::new(at, format!("{} matrices for {} joints", accessor.count(), joints.len())));
            }
            let reader = skin.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let matrices: Vec<Mat4> = reader
                .read_inverse_bind_matrices()
                .ok_or_else(|| Located::new(&at, "its data cannot be read"))?
                .map(|m| Mat4::from_cols_array_2d(&m))
                .collect();
            matrices
        }
        None => vec![Mat4::IDENTITY; joints.len()],
    };
    Ok(SkinData { name: skin.name().unwrap_or_default().to_string(), joints, inverse_bind })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_vertex_follows_its_joints_blend() {
        let data = MeshData {
            positions: vec![Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0)],
            normals: Some(vec![Vec3::X, Vec3::X]),
            indices: vec![0, 1, 0],
            ..Default::default()
        };
        let skinning = Skinning {
            joints: vec![[0, 1, 0, 0], [1, 0, 0, 0]],
            weights: vec![Vec4::new(0.5, 0.5, 0.0, 0.0), Vec4::new(2.0, 0.0, 0.0, 0.0)],
        };
        // Joint 0 stays, joint 1 lifts by 4 and turns a quarter about Z.
        let lift = Mat4::from_translation(Vec3::new(0.0, 4.0, 0.0)) * Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let skinned = skin_mesh(&data, &skinning, &[Mat4::IDENTITY, lift]).unwrap();
        // Vertex 0: half of (1,0,0) and half of (0,5,0); vertex 1 (weights normalised): all of joint 1.
        assert!((skinned.positions[0] - Vec3::new(0.5, 2.5, 0.0)).length() < 1e-5, "{}", skinned.positions[0]);
        assert!((skinned.positions[1] - Vec3::new(-2.0, 4.0, 0.0)).length() < 1e-5, "{}", skinned.positions[1]);
        assert!((skinned.normals.as_ref().unwrap()[1] - Vec3::Y).length() < 1e-5);
        let bad = Skinning { joints: vec![[3, 0, 0, 0]; 2], weights: vec![Vec4::X; 2] };
        assert!(skin_mesh(&data, &bad, &[Mat4::IDENTITY]).unwrap_err().to_string().contains("joint 3"));
    }
}
