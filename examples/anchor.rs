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
        AnchorScene::shaded(gfx, name, None)
    }

    /// Scene `name` with its materials shaded by metallic-roughness `pbr` instead of Phong
    /// (`None`: Phong, the anchor's definition): the bench's `pbr` figures.
    pub fn shaded(gfx: &mut Gfx, name: &str, pbr: Option<MetallicRoughness>) -> lucerna::Result<Self> {
        let material = |diffuse: Vec3| MaterialDesc {
            diffuse: srgb(diffuse).extend(1.0),
            specular: srgb(Vec3::splat(anchor::SPECULAR)),
            shininess: anchor::SHININESS,
            pbr,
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
        self.record_casting(pass, true);
    }

    /// [`AnchorScene::record`], the shadowed lights casting only when `cast` (the lights
    /// themselves are the same either way).
    fn record_casting(&self, pass: &mut Pass<'_>, cast: bool) {
        self.camera.apply(pass);
        pass.set_ambient(self.ambient);
        for &(light, settings) in &self.shadowed {
            match settings.filter(|_| cast) {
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

/// The `shadows` scene casting and not casting by turns of [`Alternating::TURN`] frames in
/// one run, each frame's time counted for its side: the machine's drift (lavapipe shares two
/// cores with all else on them) falls on both sides alike, where separate runs minutes apart
/// differ by a third.
pub struct Alternating {
    scene: AnchorScene,
    frame: u32,
    last: Option<std::time::Instant>,
    /// Seconds and frames counted, casting (0) and not (1).
    seconds: [f64; 2],
    frames: [u32; 2],
}

impl Alternating {
    /// Frames per turn; the first two of each are not counted (the frame in flight at the
    /// switch still belongs to the other side).
    pub const TURN: u32 = 10;

    /// The scene (`moving`: one cube turns, as in [`AnchorScene::with_shadows`]), its
    /// pipelines built for both sides.
    pub fn new(gfx: &mut Gfx, moving: bool) -> lucerna::Result<Self> {
        let scene = AnchorScene::with_shadows(gfx, true, moving)?;
        gfx.warm_up(|pass| scene.record_casting(pass, false))?;
        Ok(Alternating { scene, frame: 0, last: None, seconds: [0.0; 2], frames: [0; 2] })
    }

    /// Frames per second casting and not.
    pub fn fps(&self) -> [f64; 2] {
        [0, 1].map(|i| f64::from(self.frames[i]) / self.seconds[i].max(1e-9))
    }

    /// The share of the casting frame the shadows take: `1 − fps casting / fps not`.
    pub fn share(&self) -> f64 {
        let [on, off] = self.fps();
        1.0 - on / off
    }
}

impl App for Alternating {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let now = std::time::Instant::now();
        // The time since the last frame was the last frame's: it counts for that frame's side,
        // unless that frame began a turn or came in the first (which built what the warm-up
        // could not).
        if let Some(last) = self.last {
            let previous = self.frame - 1;
            if previous % Self::TURN >= 2 && previous >= Self::TURN {
                let side = ((previous / Self::TURN) % 2) as usize;
                self.seconds[side] += (now - last).as_secs_f64();
                self.frames[side] += 1;
            }
        }
        self.last = Some(now);
        let cast = (self.frame / Self::TURN) % 2 == 0;
        self.frame += 1;
        if let (true, Some(first)) = (self.scene.spinning, self.scene.entities.first_mut()) {
            first.transform.rotation *= Quat::from_rotation_y(0.01);
        }
        self.scene.record_casting(frame, cast);
        Ok(())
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
    let usage = "--scene cubes-1k|cubes-10k|terrain-256|sphere-100k|shadows|shadows-off|shadows-ab";
    let cli = lucerna::app::Cli { usage, options: &["scene"], positional: 0 };
    lucerna::run_main_with(settings(), cli, |args| {
        let choices = [&SCENES[..], &["shadows", "shadows-off", "shadows-ab"]].concat();
        let scene = args.choice("scene", &choices)?.to_string();
        let started = std::time::Instant::now();
        Ok(move |gfx: &mut Gfx| {
            let mut app: Box<dyn App> = if scene == "shadows-ab" {
                Box::new(AbReport(Alternating::new(gfx, false)?))
            } else {
                let app = match scene.as_str() {
                    "shadows" | "shadows-off" => AnchorScene::with_shadows(gfx, scene == "shadows", false)?,
                    name => AnchorScene::new(gfx, name)?,
                };
                Box::new(Reporting { app, scene, started, last: None, frames: 0 })
            };
            Ok(move |frame: &mut Frame<'_>| app.render(frame))
        })
    })
}

/// Prints the alternating run's figures every 200 frames.
struct AbReport(Alternating);

impl App for AbReport {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.0.render(frame)?;
        if self.0.frame % 200 == 0 {
            let [on, off] = self.0.fps();
            println!("anchor: scene=shadows-ab fps_casting={on:.1} fps_not={off:.1} shadow_share_of_frame={:.3}", self.0.share());
        }
        Ok(())
    }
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
