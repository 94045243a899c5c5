//! Metallic-roughness correctness: a flat quad with a PBR material under one light of each kind,
//! rendered on lavapipe, against the same BRDF evaluated on the CPU (GGX, height-correlated
//! Smith visibility, Schlick Fresnel, lights scaled by π, ambient through Karis' fit of the
//! split-sum BRDF), for dielectric, metallic and in-between materials at several roughnesses.
//!
//! Tolerance: ±3 of 255 per channel after sRGB encoding, as the Phong test (interpolation and
//! the GPU's sRGB rounding); a highlight's peak is where f32 evaluation order matters most.

use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};
use lucerna::prelude::*;
use lucerna::render::light::linear_rgb;
use lucerna::render::{Material, MaterialDesc, Mesh, MeshData, MetallicRoughness};
use lucerna::testing::render_scene;

const SIZE: u32 = 64;
const EYE: Vec3 = Vec3::new(0.0, 0.0, 5.0);
const AMBIENT: Vec3 = Vec3::splat(0.1);
const BASE: Vec3 = Vec3::new(0.9, 0.6, 0.3);

struct Quad {
    mesh: Mesh,
    material: Material,
    light: Light,
    tonemap: (Tonemap, f32),
}

impl Quad {
    fn new(gfx: &mut Gfx, light: Light, pbr: MetallicRoughness, tonemap: (Tonemap, f32)) -> lucerna::Result<Self> {
        let data = MeshData {
            positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
            normals: Some(vec![Vec3::Z; 4]),
            uvs: Some(vec![Vec2::ZERO; 4]),
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        };
        let mesh = gfx.create_mesh("quad", &data)?;
        let material =
            gfx.create_material("quad.pbr", &MaterialDesc { diffuse: BASE.extend(1.0), pbr: Some(pbr), ..Default::default() })?;
        Ok(Quad { mesh, material, light, tonemap })
    }
}

impl App for Quad {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let projection = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        frame.set_camera(projection * Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y), EYE);
        frame.set_ambient(AMBIENT);
        frame.add_light(self.light);
        frame.set_tonemap(self.tonemap.0, self.tonemap.1);
        frame.draw_mesh(&self.mesh, &self.material, Mat4::IDENTITY);
        Ok(())
    }
}

/// The BRDF on the CPU (linear colour) at point `p` of the quad (normal +Z).
fn shade(light: &Light, pbr: MetallicRoughness, p: Vec3) -> Vec3 {
    let base = linear_rgb(BASE);
    let n = Vec3::Z;
    let v = (EYE - p).normalize();
    let roughness = pbr.roughness.clamp(0.045, 1.0);
    let alpha = roughness * roughness;
    let f0 = Vec3::splat(0.04).lerp(base, pbr.metallic);
    let diffuse_color = base * (1.0 - pbr.metallic);
    let n_v = n.dot(v).max(1e-4);
    // Ambient: diffuse plus the split-sum fit (Karis 2014), written out here.
    let r = Vec4::new(-1.0, -0.0275, -0.572, 0.022) * roughness + Vec4::new(1.0, 0.0425, 1.04, -0.04);
    let a004 = (r.x * r.x).min((-9.28 * n_v).exp2()) * r.x + r.y;
    let (scale, bias) = (-1.04 * a004 + r.z, 1.04 * a004 + r.w);
    let ambient = linear_rgb(AMBIENT);
    let mut color = diffuse_color * ambient + ambient * (f0 * scale + Vec3::splat(bias));
    let (l, radiance) = match *light {
        Light::Directional { direction, color, intensity } => (-direction.normalize(), linear_rgb(color) * intensity),
        Light::Point { position, color, intensity, .. } => {
            let d = (position - p).length();
            ((position - p) / d, linear_rgb(color) * intensity / (1.0 + 0.1 * d * d))
        }
        Light::Spot { position, direction, inner, outer, color, intensity, .. } => {
            let d = (position - p).length();
            let l = (position - p) / d;
            let cone = (((-l).dot(direction.normalize()) - outer.cos()) / (inner.cos() - outer.cos())).clamp(0.0, 1.0);
            (l, linear_rgb(color) * intensity * cone / (1.0 + 0.1 * d * d))
        }
    };
    let n_l = n.dot(l).max(0.0);
    let h = (l + v).normalize();
    let (n_h, v_h) = (n.dot(h).max(0.0), v.dot(h).max(0.0));
    let a2 = alpha * alpha;
    let dd = n_h * n_h * (a2 - 1.0) + 1.0;
    let distribution = a2 / (std::f32::consts::PI * dd * dd);
    let visibility = 0.5 / (n_l * (n_v * n_v * (1.0 - a2) + a2).sqrt() + n_v * (n_l * n_l * (1.0 - a2) + a2).sqrt()).max(1e-6);
    let fresnel = f0 + (Vec3::ONE - f0) * (1.0 - v_h).powi(5);
    color += radiance * n_l * ((Vec3::ONE - fresnel) * diffuse_color + fresnel * (std::f32::consts::PI * distribution * visibility));
    color
}

