//! User pipelines on GL: the GL form of the pipeline's GLSL, a vertex array made from the same
//! `VertexLayout`, and the fixed-function state set at each draw. The GL source is the one
//! `lucerna_build` embeds in the SPIR-V (an `OpSourceExtension` string, see
//! `lucerna_build::gl::embed`), so a pipeline made for Vulkan runs on GL unchanged;
//! `GraphicsPipelineDesc::vertex_gl` / `fragment_gl` override it (SPIR-V from elsewhere).

use std::sync::Arc;

use ash::vk;
use glow::HasContext;

use super::resources::{GarbageQueue, GlGarbage};
use super::scene::set_blend;
use crate::backend::vulkan::shader::{literal_string, spirv_words};
use crate::backend::vulkan::{Blend, GraphicsPipelineDesc};
use crate::error::{Error, Result};

/// A user pipeline on GL.
pub struct GlPipeline {
    /// Debug name.
    pub name: String,
    /// Bytes of push constants (fed through the uniform block at the push-constant binding).
    pub push_constant_size: u32,
    pub(crate) program: glow::Program,
    pub(crate) vao: glow::VertexArray,
    pub(crate) strides: Vec<u32>,
    pub(crate) mode: u32,
    state: State,
    garbage: Arc<GarbageQueue>,
}

#[derive(Debug, Clone, Copy)]
struct State {
    cull: Option<u32>,
    wireframe: bool,
    depth_test: bool,
    depth_write: bool,
    blend: bool,
}

impl Drop for GlPipeline {
    fn drop(&mut self) {
        self.garbage.push(GlGarbage::Program(self.program));
        self.garbage.push(GlGarbage::VertexArray(self.vao));
    }
}

/// Components, type and normalisation of a vertex format; integers are read as integers.
fn attribute_format(format: vk::Format) -> Option<(i32, u32, bool, bool)> {
    Some(match format {
        vk::Format::R32_SFLOAT => (1, glow::FLOAT, false, false),
        vk::Format::R32G32_SFLOAT => (2, glow::FLOAT, false, false),
        vk::Format::R32G32B32_SFLOAT => (3, glow::FLOAT, false, false),
        vk::Format::R32G32B32A32_SFLOAT => (4, glow::FLOAT, false, false),
        vk::Format::R8G8B8A8_UNORM => (4, glow::UNSIGNED_BYTE, true, false),
        vk::Format::R32_UINT => (1, glow::UNSIGNED_INT, false, true),
        vk::Format::R32G32_UINT => (2, glow::UNSIGNED_INT, false, true),
        vk::Format::R32G32B32A32_UINT => (4, glow::UNSIGNED_INT, false, true),
        _ => return None,
    })
}

/// The GL source `lucerna_build` embedded in a SPIR-V module, if any.
pub fn embedded_gl(spirv: &[u8]) -> Option<String> {
    const PREFIX: &str = "lucerna-gl:"; // lucerna_build::gl::EMBED_PREFIX
    let words = spirv_words("embedded GL source", spirv).ok()?;
    let mut i = 5;
    while i < words.len() {
        let (count, opcode) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        if count == 0 || i + count > words.len() {
            return None;
        }
        match opcode {
            // OpSourceExtension, in the debug section.
            4 => {
                if let Some(text) = literal_string(&words[i + 1..i + count]).strip_prefix(PREFIX) {
                    return Some(text.to_string());
                }
            }
            54 => return None, // OpFunction: past every debug instruction
            _ => {}
        }
        i += count;
    }
    None
}

/// Builds `desc` for GL.
///
/// # Safety
/// `gl` is current on this thread.
pub unsafe fn create(gl: &glow::Context, desc: &GraphicsPipelineDesc<'_>, garbage: &Arc<GarbageQueue>) -> Result<GlPipeline> {
    let missing = |stage: &str| Error::Shader {
        name: desc.name.into(),
        reason: format!(
            "the {stage} SPIR-V carries no GL source (it was not compiled by lucerna_build): set GraphicsPipelineDesc::{stage}_gl to its GLSL in the GL form (lucerna_build::gl)"
        ),
    };
    let vertex = desc.vertex_gl.map(str::to_string).or_else(|| embedded_gl(desc.vertex_spirv)).ok_or_else(|| missing("vertex"))?;
    let fragment = desc.fragment_gl.map(str::to_string).or_else(|| embedded_gl(desc.fragment_spirv)).ok_or_else(|| missing("fragment"))?;
    let (vertex, fragment) = (vertex.as_str(), fragment.as_str());
    let mode = match desc.topology {
        vk::PrimitiveTopology::TRIANGLE_LIST => glow::TRIANGLES,
        vk::PrimitiveTopology::TRIANGLE_STRIP => glow::TRIANGLE_STRIP,
        vk::PrimitiveTopology::LINE_LIST => glow::LINES,
        vk::PrimitiveTopology::LINE_STRIP => glow::LINE_STRIP,
        vk::PrimitiveTopology::POINT_LIST => glow::POINTS,
        other => return Err(Error::InvalidArgument(format!("pipeline {}: topology {other:?} is not supported on GL", desc.name))),
    };
    let cull = match desc.cull_mode {
        vk::CullModeFlags::NONE => None,
        vk::CullModeFlags::BACK => Some(glow::BACK),
        vk::CullModeFlags::FRONT => Some(glow::FRONT),
        _ => Some(glow::FRONT_AND_BACK),
    };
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
            let Some((components, kind, normalized, integer)) = attribute_format(a.format) else {
                gl.bind_vertex_array(None);
                gl.delete_vertex_array(vao);
                gl.delete_program(program);
                return Err(Error::InvalidArgument(format!("pipeline {}: vertex format {:?} is not supported on GL", desc.name, a.format)));
            };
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
            name: desc.name.to_string(),
            push_constant_size: desc.push_constant_size,
            program,
            vao,
            strides: desc.vertex_layout.strides.clone(),
            mode,
            state: State {
                cull,
                wireframe: desc.polygon_mode == vk::PolygonMode::LINE,
                depth_test: desc.depth_test,
                depth_write: desc.depth_write,
                blend: desc.blend == Blend::Alpha,
            },
            garbage: garbage.clone(),
        })
    }
}

impl GlPipeline {
    /// Sets this pipeline's program, vertex array and fixed-function state.
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the pipeline was made in.
    pub(crate) unsafe fn bind(&self, gl: &glow::Context) {
        let s = self.state;
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            match s.cull {
                Some(face) => {
                    gl.enable(glow::CULL_FACE);
                    gl.cull_face(face);
                }
                None => gl.disable(glow::CULL_FACE),
            }
            gl.polygon_mode(glow::FRONT_AND_BACK, if s.wireframe { glow::LINE } else { glow::FILL });
            if s.depth_test {
                gl.enable(glow::DEPTH_TEST);
                gl.depth_func(glow::LESS);
                gl.depth_mask(s.depth_write);
            } else {
                gl.disable(glow::DEPTH_TEST);
            }
            set_blend(gl, s.blend);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_shader_carries_its_gl_form() {
        for (name, spirv) in crate::render::shaders::SHADERS {
            assert_eq!(embedded_gl(spirv).as_deref(), crate::render::shaders::gl(name), "{name}");
        }
        assert_eq!(embedded_gl(b"not spirv at all, no"), None);
    }
}
