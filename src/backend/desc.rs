//! The neutral descriptions both backends take: how a context, a pipeline, a buffer or a
//! texture is made. Plain data with lucerna's own names; each backend maps them to its API in
//! one place (`vulkan::renderer::map`, `gl::state`).

use super::select::BackendKind;
use super::validation::ValidationMode;

/// Samples per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Msaa {
    /// No multisampling.
    #[default]
    X1,
    /// 4× multisampling, resolved at the end of the pass.
    X4,
}

impl Msaa {
    /// Samples per pixel as a number (1 or 4).
    pub fn samples(self) -> u32 {
        match self {
            Msaa::X1 => 1,
            Msaa::X4 => 4,
        }
    }
}

/// How frames are presented in a window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PresentMode {
    /// Wait for vertical blank (FIFO): no tearing, capped at the display rate.
    #[default]
    Vsync,
    /// Latest frame wins (MAILBOX), falling back to FIFO.
    Mailbox,
    /// No waiting (IMMEDIATE), falling back to MAILBOX then FIFO. May tear.
    Immediate,
}

/// What a graphics context is created with (the app layer fills it from `Settings`).
#[derive(Debug, Clone)]
pub struct GfxDesc {
    /// Application name (instance, debug names).
    pub name: String,
    /// Target size in pixels (headless) or the window's initial physical size.
    pub width: u32,
    /// See `width`.
    pub height: u32,
    /// Multisampling.
    pub msaa: Msaa,
    /// Clear colour, sRGB (as colour pickers show it), alpha linear.
    pub clear_color: [f32; 4],
    /// Windowed presentation.
    pub present_mode: PresentMode,
    /// Validation policy (the GL backend's debug output follows it too).
    pub validation: ValidationMode,
    /// The backend to use; `None` picks one (see [`crate::backend::select`]). `LUCERNA_BACKEND` overrides it.
    pub backend: Option<BackendKind>,
    /// Measure each frame's GPU time (Vulkan timestamps, GL timer queries). Off by default: on
    /// lavapipe a timestamp waits for the frame's rendering, which costs about a quarter of
    /// `sphere-100k`'s frame rate (frames no longer overlap).
    pub gpu_timing: bool,
}

impl Default for GfxDesc {
    fn default() -> Self {
        GfxDesc {
            name: "lucerna".into(),
            width: 800,
            height: 600,
            msaa: Msaa::X1,
            clear_color: [0.0, 0.0, 0.0, 1.0],
            present_mode: PresentMode::Vsync,
            validation: ValidationMode::Auto,
            gpu_timing: false,
            backend: None,
        }
    }
}

/// Checks a target size: each side 1..=16384 pixels.
pub(crate) fn check_size(width: u32, height: u32) -> crate::Result<()> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(crate::Error::InvalidArgument(format!("target size {width}x{height}: each side must be 1..=16384 pixels")));
    }
    Ok(())
}

/// The type of one vertex attribute as the buffer holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VertexFormat {
    /// `float`.
    Float32,
    /// `vec2`.
    Float32x2,
    /// `vec3`.
    Float32x3,
    /// `vec4`.
    Float32x4,
    /// Four bytes read as a `vec4` in 0..1 (colours).
    Unorm8x4,
    /// `uint`.
    Uint32,
    /// `uvec2`.
    Uint32x2,
    /// `uvec4`.
    Uint32x4,
}

impl VertexFormat {
    /// Bytes one attribute of this format takes.
    pub fn size(self) -> u32 {
        match self {
            VertexFormat::Float32 | VertexFormat::Uint32 | VertexFormat::Unorm8x4 => 4,
            VertexFormat::Float32x2 | VertexFormat::Uint32x2 => 8,
            VertexFormat::Float32x3 => 12,
            VertexFormat::Float32x4 | VertexFormat::Uint32x4 => 16,
        }
    }
}

/// One vertex attribute: shader `location`, source binding, format and byte offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VertexAttribute {
    /// `layout(location = N)` in the vertex shader.
    pub location: u32,
    /// Which vertex buffer binding it reads.
    pub binding: u32,
    /// Its format.
    pub format: VertexFormat,
    /// Byte offset within one vertex.
    pub offset: u32,
}

