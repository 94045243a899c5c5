//! Image-based light on the CPU: a sky (six cube faces, sRGB) prefiltered once into what the lit
//! shaders sample for metallic-roughness materials (`shaders/include/ibl.glsl`):
//!
//! - an **atlas** of equirectangular blocks, each `2h × h` (longitude × latitude, the mapping of
//!   [`equirectangular_at`]): block 0 the diffuse irradiance (the cosine-weighted mean radiance
//!   around each normal), blocks `1..=levels` the radiance prefiltered by the GGX lobe of
//!   roughness `k / (levels − 1)`, sampled with importance sampling from a box-filtered mip chain
//!   of the sky (filtered importance sampling: each sample reads the mip whose texel covers its
//!   share of the lobe, so few samples give a smooth result);
//! - the **split-sum BRDF table** (Karis, "Real Shading in Unreal Engine 4", 2013): for `n·v`
//!   and roughness, the scale and bias of `f0` that the specular lobe integrates to, with the
//!   same height-correlated Smith visibility as the direct lights.
//!
//! Everything is deterministic (Hammersley point sets), so an environment's textures, and the
//! frames lit by it, are the same every run.

use glam::{Vec2, Vec3};
use image::RgbaImage;

use super::cube_map::{equirectangular_at, face_at};
use crate::color::{linear_to_srgb_channel, srgb_to_linear};

/// Prefiltered specular levels (roughness 0, 0.2, … 1).
pub const SPECULAR_LEVELS: u32 = 6;
/// Side of the split-sum BRDF table.
pub const BRDF_TABLE_SIZE: u32 = 32;

/// A linear-light cube with a box-filtered mip chain: `levels[m][face]` is `size >> m` square.
struct LinearCube {
    levels: Vec<[Vec<Vec3>; 6]>,
    size: u32,
}

impl LinearCube {
    fn new(faces: &[RgbaImage; 6]) -> Self {
        let size = faces[0].width();
        let table: Vec<f32> = (0..=255u8).map(|b| srgb_to_linear(f32::from(b) / 255.0)).collect();
        let base: [Vec<Vec3>; 6] = std::array::from_fn(|f| {
            faces[f].pixels().map(|p| Vec3::new(table[p[0] as usize], table[p[1] as usize], table[p[2] as usize])).collect()
        });
        let mut levels = vec![base];
        let mut s = size;
        while s > 1 {
            let half = s / 2;
            let prev = levels.last().map_or_else(|| std::array::from_fn(|_| Vec::new()), |l| l.clone());
            let next: [Vec<Vec3>; 6] = std::array::from_fn(|f| {
                let p = &prev[f];
                (0..half * half)
                    .map(|i| {
                        let (x, y) = ((i % half) * 2, (i / half) * 2);
                        let at = |dx: u32, dy: u32| p[((y + dy) * s + x + dx) as usize];
                        (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1)) * 0.25
                    })
                    .collect()
            });
            levels.push(next);
            s = half;
        }
        LinearCube { levels, size }
    }

    /// Bilinear within the face, at mip `lod` (rounded to the nearest level).
    fn sample(&self, direction: Vec3, lod: f32) -> Vec3 {
        let m = (lod.max(0.0).round() as usize).min(self.levels.len() - 1);
        let s = (self.size >> m).max(1) as i64;
        let (face, uv) = face_at(direction);
        let texels = &self.levels[m][face];
        let (fx, fy) = (uv.x * s as f32 - 0.5, uv.y * s as f32 - 0.5);
        let (x0, y0) = (fx.floor() as i64, fy.floor() as i64);
        let (tx, ty) = (fx - fx.floor(), fy - fy.floor());
        let at = |x: i64, y: i64| texels[(y.clamp(0, s - 1) * s + x.clamp(0, s - 1)) as usize];
        let top = at(x0, y0).lerp(at(x0 + 1, y0), tx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), tx);
        top.lerp(bottom, ty)
    }

    /// Solid angle of one texel of mip 0 (on average).
    fn texel_solid_angle(&self) -> f32 {
        4.0 * std::f32::consts::PI / (6.0 * (self.size * self.size) as f32)
    }
}

/// The `i`-th of `n` Hammersley points in the unit square.
fn hammersley(i: u32, n: u32) -> Vec2 {
    Vec2::new((i as f32 + 0.5) / n as f32, i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0))
}

