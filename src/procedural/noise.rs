//! Perlin gradient noise in 2D and 3D, fractal (fBm) sums, and grid evaluation.
//!
//! A lattice of pseudo-random unit gradients, chosen uniformly on the sphere (as the thesis
//! engine did) from a seed; at a point, the dot products of the eight (four) corner gradients
//! with the offsets to the point are blended with the quintic fade `6t⁵ − 15t⁴ + 10t³` (or the
//! thesis' smoothstep `3t² − 2t³`). Everything derives from the seed with integer arithmetic,
//! so the same seed gives the same values on every platform and run.
//!
//! **Range**: [`Perlin::noise3`] and [`Perlin::noise2`] return values in **[−1, 1]**: the raw
//! gradient noise with unit gradients is bounded by √N/2 in N dimensions, and lucerna scales it
//! by 2/√N. Typical values are much smaller (standard deviation ≈ 0.2). Noise is 0 at every
//! lattice point. 2D noise is 3D noise at z = 0, exactly.

use glam::Vec3;

/// Interpolation curve between lattice points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fade {
    /// `6t⁵ − 15t⁴ + 10t³` (Perlin 2002): continuous second derivative.
    #[default]
    Quintic,
    /// `3t² − 2t³` (the thesis engine's): cheaper, visible creases in lighting.
    Smoothstep,
}

/// A seeded Perlin noise field.
#[derive(Clone)]
pub struct Perlin {
    perm: [u8; 512],
    gradients: [[f32; 3]; 256],
    fade: Fade,
}

impl std::fmt::Debug for Perlin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Perlin").field("fade", &self.fade).finish_non_exhaustive()
    }
}

/// SplitMix64: a tiny, well-mixed, platform-independent generator for seeding.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) from 24 random bits (exact in f32).
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
}

const SCALE_3D: f32 = 2.0 / 1.732_050_8; // 2/√3
const SCALE_2D: f32 = 2.0 / 1.732_050_8; // 2D is 3D at z = 0: the same bound applies

#[inline(always)]
fn quintic(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline(always)]
fn smoothstep(t: f32) -> f32 {
    t * t * (3.0 - 2.0 * t)
}

#[inline(always)]
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// `floor` as an integer, without a libm call (x86-64's baseline has no rounding instruction).
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    if x < i as f32 { i - 1 } else { i }
}

impl Perlin {
    /// The field for `seed`, quintic fade.
    pub fn new(seed: u64) -> Self {
        Perlin::with_fade(seed, Fade::Quintic)
    }

    /// The field for `seed` with the given fade.
    pub fn with_fade(seed: u64, fade: Fade) -> Self {
        let mut rng = SplitMix(seed);
        let mut p: [u8; 256] = std::array::from_fn(|i| i as u8);
        for i in (1..256).rev() {
            let j = (rng.next() % (i as u64 + 1)) as usize; // Fisher–Yates
            p.swap(i, j);
        }
        let mut perm = [0u8; 512];
        for i in 0..512 {
            perm[i] = p[i & 255];
        }
        // Uniform on the sphere: a uniform point in the unit ball (rejection), normalised. Only
        // `sqrt` (correctly rounded everywhere) is used, never sin/cos, whose last bits differ
        // between platforms' math libraries.
        let gradients = std::array::from_fn(|_| {
            loop {
                let v = [rng.unit() * 2.0 - 1.0, rng.unit() * 2.0 - 1.0, rng.unit() * 2.0 - 1.0];
                let len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                if len2 > 1e-4 && len2 <= 1.0 {
                    let len = len2.sqrt();
                    break [v[0] / len, v[1] / len, v[2] / len];
                }
            }
        });
        Perlin { perm, gradients, fade }
    }

    #[inline(always)]
    fn fade(&self, t: f32) -> f32 {
        match self.fade {
            Fade::Quintic => quintic(t),
            Fade::Smoothstep => smoothstep(t),
        }
    }

    /// The lattice hash of the (y, z) part: the row term shared by every x of a grid row.
    #[inline(always)]
    fn hash_yz(&self, y: i32, z: i32) -> usize {
        let p = &self.perm;
        p[(p[(z & 255) as usize] as usize + (y & 255) as usize) & 511] as usize
    }

