//! A repeatable pseudo-random number per index, for examples that scatter things (the same
//! layout on every run, so their headless frames are reproducible).

/// A number in 0..1 for `i` and `salt` (an integer hash: no state, no seed to carry).
pub fn hash01(i: usize, salt: u32) -> f32 {
    let mut x = (i as u32).wrapping_mul(0x9E37_79B9) ^ salt.wrapping_mul(0x85EB_CA6B);
    x ^= x >> 16;
    x = x.wrapping_mul(0x7FEB_352D);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846C_A68B);
    x ^= x >> 16;
    (x >> 8) as f32 / (1u32 << 24) as f32
}
