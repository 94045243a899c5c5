//! Asset loading into CPU data: Wavefront OBJ models (with MTL materials).

pub mod obj;
pub mod triangulate;

pub use obj::{MaterialData, ModelData, ModelMesh, ObjOptions, load_obj};
