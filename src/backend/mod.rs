//! Rendering backends. Only Vulkan for now; the OpenGL path will sit beside it behind a feature.

pub mod vulkan;
