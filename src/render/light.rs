//! Lights as typed values, and their GPU layout (`shaders/include/phong.glsl`).

use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec4};

use super::gfx::srgb_to_linear;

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

/// One light as the fragment shader reads it (std430, 80 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz position.
    pub position: Vec4,
    /// xyz unit direction of travel.
    pub direction: Vec4,
    /// rgb linear colour × intensity.
    pub color: Vec4,
    /// constant, linear, quadratic, kind (0 directional, 1 point, 2 spot).
    pub attenuation: Vec4,
    /// cos(inner), cos(outer).
    pub cone: Vec4,
}

const _: () = assert!(std::mem::size_of::<GpuLight>() == 80);

/// sRGB colour to linear, per channel.
pub fn linear_rgb(c: Vec3) -> Vec3 {
    Vec3::new(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z))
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
