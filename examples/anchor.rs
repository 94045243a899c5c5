//! The benchmark's anchor scenes (`../shared/bench/scenes`, copied in `support/anchor.rs`)
//! written against lucerna's public API as a user would: a model per mesh, a material, tinted
//! entities, lights and a camera. The bench measures these very apps against the cheapest raw
//! renderer of the same scenes (`support/raw_anchor.rs`).
//!
//! `cargo run --release --example anchor -- --scene cubes-1k --frames 300` renders headless and
//! prints the frame rate; without `--headless` and with a display it opens a window.

#[allow(dead_code)]
#[path = "support/anchor.rs"]
pub mod anchor;

use lucerna::color::linear_to_srgb;
use lucerna::prelude::*;
use lucerna::render::Attenuation;

/// The scenes, by their command-line names.
pub const SCENES: [&str; 4] = ["cubes-1k", "cubes-10k", "terrain-256", "sphere-100k"];

/// A linear colour as the sRGB colour lucerna's API takes.
fn srgb(linear: Vec3) -> Vec3 {
    linear_to_srgb(linear)
}

/// One anchor scene: entities (each a model, a transform and a tint), camera, lights.
pub struct AnchorScene {
    entities: Vec<Entity>,
    camera: Camera,
    lights: Vec<Light>,
    ambient: Vec3,
}

impl AnchorScene {
    /// Builds scene `name` (one of [`SCENES`]).
    pub fn new(gfx: &mut Gfx, name: &str) -> lucerna::Result<Self> {
        let material = |diffuse: Vec3| MaterialDesc {
            diffuse: srgb(diffuse).extend(1.0),
            specular: srgb(Vec3::splat(anchor::SPECULAR)),
            shininess: anchor::SHININESS,
            ..Default::default()
        };
        let (entities, scene) = match name {
            "cubes-1k" | "cubes-10k" => {
                let (cubes, scene) = anchor::cube_grid(if name == "cubes-1k" { 1_000 } else { 10_000 });
                let cube = Model::from_mesh(gfx, "cube", &mesh(&anchor::cube()), &material(Vec3::ONE))?;
                let entities = cubes
                    .iter()
                    .map(|c| {
                        let at = Transform { translation: c.position, rotation: c.rotation, scale: Vec3::ONE };
                        Entity::new(cube.clone(), at).with_tint(srgb(c.color).extend(1.0))
                    })
                    .collect();
                (entities, scene)
            }
            "terrain-256" => {
                let (geometry, scene) = anchor::terrain(256);
                let model = Model::from_mesh(gfx, "terrain", &mesh(&geometry), &material(Vec3::ONE))?;
                (vec![Entity::new(model, Transform::default())], scene)
            }
            "sphere-100k" => {
                let (geometry, scene) = anchor::sphere(224);
                let model = Model::from_mesh(gfx, "sphere", &mesh(&geometry), &material(anchor::SPHERE_COLOR))?;
                (vec![Entity::new(model, Transform::default())], scene)
            }
            other => return Err(lucerna::Error::InvalidArgument(format!("unknown scene {other:?}; scenes: {}", SCENES.join(", ")))),
        };
        let l = scene.lights;
        let mut lights = vec![Light::directional(l.direction).with_color(srgb(l.direction_color))];
        for p in l.points {
            lights.push(Light::point(p.position).with_color(srgb(p.color)).with_attenuation(Attenuation::range(p.radius)));
        }
        let c = scene.camera;
        let camera = Camera { position: c.eye, forward: (c.target - c.eye).normalize(), fov_y: anchor::FOVY, near: c.near, far: c.far };
        let scene = AnchorScene { entities, camera, lights, ambient: srgb(Vec3::splat(l.ambient)) };
        // The pipelines are known now (the draws and the lights of every frame): build them
        // before the first frame, not in it.
        gfx.warm_up(|pass| scene.record(pass))?;
        Ok(scene)
    }

    /// A frame's draws: camera, ambient light, lights, every entity.
    fn record(&self, pass: &mut Pass<'_>) {
        self.camera.apply(pass);
        pass.set_ambient(self.ambient);
        for light in &self.lights {
            pass.add_light(*light);
        }
        for entity in &self.entities {
            entity.draw(pass);
        }
    }
}

/// The scene's geometry as lucerna mesh data (colours, when there are any, as sRGB).
fn mesh(g: &anchor::Geometry) -> MeshData {
    let colors = (!g.colors.is_empty()).then(|| g.colors.iter().map(|&c| srgb(c).extend(1.0)).collect());
    MeshData { positions: g.positions.clone(), normals: Some(g.normals.clone()), colors, indices: g.indices.clone(), ..Default::default() }
}

impl App for AnchorScene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.record(frame);
        Ok(())
    }
}

/// The window / target: the anchor size.
pub fn settings() -> Settings {
    Settings { title: "lucerna: anchor scene".into(), width: anchor::WIDTH, height: anchor::HEIGHT, ..Default::default() }
}

#[allow(dead_code)] // unused when the bench includes this file as a module
fn main() -> std::process::ExitCode {
    let cli = lucerna::app::Cli { usage: "--scene cubes-1k|cubes-10k|terrain-256|sphere-100k", options: &["scene"], positional: 0 };
    lucerna::run_main_with(settings(), cli, |args| {
        let scene = args.choice("scene", &SCENES)?.to_string();
        let started = std::time::Instant::now();
        Ok(move |gfx: &mut Gfx| {
            let app = AnchorScene::new(gfx, &scene)?;
            Ok(Reporting { app, scene, started, last: None, frames: 0 })
        })
    })
}

/// Prints the frame rate of the run every second and at the end.
struct Reporting {
    app: AnchorScene,
    scene: String,
    started: std::time::Instant,
    last: Option<std::time::Instant>,
    frames: u32,
}

impl App for Reporting {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.app.render(frame)?;
        // Frames after the first (its pipelines are built then) over the time since it.
        let now = std::time::Instant::now();
        match self.last {
            None => {
                println!("anchor: scene={} first_frame_recorded_ms={:.1}", self.scene, self.started.elapsed().as_secs_f64() * 1000.0);
                self.last = Some(now);
            }
            Some(since) => {
                self.frames += 1;
                if self.frames % 60 == 0 {
                    println!("anchor: scene={} fps={:.1}", self.scene, f64::from(self.frames) / since.elapsed().as_secs_f64());
                }
            }
        }
        Ok(())
    }
}
