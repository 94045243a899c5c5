//! GPU time per pass on GL: one `GL_TIMESTAMP` query counter per [`GpuMark`] a frame reaches,
//! read once the frame's fence has signalled (so reading never stalls).

use std::cell::Cell;

use glow::HasContext;

use crate::backend::batch::{GPU_MARKS, GpuMark};

/// The timestamp queries of one frame in flight.
pub(crate) struct FrameTimer {
    queries: [glow::Query; GPU_MARKS],
    /// Bit `m`: mark `m` was written this frame.
    written: Cell<u8>,
}

impl FrameTimer {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Option<Self> {
        let mut queries = Vec::with_capacity(GPU_MARKS);
        for _ in 0..GPU_MARKS {
            // SAFETY: the caller guarantees a current context.
            match unsafe { gl.create_query() } {
                Ok(q) => queries.push(q),
                Err(e) => {
                    log::warn!("GL timer queries unavailable ({e}); GPU time is not measured");
                    // SAFETY: as above; the queries were never used.
                    unsafe { queries.into_iter().for_each(|q| gl.delete_query(q)) };
                    return None;
                }
            }
        }
        Some(FrameTimer { queries: queries.try_into().ok()?, written: Cell::new(0) })
    }

    /// Records `mark`'s timestamp (once per frame).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn mark(&self, gl: &glow::Context, mark: GpuMark) {
        // SAFETY: the caller guarantees a current context.
        unsafe { gl.query_counter(self.queries[mark as usize], glow::TIMESTAMP) };
        self.written.set(self.written.get() | 1 << mark as u8);
    }

    /// The marks written, in nanoseconds, and deletes the queries.
    ///
    /// # Safety
    /// `gl` is current on this thread and the frame has finished on the GPU (its fence signalled).
    pub unsafe fn read(self, gl: &glow::Context) -> [Option<u64>; GPU_MARKS] {
        let written = self.written.get();
        // SAFETY: the caller guarantees a current context and a finished frame.
        unsafe {
            let ns =
                std::array::from_fn(|m| (written & (1 << m) != 0).then(|| gl.get_query_parameter_u64(self.queries[m], glow::QUERY_RESULT)));
            self.delete(gl);
            ns
        }
    }

    /// # Safety
    /// `gl` is current on this thread; the queries are not used again.
    pub unsafe fn delete(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe { self.queries.iter().for_each(|&q| gl.delete_query(q)) };
    }
}
