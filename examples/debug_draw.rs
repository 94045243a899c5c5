//! Debug drawing: `cargo run --release --example debug_draw`. Lines, an arrow, boxes (axis-aligned
//! and oriented), a sphere, axes, a grid, another camera's frustum, a polyline and points, drawn
//! in world space around a lit cube: depth-tested by default, one line on top of everything.
//! F3 (debug mode) adds every model's bounds and every light.

use std::process::ExitCode;
use std::sync::Arc;

use lucerna::prelude::*;

/// A cube on a grid, annotated with every debug shape.
pub struct DebugDraw {
    cube: Arc<Model>,
    camera: Camera,
}

const RED: Vec4 = Vec4::new(1.0, 0.2, 0.2, 1.0);
const CYAN: Vec4 = Vec4::new(0.2, 0.9, 1.0, 1.0);
const MAGENTA: Vec4 = Vec4::new(1.0, 0.3, 1.0, 1.0);
const YELLOW: Vec4 = Vec4::new(1.0, 0.9, 0.2, 1.0);
const GREY: Vec4 = Vec4::new(0.45, 0.45, 0.5, 1.0);

impl DebugDraw {
    /// The cube and the camera.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        Ok(DebugDraw { cube, camera: Camera::look_at(Vec3::new(3.5, 3.0, 5.0), Vec3::new(0.0, 0.3, 0.0)) })
    }
}

impl App for DebugDraw {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.25));
        frame.add_light(Light::directional(Vec3::new(-0.5, -1.0, -0.3)));
        let turn = frame.time() as f32 * 0.5;
        let cube_at = Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * Mat4::from_rotation_y(turn);
        self.cube.draw(frame, cube_at);

        frame.debug_grid(Vec3::ZERO, 6.0, 12, GREY);
        frame.debug_axes(Mat4::IDENTITY, 1.5);
        // The cube's own box (oriented, a little larger) and the box around it in the world.
        frame.debug_box(cube_at * Mat4::from_scale(Vec3::splat(1.1)), CYAN);
        let world = self.cube.bounds.map(|b| b.transformed(cube_at));
        if let Some(b) = world {
            frame.debug_aabb(b.min, b.max, YELLOW);
        }
        frame.debug_sphere(Vec3::new(-2.0, 0.8, 0.5), 0.8, MAGENTA);
        frame.debug_arrow(Vec3::new(1.8, 0.0, -1.5), Vec3::new(1.8, 1.8, -1.5), RED);
        // A helix around the sphere.
        let helix: Vec<Vec3> = (0..=48)
            .map(|i| {
                let t = i as f32 / 48.0 * std::f32::consts::TAU * 2.0;
                Vec3::new(-2.0 + 1.1 * t.cos(), 0.1 + t * 0.12, 0.5 + 1.1 * t.sin())
            })
            .collect();
        frame.debug_polyline(&helix, false, CYAN);
        // Another camera's frustum, looking at the cube from the side.
        let other = Camera { near: 0.3, far: 1.6, fov_y: 0.6, ..Camera::look_at(Vec3::new(2.6, 1.2, 2.2), Vec3::new(0.0, 0.5, 0.0)) };
        frame.debug_frustum(other.view_projection(4.0 / 3.0), Vec4::new(0.6, 1.0, 0.5, 1.0));
        for (i, size) in [2.0, 4.0, 8.0, 12.0].into_iter().enumerate() {
            frame.debug_point(Vec3::new(-1.5 + i as f32, 0.02, 2.2), size, YELLOW);
        }
        // Through the cube, drawn over it.
        frame.set_debug_depth_test(false);
        frame.debug_line(Vec3::new(-1.0, 0.5, 0.0), Vec3::new(1.0, 0.5, 0.0), RED);
        Ok(())
    }
}

/// The example's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: debug drawing".into(), clear_color: [0.1, 0.11, 0.14, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    lucerna::run_main(settings(), DebugDraw::new)
}
