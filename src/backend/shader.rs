//! SPIR-V, read on the CPU by both backends: the little reflection lucerna checks pipelines
//! against (entry points, vertex inputs, push-constant size, bindings), and the GL source
//! `lucerna_build` embeds in a module (`lucerna_build::gl::embed`).

use std::collections::HashMap;

use super::desc::{PipelineDesc, VertexLayout};
use crate::error::{Error, Result};

const SPIRV_MAGIC: u32 = 0x0723_0203;

/// A shader stage's execution model, as SPIR-V numbers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Vertex shader (ExecutionModel 0).
    Vertex,
    /// Fragment shader (ExecutionModel 4).
    Fragment,
    /// Compute shader (ExecutionModel 5).
    Compute,
    /// Any other model.
    Other(u32),
}

/// What a SPIR-V module declares, as far as the host cares.
#[derive(Debug, Clone, Default)]
pub struct ShaderInfo {
    /// `(stage, name)` of each entry point.
    pub entry_points: Vec<(Stage, String)>,
    /// `location`s of user (non-built-in) input variables, sorted.
    pub inputs: Vec<u32>,
    /// `location`s of user output variables, sorted.
    pub outputs: Vec<u32>,
    /// Size in bytes of the push-constant block (0 when none).
    pub push_constant_size: u32,
    /// `(set, binding)` of every descriptor-backed variable, sorted.
    pub bindings: Vec<(u32, u32)>,
}

/// Converts SPIR-V bytes to words, checking length and magic number.
pub fn spirv_words(name: &str, bytes: &[u8]) -> Result<Vec<u32>> {
    let bad = |reason: String| Error::Shader { name: name.into(), reason };
    if bytes.len() % 4 != 0 || bytes.len() < 20 {
        return Err(bad(format!("{} bytes is not a SPIR-V module (needs a 20-byte header and whole words)", bytes.len())));
    }
    let words: Vec<u32> = bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    if words[0] != SPIRV_MAGIC {
        return Err(bad(format!("bad magic number {:#010x} (expected {SPIRV_MAGIC:#010x})", words[0])));
    }
    Ok(words)
}

/// Reads entry points, interface locations, push-constant size and bindings from a module.
pub fn reflect(name: &str, bytes: &[u8]) -> Result<ShaderInfo> {
    let words = spirv_words(name, bytes)?;
    let bad = |reason: &str| Error::Shader { name: name.into(), reason: reason.into() };
    let mut info = ShaderInfo::default();
    let mut decorations: HashMap<(u32, u32), u32> = HashMap::new(); // (id, decoration) -> value
    let mut member_offsets: HashMap<(u32, u32), u32> = HashMap::new(); // (struct, member) -> offset
    let mut member_matrix_stride: HashMap<(u32, u32), u32> = HashMap::new();
    let mut builtins: Vec<u32> = Vec::new();
    let mut types: HashMap<u32, Vec<u32>> = HashMap::new(); // id -> [opcode, operands after result]
    let mut constants: HashMap<u32, u32> = HashMap::new();
    let mut variables: Vec<(u32, u32, u32)> = Vec::new(); // (pointer type, id, storage class)

    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        let opcode = words[i] & 0xffff;
        if count == 0 || i + count > words.len() {
            return Err(bad("truncated instruction stream"));
        }
        let ops = &words[i + 1..i + count];
        match opcode {
            15 if ops.len() >= 2 => {
                let model = match ops[0] {
                    0 => Stage::Vertex,
                    4 => Stage::Fragment,
                    5 => Stage::Compute,
                    m => Stage::Other(m),
                };
                info.entry_points.push((model, literal_string(&ops[2..])));
            }
            71 if ops.len() >= 2 => {
                if ops[1] == 11 {
                    builtins.push(ops[0]);
                }
                decorations.insert((ops[0], ops[1]), ops.get(2).copied().unwrap_or(0));
            }
            72 if ops.len() >= 3 => match ops[2] {
                11 => builtins.push(ops[0]),
                35 => {
                    member_offsets.insert((ops[0], ops[1]), ops.get(3).copied().unwrap_or(0));
                }
                7 => {
                    member_matrix_stride.insert((ops[0], ops[1]), ops.get(3).copied().unwrap_or(0));
                }
                _ => {}
            },
            21..=24 | 28 | 30 | 32 if !ops.is_empty() => {
                let mut entry = vec![opcode];
                entry.extend_from_slice(&ops[1..]);
                types.insert(ops[0], entry);
            }
            43 if ops.len() >= 3 => {
                constants.insert(ops[1], ops[2]);
            }
            59 if ops.len() >= 3 => variables.push((ops[0], ops[1], ops[2])),
            _ => {}
        }
        i += count;
    }

    let layout = Layout {
        types: &types,
        constants: &constants,
        member_offsets: &member_offsets,
        member_matrix_stride: &member_matrix_stride,
        decorations: &decorations,
    };
    for &(pointer_type, id, storage) in &variables {
        let pointee = types.get(&pointer_type).and_then(|t| t.get(2)).copied();
        let is_builtin = builtins.contains(&id) || pointee.is_some_and(|t| builtins.contains(&t));
        match storage {
            1 | 3 if !is_builtin => {
                if let Some(&loc) = decorations.get(&(id, 30)) {
                    if storage == 1 { info.inputs.push(loc) } else { info.outputs.push(loc) }
                }
            }
            9 => {
                if let Some(t) = pointee {
                    info.push_constant_size = info.push_constant_size.max(layout.size_of(t, None));
                }
            }
            0 | 2 | 12 => {
                if let (Some(&set), Some(&binding)) = (decorations.get(&(id, 34)), decorations.get(&(id, 33))) {
                    info.bindings.push((set, binding));
                }
            }
            _ => {}
        }
    }
    info.inputs.sort_unstable();
    info.outputs.sort_unstable();
    info.bindings.sort_unstable();
    Ok(info)
}

