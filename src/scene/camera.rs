//! Cameras: a perspective `Camera`, the thesis' `FpsCamera` (mouse look + WASD) and an
//! `OrbitCamera` (drag to rotate, wheel to zoom, frames a bounding box).

use glam::{Mat4, Vec3};

use crate::input::{Input, Key, MouseButton};
use crate::render::{Bounds, Pass};

/// A perspective camera: where it is, where it looks, and its lens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera { position: Vec3::new(0.0, 0.0, 5.0), forward: Vec3::NEG_Z, fov_y: 45f32.to_radians(), near: 0.1, far: 1000.0 }
    }
}

impl Camera {
    /// A camera at `eye` looking at `target` (the default lens: 45° vertical, 0.1 to 1000).
    pub fn look_at(eye: Vec3, target: Vec3) -> Camera {
        Camera { position: eye, forward: (target - eye).try_normalize().unwrap_or(Vec3::NEG_Z), ..Camera::default() }
    }

    /// World → view (right-handed, +Y up).
    pub fn view(&self) -> Mat4 {
        let up = if self.forward.cross(Vec3::Y).length_squared() < 1e-8 { Vec3::Z } else { Vec3::Y };
        Mat4::look_to_rh(self.position, self.forward, up)
    }

    /// View → clip (Vulkan depth 0..1).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y, aspect.max(1e-6), self.near, self.far)
    }

    /// Projection × view, for `Pass::set_camera`.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Uses this camera for the pass's scene draws (at the pass's aspect ratio).
    pub fn apply(&self, pass: &mut Pass<'_>) {
        let view_projection = self.view_projection(pass.aspect());
        pass.set_camera(view_projection, self.position);
    }
}

/// First-person camera: mouse look (degrees per pixel), WASD to move, Space / Left Shift up /
/// down, pitch clamped short of straight up and down. The thesis' defaults: sensitivity 0.1,
/// speed 10, position (0, 0, 10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpsCamera {
    /// Eye position.
    pub position: Vec3,
    /// Rotation about +Y in degrees (0 looks down −Z).
    pub yaw: f32,
    /// Up/down angle in degrees.
    pub pitch: f32,
    /// Degrees per pixel of mouse motion.
    pub sensitivity: f32,
    /// Units per second.
    pub speed: f32,
    /// Largest |pitch| in degrees.
    pub pitch_limit: f32,
    /// Lens.
    pub fov_y: f32,
}

impl Default for FpsCamera {
    fn default() -> Self {
        FpsCamera {
            position: Vec3::new(0.0, 0.0, 10.0),
            yaw: 0.0,
            pitch: 0.0,
            sensitivity: 0.1,
            speed: 10.0,
            pitch_limit: 89.0,
            fov_y: 45f32.to_radians(),
        }
    }
}

impl FpsCamera {
    /// Unit view direction.
    pub fn forward(&self) -> Vec3 {
        let (yaw, pitch) = (self.yaw.to_radians(), self.pitch.to_radians());
        Vec3::new(-yaw.sin() * pitch.cos(), pitch.sin(), -yaw.cos() * pitch.cos())
    }

    /// Turns by a mouse motion of `(dx, dy)` pixels (right and down positive).
    pub fn look(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx as f32 * self.sensitivity;
        self.pitch = (self.pitch - dy as f32 * self.sensitivity).clamp(-self.pitch_limit, self.pitch_limit);
    }

    /// Applies this frame's input: mouse look, then movement over `dt` seconds.
    pub fn update(&mut self, input: &Input, dt: f32) {
        let (dx, dy) = input.mouse_delta();
        self.look(dx, dy);
        let forward = self.forward();
        let flat = Vec3::new(forward.x, 0.0, forward.z).try_normalize().unwrap_or(Vec3::NEG_Z);
        let right = flat.cross(Vec3::Y);
        let mut step = Vec3::ZERO;
        for (key, dir) in [
            (Key::KeyW, flat),
            (Key::KeyS, -flat),
            (Key::KeyD, right),
            (Key::KeyA, -right),
            (Key::Space, Vec3::Y),
            (Key::ShiftLeft, Vec3::NEG_Y),
        ] {
            if input.key_down(key) {
                step += dir;
            }
        }
        self.position += step.normalize_or_zero() * self.speed * dt;
    }

    /// The camera it makes.
    pub fn camera(&self) -> Camera {
        Camera { position: self.position, forward: self.forward(), fov_y: self.fov_y, ..Camera::default() }
    }
}

