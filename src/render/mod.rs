//! The renderer, backend-neutral: the graphics context ([`Gfx`]) and the handles users hold
//! (buffers, meshes, textures, materials, pipelines, fonts), and the frame plan ([`Pass`]):
//! user draws as they come, then the scene batch (opaque groups instanced, blended draws back
//! to front), then text over it. It drives the backends only through `backend::Backend` and
//! fills the batches of `backend::batch`; the raw escape hatches are the only modules here
//! that name a backend ([`raw_vulkan`], and `raw_gl` with the `opengl` feature).

pub mod cube_map;
pub mod debug_draw;
pub mod environment;
pub mod fog;
pub mod gfx;
#[cfg(feature = "hot-reload")]
pub mod hot_reload;
pub mod ibl;
pub mod light;
pub mod material;
pub mod mesh;
pub mod mesh_data;
pub mod pass;
#[cfg(feature = "opengl")]
pub mod raw_gl;
pub mod raw_vulkan;
pub mod resources;
pub mod shadow;
pub mod sky;
pub mod tangent;
pub mod text;
pub mod texture;
pub mod tonemap;

pub use crate::backend::batch::{FrameStats, GpuPassTimes};
pub use crate::backend::{Blend, Cull, GfxDesc, Msaa, PipelineDesc, VertexAttribute, VertexFormat, VertexLayout};
pub use crate::color::srgb_to_linear;
pub use crate::shaders;
pub use cube_map::CubeMap;
pub use environment::Environment;
pub use fog::{Fog, FogFalloff};
pub use gfx::{Gfx, save_png};
#[cfg(feature = "hot-reload")]
pub use hot_reload::ShaderPipeline;
pub use light::{Attenuation, Light};
pub use material::{AlphaMode, Material, MaterialDesc, MetallicRoughness};
pub use mesh::Mesh;
pub use mesh_data::{Bounds, MeshData, RESTART_INDEX, Topology};
pub use pass::Pass;
pub use raw_vulkan::RawFrame;
pub use resources::{Buffer, Pipeline};
pub use shadow::{DebugView, ShadowFilter, ShadowSettings};
pub use sky::Sky;
pub use text::{Font, GridLayout, TextStyle};
pub use texture::{Texture, TextureOptions, Wrap};
pub use tonemap::Tonemap;
