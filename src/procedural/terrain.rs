//! Terrain: a heightfield mesh (triangle strips) from any `Fn(x, z) -> height`, with normals
//! from the height grid and vertex colours from a height palette.

use glam::{Vec2, Vec3, Vec4};

use super::noise::{Perlin, thesis_terrain};
use super::shapes::strip_indices;
use crate::render::{MeshData, Topology};

/// Height → colour mapping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Palette {
    /// Black (lowest) to white (highest), as the thesis' first terrain.
    Grey,
    /// Water, sand, grass, rock, snow bands.
    #[default]
    Banded,
    /// The same bands blended into each other over [`BLEND_WIDTH`] of height around each
    /// border: no stair-stepped band edges where a border crosses the grid's triangles.
    Blended,
}

/// The bands of [`Palette::Banded`]: (upper limit of normalised height, sRGB colour).
const BANDS: [(f32, Vec3); 5] = [
    (0.18, Vec3::new(0.16, 0.33, 0.60)), // water
    (0.24, Vec3::new(0.76, 0.70, 0.50)), // sand
    (0.55, Vec3::new(0.28, 0.52, 0.22)), // grass
    (0.80, Vec3::new(0.45, 0.40, 0.36)), // rock
    (1.01, Vec3::new(0.95, 0.95, 0.97)), // snow
];

/// Normalised height over which [`Palette::Blended`] goes from one band to the next (centred on
/// the border; narrower than the thinnest band, sand's 0.06).
pub const BLEND_WIDTH: f32 = 0.05;

impl Palette {
    /// The sRGB colour at normalised height `t` (0 lowest, 1 highest).
    pub fn color(self, t: f32) -> Vec4 {
        let t = t.clamp(0.0, 1.0);
        match self {
            Palette::Grey => Vec3::splat(t).extend(1.0),
            Palette::Banded => BANDS.iter().find(|(limit, _)| t < *limit).map_or(Vec3::ONE, |(_, c)| *c).extend(1.0),
            Palette::Blended => {
                // Start from the band t is in, then blend towards each neighbour whose border
                // is within half the width (smoothstep: no kink where the blend begins).
                let i = BANDS.iter().position(|(limit, _)| t < *limit).unwrap_or(BANDS.len() - 1);
                let mut color = BANDS[i].1;
                let half = BLEND_WIDTH * 0.5;
                if i + 1 < BANDS.len() {
                    let border = BANDS[i].0;
                    let s = smoothstep(border - half, border + half, t);
                    color = color.lerp(BANDS[i + 1].1, s);
                }
                if i > 0 {
                    let border = BANDS[i - 1].0;
                    let s = smoothstep(border - half, border + half, t);
                    color = BANDS[i - 1].1.lerp(color, s);
                }
                color.extend(1.0)
            }
        }
    }
}

/// 0 below `a`, 1 above `b`, the cubic Hermite ramp between.
fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// How to build a terrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainDesc {
    /// Vertices along X.
    pub columns: usize,
    /// Vertices along Z.
    pub rows: usize,
    /// World size (X, Z), centred on the origin.
    pub size: Vec2,
    /// Colours by height.
    pub palette: Palette,
}

impl Default for TerrainDesc {
    /// The thesis' 150 × 150 terrain.
    fn default() -> Self {
        TerrainDesc { columns: 150, rows: 150, size: Vec2::splat(150.0), palette: Palette::Banded }
    }
}

/// The thesis' fractal height function for `seed`, in world units (`scale` world units per
/// lattice cell, heights multiplied by `height`).
pub fn thesis_heights(seed: u64, scale: f32, height: f32) -> impl Fn(f32, f32) -> f32 + Sync {
    let noise = Perlin::new(seed);
    move |x, z| thesis_terrain(&noise, x / scale, z / scale) * height
}

