//! Rigid-body physics (feature `physics`): the example is deterministic (two headless runs give
//! byte-identical frames at frame 300), a box dropped on a flat heightfield rests where it
//! should, colliders match the meshes they come from, ray casts pick bodies, bound nodes follow
//! their bodies, and bad shapes and materials are errors that name them.

#[allow(dead_code)]
#[path = "../examples/physics.rs"]
mod physics_example;

use lucerna::physics::{BodyDesc, BodyKind, Physics, Shape};
use lucerna::prelude::*;
use lucerna::procedural::{TerrainDesc, shapes, terrain, thesis_heights};
use lucerna::scene::{LocalTransform, Ray, SceneGraph, Transform};
use lucerna::testing::render_scene;

fn close(a: Vec3, b: Vec3, tolerance: f32) -> bool {
    (a - b).abs().max_element() <= tolerance
}

#[test]
fn two_runs_of_the_example_are_byte_identical_at_frame_300() {
    let settings = Settings { width: 160, height: 120, frames: 300, ..physics_example::settings() };
    let first = render_scene(&settings, physics_example::PhysicsDemo::new).unwrap_or_else(|e| panic!("{e}"));
    let second = render_scene(&settings, physics_example::PhysicsDemo::new).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((first.validation.errors, first.validation.warnings), (0, 0));
    assert!(first.image.as_raw() == second.image.as_raw(), "frame 300 differs between two runs");
    // Every body is drawn (the terrain is the one more instance).
    assert_eq!(first.last_stats.instances, 1 + physics_example::BODIES as u64, "{:?}", first.last_stats);
}

#[test]
fn a_box_dropped_on_a_flat_heightfield_comes_to_rest_on_it() {
    let mut physics = Physics::new();
    let flat = Shape::HeightField { heights: vec![0.0; 11 * 11], rows: 11, columns: 11, size: Vec2::splat(20.0) };
    physics.add(&BodyDesc::fixed(flat)).unwrap_or_else(|e| panic!("{e}"));
    let size = 1.0;
    let crate_ = physics.add(&BodyDesc::dynamic(Shape::Cuboid(Vec3::splat(size / 2.0))).at(Vec3::new(0.3, 3.0, -0.7))).unwrap();
    for _ in 0..400 {
        physics.step(0.01);
    }
    let t = physics.transform(crate_).expect("the body exists");
    assert!((t.translation.y - size / 2.0).abs() <= 0.01 * size, "rests at y = {} (expected {} ± 1%)", t.translation.y, size / 2.0);
    // Landing flat, it may skid a little (contacts settle over a few steps): 5% of its size.
    assert!(close(t.translation * Vec3::new(1.0, 0.0, 1.0), Vec3::new(0.3, 0.0, -0.7), 0.05 * size), "fell straight down: {t:?}");
    assert!(physics.velocity(crate_).unwrap_or(Vec3::ONE).length() < 1e-2);
}

#[test]
fn a_body_put_to_sleep_stays_exactly_where_it_was_until_woken() {
    let mut physics = Physics::new();
    let ground = physics.add(&BodyDesc::fixed(Shape::Cuboid(Vec3::new(10.0, 0.5, 10.0))).at(Vec3::NEG_Y * 0.5)).unwrap();
    let box_ = physics.add(&BodyDesc::dynamic(Shape::Cuboid(Vec3::splat(0.5))).at(Vec3::new(0.0, 1.5, 0.0))).unwrap();
    for _ in 0..50 {
        physics.step(0.01);
    }
    // Still falling: put to sleep mid-air, it hangs there, bit for bit, step after step.
    assert!(!physics.is_sleeping(box_));
    assert!(physics.sleep(box_) && physics.is_sleeping(box_));
    let before = physics.transform(box_).expect("the body exists");
    for _ in 0..100 {
        physics.step(1.0 / 60.0);
    }
    assert_eq!(physics.transform(box_), Some(before), "a sleeping body does not move");
    assert_eq!(physics.velocity(box_), Some(Vec3::ZERO));
    // Moving it wakes it: it falls the rest of the way to the ground.
    physics.set_transform(box_, before.translation, Quat::IDENTITY).unwrap();
    for _ in 0..200 {
        physics.step(0.01);
    }
    let after = physics.transform(box_).expect("the body exists");
    assert!(!physics.is_sleeping(box_) || after.translation.y < before.translation.y, "woken: {after:?}");
    assert!((after.translation.y - 0.5).abs() < 0.01, "landed at y = {}", after.translation.y);
    // Only dynamic bodies sleep.
    assert!(!physics.sleep(ground));
}

#[test]
fn colliders_match_the_meshes_they_are_made_from() {
    let check = |name: &str, shape: &Shape, mesh: &MeshData| {
        let (a, b) = (shape.bounds(name).unwrap_or_else(|e| panic!("{e}")), mesh.bounds().expect("a mesh with positions"));
        assert!(close(a.min, b.min, 1e-4) && close(a.max, b.max, 1e-4), "{name}: collider {a:?} against mesh {b:?}");
    };
    let cube = MeshData::cube(1.3);
    check("cube hull", &Shape::convex_hull("cube", &cube).unwrap(), &cube);
    check("cube box", &Shape::Cuboid(Vec3::splat(0.65)), &cube);
    let sphere = shapes::cube_sphere(8, 0.7);
    let ball = Shape::Ball(0.7).bounds("ball").unwrap();
    assert!(close(ball.max, Vec3::splat(0.7), 1e-6) && close(ball.min, Vec3::splat(-0.7), 1e-6), "{ball:?}");
    check("sphere hull", &Shape::convex_hull("sphere", &sphere).unwrap(), &sphere);
    check("sphere trimesh", &Shape::trimesh("sphere", &sphere).unwrap(), &sphere);
    let desc = TerrainDesc { columns: 33, rows: 17, size: Vec2::new(30.0, 12.0), ..Default::default() };
    let ground = terrain(&desc, thesis_heights(5, 6.0, 2.0));
    check("terrain heightfield", &Shape::terrain(&desc, &ground).unwrap(), &ground);
    check("terrain trimesh", &Shape::trimesh("terrain", &ground).unwrap(), &ground);
    // Capsules: the cylinder's half height plus the radius, along Y.
    let capsule = Shape::Capsule { half_height: 0.5, radius: 0.25 }.bounds("capsule").unwrap();
    assert!(close(capsule.max, Vec3::new(0.25, 0.75, 0.25), 1e-5), "{capsule:?}");
}

