//! Bad input gets a clear error, never a panic: pipelines that do not fit their shaders,
//! empty buffers, impossible sizes.

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use lucerna::prelude::*;
use lucerna::testing::render_scene;

/// An app that draws nothing: the checks run in `init`, before it exists.
struct Probe;

impl App for Probe {
    fn render(&mut self, _frame: &mut Frame<'_>) -> lucerna::Result<()> {
        Ok(())
    }
}

/// Runs `check` with a live Gfx and returns its error message.
fn error_of(check: impl Fn(&mut Gfx) -> lucerna::Result<()>) -> String {
    let settings = Settings { width: 16, height: 16, ..Default::default() };
    match render_scene(&settings, |gfx| check(gfx).map(|()| Probe)) {
        Ok(_) => String::from("no error"),
        Err(e) => e.to_string(),
    }
}

/// The error of making `desc` (the SPIR-V checks run before either backend sees it).
fn pipeline_error(desc: PipelineDesc<'_>) -> String {
    error_of(|gfx| gfx.create_pipeline(&desc).map(drop))
}

fn colored(name: &str) -> &'static [u8] {
    lucerna::render::shaders::get(name).unwrap_or_default()
}

#[test]
fn a_vertex_layout_missing_a_shader_input_is_an_error_naming_the_shader() {
    let msg = pipeline_error(PipelineDesc {
        name: "cube",
        vertex_spirv: colored("colored.vert"),
        fragment_spirv: colored("colored.frag"),
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x3]),
        push_constant_size: 64,
        ..Default::default()
    });
    assert!(msg.contains("cube.vert") && msg.contains("location 1"), "{msg}");
}

#[test]
fn too_few_push_constant_bytes_is_an_error() {
    let msg = pipeline_error(PipelineDesc {
        name: "cube",
        vertex_spirv: colored("colored.vert"),
        fragment_spirv: colored("colored.frag"),
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x3, VertexFormat::Float32x3]),
        push_constant_size: 16,
        ..Default::default()
    });
    assert!(msg.contains("64 bytes of push constants") && msg.contains("provides 16"), "{msg}");
}

#[test]
fn garbage_spirv_is_an_error() {
    let msg = pipeline_error(PipelineDesc { name: "junk", vertex_spirv: b"not spirv!!!", fragment_spirv: b"nope", ..Default::default() });
    assert!(msg.contains("junk.vert"), "{msg}");
}

#[test]
fn an_empty_buffer_is_an_error_naming_it() {
    let msg = error_of(|gfx| gfx.create_vertex_buffer::<f32>("empty.vertices", &[]).map(drop));
    assert!(msg.contains("empty.vertices"), "{msg}");
}

#[test]
fn impossible_target_sizes_are_errors() {
    let settings = Settings { width: 0, height: 10, ..Default::default() };
    let msg = render_scene(&settings, triangle::Triangle::new).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(msg.contains("0x10"), "{msg}");
}

#[test]
fn a_failing_render_callback_ends_the_run_with_its_error() {
    struct Failing;
    impl App for Failing {
        fn render(&mut self, _: &mut Frame<'_>) -> lucerna::Result<()> {
            Err(lucerna::Error::InvalidArgument("scene exploded".into()))
        }
    }
    let settings = Settings { width: 8, height: 8, frames: 3, ..Default::default() };
    let result = render_scene(&settings, |_| Ok(Failing));
    assert_eq!(result.err().map(|e| e.to_string()), Some("scene exploded".to_string()));
}
