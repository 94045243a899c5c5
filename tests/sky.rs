//! The gradient sky against its formula: each pixel's view direction, computed on the CPU
//! from the camera, gives the colour `Sky::color_towards` says; geometry stays in front of it
//! (covered pixels are exactly what they are without a sky); a reference picture of a cube
//! under the sky (the same on Vulkan and GL); bad colours fail the frame by name.

use lucerna::color::linear_to_srgb;
use lucerna::glam::{Mat4, Vec3, Vec4};
use lucerna::image::RgbaImage;
use lucerna::prelude::*;
use lucerna::testing::{Tolerance, assert_scene, render_scene};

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
}

impl App for Scene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        camera().apply(frame);
        if let Some(sky) = self.sky {
            frame.set_sky(sky);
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
    move |gfx| {
        let cube = match cube {
            true => {
                let material =
                    gfx.create_material("orange", &MaterialDesc { diffuse: Vec4::new(0.9, 0.5, 0.2, 1.0), ..Default::default() })?;
                Some((gfx.create_mesh("cube", &MeshData::cube(1.0))?, material))
            }
            false => None,
        };
        Ok(Scene { cube, sky })
    }
}

fn render(cube: bool, sky: Option<Sky>) -> RgbaImage {
    let report = render_scene(&settings(), init(cube, sky)).expect("the scene renders");
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation messages");
    report.image
}

/// The world direction through pixel `(x, y)`'s centre (rows from the top).
fn direction(x: u32, y: u32) -> Vec3 {
    let inverse = camera().view_projection(SIZE.0 as f32 / SIZE.1 as f32).inverse();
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
        let expected = linear_to_srgb(sky().color_towards(d)) * 255.0;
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
