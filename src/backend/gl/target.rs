//! The framebuffer a GL frame draws into: sRGB colour and 32-bit float depth renderbuffers
//! (multisampled with MSAA), plus a single-sample resolve framebuffer for MSAA, read-back and
//! presenting. With `glClipControl(UPPER_LEFT, ZERO_TO_ONE)` row 0 is the top of the image, as
//! on Vulkan, so read-backs are top-first; presenting flips into the window's bottom-up rows.

use glow::HasContext;

use crate::error::{Error, Result};

/// A framebuffer with its renderbuffers.
struct Fbo {
    framebuffer: glow::Framebuffer,
    renderbuffers: Vec<glow::Renderbuffer>,
}

/// The render target of a `GlGfx`.
pub(crate) struct Target {
    main: Fbo,
    resolve: Option<Fbo>,
    pub width: u32,
    pub height: u32,
}

/// # Safety
/// `gl` is current on this thread.
unsafe fn fbo(gl: &glow::Context, name: &str, width: u32, height: u32, samples: u32, depth: bool) -> Result<Fbo> {
    // SAFETY: the caller guarantees a current context.
    unsafe {
        let framebuffer = gl.create_framebuffer().map_err(|e| Error::Gl(format!("glCreateFramebuffer {name}: {e}")))?;
        gl.bind_framebuffer(glow::FRAMEBUFFER, Some(framebuffer));
        let mut renderbuffers = Vec::new();
        let attachments: &[(u32, u32)] = if depth {
            &[(glow::SRGB8_ALPHA8, glow::COLOR_ATTACHMENT0), (glow::DEPTH_COMPONENT32F, glow::DEPTH_ATTACHMENT)]
        } else {
            &[(glow::SRGB8_ALPHA8, glow::COLOR_ATTACHMENT0)]
        };
        for &(format, attachment) in attachments {
            let rb = gl.create_renderbuffer().map_err(|e| Error::Gl(format!("glCreateRenderbuffer {name}: {e}")))?;
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(rb));
            if samples > 1 {
                gl.renderbuffer_storage_multisample(glow::RENDERBUFFER, samples as i32, format, width as i32, height as i32);
            } else {
                gl.renderbuffer_storage(glow::RENDERBUFFER, format, width as i32, height as i32);
            }
            gl.framebuffer_renderbuffer(glow::FRAMEBUFFER, attachment, glow::RENDERBUFFER, Some(rb));
            renderbuffers.push(rb);
        }
        gl.object_label(glow::FRAMEBUFFER, framebuffer.0.get(), Some(name));
        let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
        let made = Fbo { framebuffer, renderbuffers };
        if status != glow::FRAMEBUFFER_COMPLETE {
            made.destroy(gl);
            return Err(Error::Gl(format!("framebuffer {name} ({width}x{height}, {samples} samples) is incomplete: status {status:#x}")));
        }
        Ok(made)
    }
}

impl Fbo {
    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; nothing uses
    /// them afterwards (call once).
    unsafe fn destroy(self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.delete_framebuffer(self.framebuffer);
            for rb in self.renderbuffers {
                gl.delete_renderbuffer(rb);
            }
        }
    }
}

impl Target {
    /// A `width × height` target with `samples` per pixel; `resolve` forces the single-sample
    /// copy (windows present from it).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context, width: u32, height: u32, samples: u32, resolve: bool) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let main = fbo(gl, "target", width, height, samples, true)?;
            let resolve = if samples > 1 || resolve {
                match fbo(gl, "target.resolve", width, height, 1, false) {
                    Ok(r) => Some(r),
                    Err(e) => {
                        main.destroy(gl);
                        return Err(e);
                    }
                }
            } else {
                None
            };
            Ok(Target { main, resolve, width, height })
        }
    }

    /// Binds the target for drawing again (after a pass into another framebuffer), keeping
    /// its contents.
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the target was made in.
    pub unsafe fn rebind(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.main.framebuffer));
            gl.viewport(0, 0, self.width as i32, self.height as i32);
        }
    }

    /// Binds the target for drawing and clears it (`clear`: linear RGBA, as the sRGB
    /// framebuffer encodes it).
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the target was made in.
    pub unsafe fn begin(&self, gl: &glow::Context, clear: [f32; 4]) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.main.framebuffer));
            gl.viewport(0, 0, self.width as i32, self.height as i32);
            gl.enable(glow::FRAMEBUFFER_SRGB);
            gl.color_mask(true, true, true, true);
            gl.depth_mask(true);
            gl.clear_color(clear[0], clear[1], clear[2], clear[3]);
            gl.clear_depth(1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
    }

    /// Resolves multisampling into the single-sample copy (when there is one) and returns the
    /// framebuffer holding the finished frame.
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the target was made in.
    unsafe fn finished(&self, gl: &glow::Context) -> glow::Framebuffer {
        let Some(resolve) = &self.resolve else { return self.main.framebuffer };
        let (w, h) = (self.width as i32, self.height as i32);
        // SAFETY: the caller guarantees a current context.
        unsafe {
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.main.framebuffer));
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(resolve.framebuffer));
            gl.blit_framebuffer(0, 0, w, h, 0, 0, w, h, glow::COLOR_BUFFER_BIT, glow::NEAREST);
        }
        resolve.framebuffer
    }

    /// Ends the frame: resolves, then reads the pixels back (`capture`, RGBA8 rows top-first)
    /// and/or copies the frame into the window (`present`, flipped to its bottom-up rows).
    ///
    /// # Safety
    /// `gl` is current on this thread and is the context the target was made in.
    pub unsafe fn end(&self, gl: &glow::Context, capture: bool, present: bool) -> Option<image::RgbaImage> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let finished = self.finished(gl);
            let (w, h) = (self.width as i32, self.height as i32);
            let mut image = None;
            if capture {
                let mut pixels = vec![0u8; self.width as usize * self.height as usize * 4];
                gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(finished));
                gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
                gl.read_pixels(0, 0, w, h, glow::RGBA, glow::UNSIGNED_BYTE, glow::PixelPackData::Slice(Some(&mut pixels)));
                image = image::RgbaImage::from_raw(self.width, self.height, pixels);
            }
            if present {
                // The bytes are sRGB already: copy them as they are.
                gl.disable(glow::FRAMEBUFFER_SRGB);
                gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(finished));
                gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, None);
                gl.blit_framebuffer(0, 0, w, h, 0, h, w, 0, glow::COLOR_BUFFER_BIT, glow::NEAREST);
            }
            image
        }
    }

    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; nothing uses
    /// them afterwards (call once).
    pub unsafe fn destroy(self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            self.main.destroy(gl);
            if let Some(r) = self.resolve {
                r.destroy(gl);
            }
        }
    }
}