/// Vertex buffer bindings (stride per binding) and attributes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct VertexLayout {
    /// Stride in bytes of each binding, by binding index (0: every vertex reads the same element).
    pub strides: Vec<u32>,
    /// Bindings advanced per instance instead of per vertex.
    pub instance_bindings: Vec<u32>,
    /// The attributes.
    pub attributes: Vec<VertexAttribute>,
}

impl VertexLayout {
    /// One interleaved buffer (binding 0) whose attributes are at locations 0, 1, 2… in order,
    /// tightly packed: `interleaved(&[Float32x2, Float32x3])` is a `vec2` then a `vec3`.
    pub fn interleaved(formats: &[VertexFormat]) -> Self {
        let mut offset = 0;
        let attributes = formats
            .iter()
            .enumerate()
            .map(|(i, &format)| {
                let a = VertexAttribute { location: i as u32, binding: 0, format, offset };
                offset += format.size();
                a
            })
            .collect();
        VertexLayout { strides: vec![offset], instance_bindings: Vec::new(), attributes }
    }
}

/// The index that restarts a strip.
pub const RESTART_INDEX: u32 = u32::MAX;

/// How vertices (or indices) form primitives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Topology {
    /// Every three are a triangle (counter-clockwise front faces).
    #[default]
    Triangles,
    /// A triangle strip; [`RESTART_INDEX`] starts a new strip.
    TriangleStrip,
    /// Every two are a line.
    Lines,
    /// A line strip; [`RESTART_INDEX`] starts a new strip.
    LineStrip,
    /// Every one is a point.
    Points,
}

impl Topology {
    /// Triangles of some kind (culling and wireframe apply).
    pub fn is_triangles(self) -> bool {
        matches!(self, Topology::Triangles | Topology::TriangleStrip)
    }

    /// A strip: indexed draws restart it at [`RESTART_INDEX`].
    pub fn is_strip(self) -> bool {
        matches!(self, Topology::TriangleStrip | Topology::LineStrip)
    }
}

/// Which triangle faces are not drawn. Front faces are counter-clockwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Cull {
    /// Draw both faces.
    None,
    /// Skip back faces.
    #[default]
    Back,
    /// Skip front faces.
    Front,
}

/// Blending of the colour attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Blend {
    /// Write the colour as is.
    #[default]
    Opaque,
    /// Colour `src·α + dst·(1−α)`, alpha `src + dst·(1−α)`.
    Alpha,
    /// Colour already multiplied by its alpha: colour `src + dst·(1−α)`, alpha the same (UI).
    Premultiplied,
}

/// The fixed-function state of a pipeline: what both backends set the same way, from the one
/// mapping each has (Vulkan pipeline state, GL state calls). The default is a `PipelineDesc`'s:
/// triangles, back faces culled, depth tested and written, opaque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RenderState {
    /// Primitive topology (strips restart at [`RESTART_INDEX`]).
    pub topology: Topology,
    /// Culled faces (triangles only).
    pub cull: Cull,
    /// Triangles drawn as their edges.
    pub wireframe: bool,
    /// Depth test (`LESS`).
    pub depth_test: bool,
    /// Depth write (when testing).
    pub depth_write: bool,
    /// Colour blending.
    pub blend: Blend,
}

impl Default for RenderState {
    fn default() -> Self {
        RenderState {
            topology: Topology::Triangles,
            cull: Cull::Back,
            wireframe: false,
            depth_test: true,
            depth_write: true,
            blend: Blend::Opaque,
        }
    }
}

