//! The scene: transforms, cameras, models (meshes + materials loaded from files) and entities.

pub mod camera;
pub mod model;
pub mod transform;

pub use camera::{Camera, FpsCamera, OrbitCamera};
pub use model::{Entity, Model, ModelOptions};
pub use transform::Transform;