    /// Gradient index of lattice point (x, y, z): `perm[perm[perm[z] + y] + x]`.
    #[inline(always)]
    fn hash(&self, x: i32, y: i32, z: i32) -> usize {
        self.perm[(self.hash_yz(y, z) + (x & 255) as usize) & 511] as usize
    }

    #[inline(always)]
    fn corner(&self, h: usize, dx: f32, dy: f32, dz: f32) -> f32 {
        let g = &self.gradients[h];
        g[0] * dx + g[1] * dy + g[2] * dz
    }

    /// 3D noise at `(x, y, z)`, in [−1, 1].
    pub fn noise3(&self, x: f32, y: f32, z: f32) -> f32 {
        let (ix, iy, iz) = (floor_i32(x), floor_i32(y), floor_i32(z));
        let (dx, dy, dz) = (x - ix as f32, y - iy as f32, z - iz as f32);
        let (u, v, w) = (self.fade(dx), self.fade(dy), self.fade(dz));
        let c =
            |ox: i32, oy: i32, oz: i32| self.corner(self.hash(ix + ox, iy + oy, iz + oz), dx - ox as f32, dy - oy as f32, dz - oz as f32);
        let x00 = lerp(c(0, 0, 0), c(1, 0, 0), u);
        let x10 = lerp(c(0, 1, 0), c(1, 1, 0), u);
        let x01 = lerp(c(0, 0, 1), c(1, 0, 1), u);
        let x11 = lerp(c(0, 1, 1), c(1, 1, 1), u);
        lerp(lerp(x00, x10, v), lerp(x01, x11, v), w) * SCALE_3D
    }

    /// 2D noise at `(x, y)`, in [−1, 1]; equal to `noise3(x, y, 0)`.
    pub fn noise2(&self, x: f32, y: f32) -> f32 {
        let (ix, iy) = (floor_i32(x), floor_i32(y));
        let (dx, dy) = (x - ix as f32, y - iy as f32);
        let (u, v) = (self.fade(dx), self.fade(dy));
        let c = |ox: i32, oy: i32| self.corner(self.hash(ix + ox, iy + oy, 0), dx - ox as f32, dy - oy as f32, 0.0);
        let x0 = lerp(c(0, 0), c(1, 0), u);
        let x1 = lerp(c(0, 1), c(1, 1), u);
        lerp(x0, x1, v) * SCALE_2D
    }

    /// Adds `amplitude · noise3(x0 + i·step, y, z)` to `out[i]` for every `i`: a grid row, with
    /// the (y, z) lattice work done once for the whole row. Equal to calling `noise3` per point.
    pub fn add_row3(&self, out: &mut [f32], x0: f32, step: f32, y: f32, z: f32, amplitude: f32) {
        let (iy, iz) = (floor_i32(y), floor_i32(z));
        let (dy, dz) = (y - iy as f32, z - iz as f32);
        let (v, w) = (self.fade(dy), self.fade(dz));
        let rows = [self.hash_yz(iy, iz), self.hash_yz(iy + 1, iz), self.hash_yz(iy, iz + 1), self.hash_yz(iy + 1, iz + 1)];
        let offsets = [(dy, dz), (dy - 1.0, dz), (dy, dz - 1.0), (dy - 1.0, dz - 1.0)];
        let scale = amplitude * SCALE_3D;
        // Consecutive samples in the same lattice cell share their 8 gradients: fetch them only
        // when the cell changes (most samples of the low octaves).
        let mut cell = i32::MIN;
        let mut g = [[[0.0f32; 3]; 2]; 4];
        for (i, o) in out.iter_mut().enumerate() {
            let x = x0 + i as f32 * step;
            let ix = floor_i32(x);
            if ix != cell {
                cell = ix;
                let xm = (ix & 255) as usize;
                for r in 0..4 {
                    g[r] = [
                        self.gradients[self.perm[(rows[r] + xm) & 511] as usize],
                        self.gradients[self.perm[(rows[r] + xm + 1) & 511] as usize],
                    ];
                }
            }
            let dx = x - ix as f32;
            let u = self.fade(dx);
            let mut edge = [0.0f32; 4];
            for r in 0..4 {
                let [g0, g1] = &g[r];
                let (oy, oz) = offsets[r];
                let a = g0[0] * dx + g0[1] * oy + g0[2] * oz;
                let b = g1[0] * (dx - 1.0) + g1[1] * oy + g1[2] * oz;
                edge[r] = lerp(a, b, u);
            }
            *o += lerp(lerp(edge[0], edge[1], v), lerp(edge[2], edge[3], v), w) * scale;
        }
    }

