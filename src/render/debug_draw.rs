//! Immediate-mode debug drawing in world space: lines, polylines, arrows, boxes, spheres, axes,
//! grids, camera frusta and points, like kiss3d's `draw_line` or raylib's `DrawLine3D`.
//!
//! Every call of a frame goes into one [`DebugBatch`](crate::backend::batch::DebugBatch); the frame draws it after the scene and
//! before the text, as one draw call per kind (lines or points, depth-tested or on top — at
//! most four). Colours are sRGB with alpha, as tints are; shapes are unlit and unfogged. With
//! [`Pass::set_debug_depth_test`]`(false)` the following shapes show through the scene.
//!
//! Points are drawn at their size in pixels, clamped to what the device draws
//! (`largePoints`'s `pointSizeRange` on Vulkan, `GL_POINT_SIZE_RANGE` on GL).
//!
//! Debug mode (F3) also draws every lit model's world bounds and every light: a point light's
//! position and reach, a spot light's cone, a directional light's direction.

use glam::{Mat4, Vec3, Vec4};

use super::light::Light;
use super::pass::Pass;
use crate::backend::batch::{DebugKind, DebugVertex};

/// Segments of a circle in [`Pass::debug_sphere`] (and of cones).
const CIRCLE_SEGMENTS: usize = 32;

/// Debug mode's colours: model bounds, lights.
const BOUNDS_COLOR: Vec4 = Vec4::new(1.0, 0.85, 0.2, 1.0);
const LIGHT_COLOR: Vec4 = Vec4::new(1.0, 1.0, 0.5, 1.0);

/// The corners of the box `[-0.5, 0.5]³` by index bits (x, y, z), and its 12 edges.
const EDGES: [(usize, usize); 12] = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)];

fn corner(i: usize) -> Vec3 {
    Vec3::new((i & 1) as f32 - 0.5, ((i >> 1) & 1) as f32 - 0.5, ((i >> 2) & 1) as f32 - 0.5)
}

