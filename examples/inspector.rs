//! The scene inspector: `cargo run --release --features ui --example inspector`. A small scene
//! graph (a floor, a turntable of cubes and spheres, a sun and a coloured point light) with the
//! inspector open: click a node to select it, then drag its position, rotation and scale, change
//! its tint, or its light's colour and intensity and whether it casts shadows. F2 closes and
//! opens the inspector, F3 is debug mode; drag outside the inspector to orbit the camera, wheel
//! to zoom.

use std::process::ExitCode;

use lucerna::prelude::*;
use lucerna::procedural::shapes;
use lucerna::scene::{LocalTransform, NodeId, SceneGraph, Transform};

/// The scene graph, the turntable node it spins, and the camera.
pub struct Inspector {
    graph: SceneGraph,
    turntable: NodeId,
    camera: OrbitCamera,
    /// The inspector is opened on the first frame.
    open_on_start: bool,
}

impl Inspector {
    /// Builds the scene: 13 nodes under three roots.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let mut graph = SceneGraph::new();
        let trs =
            |translation: Vec3, scale: f32| LocalTransform::Trs(Transform { translation, scale: Vec3::splat(scale), ..Default::default() });
        let floor_material = MaterialDesc { diffuse: Vec4::new(0.45, 0.47, 0.5, 1.0), ..Default::default() };
        let floor = Model::from_mesh(gfx, "floor", &shapes::plane(1, 1, Vec2::splat(8.0)), &floor_material)?;
        let node = graph.add(None, "floor", trs(Vec3::ZERO, 1.0))?;
        graph.get_mut(node)?.model = Some((floor, Vec4::ONE));

        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        let sphere = Model::from_mesh(gfx, "sphere", &shapes::cube_sphere(12, 0.5), &MaterialDesc::default())?;
        let turntable = graph.add(None, "turntable", trs(Vec3::new(0.0, 0.5, 0.0), 1.0))?;
        let colours = [[0.9, 0.3, 0.25], [0.95, 0.75, 0.2], [0.3, 0.75, 0.35], [0.25, 0.5, 0.9], [0.65, 0.35, 0.85], [0.9, 0.9, 0.9]];
        for (i, [r, g, b]) in colours.into_iter().enumerate() {
            let angle = i as f32 / colours.len() as f32 * std::f32::consts::TAU;
            let at = Vec3::new(angle.cos() * 2.2, 0.0, angle.sin() * 2.2);
            let (name, model) = if i % 2 == 0 { (format!("cube {i}"), cube.clone()) } else { (format!("sphere {i}"), sphere.clone()) };
            let node = graph.add(Some(turntable), name, trs(at, 0.8))?;
            graph.get_mut(node)?.model = Some((model, Vec4::new(r, g, b, 1.0)));
        }
        let centre = graph.add(Some(turntable), "centre", trs(Vec3::new(0.0, 0.25, 0.0), 1.5))?;
        graph.get_mut(centre)?.model = Some((cube, Vec4::new(0.8, 0.8, 0.85, 1.0)));

        let lights = graph.add(None, "lights", trs(Vec3::ZERO, 1.0))?;
        let sun = graph.add(Some(lights), "sun", trs(Vec3::ZERO, 1.0))?;
        graph.get_mut(sun)?.light = Some(Light::directional(Vec3::new(-0.4, -1.0, -0.5)));
        let lamp = graph.add(Some(lights), "lamp", trs(Vec3::ZERO, 1.0))?;
        graph.get_mut(lamp)?.light = Some(Light::point(Vec3::new(0.0, 2.5, 2.5)).with_color(Vec3::new(1.0, 0.55, 0.3)));
        let camera = OrbitCamera { target: Vec3::new(1.2, 0.4, -0.8), distance: 10.0, yaw: 25.0, pitch: 30.0, ..Default::default() };
        Ok(Inspector { graph, turntable, camera, open_on_start: true })
    }
}

impl App for Inspector {
    fn tick(&mut self, _ctx: &mut Context, time: f64, _dt: f64) {
        let turn = Quat::from_rotation_y(time as f32 * 0.3);
        let _ = self
            .graph
            .set_transform(self.turntable, Transform { translation: Vec3::new(0.0, 0.5, 0.0), rotation: turn, ..Default::default() });
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if std::mem::take(&mut self.open_on_start) {
            frame.ctx().set_inspector_open(true);
        }
        // Drags and wheel turns over the inspector are the inspector's (the UI takes them).
        self.camera.update(frame.input());
        let camera = self.camera.camera();
        camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.12));
        self.graph.update();
        // With shadows where the inspector's "casts shadows" box is ticked.
        self.graph.add_lights(frame);
        let (w, h) = frame.size();
        self.graph.draw(frame, camera.view_projection(w as f32 / h.max(1) as f32));
        frame.inspector(Some(&mut self.graph));
        Ok(())
    }
}

/// The example's window, inspector open.
pub fn settings() -> Settings {
    Settings { title: "lucerna: inspector".into(), clear_color: [0.08, 0.09, 0.12, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    lucerna::run_main(settings(), Inspector::new)
}
