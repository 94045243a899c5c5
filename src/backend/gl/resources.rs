//! The GL objects behind user handles (buffers, textures) and the queue that deletes names on
//! the GL thread.
//!
//! GL keeps an object alive while queued commands use it, so deletion needs no frame fences;
//! it only needs the context current, which only the thread owning `GlGfx` has. Handles
//! therefore push their names here on drop, and `GlGfx` deletes them at the next frame.

use std::sync::{Arc, Mutex};

use glow::HasContext;

/// A GL object to delete.
#[derive(Debug)]
pub(crate) enum GlGarbage {
    Buffer(glow::Buffer),
    Texture(glow::Texture),
    Sampler(glow::Sampler),
    Program(glow::Program),
    VertexArray(glow::VertexArray),
}

/// Names waiting for deletion.
#[derive(Debug, Default)]
pub(crate) struct GarbageQueue(Mutex<Vec<GlGarbage>>);

impl GarbageQueue {
    pub fn push(&self, garbage: GlGarbage) {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).push(garbage);
    }

    /// Deletes everything queued.
    ///
    /// # Safety
    /// `gl` is the context the names belong to, current on this thread.
    pub unsafe fn collect(&self, gl: &glow::Context) {
        let items = std::mem::take(&mut *self.0.lock().unwrap_or_else(|e| e.into_inner()));
        for item in items {
            // SAFETY: the caller guarantees the context; each name is deleted once.
            unsafe {
                match item {
                    GlGarbage::Buffer(b) => gl.delete_buffer(b),
                    GlGarbage::Texture(t) => gl.delete_texture(t),
                    GlGarbage::Sampler(s) => gl.delete_sampler(s),
                    GlGarbage::Program(p) => gl.delete_program(p),
                    GlGarbage::VertexArray(v) => gl.delete_vertex_array(v),
                }
            }
        }
    }
}

/// A GL buffer.
#[derive(Debug)]
pub struct GlBuffer {
    /// The buffer name.
    pub name: glow::Buffer,
    pub(crate) garbage: Arc<GarbageQueue>,
}

impl Drop for GlBuffer {
    fn drop(&mut self) {
        self.garbage.push(GlGarbage::Buffer(self.name));
    }
}

/// A GL texture with its sampler object.
#[derive(Debug)]
pub struct GlTexture {
    /// The texture name.
    pub texture: glow::Texture,
    /// The sampler name.
    pub sampler: glow::Sampler,
    pub(crate) garbage: Arc<GarbageQueue>,
}

impl Drop for GlTexture {
    fn drop(&mut self) {
        self.garbage.push(GlGarbage::Texture(self.texture));
        self.garbage.push(GlGarbage::Sampler(self.sampler));
    }
}
