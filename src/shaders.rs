//! The engine's built-in shaders, compiled from `shaders/` by `build.rs` (SPIR-V, and the GL
//! form `lucerna_build::gl` writes). Both backends draw with them; users read them through
//! `lucerna::render::shaders`.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The SPIR-V of a built-in shader by file name (`"colored.vert"`).
pub fn builtin(name: &str) -> crate::Result<&'static [u8]> {
    get(name).ok_or_else(|| crate::Error::Shader { name: name.into(), reason: "no such built-in shader (see shaders/)".into() })
}

/// The OpenGL GLSL of a built-in shader (the same source; see `lucerna_build::gl`).
pub fn builtin_gl(name: &str) -> crate::Result<&'static str> {
    gl(name).ok_or_else(|| crate::Error::Shader { name: name.into(), reason: "no such built-in shader (see shaders/)".into() })
}
