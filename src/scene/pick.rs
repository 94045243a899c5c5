//! Picking: a ray from a cursor position through the camera ([`Camera::ray`]), tested against
//! node bounds first and then against the triangles of the meshes whose bounds it meets
//! ([`SceneGraph::pick`]): the nearest hit's node, point, normal and triangle.

use glam::{Mat4, Vec3};

use super::camera::Camera;
use super::graph::{NodeId, SceneGraph};
use crate::render::Bounds;

/// A half-line: `origin + t · direction` for `t ≥ 0` (direction of unit length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where it starts.
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
}

impl Ray {
    /// The point at distance `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }

    /// The ray through a pixel of a view: `cursor` in pixels from the top-left of a
    /// `viewport` (width, height), for `view_projection` (Vulkan depth 0..1).
    pub fn through_pixel(view_projection: Mat4, cursor: (f64, f64), viewport: (u32, u32)) -> Ray {
        let (w, h) = (viewport.0.max(1) as f32, viewport.1.max(1) as f32);
        let ndc = (2.0 * cursor.0 as f32 / w - 1.0, 1.0 - 2.0 * cursor.1 as f32 / h);
        let inverse = view_projection.inverse();
        let near = inverse.project_point3(Vec3::new(ndc.0, ndc.1, 0.0));
        let far = inverse.project_point3(Vec3::new(ndc.0, ndc.1, 1.0));
        Ray { origin: near, direction: (far - near).normalize_or(Vec3::NEG_Z) }
    }

    /// Where it enters `bounds` (0 when it starts inside), or `None` (slab test).
    pub fn hit_bounds(&self, bounds: &Bounds) -> Option<f32> {
        let inv = self.direction.recip();
        let (t0, t1) = ((bounds.min - self.origin) * inv, (bounds.max - self.origin) * inv);
        let (near, far) = (t0.min(t1).max_element(), t0.max(t1).min_element());
        (far >= near.max(0.0)).then_some(near.max(0.0))
    }

    /// Where it meets triangle `(a, b, c)` from either side: distance and barycentric (u, v)
    /// of `b` and `c` (Möller–Trumbore).
    pub fn hit_triangle(&self, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, f32, f32)> {
        let (e1, e2) = (b - a, c - a);
        let p = self.direction.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            return None;
        }
        let s = self.origin - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = self.direction.dot(q) / det;
        let t = e2.dot(q) / det;
        (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0).then_some((t, u, v))
    }
}

impl Camera {
    /// The ray from the eye through pixel `cursor` of a `viewport` (width, height) the camera
    /// fills: what a click at `cursor` points at.
    pub fn ray(&self, cursor: (f64, f64), viewport: (u32, u32)) -> Ray {
        let aspect = viewport.0.max(1) as f32 / viewport.1.max(1) as f32;
        let mut ray = Ray::through_pixel(self.view_projection(aspect), cursor, viewport);
        ray.origin = self.position;
        ray
    }
}

/// What a pick found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickHit {
    /// The node whose model was hit.
    pub node: NodeId,
    /// Distance along the ray.
    pub distance: f32,
    /// The world point hit.
    pub point: Vec3,
    /// The triangle's unit world normal, facing the ray's origin.
    pub normal: Vec3,
    /// The triangle's corners in world space.
    pub triangle: [Vec3; 3],
    /// Which mesh of the model, and which of its triangles.
    pub mesh: usize,
    /// The triangle's index in that mesh.
    pub triangle_index: usize,
}

impl SceneGraph {
    /// The nearest visible model triangle `ray` meets (bounds first: triangles only of the
    /// models whose world bounds the ray meets nearer than the best hit so far).
    pub fn pick(&self, ray: &Ray) -> Option<PickHit> {
        let mut candidates: Vec<(f32, NodeId)> = self
            .visible_models()
            .filter_map(|id| {
                let node = self.get(id).ok()?;
                let bounds = node.model.as_ref()?.0.bounds?;
                ray.hit_bounds(&bounds.transformed(node.world())).map(|t| (t, id))
            })
            .collect();
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<PickHit> = None;
        for (entry, id) in candidates {
            if best.is_some_and(|b| b.distance < entry) {
                break;
            }
            let Ok(node) = self.get(id) else { continue };
            let Some((model, _)) = &node.model else { continue };
            let world = node.world();
            for (m, (mesh, _)) in model.meshes.iter().enumerate() {
                let Some(geometry) = mesh.triangles() else { continue };
                for (k, tri) in geometry.1.iter().enumerate() {
                    let [a, b, c] = tri.map(|i| world.transform_point3(geometry.0[i as usize]));
                    if let Some((t, _, _)) = ray.hit_triangle(a, b, c)
                        && best.is_none_or(|h| t < h.distance)
                    {
                        let mut normal = (b - a).cross(c - a).normalize_or_zero();
                        if normal.dot(ray.direction) > 0.0 {
                            normal = -normal;
                        }
                        best = Some(PickHit {
                            node: id,
                            distance: t,
                            point: ray.at(t),
                            normal,
                            triangle: [a, b, c],
                            mesh: m,
                            triangle_index: k,
                        });
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_meet_boxes_and_triangles_where_worked_out_by_hand() {
        let ray = Ray { origin: Vec3::new(0.25, 0.25, 5.0), direction: Vec3::NEG_Z };
        let unit = Bounds { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) };
        assert_eq!(ray.hit_bounds(&unit), Some(4.5));
        assert_eq!(Ray { origin: Vec3::new(2.0, 0.0, 5.0), ..ray }.hit_bounds(&unit), None);
        let (t, u, v) = ray.hit_triangle(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
        assert!((t - 5.0).abs() < 1e-6 && (u - 0.25).abs() < 1e-6 && (v - 0.25).abs() < 1e-6);
        assert!(ray.hit_triangle(Vec3::new(1.0, 1.0, 0.0), Vec3::new(2.0, 1.0, 0.0), Vec3::new(1.0, 2.0, 0.0)).is_none());
        assert!(Ray { direction: Vec3::Z, ..ray }.hit_triangle(Vec3::ZERO, Vec3::X, Vec3::Y).is_none(), "behind the origin");
    }

    #[test]
    fn a_pixel_ray_passes_through_what_the_pixel_shows() {
        let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        let centre = camera.ray((50.0, 50.0), (100, 100));
        assert!((centre.direction - Vec3::NEG_Z).length() < 1e-5 && centre.origin == camera.position);
        // The right edge of the view at the target's distance is tan(fov/2) · 5 to the right.
        let edge = camera.ray((100.0, 50.0), (100, 100));
        let at_target = edge.at(5.0 / edge.direction.dot(Vec3::NEG_Z));
        assert!((at_target.x - 5.0 * (camera.fov_y * 0.5).tan()).abs() < 1e-4, "{at_target}");
    }
}