/// A unit vector perpendicular frame around `n`: (tangent, bitangent).
fn frame(n: Vec3) -> (Vec3, Vec3) {
    let up = if n.y.abs() < 0.999 { Vec3::Y } else { Vec3::X };
    let t = up.cross(n).normalize();
    (t, n.cross(t))
}

/// A GGX half vector around +Z for point `xi`, and alpha (roughness²).
fn ggx_half(xi: Vec2, alpha: f32) -> Vec3 {
    let phi = std::f32::consts::TAU * xi.x;
    let cos_theta = ((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y)).max(0.0).sqrt();
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

fn ggx_d(n_h: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let d = n_h * n_h * (a2 - 1.0) + 1.0;
    a2 / (std::f32::consts::PI * d * d)
}

/// The lit shaders' height-correlated Smith visibility term.
fn smith_visibility(n_l: f32, n_v: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    0.5 / (n_l * (n_v * n_v * (1.0 - a2) + a2).sqrt() + n_v * (n_l * n_l * (1.0 - a2) + a2).sqrt()).max(1e-6)
}

/// The direction an equirectangular texel centre looks along (inverse of [`equirectangular_at`]).
fn equirectangular_direction(uv: Vec2) -> Vec3 {
    let longitude = (uv.x - 0.5) * std::f32::consts::TAU;
    let polar = uv.y * std::f32::consts::PI;
    Vec3::new(polar.sin() * longitude.sin(), polar.cos(), -polar.sin() * longitude.cos())
}

/// The cosine-weighted mean radiance around `n` (what a white Lambertian surface facing `n`
/// reflects, with lucerna's lights-scaled-by-π convention).
fn irradiance(cube: &LinearCube, n: Vec3, samples: u32) -> Vec3 {
    let (t, b) = frame(n);
    let mut sum = Vec3::ZERO;
    for i in 0..samples {
        let xi = hammersley(i, samples);
        let (r, phi) = (xi.y.sqrt(), std::f32::consts::TAU * xi.x);
        let local = Vec3::new(r * phi.cos(), r * phi.sin(), (1.0 - xi.y).max(0.0).sqrt());
        let l = t * local.x + b * local.y + n * local.z;
        let pdf = local.z / std::f32::consts::PI;
        let lod = 0.5 * (1.0 / (samples as f32 * pdf.max(1e-4)) / cube.texel_solid_angle()).log2() + 1.0;
        sum += cube.sample(l, lod);
    }
    sum / samples as f32
}

/// Radiance around `r` prefiltered by the GGX lobe of `roughness` (with n = v = r).
fn prefiltered(cube: &LinearCube, r: Vec3, roughness: f32, samples: u32) -> Vec3 {
    if roughness <= 0.0 {
        return cube.sample(r, 0.0);
    }
    let alpha = roughness * roughness;
    let (t, b) = frame(r);
    let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
    for i in 0..samples {
        let h = ggx_half(hammersley(i, samples), alpha);
        let h = t * h.x + b * h.y + r * h.z;
        let l = 2.0 * r.dot(h) * h - r;
        let n_l = r.dot(l);
        if n_l > 0.0 {
            // pdf of l: D · (n·h) / (4 v·h), and n·h = v·h here.
            let pdf = ggx_d(r.dot(h).max(0.0), alpha) / 4.0;
            let lod = 0.5 * (1.0 / (samples as f32 * pdf.max(1e-6)) / cube.texel_solid_angle()).log2() + 1.0;
            sum += cube.sample(l, lod) * n_l;
            weight += n_l;
        }
    }
    if weight > 0.0 { sum / weight } else { cube.sample(r, 0.0) }
}

/// The atlas of irradiance and prefiltered blocks (module docs), each `2·height × height`,
/// sRGB-encoded.
pub fn prefilter_atlas(faces: &[RgbaImage; 6], height: u32) -> RgbaImage {
    let cube = LinearCube::new(faces);
    let (w, h) = (2 * height, height);
    let blocks = 1 + SPECULAR_LEVELS;
    let mut atlas = RgbaImage::new(w, h * blocks);
    for block in 0..blocks {
        // Blurrier blocks are computed coarser and scaled up bilinearly: they hold no detail.
        let ch = if block == 0 { (h / 4).max(4) } else { (h >> (block - 1).min(3)).max(4) };
        let cw = 2 * ch;
        let values: Vec<Vec3> = (0..cw * ch)
            .map(|i| {
                let uv = Vec2::new(((i % cw) as f32 + 0.5) / cw as f32, ((i / cw) as f32 + 0.5) / ch as f32);
                let d = equirectangular_direction(uv);
                if block == 0 {
                    irradiance(&cube, d, 128)
                } else {
                    prefiltered(&cube, d, (block - 1) as f32 / (SPECULAR_LEVELS - 1) as f32, 48)
                }
            })
            .collect();
        for y in 0..h {
            for x in 0..w {
                let (fx, fy) = ((x as f32 + 0.5) / w as f32 * cw as f32 - 0.5, (y as f32 + 0.5) / h as f32 * ch as f32 - 0.5);
                let (x0, y0) = (fx.floor() as i64, fy.floor() as i64);
                let (tx, ty) = (fx - fx.floor(), fy - fy.floor());
                // Longitude wraps, latitude clamps.
                let at = |x: i64, y: i64| values[(y.clamp(0, ch as i64 - 1) * cw as i64 + x.rem_euclid(cw as i64)) as usize];
                let v = at(x0, y0).lerp(at(x0 + 1, y0), tx).lerp(at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), tx), ty);
                let encode = |c: f32| (linear_to_srgb_channel(c.clamp(0.0, 1.0)) * 255.0).round() as u8;
                atlas.put_pixel(x, block * h + y, image::Rgba([encode(v.x), encode(v.y), encode(v.z), 255]));
            }
        }
    }
    atlas
}

