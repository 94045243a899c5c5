//! The scene: transforms, cameras, models (meshes + materials loaded from files), entities,
//! and the scene graph (nodes with parents, children and attachments; frustum culling).

pub mod camera;
pub mod frustum;
pub mod gltf;
pub mod graph;
pub mod model;
pub mod pick;
pub mod transform;

pub use camera::{Camera, FpsCamera, OrbitCamera};
pub use frustum::Frustum;
pub use gltf::{GltfInstance, GltfScene};
pub use graph::{DrawStats, Lens, LocalTransform, Node, NodeId, SceneGraph, UpdateStats};
pub use model::{Entity, Model, ModelOptions};
pub use pick::{PickHit, Ray};
pub use transform::Transform;