/// A camera circling a target: left-drag rotates, the wheel zooms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at.
    pub target: Vec3,
    /// Distance from the target.
    pub distance: f32,
    /// Rotation about +Y in degrees.
    pub yaw: f32,
    /// Elevation in degrees (clamped to ±89).
    pub pitch: f32,
    /// Degrees per pixel of drag.
    pub sensitivity: f32,
    /// Lens.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        OrbitCamera { target: Vec3::ZERO, distance: 5.0, yaw: 30.0, pitch: 20.0, sensitivity: 0.3, fov_y: 45f32.to_radians() }
    }
}

impl OrbitCamera {
    /// Places the camera so `bounds` fills the view (with a margin), keeping yaw and pitch.
    pub fn frame(&mut self, bounds: &Bounds, aspect: f32) {
        self.target = bounds.center();
        let radius = bounds.radius().max(1e-4);
        // The narrower of the vertical and horizontal half-angles must hold the bounding sphere.
        let vertical = self.fov_y * 0.5;
        let horizontal = ((self.fov_y * 0.5).tan() * aspect.max(1e-6)).atan();
        let half_fov = vertical.min(horizontal).max(1e-3);
        self.distance = radius / half_fov.sin() * 1.05;
    }

    /// Applies drag and wheel input.
    pub fn update(&mut self, input: &Input) {
        if input.button_down(MouseButton::Left) {
            let (dx, dy) = input.mouse_delta();
            self.yaw -= dx as f32 * self.sensitivity;
            self.pitch = (self.pitch + dy as f32 * self.sensitivity).clamp(-89.0, 89.0);
        }
        let (_, wheel) = input.wheel();
        if wheel != 0.0 {
            self.distance = (self.distance * 0.9f32.powf(wheel)).max(1e-3);
        }
    }

    /// The camera it makes.
    pub fn camera(&self) -> Camera {
        let (yaw, pitch) = (self.yaw.to_radians(), self.pitch.to_radians());
        let offset = Vec3::new(yaw.sin() * pitch.cos(), pitch.sin(), yaw.cos() * pitch.cos()) * self.distance;
        let position = self.target + offset;
        let near = (self.distance * 0.01).max(1e-4);
        Camera { position, forward: -offset.normalize_or_zero(), fov_y: self.fov_y, near, far: self.distance * 100.0 + 10.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_points_the_camera_at_its_target() {
        let c = Camera::look_at(Vec3::new(3.0, 2.0, 3.0), Vec3::ZERO);
        let clip = c.view_projection(1.0) * Vec3::ZERO.extend(1.0);
        assert!((clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5, "the target projects to the centre: {clip}");
        assert_eq!(Camera::look_at(Vec3::ONE, Vec3::ONE).forward, Vec3::NEG_Z, "eye on the target: a default direction, not NaN");
    }

    #[test]
    fn fps_camera_looks_down_minus_z_and_clamps_pitch() {
        let mut c = FpsCamera::default();
        assert!((c.forward() - Vec3::NEG_Z).length() < 1e-6);
        c.look(0.0, -10_000.0); // mouse far up
        assert_eq!(c.pitch, 89.0);
        c.look(900.0, 0.0); // 90° right (0.1°/px)
        c.pitch = 0.0;
        assert!((c.forward() - Vec3::X).length() < 1e-5, "{}", c.forward());
    }

    #[test]
    fn fps_camera_moves_at_its_speed() {
        let mut c = FpsCamera::default();
        let mut input = Input::default();
        input.key(Key::KeyW, true);
        c.update(&input, 0.5);
        assert!((c.position - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-5, "10 units/s for 0.5 s along -Z: {}", c.position);
    }

    #[test]
    fn orbit_camera_frames_a_box_and_looks_at_it() {
        let mut o = OrbitCamera::default();
        let b = Bounds { min: Vec3::new(9.0, -1.0, -1.0), max: Vec3::new(11.0, 1.0, 1.0) };
        o.frame(&b, 1.0);
        let cam = o.camera();
        assert!((cam.position - b.center()).length() > b.radius(), "outside the box");
        let to_center = (b.center() - cam.position).normalize();
        assert!(to_center.dot(cam.forward) > 0.9999);
        // The whole bounding sphere is inside the field of view.
        assert!(b.radius() / (cam.position - b.center()).length() <= (o.fov_y * 0.5).sin() + 1e-5);
    }

    #[test]
    fn the_projection_maps_near_to_0_and_far_to_1() {
        let c = Camera { near: 1.0, far: 10.0, ..Camera::default() };
        let p = c.projection(1.0);
        let near = p.project_point3(Vec3::new(0.0, 0.0, -1.0));
        let far = p.project_point3(Vec3::new(0.0, 0.0, -10.0));
        assert!((near.z - 0.0).abs() < 1e-5 && (far.z - 1.0).abs() < 1e-5, "{near} {far}");
    }
}
