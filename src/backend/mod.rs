//! Rendering backends: explicit Vulkan, and OpenGL 4.5 behind the `opengl` feature. [`select`]
//! picks one per `Gfx`.

#[cfg(feature = "opengl")]
pub mod gl;
pub mod select;
pub mod vulkan;
