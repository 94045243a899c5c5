//! Asset loading into CPU data: Wavefront OBJ models (with MTL materials), glTF 2.0 files,
//! PNG/JPEG images.

pub mod gltf;
pub mod image;
mod mtl;
pub mod obj;
mod obj_text;
pub mod triangulate;

pub use gltf::{GltfData, load_gltf};
pub use image::{decode_image, load_image};
pub use obj::{MaterialData, ModelData, ModelMesh, ObjOptions, load_obj};