/// How to make a graphics pipeline for the context's target (its colour and depth formats and
/// sample count are the target's). Start from `PipelineDesc { name, vertex_spirv, .., ..Default::default() }`.
#[derive(Debug, Clone)]
pub struct PipelineDesc<'a> {
    /// Debug name ("triangle").
    pub name: &'a str,
    /// Vertex shader SPIR-V, entry point `main`.
    pub vertex_spirv: &'a [u8],
    /// Fragment shader SPIR-V, entry point `main`.
    pub fragment_spirv: &'a [u8],
    /// The vertex shader's GL-form GLSL for the GL backend, overriding the one `lucerna_build`
    /// embeds in the SPIR-V (needed only for SPIR-V made elsewhere); Vulkan ignores it.
    pub vertex_gl: Option<&'a str>,
    /// The fragment shader's GLSL for the GL backend; Vulkan ignores it.
    pub fragment_gl: Option<&'a str>,
    /// Vertex input.
    pub vertex_layout: VertexLayout,
    /// Primitive topology (strips restart at [`RESTART_INDEX`]).
    pub topology: Topology,
    /// Culled faces.
    pub cull: Cull,
    /// Triangles drawn as lines.
    pub wireframe: bool,
    /// Test depth (`LESS`).
    pub depth_test: bool,
    /// Write depth (when testing it); off for blended surfaces.
    pub depth_write: bool,
    /// Colour blending.
    pub blend: Blend,
    /// Bytes of push constants the host pushes (vertex + fragment stages; a std140 uniform
    /// block on GL).
    pub push_constant_size: u32,
    /// Specialization constants of both stages, `(constant_id, value)` (a `bool` is 0 or 1). On
    /// GL, `bool`, `int` and `uint` constants are set (`lucerna_build::gl`).
    pub specialization: &'a [(u32, u32)],
}

impl Default for PipelineDesc<'_> {
    fn default() -> Self {
        PipelineDesc {
            name: "pipeline",
            vertex_spirv: &[],
            fragment_spirv: &[],
            vertex_gl: None,
            fragment_gl: None,
            vertex_layout: VertexLayout::default(),
            topology: Topology::Triangles,
            cull: Cull::Back,
            wireframe: false,
            depth_test: true,
            depth_write: true,
            blend: Blend::Opaque,
            push_constant_size: 0,
            specialization: &[],
        }
    }
}

impl PipelineDesc<'_> {
    /// Its fixed-function state.
    pub fn state(&self) -> RenderState {
        RenderState {
            topology: self.topology,
            cull: self.cull,
            wireframe: self.wireframe,
            depth_test: self.depth_test,
            depth_write: self.depth_write,
            blend: self.blend,
        }
    }
}

/// What a buffer made from data is read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BufferUsage {
    /// Vertex attributes.
    Vertex,
    /// `u32` indices.
    Index,
    /// A uniform block.
    Uniform,
}

/// How a texture is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TextureOptions {
    /// Colour map (sRGB, decoded to linear when sampled) or data map (linear, e.g. specular).
    pub srgb: bool,
    /// Build mipmaps and filter trilinearly.
    pub mipmaps: bool,
    /// Linear filtering; `false` for nearest (pixel art, lookup tables).
    pub linear: bool,
    /// What happens outside 0..1.
    pub wrap: Wrap,
    /// Anisotropic filtering of a linear texture: at most this many samples along the steepest
    /// axis of a pixel's footprint, 1..=16 (capped at the device's limit). 1, the default, is
    /// off. More keeps a texture seen at a grazing angle sharp; on lavapipe it is the costliest
    /// thing a lookup can do (at 16, the showcase's textured crates and cow took half its frame:
    /// 63 against 32 ms at 800×600), so it is asked for per texture, as in three.js and bevy.
    pub anisotropy: u8,
}

impl Default for TextureOptions {
    fn default() -> Self {
        TextureOptions { srgb: true, mipmaps: true, linear: true, wrap: Wrap::Repeat, anisotropy: 1 }
    }
}

/// The most samples [`TextureOptions::anisotropy`] may ask for.
pub const MAX_ANISOTROPY: u8 = 16;

/// Texture coordinate wrapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    /// Tile.
    #[default]
    Repeat,
    /// Tile, mirrored every other time.
    Mirror,
    /// Hold the edge pixel.
    Clamp,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_offsets_and_stride() {
        let layout = VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x3]);
        assert_eq!(layout.strides, vec![20]);
        assert_eq!(layout.attributes[1].offset, 8);
        assert_eq!(layout.attributes[1].location, 1);
    }

    #[test]
    fn a_pipeline_desc_states_its_render_state() {
        let desc = PipelineDesc { topology: Topology::LineStrip, cull: Cull::None, blend: Blend::Alpha, ..Default::default() };
        let s = desc.state();
        assert_eq!((s.topology, s.cull, s.blend, s.depth_test, s.depth_write), (Topology::LineStrip, Cull::None, Blend::Alpha, true, true));
        assert!(s.topology.is_strip() && !s.topology.is_triangles());
    }
}
