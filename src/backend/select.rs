//! Which backend a `Gfx` runs on: Vulkan when a Vulkan device works; otherwise OpenGL when the
//! `opengl` feature is compiled in. `LUCERNA_BACKEND=vulkan|gl` (or `Settings::backend`, which
//! the variable overrides) forces one. The choice is logged; when nothing works, the error
//! lists every backend tried and why it failed.

use std::fmt;
use std::str::FromStr;

use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use super::Backend;
use super::desc::GfxDesc;
use crate::error::{Error, Result};

/// A rendering backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BackendKind {
    /// Vulkan 1.3 (ash).
    Vulkan,
    /// OpenGL 4.5 core (glow; the `opengl` feature).
    Gl,
}

impl fmt::Display for BackendKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BackendKind::Vulkan => "vulkan",
            BackendKind::Gl => "gl",
        })
    }
}

impl FromStr for BackendKind {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "vulkan" | "vk" => Ok(BackendKind::Vulkan),
            "gl" | "opengl" => Ok(BackendKind::Gl),
            other => Err(Error::InvalidArgument(format!("LUCERNA_BACKEND={other:?}: expected \"vulkan\" or \"gl\""))),
        }
    }
}

/// The backend asked for: `LUCERNA_BACKEND` when set (and not empty), else the setting.
pub fn requested(setting: Option<BackendKind>) -> Result<Option<BackendKind>> {
    requested_from(std::env::var("LUCERNA_BACKEND").ok().as_deref(), setting)
}

/// [`requested`] with the variable's value passed in.
pub fn requested_from(env: Option<&str>, setting: Option<BackendKind>) -> Result<Option<BackendKind>> {
    match env.map(str::trim).filter(|v| !v.is_empty()) {
        Some(v) => v.parse().map(Some),
        None => Ok(setting),
    }
}

/// The backends to try, in order.
pub fn order(forced: Option<BackendKind>, gl_compiled: bool) -> Vec<BackendKind> {
    match forced {
        Some(kind) => vec![kind],
        None if gl_compiled => vec![BackendKind::Vulkan, BackendKind::Gl],
        None => vec![BackendKind::Vulkan],
    }
}

/// The error for the GL backend in a build without the `opengl` feature.
pub fn not_compiled() -> Error {
    Error::InvalidArgument("the GL backend is not compiled in (build with `--features opengl`)".into())
}

/// Tries each backend of [`order`] with `attempt`; the first that works wins (and is logged).
pub fn choose<T>(
    forced: Option<BackendKind>,
    gl_compiled: bool,
    mut attempt: impl FnMut(BackendKind) -> Result<T>,
) -> Result<(BackendKind, T)> {
    let mut failures = Vec::new();
    for kind in order(forced, gl_compiled) {
        match attempt(kind) {
            Ok(value) => {
                if failures.is_empty() {
                    log::info!("backend: {kind}{}", if forced.is_some() { " (forced)" } else { "" });
                } else {
                    log::warn!("backend: {kind} (after {})", failures.join("; "));
                }
                return Ok((kind, value));
            }
            // A forced backend's own error is the clearest message: pass it on unchanged.
            Err(e) if forced.is_some() => return Err(e),
            Err(e) => failures.push(format!("{kind}: {e}")),
        }
    }
    if forced.is_none() && !gl_compiled {
        failures.push(format!("{}: {}", BackendKind::Gl, not_compiled()));
    }
    Err(Error::NoBackend(failures.join("; ")))
}

/// A backend rendering offscreen, chosen as [`choose`] does (`desc.backend`, `LUCERNA_BACKEND`).
pub fn open_headless(desc: &GfxDesc) -> Result<Box<dyn Backend>> {
    let forced = requested(desc.backend)?;
    let (_, backend) = choose(forced, cfg!(feature = "opengl"), |kind| -> Result<Box<dyn Backend>> {
        match kind {
            BackendKind::Vulkan => Ok(Box::new(super::vulkan::VulkanGfx::headless(desc)?)),
            #[cfg(feature = "opengl")]
            BackendKind::Gl => Ok(Box::new(super::gl::GlGfx::headless(desc)?)),
            #[cfg(not(feature = "opengl"))]
            BackendKind::Gl => Err(not_compiled()),
        }
    })?;
    Ok(backend)
}

/// A backend presenting to `window` (physical size `desc.width × desc.height`), chosen as
/// [`open_headless`] chooses.
pub fn open_windowed(desc: &GfxDesc, window: &(impl HasDisplayHandle + HasWindowHandle)) -> Result<Box<dyn Backend>> {
    let forced = requested(desc.backend)?;
    let (_, backend) = choose(forced, cfg!(feature = "opengl"), |kind| -> Result<Box<dyn Backend>> {
        match kind {
            BackendKind::Vulkan => Ok(Box::new(super::vulkan::VulkanGfx::windowed(desc, window)?)),
            #[cfg(feature = "opengl")]
            BackendKind::Gl => Ok(Box::new(super::gl::GlGfx::windowed(desc, window)?)),
            #[cfg(not(feature = "opengl"))]
            BackendKind::Gl => Err(not_compiled()),
        }
    })?;
    Ok(backend)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fails(kind: BackendKind) -> Result<BackendKind> {
        Err(Error::InvalidArgument(format!("no {kind} here")))
    }

    #[test]
    fn the_variable_overrides_the_setting() {
        assert_eq!(requested_from(Some("gl"), Some(BackendKind::Vulkan)).unwrap(), Some(BackendKind::Gl));
        assert_eq!(requested_from(Some(" Vulkan "), None).unwrap(), Some(BackendKind::Vulkan));
        assert_eq!(requested_from(Some(""), Some(BackendKind::Gl)).unwrap(), Some(BackendKind::Gl));
        assert_eq!(requested_from(None, None).unwrap(), None);
        let e = requested_from(Some("metal"), None).unwrap_err().to_string();
        assert!(e.contains("\"metal\"") && e.contains("vulkan") && e.contains("gl"), "{e}");
    }

    #[test]
    fn a_forced_backend_is_the_only_one_tried() {
        let mut tried = Vec::new();
        let e = choose(Some(BackendKind::Gl), true, |k| {
            tried.push(k);
            fails(k)
        })
        .unwrap_err();
        assert_eq!(tried, [BackendKind::Gl]);
        assert_eq!(e.to_string(), "no gl here");
        assert_eq!(choose(Some(BackendKind::Vulkan), true, Ok).unwrap().0, BackendKind::Vulkan);
    }

    #[test]
    fn vulkan_first_then_gl_when_compiled() {
        assert_eq!(choose(None, true, Ok).unwrap().0, BackendKind::Vulkan);
        let fallback = choose(None, true, |k| if k == BackendKind::Vulkan { fails(k) } else { Ok(k) }).unwrap();
        assert_eq!(fallback.0, BackendKind::Gl);
        assert_eq!(order(None, false), [BackendKind::Vulkan]);
    }

    #[test]
    fn neither_lists_everything_tried() {
        let e = choose(None, true, fails).unwrap_err().to_string();
        assert!(e.contains("vulkan: no vulkan here") && e.contains("gl: no gl here"), "{e}");
        let e = choose(None, false, fails).unwrap_err().to_string();
        assert!(e.contains("vulkan: no vulkan here; gl: the GL backend is not compiled in"), "{e}");
    }
}
