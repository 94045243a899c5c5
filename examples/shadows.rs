//! Shadows from all three light types: a low sun (cascaded shadow maps), a spot light from above
//! and a warm point light among the objects, each casting onto the ground and onto the other
//! objects. The camera circles the scene on the clock (headless runs on the virtual clock, so
//! `--frames N` shows frame N the same way every time).
//!
//! One call opts a light into shadows: `frame.add_shadowed_light(light, ShadowSettings::default())`.

use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::procedural::shapes::{cube_sphere, plane};
use lucerna::render::{Attenuation, ShadowSettings};

/// The scene: a ground, a ring of pillars, boxes and balls.
pub struct Shadows {
    ground: Arc<Model>,
    pillar: Arc<Model>,
    block: Arc<Model>,
    ball: Arc<Model>,
}

fn matte(color: Vec3) -> MaterialDesc {
    MaterialDesc { diffuse: color.extend(1.0), specular: Vec3::splat(0.15), shininess: 24.0, ..Default::default() }
}

impl Shadows {
    /// Builds the meshes and materials.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        Ok(Shadows {
            ground: Model::from_mesh(gfx, "ground", &plane(2, 2, Vec2::splat(40.0)), &matte(Vec3::new(0.75, 0.78, 0.72)))?,
            pillar: Model::from_mesh(gfx, "pillar", &MeshData::cube(1.0), &matte(Vec3::new(0.85, 0.82, 0.76)))?,
            block: Model::from_mesh(gfx, "block", &MeshData::cube(1.0), &matte(Vec3::new(0.8, 0.35, 0.25)))?,
            ball: Model::from_mesh(gfx, "ball", &cube_sphere(16, 1.0), &matte(Vec3::new(0.3, 0.45, 0.85)))?,
        })
    }
}

impl App for Shadows {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let t = frame.time() as f32;
        let a = 0.6 + t * 0.15;
        let eye = Vec3::new(a.cos() * 13.0, 6.5, a.sin() * 13.0);
        Camera::look_at(eye, Vec3::new(0.0, 1.0, 0.0)).apply(frame);
        frame.set_ambient(Vec3::splat(0.12));
        frame.set_sky(Sky::day());

        let sun = Light::directional(Vec3::new(-0.6, -0.55, -0.35)).with_color(Vec3::new(1.0, 0.95, 0.85)).with_intensity(0.7);
        frame.add_shadowed_light(sun, ShadowSettings::default());
        let spot = Light::spot(Vec3::new(3.0, 7.0, 2.0), Vec3::new(-0.35, -1.0, -0.2))
            .with_cone(0.3, 0.42)
            .with_color(Vec3::new(0.8, 0.9, 1.0))
            .with_intensity(1.4)
            .with_attenuation(Attenuation::range(20.0));
        frame.add_shadowed_light(spot, ShadowSettings::default());
        let lamp_at = Vec3::new(-2.5, 1.6 + (t * 0.8).sin() * 0.3, -1.5);
        let lamp = Light::point(lamp_at).with_color(Vec3::new(1.0, 0.7, 0.4)).with_intensity(2.0).with_attenuation(Attenuation::range(9.0));
        frame.add_shadowed_light(lamp, ShadowSettings::default());

        self.ground.draw(frame, Mat4::IDENTITY);
        for i in 0..6 {
            let angle = i as f32 / 6.0 * std::f32::consts::TAU;
            let at = Vec3::new(angle.cos() * 6.0, 1.5, angle.sin() * 6.0);
            self.pillar.draw(frame, Mat4::from_translation(at) * Mat4::from_scale(Vec3::new(0.6, 3.0, 0.6)));
        }
        // A block leaning over a ball: each shades the other.
        let block =
            Mat4::from_translation(Vec3::new(0.5, 1.1, 0.0)) * Mat4::from_rotation_y(0.4) * Mat4::from_scale(Vec3::new(3.0, 0.3, 1.6));
        self.block.draw(frame, block);
        self.ball.draw(frame, Mat4::from_translation(Vec3::new(0.8, 0.5, 0.2)) * Mat4::from_scale(Vec3::splat(0.5)));
        self.ball.draw(frame, Mat4::from_translation(Vec3::new(-1.2, 0.7, 1.6)) * Mat4::from_scale(Vec3::splat(0.7)));
        Ok(())
    }
}

/// The window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: shadows".into(), clear_color: [0.55, 0.7, 0.9, 1.0], msaa: Msaa::X4, ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Shadows::new)
}
