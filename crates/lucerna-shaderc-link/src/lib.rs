//! Link helper for the `shaderc` crate on Debian-like systems.
//!
//! Debian 12's `libshaderc.so.1` is underlinked and its `libshaderc_combined.a` holds only
//! shaderc itself. This crate has no code: its build script emits the `rustc-link-lib` lines for
//! the static glslang and SPIRV-Tools archives, so any build script that depends on it (directly
//! or through `lucerna-build`) links `shaderc` with nothing configured by the user.
