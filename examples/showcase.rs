//! The showcase (`make demo`; `cargo run --release --features ui,physics --example showcase`):
//! an island of fractal terrain coloured by height (blended bands) in a sea, fading into the sky with
//! distance, lit by the sky's image-based light and a sun and a spot light that cast shadows.
//! On it Spot the cow stands in a physically based material, beside a pile of normal-mapped
//! stone crates that fell there under rapier's physics, among 3,000 instanced rocks and bushes.
//!
//! In a window the inspector is open (F2 closes it; `--inspector off`), the camera orbits on
//! its own and with a drag; `--headless` writes `showcase.png` (the inspector only with
//! `--inspector on`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use lucerna::asset::{ObjOptions, load_obj};
use lucerna::physics::{Body, BodyDesc, Physics, Shape};
use lucerna::prelude::*;
use lucerna::procedural::{Palette, TerrainDesc, shapes, terrain, thesis_heights};
use lucerna::render::Environment;

#[path = "support/hash.rs"]
mod hash;
use hash::hash01;

/// Crates in the pile.
pub const CRATES: usize = 30;
/// Rocks and bushes scattered over the island (two instanced draws).
pub const SCATTERED: usize = 3000;
/// Half the edge of a crate.
const CRATE_HALF: f32 = 0.3;
/// The island's size (X and Z).
const ISLAND: f32 = 40.0;

/// The sky, also the colour the distance fades into.
fn sky() -> Sky {
    Sky::gradient(Vec3::new(0.22, 0.42, 0.78), Vec3::new(0.72, 0.82, 0.92), Vec3::new(0.36, 0.34, 0.3))
}

/// The island's height at (x, z): fractal hills falling off to the sea at the rim.
fn island_height() -> impl Fn(f32, f32) -> f32 + Sync {
    let hills = thesis_heights(7, 7.0, 2.2);
    move |x, z| {
        let r = (x * x + z * z).sqrt() / (ISLAND * 0.5);
        hills(x, z) + 1.2 - 4.0 * r * r
    }
}

/// The showcase scene: a scene graph (island, cow, crates, lights) the inspector shows, the
/// physics world the crates live in, and the scattered instances.
pub struct Showcase {
    graph: SceneGraph,
    physics: Physics,
    rocks: Arc<Model>,
    bushes: Arc<Model>,
    /// (is a bush, transform, sRGB tint).
    scattered: Vec<(bool, Mat4, Vec4)>,
    environment: Arc<Environment>,
    crates: Vec<Body>,
    camera: OrbitCamera,
    /// Where the camera orbits around.
    centre: Vec3,
    /// Opens the inspector on the first frame (`--inspector`; default: in a window).
    inspector: Option<bool>,
    title_updated: f64,
}

fn asset(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(rel)
}

