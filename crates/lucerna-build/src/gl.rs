//! The OpenGL form of a shader: the same GLSL source, with includes expanded and the
//! Vulkan-only qualifiers rewritten, so one source file serves both backends.
//!
//! - `#include "x"` is replaced by the file's text between `#line` directives; each file gets a
//!   source-string number, listed in a `// lucerna-gl-files:` comment after `#version`, so a GL
//!   compile log (`1:12(3): error …`) can be mapped back to `include/frame.glsl:12:3`.
//! - `layout(set = S, binding = B)` becomes `layout(binding = S·8 + B)`: GL has one binding
//!   space per resource kind and no sets ([`gl_binding`]).
//! - `layout(push_constant)` becomes `layout(std140, binding = 30)`: the GL backend feeds push
//!   constants through a uniform block there. std140 equals the push-constant layout for
//!   `vec4`, `mat4` and vec4-aligned members; scalar arrays differ, so keep such blocks vec4-based.
//! - Uniform blocks default to std140 and buffer blocks to std430, as in Vulkan GLSL.
//! - The GL form also travels inside the SPIR-V, as an `OpSourceExtension` string starting
//!   [`EMBED_PREFIX`] ([`embed`]): a source-level note with no semantic impact, which Vulkan
//!   ignores and the GL backend reads, so pipelines made from `get(name)` run on GL unchanged.
//! - `gl_VertexIndex` / `gl_InstanceIndex` are defined as GL's `gl_VertexID` / `gl_InstanceID`,
//!   and `LUCERNA_GL` is defined (Vulkan compiles see `VULKAN` instead).
//! - Specialization constants (`layout(constant_id = N) const T NAME = V;`, `bool`, `int` or
//!   `uint`) become `const T NAME = T(LUCERNA_SPEC_N);`, with `LUCERNA_SPEC_N` defined as `V`
//!   unless the program defines it first: the GL backend specializes a shader by inserting
//!   `#define LUCERNA_SPEC_N value` after `#version` ([`SPEC_PREFIX`]).

use std::fs;
use std::path::{Path, PathBuf};

use crate::BuildError;

/// What the embedded GL source's `OpSourceExtension` string starts with.
pub const EMBED_PREFIX: &str = "lucerna-gl:";

/// The macro a specialization constant `N` reads on GL: `LUCERNA_SPEC_N`.
pub const SPEC_PREFIX: &str = "LUCERNA_SPEC_";

const OP_SOURCE_EXTENSION: u32 = 4;

/// `spirv` with `gl_source` embedded as an `OpSourceExtension` (see the module docs), placed
/// where the debug section starts: after the capabilities, extensions, imports, memory model,
/// entry points and execution modes.
pub fn embed(spirv: &[u8], gl_source: &str) -> Result<Vec<u8>, String> {
    if spirv.len() < 20 || !spirv.len().is_multiple_of(4) {
        return Err(format!("{} bytes is not a SPIR-V module", spirv.len()));
    }
    let words: Vec<u32> = spirv.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    let mut at = 5;
    while at < words.len() {
        let (count, opcode) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        // OpCapability, OpExtension, OpExtInstImport, OpMemoryModel, OpEntryPoint, OpExecutionMode(Id).
        if count == 0 || !matches!(opcode, 17 | 10 | 11 | 14 | 15 | 16 | 331) {
            break;
        }
        at += count;
    }
    let mut text = format!("{EMBED_PREFIX}{gl_source}").into_bytes();
    text.push(0);
    text.resize(text.len().div_ceil(4) * 4, 0);
    let count = 1 + text.len() / 4;
    if count > 0xFFFF {
        return Err(format!("the GL source ({} bytes) is too long to embed in one SPIR-V instruction", gl_source.len()));
    }
    let mut out = Vec::with_capacity(spirv.len() + count * 4);
    for w in &words[..at] {
        out.extend_from_slice(&w.to_le_bytes());
    }
    out.extend_from_slice(&(((count as u32) << 16) | OP_SOURCE_EXTENSION).to_le_bytes());
    out.extend_from_slice(&text);
    for w in &words[at..] {
        out.extend_from_slice(&w.to_le_bytes());
    }
    Ok(out)
}

/// The uniform-block binding GL push constants live at.
pub const PUSH_CONSTANT_BINDING: u32 = 30;

/// The GL binding of Vulkan's `(set, binding)`.
pub const fn gl_binding(set: u32, binding: u32) -> u32 {
    set * 8 + binding
}

