//! The four anchor scenes of the benchmark — `cubes-1k`, `cubes-10k`, `terrain-256`,
//! `sphere-100k` — exactly as `../shared/bench/scenes` defines them (geometry, transforms,
//! colours, camera, lights), copied here so the repository stays self-contained. Colours are
//! linear, as the reference renderer shades them. Right-handed, Y up, 800 × 600, 45° vertical.

use lucerna::glam::{Mat4, Quat, Vec3};

/// Target size of the anchor measurements.
pub const WIDTH: u32 = 800;
/// See [`WIDTH`].
pub const HEIGHT: u32 = 600;
/// Vertical field of view.
pub const FOVY: f32 = std::f32::consts::FRAC_PI_4;
/// The sphere's colour (linear).
pub const SPHERE_COLOR: Vec3 = Vec3::new(0.8, 0.5, 0.3);
/// Blinn-Phong specular colour (white × 0.3) and exponent of every anchor surface.
pub const SPECULAR: f32 = 0.3;
/// See [`SPECULAR`].
pub const SHININESS: f32 = 32.0;

/// Where the camera is and looks.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Looked-at point.
    pub target: Vec3,
    /// Near plane.
    pub near: f32,
    /// Far plane.
    pub far: f32,
}

impl Camera {
    /// Projection × view (right-handed, depth 0..1).
    pub fn view_projection(&self) -> Mat4 {
        Mat4::perspective_rh(FOVY, WIDTH as f32 / HEIGHT as f32, self.near, self.far) * Mat4::look_at_rh(self.eye, self.target, Vec3::Y)
    }
}

/// A point light reaching zero at `radius` (falloff `(1 − d/r)²`).
#[derive(Debug, Clone, Copy)]
pub struct PointLight {
    /// Position.
    pub position: Vec3,
    /// Where the light ends.
    pub radius: f32,
    /// Linear colour.
    pub color: Vec3,
}

/// One directional and four point lights, and the ambient factor.
#[derive(Debug, Clone, Copy)]
pub struct Lights {
    /// Direction the directional light travels (unit).
    pub direction: Vec3,
    /// Its linear colour.
    pub direction_color: Vec3,
    /// The point lights.
    pub points: [PointLight; 4],
    /// Ambient light: this times the surface colour.
    pub ambient: f32,
}

/// A scene's camera and lights.
#[derive(Debug, Clone, Copy)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The lights.
    pub lights: Lights,
}

/// One cube: its placement and linear colour.
#[derive(Debug, Clone, Copy)]
pub struct CubeInstance {
    /// Translation.
    pub position: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Linear colour.
    pub color: Vec3,
}

impl CubeInstance {
    /// Its model matrix.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.rotation, self.position)
    }
}

/// Triangle-list geometry; `colors` (linear) only for the terrain.
#[derive(Debug, Clone, Default)]
pub struct Geometry {
    /// Positions.
    pub positions: Vec<Vec3>,
    /// Unit normals.
    pub normals: Vec<Vec3>,
    /// Per-vertex linear colours (terrain), else empty.
    pub colors: Vec<Vec3>,
    /// Indices, counter-clockwise.
    pub indices: Vec<u32>,
}

fn default_lights(extent: (f32, f32), height: f32, radius: f32, vertical_plane: bool) -> Lights {
    let colors = [Vec3::new(1.0, 0.6, 0.5), Vec3::new(0.5, 1.0, 0.6), Vec3::new(0.6, 0.5, 1.0), Vec3::new(1.0, 1.0, 0.6)];
    let offsets = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)];
    let points = std::array::from_fn(|k| {
        let (a, b) = offsets[k];
        let position = if vertical_plane {
            Vec3::new(a * extent.0 * 0.5, b * extent.1 * 0.5, height)
        } else {
            Vec3::new(a * extent.0 * 0.5, height, b * extent.1 * 0.5)
        };
        PointLight { position, radius, color: colors[k] }
    });
    Lights { direction: Vec3::new(-0.4, -1.0, -0.6).normalize(), direction_color: Vec3::splat(0.7), points, ambient: 0.1 }
}

/// The unit cube (edge 1, centred): 24 vertices with flat face normals, 36 indices.
pub fn cube() -> Geometry {
    let faces = [
        (Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_X, Vec3::Z),
        (Vec3::Y, Vec3::X),
        (Vec3::NEG_Y, Vec3::X),
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
    ];
    let mut g = Geometry::default();
    for (n, u) in faces {
        let v = n.cross(u);
        let base = g.positions.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            g.positions.push(0.5 * (n + a * u + b * v));
            g.normals.push(n);
        }
        g.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    g
}

