//! Distance fog against its formula: unlit white quads at known distances from the camera,
//! each pixel compared with `mix(fog, white, visibility(d))` (linear, then sRGB) computed on
//! the CPU from that pixel's world position; lit surfaces fog the same way; and a reference
//! image of lit cubes receding into fog (the same on Vulkan and GL, default tolerance).

use lucerna::color::{linear_rgb, linear_to_srgb};
use lucerna::glam::{Mat4, Vec3, Vec4};
use lucerna::prelude::*;
use lucerna::render::{Fog, Material, MaterialDesc, Mesh, MeshData};
use lucerna::testing::render_scene;

/// 96 × 32 pixels, one world unit per pixel: three 32-pixel quads side by side.
const SIZE: (u32, u32) = (96, 32);
/// Each quad's depth below the camera plane (z = 0), left to right.
const DEPTHS: [f32; 3] = [10.0, 30.0, 50.0];
/// Where the fog is measured from (not the projection's origin: distances then vary per pixel).
const EYE: Vec3 = Vec3::new(48.0, 16.0, 0.0);
const FOG_COLOR: Vec3 = Vec3::new(0.2, 0.4, 0.8);
/// Per channel, of 255: the GPU's sRGB encoding against the CPU's.
const TOLERANCE: i32 = 2;

struct Quads {
    quad: Mesh,
    material: Material,
    fog: Option<Fog>,
    light: bool,
}

impl App for Quads {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let projection = Mat4::orthographic_rh(0.0, SIZE.0 as f32, 0.0, SIZE.1 as f32, 0.0, 100.0);
        frame.set_camera(projection, EYE);
        if let Some(fog) = self.fog {
            frame.set_fog(fog);
        }
        if self.light {
            // Dim enough that no lit pixel saturates: the fog mixes the unclamped colour.
            frame.set_ambient(Vec3::splat(0.1));
            frame.add_light(Light::directional(Vec3::new(0.3, -0.2, -1.0)).with_color(Vec3::splat(0.5)));
        }
        for (i, depth) in DEPTHS.iter().enumerate() {
            let at = Mat4::from_translation(Vec3::new(32.0 * i as f32, 0.0, -depth)) * Mat4::from_scale(Vec3::new(32.0, 32.0, 1.0));
            frame.draw_mesh(&self.quad, &self.material, at);
        }
        Ok(())
    }
}

/// A unit quad in z = 0 facing +z (the camera).
fn quad() -> MeshData {
    MeshData {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
        normals: Some(vec![Vec3::Z; 4]),
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Default::default()
    }
}

fn render(fog: Option<Fog>, lit: bool) -> lucerna::Result<lucerna::image::RgbaImage> {
    let settings = Settings { width: SIZE.0, height: SIZE.1, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let desc = MaterialDesc { diffuse: Vec4::ONE, lit, ..Default::default() };
        Ok(Quads { quad: gfx.create_mesh("quad", &quad())?, material: gfx.create_material("white", &desc)?, fog, light: lit })
    })?;
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation messages");
    Ok(report.image)
}

/// The world position of pixel `(x, y)`'s centre on its quad (rows count from the top).
fn world(x: u32, y: u32) -> Vec3 {
    let quad = (x / 32) as usize;
    Vec3::new(x as f32 + 0.5, (SIZE.1 - y) as f32 - 0.5, -DEPTHS[quad])
}

/// Every 3rd pixel of the image, with its world position.
fn samples() -> impl Iterator<Item = (u32, u32, Vec3)> {
    (0..SIZE.0).step_by(3).flat_map(|x| (1..SIZE.1).step_by(3).map(move |y| (x, y, world(x, y))))
}

fn assert_near(image: &lucerna::image::RgbaImage, x: u32, y: u32, expected_linear: Vec3, what: &str) {
    let want = linear_to_srgb(expected_linear) * 255.0;
    let got = image.get_pixel(x, y).0;
    for c in 0..3 {
        let diff = (i32::from(got[c]) - want[c].round() as i32).abs();
        assert!(diff <= TOLERANCE, "{what}: pixel ({x}, {y}) channel {c}: got {}, expected {:.1} (off by {diff})", got[c], want[c]);
    }
}

