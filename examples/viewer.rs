//! A model viewer: `cargo run --release --example viewer -- PATH.obj|PATH.gltf|PATH.glb [--texture PATH.png] [--normals flat]
//! [--references anywhere]`.
//! Loads an OBJ (materials and textures included) or a glTF file (its default scene as a node
//! tree, playing its first animation), frames it with an orbit camera (drag to rotate, wheel to
//! zoom) and lights it (with the file's own lights when it has some). `N` shows the node tree.
//! `--headless --out x.png` renders it to a file. The files a model names must lie inside its
//! folder (`--references anywhere`, or a list of further folders, for models you trust).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use lucerna::asset::{GltfOptions, ReferencePolicy};
use lucerna::prelude::*;
use lucerna::render::{Environment, TextStyle};
use lucerna::scene::{GltfInstance, GltfScene, LocalTransform, ModelOptions, NodeId, SceneGraph};

/// The viewer: a scene graph holding the model, an orbit camera, a key and a fill light.
pub struct Viewer {
    graph: SceneGraph,
    gltf: Option<(Arc<GltfScene>, GltfInstance, Arc<Environment>)>,
    camera: OrbitCamera,
    framed: bool,
    show_tree: bool,
}

impl Viewer {
    /// Loads `path` (`.gltf` and `.glb` as glTF, anything else as OBJ with `options`).
    pub fn new(gfx: &mut Gfx, path: &Path, options: &ModelOptions) -> lucerna::Result<Self> {
        let mut graph = SceneGraph::new();
        let is_gltf =
            path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"));
        let gltf = if is_gltf {
            let scene = GltfScene::load_with(gfx, path, &GltfOptions { references: options.references.clone(), limits: options.limits })?;
            let instance = scene.instantiate(&mut graph, None, &path.display().to_string(), scene.data.default_scene)?;
            // Image-based light from a neutral studio: metals need something to reflect.
            Some((scene, instance, gfx.studio_environment()?))
        } else {
            let model = Model::load_with(gfx, path, options)?;
            let node = graph.add(None, path.display().to_string(), LocalTransform::Matrix(Mat4::IDENTITY))?;
            graph.get_mut(node)?.model = Some((model, Vec4::ONE));
            None
        };
        // glTF assets face +Z (the spec's front), so the camera starts on that side.
        let yaw = if gltf.is_some() { 30.0 } else { 150.0 };
        Ok(Viewer { graph, gltf, camera: OrbitCamera { yaw, pitch: 20.0, ..Default::default() }, framed: false, show_tree: false })
    }

    /// The node tree as indented lines (name, and what is attached).
    fn tree_lines(&self) -> Vec<String> {
        let mut lines = Vec::new();
        let mut stack: Vec<(NodeId, usize)> = self.graph.roots().iter().rev().map(|&r| (r, 0)).collect();
        while let Some((id, depth)) = stack.pop() {
            let Ok(node) = self.graph.get(id) else { continue };
            let mut what = Vec::new();
            if node.model.is_some() {
                what.push("mesh");
            }
            if node.light.is_some() {
                what.push("light");
            }
            if node.lens.is_some() {
                what.push("camera");
            }
            let name: String = node.name.chars().rev().take(40).collect::<Vec<_>>().into_iter().rev().collect();
            lines.push(format!(
                "{}{name}{}",
                "  ".repeat(depth),
                if what.is_empty() { String::new() } else { format!(" [{}]", what.join(", ")) }
            ));
            stack.extend(node.children().iter().rev().map(|&c| (c, depth + 1)));
        }
        lines
    }
}

impl App for Viewer {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if let Some((scene, instance, _)) = &self.gltf
            && let Some(animation) = scene.data.animations.first()
        {
            let duration = animation.duration().max(1e-3) as f64;
            instance.animate(&mut self.graph, animation, (frame.time() % duration) as f32)?;
        }
        self.graph.update();
        if let Some((scene, instance, _)) = &self.gltf {
            instance.skin(frame.gfx(), scene, &mut self.graph)?;
        }
        if !self.framed {
            if let Some(bounds) = self.graph.scene_bounds() {
                self.camera.frame(&bounds, frame.aspect());
            }
            self.framed = true;
        }
        let input = frame.input().clone();
        if input.key_pressed(Key::KeyN) {
            self.show_tree = !self.show_tree;
        }
        self.camera.update(&input);
        let camera = self.camera.camera();
        camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.25));
        if let Some((_, _, environment)) = &self.gltf {
            // The studio's light replaces the flat ambient; Khronos PBR Neutral is what Khronos
            // recommends for showing glTF base colours as authored.
            frame.set_ambient(Vec3::ZERO);
            frame.set_environment(environment, 1.0);
            frame.set_tonemap(Tonemap::Neutral, 1.0);
        }
        let lights = self.graph.lights();
        if lights.is_empty() {
            // Key light from the upper left behind the viewer, a dimmer fill from the right.
            let view_dir = camera.forward;
            let right = view_dir.cross(Vec3::Y).normalize_or_zero();
            frame.add_light(Light::directional((view_dir - right * 0.6 - Vec3::Y * 0.8).normalize()).with_intensity(0.9));
            frame.add_light(Light::directional((view_dir + right).normalize()).with_color(Vec3::new(0.8, 0.85, 1.0)).with_intensity(0.3));
        }
        for light in lights {
            frame.add_light(light);
        }
        let view_projection = camera.view_projection(frame.aspect());
        self.graph.draw(frame, view_projection);
        if self.show_tree {
            let style = TextStyle { background: Some(Vec4::new(0.0, 0.0, 0.0, 0.6)), ..Default::default() };
            frame.draw_text(&self.tree_lines().join("\n"), 8.0, 8.0, &style);
        }
        Ok(())
    }
}

/// The viewer's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna viewer".into(), clear_color: [0.18, 0.19, 0.22, 1.0], msaa: Msaa::X4, ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    let usage = "PATH.obj|PATH.gltf|PATH.glb [--texture PATH.png] [--normals smooth|flat] [--references confined|anywhere|DIR[:DIR..]]";
    let cli = lucerna::app::Cli { usage, options: &["texture", "normals", "references"], positional: 1 };
    lucerna::run_main_with(settings(), cli, |args| {
        let path = args.positional.first().map(PathBuf::from).ok_or_else(|| lucerna::Error::InvalidArgument(format!("usage: {usage}")))?;
        let flat_normals = args.choice("normals", &["smooth", "flat"])? == "flat";
        // Files a model names stay in its folder unless the user trusts it to reach further.
        let references = match args.extra("references") {
            None | Some("confined") => ReferencePolicy::Confined,
            Some("anywhere") => ReferencePolicy::Anywhere,
            Some(folders) => ReferencePolicy::Within(std::env::split_paths(folders).collect()),
        };
        let options =
            ModelOptions { diffuse_map: args.extra("texture").map(PathBuf::from), flat_normals, references, ..Default::default() };
        Ok(move |gfx: &mut Gfx| Viewer::new(gfx, &path, &options))
    })
}