    /// 3D noise at a point.
    pub fn at(&self, p: Vec3) -> f32 {
        self.noise3(p.x, p.y, p.z)
    }
}

/// Fractal Brownian motion: a sum of octaves of Perlin noise, each `lacunarity` times the
/// frequency and `gain` times the amplitude of the one before, each with its own seed.
#[derive(Debug, Clone)]
pub struct Fbm {
    octaves: Vec<Perlin>,
    /// Frequency of the first octave.
    pub frequency: f32,
    /// Frequency factor between octaves.
    pub lacunarity: f32,
    /// Amplitude factor between octaves.
    pub gain: f32,
}

impl Fbm {
    /// `octaves` octaves (at least 1) seeded from `seed`; frequency 1, lacunarity 2, gain 0.5.
    pub fn new(seed: u64, octaves: usize) -> Self {
        let octaves = (0..octaves.max(1) as u64).map(|i| Perlin::new(seed.wrapping_add(i.wrapping_mul(0x9E37_79B9)))).collect();
        Fbm { octaves, frequency: 1.0, lacunarity: 2.0, gain: 0.5 }
    }

    /// The sum's largest possible magnitude (Σ gainⁱ), to normalise to [−1, 1].
    pub fn amplitude(&self) -> f32 {
        (0..self.octaves.len()).map(|i| self.gain.powi(i as i32)).sum()
    }

    /// 3D fBm at `(x, y, z)`, in ±[`Fbm::amplitude`].
    pub fn noise3(&self, x: f32, y: f32, z: f32) -> f32 {
        let (mut f, mut a, mut sum) = (self.frequency, 1.0, 0.0);
        for o in &self.octaves {
            sum += a * o.noise3(x * f, y * f, z * f);
            f *= self.lacunarity;
            a *= self.gain;
        }
        sum
    }

    /// 2D fBm at `(x, y)`.
    pub fn noise2(&self, x: f32, y: f32) -> f32 {
        let (mut f, mut a, mut sum) = (self.frequency, 1.0, 0.0);
        for o in &self.octaves {
            sum += a * o.noise2(x * f, y * f);
            f *= self.lacunarity;
            a *= self.gain;
        }
        sum
    }

    /// Evaluates a `width × height` grid of 2D fBm at `origin + (i, j) · step`, row by row.
    pub fn grid2(&self, origin: (f32, f32), step: f32, width: usize, height: usize) -> Vec<f32> {
        self.grid3((origin.0, origin.1, 0.0), step, width, height)
    }

    /// Evaluates a `width × height` grid of 3D fBm on the plane `z`, a row (and an octave) at a
    /// time so the per-row lattice work is shared. Equal to `noise3` per point (up to float
    /// rounding of the octave sum's order, which is the same).
    pub fn grid3(&self, origin: (f32, f32, f32), step: f32, width: usize, height: usize) -> Vec<f32> {
        let mut out = vec![0.0f32; width * height];
        for (j, row) in out.chunks_mut(width.max(1)).enumerate() {
            let y = origin.1 + j as f32 * step;
            let (mut f, mut a) = (self.frequency, 1.0);
            for o in &self.octaves {
                o.add_row3(row, origin.0 * f, step * f, y * f, origin.2 * f, a);
                f *= self.lacunarity;
                a *= self.gain;
            }
        }
        out
    }
}

