//! Picking on known geometry: hit points, normals and nodes worked out by hand (within 1e-5),
//! the nearest of two in line, hidden nodes skipped, a rotated cube's edge, a camera ray through
//! a pixel, and the picking example highlighting the cube a scripted click lands on.

#[allow(dead_code)]
#[path = "../examples/picking.rs"]
mod picking;

use std::sync::Arc;

use lucerna::input::InputScript;
use lucerna::prelude::*;
use lucerna::scene::Ray;
use lucerna::testing::{Tolerance, assert_scene, render_scene};

/// Runs `f` with a headless context (the picks need meshes on a device; nothing is drawn).
fn with_gfx(f: impl FnOnce(&mut Gfx) -> lucerna::Result<()>) {
    struct Nothing;
    impl App for Nothing {
        fn render(&mut self, _: &mut Frame<'_>) -> lucerna::Result<()> {
            Ok(())
        }
    }
    render_scene(&Settings { width: 8, height: 8, ..Default::default() }, |gfx| f(gfx).map(|_| Nothing)).unwrap();
}

fn cube_at(graph: &mut SceneGraph, cube: &Arc<Model>, name: &str, t: Transform) -> NodeId {
    let id = graph.add(None, name, LocalTransform::Trs(t)).unwrap();
    graph.get_mut(id).unwrap().model = Some((cube.clone(), Vec4::ONE));
    id
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn picks_find_the_nearest_triangle_with_its_point_and_normal() {
    with_gfx(|gfx| {
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        let mut g = SceneGraph::new();
        let left = cube_at(&mut g, &cube, "left", Transform::from_translation(Vec3::new(-2.0, 0.0, 0.0)));
        let right = cube_at(&mut g, &cube, "right", Transform::from_translation(Vec3::new(2.0, 0.0, 0.0)));
        let behind = cube_at(&mut g, &cube, "behind", Transform::from_translation(Vec3::new(2.0, 0.0, -3.0)));
        let turned = cube_at(
            &mut g,
            &cube,
            "turned",
            Transform::from_translation(Vec3::new(0.0, 5.0, 0.0)).with_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_4)),
        );
        g.update();
        // Straight down −Z onto the right cube's front face (z = 0.5), not the one behind it.
        let hit = g.pick(&Ray { origin: Vec3::new(2.25, 0.1, 10.0), direction: Vec3::NEG_Z }).expect("a hit");
        assert_eq!(hit.node, right);
        assert!(close(hit.point, Vec3::new(2.25, 0.1, 0.5)) && close(hit.normal, Vec3::Z) && (hit.distance - 9.5).abs() < 1e-5, "{hit:?}");
        assert!(hit.triangle.iter().all(|c| (c.z - 0.5).abs() < 1e-6), "the front face's triangle");
        // From behind, +Z: the far cube first, its back face (normal toward the ray: −Z).
        let hit = g.pick(&Ray { origin: Vec3::new(2.0, 0.0, -10.0), direction: Vec3::Z }).unwrap();
        assert_eq!(hit.node, behind);
        assert!(close(hit.point, Vec3::new(2.0, 0.0, -3.5)) && close(hit.normal, Vec3::NEG_Z));
        // Hidden nodes are not picked: the ray goes through to the next.
        g.set_visible(right, false)?;
        assert_eq!(g.pick(&Ray { origin: Vec3::new(2.25, 0.1, 10.0), direction: Vec3::NEG_Z }).map(|h| h.node), Some(behind));
        // A cube turned 45° about Y shows an edge at z = √2 / 2 toward +Z.
        let hit = g.pick(&Ray { origin: Vec3::new(0.0, 5.0, 10.0), direction: Vec3::NEG_Z }).unwrap();
        assert_eq!(hit.node, turned);
        assert!(close(hit.point, Vec3::new(0.0, 5.0, std::f32::consts::FRAC_1_SQRT_2)), "{}", hit.point);
        // Missing everything.
        assert!(g.pick(&Ray { origin: Vec3::new(0.0, -5.0, 10.0), direction: Vec3::NEG_Z }).is_none());
        // A camera ray through the pixel where the left cube's centre projects hits the left cube.
        let camera = Camera::look_at(Vec3::new(0.0, 2.0, 10.0), Vec3::ZERO);
        let clip = camera.view_projection(1.0).project_point3(Vec3::new(-2.0, 0.0, 0.5));
        let pixel = (f64::from((clip.x + 1.0) * 50.0), f64::from((1.0 - clip.y) * 50.0));
        assert_eq!(g.pick(&camera.ray(pixel, (100, 100))).map(|h| h.node), Some(left));
        Ok(())
    });
}

#[test]
fn the_picking_example_highlights_the_clicked_cube() {
    let settings = Settings { width: 160, height: 120, frames: 3, ..picking::settings() };
    // The middle of the view is the centre cube (the camera looks at the origin).
    let click = InputScript::new().at_frame(1).click(MouseButton::Left, 80.0, 60.0);
    let clicked =
        assert_scene("picking_clicked", &Settings { input: Some(click), ..settings.clone() }, picking::Picking::new, Tolerance::default());
    let plain = render_scene(&settings, picking::Picking::new).unwrap().image;
    let yellow = |img: &lucerna::image::RgbaImage| img.pixels().filter(|p| p[0] > 150 && p[1] > 120 && p[2] < 60).count();
    assert!(yellow(&clicked) > 50 && yellow(&plain) == 0, "{} yellow pixels after the click", yellow(&clicked));
}
