//! A model viewer: `cargo run --release --example viewer -- PATH.obj [--texture PATH.png] [--normals flat]`.
//! Loads any OBJ (materials and textures included), frames it with an orbit camera (drag to
//! rotate, wheel to zoom) and lights it. `--headless --out x.png` renders it to a file.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::scene::ModelOptions;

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
        frame.add_light(Light::directional((view_dir - right * 0.6 - Vec3::Y * 0.8).normalize()).with_intensity(0.9));
        frame.add_light(Light::directional((view_dir + right).normalize()).with_color(Vec3::new(0.8, 0.85, 1.0)).with_intensity(0.3));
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
    let usage = "PATH.obj [--texture PATH.png] [--normals smooth|flat]";
    let cli = lucerna::app::Cli { usage, options: &["texture", "normals"], positional: 1 };
    lucerna::run_main_with(settings(), cli, |args| {
        let path = args.positional.first().map(PathBuf::from).ok_or_else(|| lucerna::Error::InvalidArgument(format!("usage: {usage}")))?;
        let flat_normals = args.choice("normals", &["smooth", "flat"])? == "flat";
        let options = ModelOptions { diffuse_map: args.extra("texture").map(PathBuf::from), flat_normals };
        Ok(move |gfx: &mut Gfx| Viewer::new(gfx, &path, &options))
    })
}
