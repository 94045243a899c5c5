//! Normal maps: a flat map renders bit for bit as no map; a map of one tilted normal lights a
//! quad exactly as the tilted normal does on the CPU (tangent along +u, bitangent toward the
//! image's top, mirrored and transformed quads included); the learn-wgpu cube (its own normal
//! map, from its MTL's map_Bump) at grazing light against its reference picture; and a
//! normal-mapped material on a mesh without tangents fails the frame, naming both.
//!
//! Tolerance for the CPU comparison: ±2 of 255 after sRGB encoding (the GPU's own rounding).

use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};
use lucerna::prelude::*;
use lucerna::procedural::uv_sphere;
use lucerna::render::light::linear_rgb;
use lucerna::render::{Material, Mesh, MeshData, Texture, TextureOptions};
use lucerna::testing::{Tolerance, assert_scene, render_scene};
use std::sync::Arc;

const SIZE: u32 = 48;
const EYE: Vec3 = Vec3::new(0.0, 0.0, 5.0);

/// Draws `draws` under an orthographic camera looking down −Z, lit by `lights`, no ambient.
struct Scene {
    draws: Vec<(Mesh, Material, Mat4)>,
    lights: Vec<Light>,
    ambient: Vec3,
}

impl App for Scene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let projection = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        frame.set_camera(projection * Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y), EYE);
        frame.set_ambient(self.ambient);
        for light in &self.lights {
            frame.add_light(*light);
        }
        for (mesh, material, transform) in &self.draws {
            frame.draw_mesh(mesh, material, *transform);
        }
        Ok(())
    }
}

fn settings() -> Settings {
    Settings { width: SIZE, height: SIZE, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() }
}

/// A 4×4 data texture of one colour.
fn flat_texture(gfx: &Gfx, name: &str, texel: [u8; 3]) -> lucerna::Result<Arc<Texture>> {
    let rgba: Vec<u8> = (0..16).flat_map(|_| [texel[0], texel[1], texel[2], 255]).collect();
    Ok(Arc::new(gfx.create_texture_rgba(name, 4, 4, &rgba, TextureOptions { srgb: false, ..Default::default() })?))
}

fn render(name: &str, init: impl FnOnce(&mut Gfx) -> lucerna::Result<Scene>) -> lucerna::image::RgbaImage {
    let report = render_scene(&settings(), init).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "{name}: validation");
    report.image
}

#[test]
fn a_flat_normal_map_renders_bit_for_bit_as_no_map() {
    // A sphere (poles, a seam) and a cube, turned and unevenly scaled, under all three kinds of
    // light with highlights: everything the tangent frame touches.
    let lights = vec![
        Light::directional(Vec3::new(-0.4, -0.6, -1.0)),
        Light::point(Vec3::new(0.8, 0.6, 1.5)),
        Light::spot(Vec3::new(-0.5, 0.5, 2.0), Vec3::new(0.2, -0.3, -1.0)),
    ];
    let transforms = [
        Mat4::from_translation(Vec3::new(-0.45, 0.1, 0.0)) * Mat4::from_rotation_y(0.7) * Mat4::from_scale(Vec3::new(0.45, 0.5, 0.4)),
        Mat4::from_translation(Vec3::new(0.5, -0.2, 0.0))
            * Mat4::from_rotation_x(0.5)
            * Mat4::from_rotation_z(0.3)
            * Mat4::from_scale(Vec3::splat(0.6)),
    ];
    let scene = |flat_map: bool| {
        let lights = lights.clone();
        move |gfx: &mut Gfx| -> lucerna::Result<Scene> {
            let normal_map = if flat_map { Some(flat_texture(gfx, "flat", [128, 128, 255])?) } else { None };
            let desc = MaterialDesc { specular: Vec3::splat(0.6), shininess: 24.0, normal_map, ..Default::default() };
            let material = || gfx.create_material("m", &desc);
            let mut draws = Vec::new();
            for (data, transform) in [uv_sphere(24, 16, 1.0), MeshData::cube(1.0)].into_iter().zip(transforms) {
                let mut data = data;
                if flat_map {
                    data.compute_tangents()?;
                }
                draws.push((gfx.create_mesh("shape", &data)?, material()?, transform));
            }
            Ok(Scene { draws, lights, ambient: Vec3::splat(0.1) })
        }
    };
    let plain = render("no map", scene(false));
    let flat = render("flat map", scene(true));
    let lit = plain.pixels().filter(|p| p.0[0] > 40).count();
    assert!(lit > 300, "the shapes are lit ({lit} pixels)");
    let differing = plain.pixels().zip(flat.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "pixels differing between no map and a flat map");
}

