//! Base meshes: a plane as triangle strips with primitive restart (the thesis' construction),
//! a sphere from a normalised cube made of six such planes (the thesis' method) and a UV
//! sphere; and mesh manipulation (displacement, colouring). The one plain cube is
//! [`MeshData::cube`].

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};

use crate::render::{MeshData, RESTART_INDEX, Topology};

/// A `columns × rows` vertex grid in the XZ plane, `size` wide and deep, centred on the origin,
/// normals +Y, texture coordinates 0..1. One triangle strip per pair of rows, separated by one
/// restart index each (none at the end); counter-clockwise seen from +Y.
pub fn plane(columns: usize, rows: usize, size: Vec2) -> MeshData {
    let (columns, rows) = (columns.max(2), rows.max(2));
    let mut mesh = MeshData { topology: Topology::TriangleStrip, normals: Some(Vec::new()), uvs: Some(Vec::new()), ..Default::default() };
    let (normals, uvs) = (mesh.normals.get_or_insert_default(), mesh.uvs.get_or_insert_default());
    for r in 0..rows {
        for c in 0..columns {
            let (u, v) = (c as f32 / (columns - 1) as f32, r as f32 / (rows - 1) as f32);
            mesh.positions.push(Vec3::new((u - 0.5) * size.x, 0.0, (v - 0.5) * size.y));
            normals.push(Vec3::Y);
            uvs.push(Vec2::new(u, v));
        }
    }
    mesh.indices = strip_indices(columns, rows);
    mesh
}

/// Strip indices for a `columns × rows` grid: row r's vertex, then row r + 1's, column by column.
pub fn strip_indices(columns: usize, rows: usize) -> Vec<u32> {
    let mut indices = Vec::with_capacity((rows - 1) * (2 * columns + 1));
    for r in 0..rows - 1 {
        if r > 0 {
            indices.push(RESTART_INDEX);
        }
        for c in 0..columns {
            indices.push((r * columns + c) as u32);
            indices.push(((r + 1) * columns + c) as u32);
        }
    }
    indices
}

/// A cube of edge `size` from six `n × n` planes (strips joined by restarts), normals outward:
/// the base of [`cube_sphere`].
fn planes_cube(n: usize, size: f32) -> MeshData {
    let faces = [
        Quat::IDENTITY,                                      // +Y
        Quat::from_rotation_x(std::f32::consts::PI),         // −Y
        Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),  // +Z
        Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2), // −Z
        Quat::from_rotation_z(-std::f32::consts::FRAC_PI_2), // +X
        Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),  // −X
    ];
    let mut out: Option<MeshData> = None;
    for rotation in faces {
        let mut face = plane(n, n, Vec2::splat(size));
        face.transform(Mat4::from_rotation_translation(rotation, rotation * Vec3::new(0.0, size * 0.5, 0.0)));
        match out.as_mut() {
            None => out = Some(face),
            Some(mesh) => {
                // Same topology and attributes: merging cannot fail.
                let _ = mesh.merge(&face);
            }
        }
    }
    out.unwrap_or_default()
}

/// A sphere of `radius` from a cube of six `n × n` planes, each vertex pushed out to the
/// sphere (even triangles, no poles).
pub fn cube_sphere(n: usize, radius: f32) -> MeshData {
    let mut mesh = planes_cube(n, 2.0);
    let normals: Vec<Vec3> = mesh.positions.iter().map(|p| p.normalize_or_zero()).collect();
    mesh.positions = normals.iter().map(|n| *n * radius).collect();
    mesh.normals = Some(normals);
    mesh
}

