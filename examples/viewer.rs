//! A model viewer: `cargo run --release --example viewer -- PATH.obj [--texture PATH.png] [--normals flat]`.
//! Loads any OBJ (materials and textures included), frames it with an orbit camera (drag to
//! rotate, wheel to zoom) and lights it. `--headless --out x.png` renders it to a file.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use lucerna::glam::{Mat4, Vec3};
use lucerna::prelude::*;
use lucerna::render::Light;
use lucerna::scene::{Model, ModelOptions, OrbitCamera};

/// The viewer: one model, an orbit camera, a key and a fill light.
pub struct Viewer {
    model: Arc<Model>,
    camera: OrbitCamera,
    framed: bool,
}

impl Viewer {
    /// Loads `path` with `options` (e.g. a diffuse map for materials that have none).
    pub fn new(gfx: &mut Gfx, path: &Path, options: &ModelOptions) -> lucerna::Result<Self> {
        let model = Model::load_with(gfx, path, options)?;
        Ok(Viewer { model, camera: OrbitCamera { yaw: 150.0, pitch: 20.0, ..Default::default() }, framed: false })
    }
}

impl App for Viewer {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if !self.framed {
            if let Some(bounds) = self.model.bounds {
                self.camera.frame(&bounds, frame.aspect());
            }
            self.framed = true;
        }
        let input = frame.input().clone();
        self.camera.update(&input);
        let camera = self.camera.camera();
        camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.25));
        // Key light from the upper left behind the viewer, a dimmer fill from the right.
        let view_dir = camera.forward;
        let right = view_dir.cross(Vec3::Y).normalize_or_zero();
        frame.add_light(Light::Directional {
            direction: (view_dir - right * 0.6 - Vec3::Y * 0.8).normalize(),
            color: Vec3::ONE,
            intensity: 0.9,
        });
        frame.add_light(Light::Directional { direction: (view_dir + right).normalize(), color: Vec3::new(0.8, 0.85, 1.0), intensity: 0.3 });
        self.model.draw(frame, Mat4::IDENTITY);
        Ok(())
    }
}

/// The viewer's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna viewer".into(), clear_color: [0.18, 0.19, 0.22, 1.0], msaa: Msaa::X4, ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    let program = lucerna::app::args::program_name();
    let result = (|| {
        let usage = format!("usage: {program} PATH.obj [--texture PATH.png] [--normals smooth|flat]");
        let args = lucerna::app::Args::parse_with(std::env::args().skip(1), &["texture", "normals"])?;
        if args.help {
            println!("{usage} {}", lucerna::app::args::USAGE);
            return Ok(());
        }
        let path = args.positional.first().map(PathBuf::from).ok_or_else(|| lucerna::Error::InvalidArgument(usage.clone()))?;
        let flat_normals = match args.extra("normals") {
            None | Some("smooth") => false,
            Some("flat") => true,
            Some(other) => return Err(lucerna::Error::InvalidArgument(format!("--normals {other:?}: smooth or flat; {usage}"))),
        };
        let options = ModelOptions { diffuse_map: args.extra("texture").map(PathBuf::from), flat_normals };
        let mut settings = settings();
        args.apply(&mut settings, &program);
        lucerna::run(settings, |gfx| Viewer::new(gfx, &path, &options))
    })();
    lucerna::app::report(&program, result)
}
