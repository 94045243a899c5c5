//! The thesis' first exploratory test: a hard-coded coloured triangle with its own vertex
//! buffer and its own vertex/fragment shader, written against the high-level API.
//!
//! `cargo run --example triangle` (window) or `cargo run --example triangle -- --headless`.
//! `triangle_raw.rs` draws the same triangle against the backend layer only.

use bytemuck::{Pod, Zeroable};
use lucerna::prelude::*;

/// This example's shaders (`examples/shaders/`), compiled by lucerna's build.rs the way a user's
/// own build.rs would with `lucerna_build::compile_shaders_or_exit`.
mod shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

/// One vertex: a 2D position in clip space (+Y up) and an sRGB colour.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Vertex {
    position: [f32; 2],
    color: [f32; 3],
}

/// Counter-clockwise (front-facing): red bottom-left, green bottom-right, blue top.
pub const VERTICES: [Vertex; 3] = [
    Vertex { position: [-0.5, -0.5], color: [1.0, 0.0, 0.0] },
    Vertex { position: [0.5, -0.5], color: [0.0, 1.0, 0.0] },
    Vertex { position: [0.0, 0.5], color: [0.0, 0.0, 1.0] },
];

/// The triangle app: one pipeline, one vertex buffer.
pub struct Triangle {
    /// The pipeline with this example's shaders.
    pub pipeline: Pipeline,
    /// The three vertices, on the GPU.
    pub vertices: Buffer,
}

impl Triangle {
    /// Uploads the triangle and builds its pipeline.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let vertices = gfx.create_vertex_buffer("triangle.vertices", &VERTICES)?;
        let pipeline = gfx.create_pipeline(&PipelineDesc {
            name: "triangle",
            vertex_spirv: shaders::get("triangle.vert").unwrap_or_default(),
            fragment_spirv: shaders::get("triangle.frag").unwrap_or_default(),
            vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x3]),
            depth_test: false,
            ..Default::default()
        })?;
        Ok(Triangle { pipeline, vertices })
    }
}

impl App for Triangle {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        frame.draw(&self.pipeline, &[&self.vertices], 0..3);
        Ok(())
    }
}

/// The window: the thesis' 800×600, a dark grey background.
pub fn settings() -> Settings {
    Settings { title: "lucerna: triangle".into(), clear_color: CLEAR, ..Default::default() }
}

/// Background colour (sRGB), shared with the raw version.
pub const CLEAR: [f32; 4] = [0.1, 0.1, 0.1, 1.0];

#[allow(dead_code)] // unused when tests and the bench include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Triangle::new)
}
