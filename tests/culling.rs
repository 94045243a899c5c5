//! Frustum culling in the scene graph: a grid of cubes seen through a narrow lens draws the
//! same picture with culling as without (exactly), while most cubes are never queued.

use std::sync::{Arc, Mutex};

use lucerna::prelude::*;
use lucerna::scene::{DrawStats, LocalTransform, SceneGraph};
use lucerna::testing::render_scene;

struct Grid {
    graph: SceneGraph,
    cull: bool,
    stats: Arc<Mutex<DrawStats>>,
}

const SIDE: i32 = 21;

impl Grid {
    fn new(gfx: &mut Gfx, cull: bool, stats: Arc<Mutex<DrawStats>>) -> lucerna::Result<Self> {
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        let mut graph = SceneGraph::new();
        let root = graph.add(None, "grid", LocalTransform::Trs(Transform::default()))?;
        for i in 0..SIDE * SIDE {
            let (x, z) = ((i % SIDE - SIDE / 2) as f32 * 3.0, (i / SIDE - SIDE / 2) as f32 * 3.0);
            let node =
                graph.add(Some(root), format!("cube {i}"), LocalTransform::Trs(Transform::from_translation(Vec3::new(x, 0.0, z))))?;
            graph.get_mut(node)?.model = Some((cube.clone(), Vec4::new(0.4 + 0.6 * (i % 2) as f32, 0.7, 0.9, 1.0)));
        }
        Ok(Grid { graph, cull, stats })
    }
}

impl App for Grid {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.graph.update();
        let camera = Camera { fov_y: 20f32.to_radians(), ..Camera::look_at(Vec3::new(0.0, 6.0, 14.0), Vec3::ZERO) };
        camera.apply(frame);
        frame.add_light(Light::directional(Vec3::new(-0.3, -1.0, -0.5)));
        let view_projection = camera.view_projection(frame.aspect());
        if self.cull {
            *self.stats.lock().unwrap() = self.graph.draw(frame, view_projection);
        } else {
            for id in self.graph.subtree(self.graph.roots()[0]).collect::<Vec<_>>() {
                let node = self.graph.get(id)?;
                if let Some((model, tint)) = &node.model {
                    model.draw_tinted(frame, node.world(), *tint);
                }
            }
        }
        Ok(())
    }
}

#[test]
fn culled_draws_leave_the_picture_unchanged() {
    let settings = Settings { width: 160, height: 120, ..Default::default() };
    let stats = Arc::new(Mutex::new(DrawStats::default()));
    let culled = render_scene(&settings, |gfx| Grid::new(gfx, true, stats.clone())).unwrap();
    let all = render_scene(&settings, |gfx| Grid::new(gfx, false, stats.clone())).unwrap();
    let s = *stats.lock().unwrap();
    eprintln!("culling: {s:?}");
    assert_eq!(s.drawn + s.culled, (SIDE * SIDE) as usize);
    assert!(s.culled > s.drawn * 3, "most cubes lie outside the 20° view: {s:?}");
    assert!(s.drawn >= 4, "{s:?}");
    assert_eq!(culled.validation.errors + all.validation.errors, 0);
    assert!(culled.image == all.image, "culling changed the picture");
    // The frame statistics carry the count, and the instances drawn say the same.
    assert_eq!((culled.last_stats.culled_draws, all.last_stats.culled_draws), (s.culled as u64, 0));
    assert_eq!((culled.last_stats.instances, all.last_stats.instances), (s.drawn as u64, (SIDE * SIDE) as u64));
}