impl Showcase {
    /// The scene, with the inspector open in a window and closed headless.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        Showcase::with_inspector(gfx, None)
    }

    /// The scene; `inspector` opens (`Some(true)`) or keeps closed the inspector in any run.
    pub fn with_inspector(gfx: &mut Gfx, inspector: Option<bool>) -> lucerna::Result<Self> {
        let mut graph = SceneGraph::new();
        let mut physics = Physics::new();
        let at = |translation: Vec3, rotation: Quat, scale: f32| {
            LocalTransform::Trs(Transform { translation, rotation, scale: Vec3::splat(scale) })
        };

        // The island: one mesh drawn, and its heightfield for the crates to land on.
        let desc = TerrainDesc { columns: 128, rows: 128, size: Vec2::splat(ISLAND), palette: Palette::Blended };
        let height = island_height();
        let mesh = terrain(&desc, &height);
        physics.add(&BodyDesc::fixed(Shape::terrain(&desc, &mesh)?).named("island"))?;
        // Phong for the ground and the scattered rocks: on lavapipe image-based light is the
        // costliest part of a fragment, and they fill most of the frame (the cow and the crates,
        // physically based, take the environment's light).
        let ground = MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::splat(0.04), shininess: 8.0, ..Default::default() };
        let island = graph.add(None, "island", at(Vec3::ZERO, Quat::IDENTITY, 1.0))?;
        graph.get_mut(island)?.model = Some((Model::from_mesh(gfx, "island", &mesh, &ground)?, Vec4::ONE));

        let (low, high) = mesh.positions.iter().fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.y), b.max(p.y)));
        // The sea: one wide plane at the palette's water line, out to the fog.
        let sea_level = low + 0.17 * (high - low);
        let water =
            MaterialDesc { diffuse: Vec4::new(0.12, 0.3, 0.55, 1.0), specular: Vec3::splat(0.5), shininess: 64.0, ..Default::default() };
        let sea = graph.add(None, "sea", at(Vec3::Y * sea_level, Quat::IDENTITY, 1.0))?;
        graph.get_mut(sea)?.model = Some((Model::from_mesh(gfx, "sea", &shapes::plane(1, 1, Vec2::splat(400.0)), &water)?, Vec4::ONE));

        // Where the palette is grass (normalised height 0.3..0.45) and the ground nearly flat.
        let meadow = |near: Vec2, away: Vec2| {
            let grass = |x: f32, z: f32| (0.3..0.45).contains(&((height(x, z) - low) / (high - low)));
            let flat =
                |x: f32, z: f32| (height(x + 0.5, z) - height(x - 0.5, z)).abs() + (height(x, z + 0.5) - height(x, z - 0.5)).abs() < 0.35;
            (0..4000)
                .map(|k| {
                    let (r, a) = (k as f32 * 0.004, k as f32 * 2.39996);
                    near + Vec2::new(a.cos(), a.sin()) * r
                })
                .find(|p| grass(p.x, p.y) && flat(p.x, p.y) && p.distance(away) > 2.6)
                .unwrap_or(near)
        };

        // Spot the cow, in a physically based material (her texture as base colour).
        let spot_at = meadow(Vec2::new(0.0, 3.0), Vec2::splat(1e6));
        let centre = Vec3::new(spot_at.x, height(spot_at.x, spot_at.y), spot_at.y);
        let cow = load_obj(asset("models/spot/spot_triangulated.obj"), &ObjOptions::default())?;
        let skin = MaterialDesc {
            diffuse_map: Some(gfx.load_texture(asset("models/spot/spot_texture.png"))?),
            pbr: Some(MetallicRoughness::new(0.0, 0.45)),
            ..Default::default()
        };
        let spot = Model::from_mesh(gfx, "spot", &cow.meshes[0].data, &skin)?;
        let lift = spot.bounds.map_or(0.0, |b| -b.min.y) * 1.6;
        let hero = graph.add(None, "spot", at(centre + Vec3::Y * lift, Quat::from_rotation_y(2.4), 1.6))?;
        graph.get_mut(hero)?.model = Some((spot, Vec4::ONE));

        // Normal-mapped stone crates, dropped in a heap beside her and left to settle.
        let stone = MaterialDesc {
            diffuse_map: Some(gfx.load_texture(asset("textures/stone.jpg"))?),
            normal_map: Some(
                gfx.load_texture_with(asset("textures/stone_normal.png"), TextureOptions { srgb: false, ..Default::default() })?,
            ),
            pbr: Some(MetallicRoughness::new(0.0, 0.7)),
            ..Default::default()
        };
        let crate_model = Model::from_mesh(gfx, "crate", &MeshData::cube(CRATE_HALF * 2.0), &stone)?;
        let heap_at = meadow(spot_at + Vec2::new(-2.8, 0.6), spot_at);
        let heap = Vec3::new(heap_at.x, 0.0, heap_at.y);
        let pile = graph.add(None, "crates", at(Vec3::ZERO, Quat::IDENTITY, 1.0))?;
        let mut bodies: Vec<Body> = Vec::new();
        // A pyramid of 4 × 4, 3 × 3, 2 × 2 and 1, a little apart and askew: it settles on the
        // slope, and the loose ones slide.
        let layers = [4usize, 3, 2, 1];
        let slots = layers.iter().enumerate().flat_map(|(level, &n)| (0..n * n).map(move |k| (level, n, k % n, k / n)));
        for (i, (level, n, col, row)) in slots.enumerate() {
            let spacing = CRATE_HALF * 2.05;
            let offset = |k: usize| (k as f32 - (n - 1) as f32 * 0.5) * spacing;
            let base = height(heap.x, heap.z) + 0.5;
            let start = heap + Vec3::new(offset(col), base + CRATE_HALF + level as f32 * spacing * 1.02, offset(row));
            let turn =
                Quat::from_euler(EulerRot::YXZ, (hash01(i, 3) - 0.5) * 0.3, (hash01(i, 4) - 0.5) * 0.05, (hash01(i, 5) - 0.5) * 0.05);
            let node = graph.add(Some(pile), format!("crate {i}"), at(start, turn, 1.0))?;
            graph.get_mut(node)?.model = Some((crate_model.clone(), Vec4::ONE));
            // Rough stone: friction 0.9, so the heap holds on the slope.
            let body = BodyDesc { friction: 0.9, ..BodyDesc::dynamic(Shape::Cuboid(Vec3::splat(CRATE_HALF))) };
            let body = body.at(start).rotated(turn).bound_to(node);
            bodies.push(physics.add(&body.named(format!("crate {i}")))?);
        }
        // Six seconds of physics before the first frame, then to sleep: the heap is at rest
        // when shown (not jittering on its contacts), so its shadows stay drawn.
        for _ in 0..600 {
            physics.step(0.01);
        }
        for &body in &bodies {
            physics.sleep(body);
        }
        physics.sync(&mut graph);

        // Rocks and bushes on the land (above the beach), two instanced draws.
        // Low-poly on purpose: they are a few pixels each, and llvmpipe shades whole 4×4 blocks
        // per triangle, so triangles, not pixels, are their cost.
        let matte = MaterialDesc { specular: Vec3::splat(0.05), shininess: 8.0, ..Default::default() };
        let rocks = Model::from_mesh(gfx, "rock", &shapes::cube_sphere(1, 1.0), &matte)?;
        let bushes = Model::from_mesh(gfx, "bush", &shapes::cube_sphere(2, 1.0), &matte)?;
        let mut scattered = Vec::with_capacity(SCATTERED);
        let mut i = 0;
        while scattered.len() < SCATTERED && i < SCATTERED * 8 {
            let (x, z) = ((hash01(i, 10) - 0.5) * ISLAND * 0.9, (hash01(i, 11) - 0.5) * ISLAND * 0.9);
            let y = height(x, z);
            let t = (y - low) / (high - low);
            let near_heap = Vec2::new(x - heap.x, z - heap.z).length() < 2.0 || Vec2::new(x - centre.x, z - centre.z).length() < 1.8;
            if (0.27..0.78).contains(&t) && !near_heap {
                // Bushes on the grass, rocks on grass and scree.
                let bush = t < 0.53 && hash01(i, 12) < 0.6;
                let size = if bush { 0.1 + 0.14 * hash01(i, 13) } else { 0.05 + 0.1 * hash01(i, 13) };
                let squash = Vec3::new(size * (0.8 + 0.5 * hash01(i, 14)), size * if bush { 0.9 } else { 0.55 }, size);
                let transform = Mat4::from_scale_rotation_translation(
                    squash,
                    Quat::from_rotation_y(hash01(i, 15) * 6.3),
                    Vec3::new(x, y + squash.y * 0.4, z),
                );
                let shade = hash01(i, 16);
                let tint = if bush {
                    Vec4::new(0.25 + 0.15 * shade, 0.45 + 0.2 * shade, 0.18, 1.0)
                } else {
                    Vec4::new(0.5 + 0.2 * shade, 0.47 + 0.18 * shade, 0.42 + 0.15 * shade, 1.0)
                };
                scattered.push((bush, transform, tint));
            }
            i += 1;
        }

        // The lights: the sun and a spot on the cow, both casting shadows, as graph nodes the
        // inspector edits (shadows too); image-based light from the sky itself.
        let lights = graph.add(None, "lights", at(Vec3::ZERO, Quat::IDENTITY, 1.0))?;
        let sun = graph.add(Some(lights), "sun", at(Vec3::ZERO, Quat::IDENTITY, 1.0))?;
        let sun = graph.get_mut(sun)?;
        sun.light = Some(Light::directional(Vec3::new(-0.45, -0.75, -0.5)).with_color(Vec3::new(1.0, 0.94, 0.85)).with_intensity(2.2));
        // The sun's one shadow map covers the island and what stands on it: it does not follow
        // the orbiting camera, so it is drawn once (as is the still spot light's). Both take the
        // nearest texel's comparison: their texels are about a pixel wide at 800×600, so edges
        // look as filtered ones do, and a lookup costs one texel read instead of four.
        let half = ISLAND * 0.5;
        let region = Bounds { min: Vec3::new(-half, low - 0.5, -half), max: Vec3::new(half, high + 2.0, half) };
        (sun.casts_shadows, sun.shadow) = (
            true,
            ShadowSettings { resolution: Some(2048), region: Some(region), filter: ShadowFilter::Nearest, ..ShadowSettings::default() },
        );
        let spot_light = graph.add(Some(lights), "spot light", at(Vec3::ZERO, Quat::IDENTITY, 1.0))?;
        let spot_light = graph.get_mut(spot_light)?;
        let lamp = centre + Vec3::new(2.5, 5.0, 3.0);
        spot_light.light = Some(Light::spot(lamp, (centre - lamp).normalize()).with_color(Vec3::new(1.0, 0.75, 0.5)).with_intensity(6.0));
        (spot_light.casts_shadows, spot_light.shadow) =
            (true, ShadowSettings { resolution: Some(1024), filter: ShadowFilter::Nearest, ..ShadowSettings::default() });
        let environment = Arc::new(sky_environment(gfx, &sky())?);
        let camera =
            OrbitCamera { target: centre + Vec3::new(-1.2, 0.5, 0.0), distance: 17.0, yaw: 35.0, pitch: 27.0, ..Default::default() };
        Ok(Showcase {
            graph,
            physics,
            rocks,
            bushes,
            scattered,
            environment,
            crates: bodies,
            camera,
            centre,
            inspector,
            title_updated: 0.0,
        })
    }

    /// The physics world (its crates should be at rest).
    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// The crates' bodies.
    pub fn crates(&self) -> &[Body] {
        &self.crates
    }

    /// Where the camera orbits.
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// The scene graph.
    pub fn graph(&self) -> &SceneGraph {
        &self.graph
    }
}