/// The GL source of the shader at `path`, and every file it read.
pub fn translate(path: &Path, include_dir: &Path, defines: &[(String, String)]) -> Result<(String, Vec<PathBuf>), BuildError> {
    let mut files = Vec::new();
    let mut body = String::new();
    let mut spec_defaults = Vec::new();
    expand(path, include_dir, &mut Expansion { files: &mut files, out: &mut body, spec_defaults: &mut spec_defaults }, 0)?;
    let mut lines = body.lines();
    let version = lines.next().unwrap_or_default();
    if !version.trim_start().starts_with("#version") {
        return Err(BuildError::Compile {
            path: path.to_path_buf(),
            message: format!("{}:1: error: the first line must be #version", path.display()),
        });
    }
    let names: Vec<String> = files.iter().enumerate().map(|(i, f)| format!("{i}={}", f.display())).collect();
    let mut out = format!("{version}\n// lucerna-gl-files: {}\n#define LUCERNA_GL 1\n", names.join(" "));
    out.push_str("#define gl_VertexIndex gl_VertexID\n#define gl_InstanceIndex gl_InstanceID\n");
    // Vulkan GLSL's block layouts; GL would default uniform blocks to `shared`.
    out.push_str("layout(std140) uniform;\nlayout(std430) buffer;\n");
    for (key, value) in defines {
        out.push_str(&format!("#define {key} {value}\n"));
    }
    for (id, value) in &spec_defaults {
        out.push_str(&format!("#ifndef {SPEC_PREFIX}{id}\n#define {SPEC_PREFIX}{id} {value}\n#endif\n"));
    }
    out.push_str("#line 2 0\n");
    for line in lines {
        out.push_str(line);
        out.push('\n');
    }
    Ok((out, files))
}

/// What expanding a shader collects: the files read, the text, and each specialization
/// constant's id and default value.
struct Expansion<'a> {
    files: &'a mut Vec<PathBuf>,
    out: &'a mut String,
    spec_defaults: &'a mut Vec<(u32, String)>,
}

fn expand(path: &Path, include_dir: &Path, x: &mut Expansion<'_>, depth: u32) -> Result<(), BuildError> {
    if depth > 32 {
        return Err(BuildError::Compile { path: path.to_path_buf(), message: "includes nested deeper than 32 (a cycle?)".into() });
    }
    let source = fs::read_to_string(path).map_err(|source| BuildError::Io { path: path.to_path_buf(), source })?;
    let number = x.files.len();
    x.files.push(path.to_path_buf());
    for (i, line) in source.lines().enumerate() {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix("#include") {
            let requested = rest.trim().trim_matches(|c| c == '"' || c == '<' || c == '>');
            let dir = path.parent().unwrap_or(Path::new(""));
            let candidates = [dir.join(requested), include_dir.join(requested)];
            let Some(found) = candidates.iter().find(|c| c.is_file()) else {
                let message = format!("{}:{}: error: cannot find include \"{requested}\"", path.display(), i + 1);
                return Err(BuildError::Compile { path: path.to_path_buf(), message });
            };
            x.out.push_str(&format!("#line 1 {}\n", x.files.len()));
            expand(found, include_dir, x, depth + 1)?;
            x.out.push_str(&format!("#line {} {number}\n", i + 2));
        } else if trimmed.starts_with("#extension GL_GOOGLE_include_directive") {
            x.out.push('\n');
        } else if let Some((id, ty, name, value)) = spec_constant(trimmed) {
            x.spec_defaults.push((id, value.to_string()));
            x.out.push_str(&format!("const {ty} {name} = {ty}({SPEC_PREFIX}{id});\n"));
        } else {
            x.out.push_str(&rewrite_layouts(line));
            x.out.push('\n');
        }
    }
    Ok(())
}

/// `(id, type, name, default)` of a `layout(constant_id = N) const T NAME = V;` line.
fn spec_constant(line: &str) -> Option<(u32, &str, &str, &str)> {
    let line = line.split("//").next().unwrap_or_default().trim_end();
    let rest = line.strip_prefix("layout")?.trim_start().strip_prefix('(')?;
    let (qualifiers, decl) = rest.split_once(')')?;
    let (key, id) = qualifiers.split_once('=')?;
    if key.trim() != "constant_id" {
        return None;
    }
    let id = id.trim().parse().ok()?;
    let decl = decl.trim().strip_prefix("const")?.trim_start();
    let (ty, rest) = decl.split_once(char::is_whitespace)?;
    let (name, value) = rest.split_once('=')?;
    let value = value.trim().strip_suffix(';')?.trim();
    Some((id, ty, name.trim(), value))
}

/// Rewrites every `layout(...)` qualifier list on a line (see the module docs).
pub fn rewrite_layouts(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(start) = rest.find("layout") {
        let after = &rest[start + 6..];
        let open = after.len() - after.trim_start().len();
        let Some(inner_start) = after[open..].strip_prefix('(') else {
            out.push_str(&rest[..start + 6]);
            rest = after;
            continue;
        };
        let Some(close) = inner_start.find(')') else { break };
        out.push_str(&rest[..start]);
        out.push_str("layout(");
        out.push_str(&rewrite_qualifiers(&inner_start[..close]));
        out.push(')');
        rest = &inner_start[close + 1..];
    }
    out.push_str(rest);
    out
}

