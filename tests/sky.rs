//! The gradient sky against its formula: each pixel's view direction, computed on the CPU
//! from the camera, gives the colour `Sky::color_towards` says; geometry stays in front of it
//! (covered pixels are exactly what they are without a sky); a reference picture of a cube
//! under the sky (the same on Vulkan and GL); bad colours fail the frame by name.
//!
//! Cube-map skies: six faces whose texels encode their own face and coordinates show, at each
//! pixel, the face and texel `cube_map::face_at` says for its direction (so faces are where
//! the docs say, unmirrored); a panorama encoding its own longitude and latitude shows, at
//! each pixel, the panorama coordinates of its direction; a reference picture; bad faces and
//! panoramas fail by name.

use lucerna::color::linear_to_srgb;
use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};
use lucerna::image::RgbaImage;
use lucerna::prelude::*;
use lucerna::render::cube_map::{equirectangular_at, face_at};
use lucerna::testing::{Tolerance, assert_scene, render_scene};
use std::sync::Arc;

const SIZE: (u32, u32) = (96, 64);
/// Per channel, of 255: the GPU's sRGB encoding and interpolation against the CPU's.
const TOLERANCE: i32 = 2;

fn camera() -> Camera {
    // Looking a little up, so the frame holds the horizon, the sky above and the ground below.
    Camera::look_at(Vec3::new(0.0, 1.0, 4.0), Vec3::new(0.0, 1.6, 0.0))
}

fn sky() -> Sky {
    Sky::gradient(Vec3::new(0.1, 0.3, 0.85), Vec3::new(0.95, 0.9, 0.8), Vec3::new(0.3, 0.2, 0.1))
}

struct Scene {
    cube: Option<(Mesh, Material)>,
    sky: Option<Sky>,
    /// Looking into a corner of the cube map instead (three faces in view).
    corner: bool,
}

/// A camera looking into the corner of the front, right and top faces.
fn corner_camera() -> Camera {
    Camera::look_at(Vec3::ZERO, Vec3::new(1.0, 0.8, -1.0))
}

impl App for Scene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if self.corner { corner_camera() } else { camera() }.apply(frame);
        if let Some(sky) = &self.sky {
            frame.set_sky(sky.clone());
        }
        frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.5)));
        if let Some((mesh, material)) = &self.cube {
            frame.draw_mesh(mesh, material, Mat4::from_translation(Vec3::new(0.0, 1.2, 0.0)) * Mat4::from_rotation_y(0.6));
        }
        Ok(())
    }
}

fn settings() -> Settings {
    Settings { width: SIZE.0, height: SIZE.1, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() }
}

fn init(cube: bool, sky: Option<Sky>) -> impl FnOnce(&mut Gfx) -> lucerna::Result<Scene> {
    init_with(cube, move |_| Ok(sky))
}

/// [`init`] with a sky made on the device (a cube map).
fn init_with(cube: bool, make_sky: impl FnOnce(&Gfx) -> lucerna::Result<Option<Sky>>) -> impl FnOnce(&mut Gfx) -> lucerna::Result<Scene> {
    move |gfx| {
        let sky = make_sky(gfx)?;
        let cube = match cube {
            true => {
                let material =
                    gfx.create_material("orange", &MaterialDesc { diffuse: Vec4::new(0.9, 0.5, 0.2, 1.0), ..Default::default() })?;
                Some((gfx.create_mesh("cube", &MeshData::cube(1.0))?, material))
            }
            false => None,
        };
        Ok(Scene { cube, sky, corner: false })
    }
}

fn render(cube: bool, sky: Option<Sky>) -> RgbaImage {
    let report = render_scene(&settings(), init(cube, sky)).expect("the scene renders");
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation messages");
    report.image
}

/// The world direction through pixel `(x, y)`'s centre (rows from the top).
fn direction(x: u32, y: u32) -> Vec3 {
    direction_from(&camera(), x, y)
}

