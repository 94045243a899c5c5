//! Procedural generation: noise, base meshes, terrain, voxels and isosurfaces.

pub mod noise;

pub use noise::{Fade, Fbm, Perlin, thesis_terrain};