/// Builds the heightfield mesh (strips with restarts, smooth normals from the grid, colours).
/// Heights are evaluated on both cores for big grids.
pub fn terrain(desc: &TerrainDesc, height: impl Fn(f32, f32) -> f32 + Sync) -> MeshData {
    let (columns, rows) = (desc.columns.max(2), desc.rows.max(2));
    let step = Vec2::new(desc.size.x / (columns - 1) as f32, desc.size.y / (rows - 1) as f32);
    let origin = -desc.size * 0.5;
    let mut heights = vec![0.0f32; columns * rows];
    let threads = if columns * rows >= 1 << 16 { std::thread::available_parallelism().map_or(1, |n| n.get()).min(8) } else { 1 };
    let chunk_rows = rows.div_ceil(threads);
    std::thread::scope(|scope| {
        for (t, chunk) in heights.chunks_mut(chunk_rows * columns).enumerate() {
            let height = &height;
            scope.spawn(move || {
                for (k, h) in chunk.iter_mut().enumerate() {
                    let (r, c) = (t * chunk_rows + k / columns, k % columns);
                    *h = height(origin.x + c as f32 * step.x, origin.y + r as f32 * step.y);
                }
            });
        }
    });
    let (min, max) = heights.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &h| (lo.min(h), hi.max(h)));
    let span = (max - min).max(1e-6);
    let at = |c: usize, r: usize| heights[r * columns + c];
    let mut mesh = MeshData { topology: Topology::TriangleStrip, ..Default::default() };
    let (mut normals, mut colors, mut uvs) =
        (Vec::with_capacity(heights.len()), Vec::with_capacity(heights.len()), Vec::with_capacity(heights.len()));
    mesh.positions.reserve(heights.len());
    for r in 0..rows {
        for c in 0..columns {
            let h = at(c, r);
            mesh.positions.push(Vec3::new(origin.x + c as f32 * step.x, h, origin.y + r as f32 * step.y));
            // Central differences (one-sided at the borders).
            let (c0, c1, r0, r1) = (c.saturating_sub(1), (c + 1).min(columns - 1), r.saturating_sub(1), (r + 1).min(rows - 1));
            let dx = (at(c1, r) - at(c0, r)) / ((c1 - c0) as f32 * step.x);
            let dz = (at(c, r1) - at(c, r0)) / ((r1 - r0) as f32 * step.y);
            normals.push(Vec3::new(-dx, 1.0, -dz).normalize());
            colors.push(desc.palette.color((h - min) / span));
            uvs.push(Vec2::new(c as f32 / (columns - 1) as f32, r as f32 / (rows - 1) as f32));
        }
    }
    mesh.normals = Some(normals);
    mesh.colors = Some(colors);
    mesh.uvs = Some(uvs);
    mesh.indices = strip_indices(columns, rows);
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slope_has_the_right_normals_and_counts() {
        let desc = TerrainDesc { columns: 16, rows: 9, size: Vec2::new(15.0, 8.0), palette: Palette::Grey };
        let mesh = terrain(&desc, |x, _| x * 0.5);
        assert!(mesh.validate("slope").is_ok());
        assert_eq!(mesh.positions.len(), 16 * 9);
        let expected = Vec3::new(-0.5, 1.0, 0.0).normalize();
        assert!(mesh.normals.as_ref().is_some_and(|n| n.iter().all(|n| (*n - expected).length() < 1e-5)));
        // Grey ramp: lowest black, highest white.
        let colors = mesh.colors.as_ref().map(|c| (c[0], c[15]));
        assert_eq!(colors, Some((Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::ONE)));
    }

    #[test]
    fn the_blended_palette_is_continuous_and_keeps_each_bands_colour_inside_it() {
        // Steps of 1e-4 in height change no channel by more than 0.02 (the banded palette jumps
        // by up to 0.4 at a border).
        let max_step = |p: Palette| {
            (0..10_000).map(|i| (p.color(i as f32 / 1e4) - p.color((i + 1) as f32 / 1e4)).abs().max_element()).fold(0.0, f32::max)
        };
        assert!(max_step(Palette::Blended) < 0.02, "{}", max_step(Palette::Blended));
        assert!(max_step(Palette::Banded) > 0.3);
        // Away from the borders it is the banded palette.
        for t in [0.05, 0.21, 0.4, 0.7, 0.95] {
            assert_eq!(Palette::Blended.color(t), Palette::Banded.color(t), "t = {t}");
        }
        // On a border: halfway between the two bands.
        let mid = (BANDS[2].1 + BANDS[3].1) * 0.5;
        assert!((Palette::Blended.color(BANDS[2].0).truncate() - mid).abs().max_element() < 1e-5);
    }

    #[test]
    fn big_grids_are_split_across_threads_identically() {
        let f = thesis_heights(3, 20.0, 4.0);
        let small = TerrainDesc { columns: 300, rows: 300, size: Vec2::splat(100.0), palette: Palette::Banded };
        let a = terrain(&small, &f);
        let h = |c: usize, r: usize| f(-50.0 + c as f32 * 100.0 / 299.0, -50.0 + r as f32 * 100.0 / 299.0);
        assert_eq!(a.positions[299 * 300 + 7].y, h(7, 299));
        assert_eq!(a.positions[150 * 300 + 150].y, h(150, 150));
    }
}