/// The thesis engine's terrain height:
/// `5·P(0.2p) + 2·P(0.4p) + P(p) + P(2p)/2 + P(4p)/4 + P(8p)/8`, then negative values divided
/// by 4 and clamped at −1 (flat valleys, pronounced hills). `p` is in lattice units.
pub fn thesis_terrain(noise: &Perlin, x: f32, z: f32) -> f32 {
    let p = |s: f32| noise.noise2(x * s, z * s);
    let h = 5.0 * p(0.2) + 2.0 * p(0.4) + p(1.0) + p(2.0) / 2.0 + p(4.0) / 4.0 + p(8.0) / 8.0;
    if h < 0.0 { (h / 4.0).max(-1.0) } else { h }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_values_are_stable() {
        // Fixed outputs for fixed seeds: a change here changes every generated world.
        let a = Perlin::new(1);
        let b = Perlin::new(42);
        let samples = [a.noise3(0.5, 0.25, 0.75), a.noise3(-3.3, 7.1, 2.2), b.noise3(0.5, 0.25, 0.75), b.noise2(10.4, -5.6)];
        let golden = [GOLDEN[0], GOLDEN[1], GOLDEN[2], GOLDEN[3]];
        for (s, g) in samples.iter().zip(golden) {
            assert!((s - g).abs() < 1e-6, "{samples:?}");
        }
    }

    const GOLDEN: [f32; 4] = [-0.426_618_58, -0.064_652_09, -0.107_776_01, -0.155_353_17];

    #[test]
    fn zero_at_lattice_points_and_2d_is_3d_at_z0() {
        let n = Perlin::new(7);
        for (x, y, z) in [(0, 0, 0), (3, -5, 8), (-100, 27, -1)] {
            assert_eq!(n.noise3(x as f32, y as f32, z as f32), 0.0);
        }
        for i in 0..1000 {
            let (x, y) = (i as f32 * 0.137 - 50.0, i as f32 * 0.291 + 3.0);
            assert_eq!(n.noise2(x, y), n.noise3(x, y, 0.0));
        }
    }

    #[test]
    fn range_distribution_and_continuity() {
        let n = Perlin::new(3);
        let (mut sum, mut sum_sq, mut max) = (0.0f64, 0.0f64, 0.0f32);
        let count = 200_000;
        for i in 0..count {
            let f = i as f32;
            let v = n.noise3(f * 0.0713, f * 0.0391 + 0.5, f * 0.0173 + 0.25);
            assert!((-1.0..=1.0).contains(&v), "{v}");
            max = max.max(v.abs());
            sum += f64::from(v);
            sum_sq += f64::from(v) * f64::from(v);
        }
        let mean = sum / count as f64;
        let sd = (sum_sq / count as f64 - mean * mean).sqrt();
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((0.1..0.4).contains(&sd), "standard deviation {sd}");
        assert!(max > 0.5, "the range is used: {max}");
        // A step of 0.001 changes the value by at most ~gradient bound · step.
        for i in 0..1000 {
            let (x, y, z) = (i as f32 * 0.37, i as f32 * 0.11, i as f32 * 0.07);
            assert!((n.noise3(x, y, z) - n.noise3(x + 0.001, y, z)).abs() < 0.01);
        }
    }

    #[test]
    fn seeds_give_unrelated_fields() {
        let (a, b) = (Perlin::new(1), Perlin::new(2));
        let (mut dot, mut na, mut nb) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..10_000 {
            let f = i as f32 * 0.173;
            let (x, y) = (f64::from(a.noise2(f, f * 0.7)), f64::from(b.noise2(f, f * 0.7)));
            dot += x * y;
            na += x * x;
            nb += y * y;
        }
        let correlation = dot / (na.sqrt() * nb.sqrt());
        assert!(correlation.abs() < 0.1, "correlation {correlation}");
    }

    #[test]
    fn fbm_grid_matches_pointwise_and_thesis_preset_clamps() {
        let f = Fbm::new(9, 6);
        let grid = f.grid2((1.0, 2.0), 0.1, 8, 4);
        for j in 0..4 {
            for i in 0..8 {
                let (x, y) = (1.0 + i as f32 * 0.1, 2.0 + j as f32 * 0.1);
                assert!((grid[j * 8 + i] - f.noise2(x, y)).abs() < 1e-5, "grid and pointwise agree at ({i}, {j})");
            }
        }
        let g3 = f.grid3((-3.0, 0.5, 7.25), 0.37, 16, 3);
        assert!((g3[2 * 16 + 11] - f.noise3(-3.0 + 11.0 * 0.37, 0.5 + 2.0 * 0.37, 7.25)).abs() < 1e-5);
        assert!((f.amplitude() - 1.96875).abs() < 1e-6);
        let p = Perlin::new(5);
        for i in 0..2000 {
            let h = thesis_terrain(&p, i as f32 * 0.31, i as f32 * 0.17);
            assert!((-1.0..=8.875).contains(&h), "{h}");
        }
    }
}
