//! Lights as typed values, and their GPU form (`backend::batch::GpuLight`, read by
//! `shaders/include/phong.glsl`).

use glam::{Vec3, Vec4};

pub use crate::backend::batch::GpuLight;
pub use crate::color::linear_rgb;

/// Distance falloff of point and spot lights: `1 / (constant + linear·d + quadratic·d²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    /// Constant term.
    pub constant: f32,
    /// Linear term.
    pub linear: f32,
    /// Quadratic term.
    pub quadratic: f32,
}

impl Default for Attenuation {
    /// The classic "range ≈ 50" coefficients (1, 0.09, 0.032).
    fn default() -> Self {
        Attenuation { constant: 1.0, linear: 0.09, quadratic: 0.032 }
    }
}

/// A light. Colours are sRGB (as a colour picker shows them) times `intensity`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// Parallel light travelling along `direction` (the sun).
    Directional {
        /// Direction the light travels.
        direction: Vec3,
        /// sRGB colour.
        color: Vec3,
        /// Multiplier.
        intensity: f32,
    },
    /// Light from a point, attenuated with distance.
    Point {
        /// World position.
        position: Vec3,
        /// sRGB colour.
        color: Vec3,
        /// Multiplier.
        intensity: f32,
        /// Falloff.
        attenuation: Attenuation,
    },
    /// A cone of light: full inside `inner` (radians from the axis), none outside `outer`.
    Spot {
        /// World position.
        position: Vec3,
        /// Axis direction.
        direction: Vec3,
        /// Full-intensity half angle.
        inner: f32,
        /// Zero-intensity half angle.
        outer: f32,
        /// sRGB colour.
        color: Vec3,
        /// Multiplier.
        intensity: f32,
        /// Falloff.
        attenuation: Attenuation,
    },
}

impl Light {
    /// A white directional light of intensity 1 travelling along `direction` (the sun).
    pub fn directional(direction: Vec3) -> Light {
        Light::Directional { direction, color: Vec3::ONE, intensity: 1.0 }
    }

    /// A white point light of intensity 1 at `position`, with the default falloff.
    pub fn point(position: Vec3) -> Light {
        Light::Point { position, color: Vec3::ONE, intensity: 1.0, attenuation: Attenuation::default() }
    }

    /// A white spot light of intensity 1 at `position` shining along `direction`: full within
    /// 20° of its axis, fading to nothing at 25° (change with [`Light::with_cone`]).
    pub fn spot(position: Vec3, direction: Vec3) -> Light {
        Light::Spot {
            position,
            direction,
            inner: 20f32.to_radians(),
            outer: 25f32.to_radians(),
            color: Vec3::ONE,
            intensity: 1.0,
            attenuation: Attenuation::default(),
        }
    }

    /// The same light in `color` (sRGB).
    pub fn with_color(mut self, rgb: Vec3) -> Light {
        match &mut self {
            Light::Directional { color, .. } | Light::Point { color, .. } | Light::Spot { color, .. } => *color = rgb,
        }
        self
    }

    /// The same light at `intensity`.
    pub fn with_intensity(mut self, value: f32) -> Light {
        match &mut self {
            Light::Directional { intensity, .. } | Light::Point { intensity, .. } | Light::Spot { intensity, .. } => *intensity = value,
        }
        self
    }

    /// The same light with `falloff` (point and spot lights; a directional light has none).
    pub fn with_attenuation(mut self, falloff: Attenuation) -> Light {
        if let Light::Point { attenuation, .. } | Light::Spot { attenuation, .. } = &mut self {
            *attenuation = falloff;
        }
        self
    }

    /// The same spot light with its cone: full within `inner`, none outside `outer` (radians
    /// from the axis). Other lights are unchanged.
    pub fn with_cone(mut self, inner_angle: f32, outer_angle: f32) -> Light {
        if let Light::Spot { inner, outer, .. } = &mut self {
            (*inner, *outer) = (inner_angle, outer_angle);
        }
        self
    }
}

impl Light {
    /// The shader's view of this light.
    pub fn to_gpu(&self) -> GpuLight {
        let att = |a: &Attenuation, kind: f32| Vec4::new(a.constant, a.linear, a.quadratic, kind);
        let dir = |d: Vec3| d.try_normalize().unwrap_or(Vec3::NEG_Y).extend(0.0);
        match *self {
            Light::Directional { direction, color, intensity } => GpuLight {
                position: Vec4::ZERO,
                direction: dir(direction),
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: Vec4::new(1.0, 0.0, 0.0, 0.0),
                cone: Vec4::ZERO,
            },
            Light::Point { position, color, intensity, attenuation } => GpuLight {
                position: position.extend(1.0),
                direction: Vec4::ZERO,
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: att(&attenuation, 1.0),
                cone: Vec4::ZERO,
            },
            Light::Spot { position, direction, inner, outer, color, intensity, attenuation } => GpuLight {
                position: position.extend(1.0),
                direction: dir(direction),
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: att(&attenuation, 2.0),
                cone: Vec4::new(inner.cos(), outer.max(inner).cos(), 0.0, 0.0),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_constructors_fill_the_same_lights_as_the_long_forms() {
        let sun = Light::directional(Vec3::NEG_Y).with_color(Vec3::new(1.0, 0.9, 0.8)).with_intensity(2.0);
        assert_eq!(sun, Light::Directional { direction: Vec3::NEG_Y, color: Vec3::new(1.0, 0.9, 0.8), intensity: 2.0 });
        let lamp = Light::point(Vec3::Y).with_attenuation(Attenuation { constant: 1.0, linear: 0.0, quadratic: 1.0 });
        assert!(matches!(lamp, Light::Point { position: Vec3::Y, intensity: 1.0, attenuation: Attenuation { quadratic: 1.0, .. }, .. }));
        let spot = Light::spot(Vec3::ZERO, Vec3::X).with_cone(0.1, 0.2);
        assert!(matches!(spot, Light::Spot { inner: 0.1, outer: 0.2, color: Vec3::ONE, .. }));
        assert_eq!(sun.with_cone(0.1, 0.2).with_attenuation(Attenuation::default()), sun, "not a spot, no falloff: unchanged");
    }
}