/// The split-sum scale and bias of `f0` at `n_v` and `roughness` (what the table holds).
pub fn split_sum(n_v: f32, roughness: f32, samples: u32) -> Vec2 {
    let n_v = n_v.clamp(1e-4, 1.0);
    let alpha = (roughness.clamp(0.045, 1.0)).powi(2);
    let v = Vec3::new((1.0 - n_v * n_v).sqrt(), 0.0, n_v);
    let mut ab = Vec2::ZERO;
    for i in 0..samples {
        let h = ggx_half(hammersley(i, samples), alpha);
        let l = 2.0 * v.dot(h) * h - v;
        let (n_l, n_h, v_h) = (l.z.max(0.0), h.z.max(0.0), v.dot(h).max(0.0));
        if n_l > 0.0 {
            // The sample's weight: Vis · 4 (n·l)(v·h) / (n·h), the estimator of ∫ D·Vis·(n·l).
            let g = smith_visibility(n_l, n_v, alpha) * 4.0 * n_l * v_h / n_h.max(1e-6);
            let fc = (1.0 - v_h).powi(5);
            ab += Vec2::new((1.0 - fc) * g, fc * g);
        }
    }
    ab / samples as f32
}

/// The split-sum table: `x` is n·v (0..1), `y` roughness (0..1), red the scale and green the
/// bias of f0 (linear data).
pub fn brdf_table() -> RgbaImage {
    let n = BRDF_TABLE_SIZE;
    RgbaImage::from_fn(n, n, |x, y| {
        let ab = split_sum((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32, 256);
        image::Rgba([(ab.x.clamp(0.0, 1.0) * 255.0).round() as u8, (ab.y.clamp(0.0, 1.0) * 255.0).round() as u8, 0, 255])
    })
}

/// A neutral studio panorama (equirectangular, `2·height × height`, sRGB), made here so scenes
/// get image-based light without an asset: a pale sky over a mid-grey floor, two soft box
/// lights high left and right, and a dim fill behind. What glTF viewers light samples with.
pub fn studio_panorama(height: u32) -> RgbaImage {
    let (w, h) = (2 * height.max(1), height.max(1));
    let boxes = [
        (Vec3::new(-0.6, 0.6, -0.5).normalize(), 0.25, 3.0),
        (Vec3::new(0.7, 0.5, 0.4).normalize(), 0.2, 2.0),
        (Vec3::new(0.0, 0.3, 1.0).normalize(), 0.3, 0.6),
    ];
    RgbaImage::from_fn(w, h, |x, y| {
        let d = equirectangular_direction(Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32));
        let mut c = if d.y >= 0.0 { Vec3::new(0.55, 0.6, 0.68).lerp(Vec3::new(0.35, 0.38, 0.42), d.y) } else { Vec3::splat(0.18) };
        for (centre, radius, strength) in boxes {
            // A soft-edged disc: full inside 70 % of the radius, fading to nothing at it.
            let angle = d.dot(centre).clamp(-1.0, 1.0).acos();
            let t = ((radius - angle) / (0.3 * radius)).clamp(0.0, 1.0);
            c += Vec3::splat(strength * t * t * (3.0 - 2.0 * t));
        }
        let encode = |v: f32| (linear_to_srgb_channel(v.clamp(0.0, 1.0)) * 255.0).round() as u8;
        image::Rgba([encode(c.x), encode(c.y), encode(c.z), 255])
    })
}