struct Layout<'a> {
    types: &'a HashMap<u32, Vec<u32>>,
    constants: &'a HashMap<u32, u32>,
    member_offsets: &'a HashMap<(u32, u32), u32>,
    member_matrix_stride: &'a HashMap<(u32, u32), u32>,
    decorations: &'a HashMap<(u32, u32), u32>,
}

impl Layout<'_> {
    /// Size in bytes of an explicitly laid-out type (`matrix_stride` from the enclosing member).
    fn size_of(&self, id: u32, matrix_stride: Option<u32>) -> u32 {
        let Some(t) = self.types.get(&id) else { return 0 };
        match (t[0], &t[1..]) {
            (21 | 22, [width, ..]) => width / 8,
            (23, [component, count, ..]) => self.size_of(*component, None) * count,
            (24, [column, count, ..]) => matrix_stride.unwrap_or_else(|| self.size_of(*column, None)) * count,
            (28, [element, length, ..]) => {
                let stride = self.decorations.get(&(id, 6)).copied().unwrap_or_else(|| self.size_of(*element, None));
                stride * self.constants.get(length).copied().unwrap_or(0)
            }
            (30, members) => (0..members.len() as u32)
                .map(|m| {
                    let offset = self.member_offsets.get(&(id, m)).copied().unwrap_or(0);
                    offset + self.size_of(members[m as usize], self.member_matrix_stride.get(&(id, m)).copied())
                })
                .max()
                .unwrap_or(0),
            _ => 0,
        }
    }
}