/// The shader's decoding of a texel byte, written out: 128 is zero, 255 is one.
fn decode(b: u8) -> f32 {
    (f32::from(b) - 128.0) / 127.0
}

/// The normal a constant map texel gives a surface with frame (t, b, n), the shader's way:
/// slopes x/z, y/z over the normal.
fn mapped(texel: [u8; 3], t: Vec3, b: Vec3, n: Vec3) -> Vec3 {
    let z = decode(texel[2]).max(1.0 / 127.0);
    (n + t * (decode(texel[0]) / z) + b * (decode(texel[1]) / z)).normalize()
}

fn encode(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    255.0 * if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// A unit quad facing +Z with the given uvs at (−1,−1), (1,−1), (1,1), (−1,1).
fn quad(uvs: [Vec2; 4]) -> MeshData {
    MeshData {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(uvs.to_vec()),
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Default::default()
    }
}

const UPRIGHT: [Vec2; 4] = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
const MIRRORED: [Vec2; 4] = [Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)];

/// Renders the quad (uvs, model transform) with a map of one `texel`, under a white light from
/// `toward` (the direction to the light); checks every fourth pixel against the CPU's diffuse
/// term for the normal `expected_normal` (world space).
fn check_tilt(name: &str, texel: [u8; 3], uvs: [Vec2; 4], transform: Mat4, expected_normal: Vec3) {
    let toward = Vec3::new(0.6, 0.5, 0.62).normalize();
    let image = render(name, |gfx| {
        let desc = MaterialDesc {
            diffuse: Vec4::ONE,
            specular: Vec3::ZERO,
            normal_map: Some(flat_texture(gfx, name, texel)?),
            ..Default::default()
        };
        let mut data = quad(uvs);
        data.compute_tangents()?;
        let mesh = gfx.create_mesh(name, &data)?;
        let material = gfx.create_material(name, &desc)?;
        Ok(Scene { draws: vec![(mesh, material, transform)], lights: vec![Light::directional(-toward)], ambient: Vec3::ZERO })
    });
    let expected = encode(expected_normal.dot(toward).max(0.0) * linear_rgb(Vec3::ONE).x);
    let mut checked = 0;
    for y in (4..SIZE - 4).step_by(4) {
        for x in (4..SIZE - 4).step_by(4) {
            let got = f32::from(image.get_pixel(x, y).0[0]);
            assert!((got - expected).abs() <= 2.0, "{name}: pixel ({x},{y}) is {got}, the CPU says {expected:.1}");
            checked += 1;
        }
    }
    assert!(checked > 50);
}

/// A texel tilting the normal by `degrees` toward +u (`red`) or toward the image's top.
fn tilted(degrees: f32, red: bool) -> [u8; 3] {
    let (s, c) = degrees.to_radians().sin_cos();
    let (s, c) = ((128.0 + 127.0 * s).round() as u8, (128.0 + 127.0 * c).round() as u8);
    if red { [s, 128, c] } else { [128, s, c] }
}

#[test]
fn a_map_tilting_toward_u_tilts_the_normal_along_the_tangent() {
    let texel = tilted(35.0, true);
    check_tilt("toward +u", texel, UPRIGHT, Mat4::IDENTITY, mapped(texel, Vec3::X, Vec3::Y, Vec3::Z));
    // Away from the light: darker than flat, so the sign of the tangent is what is tested.
    let away = tilted(-35.0, true);
    check_tilt("toward −u", away, UPRIGHT, Mat4::IDENTITY, mapped(away, Vec3::X, Vec3::Y, Vec3::Z));
}

#[test]
fn green_is_toward_the_top_of_the_image() {
    let texel = tilted(35.0, false);
    check_tilt("toward the top", texel, UPRIGHT, Mat4::IDENTITY, mapped(texel, Vec3::X, Vec3::Y, Vec3::Z));
}

#[test]
fn mirrored_texture_coordinates_mirror_the_tangent() {
    // u runs −X: a tilt toward +u leans toward −X, while green still leans toward +Y.
    let red = tilted(35.0, true);
    check_tilt("mirrored, red", red, MIRRORED, Mat4::IDENTITY, mapped(red, Vec3::NEG_X, Vec3::Y, Vec3::Z));
    let green = tilted(35.0, false);
    check_tilt("mirrored, green", green, MIRRORED, Mat4::IDENTITY, mapped(green, Vec3::NEG_X, Vec3::Y, Vec3::Z));
}

