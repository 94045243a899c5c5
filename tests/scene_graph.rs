//! The scene graph without a device: propagation (a moved parent moves its children in the same
//! update; an untouched tree costs no transform work), reparenting, removal, lookup, bounds.

use std::sync::Arc;

use lucerna::glam::{Quat, Vec3};
use lucerna::render::{Bounds, Light};
use lucerna::scene::{LocalTransform, Model, NodeId, SceneGraph, Transform};

fn at(x: f32, y: f32, z: f32) -> LocalTransform {
    LocalTransform::Trs(Transform::from_translation(Vec3::new(x, y, z)))
}

fn origin(g: &SceneGraph, id: NodeId) -> Vec3 {
    g.get(id).unwrap().world().transform_point3(Vec3::ZERO)
}

/// root (1,0,0) → arm (0,2,0) → hand (0,0,3), and a second root.
fn arm() -> (SceneGraph, [NodeId; 4]) {
    let mut g = SceneGraph::new();
    let root = g.add(None, "root", at(1.0, 0.0, 0.0)).unwrap();
    let arm = g.add(Some(root), "arm", at(0.0, 2.0, 0.0)).unwrap();
    let hand = g.add(Some(arm), "hand", at(0.0, 0.0, 3.0)).unwrap();
    let other = g.add(None, "other", at(5.0, 0.0, 0.0)).unwrap();
    (g, [root, arm, hand, other])
}

#[test]
fn a_moved_parent_moves_its_children_in_the_same_update() {
    let (mut g, [root, arm, hand, other]) = arm();
    assert_eq!(g.update().transforms, 4, "every new node once");
    assert_eq!(origin(&g, hand), Vec3::new(1.0, 2.0, 3.0));
    g.set_transform(root, Transform::from_translation(Vec3::new(10.0, 0.0, 0.0))).unwrap();
    assert_eq!(g.update().transforms, 3, "root, arm and hand; not the other tree");
    assert_eq!(origin(&g, hand), Vec3::new(10.0, 2.0, 3.0));
    assert_eq!(origin(&g, other), Vec3::new(5.0, 0.0, 0.0));
    // A rotation of the arm turns the hand about the arm's origin.
    g.set_transform(
        arm,
        Transform::from_translation(Vec3::new(0.0, 2.0, 0.0)).with_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2)),
    )
    .unwrap();
    g.update();
    assert!((origin(&g, hand) - Vec3::new(13.0, 2.0, 0.0)).length() < 1e-5, "{}", origin(&g, hand));
}

#[test]
fn an_untouched_tree_costs_no_transform_work() {
    let (mut g, [root, arm, hand, _]) = arm();
    g.update();
    assert_eq!(g.update().transforms, 0);
    // Several changes inside one subtree: each node of it is computed once.
    g.set_transform(hand, Transform::default()).unwrap();
    g.set_transform(root, Transform::default()).unwrap();
    g.set_transform(arm, Transform::default()).unwrap();
    assert_eq!(g.update().transforms, 3);
    assert_eq!(g.update().transforms, 0);
}

#[test]
fn reparenting_moves_a_subtree_and_refuses_cycles() {
    let (mut g, [root, arm, hand, other]) = arm();
    g.update();
    g.set_parent(arm, Some(other)).unwrap();
    g.update();
    assert_eq!(origin(&g, hand), Vec3::new(5.0, 2.0, 3.0));
    assert_eq!(g.get(other).unwrap().children(), &[arm]);
    assert!(g.get(root).unwrap().children().is_empty());
    let e = g.set_parent(other, Some(hand)).unwrap_err().to_string();
    assert!(e.contains("below itself") && e.contains("other"), "{e}");
    g.set_parent(arm, None).unwrap();
    assert_eq!(g.roots(), &[root, other, arm]);
}

