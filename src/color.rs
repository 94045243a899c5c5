//! Colour conversions shared by every layer: users give sRGB colours (as colour pickers and MTL
//! files show them), shading happens in linear space.

use glam::Vec3;

/// The sRGB transfer function, inverse (IEC 61966-2-1): an sRGB channel to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// The sRGB transfer function (IEC 61966-2-1): a linear channel to sRGB.
pub fn linear_to_srgb_channel(c: f32) -> f32 {
    if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// [`linear_to_srgb_channel`] on each channel: a linear colour as the sRGB value lucerna's
/// colour parameters take.
pub fn linear_to_srgb(c: Vec3) -> Vec3 {
    Vec3::new(linear_to_srgb_channel(c.x), linear_to_srgb_channel(c.y), linear_to_srgb_channel(c.z))
}

/// [`srgb_to_linear`] on each channel.
pub fn linear_rgb(c: Vec3) -> Vec3 {
    Vec3::new(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z))
}

/// A clear colour (sRGB, alpha linear) as the linear value a colour target is cleared with.
pub fn linear_clear(c: [f32; 4]) -> [f32; 4] {
    [srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), c[3]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_transfer_functions_invert_each_other() {
        for i in 0..=20 {
            let c = i as f32 / 20.0;
            assert!((srgb_to_linear(linear_to_srgb_channel(c)) - c).abs() < 1e-5, "{c}");
        }
        // Black and white are fixed points; mid grey is the familiar 0.5 linear = 0.735 sRGB.
        let c = linear_to_srgb(Vec3::new(0.0, 1.0, 0.5));
        assert!(c.abs_diff_eq(Vec3::new(0.0, 1.0, 0.735_357), 1e-5), "{c}");
    }
}
