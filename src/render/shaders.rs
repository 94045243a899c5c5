//! The engine's built-in shaders, compiled from `shaders/` by `build.rs`.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The SPIR-V of a built-in shader by file name (`"colored.vert"`), if there is one.
pub fn builtin(name: &str) -> Option<&'static [u8]> {
    SHADERS.iter().find(|(n, _)| *n == name).map(|(_, bytes)| *bytes)
}
