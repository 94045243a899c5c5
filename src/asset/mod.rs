//! Asset loading into CPU data: Wavefront OBJ models (with MTL materials), PNG/JPEG images.

pub mod image;
mod mtl;
pub mod obj;
mod obj_text;
pub mod triangulate;

pub use image::{decode_image, load_image};
pub use obj::{MaterialData, ModelData, ModelMesh, ObjOptions, load_obj};