#[test]
fn the_heightfield_stands_where_the_terrain_mesh_is() {
    // Rays straight down onto grid vertices hit the heightfield at the mesh's height.
    let desc = TerrainDesc { columns: 21, rows: 21, size: Vec2::splat(20.0), ..Default::default() };
    let ground = terrain(&desc, thesis_heights(3, 8.0, 3.0));
    let mut physics = Physics::new();
    let body = physics.add(&BodyDesc::fixed(Shape::terrain(&desc, &ground).unwrap())).unwrap();
    // Interior vertices, a hair off (a ray exactly through a vertex or along a triangle edge
    // is degenerate for the ray-triangle test): within 0.002 of the vertex's height.
    for &i in &[22usize, 107, 219, 330, 418] {
        let p = ground.positions[i];
        let ray = Ray { origin: Vec3::new(p.x + 1e-4, 50.0, p.z + 2e-4), direction: Vec3::NEG_Y };
        let hit = physics.cast_ray(&ray, 100.0).expect("the ray hits the terrain");
        assert_eq!(hit.body, body);
        assert!((hit.point.y - p.y).abs() < 2e-3, "vertex {i}: heightfield {} against mesh {}", hit.point.y, p.y);
    }
}

#[test]
fn ray_casts_pick_the_nearest_body_and_bound_nodes_follow_their_bodies() {
    let mut graph = SceneGraph::new();
    let node = graph.add(None, "crate", LocalTransform::Trs(Transform { scale: Vec3::splat(2.0), ..Default::default() })).unwrap();
    let mut physics = Physics::new();
    physics.set_gravity(Vec3::ZERO);
    let near = physics.add(&BodyDesc::dynamic(Shape::Cuboid(Vec3::splat(0.5))).at(Vec3::new(0.0, 0.0, 2.0)).bound_to(node)).unwrap();
    let far = physics.add(&BodyDesc::dynamic(Shape::Ball(0.5)).at(Vec3::new(0.0, 0.0, -3.0))).unwrap();
    let ray = Ray { origin: Vec3::new(0.0, 0.0, 10.0), direction: Vec3::NEG_Z };
    let hit = physics.cast_ray(&ray, 100.0).expect("a hit");
    assert_eq!(hit.body, near);
    assert!((hit.distance - 7.5).abs() < 1e-4 && close(hit.normal, Vec3::Z, 1e-4), "{hit:?}");
    let behind = Ray { origin: Vec3::new(0.0, 0.0, -10.0), direction: Vec3::Z };
    assert_eq!(physics.cast_ray(&behind, 100.0).map(|h| h.body), Some(far));
    assert_eq!(physics.cast_ray(&Ray { origin: Vec3::new(5.0, 5.0, 5.0), direction: Vec3::X }, 100.0), None);
    physics.set_transform(near, Vec3::new(1.0, 2.0, 3.0), Quat::from_rotation_y(0.5)).unwrap();
    assert_eq!(physics.sync(&mut graph), 1);
    graph.update();
    let (scale, rotation, translation) = graph.get(node).unwrap().world().to_scale_rotation_translation();
    assert!(close(translation, Vec3::new(1.0, 2.0, 3.0), 1e-5) && close(scale, Vec3::splat(2.0), 1e-5), "the node keeps its scale");
    assert!(rotation.angle_between(Quat::from_rotation_y(0.5)) < 1e-4);
}

#[test]
fn bad_shapes_and_materials_are_errors_naming_the_body() {
    let flat = MeshData { positions: vec![Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::ONE * Vec3::new(1.0, 0.0, 1.0)], ..Default::default() };
    let e = Shape::convex_hull("flat card", &flat).unwrap_err().to_string();
    assert!(e.contains("flat card") && e.contains("convex hull"), "{e}");
    let lines = MeshData { topology: lucerna::backend::Topology::Lines, positions: vec![Vec3::ZERO, Vec3::X], ..Default::default() };
    let e = Shape::trimesh("wire", &lines).unwrap_err().to_string();
    assert!(e.contains("wire") && e.contains("no triangles"), "{e}");
    let mut physics = Physics::new();
    let e = physics.add(&BodyDesc { density: -1.0, ..BodyDesc::dynamic(Shape::Ball(1.0)).named("anti-matter") }).unwrap_err().to_string();
    assert!(e.contains("anti-matter") && e.contains("density"), "{e}");
    let e = physics.add(&BodyDesc::dynamic(Shape::Ball(0.0)).named("speck")).unwrap_err().to_string();
    assert!(e.contains("speck") && e.contains("radius"), "{e}");
    let desc = TerrainDesc { columns: 8, rows: 8, ..Default::default() };
    let e = Shape::terrain(&desc, &MeshData::cube(1.0)).unwrap_err().to_string();
    assert!(e.contains("8 × 8"), "{e}");
    assert_eq!(physics.body_count(), 0, "nothing was added");
    let _ = BodyKind::Kinematic;
}
