//! Rigid-body physics with [rapier](https://rapier.rs) (feature `physics`): bodies with
//! colliders made from lucerna's shapes and meshes ([`Shape`]: boxes, balls, capsules, convex
//! hulls, triangle meshes, a procedural terrain's heightfield), bound to scene-graph nodes so
//! their transforms follow the simulation, and ray casts for picking.
//!
//! Step it in `tick` (`physics.step(dt)`): ticks come at the fixed rate, so a headless run is
//! the same simulation, and the same pictures, every time. rapier runs single-threaded here.
//!
//! ```no_run
//! # use lucerna::prelude::*;
//! use lucerna::physics::{BodyDesc, Physics, Shape};
//! let mut physics = Physics::new();
//! physics.add(&BodyDesc::fixed(Shape::Cuboid(Vec3::new(10.0, 0.1, 10.0))))?;
//! let crate_ = physics.add(&BodyDesc::dynamic(Shape::Cuboid(Vec3::splat(0.5))).at(Vec3::new(0.0, 3.0, 0.0)))?;
//! for _ in 0..100 {
//!     physics.step(0.01);
//! }
//! let resting = physics.transform(crate_);
//! # let _ = resting;
//! # Ok::<(), lucerna::Error>(())
//! ```

mod convert;
mod shape;

pub use rapier3d;
pub use shape::Shape;

use glam::{Quat, Vec3};
use rapier3d::prelude::{PhysicsWorld, QueryFilter, RigidBodyBuilder, RigidBodyHandle};

use convert::{from_rapier, rotation_from_rapier, rotation_to_rapier, to_rapier};

use crate::error::{Error, Result};
use crate::render::Bounds;
use crate::scene::{NodeId, Ray, SceneGraph, Transform};

/// A body in a [`Physics`] world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Body(RigidBodyHandle);

impl Body {
    /// rapier's handle (for [`Physics::rapier`]).
    pub fn handle(self) -> RigidBodyHandle {
        self.0
    }
}

/// How a body moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BodyKind {
    /// Moved by forces, gravity and contacts.
    #[default]
    Dynamic,
    /// Never moves (the ground, walls).
    Fixed,
    /// Moved by the app (`Physics::set_transform`), pushing dynamic bodies.
    Kinematic,
}

/// A body to add: its kind, shape, where it starts and what it is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDesc {
    /// How it moves.
    pub kind: BodyKind,
    /// Its collider's shape.
    pub shape: Shape,
    /// Where it starts (the scale is not simulated: shapes carry their own size).
    pub position: Vec3,
    /// Its starting orientation.
    pub rotation: Quat,
    /// Its starting velocity.
    pub velocity: Vec3,
    /// Mass per unit volume (1000: water).
    pub density: f32,
    /// Friction coefficient.
    pub friction: f32,
    /// Bounciness, 0..1.
    pub restitution: f32,
    /// A node whose transform follows the body ([`Physics::sync`]).
    pub node: Option<NodeId>,
    /// Named in errors.
    pub name: String,
}

impl BodyDesc {
    /// A dynamic body of `shape` at the origin (density 1, friction 0.6, no bounce).
    pub fn dynamic(shape: Shape) -> BodyDesc {
        BodyDesc {
            kind: BodyKind::Dynamic,
            shape,
            position: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            velocity: Vec3::ZERO,
            density: 1.0,
            friction: 0.6,
            restitution: 0.0,
            node: None,
            name: "body".into(),
        }
    }

    /// A fixed body of `shape` (ground, walls).
    pub fn fixed(shape: Shape) -> BodyDesc {
        BodyDesc { kind: BodyKind::Fixed, name: "fixed body".into(), ..BodyDesc::dynamic(shape) }
    }

    /// Starting at `position`.
    pub fn at(mut self, position: Vec3) -> BodyDesc {
        self.position = position;
        self
    }

    /// Starting turned by `rotation`.
    pub fn rotated(mut self, rotation: Quat) -> BodyDesc {
        self.rotation = rotation;
        self
    }

    /// Its transform drives `node`'s.
    pub fn bound_to(mut self, node: NodeId) -> BodyDesc {
        self.node = Some(node);
        self
    }

    /// Named `name` in errors.
    pub fn named(mut self, name: impl Into<String>) -> BodyDesc {
        self.name = name.into();
        self
    }
}

/// A ray's first hit in a physics world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// The body hit.
    pub body: Body,
    /// Distance along the ray.
    pub distance: f32,
    /// The point hit.
    pub point: Vec3,
    /// The surface normal there.
    pub normal: Vec3,
}

/// A rapier world, its bodies and the nodes they drive.
pub struct Physics {
    world: PhysicsWorld,
    /// (body, node) pairs [`Physics::sync`] updates.
    bound: Vec<(Body, NodeId)>,
    /// Bodies were added or moved since the last step: queries refresh the broad phase first
    /// (rapier's ray casts read the BVH a step builds).
    moved: bool,
}

impl Default for Physics {
    fn default() -> Self {
        Physics::new()
    }
}

impl Physics {
    /// An empty world with gravity −9.81 m/s² along Y.
    pub fn new() -> Physics {
        Physics { world: PhysicsWorld::new(), bound: Vec::new(), moved: false }
    }

    /// Sets the gravity.
    pub fn set_gravity(&mut self, gravity: Vec3) {
        self.world.gravity = to_rapier(gravity);
    }

