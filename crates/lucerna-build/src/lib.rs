//! Compile GLSL to SPIR-V from a build script, with the linking that works on Debian.
//!
//! lucerna's own `build.rs` uses this crate, and so can yours:
//!
//! ```no_run
//! // in build.rs's `fn main`:
//! lucerna_build::compile_shaders_or_exit("shaders");
//! ```
//!
//! Every `*.vert`, `*.frag` and `*.comp` below the folder is compiled to
//! `$OUT_DIR/shaders/<relative path>.spv`, `#include "file.glsl"` resolves next to the including
//! file and then in `<folder>/include/`, and `$OUT_DIR/shaders.rs` lists them all
//! ([`compile_shaders_to_or_exit`] picks another name than `shaders`):
//!
//! ```ignore
//! mod shaders {
//!     include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
//! }
//! // shaders::SHADERS: &[(&str, &[u8])] = &[("triangle.vert", include_bytes!(...)), ...];
//! // shaders::get("triangle.vert"): Option<&'static [u8]>
//! // shaders::gl("triangle.vert"): Option<&'static str> (the OpenGL form, see [`gl`])
//! ```

#![warn(missing_docs)]

// Linked only for its build script's link lines (static glslang / SPIRV-Tools).
use lucerna_shaderc_link as _;

use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

pub mod gl;

/// One shader source that compiled.
#[derive(Debug, Clone)]
pub struct CompiledShader {
    /// Path relative to the shader folder, with `/` separators, e.g. `"triangle.vert"`.
    pub name: String,
    /// Where the SPIR-V was written.
    pub spv_path: PathBuf,
    /// Where the OpenGL form of the same source was written (see [`gl`]).
    pub gl_path: PathBuf,
    /// Every file read to build it (the source and its includes), for `rerun-if-changed`.
    pub dependencies: Vec<PathBuf>,
}

/// Why a shader folder did not compile.
#[derive(Debug)]
pub enum BuildError {
    /// Reading or writing a file failed.
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// glslang rejected a shader; `message` holds `file:line: error: text` lines.
    Compile {
        /// The shader source.
        path: PathBuf,
        /// The compiler's message.
        message: String,
    },
    /// shaderc itself could not start.
    Compiler(String),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            BuildError::Compile { path, message } => {
                write!(f, "shader {} failed to compile:\n{message}", path.display())
            }
            BuildError::Compiler(message) => write!(f, "shaderc: {message}"),
        }
    }
}

impl std::error::Error for BuildError {}

/// Shader options: preprocessor macros shared with host code, optimisation.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// `#define NAME VALUE` for every shader.
    pub defines: Vec<(String, String)>,
    /// Optimise for performance (otherwise: no optimisation, full debug info names).
    pub optimize: bool,
}

/// Compiles every shader below `src_dir` into `out_dir/<name>/`, and writes the index
/// `out_dir/<name>.rs` (a `SHADERS` constant of names and SPIR-V bytes).
pub fn compile_dir(src_dir: &Path, out_dir: &Path, name: &str, options: &Options) -> Result<Vec<CompiledShader>, BuildError> {
    let compiler = shaderc::Compiler::new().map_err(|e| BuildError::Compiler(e.to_string()))?;
    let mut sources = Vec::new();
    collect_sources(src_dir, &mut sources)?;
    sources.sort();
    let mut compiled = Vec::new();
    for path in &sources {
        compiled.push(compile_one(&compiler, src_dir, path, &out_dir.join(name), options)?);
    }
    write_index(&out_dir.join(format!("{name}.rs")), &compiled)?;
    Ok(compiled)
}

/// For a build script: compiles `src_dir` (relative to the crate) into `$OUT_DIR`, prints the
/// `rerun-if-changed` lines, and on a GLSL error prints file, line and message and exits 1.
pub fn compile_shaders_or_exit(src_dir: impl AsRef<Path>) {
    compile_shaders_to_or_exit(src_dir, "shaders");
}