/// A SPIR-V literal string (UTF-8, NUL-terminated, packed little-endian into words).
pub fn literal_string(words: &[u32]) -> String {
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Checks the shaders of a pipeline against what feeds them: entry points `main`, every vertex
/// input location provided by `layout`, push constants no larger than `push_constant_size`.
/// Errors name the shader (`NAME.vert` / `NAME.frag`).
pub fn check_shaders(name: &str, vertex_spirv: &[u8], fragment_spirv: &[u8], layout: &VertexLayout, push_constant_size: u32) -> Result<()> {
    let vs_name = format!("{name}.vert");
    let fs_name = format!("{name}.frag");
    let vs = reflect(&vs_name, vertex_spirv)?;
    let fs = reflect(&fs_name, fragment_spirv)?;
    let fail = |name: &str, reason: String| Err(Error::Shader { name: name.into(), reason });
    if !vs.entry_points.iter().any(|(s, n)| *s == Stage::Vertex && n == "main") {
        return fail(&vs_name, "no vertex entry point `main`".into());
    }
    if !fs.entry_points.iter().any(|(s, n)| *s == Stage::Fragment && n == "main") {
        return fail(&fs_name, "no fragment entry point `main`".into());
    }
    for location in &vs.inputs {
        if !layout.attributes.iter().any(|a| a.location == *location) {
            return fail(&vs_name, format!("reads vertex input location {location}, which the vertex layout does not provide"));
        }
    }
    for (shader, info) in [(&vs_name, &vs), (&fs_name, &fs)] {
        if info.push_constant_size > push_constant_size {
            return fail(
                shader,
                format!("declares {} bytes of push constants but the pipeline provides {push_constant_size}", info.push_constant_size),
            );
        }
    }
    Ok(())
}

/// [`check_shaders`] for a pipeline description. GL-only pipelines (GLSL for both stages and
/// no SPIR-V) have nothing to check here; the GL compiler checks them.
pub fn check_pipeline(desc: &PipelineDesc<'_>) -> Result<()> {
    let gl_only = desc.vertex_spirv.is_empty() && desc.fragment_spirv.is_empty() && desc.vertex_gl.is_some() && desc.fragment_gl.is_some();
    if gl_only {
        return Ok(());
    }
    check_shaders(desc.name, desc.vertex_spirv, desc.fragment_spirv, &desc.vertex_layout, desc.push_constant_size)
}

/// `gl_source` (the GL form `lucerna_build` writes) with its specialization constants set:
/// `(constant_id, value)` pairs become `#define LUCERNA_SPEC_<id> <value>u` after `#version`,
/// which the GL form's `const T NAME = T(LUCERNA_SPEC_<id>);` reads (bool, int and uint
/// constants). Ids the shader does not declare change nothing, as on Vulkan.
pub fn specialize_gl(gl_source: &str, constants: &[(u32, u32)]) -> String {
    if constants.is_empty() {
        return gl_source.to_string();
    }
    let (version, rest) = gl_source.split_once('\n').unwrap_or((gl_source, ""));
    let mut out = String::with_capacity(gl_source.len() + 40 * constants.len());
    out.push_str(version);
    out.push('\n');
    for (id, value) in constants {
        out.push_str(&format!("#define LUCERNA_SPEC_{id} {value}u\n"));
    }
    out.push_str(rest);
    out
}

/// What `lucerna_build::gl::EMBED_PREFIX` starts the embedded GL source with.
const EMBED_PREFIX: &str = "lucerna-gl:";

/// The GL source `lucerna_build` embedded in a SPIR-V module (an `OpSourceExtension` string,
/// which Vulkan ignores), if any.
pub fn embedded_gl(spirv: &[u8]) -> Option<String> {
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
                if let Some(text) = literal_string(&words[i + 1..i + count]).strip_prefix(EMBED_PREFIX) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_shader_carries_its_gl_form() {
        for (name, spirv) in crate::shaders::SHADERS {
            assert_eq!(embedded_gl(spirv).as_deref(), crate::shaders::gl(name), "{name}");
        }
        assert_eq!(embedded_gl(b"not spirv at all, no"), None);
    }

    #[test]
    fn gl_specialization_defines_the_macros_right_after_the_version() {
        let gl = "#version 450\n#ifndef LUCERNA_SPEC_1\n#define LUCERNA_SPEC_1 true\n#endif\nconst bool M = bool(LUCERNA_SPEC_1);\n";
        let s = specialize_gl(gl, &[(1, 0), (9, 1)]);
        assert!(s.starts_with("#version 450\n#define LUCERNA_SPEC_1 0u\n#define LUCERNA_SPEC_9 1u\n#ifndef"), "{s}");
        assert_eq!(specialize_gl(gl, &[]), gl);
    }
}
