//! The renderer: GPU resources users hold, the graphics context and per-frame draw recording.

pub(crate) mod binding;
pub mod gfx;
pub mod light;
pub mod material;
pub mod mesh;
pub mod mesh_data;
pub mod pass;
pub mod resources;
pub(crate) mod scene;
pub mod shaders;
pub mod text;
pub mod texture;
pub mod vertex;
pub(crate) mod vulkan_gfx;

pub use gfx::{Gfx, GfxDesc, Msaa, save_png, srgb_to_linear};
pub use light::{Attenuation, Light};
pub use material::{AlphaMode, Material, MaterialDesc};
pub use mesh::Mesh;
pub use mesh_data::{Bounds, MeshData, RESTART_INDEX, Topology};
pub use pass::{Pass, RawFrame};
pub use resources::{Buffer, Pipeline};
pub use text::{Font, GridLayout, TextStyle};
pub use texture::{Texture, TextureOptions, Wrap};