/// `n` cubes (1,000: 40 × 25; 10,000: 125 × 80) on a grid in the XY plane, spacing 1.5, each
/// with its own rotation and colour; the camera on +Z fits the grid with a 5 % margin.
pub fn cube_grid(n: usize) -> (Vec<CubeInstance>, Scene) {
    let columns = if n == 10_000 { 125 } else { ((n as f32 * 1.6).sqrt().round() as usize).max(1) };
    let rows = n.div_ceil(columns);
    let spacing = 1.5f32;
    let (w, h) = (columns as f32 * spacing, rows as f32 * spacing);
    let cubes = (0..n)
        .map(|i| {
            let (c, r) = (i % columns, i / columns);
            let position = Vec3::new((c as f32 + 0.5) * spacing - w / 2.0, (r as f32 + 0.5) * spacing - h / 2.0, 0.0);
            let fi = i as f32;
            let axis = Vec3::new((fi * 0.7).sin() + 0.3, (fi * 1.3).cos() + 0.3, 0.5).normalize();
            let angle = 0.4 + (fi * 0.37) % std::f32::consts::TAU;
            let color = Vec3::new(0.5 + 0.5 * (fi * 0.10).sin(), 0.5 + 0.5 * (fi * 0.17 + 2.0).sin(), 0.5 + 0.5 * (fi * 0.23 + 4.0).sin());
            CubeInstance { position, rotation: Quat::from_axis_angle(axis, angle), color }
        })
        .collect();
    let tan_v = (FOVY / 2.0).tan();
    let tan_h = tan_v * WIDTH as f32 / HEIGHT as f32;
    let d = ((w / 2.0) / tan_h).max((h / 2.0) / tan_v) * 1.05;
    let camera = Camera { eye: Vec3::new(0.0, 0.0, d), target: Vec3::ZERO, near: 0.1, far: d * 2.0 + 10.0 };
    (cubes, Scene { camera, lights: default_lights((w, h), 6.0, w * 0.6, true) })
}

fn terrain_height(x: f32, z: f32) -> f32 {
    8.0 * (x * 0.05).sin() * (z * 0.07).cos() + 3.0 * (x * 0.21 + z * 0.13).sin() + 1.5 * (z * 0.31 - x * 0.17).cos()
}

/// Terrain colour by normalised height: green, brown, white.
fn ramp(h: f32) -> Vec3 {
    let (green, brown, white) = (Vec3::new(0.2, 0.55, 0.2), Vec3::new(0.5, 0.38, 0.25), Vec3::splat(0.95));
    if h < 0.5 { green.lerp(brown, h * 2.0) } else { brown.lerp(white, (h - 0.5) * 2.0) }
}

/// An `n × n` heightfield (256: 65,536 vertices, 130,050 triangles), spacing 1, centred;
/// analytic normals, vertex colours by height; seen from (0, 120, 170).
pub fn terrain(n: usize) -> (Geometry, Scene) {
    let half = (n - 1) as f32 / 2.0;
    let mut g = Geometry::default();
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 - half, j as f32 - half);
            let y = terrain_height(x, z);
            let e = 0.5;
            let dx = (terrain_height(x + e, z) - terrain_height(x - e, z)) / (2.0 * e);
            let dz = (terrain_height(x, z + e) - terrain_height(x, z - e)) / (2.0 * e);
            g.positions.push(Vec3::new(x, y, z));
            g.normals.push(Vec3::new(-dx, 1.0, -dz).normalize());
            g.colors.push(ramp(((y + 12.5) / 25.0).clamp(0.0, 1.0)));
        }
    }
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = (j * n + i) as u32;
            let (b, c) = (a + 1, a + n as u32);
            g.indices.extend_from_slice(&[a, c, b, b, c, c + 1]);
        }
    }
    let camera = Camera { eye: Vec3::new(0.0, 120.0, 170.0), target: Vec3::ZERO, near: 0.5, far: 1000.0 };
    (g, Scene { camera, lights: default_lights((half * 1.2, half * 1.2), 25.0, half * 1.2, false) })
}

/// A UV sphere of radius 1 with `segments` stacks and slices (224: 50,625 vertices, 100,352
/// triangles); seen from (0, 0, 3).
pub fn sphere(segments: u32) -> (Geometry, Scene) {
    let mut g = Geometry::default();
    for i in 0..=segments {
        let theta = std::f32::consts::PI * i as f32 / segments as f32;
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let p = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            g.positions.push(p);
            g.normals.push(p);
        }
    }
    for i in 0..segments {
        for j in 0..segments {
            let a = i * (segments + 1) + j;
            let b = a + segments + 1;
            g.indices.extend_from_slice(&[a, a + 1, b, a + 1, b + 1, b]);
        }
    }
    let camera = Camera { eye: Vec3::new(0.0, 0.0, 3.0), target: Vec3::ZERO, near: 0.1, far: 100.0 };
    (g, Scene { camera, lights: default_lights((4.0, 4.0), 2.5, 8.0, true) })
}
