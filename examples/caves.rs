//! Marching-cubes-style terrain with overhangs and caves: the isosurface (surface nets) of a
//! 3D fractal density field, coloured rock / moss by slope, lit. FPS camera; F3 wireframe.

use std::sync::Arc;

use lucerna::glam::UVec3;
use lucerna::prelude::*;
use lucerna::procedural::{Fbm, colorize, surface_nets};

/// Density: negative is rock. A ground level falling with height, broken by 3D fBm so the
/// surface folds into overhangs, arches and caves.
pub fn density(noise: &Fbm, p: Vec3) -> f32 {
    (p.y - 10.0) / 10.0 + noise.noise3(p.x * 0.05, p.y * 0.07, p.z * 0.05) * 1.1
}

/// The scene.
pub struct Caves {
    model: Arc<Model>,
    camera: FpsCamera,
    /// Always draw wireframe (F3, the engine's debug mode, does so too).
    pub wireframe: bool,
}

impl Caves {
    /// Meshes a 64 × 32 × 64 unit block of the field at 1 unit per cell.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let noise = Fbm::new(77, 4);
        let mut mesh =
            surface_nets(|p| density(&noise, p), Vec3::new(-32.0, 0.0, -32.0), Vec3::new(32.0, 32.0, 32.0), UVec3::new(64, 32, 64));
        colorize(&mut mesh, |_, n| {
            let moss = n.y.clamp(0.0, 1.0).powf(3.0);
            (Vec3::new(0.48, 0.44, 0.40) * (1.0 - moss) + Vec3::new(0.30, 0.50, 0.22) * moss).extend(1.0)
        });
        let model = Model::from_mesh(
            gfx,
            "caves",
            &mesh,
            &MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::splat(0.1), shininess: 12.0, ..Default::default() },
        )?;
        let camera = FpsCamera { position: Vec3::new(0.0, 26.0, 46.0), pitch: -22.0, speed: 12.0, ..FpsCamera::default() };
        Ok(Caves { model, camera, wireframe: false })
    }
}

impl App for Caves {
    fn tick(&mut self, ctx: &mut Context, _time: f64, dt: f64) {
        // Headless runs have no input, so this leaves the camera where it is.
        self.camera.update(ctx.input(), dt as f32);
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let camera = self.camera.camera();
        camera.apply(frame);
        if self.wireframe {
            frame.set_wireframe(true); // F3 (the engine's debug mode) turns it on too
        }
        frame.set_ambient(Vec3::splat(0.25));
        frame.add_light(Light::directional(Vec3::new(-0.5, -0.8, -0.2)).with_color(Vec3::new(1.0, 0.95, 0.85)).with_intensity(0.8));
        frame.add_light(Light::point(Vec3::new(0.0, 8.0, 10.0)).with_color(Vec3::new(1.0, 0.7, 0.4)).with_intensity(2.0));
        self.model.draw(frame, Mat4::IDENTITY);
        Ok(())
    }
}

/// The window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: caves".into(), hide_cursor: true, clear_color: [0.5, 0.6, 0.7, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Caves::new)
}
