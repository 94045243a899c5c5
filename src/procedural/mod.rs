//! Procedural generation: noise, base meshes, terrain, voxels and isosurfaces.

pub mod isosurface;
pub mod noise;
pub mod shapes;
pub mod terrain;
pub mod voxel;

pub use isosurface::surface_nets;
pub use noise::{Fade, Fbm, Perlin, thesis_terrain};
pub use shapes::{colorize, cube_sphere, displace, plane, uv_sphere};
pub use terrain::{Palette, TerrainDesc, terrain, thesis_heights};
pub use voxel::{AIR, Atlas, Chunk, Face, mesh_chunk};
