//! The thesis' third exploratory test: natural terrain from fractal Perlin noise on a
//! triangle-strip plane (150 × 150 vertices by default; `--grid N` for N × N), vertex-coloured
//! by height, lit by a low sun casting cascaded shadows (L toggles Phong lighting off and on),
//! fading into the sky with distance (linear fog), FPS camera; F3 shows the strip geometry as
//! wireframe.

use std::process::ExitCode;
use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::procedural::{Palette, TerrainDesc, terrain, thesis_heights};

/// The sky's colour (sRGB): the clear colour, and the fog's, so the far terrain fades into it.
const SKY: [f32; 4] = [0.55, 0.72, 0.9, 1.0];

/// The terrain scene.
pub struct Terrain {
    lit: Arc<Model>,
    unlit: Model,
    camera: FpsCamera,
    /// Always draw wireframe (F3, the engine's debug mode, does so too).
    pub wireframe: bool,
    /// Phong lighting on (L).
    pub lighting: bool,
}

impl Terrain {
    /// Generates an `n × n` terrain (seed 2024).
    pub fn new(gfx: &mut Gfx, n: usize) -> lucerna::Result<Self> {
        let desc = TerrainDesc { columns: n, rows: n, size: Vec2::splat(150.0), palette: Palette::Blended };
        let mesh = terrain(&desc, thesis_heights(2024, 30.0, 3.0));
        let lit = Model::from_mesh(
            gfx,
            "terrain",
            &mesh,
            &MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::splat(0.05), shininess: 8.0, ..Default::default() },
        )?;
        let unlit = Model {
            meshes: Vec::new(),
            materials: vec![Arc::new(gfx.create_material("terrain.unlit", &MaterialDesc::colored())?)],
            bounds: lit.bounds,
        };
        let camera = FpsCamera { position: Vec3::new(0.0, 45.0, 105.0), pitch: -24.0, speed: 20.0, ..FpsCamera::default() };
        Ok(Terrain { lit, unlit, camera, wireframe: false, lighting: true })
    }
}

impl App for Terrain {
    fn tick(&mut self, ctx: &mut Context, _time: f64, dt: f64) {
        // Headless runs have no input, so this leaves the camera where it is.
        self.camera.update(ctx.input(), dt as f32);
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if frame.input().key_pressed(Key::KeyL) {
            self.lighting = !self.lighting;
        }
        let camera = self.camera.camera();
        camera.apply(frame);
        if self.wireframe {
            frame.set_wireframe(true); // F3 (the engine's debug mode) turns it on too
        }
        frame.set_ambient(Vec3::splat(0.35));
        // Aerial perspective: the far edge (about 185 units away) keeps half its colour, and
        // fades into the sky's horizon.
        let horizon = Vec4::from(SKY).truncate();
        frame.set_fog(Fog::linear(horizon, 110.0, 280.0));
        frame.set_sky(Sky::gradient(Vec3::new(0.22, 0.42, 0.78), horizon, horizon));
        // A low sun: the hills shade the valleys, out to 200 units (four cascades).
        let sun = Light::directional(Vec3::new(-0.8, -0.2, -0.5)).with_color(Vec3::new(1.0, 0.9, 0.75)).with_intensity(1.2);
        frame.add_shadowed_light(sun, ShadowSettings { distance: 200.0, ..ShadowSettings::default() });
        let (mesh, _) = &self.lit.meshes[0];
        let material = if self.lighting { &self.lit.materials[0] } else { &self.unlit.materials[0] };
        frame.draw_mesh(mesh, material, Mat4::IDENTITY);
        Ok(())
    }
}

/// The window: the thesis' 800 × 600, sky blue, cursor captured for mouse look.
pub fn settings() -> Settings {
    Settings { title: "lucerna: terrain".into(), hide_cursor: true, clear_color: SKY, ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    let cli = lucerna::app::Cli { usage: "[--grid N (default 150)]", options: &["grid"], positional: 0 };
    lucerna::run_main_with(settings(), cli, |args| {
        let n = args.number("grid", 150, 2..=4096)?;
        Ok(move |gfx: &mut Gfx| Terrain::new(gfx, n))
    })
}
