//! The showcase (`make demo`): the thesis' coloured triangle beside a spinning vertex-coloured
//! cube (the built-in "colored" pipeline), above a fractal-noise terrain island with Spot the
//! cow (an OBJ model with its texture) standing on it, lit by the sun. Grows with the engine.
//!
//! With a display it opens a window (Escape quits, F12 takes a screenshot, the title shows FPS);
//! with `--headless` it writes `showcase.png`.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use lucerna::prelude::*;
use lucerna::procedural::{Palette, TerrainDesc, terrain, thesis_heights};
use lucerna::render::shaders::builtin;
use lucerna::scene::ModelOptions;

/// Position and sRGB colour, the layout of `shaders/colored.vert`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ColoredVertex {
    position: [f32; 3],
    color: [f32; 3],
}

/// A unit cube (`MeshData::cube`) with one sRGB colour per face, for the colored pipeline.
fn cube() -> (Vec<ColoredVertex>, Vec<u32>) {
    let colors = [[0.90, 0.30, 0.25], [0.25, 0.75, 0.90], [0.95, 0.85, 0.30], [0.45, 0.35, 0.85], [0.35, 0.85, 0.45], [0.95, 0.55, 0.20]];
    let mesh = MeshData::cube(1.0);
    let vertices = mesh.positions.iter().enumerate().map(|(i, p)| ColoredVertex { position: p.to_array(), color: colors[i / 4] }).collect();
    (vertices, mesh.indices)
}

/// The showcase scene.
pub struct Showcase {
    pipeline: Pipeline,
    cube: (Buffer, Buffer),
    triangle: Buffer,
    terrain: Arc<Model>,
    spot: Arc<Model>,
    title_updated: f64,
}

impl Showcase {
    /// Uploads the meshes and builds the colored pipeline.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let (vertices, indices) = cube();
        let cube = (gfx.create_vertex_buffer("cube.vertices", &vertices)?, gfx.create_index_buffer("cube.indices", &indices)?);
        let triangle = gfx.create_vertex_buffer(
            "triangle.vertices",
            &[
                ColoredVertex { position: [-0.5, -0.5, 0.0], color: [1.0, 0.0, 0.0] },
                ColoredVertex { position: [0.5, -0.5, 0.0], color: [0.0, 1.0, 0.0] },
                ColoredVertex { position: [0.0, 0.5, 0.0], color: [0.0, 0.0, 1.0] },
            ],
        )?;
        let pipeline = gfx.create_pipeline(&PipelineDesc {
            name: "colored",
            vertex_spirv: builtin("colored.vert")?,
            fragment_spirv: builtin("colored.frag")?,
            vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x3, VertexFormat::Float32x3]),
            push_constant_size: 64,
            ..Default::default()
        })?;
        let island = TerrainDesc { columns: 96, rows: 96, size: Vec2::splat(8.0), palette: Palette::Blended };
        let heights = thesis_heights(7, 2.0, 0.35);
        // An island: heights fall off towards the rim.
        let mesh = terrain(&island, |x, z| heights(x, z) + 0.2 - 0.03 * (x * x + z * z));
        let material = MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::splat(0.05), ..Default::default() };
        let terrain = Model::from_mesh(gfx, "island", &mesh, &material)?;
        let spot_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/spot");
        let options = ModelOptions { diffuse_map: Some(spot_dir.join("spot_texture.png")), ..Default::default() };
        let spot = Model::load_with(gfx, spot_dir.join("spot_triangulated.obj"), &options)?;
        Ok(Showcase { pipeline, cube, triangle, terrain, spot, title_updated: 0.0 })
    }
}

impl App for Showcase {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let t = frame.time() as f32;
        let projection = Mat4::perspective_rh(45f32.to_radians(), frame.aspect(), 0.1, 100.0);
        let eye = Vec3::new(0.0, 1.6, 4.6);
        let view = Mat4::look_at_rh(eye, Vec3::new(0.0, 0.2, 0.0), Vec3::Y);
        let view_projection = projection * view;
        frame.set_camera(view_projection, eye);
        frame.set_ambient(Vec3::splat(0.3));
        frame.set_sky(Sky::gradient(Vec3::new(0.2, 0.4, 0.8), Vec3::new(0.7, 0.8, 0.92), Vec3::new(0.4, 0.45, 0.5)));
        let sun = Light::directional(Vec3::new(-0.4, -0.8, -0.5)).with_color(Vec3::new(1.0, 0.96, 0.9)).with_intensity(0.9);
        // Spot and the island's hills cast shadows (cascades out to 20 units: the whole scene).
        frame.add_shadowed_light(sun, ShadowSettings { distance: 20.0, ..ShadowSettings::default() });
        self.terrain.draw(frame, Mat4::from_translation(Vec3::new(0.0, -1.4, -3.0)) * Mat4::from_rotation_y(1.2));
        let spot =
            Mat4::from_translation(Vec3::new(0.0, -0.55, -0.6)) * Mat4::from_rotation_y(2.6 + t * 0.3) * Mat4::from_scale(Vec3::splat(0.7));
        self.spot.draw(frame, spot);

        let spin = Mat4::from_translation(Vec3::new(1.5, 0.9, 0.0))
            * Mat4::from_rotation_y(t * 0.9)
            * Mat4::from_rotation_x(0.5 + t * 0.4)
            * Mat4::from_scale(Vec3::splat(0.7));
        let (vertices, indices) = &self.cube;
        frame.draw_indexed(&self.pipeline, &[vertices], indices, 0..indices.len, &(view_projection * spin));

        let left = Mat4::from_translation(Vec3::new(-1.5, 0.9, 0.0)) * Mat4::from_scale(Vec3::splat(0.9));
        frame.draw_with(&self.pipeline, &[&self.triangle], 0..3, &(view_projection * left));

        // Live FPS goes to the window title only: headless images stay reproducible.
        let now = frame.time();
        if now - self.title_updated >= 1.0 {
            self.title_updated = now;
            let text = format!("lucerna showcase: {:.0} fps, {:.2} ms", frame.fps(), frame.ctx().frame_ms());
            if let Some(window) = frame.ctx().window() {
                window.set_title(&text);
            }
        }
        Ok(())
    }
}

/// The showcase's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna showcase".into(), clear_color: [0.45, 0.62, 0.85, 1.0], msaa: Msaa::X4, ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Showcase::new)
}