/// Where the shaders sample a direction: the atlas's equirectangular coordinates (for tests).
pub fn atlas_uv(direction: Vec3) -> Vec2 {
    equirectangular_at(direction)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::cube_map::direction_of;

    fn sky(top: [u8; 3], bottom: [u8; 3]) -> [RgbaImage; 6] {
        std::array::from_fn(|face| {
            RgbaImage::from_fn(16, 16, |x, y| {
                let d = direction_of(face, Vec2::new((x as f32 + 0.5) / 16.0, (y as f32 + 0.5) / 16.0));
                let c = if d.y >= 0.0 { top } else { bottom };
                image::Rgba([c[0], c[1], c[2], 255])
            })
        })
    }

    #[test]
    fn a_uniform_sky_prefilters_to_itself_everywhere() {
        let atlas = prefilter_atlas(&sky([200, 120, 40], [200, 120, 40]), 8);
        for p in atlas.pixels() {
            for (c, want) in [200u8, 120, 40].into_iter().enumerate() {
                assert!((i16::from(p[c]) - i16::from(want)).abs() <= 1, "{p:?}");
            }
        }
    }

    #[test]
    fn a_bright_sky_over_dark_ground_lights_upward_normals_more() {
        let atlas = prefilter_atlas(&sky([255, 255, 255], [0, 0, 0]), 8);
        let (up, down) = (atlas.get_pixel(8, 0)[0], atlas.get_pixel(8, 7)[0]);
        assert!(up > 240 && down < 80 && down < up, "up {up} down {down}");
        // A half-space sky lights a normal at angle θ from up by (1 + cos θ) / 2 (row 4 of 8:
        // θ = 101.25°), worked out by hand.
        let theta = 4.5f32 / 8.0 * std::f32::consts::PI;
        let expected = linear_to_srgb_channel((1.0 + theta.cos()) / 2.0) * 255.0;
        let sideways = f32::from(atlas.get_pixel(8, 4)[0]);
        assert!((sideways - expected).abs() < 8.0, "sideways {sideways} expected {expected}");
        // The mirror block looking up sees the sky itself.
        assert!(atlas.get_pixel(8, 8)[0] > 250);
    }

    /// ∫ D·Vis·F·(n·l) dω by brute-force quadrature over the hemisphere (f0 = 1: scale + bias;
    /// f0 = 0: bias), independent of the importance sampling.
    fn quadrature(n_v: f32, roughness: f32, f0: f32) -> f32 {
        let alpha = roughness * roughness;
        let v = Vec3::new((1.0 - n_v * n_v).sqrt(), 0.0, n_v);
        let (steps_t, steps_p) = (400, 400);
        let mut sum = 0.0f64;
        for i in 0..steps_t {
            let theta = (i as f32 + 0.5) / steps_t as f32 * std::f32::consts::FRAC_PI_2;
            for j in 0..steps_p {
                let phi = (j as f32 + 0.5) / steps_p as f32 * std::f32::consts::TAU;
                let l = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                let h = (l + v).normalize();
                let f = f0 + (1.0 - f0) * (1.0 - v.dot(h).max(0.0)).powi(5);
                let value = ggx_d(h.z, alpha) * smith_visibility(l.z, n_v, alpha) * f * l.z;
                let d_omega = theta.sin() * (std::f32::consts::FRAC_PI_2 / steps_t as f32) * (std::f32::consts::TAU / steps_p as f32);
                sum += f64::from(value * d_omega);
            }
        }
        sum as f32
    }

    #[test]
    fn the_split_sum_matches_a_quadrature_of_the_same_brdf() {
        let ab = split_sum(1.0, 0.045, 512);
        assert!((ab.x + ab.y - 1.0).abs() < 0.03, "whole at normal incidence and smooth: {ab}");
        for (n_v, r) in [(0.5, 0.5), (0.9, 0.3), (0.2, 0.8), (0.7, 1.0)] {
            let ab = split_sum(n_v, r, 1024);
            let (whole, bias) = (quadrature(n_v, r, 1.0), quadrature(n_v, r, 0.0));
            assert!(
                (ab.x + ab.y - whole).abs() < 0.02 && (ab.y - bias).abs() < 0.01,
                "n·v {n_v} r {r}: table {ab}, quadrature {} {bias}",
                whole - bias
            );
        }
    }
}