fn encode(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    255.0 * if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

fn check(name: &str, light: Light, pbr: MetallicRoughness) {
    check_mapped(name, light, pbr, (Tonemap::Off, 1.0));
}

/// The CPU's tonemap of linear `c` (lucerna::render::tonemap's, which the shader mirrors).
fn map(c: Vec3, (tonemap, exposure): (Tonemap, f32)) -> Vec3 {
    match tonemap {
        Tonemap::Off => c,
        Tonemap::Linear => c * exposure,
        Tonemap::Aces => (c * exposure).map(lucerna::render::tonemap::aces),
        Tonemap::Neutral => lucerna::render::tonemap::neutral(c * exposure),
    }
}

fn check_mapped(name: &str, light: Light, pbr: MetallicRoughness, tonemap: (Tonemap, f32)) {
    let settings = Settings { width: SIZE, height: SIZE, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| Quad::new(gfx, light, pbr, tonemap)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "{name}: validation");
    let (mut worst, mut brightest) = (0.0f32, 0.0f32);
    for py in (1..SIZE).step_by(3) {
        for px in (1..SIZE).step_by(3) {
            let p = Vec3::new(-1.0 + (px as f32 + 0.5) * 2.0 / SIZE as f32, 1.0 - (py as f32 + 0.5) * 2.0 / SIZE as f32, 0.0);
            let expected = map(shade(&light, pbr, p), tonemap);
            let got = report.image.get_pixel(px, py).0;
            for c in 0..3 {
                let diff = (encode(expected[c]) - f32::from(got[c])).abs();
                worst = worst.max(diff);
                brightest = brightest.max(encode(expected[c]));
                assert!(diff <= 3.0, "{name}: pixel ({px},{py}) channel {c}: GPU {} vs CPU {:.1}", got[c], encode(expected[c]));
            }
        }
    }
    assert!(brightest > 120.0, "{name}: the light must reach the quad (brightest {brightest:.0})");
    println!("{name}: worst difference {worst:.2}/255");
}

fn point() -> Light {
    Light::point(Vec3::new(0.3, 0.4, 1.2)).with_intensity(1.5).with_attenuation(lucerna::render::Attenuation::Inverse {
        constant: 1.0,
        linear: 0.0,
        quadratic: 0.1,
    })
}

#[test]
fn a_rough_dielectric_under_a_point_light_matches_the_cpu_brdf() {
    check("dielectric r0.7", point(), MetallicRoughness::new(0.0, 0.7));
}

#[test]
fn a_shiny_metal_under_a_point_light_matches_the_cpu_brdf() {
    check("metal r0.3", point(), MetallicRoughness::new(1.0, 0.3));
}

#[test]
fn a_half_metal_under_a_spot_light_matches_the_cpu_brdf() {
    let spot = Light::spot(Vec3::new(-0.2, 0.1, 1.5), Vec3::new(0.1, 0.0, -1.0))
        .with_cone(25f32.to_radians(), 40f32.to_radians())
        .with_intensity(2.0)
        .with_attenuation(lucerna::render::Attenuation::Inverse { constant: 1.0, linear: 0.0, quadratic: 0.1 });
    check("half metal r0.5 spot", spot, MetallicRoughness::new(0.5, 0.5));
}

#[test]
fn a_grazing_directional_light_matches_the_cpu_brdf() {
    check("dielectric r0.2 sun", Light::directional(Vec3::new(0.6, -0.3, -0.7)).with_intensity(1.2), MetallicRoughness::new(0.0, 0.2));
}

fn bright_point() -> Light {
    point().with_intensity(6.0)
}

#[test]
fn khronos_neutral_tonemapping_matches_the_cpu_curve() {
    check_mapped("neutral", bright_point(), MetallicRoughness::new(0.0, 0.4), (Tonemap::Neutral, 0.8));
}

#[test]
fn aces_tonemapping_matches_the_cpu_curve() {
    check_mapped("aces", bright_point(), MetallicRoughness::new(1.0, 0.35), (Tonemap::Aces, 1.5));
}

#[test]
fn exposure_alone_scales_before_clipping() {
    check_mapped("linear", point(), MetallicRoughness::new(0.0, 0.6), (Tonemap::Linear, 0.5));
}

#[test]
fn a_bad_exposure_fails_the_frame() {
    let settings = Settings { width: 16, height: 16, ..Default::default() };
    let e = render_scene(&settings, |gfx| Quad::new(gfx, point(), MetallicRoughness::new(0.0, 0.5), (Tonemap::Aces, f32::NAN)))
        .err()
        .expect("fails");
    assert!(e.to_string().contains("exposure NaN"), "{e}");
}

/// A quad lit only by a uniform environment: irradiance and every prefiltered level are the
/// environment's colour, so each pixel is `diffuse · C + C · (f0 · A + B)`, with A and B read
/// from the split-sum table the GPU samples (bilinear, as its sampler).
struct Lit {
    quad: Quad,
    environment: std::sync::Arc<lucerna::render::Environment>,
}

impl App for Lit {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let projection = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        frame.set_camera(projection * Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y), EYE);
        frame.set_ambient(Vec3::ZERO);
        frame.set_environment(&self.environment, 0.8);
        frame.draw_mesh(&self.quad.mesh, &self.quad.material, Mat4::IDENTITY);
        Ok(())
    }
}