fn rewrite_qualifiers(list: &str) -> String {
    let mut set = 0;
    let mut binding = None;
    let mut kept = Vec::new();
    for item in list.split(',') {
        let (key, value) = match item.split_once('=') {
            Some((k, v)) => (k.trim(), Some(v.trim())),
            None => (item.trim(), None),
        };
        match (key, value) {
            ("set", Some(v)) => set = v.parse().unwrap_or(0),
            ("binding", Some(v)) => binding = v.parse::<u32>().ok(),
            ("push_constant", None) => kept.push(format!("std140, binding = {PUSH_CONSTANT_BINDING}")),
            ("std430", None) if list.contains("push_constant") => {}
            _ => kept.push(item.trim().to_string()),
        }
    }
    if let Some(b) = binding {
        kept.push(format!("binding = {}", gl_binding(set, b)));
    }
    kept.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_fold_into_bindings_and_push_constants_become_a_block() {
        assert_eq!(rewrite_layouts("layout(set = 1, binding = 2) uniform sampler2D m;"), "layout(binding = 10) uniform sampler2D m;");
        assert_eq!(
            rewrite_layouts("layout(std430, set = 0, binding = 1) readonly buffer L {"),
            "layout(std430, binding = 1) readonly buffer L {"
        );
        assert_eq!(rewrite_layouts("layout(push_constant) uniform Push {"), "layout(std140, binding = 30) uniform Push {");
        assert_eq!(rewrite_layouts("layout(location = 0) in vec3 p; // layout stays"), "layout(location = 0) in vec3 p; // layout stays");
    }

    #[test]
    fn the_gl_source_is_embedded_after_the_entry_points() {
        // Header, OpCapability Shader, OpMemoryModel, OpEntryPoint (stub), OpName (debug section).
        let mut words = vec![0x0723_0203u32, 0x0001_0600, 0, 10, 0];
        words.extend([(2 << 16) | 17, 1, (3 << 16) | 14, 0, 1, (4 << 16) | 15, 0, 1, 0x6e69_616d, (3 << 16) | 5, 1, 0]);
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        let out = embed(&bytes, "void main() {}").unwrap();
        let out: Vec<u32> = out.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
        assert_eq!(out[..14], words[..14]);
        assert_eq!(out[14] & 0xffff, OP_SOURCE_EXTENSION);
        let count = (out[14] >> 16) as usize;
        let text: Vec<u8> = out[15..14 + count].iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
        assert_eq!(String::from_utf8(text).unwrap(), "lucerna-gl:void main() {}");
        assert_eq!(out[14 + count..], words[14..], "the rest follows unchanged");
    }

    #[test]
    fn specialization_constants_read_a_macro_with_their_default() {
        assert_eq!(spec_constant("layout(constant_id = 3) const bool LIT = true;"), Some((3, "bool", "LIT", "true")));
        assert_eq!(spec_constant("layout(constant_id=7) const uint N = 4u; // lights"), Some((7, "uint", "N", "4u")));
        assert_eq!(spec_constant("layout(location = 0) in vec3 p;"), None);
        let dir = std::env::temp_dir().join(format!("lucerna-build-spec-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("s.frag"), "#version 450\nlayout(constant_id = 2) const bool HAS_MAP = false;\nvoid main() {}\n").unwrap();
        let (text, _) = translate(&dir.join("s.frag"), &dir.join("include"), &[]).unwrap();
        assert!(text.contains("#ifndef LUCERNA_SPEC_2\n#define LUCERNA_SPEC_2 false\n#endif\n#line 2 0\n"), "{text}");
        assert!(text.contains("const bool HAS_MAP = bool(LUCERNA_SPEC_2);\nvoid main() {}"), "{text}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn includes_are_expanded_with_line_directives() {
        let dir = std::env::temp_dir().join(format!("lucerna-build-gl-{}", std::process::id()));
        fs::create_dir_all(dir.join("include")).unwrap();
        fs::write(dir.join("include/a.glsl"), "float a() { return 1.0; }\n").unwrap();
        fs::write(dir.join("s.frag"), "#version 450\n#include \"a.glsl\"\nvoid main() {}\n").unwrap();
        let (text, files) = translate(&dir.join("s.frag"), &dir.join("include"), &[]).unwrap();
        assert_eq!(files.len(), 2);
        assert!(text.starts_with("#version 450\n// lucerna-gl-files: 0="), "{text}");
        assert!(text.contains("#line 1 1\nfloat a() { return 1.0; }\n#line 3 0\nvoid main() {}"), "{text}");
        fs::remove_dir_all(dir).unwrap();
    }
}