/// Like [`compile_shaders_or_exit`], with outputs in `$OUT_DIR/<name>/` and index `$OUT_DIR/<name>.rs`.
pub fn compile_shaders_to_or_exit(src_dir: impl AsRef<Path>, name: &str) {
    let src_dir = src_dir.as_ref();
    let Some(out_dir) = std::env::var_os("OUT_DIR").map(PathBuf::from) else {
        eprintln!("lucerna-build: OUT_DIR is not set; call this from a build script");
        std::process::exit(1);
    };
    println!("cargo:rerun-if-changed={}", src_dir.display());
    let options = Options { optimize: std::env::var("PROFILE").is_ok_and(|p| p == "release"), ..Options::default() };
    match compile_dir(src_dir, &out_dir, name, &options) {
        Ok(compiled) => {
            for shader in &compiled {
                for dep in &shader.dependencies {
                    println!("cargo:rerun-if-changed={}", dep.display());
                }
            }
        }
        Err(err) => {
            eprintln!("error: {err}");
            std::process::exit(1);
        }
    }
}

fn collect_sources(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), BuildError> {
    let io = |source| BuildError::Io { path: dir.to_path_buf(), source };
    for entry in fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_dir() {
            collect_sources(&path, out)?;
        } else if stage_of(&path).is_some() {
            out.push(path);
        }
    }
    Ok(())
}

fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    match path.extension()?.to_str()? {
        "vert" => Some(shaderc::ShaderKind::Vertex),
        "frag" => Some(shaderc::ShaderKind::Fragment),
        "comp" => Some(shaderc::ShaderKind::Compute),
        _ => None,
    }
}

/// One shader compiled in memory ([`compile_file`]).
#[derive(Debug, Clone)]
pub struct CompiledSource {
    /// SPIR-V with the OpenGL form embedded (see [`gl`]), as lucerna's pipelines take it.
    pub spirv: Vec<u8>,
    /// The OpenGL form alone.
    pub gl_source: String,
    /// Every file read to build it: the source first, then its includes.
    pub dependencies: Vec<PathBuf>,
    /// The compiler's warnings (`file:line: warning: text` lines), empty when none.
    pub warnings: String,
}

/// Compiles one `.vert`, `.frag` or `.comp` file at run time (what a build script does for a
/// folder, for shader hot reload): `#include "file.glsl"` resolves next to the including file,
/// then in `include_dir`.
pub fn compile_file(path: &Path, include_dir: &Path, options: &Options) -> Result<CompiledSource, BuildError> {
    let compiler = shaderc::Compiler::new().map_err(|e| BuildError::Compiler(e.to_string()))?;
    compile_source(&compiler, path, include_dir, options)
}

fn compile_source(compiler: &shaderc::Compiler, path: &Path, include_dir: &Path, options: &Options) -> Result<CompiledSource, BuildError> {
    let source = fs::read_to_string(path).map_err(|source| BuildError::Io { path: path.to_path_buf(), source })?;
    let kind = stage_of(path).ok_or_else(|| BuildError::Compiler(format!("{}: unknown stage (.vert, .frag or .comp)", path.display())))?;

    let mut opts = shaderc::CompileOptions::new().map_err(|e| BuildError::Compiler(e.to_string()))?;
    opts.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_3 as u32);
    opts.set_source_language(shaderc::SourceLanguage::GLSL);
    opts.set_generate_debug_info();
    if options.optimize {
        opts.set_optimization_level(shaderc::OptimizationLevel::Performance);
    }
    for (key, value) in &options.defines {
        opts.add_macro_definition(key, Some(value));
    }
    let search_dir = include_dir.to_path_buf();
    let dependencies = std::rc::Rc::new(std::cell::RefCell::new(vec![path.to_path_buf()]));
    let deps = dependencies.clone();
    opts.set_include_callback(move |requested, _kind, requester, _depth| {
        let requester_dir = Path::new(requester).parent().map(Path::to_path_buf).unwrap_or_default();
        let candidates = [requester_dir.join(requested), search_dir.join(requested)];
        let found = candidates.iter().find(|c| c.is_file()).ok_or_else(|| {
            format!("cannot find include \"{requested}\" (looked in {} and {})", requester_dir.display(), search_dir.display())
        })?;
        let content = fs::read_to_string(found).map_err(|e| format!("{}: {e}", found.display()))?;
        deps.borrow_mut().push(found.clone());
        Ok(shaderc::ResolvedInclude { resolved_name: found.display().to_string(), content })
    });

    let file_name = path.display().to_string();
    let artifact = compiler
        .compile_into_spirv(&source, kind, &file_name, "main", Some(&opts))
        .map_err(|e| BuildError::Compile { path: path.to_path_buf(), message: e.to_string() })?;
    let warnings = if artifact.get_num_warnings() > 0 { artifact.get_warning_messages() } else { String::new() };
    drop(opts);
    let (gl_source, _) = gl::translate(path, include_dir, &options.defines)?;
    let spirv =
        gl::embed(artifact.as_binary_u8(), &gl_source).map_err(|message| BuildError::Compile { path: path.to_path_buf(), message })?;
    let dependencies = dependencies.borrow().clone();
    Ok(CompiledSource { spirv, gl_source, dependencies, warnings })
}