/// A latitude/longitude sphere: `segments` around, `rings` from pole to pole (a triangle list).
pub fn uv_sphere(segments: usize, rings: usize, radius: f32) -> MeshData {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut mesh = MeshData { normals: Some(Vec::new()), uvs: Some(Vec::new()), ..Default::default() };
    for r in 0..=rings {
        let v = r as f32 / rings as f32;
        let theta = v * std::f32::consts::PI;
        for s in 0..=segments {
            let u = s as f32 / segments as f32;
            let phi = u * std::f32::consts::TAU;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            mesh.positions.push(n * radius);
            mesh.normals.get_or_insert_default().push(n);
            mesh.uvs.get_or_insert_default().push(Vec2::new(u, v));
        }
    }
    let w = segments as u32 + 1;
    for r in 0..rings as u32 {
        for s in 0..segments as u32 {
            let (a, b, c, d) = (r * w + s, (r + 1) * w + s, (r + 1) * w + s + 1, r * w + s + 1);
            if r > 0 {
                mesh.indices.extend_from_slice(&[a, b, d]);
            }
            if r + 1 < rings as u32 {
                mesh.indices.extend_from_slice(&[d, b, c]);
            }
        }
    }
    mesh
}

/// Moves every vertex along its normal by `f(position)` and recomputes smooth normals.
pub fn displace(mesh: &mut MeshData, f: impl Fn(Vec3) -> f32) {
    let normals = mesh.normals.clone().unwrap_or_else(|| vec![Vec3::Y; mesh.positions.len()]);
    for (p, n) in mesh.positions.iter_mut().zip(&normals) {
        *p += *n * f(*p);
    }
    mesh.compute_smooth_normals();
}

/// Sets every vertex colour to `f(position, normal)` (sRGB + alpha).
pub fn colorize(mesh: &mut MeshData, f: impl Fn(Vec3, Vec3) -> Vec4) {
    let normals = mesh.normals.clone().unwrap_or_else(|| vec![Vec3::Y; mesh.positions.len()]);
    mesh.colors = Some(mesh.positions.iter().zip(&normals).map(|(p, n)| f(*p, *n)).collect());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outward(mesh: &MeshData) {
        for [a, b, c] in mesh.triangles() {
            let (pa, pb, pc) = (mesh.positions[a as usize], mesh.positions[b as usize], mesh.positions[c as usize]);
            let n = (pb - pa).cross(pc - pa);
            assert!(n.length() > 1e-9, "degenerate triangle");
            assert!(n.dot(pa + pb + pc) > 0.0, "inward triangle {a} {b} {c}");
        }
    }

    #[test]
    fn plane_strips_have_one_restart_per_row_and_none_at_the_end() {
        let p = plane(5, 4, Vec2::ONE);
        assert_eq!(p.positions.len(), 20);
        assert_eq!(p.indices.iter().filter(|&&i| i == RESTART_INDEX).count(), 2);
        assert_ne!(p.indices.last(), Some(&RESTART_INDEX));
        assert_eq!(p.indices.len(), 3 * 10 + 2);
        assert_eq!(p.triangles().len(), 3 * 4 * 2);
        for [a, b, c] in p.triangles() {
            let (pa, pb, pc) = (p.positions[a as usize], p.positions[b as usize], p.positions[c as usize]);
            assert!((pb - pa).cross(pc - pa).y > 0.0, "every strip triangle faces +Y");
        }
        assert!(p.validate("plane").is_ok());
    }

    #[test]
    fn cube_and_spheres_are_closed_outward_and_round() {
        let c = planes_cube(4, 2.0);
        assert!(c.validate("cube").is_ok());
        assert_eq!(c.triangles().len(), 6 * 3 * 3 * 2);
        outward(&c);
        let s = cube_sphere(6, 3.0);
        outward(&s);
        assert!(s.positions.iter().all(|p| (p.length() - 3.0).abs() < 1e-4));
        assert!(s.normals.as_ref().is_some_and(|n| n.iter().all(|n| (n.length() - 1.0).abs() < 1e-4)));
        let u = uv_sphere(16, 8, 2.0);
        assert!(u.validate("uv sphere").is_ok());
        outward(&u);
        assert!(u.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-4));
    }

    #[test]
    fn displacement_and_colours() {
        let mut p = plane(3, 3, Vec2::splat(2.0));
        displace(&mut p, |q| q.x);
        assert!((p.positions[2].y - 1.0).abs() < 1e-6, "moved along +Y by x");
        colorize(&mut p, |q, _| Vec4::new(q.y, 0.0, 0.0, 1.0));
        assert_eq!(p.colors.as_ref().map(Vec::len), Some(9));
    }
}
