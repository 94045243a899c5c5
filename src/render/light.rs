//! Lights as typed values, and their GPU form (`backend::batch::GpuLight`, read by
//! `shaders/include/phong.glsl`).

use glam::{Vec3, Vec4};

pub use crate::backend::batch::GpuLight;
pub use crate::color::linear_rgb;

/// Distance falloff of point and spot lights, at distance `d` from the light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attenuation {
    /// `1 / (constant + linear·d + quadratic·d²)`: the classic form, never quite zero.
    Inverse {
        /// Constant term.
        constant: f32,
        /// Linear term.
        linear: f32,
        /// Quadratic term.
        quadratic: f32,
    },
    /// `(1 − d / range)²`, clamped: full at the light, zero at `range` and beyond — a light
    /// that reaches exactly as far as a scene says.
    Range(f32),
}

impl Default for Attenuation {
    /// The classic "range ≈ 50" coefficients (1, 0.09, 0.032).
    fn default() -> Self {
        Attenuation::Inverse { constant: 1.0, linear: 0.09, quadratic: 0.032 }
    }
}

impl Attenuation {
    /// Falloff that reaches zero at `range` (see [`Attenuation::Range`]).
    pub fn range(range: f32) -> Self {
        Attenuation::Range(range)
    }

    /// The falloff at distance `d` (what the shaders compute).
    pub fn at(&self, d: f32) -> f32 {
        match *self {
            Attenuation::Inverse { constant, linear, quadratic } => 1.0 / (constant + linear * d + quadratic * d * d),
            Attenuation::Range(range) => (1.0 - d / range.max(1e-6)).clamp(0.0, 1.0).powi(2),
        }
    }

    /// The distance at which the falloff has dropped to 1/256 (one step of an 8-bit colour):
    /// how far the light visibly reaches. `None` where it never does (no distance terms).
    pub fn reach(&self) -> Option<f32> {
        const FLOOR: f32 = 256.0;
        match *self {
            Attenuation::Range(range) => (range > 0.0).then_some(range),
            Attenuation::Inverse { constant, linear, quadratic } => {
                let rest = FLOOR - constant;
                if rest <= 0.0 {
                    Some(0.0)
                } else if quadratic > 0.0 {
                    Some((-linear + (linear * linear + 4.0 * quadratic * rest).sqrt()) / (2.0 * quadratic))
                } else if linear > 0.0 {
                    Some(rest / linear)
                } else {
                    None
                }
            }
        }
    }

