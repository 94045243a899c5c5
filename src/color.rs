//! Colour conversions shared by every layer: users give sRGB colours (as colour pickers and MTL
//! files show them), shading happens in linear space.

use glam::Vec3;

/// The sRGB transfer function, inverse (IEC 61966-2-1): an sRGB channel to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// [`srgb_to_linear`] on each channel.
pub fn linear_rgb(c: Vec3) -> Vec3 {
    Vec3::new(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z))
}

/// A clear colour (sRGB, alpha linear) as the linear value a colour target is cleared with.
pub fn linear_clear(c: [f32; 4]) -> [f32; 4] {
    [srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), c[3]]
}