#[test]
fn the_tangent_frame_turns_with_the_model() {
    // A quarter turn about Z, scaled unevenly (the normal and the tangent then have different
    // lengths, which must not leak into the tilt): +u now runs +Y, the image's top −X.
    let transform = Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2) * Mat4::from_scale(Vec3::new(0.9, 0.95, 0.5));
    let red = tilted(35.0, true);
    check_tilt("turned, red", red, UPRIGHT, transform, mapped(red, Vec3::Y, Vec3::NEG_X, Vec3::Z));
    let green = tilted(35.0, false);
    check_tilt("turned, green", green, UPRIGHT, transform, mapped(green, Vec3::Y, Vec3::NEG_X, Vec3::Z));
}

/// The learn-wgpu cube: a bevelled cube whose normal map (from its MTL's map_Bump) draws
/// bricks, lit at a grazing angle so the relief shows.
struct Cube {
    model: Model,
}

impl App for Cube {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        Camera::look_at(Vec3::new(2.2, 1.8, 3.4), Vec3::ZERO).apply(frame);
        frame.set_ambient(Vec3::splat(0.05));
        // Nearly along the front face (+Z) and the top: light skims them.
        frame.add_light(Light::directional(Vec3::new(-1.0, -0.25, -0.12)));
        self.model.draw(frame, Mat4::from_rotation_y(-0.3));
        Ok(())
    }
}

/// The cube as its files say, or with its normal map dropped.
fn cube(normal_mapped: bool) -> impl FnOnce(&mut Gfx) -> lucerna::Result<Cube> {
    move |gfx| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/obj/learn-wgpu-cube/cube.obj");
        let mut data = lucerna::asset::load_obj(path, &Default::default())?;
        assert!(data.materials.iter().all(|m| m.normal_map.as_ref().is_some_and(|p| p.ends_with("cube-normal.png"))), "map_Bump read");
        if !normal_mapped {
            data.materials.iter_mut().for_each(|m| m.normal_map = None);
        }
        Ok(Cube { model: Model::from_data(gfx, "cube", &data, &Default::default())? })
    }
}

#[test]
fn the_learn_wgpu_cube_at_grazing_light_matches_its_reference() {
    let settings = Settings { width: 160, height: 120, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let mapped = assert_scene("normal_mapped_cube", &settings, cube(true), Tolerance::default());
    // The relief shows: against the same cube without its map, the cube's pixels change a lot.
    let plain = render_scene(&settings, cube(false)).unwrap_or_else(|e| panic!("{e}")).image;
    let (mut sum, mut count) = (0.0, 0);
    for (a, b) in mapped.pixels().zip(plain.pixels()).filter(|(a, b)| a.0[1] > 0 || b.0[1] > 0) {
        sum += (f32::from(a.0[1]) - f32::from(b.0[1])).abs();
        count += 1;
    }
    let mean = sum / count.max(1) as f32;
    println!("normal map: mean change {mean:.1}/255 over {count} cube pixels");
    assert!(count > 3000 && mean > 8.0, "the normal map's relief shows (mean change {mean:.1} over {count} pixels)");
}

#[test]
fn a_normal_mapped_material_on_a_mesh_without_tangents_fails_by_name() {
    struct Bad(Mesh, Material);
    impl App for Bad {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            frame.add_light(Light::directional(Vec3::NEG_Z));
            frame.draw_mesh(&self.0, &self.1, Mat4::IDENTITY);
            Ok(())
        }
    }
    let result = render_scene(&settings(), |gfx| {
        let desc = MaterialDesc { normal_map: Some(flat_texture(gfx, "n", [128, 128, 255])?), ..Default::default() };
        Ok(Bad(gfx.create_mesh("bare quad", &quad(UPRIGHT))?, gfx.create_material("bricks", &desc)?))
    });
    let message = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("bare quad") && message.contains("bricks") && message.contains("compute_tangents"), "{message}");
    // A mesh that cannot have tangents (no uvs) fails where they would be made, by name.
    let result = render_scene(&settings(), |gfx| {
        let desc = MaterialDesc { normal_map: Some(flat_texture(gfx, "n", [128, 128, 255])?), ..Default::default() };
        let mut data = quad(UPRIGHT);
        data.uvs = None;
        Model::from_mesh(gfx, "untextured quad", &data, &desc).map(|_| Scene { draws: Vec::new(), lights: Vec::new(), ambient: Vec3::ZERO })
    });
    let message = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("untextured quad") && message.contains("no texture coordinates"), "{message}");
}
