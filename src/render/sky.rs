//! The sky: what the frame shows where no geometry is, drawn after the opaque scene at the far
//! plane (so it costs only the pixels it covers) and before blended draws. Set per frame
//! ([`crate::render::Pass::set_sky`]): a gradient, or a cube map ([`CubeMap`]: six images or
//! one equirectangular panorama).

use std::sync::Arc;

use glam::{Mat4, Vec3};

use super::cube_map::CubeMap;
use crate::backend::batch::{GpuSky, TextureBinding};
use crate::color::linear_rgb;
use crate::error::{Error, Result};

/// A sky.
#[derive(Clone)]
pub enum Sky {
    /// A vertical gradient by the view direction's height: `horizon` at the horizon blending to
    /// `zenith` straight up and to `ground` straight down, each with a smooth curve (sRGB colours).
    Gradient {
        /// The colour straight up.
        zenith: Vec3,
        /// The colour at the horizon.
        horizon: Vec3,
        /// The colour straight down.
        ground: Vec3,
    },
    /// A cube map around the viewer (see [`crate::render::cube_map`] for which face is where).
    CubeMap(Arc<CubeMap>),
}

impl std::fmt::Debug for Sky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Sky::Gradient { zenith, horizon, ground } => {
                f.debug_struct("Gradient").field("zenith", zenith).field("horizon", horizon).field("ground", ground).finish()
            }
            Sky::CubeMap(map) => write!(f, "CubeMap({}x{} faces)", map.size(), map.size()),
        }
    }
}

impl Sky {
    /// A gradient sky (see [`Sky::Gradient`]).
    pub fn gradient(zenith: Vec3, horizon: Vec3, ground: Vec3) -> Sky {
        Sky::Gradient { zenith, horizon, ground }
    }

    /// A clear day: deep blue overhead, pale at the horizon, a dim grey-brown below it.
    pub fn day() -> Sky {
        Sky::gradient(Vec3::new(0.25, 0.45, 0.8), Vec3::new(0.75, 0.85, 0.95), Vec3::new(0.35, 0.33, 0.3))
    }

    /// A cube-map sky (see [`Sky::CubeMap`]).
    pub fn cube_map(map: Arc<CubeMap>) -> Sky {
        Sky::CubeMap(map)
    }

    /// The colour (linear) a gradient sky shows along `direction` (the shader's twin,
    /// `sky.frag`); `None` for a cube map, whose pixels live on the GPU
    /// ([`crate::render::cube_map::face_at`] says which texel a direction reads).
    pub fn color_towards(&self, direction: Vec3) -> Option<Vec3> {
        match *self {
            Sky::CubeMap(_) => None,
            Sky::Gradient { zenith, horizon, ground } => {
                let y = direction.normalize_or_zero().y.clamp(-1.0, 1.0);
                let (far, t) = if y >= 0.0 { (zenith, y) } else { (ground, -y) };
                // sqrt: the horizon band is narrow, as a real sky's.
                Some(linear_rgb(horizon).lerp(linear_rgb(far), t.sqrt()))
            }
        }
    }

    /// `Ok` when every colour is finite and not negative.
    pub fn check(&self) -> Result<()> {
        let Sky::Gradient { zenith, horizon, ground } = self else { return Ok(()) };
        for (name, c) in [("zenith", zenith), ("horizon", horizon), ("ground", ground)] {
            if !c.is_finite() || c.min_element() < 0.0 {
                return Err(Error::InvalidArgument(format!("sky gradient: {name} colour {c} must be finite and not negative")));
            }
        }
        Ok(())
    }

    /// The shader's form under a camera with `view_projection` (a cube map's tint is white).
    pub fn to_gpu(&self, view_projection: Mat4) -> GpuSky {
        let (zenith, horizon, ground) = match *self {
            Sky::Gradient { zenith, horizon, ground } => (zenith, horizon, ground),
            Sky::CubeMap(_) => (Vec3::ONE, Vec3::ZERO, Vec3::ZERO),
        };
        GpuSky {
            inverse_view_projection: view_projection.inverse(),
            zenith: linear_rgb(zenith).extend(1.0),
            horizon: linear_rgb(horizon).extend(1.0),
            ground: linear_rgb(ground).extend(1.0),
        }
    }

    /// What the cube-map sky binds (`None` for a gradient).
    pub(crate) fn map_binding(&self) -> Option<TextureBinding> {
        match self {
            Sky::CubeMap(map) => Some(map.texture_binding()),
            Sky::Gradient { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gradient_is_its_colours_at_the_poles_and_the_horizon() {
        let sky = Sky::gradient(Vec3::new(0.0, 0.0, 1.0), Vec3::ONE, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(sky.color_towards(Vec3::Y), Some(Vec3::new(0.0, 0.0, 1.0)));
        assert_eq!(sky.color_towards(Vec3::X), Some(Vec3::ONE));
        assert_eq!(sky.color_towards(Vec3::NEG_Y * 3.0), Some(Vec3::new(1.0, 0.0, 0.0)));
        let halfway = sky.color_towards(Vec3::new(1.0, 1.0, 0.0)).unwrap_or_default();
        assert!((halfway.x - (1.0 - 0.5f32.sqrt().sqrt())).abs() < 1e-4, "{halfway}");
    }

    #[test]
    fn bad_colours_are_named() {
        let e = Sky::gradient(Vec3::ONE, Vec3::splat(f32::NAN), Vec3::ONE).check().unwrap_err().to_string();
        assert!(e.contains("horizon"), "{e}");
        assert!(Sky::day().check().is_ok());
    }
}