fn compile_one(
    compiler: &shaderc::Compiler,
    src_dir: &Path,
    path: &Path,
    out_dir: &Path,
    options: &Options,
) -> Result<CompiledShader, BuildError> {
    let name = relative_name(src_dir, path);
    let include_dir = src_dir.join("include");
    let compiled = compile_source(compiler, path, &include_dir, options)?;
    // Build scripts surface warnings through cargo; a warning is worth seeing, not failing.
    for line in compiled.warnings.lines() {
        println!("cargo:warning={line}");
    }
    let spv_path = out_dir.join(format!("{name}.spv"));
    if let Some(parent) = spv_path.parent() {
        fs::create_dir_all(parent).map_err(|source| BuildError::Io { path: parent.to_path_buf(), source })?;
    }
    fs::write(&spv_path, &compiled.spirv).map_err(|source| BuildError::Io { path: spv_path.clone(), source })?;
    let gl_path = out_dir.join(format!("{name}.gl"));
    fs::write(&gl_path, &compiled.gl_source).map_err(|source| BuildError::Io { path: gl_path.clone(), source })?;
    Ok(CompiledShader { name, spv_path, gl_path, dependencies: compiled.dependencies })
}

fn relative_name(src_dir: &Path, path: &Path) -> String {
    let rel = path.strip_prefix(src_dir).unwrap_or(path);
    rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect::<Vec<_>>().join("/")
}

fn write_index(path: &Path, compiled: &[CompiledShader]) -> Result<(), BuildError> {
    let mut text = String::from("/// Every compiled shader: (name relative to the shader folder, SPIR-V bytes).\n");
    text.push_str("pub const SHADERS: &[(&str, &[u8])] = &[\n");
    for shader in compiled {
        text.push_str(&format!("    ({:?}, include_bytes!({:?})),\n", shader.name, shader.spv_path.display().to_string()));
    }
    text.push_str("];\n\n");
    text.push_str("/// The SPIR-V of the shader `name` (e.g. `\"triangle.vert\"`), if it was compiled.\n");
    text.push_str("#[allow(dead_code)]\n");
    text.push_str("pub fn get(name: &str) -> Option<&'static [u8]> {\n");
    text.push_str("    SHADERS.iter().find(|(n, _)| *n == name).map(|(_, bytes)| *bytes)\n");
    text.push_str("}\n\n");
    text.push_str("/// The OpenGL form of every shader (same source; see `lucerna_build::gl`).\n");
    text.push_str("pub const GL_SOURCES: &[(&str, &str)] = &[\n");
    for shader in compiled {
        text.push_str(&format!("    ({:?}, include_str!({:?})),\n", shader.name, shader.gl_path.display().to_string()));
    }
    text.push_str("];\n\n");
    text.push_str("/// The OpenGL form of the shader `name` (also embedded in its SPIR-V; see `lucerna_build::gl`).\n");
    text.push_str("#[allow(dead_code)]\n");
    text.push_str("pub fn gl(name: &str) -> Option<&'static str> {\n");
    text.push_str("    GL_SOURCES.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)\n");
    text.push_str("}\n");
    fs::write(path, text).map_err(|source| BuildError::Io { path: path.to_path_buf(), source })
}
