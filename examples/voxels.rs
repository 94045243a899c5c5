//! A few chunks of a noise-filled voxel world: 3 × 3 chunks of 16³ blocks side by side (no
//! seams), grass / dirt / stone from a generated 4 × 4 tile atlas, caves carved by 3D noise.
//! FPS camera; F3 wireframe.

use std::sync::Arc;

use lucerna::glam::IVec3;
use lucerna::prelude::*;
use lucerna::procedural::{AIR, Atlas, Chunk, Face, Fbm, Perlin, mesh_chunk};
use lucerna::render::Wrap;

const CHUNK: usize = 16;
const GRASS: u8 = 1;
const DIRT: u8 = 2;
const STONE: u8 = 3;

/// The world: terrain height from 2D fBm, caves where 3D noise is high.
pub fn block(heights: &Fbm, caves: &Perlin, p: IVec3) -> u8 {
    let h = (7.0 + heights.noise2(p.x as f32 * 0.04, p.z as f32 * 0.04) * 6.0).round() as i32;
    if p.y > h || p.y < 0 {
        return AIR;
    }
    if p.y > 1 && caves.noise3(p.x as f32 * 0.12, p.y as f32 * 0.16, p.z as f32 * 0.12) > 0.35 {
        return AIR;
    }
    match h - p.y {
        0 => GRASS,
        1..=2 => DIRT,
        _ => STONE,
    }
}

/// The 4 × 4 atlas (16 px tiles): grass top, grass side, dirt, stone.
pub fn atlas_image() -> image::RgbaImage {
    let noise = Perlin::new(11);
    image::RgbaImage::from_fn(64, 64, |x, y| {
        let (tile, ty) = ((y / 16) * 4 + x / 16, y % 16);
        let grain = 0.85 + 0.3 * noise.noise2(x as f32 * 0.7, y as f32 * 0.7);
        let c = match tile {
            0 => Vec3::new(0.30, 0.62, 0.22),
            1 if ty < 4 => Vec3::new(0.30, 0.62, 0.22),
            1 | 2 => Vec3::new(0.52, 0.36, 0.22),
            3 => Vec3::new(0.5, 0.5, 0.52),
            _ => Vec3::new(1.0, 0.0, 1.0),
        } * grain;
        image::Rgba([(c.x.min(1.0) * 255.0) as u8, (c.y.min(1.0) * 255.0) as u8, (c.z.min(1.0) * 255.0) as u8, 255])
    })
}

fn tile(block: u8, face: Face) -> u32 {
    match (block, face) {
        (GRASS, Face::Top) => 0,
        (GRASS, Face::Side) => 1,
        (GRASS, Face::Bottom) | (DIRT, _) => 2,
        _ => 3,
    }
}

/// The scene: one model per chunk.
pub struct Voxels {
    chunks: Vec<Arc<Model>>,
    camera: FpsCamera,
    /// Always draw wireframe (F3, the engine's debug mode, does so too).
    pub wireframe: bool,
}

impl Voxels {
    /// Generates and meshes 3 × 3 chunks.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let (heights, caves) = (Fbm::new(5, 4), Perlin::new(6));
        let world = |p: IVec3| block(&heights, &caves, p);
        let atlas = Atlas { tiles: 4, tile };
        let texture = Arc::new(gfx.create_texture(
            "voxel atlas",
            &atlas_image(),
            TextureOptions { mipmaps: false, linear: false, wrap: Wrap::Clamp, srgb: true, anisotropy: 1 },
        )?);
        let material = MaterialDesc {
            diffuse: Vec4::ONE,
            diffuse_map: Some(texture),
            specular: Vec3::splat(0.05),
            shininess: 4.0,
            ..Default::default()
        };
        let mut chunks = Vec::new();
        for cz in -1..=1 {
            for cx in -1..=1 {
                let chunk = Chunk::generate(IVec3::new(cx, 0, cz) * CHUNK as i32, CHUNK, world);
                let mesh = mesh_chunk(&chunk, world, &atlas);
                if !mesh.indices.is_empty() {
                    chunks.push(Model::from_mesh(gfx, &format!("chunk {cx},{cz}"), &mesh, &material)?);
                }
            }
        }
        let camera = FpsCamera { position: Vec3::new(0.0, 30.0, 42.0), pitch: -30.0, speed: 12.0, ..FpsCamera::default() };
        Ok(Voxels { chunks, camera, wireframe: false })
    }
}

impl App for Voxels {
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
        frame.set_ambient(Vec3::splat(0.4));
        frame.add_light(Light::directional(Vec3::new(-0.4, -0.8, -0.3)).with_intensity(0.8));
        for chunk in &self.chunks {
            chunk.draw(frame, Mat4::IDENTITY);
        }
        Ok(())
    }
}

/// The window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: voxels".into(), hide_cursor: true, clear_color: [0.6, 0.78, 0.95, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Voxels::new)
}