/// [`direction`] for another camera.
fn direction_from(camera: &Camera, x: u32, y: u32) -> Vec3 {
    let inverse = camera.view_projection(SIZE.0 as f32 / SIZE.1 as f32).inverse();
    let ndc = |z: f32| Vec3::new((x as f32 + 0.5) / SIZE.0 as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / SIZE.1 as f32 * 2.0, z);
    inverse.project_point3(ndc(1.0)) - inverse.project_point3(ndc(0.0))
}

#[test]
fn every_pixel_shows_the_gradient_towards_its_view_direction() {
    let image = render(false, Some(sky()));
    let (mut above, mut below) = (0, 0);
    for (x, y, p) in image.enumerate_pixels() {
        let d = direction(x, y);
        if d.y > 0.0 {
            above += 1
        } else {
            below += 1
        }
        let expected = linear_to_srgb(sky().color_towards(d).unwrap_or_default()) * 255.0;
        for c in 0..3 {
            let diff = (p.0[c] as i32 - expected[c].round() as i32).abs();
            assert!(diff <= TOLERANCE, "pixel ({x}, {y}) towards {d}: {:?}, expected {expected}", p.0);
        }
    }
    assert!(above > 500 && below > 500, "the frame holds sky ({above}) and ground ({below})");
}

#[test]
fn the_sky_stays_behind_geometry() {
    let (with_sky, without) = (render(true, Some(sky())), render(true, None));
    let mut covered = 0;
    for (x, y, p) in without.enumerate_pixels() {
        if p.0[..3] != [0, 0, 0] {
            covered += 1;
            assert_eq!(with_sky.get_pixel(x, y), p, "pixel ({x}, {y}) of the cube changed under the sky");
        } else {
            assert_ne!(with_sky.get_pixel(x, y).0[..3], [0, 0, 0], "pixel ({x}, {y}) of the background shows no sky");
        }
    }
    assert!(covered > 200, "the cube covers {covered} pixels");
}

#[test]
fn a_cube_under_the_gradient_sky_matches_its_reference() {
    assert_scene("sky_gradient", &settings(), init(true, Some(Sky::day())), Tolerance::default());
}

#[test]
fn a_sky_with_a_bad_colour_fails_the_frame_naming_it() {
    let bad = Sky::gradient(Vec3::ONE, Vec3::ONE, Vec3::new(-1.0, 0.0, 0.0));
    let error = render_scene(&settings(), init(false, Some(bad))).err().expect("the frame fails");
    assert!(error.to_string().contains("ground colour"), "{error}");
}

/// Six 16×16 faces: red grows with u (40 + 12 per texel), green with v, blue is the face
/// (20 + 40 × face).
fn coded_faces() -> [RgbaImage; 6] {
    std::array::from_fn(|face| {
        RgbaImage::from_fn(16, 16, |x, y| lucerna::image::Rgba([40 + 12 * x as u8, 40 + 12 * y as u8, 20 + 40 * face as u8, 255]))
    })
}

#[test]
fn every_pixel_shows_the_cube_map_texel_its_direction_selects() {
    let sky = |gfx: &Gfx| Ok(Some(Sky::cube_map(Arc::new(gfx.create_cube_map("coded", &coded_faces())?))));
    let corner = |gfx: &mut Gfx| init_with(false, sky)(gfx).map(|scene| Scene { corner: true, ..scene });
    let report = render_scene(&settings(), corner).expect("the scene renders");
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let (mut checked, mut faces) = (0, [0; 6]);
    for (x, y, p) in report.image.enumerate_pixels() {
        let (face, uv) = face_at(direction_from(&corner_camera(), x, y));
        let texel = uv * 16.0 - 0.5; // texel centres at whole numbers
        // Away from face edges (where seamless filtering blends faces) and the clamped border.
        if texel.min_element() < 0.5 || texel.max_element() > 14.5 {
            continue;
        }
        let expected = Vec3::new(40.0 + 12.0 * texel.x, 40.0 + 12.0 * texel.y, 20.0 + 40.0 * face as f32);
        for c in 0..3 {
            // sRGB texels filter in linear light: a byte ramp bends a little between texels.
            assert!(
                (f32::from(p.0[c]) - expected[c]).abs() <= 4.0,
                "pixel ({x}, {y}): {:?}, expected face {face} at texel {texel} = {expected}",
                p.0
            );
        }
        checked += 1;
        faces[face] += 1;
    }
    println!("checked {checked} pixels, by face {faces:?}");
    assert!(checked > 2000, "{checked} pixels checked");
    assert!(faces[0] > 200 && faces[2] > 200 && faces[4] > 200, "the view spans the right, top and front faces: {faces:?}");
}