/// Image-based light from a sky: its six faces evaluated per texel, prefiltered.
fn sky_environment(gfx: &Gfx, sky: &Sky) -> lucerna::Result<Environment> {
    let size = 32u32;
    // Face order +X, −X, +Y, −Y, +Z, −Z; (forward, right, down) of each face's image.
    let frames = [
        (Vec3::X, Vec3::NEG_Z, Vec3::NEG_Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::NEG_Y),
        (Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::Z, Vec3::X, Vec3::NEG_Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::NEG_Y),
    ];
    let faces = frames.map(|(forward, right, down)| {
        image::RgbaImage::from_fn(size, size, |x, y| {
            let u = (x as f32 + 0.5) / size as f32 * 2.0 - 1.0;
            let v = (y as f32 + 0.5) / size as f32 * 2.0 - 1.0;
            let c = sky.color_towards((forward + right * u + down * v).normalize()).unwrap_or(Vec3::splat(0.5));
            let [r, g, b] = c.to_array().map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
            image::Rgba([r, g, b, 255])
        })
    });
    gfx.create_environment("sky", &faces, 32)
}

impl App for Showcase {
    fn tick(&mut self, _ctx: &mut Context, _time: f64, dt: f64) {
        self.physics.step(dt);
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if frame.ctx().frame_index() == 0 {
            let open = self.inspector.unwrap_or(!frame.ctx().is_headless());
            frame.ctx().set_inspector_open(open);
        }
        // A slow orbit on the clock; drags (outside the inspector) turn it further.
        self.camera.update(frame.input());
        let orbit = OrbitCamera { yaw: self.camera.yaw + frame.time() as f32 * 4.0, ..self.camera };
        let camera = orbit.camera();
        camera.apply(frame);
        let sky = sky();
        if let Some(horizon) = sky.color_towards(Vec3::X) {
            frame.set_fog(Fog::linear(horizon, 18.0, 60.0));
        }
        frame.set_sky(sky);
        frame.set_environment(&self.environment, 1.0);
        frame.set_ambient(Vec3::ZERO);
        self.physics.sync(&mut self.graph);
        self.graph.update();
        self.graph.add_lights(frame);
        let (w, h) = frame.size();
        self.graph.draw(frame, camera.view_projection(w as f32 / h.max(1) as f32));
        for (bush, transform, tint) in &self.scattered {
            let model = if *bush { &self.bushes } else { &self.rocks };
            model.draw_tinted(frame, *transform, *tint);
        }
        frame.inspector(Some(&mut self.graph));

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
    Settings { title: "lucerna showcase".into(), clear_color: [0.45, 0.62, 0.85, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    let cli = lucerna::app::Cli { usage: "[--inspector on|off]", options: &["inspector"], positional: 0 };
    lucerna::run_main_with(settings(), cli, |args| {
        let inspector = match args.extra("inspector") {
            Some(_) => Some(args.choice("inspector", &["on", "off"])? == "on"),
            None => None,
        };
        Ok(move |gfx: &mut Gfx| Showcase::with_inspector(gfx, inspector))
    })
}
