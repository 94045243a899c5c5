//! Buffers rewritten every frame (frame uniforms, lights, instances, text vertices).

use glow::HasContext;

use crate::error::{Error, Result};

/// A buffer whose whole content is replaced each frame. Replacing the storage (orphaning) lets
/// the driver keep the previous frame's copy while it is still being read.
pub(crate) struct Stream {
    pub buffer: glow::Buffer,
    target: u32,
}

impl Stream {
    pub unsafe fn new(gl: &glow::Context, name: &str, target: u32) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let buffer = gl.create_buffer().map_err(|e| Error::Gl(format!("glCreateBuffer {name}: {e}")))?;
            gl.bind_buffer(target, Some(buffer));
            gl.buffer_data_size(target, 256, glow::STREAM_DRAW);
            gl.object_label(glow::BUFFER, buffer.0.get(), Some(name));
            Ok(Stream { buffer, target })
        }
    }

    /// Replaces the content with `bytes` (at least 16 bytes are kept, so the buffer is never empty).
    pub unsafe fn upload(&self, gl: &glow::Context, bytes: &[u8]) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.bind_buffer(self.target, Some(self.buffer));
            if bytes.len() < 16 {
                let mut padded = [0u8; 16];
                padded[..bytes.len()].copy_from_slice(bytes);
                gl.buffer_data_u8_slice(self.target, &padded, glow::STREAM_DRAW);
            } else {
                gl.buffer_data_u8_slice(self.target, bytes, glow::STREAM_DRAW);
            }
        }
    }

    pub unsafe fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe { gl.delete_buffer(self.buffer) };
    }
}