/// A 128×64 panorama: red is the longitude (u × 255), green the latitude (v × 255).
fn coded_panorama() -> RgbaImage {
    RgbaImage::from_fn(128, 64, |x, y| {
        let (u, v) = ((x as f32 + 0.5) / 128.0, (y as f32 + 0.5) / 64.0);
        lucerna::image::Rgba([(u * 255.0).round() as u8, (v * 255.0).round() as u8, 128, 255])
    })
}

#[test]
fn every_pixel_shows_the_panorama_where_its_direction_points() {
    let sky = |gfx: &Gfx| Ok(Some(Sky::cube_map(Arc::new(gfx.cube_map_from_equirectangular("coded", &coded_panorama(), 64)?))));
    let report = render_scene(&settings(), init_with(false, sky)).expect("the scene renders");
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let mut worst = 0.0f32;
    for (x, y, p) in report.image.enumerate_pixels() {
        let uv: Vec2 = equirectangular_at(direction(x, y));
        let expected = [uv.x * 255.0, uv.y * 255.0];
        for c in 0..2 {
            let diff = (f32::from(p.0[c]) - expected[c]).abs();
            worst = worst.max(diff);
            assert!(diff <= 4.0, "pixel ({x}, {y}) towards {}: {:?}, expected {expected:?}", direction(x, y), p.0);
        }
    }
    println!("worst difference {worst:.2}/255");
}

/// A sunset panorama, drawn by code: a sky darkening upward, a sun low in the front-right,
/// dark ground below the horizon.
fn sunset() -> RgbaImage {
    RgbaImage::from_fn(256, 128, |x, y| {
        let (u, v) = ((x as f32 + 0.5) / 256.0, (y as f32 + 0.5) / 128.0);
        let height = 0.5 - v; // +0.5 straight up, −0.5 straight down
        let sun = (Vec2::new(u - 0.58, (v - 0.45) * 0.5).length() * 40.0).min(1.0);
        let sky = Vec3::new(0.95, 0.55, 0.3).lerp(Vec3::new(0.15, 0.2, 0.5), (height * 2.2).clamp(0.0, 1.0));
        let color = if height < 0.0 { Vec3::new(0.2, 0.15, 0.12) } else { sky.lerp(Vec3::ONE, 1.0 - sun) };
        lucerna::image::Rgba([(color.x * 255.0) as u8, (color.y * 255.0) as u8, (color.z * 255.0) as u8, 255])
    })
}

#[test]
fn a_cube_under_a_cube_map_sky_matches_its_reference() {
    let sky = |gfx: &Gfx| Ok(Some(Sky::cube_map(Arc::new(gfx.cube_map_from_equirectangular("sunset", &sunset(), 64)?))));
    assert_scene("sky_cube_map", &settings(), init_with(true, sky), Tolerance::default());
}

#[test]
fn bad_cube_map_faces_and_panoramas_fail_naming_them() {
    let result = render_scene(&settings(), |gfx| {
        let mut faces = coded_faces();
        faces[3] = RgbaImage::new(16, 8);
        gfx.create_cube_map("lopsided", &faces).map(|_| Scene { cube: None, sky: None, corner: false })
    });
    let e = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("lopsided") && e.contains("-Y (bottom)") && e.contains("16x8"), "{e}");
    let result = render_scene(&settings(), |gfx| {
        gfx.cube_map_from_equirectangular("square", &RgbaImage::new(64, 64), 16).map(|_| Scene { cube: None, sky: None, corner: false })
    });
    let e = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("square") && e.contains("twice as wide"), "{e}");
    let missing = std::path::Path::new("no/such/panorama.png");
    let result =
        render_scene(&settings(), |gfx| gfx.load_equirectangular(missing, 16).map(|_| Scene { cube: None, sky: None, corner: false }));
    let e = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("no/such/panorama.png"), "{e}");
}
