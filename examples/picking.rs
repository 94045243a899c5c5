//! Picking: `cargo run --release --example picking`. Click a cube to highlight it; the ray from
//! the cursor goes through the camera into the scene graph (bounds, then triangles), and the
//! hit point and normal show in the overlay. `--input SCRIPT` clicks headless.

use std::process::ExitCode;
use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::scene::PickHit;

/// A 5 × 5 grid of cubes under a fixed camera; the last one clicked is yellow.
pub struct Picking {
    graph: SceneGraph,
    cubes: Vec<NodeId>,
    camera: Camera,
    /// The last hit.
    pub hit: Option<PickHit>,
}

const GREY: Vec4 = Vec4::new(0.6, 0.65, 0.7, 1.0);
const YELLOW: Vec4 = Vec4::new(1.0, 0.85, 0.1, 1.0);

impl Picking {
    /// Builds the grid.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let cube: Arc<Model> = Model::from_mesh(gfx, "cube", &MeshData::cube(0.8), &MaterialDesc::default())?;
        let mut graph = SceneGraph::new();
        let mut cubes = Vec::new();
        for i in 0..25 {
            let at = Vec3::new((i % 5) as f32 - 2.0, 0.0, (i / 5) as f32 - 2.0) * 1.5;
            let id = graph.add(None, format!("cube {i}"), LocalTransform::Trs(Transform::from_translation(at)))?;
            graph.get_mut(id)?.model = Some((cube.clone(), GREY));
            cubes.push(id);
        }
        let camera = Camera::look_at(Vec3::new(0.0, 7.0, 8.0), Vec3::ZERO);
        Ok(Picking { graph, cubes, camera, hit: None })
    }
}

impl App for Picking {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.graph.update();
        if let (true, Some(cursor)) = (frame.input().button_pressed(MouseButton::Left), frame.input().cursor()) {
            self.hit = self.graph.pick(&self.camera.ray(cursor, frame.size()));
            for &id in &self.cubes {
                let tint = if self.hit.is_some_and(|h| h.node == id) { YELLOW } else { GREY };
                if let Some((_, t)) = self.graph.get_mut(id)?.model.as_mut() {
                    *t = tint;
                }
            }
        }
        self.camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.2));
        frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.3)));
        let view_projection = self.camera.view_projection(frame.aspect());
        self.graph.draw(frame, view_projection);
        match self.hit {
            Some(h) => frame.debug_text(format!("hit {} at {:.2} normal {:.2}", self.graph.get(h.node)?.name, h.point, h.normal)),
            None => frame.debug_text("click a cube"),
        }
        Ok(())
    }
}

/// The example's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: picking".into(), clear_color: [0.12, 0.13, 0.16, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    lucerna::run_main(settings(), Picking::new)
}
