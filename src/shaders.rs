//! The engine's built-in shaders, compiled from `shaders/` by `build.rs` (SPIR-V, and the GL
//! form `lucerna_build::gl` writes). Both backends draw with them; users read them through
//! `lucerna::render::shaders`.
//!
//! With the `hot-reload` feature, a context watching the shader sources
//! (`Gfx::watch_builtin_shaders`) puts recompiled shaders in front of the built-in ones for
//! its thread (a `Gfx` lives on one thread; tests running side by side keep their own).

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// Where the built-in shaders' sources were when lucerna was built (for hot reload).
pub const SOURCE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");

/// The SPIR-V of a built-in shader by file name (`"colored.vert"`).
pub fn builtin(name: &str) -> crate::Result<&'static [u8]> {
    #[cfg(feature = "hot-reload")]
    if let Some((spirv, _)) = reloaded::get(name) {
        return Ok(spirv);
    }
    get(name).ok_or_else(|| crate::Error::Shader { name: name.into(), reason: "no such built-in shader (see shaders/)".into() })
}

/// The OpenGL GLSL of a built-in shader (the same source; see `lucerna_build::gl`).
pub fn builtin_gl(name: &str) -> crate::Result<&'static str> {
    #[cfg(feature = "hot-reload")]
    if let Some((_, gl)) = reloaded::get(name) {
        return Ok(gl);
    }
    gl(name).ok_or_else(|| crate::Error::Shader { name: name.into(), reason: "no such built-in shader (see shaders/)".into() })
}

/// Built-in shaders recompiled at run time, per thread (feature `hot-reload`).
#[cfg(feature = "hot-reload")]
pub(crate) mod reloaded {
    use std::cell::RefCell;
    use std::collections::HashMap;

    thread_local! {
        /// name → (SPIR-V, GL form). Each version is leaked so that it is `'static` like the
        /// embedded ones: a few kilobytes per edit, in a development build.
        static RELOADED: RefCell<HashMap<String, (&'static [u8], &'static str)>> = RefCell::new(HashMap::new());
    }

    /// The reloaded form of `name`, if it was recompiled on this thread.
    pub fn get(name: &str) -> Option<(&'static [u8], &'static str)> {
        RELOADED.with(|r| r.borrow().get(name).copied())
    }

    /// Back to the embedded shaders on this thread (the watching context is gone).
    pub fn clear() {
        RELOADED.with(|r| r.borrow_mut().clear());
    }

    /// From now on, `name` is `spirv` (and `gl` on GL) on this thread.
    pub fn set(name: &str, spirv: Vec<u8>, gl: String) {
        let entry: (&'static [u8], &'static str) = (Vec::leak(spirv), String::leak(gl));
        RELOADED.with(|r| r.borrow_mut().insert(name.to_string(), entry));
    }
}
