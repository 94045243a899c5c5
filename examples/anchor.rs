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
use lucerna::render::{Attenuation, ShadowSettings};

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
    /// Lights added with shadows (the `shadows` bench scene), or without when `None`.
    shadowed: Vec<(Light, Option<ShadowSettings>)>,
    ambient: Vec3,
    /// One cube turns a little every frame (`shadows` with `moving`): no frame's shadow maps
    /// are the last frame's, so they are drawn every frame.
    spinning: bool,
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
        let scene = AnchorScene { entities, camera, lights, shadowed: Vec::new(), ambient: srgb(Vec3::splat(l.ambient)), spinning: false };
        // The pipelines are known now (the draws and the lights of every frame): build them
        // before the first frame, not in it.
        gfx.warm_up(|pass| scene.record(pass))?;
        Ok(scene)
    }

    /// The `shadows` bench scene: `cubes-1k` whose sun casts cascaded shadows (2048² maps,
    /// reaching past the whole wall), with a spot light on the wall's middle casting one
    /// (1024²) — or, with `cast` false, the same lights casting none. With `moving`, one cube
    /// turns every frame, so the maps are drawn anew every frame (still, they are drawn once).
    pub fn with_shadows(gfx: &mut Gfx, cast: bool, moving: bool) -> lucerna::Result<Self> {
        let mut scene = AnchorScene::new(gfx, "cubes-1k")?;
        scene.spinning = moving;
        let sun = scene.lights.remove(0);
        let spot = Light::spot(Vec3::new(0.0, 4.0, 25.0), Vec3::new(0.0, -0.15, -1.0))
            .with_cone(0.3, 0.4)
            .with_color(Vec3::new(1.0, 0.9, 0.7))
            .with_attenuation(Attenuation::range(60.0));
        let settings =
            |resolution| cast.then_some(ShadowSettings { distance: 90.0, ..ShadowSettings::default().with_resolution(resolution) });
        scene.shadowed = vec![(sun, settings(2048)), (spot, settings(1024))];
        gfx.warm_up(|pass| scene.record(pass))?;
        Ok(scene)
    }

    /// A frame's draws: camera, ambient light, lights, every entity.
    fn record(&self, pass: &mut Pass<'_>) {
        self.camera.apply(pass);
        pass.set_ambient(self.ambient);
        for &(light, settings) in &self.shadowed {
            match settings {
                Some(settings) => pass.add_shadowed_light(light, settings),
                None => pass.add_light(light),
            }
        }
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
        if let (true, Some(first)) = (self.spinning, self.entities.first_mut()) {
            first.transform.rotation *= Quat::from_rotation_y(0.01);
        }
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
    let usage = "--scene cubes-1k|cubes-10k|terrain-256|sphere-100k|shadows|shadows-off";
    let cli = lucerna::app::Cli { usage, options: &["scene"], positional: 0 };
    lucerna::run_main_with(settings(), cli, |args| {
        let choices = [&SCENES[..], &["shadows", "shadows-off"]].concat();
        let scene = args.choice("scene", &choices)?.to_string();
        let started = std::time::Instant::now();
        Ok(move |gfx: &mut Gfx| {
            let app = match scene.as_str() {
                "shadows" | "shadows-off" => AnchorScene::with_shadows(gfx, scene == "shadows", false)?,
                name => AnchorScene::new(gfx, name)?,
            };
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
