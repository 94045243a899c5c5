//! Exposure and tonemapping of lit colour: the lit shaders compute light in 32-bit floats,
//! unbounded, and map it to the displayable range per fragment before fog and the sRGB target
//! (`shaders/include/tonemap.glsl`). Off by default (colours above 1 clip, as before); set per
//! frame with [`crate::render::Pass::set_tonemap`].
//!
//! Mapping per fragment keeps opaque surfaces exactly what a floating-point target and a
//! separate pass would give; blended surfaces are blended after mapping (over already mapped
//! colour), which differs from mapping their sum where a translucent surface is very bright.

/// How lit colour is brought into 0..1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Tonemap {
    /// Nothing: colours above 1 clip, and exposure is not applied (the default).
    #[default]
    Off,
    /// Exposure only, then clipping.
    Linear,
    /// The ACES filmic curve (Narkowicz's fit of the RRT and ODT): contrasty, saturates highlights.
    Aces,
    /// Khronos PBR Neutral: linear up to 0.76, then compressed to white while keeping hue, so
    /// base colours are reproduced as authored (Khronos' reference for glTF viewers).
    Neutral,
}

impl Tonemap {
    /// The shaders' `TONEMAP` specialization constant.
    pub(crate) fn mode(self) -> u32 {
        match self {
            Tonemap::Off => 0,
            Tonemap::Linear => 1,
            Tonemap::Aces => 2,
            Tonemap::Neutral => 3,
        }
    }
}

/// The ACES fit on the CPU (what the shader computes), per channel, for tests and tools.
pub fn aces(x: f32) -> f32 {
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

/// Khronos PBR Neutral on the CPU (what the shader computes), for tests and tools.
pub fn neutral(color: glam::Vec3) -> glam::Vec3 {
    const START: f32 = 0.8 - 0.04;
    const DESATURATION: f32 = 0.15;
    let x = color.min_element();
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let color = color - glam::Vec3::splat(offset);
    let peak = color.max_element();
    if peak < START {
        return color;
    }
    let d = 1.0 - START;
    let new_peak = 1.0 - d * d / (peak + d - START);
    let color = color * (new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    color.lerp(glam::Vec3::splat(new_peak), g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn neutral_keeps_dark_colours_and_maps_bright_ones_below_white() {
        let dark = Vec3::new(0.5, 0.3, 0.2);
        assert!((neutral(dark) - (dark - Vec3::splat(0.04))).abs().max_element() < 1e-6, "linear below the knee, less the offset");
        let bright = neutral(Vec3::new(8.0, 4.0, 2.0));
        assert!(bright.max_element() < 1.0 && bright.x > bright.y && bright.y > bright.z, "{bright}");
        assert!(aces(100.0) > 0.99 && aces(0.18) < 0.3 && aces(0.0) == 0.0);
    }
}
