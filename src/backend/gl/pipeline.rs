//! User pipelines on GL: the GL form of the pipeline's GLSL, a vertex array made from the same
//! `VertexLayout`, and the render state set at each draw. The GL source is the one
//! `lucerna_build` embeds in the SPIR-V (an `OpSourceExtension` string, see
//! `lucerna_build::gl::embed`), so a pipeline made for Vulkan runs on GL unchanged;
//! `PipelineDesc::vertex_gl` / `fragment_gl` override it (SPIR-V from elsewhere).

use std::sync::Arc;

use glow::HasContext;

use super::resources::{GarbageQueue, GlGarbage};
use super::state;
use crate::backend::desc::{PipelineDesc, RenderState, VertexFormat};
use crate::backend::shader::{embedded_gl, specialize_gl};
use crate::error::{Error, Result};

/// A user pipeline on GL.
pub struct GlPipeline {
    pub(crate) program: glow::Program,
    pub(crate) vao: glow::VertexArray,
    pub(crate) strides: Vec<u32>,
    pub(crate) mode: u32,
    state: RenderState,
    garbage: Arc<GarbageQueue>,
}

impl Drop for GlPipeline {
    fn drop(&mut self) {
        self.garbage.push(GlGarbage::Program(self.program));
        self.garbage.push(GlGarbage::VertexArray(self.vao));
    }
}

/// Components, type and normalisation of a vertex format; integers are read as integers.
fn attribute_format(format: VertexFormat) -> (i32, u32, bool, bool) {
    match format {
        VertexFormat::Float32 => (1, glow::FLOAT, false, false),
        VertexFormat::Float32x2 => (2, glow::FLOAT, false, false),
        VertexFormat::Float32x3 => (3, glow::FLOAT, false, false),
        VertexFormat::Float32x4 => (4, glow::FLOAT, false, false),
        VertexFormat::Unorm8x4 => (4, glow::UNSIGNED_BYTE, true, false),
        VertexFormat::Uint32 => (1, glow::UNSIGNED_INT, false, true),
        VertexFormat::Uint32x2 => (2, glow::UNSIGNED_INT, false, true),
        VertexFormat::Uint32x4 => (4, glow::UNSIGNED_INT, false, true),
    }
}

/// Builds `desc` for GL.
///
/// # Safety
/// `gl` is current on this thread.
pub unsafe fn create(gl: &glow::Context, desc: &PipelineDesc<'_>, garbage: &Arc<GarbageQueue>) -> Result<GlPipeline> {
    let missing = |stage: &str| Error::Shader {
        name: desc.name.into(),
        reason: format!(
            "the {stage} SPIR-V carries no GL source (it was not compiled by lucerna_build): set PipelineDesc::{stage}_gl to its GLSL in the GL form (lucerna_build::gl)"
        ),
    };
    let vertex = desc.vertex_gl.map(str::to_string).or_else(|| embedded_gl(desc.vertex_spirv)).ok_or_else(|| missing("vertex"))?;
    let fragment = desc.fragment_gl.map(str::to_string).or_else(|| embedded_gl(desc.fragment_spirv)).ok_or_else(|| missing("fragment"))?;
    let (vertex, fragment) = (specialize_gl(&vertex, desc.specialization), specialize_gl(&fragment, desc.specialization));
    let (vertex, fragment) = (vertex.as_str(), fragment.as_str());
    // SAFETY: the caller guarantees a current context; the program is deleted on failure.
    unsafe {
        let program =
            super::program::link(gl, desc.name, (&format!("{}.vert", desc.name), vertex), (&format!("{}.frag", desc.name), fragment))?;
        let vao = match gl.create_vertex_array() {
            Ok(v) => v,
            Err(e) => {
                gl.delete_program(program);
                return Err(Error::Gl(format!("glCreateVertexArray {}: {e}", desc.name)));
            }
        };
        gl.bind_vertex_array(Some(vao));
        for a in &desc.vertex_layout.attributes {
            let (components, kind, normalized, integer) = attribute_format(a.format);
            gl.enable_vertex_attrib_array(a.location);
            if integer {
                gl.vertex_attrib_format_i32(a.location, components, kind, a.offset);
            } else {
                gl.vertex_attrib_format_f32(a.location, components, kind, normalized, a.offset);
            }
            gl.vertex_attrib_binding(a.location, a.binding);
        }
        for &binding in &desc.vertex_layout.instance_bindings {
            gl.vertex_binding_divisor(binding, 1);
        }
        gl.bind_vertex_array(None);
        gl.object_label(glow::VERTEX_ARRAY, vao.0.get(), Some(desc.name));
        Ok(GlPipeline {
            program,
            vao,
            strides: desc.vertex_layout.strides.clone(),
            mode: state::mode(desc.topology),
            state: desc.state(),
            garbage: garbage.clone(),
        })
    }
}

impl GlPipeline {
    /// Sets this pipeline's program, vertex array and render state.
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the pipeline was made in.
    pub(crate) unsafe fn bind(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            state::apply(gl, &self.state);
        }
    }
}
