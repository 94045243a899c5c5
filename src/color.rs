//! Colour conversions shared by every layer: users give sRGB colours (as colour pickers and MTL
//! files show them), shading happens in linear space.

use std::sync::OnceLock;

use glam::{Vec3, Vec4};

/// The sRGB transfer function, inverse (IEC 61966-2-1): an sRGB channel to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// Segments of [`srgb_to_linear_fast`]'s table.
const TABLE_SEGMENTS: usize = 1024;

/// The table of [`srgb_to_linear_fast`]: the exact curve at `TABLE_SEGMENTS + 1` points.
fn table() -> &'static [f32; TABLE_SEGMENTS + 1] {
    static TABLE: OnceLock<[f32; TABLE_SEGMENTS + 1]> = OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|i| srgb_to_linear(i as f32 / TABLE_SEGMENTS as f32)))
}

/// One channel through `table`; outside [0, 1] (and NaN) the exact function.
fn from_table(table: &[f32; TABLE_SEGMENTS + 1], c: f32) -> f32 {
    if !(0.0..=1.0).contains(&c) {
        return srgb_to_linear(c);
    }
    let x = c * TABLE_SEGMENTS as f32;
    let i = (x as usize).min(TABLE_SEGMENTS - 1);
    let f = x - i as f32;
    // a·(1−f) + b·f rather than a + (b−a)·f: exact at both ends, so white stays exactly 1.
    table[i] * (1.0 - f) + table[i + 1] * f
}

/// [`srgb_to_linear`] through a table with linear interpolation, for colours converted per
/// instance per frame (tints), where three `powf`s would cost more than packing the instance.
/// Within 1e-6 of the exact function on [0, 1] (the curve's second derivative is at most ~3, so
/// interpolating over 1/1024 errs by at most 3 / (8 · 1024²)); exact at 0 and 1; values outside
/// [0, 1] (and NaN) take the exact path.
pub fn srgb_to_linear_fast(c: f32) -> f32 {
    from_table(table(), c)
}

/// An sRGB colour with linear alpha (a tint, a vertex colour) as the linear value the shaders
/// multiply by, through the table of [`srgb_to_linear_fast`]; white is free.
pub fn linear_rgba(c: Vec4) -> Vec4 {
    if c == Vec4::ONE {
        return c;
    }
    let table = table();
    Vec4::new(from_table(table, c.x), from_table(table, c.y), from_table(table, c.z), c.w)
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

    #[test]
    fn the_table_follows_the_exact_curve() {
        let worst =
            (0..=100_000).map(|i| i as f32 / 100_000.0).map(|c| (srgb_to_linear_fast(c) - srgb_to_linear(c)).abs()).fold(0.0, f32::max);
        assert!(worst < 1e-6, "worst error {worst}");
        assert_eq!((srgb_to_linear_fast(0.0), srgb_to_linear_fast(1.0)), (0.0, 1.0));
        assert_eq!(srgb_to_linear_fast(2.0), srgb_to_linear(2.0), "out of range: exact");
        assert!(srgb_to_linear_fast(f32::NAN).is_nan());
        assert_eq!(linear_rgba(Vec4::new(1.0, 0.5, 0.0, 0.25)).w, 0.25, "alpha stays linear");
    }
}
