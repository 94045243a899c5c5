//! The thesis' second exploratory test, "02 Meshes": a 20-sided die (an icosahedron built here,
//! with a generated texture numbering its faces by dots) inside a ring of 12 textured cubes —
//! one cube model drawn 12 times with different transforms, merged into one instanced draw —
//! lit by 4 coloured point lights and a directional light. Past the thesis: the ring stands on a
//! normal-mapped stone floor, the sun casts shadows, and a dusk sky fills the background. FPS
//! camera (mouse look, WASD, Space / Shift); F3 toggles the debug mode (wireframe).

use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::procedural::plane;
use lucerna::render::ShadowSettings;

/// Atlas layout of the die texture: 5 × 4 cells of 64 px, one per face.
const CELL: u32 = 64;
const COLUMNS: u32 = 5;

/// An icosahedron of circumradius 1 whose 20 faces map to the 20 atlas cells.
pub fn icosahedron() -> MeshData {
    let phi = (1.0 + 5f32.sqrt()) * 0.5;
    let raw = [
        (-1.0, phi, 0.0),
        (1.0, phi, 0.0),
        (-1.0, -phi, 0.0),
        (1.0, -phi, 0.0),
        (0.0, -1.0, phi),
        (0.0, 1.0, phi),
        (0.0, -1.0, -phi),
        (0.0, 1.0, -phi),
        (phi, 0.0, -1.0),
        (phi, 0.0, 1.0),
        (-phi, 0.0, -1.0),
        (-phi, 0.0, 1.0),
    ];
    let corners: Vec<Vec3> = raw.iter().map(|&(x, y, z)| Vec3::new(x, y, z).normalize()).collect();
    let faces: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let atlas = Vec2::new((COLUMNS * CELL) as f32, (4 * CELL) as f32);
    let mut mesh = MeshData { normals: Some(Vec::new()), uvs: Some(Vec::new()), ..Default::default() };
    for (i, f) in faces.iter().enumerate() {
        let (mut a, mut b, c) = (corners[f[0]], corners[f[1]], corners[f[2]]);
        if (b - a).cross(c - a).dot(a + b + c) < 0.0 {
            std::mem::swap(&mut a, &mut b); // wind outward
        }
        let normal = (b - a).cross(c - a).normalize();
        let cell = Vec2::new((i as u32 % COLUMNS * CELL) as f32, (i as u32 / COLUMNS * CELL) as f32);
        // The face's triangle inside its cell (apex up), in texels → 0..1.
        let uv = [Vec2::new(6.0, 58.0), Vec2::new(58.0, 58.0), Vec2::new(32.0, 8.0)].map(|t| (cell + t) / atlas);
        for (p, t) in [a, b, c].into_iter().zip(uv) {
            mesh.indices.push(mesh.positions.len() as u32);
            mesh.positions.push(p);
            if let Some(n) = mesh.normals.as_mut() {
                n.push(normal);
            }
            if let Some(u) = mesh.uvs.as_mut() {
                u.push(t);
            }
        }
    }
    mesh
}

/// The die texture: cell k is coloured by hue and shows k + 1 white dots.
pub fn die_texture() -> image::RgbaImage {
    let mut image = image::RgbaImage::new(COLUMNS * CELL, 4 * CELL);
    for (x, y, px) in image.enumerate_pixels_mut() {
        let face = (y / CELL) * COLUMNS + x / CELL;
        let hue = face as f32 / 20.0;
        let base = hue_to_rgb(hue) * 0.85;
        let (cx, cy) = ((x % CELL) as f32, (y % CELL) as f32);
        // Up to 20 dots on a 5 × 4 grid inside the triangle's middle.
        let dots = face + 1;
        let mut on_dot = false;
        for d in 0..dots {
            let (gx, gy) = (d % 5, d / 5);
            let centre = Vec2::new(32.0 + (gx as f32 - 2.0) * 6.0, 34.0 + gy as f32 * 6.0);
            on_dot |= Vec2::new(cx, cy).distance(centre) < 2.6;
        }
        let c = if on_dot { Vec3::ONE } else { base };
        *px = image::Rgba([(c.x * 255.0) as u8, (c.y * 255.0) as u8, (c.z * 255.0) as u8, 255]);
    }
    image
}

fn hue_to_rgb(h: f32) -> Vec3 {
    let f = |n: f32| {
        let k = (n + h * 6.0) % 6.0;
        1.0 - (k.min(4.0 - k).clamp(0.0, 1.0))
    };
    Vec3::new(f(5.0), f(3.0), f(1.0))
}

/// The scene.
pub struct Meshes {
    die: Arc<Model>,
    cubes: Vec<Entity>,
    floor: Arc<Model>,
    camera: FpsCamera,
    /// Always draw wireframe (F3, the engine's debug mode, does so too).
    pub wireframe: bool,
}

