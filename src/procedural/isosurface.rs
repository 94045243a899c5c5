//! Isosurfaces of scalar fields by **surface nets** (a dual method): one vertex per grid cell
//! the surface crosses, at the mean of the cell's edge crossings, and one quad per crossed grid
//! edge joining the four cells around it.
//!
//! Chosen over marching cubes (which the issue allows): no 256-case tables to get right, fewer
//! and better-shaped triangles, and the same guarantee — the mesh is closed wherever the
//! field's surface is closed inside the sampled box. Normals are the field's gradient (smooth).

use glam::{UVec3, Vec3};

use crate::render::MeshData;

/// Meshes `{p : field(p) = 0}` inside the box `min..max` sampled on `cells` cells per axis.
/// Inside is where the field is negative; normals point to increasing values (outward).
pub fn surface_nets(field: impl Fn(Vec3) -> f32, min: Vec3, max: Vec3, cells: UVec3) -> MeshData {
    let cells = cells.max(UVec3::ONE);
    let (nx, ny, nz) = (cells.x as usize + 1, cells.y as usize + 1, cells.z as usize + 1);
    let step = (max - min) / cells.as_vec3();
    let point = |i: usize, j: usize, k: usize| min + Vec3::new(i as f32, j as f32, k as f32) * step;
    let index = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let mut samples = vec![0.0f32; nx * ny * nz];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                samples[index(i, j, k)] = field(point(i, j, k));
            }
        }
    }
    let (cx, cy, cz) = (nx - 1, ny - 1, nz - 1);
    let cell_index = |i: usize, j: usize, k: usize| (k * cy + j) * cx + i;
    let mut cell_vertex = vec![u32::MAX; cx * cy * cz];
    let mut mesh = MeshData { normals: Some(Vec::new()), ..Default::default() };
    const CORNERS: [(usize, usize, usize); 8] = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1), (1, 1, 1)];
    const EDGES: [(usize, usize); 12] = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)];
    for k in 0..cz {
        for j in 0..cy {
            for i in 0..cx {
                let values = CORNERS.map(|(a, b, c)| samples[index(i + a, j + b, k + c)]);
                let inside = values.iter().filter(|v| **v < 0.0).count();
                if inside == 0 || inside == 8 {
                    continue;
                }
                let (mut sum, mut count) = (Vec3::ZERO, 0.0);
                for (a, b) in EDGES {
                    let (va, vb) = (values[a], values[b]);
                    if (va < 0.0) != (vb < 0.0) {
                        let t = va / (va - vb);
                        let (ca, cb) = (CORNERS[a], CORNERS[b]);
                        let pa = Vec3::new(ca.0 as f32, ca.1 as f32, ca.2 as f32);
                        let pb = Vec3::new(cb.0 as f32, cb.1 as f32, cb.2 as f32);
                        sum += pa + (pb - pa) * t;
                        count += 1.0;
                    }
                }
                let p = point(i, j, k) + (sum / count) * step;
                cell_vertex[cell_index(i, j, k)] = mesh.positions.len() as u32;
                mesh.positions.push(p);
                let h = step.min_element() * 0.5;
                let gradient = Vec3::new(
                    field(p + Vec3::X * h) - field(p - Vec3::X * h),
                    field(p + Vec3::Y * h) - field(p - Vec3::Y * h),
                    field(p + Vec3::Z * h) - field(p - Vec3::Z * h),
                );
                mesh.normals.get_or_insert_default().push(gradient.try_normalize().unwrap_or(Vec3::Y));
            }
        }
    }
    // One quad per crossed edge whose four surrounding cells exist. `around` lists them
    // counter-clockwise about the edge's axis; the quad faces +axis when the edge's low end
    // is inside.
    let mut quad = |cells: [(usize, usize, usize); 4], low_inside: bool| {
        let v = cells.map(|(i, j, k)| cell_vertex[cell_index(i, j, k)]);
        if v.contains(&u32::MAX) {
            return;
        }
        let tris = if low_inside { [v[0], v[1], v[2], v[0], v[2], v[3]] } else { [v[0], v[2], v[1], v[0], v[3], v[2]] };
        mesh.indices.extend_from_slice(&tris);
    };
    let inside = |i: usize, j: usize, k: usize| samples[index(i, j, k)] < 0.0;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let s0 = inside(i, j, k);
                // Edge along +X: the cells around it, counter-clockwise in the (Y, Z) plane.
                if i < cx && (1..cy).contains(&j) && (1..cz).contains(&k) && s0 != inside(i + 1, j, k) {
                    quad([(i, j - 1, k - 1), (i, j, k - 1), (i, j, k), (i, j - 1, k)], s0);
                }
                // Along +Y: counter-clockwise in the (Z, X) plane.
                if j < cy && (1..cx).contains(&i) && (1..cz).contains(&k) && s0 != inside(i, j + 1, k) {
                    quad([(i - 1, j, k - 1), (i - 1, j, k), (i, j, k), (i, j, k - 1)], s0);
                }
                // Along +Z: counter-clockwise in the (X, Y) plane.
                if k < cz && (1..cx).contains(&i) && (1..cy).contains(&j) && s0 != inside(i, j, k + 1) {
                    quad([(i - 1, j - 1, k), (i, j - 1, k), (i, j, k), (i - 1, j, k)], s0);
                }
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;

    #[test]
    fn a_sphere_is_closed_outward_and_within_a_cell_of_its_radius() {
        let r = 3.0;
        let cells = UVec3::splat(20);
        let (min, max) = (Vec3::splat(-4.0), Vec3::splat(4.0));
        let mesh = surface_nets(|p| p.length() - r, min, max, cells);
        assert!(mesh.validate("sphere").is_ok());
        let cell = (max.x - min.x) / 20.0;
        assert!(mesh.positions.iter().all(|p| (p.length() - r).abs() < cell), "vertices within a cell of the radius");
        // Closed: every directed edge appears once and its reverse once.
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in mesh.indices.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "edge {a}-{b} used twice in one direction");
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin: the surface is open");
        }
        // Outward: triangle normals agree with the position (sphere centred at the origin).
        for t in mesh.indices.chunks_exact(3) {
            let (a, b, c) = (mesh.positions[t[0] as usize], mesh.positions[t[1] as usize], mesh.positions[t[2] as usize]);
            assert!((b - a).cross(c - a).dot(a + b + c) > 0.0);
        }
        assert!(mesh.normals.as_ref().is_some_and(|n| n.iter().zip(&mesh.positions).all(|(n, p)| n.dot(p.normalize()) > 0.95)));
    }

    #[test]
    fn an_empty_or_full_field_gives_nothing() {
        assert!(surface_nets(|_| 1.0, Vec3::ZERO, Vec3::ONE, UVec3::splat(4)).indices.is_empty());
        assert!(surface_nets(|_| -1.0, Vec3::ZERO, Vec3::ONE, UVec3::splat(4)).indices.is_empty());
    }
}
