//! Distance fog: the farther a surface is from the camera, the more of its colour is replaced by
//! the fog's. Set per frame ([`crate::render::Pass::set_fog`]); the lit shaders blend in linear
//! space, after lighting, on every scene draw (lit and unlit materials alike).

use glam::{Vec3, Vec4};

use crate::backend::batch::GpuFog;

/// How visibility falls with distance `d` from the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FogFalloff {
    /// Fully visible up to `start`, fully fogged from `end`, linear between.
    Linear {
        /// Distance where fog begins.
        start: f32,
        /// Distance where fog is total (greater than `start`).
        end: f32,
    },
    /// Visibility `e^(−density·d)`.
    Exponential {
        /// Per world unit, > 0.
        density: f32,
    },
    /// Visibility `e^(−(density·d)²)`: clear near the camera, thicker with distance.
    ExponentialSquared {
        /// Per world unit, > 0.
        density: f32,
    },
}

/// Distance fog of one colour (sRGB, as every colour of the API).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fog {
    /// The fog's colour (sRGB); usually the clear colour, so far geometry fades into it.
    pub color: Vec3,
    /// How it thickens with distance.
    pub falloff: FogFalloff,
}

impl Fog {
    /// Linear fog from `start` to `end` (world units from the camera).
    pub fn linear(color: Vec3, start: f32, end: f32) -> Self {
        Fog { color, falloff: FogFalloff::Linear { start, end } }
    }

    /// Exponential fog of `density` per world unit.
    pub fn exponential(color: Vec3, density: f32) -> Self {
        Fog { color, falloff: FogFalloff::Exponential { density } }
    }

    /// Squared-exponential fog of `density` per world unit.
    pub fn exponential_squared(color: Vec3, density: f32) -> Self {
        Fog { color, falloff: FogFalloff::ExponentialSquared { density } }
    }

    /// The fraction of a surface's colour left at `distance` from the camera (1: no fog), as
    /// the shaders compute it: the final colour is `mix(fog, surface, visibility)` in linear
    /// space.
    pub fn visibility(&self, distance: f32) -> f32 {
        match self.falloff {
            FogFalloff::Linear { start, end } => ((end - distance) / (end - start)).clamp(0.0, 1.0),
            FogFalloff::Exponential { density } => (-density * distance).exp(),
            FogFalloff::ExponentialSquared { density } => (-(density * distance).powi(2)).exp(),
        }
    }

    /// Why this fog cannot be drawn, if it cannot: its parameters must be finite, a linear
    /// fog's end beyond its start, a density positive.
    pub fn check(&self) -> crate::Result<()> {
        let bad = |why: String| Err(crate::Error::InvalidArgument(format!("fog {:?}: {why}", self.falloff)));
        if !self.color.is_finite() {
            return bad(format!("its colour {} is not finite", self.color));
        }
        match self.falloff {
            FogFalloff::Linear { start, end } if !(start.is_finite() && end.is_finite() && end > start) => {
                bad(format!("a linear fog needs finite start < end (got start {start}, end {end})"))
            }
            FogFalloff::Exponential { density } | FogFalloff::ExponentialSquared { density } if !(density.is_finite() && density > 0.0) => {
                bad(format!("the density must be positive and finite (got {density})"))
            }
            _ => Ok(()),
        }
    }

    /// The fog as the lit shaders read it (the colour linear).
    pub(crate) fn to_gpu(self) -> GpuFog {
        let color = crate::color::linear_rgb(self.color).extend(1.0);
        let (mode, params) = match self.falloff {
            FogFalloff::Linear { start, end } => (GpuFog::LINEAR, Vec4::new(end, 1.0 / (end - start), 0.0, 0.0)),
            FogFalloff::Exponential { density } => (GpuFog::EXPONENTIAL, Vec4::new(0.0, 0.0, density, 0.0)),
            FogFalloff::ExponentialSquared { density } => (GpuFog::EXPONENTIAL_SQUARED, Vec4::new(0.0, 0.0, density, 0.0)),
        };
        GpuFog { mode, color, params }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visibility_falls_from_one_as_each_form_says() {
        let linear = Fog::linear(Vec3::ONE, 2.0, 6.0);
        assert_eq!([0.0, 2.0, 4.0, 6.0, 9.0].map(|d| linear.visibility(d)), [1.0, 1.0, 0.5, 0.0, 0.0]);
        let exp = Fog::exponential(Vec3::ONE, 0.5);
        assert!((exp.visibility(2.0) - (-1.0f32).exp()).abs() < 1e-6);
        let exp2 = Fog::exponential_squared(Vec3::ONE, 0.5);
        assert!((exp2.visibility(4.0) - (-4.0f32).exp()).abs() < 1e-6);
        assert_eq!(exp2.visibility(0.0), 1.0);
    }

    #[test]
    fn bad_parameters_are_refused_with_the_reason() {
        let message = |fog: Fog| fog.check().expect_err("refused").to_string();
        assert!(message(Fog::linear(Vec3::ONE, 5.0, 5.0)).contains("start < end (got start 5, end 5)"));
        assert!(message(Fog::exponential(Vec3::ONE, -1.0)).contains("positive and finite (got -1)"));
        assert!(message(Fog::exponential_squared(Vec3::ONE, f32::NAN)).contains("got NaN"));
        assert!(message(Fog::linear(Vec3::new(f32::INFINITY, 0.0, 0.0), 0.0, 1.0)).contains("colour"));
        assert!(Fog::exponential(Vec3::ONE, 0.1).check().is_ok());
    }

    #[test]
    fn the_gpu_form_carries_what_the_shader_divides_by_once() {
        let gpu = Fog::linear(Vec3::ONE, 2.0, 6.0).to_gpu();
        assert_eq!((gpu.mode, gpu.params.x, gpu.params.y), (GpuFog::LINEAR, 6.0, 0.25));
        assert_eq!(gpu.color, Vec4::ONE, "white is white in linear space too");
    }
}