impl Meshes {
    /// Builds the die and the ring.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let die_texture = Arc::new(gfx.create_texture("die.texture", &die_texture(), TextureOptions::default())?);
        let die = Model::from_mesh(
            gfx,
            "die",
            &icosahedron(),
            &MaterialDesc { diffuse: Vec4::ONE, diffuse_map: Some(die_texture), shininess: 48.0, ..Default::default() },
        )?;
        let stone = gfx.load_texture(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/textures/stone.jpg"))?;
        let cube = Model::from_mesh(
            gfx,
            "cube",
            &MeshData::cube(1.0),
            &MaterialDesc { diffuse: Vec4::ONE, diffuse_map: Some(stone.clone()), specular: Vec3::splat(0.3), ..Default::default() },
        )?;
        // The floor: the same stone, tiled, with its normal map (data: not sRGB); Model makes
        // the tangents it needs.
        let bumps = gfx.load_texture_with(
            concat!(env!("CARGO_MANIFEST_DIR"), "/assets/textures/stone_normal.png"),
            TextureOptions { srgb: false, ..Default::default() },
        )?;
        let mut ground = plane(2, 2, Vec2::splat(24.0));
        for uv in ground.uvs.iter_mut().flatten() {
            *uv *= 8.0;
        }
        let floor = Model::from_mesh(
            gfx,
            "floor",
            &ground,
            &MaterialDesc {
                diffuse: Vec4::ONE,
                diffuse_map: Some(stone),
                normal_map: Some(bumps),
                specular: Vec3::splat(0.25),
                ..Default::default()
            },
        )?;
        let cubes = (0..12)
            .map(|i| {
                let a = i as f32 / 12.0 * std::f32::consts::TAU;
                let at = Transform::from_translation(Vec3::new(a.cos() * 4.0, 0.0, a.sin() * 4.0)).with_rotation(Quat::from_rotation_y(-a));
                Entity::new(cube.clone(), at)
            })
            .collect();
        let camera = FpsCamera { position: Vec3::new(0.0, 3.0, 10.0), pitch: -15.0, ..FpsCamera::default() };
        Ok(Meshes { die, cubes, floor, camera, wireframe: false })
    }
}

impl App for Meshes {
    fn tick(&mut self, ctx: &mut Context, _time: f64, dt: f64) {
        // Headless runs have no input, so this leaves the camera where it is.
        self.camera.update(ctx.input(), dt as f32);
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let t = frame.time() as f32;
        let camera = self.camera.camera();
        camera.apply(frame);
        if self.wireframe {
            frame.set_wireframe(true); // F3 (the engine's debug mode) turns it on too
        }
        frame.set_ambient(Vec3::splat(0.08));
        // Dusk: deep blue overhead, a warm band at the horizon, the floor's edge fading into it.
        frame.set_sky(Sky::gradient(Vec3::new(0.03, 0.05, 0.15), Vec3::new(0.45, 0.3, 0.32), Vec3::new(0.06, 0.05, 0.06)));
        let sun = Light::directional(Vec3::new(-0.4, -1.0, -0.3)).with_color(Vec3::new(1.0, 0.97, 0.9)).with_intensity(0.9);
        frame.add_shadowed_light(sun, ShadowSettings { distance: 30.0, cascades: 2, ..ShadowSettings::default() });
        let colors = [Vec3::new(1.0, 0.3, 0.2), Vec3::new(0.2, 1.0, 0.3), Vec3::new(0.3, 0.4, 1.0), Vec3::new(1.0, 0.9, 0.3)];
        for (i, color) in colors.into_iter().enumerate() {
            let a = i as f32 * std::f32::consts::FRAC_PI_2 + t * 0.5;
            let position = Vec3::new(a.cos() * 2.5, 1.5, a.sin() * 2.5);
            frame.add_light(Light::point(position).with_color(color).with_intensity(1.5));
        }
        let spin = Mat4::from_rotation_y(t * 0.6) * Mat4::from_rotation_x(t * 0.35) * Mat4::from_scale(Vec3::splat(1.5));
        self.die.draw(frame, Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * spin);
        self.floor.draw(frame, Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)));
        for (i, cube) in self.cubes.iter().enumerate() {
            let wobble = Mat4::from_rotation_y(t + i as f32);
            cube.model.draw(frame, cube.transform.matrix() * wobble);
        }
        Ok(())
    }
}

/// The window: the thesis' 800 × 600 with a hidden, captured cursor.
pub fn settings() -> Settings {
    Settings {
        title: "lucerna: meshes".into(),
        hide_cursor: true,
        clear_color: [0.05, 0.05, 0.08, 1.0],
        msaa: Msaa::X4,
        ..Default::default()
    }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Meshes::new)
}