const SKY: [u8; 3] = [180, 200, 230];

fn table_at(table: &lucerna::image::RgbaImage, n_v: f32, roughness: f32) -> (f32, f32) {
    let n = table.width() as f32;
    let (fx, fy) = (n_v * n - 0.5, roughness * n - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let at = |x: f32, y: f32, c: usize| {
        let (x, y) = ((x.clamp(0.0, n - 1.0)) as u32, (y.clamp(0.0, n - 1.0)) as u32);
        f32::from(table.get_pixel(x, y)[c]) / 255.0
    };
    let sample = |c| {
        let top = at(x0, y0, c) * (1.0 - tx) + at(x0 + 1.0, y0, c) * tx;
        let bottom = at(x0, y0 + 1.0, c) * (1.0 - tx) + at(x0 + 1.0, y0 + 1.0, c) * tx;
        top * (1.0 - ty) + bottom * ty
    };
    (sample(0), sample(1))
}

#[test]
fn a_uniform_environment_lights_metals_and_dielectrics_as_the_split_sum_says() {
    let table = lucerna::render::ibl::brdf_table();
    let sky = Vec3::new(
        lucerna::render::srgb_to_linear(f32::from(SKY[0]) / 255.0),
        lucerna::render::srgb_to_linear(f32::from(SKY[1]) / 255.0),
        lucerna::render::srgb_to_linear(f32::from(SKY[2]) / 255.0),
    ) * 0.8;
    for pbr in [MetallicRoughness::new(0.0, 0.5), MetallicRoughness::new(1.0, 0.3), MetallicRoughness::new(0.6, 0.9)] {
        let settings = Settings { width: SIZE, height: SIZE, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
        let report = render_scene(&settings, |gfx| {
            let faces: [lucerna::image::RgbaImage; 6] =
                std::array::from_fn(|_| lucerna::image::RgbaImage::from_pixel(8, 8, lucerna::image::Rgba([SKY[0], SKY[1], SKY[2], 255])));
            let environment = std::sync::Arc::new(gfx.create_environment("uniform", &faces, 8)?);
            Ok(Lit { quad: Quad::new(gfx, Light::directional(Vec3::NEG_Z), pbr, (Tonemap::Off, 1.0))?, environment })
        })
        .unwrap();
        assert_eq!(report.validation.errors + report.validation.warnings, 0);
        let base = linear_rgb(BASE);
        let f0 = Vec3::splat(0.04).lerp(base, pbr.metallic);
        for (px, py) in [(5, 5), (32, 32), (58, 20), (10, 50)] {
            let p = Vec3::new(-1.0 + (px as f32 + 0.5) * 2.0 / SIZE as f32, 1.0 - (py as f32 + 0.5) * 2.0 / SIZE as f32, 0.0);
            let n_v = (EYE - p).normalize().z;
            let (a, b) = table_at(&table, n_v, pbr.roughness);
            let expected = base * (1.0 - pbr.metallic) * sky + sky * (f0 * a + Vec3::splat(b));
            let got = report.image.get_pixel(px, py).0;
            for c in 0..3 {
                let diff = (encode(expected[c]) - f32::from(got[c])).abs();
                assert!(diff <= 3.0, "{pbr:?} pixel ({px},{py}) channel {c}: GPU {} vs CPU {:.1}", got[c], encode(expected[c]));
            }
        }
    }
}

#[test]
fn bad_environment_faces_fail_naming_the_face() {
    let settings = Settings { width: 16, height: 16, ..Default::default() };
    let e = render_scene(&settings, |gfx| {
        let mut faces: [lucerna::image::RgbaImage; 6] = std::array::from_fn(|_| lucerna::image::RgbaImage::new(8, 8));
        faces[3] = lucerna::image::RgbaImage::new(8, 4);
        gfx.create_environment("lopsided", &faces, 8).map(|_| ())?;
        Quad::new(gfx, point(), MetallicRoughness::new(0.0, 0.5), (Tonemap::Off, 1.0))
    })
    .err()
    .expect("fails")
    .to_string();
    assert!(e.contains("environment lopsided") && e.contains("-Y (bottom)") && e.contains("8x4"), "{e}");
}
