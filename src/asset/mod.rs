//! Asset loading into CPU data: Wavefront OBJ models (with MTL materials), glTF 2.0 files,
//! PNG/JPEG images.
//!
//! Model files are untrusted by default: every file a model names must lie inside the model's
//! folder ([`ReferencePolicy`]), only regular files are read, and each load is bounded by its
//! [`LoadLimits`] (file sizes, bytes read, pixels and bytes decoded, objects made).

mod file;
pub mod gltf;
pub mod image;
mod limits;
mod mtl;
pub mod obj;
mod obj_text;
mod reference;
pub mod triangulate;

pub use gltf::{GltfData, GltfOptions, load_gltf, load_gltf_with};
pub use image::{decode_image, decode_image_with, load_image, load_image_with};
pub use limits::{LoadLimits, MAX_IMAGE_SIDE};
pub use obj::{MaterialData, ModelData, ModelMesh, ObjOptions, load_obj};
pub use reference::ReferencePolicy;

pub(crate) use limits::Budget;
