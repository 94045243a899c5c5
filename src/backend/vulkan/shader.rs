//! SPIR-V modules and the little reflection lucerna checks host layouts against.

use std::collections::HashMap;

use ash::vk;

use super::device::Device;
use crate::error::{Error, Result, VkResultExt};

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
pub(crate) fn literal_string(words: &[u32]) -> String {
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

impl Device {
    /// Creates a shader module from SPIR-V bytes (checked, then named `name`).
    pub fn create_shader_module(&self, name: &str, bytes: &[u8]) -> Result<vk::ShaderModule> {
        let words = spirv_words(name, bytes)?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: `words` is a whole SPIR-V module.
        let module = unsafe { self.raw.create_shader_module(&info, None) }.vk("vkCreateShaderModule", name)?;
        self.set_name(module, name);
        Ok(module)
    }
}