    /// The GPU form, one formula for both (`phong.glsl`: a branch costs more than the terms):
    /// `(constant, linear, quadratic)` and 1/range (0: no window).
    fn terms(&self) -> (Vec3, f32) {
        match *self {
            Attenuation::Inverse { constant, linear, quadratic } => (Vec3::new(constant, linear, quadratic), 0.0),
            Attenuation::Range(range) => (Vec3::new(1.0, 0.0, 0.0), 1.0 / range.max(1e-6)),
        }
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
        let att = |a: &Attenuation, kind: f32| a.terms().0.extend(kind);
        let dir = |d: Vec3| d.try_normalize().unwrap_or(Vec3::NEG_Y).extend(0.0);
        match *self {
            Light::Directional { direction, color, intensity } => GpuLight {
                position: Vec4::ZERO,
                direction: dir(direction),
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: Vec4::new(1.0, 0.0, 0.0, 0.0),
                cone: Vec4::ZERO,
                shadow: GpuLight::NO_SHADOW,
            },
            Light::Point { position, color, intensity, attenuation } => GpuLight {
                position: position.extend(1.0),
                direction: Vec4::ZERO,
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: att(&attenuation, 1.0),
                cone: Vec4::new(0.0, 0.0, attenuation.terms().1, 0.0),
                shadow: GpuLight::NO_SHADOW,
            },
            Light::Spot { position, direction, inner, outer, color, intensity, attenuation } => GpuLight {
                position: position.extend(1.0),
                direction: dir(direction),
                color: (linear_rgb(color) * intensity).extend(1.0),
                attenuation: att(&attenuation, 2.0),
                cone: {
                    let (cos_inner, cos_outer) = (inner.cos(), outer.max(inner).cos());
                    // The edge's scale, divided once here rather than per fragment.
                    Vec4::new(cos_inner, cos_outer, attenuation.terms().1, 1.0 / (cos_inner - cos_outer).max(1e-6))
                },
                shadow: GpuLight::NO_SHADOW,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_is_where_the_falloff_reaches_one_in_256() {
        let classic = Attenuation::default();
        let d = classic.reach().expect("the classic falloff has distance terms");
        assert!((classic.at(d) - 1.0 / 256.0).abs() < 1e-6, "{d}: {}", classic.at(d));
        assert_eq!(Attenuation::range(12.0).reach(), Some(12.0));
        let linear = Attenuation::Inverse { constant: 1.0, linear: 0.5, quadratic: 0.0 };
        assert!((linear.at(linear.reach().unwrap()) - 1.0 / 256.0).abs() < 1e-6);
        assert_eq!(Attenuation::Inverse { constant: 1.0, linear: 0.0, quadratic: 0.0 }.reach(), None);
    }

    #[test]
    fn short_constructors_fill_the_same_lights_as_the_long_forms() {
        let sun = Light::directional(Vec3::NEG_Y).with_color(Vec3::new(1.0, 0.9, 0.8)).with_intensity(2.0);
        assert_eq!(sun, Light::Directional { direction: Vec3::NEG_Y, color: Vec3::new(1.0, 0.9, 0.8), intensity: 2.0 });
        let lamp = Light::point(Vec3::Y).with_attenuation(Attenuation::range(5.0));
        assert!(matches!(lamp, Light::Point { position: Vec3::Y, intensity: 1.0, attenuation: Attenuation::Range(5.0), .. }));
        let spot = Light::spot(Vec3::ZERO, Vec3::X).with_cone(0.1, 0.2);
        assert!(matches!(spot, Light::Spot { inner: 0.1, outer: 0.2, color: Vec3::ONE, .. }));
        assert_eq!(sun.with_cone(0.1, 0.2).with_attenuation(Attenuation::default()), sun, "not a spot, no falloff: unchanged");
    }

    #[test]
    fn range_falloff_is_full_at_the_light_and_zero_from_the_range_on() {
        let a = Attenuation::range(4.0);
        assert_eq!((a.at(0.0), a.at(2.0), a.at(4.0), a.at(9.0)), (1.0, 0.25, 0.0, 0.0));
        let classic = Attenuation::default();
        assert!((classic.at(10.0) - 1.0 / (1.0 + 0.9 + 3.2)).abs() < 1e-6);
        let gpu = Light::point(Vec3::ZERO).with_attenuation(a).to_gpu();
        assert_eq!((gpu.attenuation, gpu.cone.z), (Vec4::new(1.0, 0.0, 0.0, 1.0), 0.25), "1/range in cone.z, kind in attenuation.w");
        let spot = Light::spot(Vec3::ZERO, Vec3::NEG_Y).with_cone(0.2, 0.4).to_gpu();
        assert!((spot.cone.w - 1.0 / (0.2f32.cos() - 0.4f32.cos())).abs() < 1e-3, "the edge's scale: {}", spot.cone.w);
        assert_eq!(spot.cone.z, 0.0, "no range: no window");
    }

    #[test]
    fn the_layout_names_the_falloff_forms_in_use() {
        use crate::backend::batch::SceneBatch;
        let layout = |lights: &[Light]| {
            let mut batch = SceneBatch::default();
            batch.lights.extend(lights.iter().map(Light::to_gpu));
            batch.prepare(&mut Vec::new());
            let l = batch.light_layout();
            (l.windowed, l.inverse)
        };
        let sun = Light::directional(Vec3::NEG_Y);
        let ranged = Light::point(Vec3::ZERO).with_attenuation(Attenuation::range(5.0));
        let classic = Light::spot(Vec3::ZERO, Vec3::NEG_Y);
        assert_eq!(layout(&[sun]), (false, false), "a directional light has no falloff");
        assert_eq!(layout(&[sun, ranged]), (true, false), "range lights need no division");
        assert_eq!(layout(&[classic]), (false, true));
        assert_eq!(layout(&[ranged, classic]), (true, true), "mixed: the general formula");
    }
}
