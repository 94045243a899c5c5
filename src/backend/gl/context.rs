//! EGL contexts: headless on Mesa's EGL device platform (a software device, no window, no
//! surface: `make_current_surfaceless`), windowed on the window's own display (X11).

use std::ffi::CString;
use std::num::NonZeroU32;

use glutin::api::egl;
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;
use glutin::surface::{SurfaceAttributesBuilder, SwapInterval, WindowSurface};
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

use crate::error::{Error, Result};

/// `glClipControl`, which glow does not wrap.
type ClipControlFn = unsafe extern "system" fn(origin: u32, depth: u32);

/// A current GL 4.5 core context and, when windowed, its window surface.
pub(crate) struct GlContext {
    pub gl: glow::Context,
    pub clip_control: ClipControlFn,
    pub renderer: String,
    surface: Option<egl::surface::Surface<WindowSurface>>,
    context: egl::context::PossiblyCurrentContext,
    _display: egl::display::Display,
}

fn egl_error(what: &str) -> impl FnOnce(glutin::error::Error) -> Error + '_ {
    move |e| Error::Gl(format!("{what}: {e}"))
}

fn attributes(debug: bool, window: Option<RawWindowHandle>) -> glutin::context::ContextAttributes {
    ContextAttributesBuilder::new()
        .with_context_api(ContextApi::OpenGl(Some(Version::new(4, 5))))
        .with_profile(GlProfile::Core)
        .with_debug(debug)
        .build(window)
}

impl GlContext {
    /// A context without a window: the first EGL device Mesa offers (its software device when
    /// there is no GPU), current without a surface (rendering goes to framebuffer objects).
    pub fn headless(debug: bool) -> Result<Self> {
        let devices: Vec<_> =
            egl::device::Device::query_devices().map_err(egl_error("no EGL device platform (install libegl1 and libegl-mesa0)"))?.collect();
        let device = devices
            .iter()
            .find(|d| !d.extensions().contains("EGL_MESA_device_software"))
            .or_else(|| devices.first())
            .ok_or_else(|| Error::Gl("EGL reports no devices (install libegl-mesa0 and libgl1-mesa-dri)".into()))?;
        // SAFETY: the device comes from query_devices; no native display is involved.
        let display = unsafe { egl::display::Display::with_device(device, None) }.map_err(egl_error("eglGetPlatformDisplay (device)"))?;
        let template = ConfigTemplateBuilder::new().with_surface_type(ConfigSurfaceTypes::empty()).build();
        // SAFETY: a valid template on a live display.
        let config = unsafe { display.find_configs(template) }
            .map_err(egl_error("eglChooseConfig"))?
            .next()
            .ok_or_else(|| Error::Gl("EGL offers no config for a surfaceless context".into()))?;
        // SAFETY: the config belongs to the display.
        let context = unsafe { display.create_context(&config, &attributes(debug, None)) }
            .map_err(egl_error("eglCreateContext (OpenGL 4.5 core)"))?
            .make_current_surfaceless()
            .map_err(egl_error("eglMakeCurrent (surfaceless)"))?;
        Self::finish(display, context, None)
    }

    /// A context presenting to a window of `width × height` pixels.
    pub fn windowed(debug: bool, display: RawDisplayHandle, window: RawWindowHandle, width: u32, height: u32, vsync: bool) -> Result<Self> {
        // SAFETY: the handles come from a live window that outlives this context (the app layer
        // drops Gfx before the window).
        let egl_display = unsafe { egl::display::Display::new(display) }.map_err(egl_error("eglGetPlatformDisplay (window)"))?;
        let template =
            ConfigTemplateBuilder::new().compatible_with_native_window(window).with_surface_type(ConfigSurfaceTypes::WINDOW).build();
        // SAFETY: a valid template on a live display.
        let config = unsafe { egl_display.find_configs(template) }
            .map_err(egl_error("eglChooseConfig"))?
            .next()
            .ok_or_else(|| Error::Gl("EGL offers no config for this window".into()))?;
        let size = |v: u32| NonZeroU32::new(v.max(1)).unwrap_or(NonZeroU32::MIN);
        let surface_attributes = SurfaceAttributesBuilder::<WindowSurface>::new().build(window, size(width), size(height));
        // SAFETY: the window handle is live (see above).
        let surface =
            unsafe { egl_display.create_window_surface(&config, &surface_attributes) }.map_err(egl_error("eglCreateWindowSurface"))?;
        // SAFETY: the config belongs to the display.
        let context = unsafe { egl_display.create_context(&config, &attributes(debug, Some(window))) }
            .map_err(egl_error("eglCreateContext (OpenGL 4.5 core)"))?
            .make_current(&surface)
            .map_err(egl_error("eglMakeCurrent (window)"))?;
        let interval = if vsync { SwapInterval::Wait(NonZeroU32::MIN) } else { SwapInterval::DontWait };
        if let Err(e) = surface.set_swap_interval(&context, interval) {
            log::warn!("eglSwapInterval: {e}");
        }
        Self::finish(egl_display, context, Some(surface))
    }

    fn finish(
        display: egl::display::Display,
        context: egl::context::PossiblyCurrentContext,
        surface: Option<egl::surface::Surface<WindowSurface>>,
    ) -> Result<Self> {
        let load = |name: &str| CString::new(name).map_or(std::ptr::null(), |n| display.get_proc_address(&n));
        // SAFETY: the context is current; glow loads every entry point through EGL.
        let gl = unsafe { glow::Context::from_loader_function(load) };
        let clip = load("glClipControl");
        if clip.is_null() {
            return Err(Error::Gl("glClipControl is missing (needs OpenGL 4.5 or ARB_clip_control)".into()));
        }
        // SAFETY: a non-null pointer to glClipControl, whose C signature this type matches.
        let clip_control = unsafe { std::mem::transmute::<*const std::ffi::c_void, ClipControlFn>(clip) };
        let version = glow::HasContext::version(&gl);
        if (version.major, version.minor) < (4, 5) {
            return Err(Error::Gl(format!("OpenGL 4.5 is needed, the context has {}.{}", version.major, version.minor)));
        }
        // SAFETY: the context is current.
        let renderer = unsafe { use_glow_string(&gl, glow::RENDERER) };
        Ok(GlContext { gl, clip_control, renderer, surface, context, _display: display })
    }

    /// Whether this context presents to a window.
    pub fn is_windowed(&self) -> bool {
        self.surface.is_some()
    }

    /// Resizes the window surface.
    pub fn resize(&self, width: u32, height: u32) {
        if let (Some(surface), Some(w), Some(h)) = (&self.surface, NonZeroU32::new(width), NonZeroU32::new(height)) {
            surface.resize(&self.context, w, h);
        }
    }

    /// Presents the default framebuffer.
    pub fn swap_buffers(&self) -> Result<()> {
        match &self.surface {
            Some(surface) => surface.swap_buffers(&self.context).map_err(egl_error("eglSwapBuffers")),
            None => Ok(()),
        }
    }
}

/// # Safety
/// `gl` is current on this thread.
unsafe fn use_glow_string(gl: &glow::Context, name: u32) -> String {
    use glow::HasContext;
    // SAFETY: the caller guarantees a current context.
    unsafe { gl.get_parameter_string(name) }
}
