//! The renderer: GPU resources users hold, the graphics context and per-frame draw recording.

pub mod gfx;
pub mod mesh_data;
pub mod pass;
pub mod resources;
pub mod shaders;
pub mod vertex;

pub use gfx::{Gfx, GfxDesc, Msaa, save_png, srgb_to_linear};
pub use mesh_data::{Bounds, MeshData, RESTART_INDEX, Topology};
pub use pass::{Pass, RawFrame};
pub use resources::{Buffer, Pipeline};
