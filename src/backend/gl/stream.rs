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
    /// # Safety
    /// `gl` is current on this thread.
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
    ///
    /// # Safety
    /// `gl` is current on this thread.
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

    /// Replaces the content with `len` bytes that `write` fills in place (mapped, so large
    /// per-frame data such as instances is written once, straight into the buffer).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn fill(&self, gl: &glow::Context, len: usize, write: impl FnOnce(&mut [u8])) -> Result<()> {
        let size = i32::try_from(len.max(16)).map_err(|_| Error::InvalidArgument(format!("{len} bytes of per-frame data exceed 2 GiB")))?;
        // SAFETY: the caller guarantees a current context; the mapping is `size` bytes, written
        // only through the slice and unmapped before any draw reads the buffer.
        unsafe {
            gl.bind_buffer(self.target, Some(self.buffer));
            gl.buffer_data_size(self.target, size, glow::STREAM_DRAW);
            let ptr = gl.map_buffer_range(self.target, 0, size, glow::MAP_WRITE_BIT | glow::MAP_INVALIDATE_BUFFER_BIT);
            if ptr.is_null() {
                return Err(Error::Gl(format!("glMapBufferRange of {size} bytes failed")));
            }
            write(std::slice::from_raw_parts_mut(ptr, len));
            gl.unmap_buffer(self.target);
        }
        Ok(())
    }

    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; nothing uses
    /// them afterwards (call once).
    pub unsafe fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe { gl.delete_buffer(self.buffer) };
    }
}