fn check_unlit(fog: Fog) {
    let image = render(Some(fog), false).unwrap_or_else(|e| panic!("{e}"));
    let fog_linear = linear_rgb(FOG_COLOR);
    let mut seen = (f32::MAX, f32::MIN);
    for (x, y, p) in samples() {
        let visibility = fog.visibility(p.distance(EYE));
        seen = (seen.0.min(visibility), seen.1.max(visibility));
        assert_near(&image, x, y, fog_linear.lerp(Vec3::ONE, visibility), &format!("{:?}", fog.falloff));
    }
    // The scene spans a real range of the fog, so a constant factor could not pass.
    assert!(seen.1 - seen.0 > 0.4, "{:?}: visibility only spans {seen:?}", fog.falloff);
}

#[test]
fn linear_fog_follows_its_formula_per_pixel() {
    check_unlit(Fog::linear(FOG_COLOR, 15.0, 55.0));
}

#[test]
fn exponential_fog_follows_its_formula_per_pixel() {
    check_unlit(Fog::exponential(FOG_COLOR, 0.03));
}

#[test]
fn exponential_squared_fog_follows_its_formula_per_pixel() {
    check_unlit(Fog::exponential_squared(FOG_COLOR, 0.025));
}

#[test]
fn lit_surfaces_are_fogged_after_lighting() {
    let clear = render(None, true).unwrap_or_else(|e| panic!("{e}"));
    let fog = Fog::exponential(FOG_COLOR, 0.03);
    let fogged = render(Some(fog), true).unwrap_or_else(|e| panic!("{e}"));
    let to_linear = |v: u8| lucerna::color::srgb_to_linear(f32::from(v) / 255.0);
    for (x, y, p) in samples() {
        let lit = clear.get_pixel(x, y).0;
        let lit = Vec3::new(to_linear(lit[0]), to_linear(lit[1]), to_linear(lit[2]));
        assert!(lit.x > 0.1 && lit.x < 0.9, "the unfogged surface is lit, not saturated ({lit}) at ({x}, {y})");
        let expected = linear_rgb(FOG_COLOR).lerp(lit, fog.visibility(p.distance(EYE)));
        assert_near(&fogged, x, y, expected, "lit + exponential fog");
    }
}

#[test]
fn without_fog_the_quads_stay_white() {
    let image = render(None, false).unwrap_or_else(|e| panic!("{e}"));
    for (x, y, _) in samples() {
        assert_eq!(image.get_pixel(x, y).0, [255, 255, 255, 255], "pixel ({x}, {y})");
    }
}

#[test]
fn a_fog_that_cannot_be_drawn_fails_the_frame_with_the_reason() {
    let error = render(Some(Fog::linear(FOG_COLOR, 40.0, 10.0)), false).expect_err("a fog ending before it starts is refused");
    let message = error.to_string();
    assert!(message.contains("fog") && message.contains("start < end (got start 40, end 10)"), "{message}");
}

/// Cubes receding into fog of the clear colour, lit by the sun: the reference image of fog.
struct Receding {
    cube: std::sync::Arc<lucerna::scene::Model>,
}

impl App for Receding {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        Camera::look_at(Vec3::new(0.0, 1.5, 3.0), Vec3::new(0.0, 0.0, -6.0)).apply(frame);
        frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.5)));
        frame.set_fog(Fog::exponential_squared(Vec3::new(0.7, 0.75, 0.8), 0.06));
        for k in 0..6 {
            let at = Vec3::new(if k % 2 == 0 { -1.0 } else { 1.0 }, 0.0, -2.5 * k as f32);
            self.cube.draw(frame, Mat4::from_translation(at) * Mat4::from_rotation_y(0.5 * k as f32));
        }
        Ok(())
    }
}

#[test]
fn cubes_receding_into_fog_match_their_reference() {
    let settings = Settings { width: 160, height: 120, clear_color: [0.7, 0.75, 0.8, 1.0], ..Default::default() };
    lucerna::testing::assert_scene(
        "fog_receding_cubes",
        &settings,
        |gfx| {
            let stone = MaterialDesc { diffuse: Vec4::new(0.8, 0.5, 0.3, 1.0), ..Default::default() };
            Ok(Receding { cube: lucerna::scene::Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &stone)? })
        },
        lucerna::testing::Tolerance::default(),
    );
}