#[test]
fn removal_takes_the_subtree_and_stales_its_handles() {
    let (mut g, [root, arm, hand, other]) = arm();
    g.remove(arm).unwrap();
    assert_eq!(g.len(), 2);
    assert!(g.get(hand).is_err() && g.get(arm).is_err());
    assert!(g.get(root).unwrap().children().is_empty());
    // A new node reuses a slot but not the stale handle.
    let fresh = g.add(Some(other), "fresh", at(0.0, 0.0, 0.0)).unwrap();
    assert!(g.get(hand).is_err() && g.get(arm).is_err() && g.get(fresh).is_ok());
    assert!(g.set_transform(hand, Transform::default()).unwrap_err().to_string().contains("does not exist"));
    g.update();
    assert_eq!(origin(&g, fresh), Vec3::new(5.0, 0.0, 0.0));
}

#[test]
fn nodes_are_found_by_name_and_walked_in_order() {
    let (mut g, [root, arm, hand, other]) = arm();
    let thumb = g.add(Some(arm), "thumb", at(0.0, 0.0, 0.0)).unwrap();
    assert_eq!(g.find("hand"), Some(hand));
    assert_eq!(g.find("nobody"), None);
    assert_eq!(g.get(arm).unwrap().children(), &[hand, thumb]);
    assert_eq!(g.subtree(root).collect::<Vec<_>>(), vec![root, arm, hand, thumb]);
    assert_eq!(g.subtree(other).count(), 1);
}

#[test]
fn bounds_follow_world_transforms_and_lights_move_with_nodes() {
    let (mut g, [root, arm, hand, _]) = arm();
    let unit = Bounds { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) };
    let model = Arc::new(Model { meshes: Vec::new(), materials: Vec::new(), bounds: Some(unit) });
    g.get_mut(hand).unwrap().model = Some((model.clone(), lucerna::glam::Vec4::ONE));
    g.get_mut(arm).unwrap().model = Some((model, lucerna::glam::Vec4::ONE));
    g.get_mut(hand).unwrap().light = Some(Light::point(Vec3::ZERO));
    g.update();
    let b = g.bounds(hand).unwrap();
    assert_eq!((b.min, b.max), (Vec3::new(0.5, 1.5, 2.5), Vec3::new(1.5, 2.5, 3.5)));
    let all = g.subtree_bounds(root).unwrap();
    assert_eq!((all.min, all.max), (Vec3::new(0.5, 1.5, -0.5), Vec3::new(1.5, 2.5, 3.5)));
    match g.lights()[0] {
        Light::Point { position, .. } => assert_eq!(position, Vec3::new(1.0, 2.0, 3.0)),
        other => panic!("{other:?}"),
    }
    g.set_visible(arm, false).unwrap();
    assert!(g.lights().is_empty(), "hidden with its parent");
}

#[test]
fn a_node_camera_looks_down_its_minus_z_with_its_lens() {
    use lucerna::glam::Vec4;
    use lucerna::scene::Lens;
    let mut g = SceneGraph::new();
    let eye = g.add(None, "eye", at(0.5, 0.5, 3.0)).unwrap();
    g.get_mut(eye).unwrap().lens = Some(Lens::Perspective { fov_y: 0.7, near: 0.01, far: 100.0 });
    let flat = g.add(None, "flat", at(0.0, 0.0, 3.0)).unwrap();
    g.get_mut(flat).unwrap().lens = Some(Lens::Orthographic { xmag: 1.0, ymag: 1.0, near: 0.01, far: 100.0 });
    g.update();
    let (vp, position) = g.camera(eye, 1.0).unwrap();
    assert_eq!(position, Vec3::new(0.5, 0.5, 3.0));
    // A point straight ahead (down −Z) lands in the middle of the view.
    let clip = vp * Vec4::new(0.5, 0.5, 0.0, 1.0);
    assert!((clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5 && clip.z / clip.w > 0.0 && clip.z / clip.w < 1.0);
    // Orthographic: x = 1 from the axis is the view's right edge at any depth.
    let (ortho, _) = g.camera(flat, 1.0).unwrap();
    let edge = ortho * Vec4::new(1.0, 0.0, -5.0, 1.0);
    assert!((edge.x / edge.w - 1.0).abs() < 1e-5, "{edge}");
    let none = g.add(None, "none", at(0.0, 0.0, 0.0)).unwrap();
    assert!(g.camera(eye, 2.0).is_some() && g.camera(none, 1.0).is_none(), "no lens, no camera");
}