impl Pass<'_> {
    /// Shapes drawn after this are hidden by the scene where it is nearer (`true`, the
    /// default) or drawn over everything (`false`).
    pub fn set_debug_depth_test(&mut self, on: bool) {
        self.debug_depth_test = on;
    }

    /// A line from `a` to `b` (world space), in `color` (sRGB, alpha).
    pub fn debug_line(&mut self, a: Vec3, b: Vec3, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        self.push_line(a, b, color);
    }

    /// Lines through `points` in order; `closed` joins the last to the first.
    pub fn debug_polyline(&mut self, points: &[Vec3], closed: bool, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        for pair in points.windows(2) {
            self.push_line(pair[0], pair[1], color);
        }
        if let (true, [first, .., last]) = (closed, points) {
            self.push_line(*last, *first, color);
        }
    }

    /// An arrow from `from` to `to`: the shaft and a four-line head a fifth of its length.
    pub fn debug_arrow(&mut self, from: Vec3, to: Vec3, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        self.push_line(from, to, color);
        let along = to - from;
        let Some(dir) = along.try_normalize() else { return };
        let (u, v) = dir.any_orthonormal_pair();
        let (len, radius) = (along.length() * 0.2, along.length() * 0.07);
        let base = to - dir * len;
        for side in [u, -u, v, -v] {
            self.push_line(to, base + side * radius, color);
        }
    }

    /// The axis-aligned box from `min` to `max`.
    pub fn debug_aabb(&mut self, min: Vec3, max: Vec3, color: Vec4) {
        let transform = Mat4::from_translation((min + max) * 0.5) * Mat4::from_scale(max - min);
        self.debug_box(transform, color);
    }

    /// An oriented box: the cube `[-0.5, 0.5]³` through `transform` (so a transform's scale is
    /// the box's size).
    pub fn debug_box(&mut self, transform: Mat4, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        let corners: [Vec3; 8] = std::array::from_fn(|i| transform.transform_point3(corner(i)));
        for (a, b) in EDGES {
            self.push_line(corners[a], corners[b], color);
        }
    }

    /// A sphere as its three great circles about the world axes.
    pub fn debug_sphere(&mut self, center: Vec3, radius: f32, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        for (u, v) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
            self.push_circle(center, u * radius, v * radius, color);
        }
    }

    /// The axes of `transform`, `length` long in its own units: X red, Y green, Z blue.
    pub fn debug_axes(&mut self, transform: Mat4, length: f32) {
        let origin = transform.transform_point3(Vec3::ZERO);
        for (axis, color) in
            [(Vec3::X, Vec4::new(1.0, 0.0, 0.0, 1.0)), (Vec3::Y, Vec4::new(0.0, 1.0, 0.0, 1.0)), (Vec3::Z, Vec4::new(0.0, 0.0, 1.0, 1.0))]
        {
            self.push_line(origin, transform.transform_point3(axis * length), color);
        }
    }

    /// A square grid on the horizontal plane through `center`, `size` wide, with `divisions`
    /// cells a side (at least 1).
    pub fn debug_grid(&mut self, center: Vec3, size: f32, divisions: u32, color: Vec4) {
        let color = crate::color::linear_rgba(color);
        let n = divisions.max(1);
        let half = size * 0.5;
        for i in 0..=n {
            let t = -half + size * i as f32 / n as f32;
            self.push_line(center + Vec3::new(t, 0.0, -half), center + Vec3::new(t, 0.0, half), color);
            self.push_line(center + Vec3::new(-half, 0.0, t), center + Vec3::new(half, 0.0, t), color);
        }
    }

    /// The frustum a camera with `view_projection` sees (its near and far rectangles and the
    /// edges between), e.g. `camera.view_projection(aspect)` of another camera or a shadow
    /// view. A matrix that cannot be inverted draws nothing.
    pub fn debug_frustum(&mut self, view_projection: Mat4, color: Vec4) {
        let inverse = view_projection.inverse();
        if !inverse.is_finite() {
            return;
        }
        let color = crate::color::linear_rgba(color);
        // Clip space corners: x, y in −1..1, depth 0..1 (both backends).
        let corners: [Vec3; 8] = std::array::from_fn(|i| {
            let c = corner(i) * 2.0;
            inverse.project_point3(Vec3::new(c.x, c.y, (c.z + 1.0) * 0.5))
        });
        for (a, b) in EDGES {
            self.push_line(corners[a], corners[b], color);
        }
    }

    /// A point `size` pixels wide (clamped to the device's range).
    pub fn debug_point(&mut self, position: Vec3, size: f32, color: Vec4) {
        let size = self.gfx.clamp_point_size(size);
        let kind = if self.debug_depth_test { DebugKind::Points } else { DebugKind::PointsOnTop };
        let color = crate::color::linear_rgba(color);
        self.debug.part(kind).push(DebugVertex { position, size, color });
    }

    /// Debug mode's picture of `light`: a point light's position and the sphere where it has
    /// fallen to 1/256, a spot light's cone to that reach, a directional light's direction.
    pub(crate) fn debug_light(&mut self, light: &Light) {
        match *light {
            Light::Directional { direction, .. } => {
                let dir = direction.normalize_or_zero();
                self.debug_arrow(-dir * 2.0, Vec3::ZERO, LIGHT_COLOR);
            }
            Light::Point { position, attenuation, .. } => {
                self.debug_point(position, 6.0, LIGHT_COLOR);
                if let Some(reach) = attenuation.reach() {
                    self.debug_sphere(position, reach, LIGHT_COLOR * Vec4::new(1.0, 1.0, 1.0, 0.5));
                }
            }
            Light::Spot { position, direction, outer, attenuation, .. } => {
                self.debug_point(position, 6.0, LIGHT_COLOR);
                let Some(dir) = direction.try_normalize() else { return };
                let reach = attenuation.reach().unwrap_or(10.0).min(1000.0);
                let (u, v) = dir.any_orthonormal_pair();
                let radius = reach * outer.min(1.5).tan();
                let center = position + dir * reach;
                let color = crate::color::linear_rgba(LIGHT_COLOR);
                self.push_circle(center, u * radius, v * radius, color);
                for side in [u, -u, v, -v] {
                    self.push_line(position, center + side * radius, color);
                }
            }
        }
    }

    /// Debug mode's box around a drawn model: its world bounds.
    pub(crate) fn debug_bounds(&mut self, min: Vec3, max: Vec3) {
        self.debug_aabb(min, max, BOUNDS_COLOR);
    }

    fn push_line(&mut self, a: Vec3, b: Vec3, linear: Vec4) {
        let kind = if self.debug_depth_test { DebugKind::Lines } else { DebugKind::LinesOnTop };
        let part = self.debug.part(kind);
        part.push(DebugVertex { position: a, size: 1.0, color: linear });
        part.push(DebugVertex { position: b, size: 1.0, color: linear });
    }

    /// The circle `center + u·cos t + v·sin t`.
    fn push_circle(&mut self, center: Vec3, u: Vec3, v: Vec3, linear: Vec4) {
        let at = |i: usize| {
            let t = i as f32 / CIRCLE_SEGMENTS as f32 * std::f32::consts::TAU;
            center + u * t.cos() + v * t.sin()
        };
        for i in 0..CIRCLE_SEGMENTS {
            self.push_line(at(i), at(i + 1), linear);
        }
    }
}