    /// Adds a body with its collider; an invalid shape or material is an error naming the body.
    pub fn add(&mut self, desc: &BodyDesc) -> Result<Body> {
        let name = &desc.name;
        let bad = |what: &str, v: f32| Error::InvalidArgument(format!("{name}: {what} must be finite and not negative, not {v}"));
        for (what, v) in [("density", desc.density), ("friction", desc.friction), ("restitution", desc.restitution)] {
            if !v.is_finite() || v < 0.0 {
                return Err(bad(what, v));
            }
        }
        if !(desc.position.is_finite() && desc.rotation.is_finite() && desc.velocity.is_finite()) {
            return Err(Error::InvalidArgument(format!("{name}: its position, rotation and velocity must be finite")));
        }
        let collider = desc.shape.collider(name)?.density(desc.density).friction(desc.friction).restitution(desc.restitution);
        let builder = match desc.kind {
            BodyKind::Dynamic => RigidBodyBuilder::dynamic(),
            BodyKind::Fixed => RigidBodyBuilder::fixed(),
            BodyKind::Kinematic => RigidBodyBuilder::kinematic_position_based(),
        };
        let pose = rapier3d::math::Pose::from_parts(to_rapier(desc.position), rotation_to_rapier(desc.rotation.normalize()));
        let (handle, _) = self.world.insert(builder.pose(pose).linvel(to_rapier(desc.velocity)), collider);
        let body = Body(handle);
        self.moved = true;
        if let Some(node) = desc.node {
            self.bound.push((body, node));
        }
        Ok(body)
    }

    /// Advances the simulation by one step of `dt` seconds (call it from `tick`).
    pub fn step(&mut self, dt: f64) {
        self.world.integration_parameters.dt = dt as f32;
        self.world.step();
        self.moved = false;
    }

    /// A body's position and orientation now (scale 1).
    pub fn transform(&self, body: Body) -> Option<Transform> {
        let b = self.world.bodies.get(body.0)?;
        Some(Transform { translation: from_rapier(b.translation()), rotation: rotation_from_rapier(*b.rotation()), scale: Vec3::ONE })
    }

    /// Moves a body to `position` and `rotation` (a kinematic body goes there during the next
    /// step, pushing what is in its way; others jump there).
    pub fn set_transform(&mut self, body: Body, position: Vec3, rotation: Quat) -> Result<()> {
        let b = self.world.bodies.get_mut(body.0).ok_or_else(|| Error::InvalidArgument(format!("{body:?}: no such body")))?;
        let pose = rapier3d::math::Pose::from_parts(to_rapier(position), rotation_to_rapier(rotation.normalize()));
        if b.is_kinematic() {
            b.set_next_kinematic_position(pose);
        } else {
            b.set_position(pose, true);
        }
        self.moved = true;
        Ok(())
    }

    /// A body's velocity now.
    pub fn velocity(&self, body: Body) -> Option<Vec3> {
        Some(from_rapier(self.world.bodies.get(body.0)?.linvel()))
    }

    /// Whether a body has come to rest (rapier put it to sleep).
    pub fn is_sleeping(&self, body: Body) -> bool {
        self.world.bodies.get(body.0).is_some_and(|b| b.is_sleeping())
    }

    /// Puts a dynamic body to sleep where it is: the solver leaves it still (no jitter from
    /// resting contacts) until a contact with an awake body, a new transform or velocity wakes
    /// it. A heap settled while loading, put to sleep, keeps its shadows unchanged frame to frame
    /// (so the renderer reuses them). False when there is no such dynamic body.
    pub fn sleep(&mut self, body: Body) -> bool {
        match self.world.bodies.get_mut(body.0) {
            Some(b) if b.is_dynamic() => {
                b.sleep();
                true
            }
            _ => false,
        }
    }

    /// Bodies in the world.
    pub fn body_count(&self) -> usize {
        self.world.bodies.len()
    }

    /// The world bounds of a body's colliders.
    pub fn bounds(&self, body: Body) -> Option<Bounds> {
        let b = self.world.bodies.get(body.0)?;
        b.colliders().iter().filter_map(|c| self.world.colliders.get(*c)).map(|c| c.compute_aabb()).fold(None, |acc, aabb| {
            let bounds = Bounds { min: from_rapier(aabb.mins), max: from_rapier(aabb.maxs) };
            Some(acc.map_or(bounds, |a: Bounds| a.union(&bounds)))
        })
    }

    /// Copies every bound body's transform into its node (keeping the node's scale); returns
    /// the nodes updated. Call it before drawing the graph.
    pub fn sync(&self, graph: &mut SceneGraph) -> usize {
        let mut updated = 0;
        for &(body, node) in &self.bound {
            let (Some(t), Ok(n)) = (self.transform(body), graph.get(node)) else { continue };
            let scale = match n.local() {
                crate::scene::LocalTransform::Trs(local) => local.scale,
                crate::scene::LocalTransform::Matrix(m) => m.to_scale_rotation_translation().0,
            };
            if graph.set_transform(node, Transform { scale, ..t }).is_ok() {
                updated += 1;
            }
        }
        updated
    }

    /// The first body `ray` hits within `max_distance` (picking: `camera.ray(cursor, size)`).
    /// Bodies added or moved since the last step are found too (the broad phase is brought up
    /// to date first, without simulating).
    pub fn cast_ray(&mut self, ray: &Ray, max_distance: f32) -> Option<RayHit> {
        if std::mem::take(&mut self.moved) {
            self.world.detect_collisions(&(), &());
        }
        let r = rapier3d::prelude::Ray::new(to_rapier(ray.origin), to_rapier(ray.direction));
        let (collider, hit) = self.world.cast_ray_and_get_normal(&r, max_distance, true, QueryFilter::default())?;
        let body = self.world.colliders.get(collider)?.parent()?;
        let point = ray.origin + ray.direction * hit.time_of_impact;
        Some(RayHit { body: Body(body), distance: hit.time_of_impact, point, normal: from_rapier(hit.normal) })
    }

    /// rapier's world itself (joints, forces, events, queries lucerna does not wrap).
    pub fn rapier(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }
}
