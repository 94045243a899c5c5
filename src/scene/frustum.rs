//! View frusta from a view-projection matrix, and the box test culling uses.

use glam::{Mat4, Vec3, Vec4};

use crate::render::Bounds;

/// The six planes of what a camera sees (normals inward, `dot(n, p) + d ≥ 0` inside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    planes: [Vec4; 6],
}

impl Frustum {
    /// The frustum of `view_projection` (Vulkan clip space: depth 0..1), by the rows of the
    /// matrix (Gribb and Hartmann).
    pub fn from_view_projection(view_projection: Mat4) -> Frustum {
        let m = view_projection.transpose();
        let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
        let planes = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| {
            let length = p.truncate().length();
            if length > 0.0 { p / length } else { p }
        });
        Frustum { planes }
    }

    /// Whether any part of `bounds` may be inside (conservative: a box near a corner outside
    /// the frustum may still pass, never the other way round).
    pub fn intersects(&self, bounds: &Bounds) -> bool {
        self.planes.iter().all(|p| {
            // The box corner farthest along the plane's normal.
            let n = p.truncate();
            let corner = Vec3::select(n.cmpge(Vec3::ZERO), bounds.max, bounds.min);
            n.dot(corner) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_at(p: Vec3) -> Bounds {
        Bounds { min: p - Vec3::splat(0.5), max: p + Vec3::splat(0.5) }
    }

    #[test]
    fn boxes_in_front_pass_and_boxes_behind_or_aside_fail() {
        let view = Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y);
        let f = Frustum::from_view_projection(Mat4::perspective_rh(60f32.to_radians(), 1.0, 0.1, 100.0) * view);
        assert!(f.intersects(&unit_at(Vec3::new(0.0, 0.0, -10.0))));
        assert!(!f.intersects(&unit_at(Vec3::new(0.0, 0.0, 10.0))), "behind");
        assert!(!f.intersects(&unit_at(Vec3::new(30.0, 0.0, -10.0))), "far right");
        assert!(!f.intersects(&unit_at(Vec3::new(0.0, 0.0, -200.0))), "past the far plane");
        // Straddling the left edge: partly inside.
        assert!(f.intersects(&unit_at(Vec3::new(-10.0 * 30f32.to_radians().tan(), 0.0, -10.0))));
    }

    #[test]
    fn transformed_bounds_hold_the_rotated_box() {
        let b = unit_at(Vec3::ZERO).transformed(Mat4::from_rotation_z(std::f32::consts::FRAC_PI_4));
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert!((b.max - Vec3::new(h, h, 0.5)).abs().max_element() < 1e-6, "{b:?}");
    }
}
