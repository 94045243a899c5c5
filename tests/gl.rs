//! The OpenGL backend's own behaviour (`--features opengl`). Every other test file runs on GL
//! too in `make test` (`LUCERNA_BACKEND=gl`), against the same reference images as Vulkan.

#![cfg(feature = "opengl")]

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use lucerna::backend::select::BackendKind;
use lucerna::prelude::*;
use lucerna::testing::{Tolerance, assert_reference, render_scene};

/// Forces GL unless the run forces another backend through `LUCERNA_BACKEND`.
fn gl_settings() -> Settings {
    Settings { width: 96, height: 64, backend: Some(BackendKind::Gl), ..triangle::settings() }
}

/// These tests are about GL: a run forcing another backend cannot pass them (nor skip them as a pass).
fn require_gl() {
    let forced = lucerna::backend::select::requested(None).ok().flatten();
    assert!(
        forced.is_none_or(|b| b == BackendKind::Gl),
        "tests/gl.rs tests the GL backend but LUCERNA_BACKEND forces {forced:?}: unset it or set it to gl"
    );
}

struct Inspect<F: FnMut(&mut Frame<'_>) -> lucerna::Result<()>>(F);

impl<F: FnMut(&mut Frame<'_>) -> lucerna::Result<()>> App for Inspect<F> {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        (self.0)(frame)
    }
}

#[test]
fn the_setting_selects_gl_which_has_no_vulkan_escape_hatch() {
    require_gl();
    let report = render_scene(&gl_settings(), |gfx| {
        assert_eq!(gfx.backend(), BackendKind::Gl);
        assert!(gfx.device().is_none(), "no Vulkan device on GL");
        Ok(Inspect(|frame: &mut Frame<'_>| {
            assert!(frame.raw().is_none(), "no raw Vulkan frame on GL");
            Ok(())
        }))
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
}

#[test]
fn the_triangle_on_gl_matches_the_vulkan_reference() {
    require_gl();
    let report =
        render_scene(&Settings { width: 160, height: 120, ..gl_settings() }, triangle::Triangle::new).unwrap_or_else(|e| panic!("{e}"));
    // Every pixel within 1 of Vulkan's, none beyond: the same coverage, and colours rounded
    // alike up to the last bit. On some CPUs llvmpipe's GL and Vulkan drivers interpolate the
    // vertex colours of a few pixels 1 apart (44 of 19,200 on an AMD EPYC; none elsewhere).
    assert_reference("triangle", &report.image, Tolerance { channel: 1, max_bad_fraction: 0.0 });
}

#[test]
fn spirv_from_elsewhere_without_gl_source_is_an_error_naming_the_field() {
    require_gl();
    // SPIR-V from lucerna_build carries its GL form (the triangle tests use that); a module
    // made elsewhere does not: the triangle's shaders with that string taken out.
    let (vertex, fragment) = (without_gl_source(triangle_spirv("triangle.vert")), without_gl_source(triangle_spirv("triangle.frag")));
    assert!(lucerna::backend::shader::embedded_gl(&vertex).is_none());
    let result = render_scene(&gl_settings(), |gfx| {
        gfx.create_pipeline(&PipelineDesc {
            name: "spirv only",
            vertex_spirv: &vertex,
            fragment_spirv: &fragment,
            vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x3]),
            ..Default::default()
        })
        .map(|_| Inspect(|_: &mut Frame<'_>| Ok(())))
    });
    let e = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("spirv only") && e.contains("vertex_gl"), "{e}");
}

#[test]
fn a_gl_compile_error_names_the_shader_file_and_line() {
    require_gl();
    let broken = "#version 450\n// lucerna-gl-files: 0=examples/shaders/broken.frag\n#line 2 0\nlayout(location = 0) out vec4 c;\nvoid main() { c = undefined_thing; }\n";
    let result = render_scene(&gl_settings(), |gfx| {
        gfx.create_pipeline(&PipelineDesc {
            name: "broken",
            vertex_gl: triangle_gl("triangle.vert"),
            fragment_gl: Some(broken),
            ..Default::default()
        })
        .map(|_| Inspect(|_: &mut Frame<'_>| Ok(())))
    });
    let e = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("broken.frag") && e.contains("examples/shaders/broken.frag:3:") && e.contains("undefined_thing"), "{e}");
}

mod shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

fn triangle_gl(name: &str) -> Option<&'static str> {
    shaders::gl(name)
}

fn triangle_spirv(name: &str) -> &'static [u8] {
    shaders::get(name).unwrap_or_else(|| panic!("no example shader {name}"))
}

/// `spirv` without its `OpSourceExtension` instructions (where lucerna_build puts the GL form).
fn without_gl_source(spirv: &[u8]) -> Vec<u8> {
    let words: Vec<u32> = spirv.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    let mut out = words[..5].to_vec();
    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        if words[i] & 0xffff != 4 {
            out.extend_from_slice(&words[i..i + count]);
        }
        i += count.max(1);
    }
    out.iter().flat_map(|w| w.to_le_bytes()).collect()
}
