//! Materials on lavapipe: cut-out discards, blending mixes back to front, emissive colour
//! shows with no light at all, emissive maps colour it, occlusion maps dim ambient light only.

use std::sync::Arc;

use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};
use lucerna::prelude::*;
use lucerna::render::{AlphaMode, Material, MaterialDesc, Mesh, MeshData, TextureOptions, Wrap};
use lucerna::testing::render_scene;

fn quad() -> MeshData {
    MeshData {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
        uvs: Some(vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)]),
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Default::default()
    }
}

struct Layers {
    mesh: Mesh,
    layers: Vec<(Material, f32)>, // material, z
}

impl App for Layers {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let eye = Vec3::new(0.0, 0.0, 5.0);
        frame.set_camera(Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0) * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y), eye);
        // Submitted in the given order; the renderer must sort blended ones back to front itself.
        for (material, z) in &self.layers {
            frame.draw_mesh(&self.mesh, material, Mat4::from_translation(Vec3::new(0.0, 0.0, *z)));
        }
        Ok(())
    }
}

fn settings() -> Settings {
    Settings { width: 32, height: 32, clear_color: [0.0, 0.0, 1.0, 1.0], ..Default::default() }
}

#[test]
fn emissive_colour_shows_without_any_light_and_adds_to_lit_colour() {
    let render = |emissive: Vec3, lit: bool| {
        let report = render_scene(&settings(), |gfx| {
            let desc = MaterialDesc { diffuse: Vec4::new(0.2, 0.2, 0.2, 1.0), emissive, lit, ..Default::default() };
            Ok(Layers { mesh: gfx.create_mesh("quad", &quad())?, layers: vec![(gfx.create_material("glow", &desc)?, 0.0)] })
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(report.validation.errors + report.validation.warnings, 0);
        report.image.get_pixel(16, 16).0
    };
    // Lit, no lights, ambient 0.1 × 0.2 grey: nearly black; the emitted colour comes on top.
    let dark = render(Vec3::ZERO, true);
    let glow = render(Vec3::new(1.0, 0.5, 0.0), true);
    assert!(dark[0] < 40 && dark[0] == dark[2], "{dark:?}");
    let expected = |srgb: f32, ambient: u8| {
        let linear = lucerna::color::srgb_to_linear(srgb) + lucerna::color::srgb_to_linear(ambient as f32 / 255.0);
        (lucerna::color::linear_to_srgb(Vec3::splat(linear)).x * 255.0).round().min(255.0) as i32
    };
    for (c, srgb) in [(0, 1.0), (1, 0.5), (2, 0.0)] {
        assert!((glow[c] as i32 - expected(srgb, dark[c])).abs() <= 2, "channel {c}: {glow:?} over {dark:?}");
    }
    // Unlit: the material's own colour (sRGB 0.2, i.e. 51) plus the glow.
    let unlit = render(Vec3::new(1.0, 0.5, 0.0), false);
    for (c, srgb) in [(0, 1.0), (1, 0.5), (2, 0.0)] {
        assert!((unlit[c] as i32 - expected(srgb, 51)).abs() <= 2, "unlit channel {c}: {unlit:?}");
    }
}

/// The quad under an ambient light and optionally a light straight at it, one material.
struct Lit {
    mesh: Mesh,
    material: Material,
    ambient: Vec3,
    light: bool,
}

impl App for Lit {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let eye = Vec3::new(0.0, 0.0, 5.0);
        frame.set_camera(Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0) * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y), eye);
        frame.set_ambient(self.ambient);
        if self.light {
            frame.add_light(Light::Directional { direction: Vec3::NEG_Z, color: Vec3::ONE, intensity: 0.5 });
        }
        frame.draw_mesh(&self.mesh, &self.material, Mat4::IDENTITY);
        Ok(())
    }
}

/// Renders the quad (normals +Z) with `desc` whose map is a 2×1 texture of `left` and `right`
/// texels (nearest filtering); returns the pixels over the left and the right half.
fn two_texels(
    left: [u8; 4],
    right: [u8; 4],
    srgb: bool,
    ambient: Vec3,
    light: bool,
    desc: impl Fn(Arc<lucerna::render::Texture>) -> MaterialDesc,
) -> ([u8; 4], [u8; 4]) {
    let report = render_scene(&settings(), |gfx| {
        let options = TextureOptions { srgb, mipmaps: false, linear: false, wrap: Wrap::Clamp, anisotropy: 1 };
        let texels = [left, right].concat();
        let map = Arc::new(gfx.create_texture_rgba("two texels", 2, 1, &texels, options)?);
        let mut data = quad();
        data.normals = Some(vec![Vec3::Z; 4]);
        Ok(Lit { mesh: gfx.create_mesh("quad", &data)?, material: gfx.create_material("mapped", &desc(map))?, ambient, light })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    (report.image.get_pixel(6, 16).0, report.image.get_pixel(26, 16).0)
}

fn srgb_byte(linear: f32) -> i32 {
    (lucerna::color::linear_to_srgb(Vec3::splat(linear)).x * 255.0).round() as i32
}

#[test]
fn an_emissive_map_colours_the_emitted_light() {
    // Black diffuse, no light: what shows is emissive colour × map (both sRGB).
    let (left, right) = two_texels([255, 0, 0, 255], [0, 128, 255, 255], true, Vec3::ZERO, false, |map| MaterialDesc {
        diffuse: Vec4::new(0.0, 0.0, 0.0, 1.0),
        emissive: Vec3::new(1.0, 1.0, 0.5),
        emissive_map: Some(map),
        ..Default::default()
    });
    let expected_right = [0, srgb_byte(lucerna::color::srgb_to_linear(128.0 / 255.0)), srgb_byte(lucerna::color::srgb_to_linear(0.5))];
    for c in 0..3 {
        assert!((i32::from(left[c]) - [255, 0, 0][c]).abs() <= 1, "left {left:?}");
        assert!((i32::from(right[c]) - expected_right[c]).abs() <= 1, "right {right:?}, expected {expected_right:?}");
    }
}

#[test]
fn an_occlusion_map_dims_ambient_light_only() {
    // White diffuse under a 0.6 sRGB ambient; the map's red is 255 on the left, 64 on the right.
    let ambient = Vec3::splat(0.6);
    let desc = |map| MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::ZERO, occlusion_map: Some(map), ..Default::default() };
    let (open, creased) = two_texels([255, 0, 0, 255], [64, 255, 255, 255], false, ambient, false, desc);
    let a = lucerna::color::srgb_to_linear(0.6);
    assert!((i32::from(open[0]) - srgb_byte(a)).abs() <= 1, "unoccluded: the ambient as it is ({open:?})");
    assert!((i32::from(creased[0]) - srgb_byte(a * 64.0 / 255.0)).abs() <= 1, "occluded by 64/255 ({creased:?})");
    // A light straight on adds its full 0.5 to both: occlusion leaves direct light alone.
    let (open, creased) = two_texels([255, 0, 0, 255], [64, 255, 255, 255], false, ambient, true, desc);
    assert!((i32::from(open[0]) - srgb_byte(a + 0.5)).abs() <= 1, "{open:?}");
    assert!((i32::from(creased[0]) - srgb_byte(a * 64.0 / 255.0 + 0.5)).abs() <= 1, "{creased:?}");
}

#[test]
fn cut_out_discards_transparent_texels() {
    let report = render_scene(&settings(), |gfx| {
        // Left texel opaque red, right texel fully transparent; nearest filtering, no mips.
        let texture = gfx.create_texture_rgba(
            "half",
            2,
            1,
            &[255, 0, 0, 255, 0, 255, 0, 0],
            TextureOptions { mipmaps: false, linear: false, wrap: Wrap::Clamp, srgb: true, anisotropy: 1 },
        )?;
        let material = gfx.create_material(
            "cutout",
            &MaterialDesc {
                diffuse: Vec4::ONE,
                diffuse_map: Some(Arc::new(texture)),
                alpha: AlphaMode::Mask(0.5),
                lit: false,
                ..Default::default()
            },
        )?;
        Ok(Layers { mesh: gfx.create_mesh("quad", &quad())?, layers: vec![(material, 0.0)] })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    assert_eq!(report.image.get_pixel(8, 16).0, [255, 0, 0, 255], "opaque texel kept");
    assert_eq!(report.image.get_pixel(24, 16).0, [0, 0, 255, 255], "transparent texel discarded: the clear colour shows");
}

#[test]
fn blended_layers_are_sorted_back_to_front() {
    let report = render_scene(&settings(), |gfx| {
        let red = gfx.create_material(
            "red",
            &MaterialDesc { diffuse: Vec4::new(1.0, 0.0, 0.0, 0.5), alpha: AlphaMode::Blend, lit: false, ..Default::default() },
        )?;
        let green = gfx.create_material(
            "green",
            &MaterialDesc { diffuse: Vec4::new(0.0, 1.0, 0.0, 0.5), alpha: AlphaMode::Blend, lit: false, ..Default::default() },
        )?;
        // Green is nearer (z = 1) but submitted first.
        Ok(Layers { mesh: gfx.create_mesh("quad", &quad())?, layers: vec![(green, 1.0), (red, 0.0)] })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let px = report.image.get_pixel(16, 16).0;
    // Linear: blue·0.5 → red over it → green over that: g = 0.5, r = 0.25, b = 0.25, encoded sRGB.
    let encode = |l: f32| (255.0 * if l <= 0.003_130_8 { l * 12.92 } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 }).round() as i32;
    let expected = [encode(0.25), encode(0.5), encode(0.25)];
    for c in 0..3 {
        assert!((i32::from(px[c]) - expected[c]).abs() <= 2, "pixel {px:?}, expected {expected:?} (green must end on top)");
    }
}

#[test]
fn textures_get_a_full_mip_chain_unless_asked_not_to() {
    let report = render_scene(&settings(), |gfx| {
        let pixels = vec![200u8; 300 * 17 * 4];
        let mipped = gfx.create_texture_rgba("mipped", 300, 17, &pixels, TextureOptions::default())?;
        let flat = gfx.create_texture_rgba("flat", 300, 17, &pixels, TextureOptions { mipmaps: false, ..Default::default() })?;
        assert_eq!((mipped.mip_levels(), flat.mip_levels()), (9, 1));
        assert_eq!(mipped.size(), (300, 17));
        let short =
            gfx.create_texture_rgba("short", 4, 4, &[0; 12], TextureOptions::default()).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(short.contains("short") && short.contains("4x4"), "{short}");
        Ok(Layers { mesh: gfx.create_mesh("quad", &quad())?, layers: Vec::new() })
    });
    assert!(report.is_ok_and(|r| r.validation.errors == 0));
}

#[test]
fn tinted_copies_of_one_model_show_their_own_colours() {
    // Four unlit white quads of one mesh and one material, each tinted (sRGB): one instanced
    // draw (grouping ignores tints), four colours.
    struct Tinted(std::sync::Arc<lucerna::scene::Model>);
    impl App for Tinted {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            frame.set_camera(Mat4::orthographic_rh(-2.0, 2.0, -2.0, 2.0, -1.0, 1.0), Vec3::Z);
            let tints = [
                Vec4::new(1.0, 0.0, 0.0, 1.0),
                Vec4::new(0.0, 1.0, 0.0, 1.0),
                Vec4::new(0.0, 0.0, 1.0, 1.0),
                Vec4::new(0.5, 0.5, 0.5, 1.0),
            ];
            for (i, tint) in tints.into_iter().enumerate() {
                let at = Vec3::new(if i % 2 == 0 { -1.0 } else { 1.0 }, if i < 2 { 1.0 } else { -1.0 }, 0.0);
                self.0.draw_tinted(frame, Mat4::from_translation(at), tint);
            }
            Ok(())
        }
    }
    let report = render_scene(&settings(), |gfx| {
        let model = lucerna::scene::Model::from_mesh(gfx, "quad", &quad(), &MaterialDesc::colored())?;
        Ok(Tinted(model))
    });
    let image = report.unwrap_or_else(|e| panic!("{e}")).image;
    let px = |x, y| image.get_pixel(x, y).0;
    assert_eq!(px(8, 8), [255, 0, 0, 255], "top left red");
    assert_eq!(px(24, 8), [0, 255, 0, 255], "top right green");
    assert_eq!(px(8, 24), [0, 0, 255, 255], "bottom left blue");
    let grey = px(24, 24);
    assert!((127..=128).contains(&grey[0]) && grey[0] == grey[1] && grey[1] == grey[2], "an sRGB 0.5 tint stays 0.5: {grey:?}");
}

/// A floor of one-texel stripes across the view, seen at a grazing angle (unlit), its texture
/// sampled with `anisotropy`.
struct StripedFloor {
    mesh: Mesh,
    material: Material,
}

impl App for StripedFloor {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let eye = Vec3::new(0.0, 0.25, 1.2);
        let view = Mat4::look_at_rh(eye, Vec3::new(0.0, 0.0, -4.0), Vec3::Y);
        frame.set_camera(Mat4::perspective_rh(0.9, 1.0, 0.05, 50.0) * view, eye);
        // The quad lies in z = 0: turned flat, 10 units deep, the texture repeating 8 times.
        let floor = Mat4::from_translation(Vec3::new(0.0, 0.0, -4.0))
            * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2)
            * Mat4::from_scale(Vec3::new(2.0, 5.0, 1.0));
        frame.draw_mesh(&self.mesh, &self.material, floor);
        Ok(())
    }
}

/// The mean absolute difference between neighbouring rows' luma in the image's rows `rows`:
/// how much of the stripes survives filtering.
fn row_contrast(image: &image::RgbaImage, rows: std::ops::Range<u32>) -> f64 {
    let luma = |x: u32, y: u32| image.get_pixel(x, y).0[..3].iter().map(|&c| f64::from(c)).sum::<f64>() / 3.0;
    let (w, mut sum, mut n) = (image.width(), 0.0, 0u32);
    for y in rows {
        for x in w / 4..w * 3 / 4 {
            sum += (luma(x, y) - luma(x, y + 1)).abs();
            n += 1;
        }
    }
    sum / f64::from(n.max(1))
}

#[test]
fn anisotropy_keeps_stripes_at_a_grazing_angle_and_is_off_by_default() {
    assert_eq!(TextureOptions::default().anisotropy, 1);
    let render = |anisotropy: u8| {
        render_scene(&Settings { width: 64, height: 64, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() }, |gfx| {
            // 4 texels wide, 64 high: bands of 4 white and 4 black rows, repeating along the floor's depth.
            let pixels: Vec<u8> = (0..64).flat_map(|row| [if row % 8 < 4 { 255u8 } else { 0 }; 16]).collect();
            let options = TextureOptions { anisotropy, ..Default::default() };
            let stripes = Arc::new(gfx.create_texture_rgba("stripes", 4, 64, &pixels, options)?);
            let material = gfx.create_material("floor", &MaterialDesc { diffuse_map: Some(stripes), lit: false, ..Default::default() })?;
            let mut floor = quad();
            floor.uvs = Some(vec![Vec2::new(0.0, 8.0), Vec2::new(1.0, 8.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)]);
            Ok(StripedFloor { mesh: gfx.create_mesh("floor", &floor)?, material })
        })
    };
    let (off, on) = (render(1), render(16));
    let (off, on) = match (off, on) {
        (Ok(off), Ok(on)) => (off, on),
        (off, on) => panic!("rendering failed: {:?} {:?}", off.err(), on.err()),
    };
    assert_eq!(off.validation.errors + off.validation.warnings + on.validation.errors + on.validation.warnings, 0);
    // Far down the floor (just below the horizon) trilinear filtering has averaged the stripes
    // to grey; 16 samples along the footprint's long axis still resolve some of them.
    // (On lavapipe: 0.0 against 1.2, on both backends; nearer rows resolve the stripes either way.)
    let band = 31..39;
    let (plain, sharp) = (row_contrast(&off.image, band.clone()), row_contrast(&on.image, band));
    assert!(sharp > plain * 2.0 + 0.5, "anisotropy 16 gives row contrast {sharp:.2}, 1 gives {plain:.2}");

    for bad in [0u8, 17] {
        let message = render_scene(&settings(), |gfx| {
            gfx.create_texture_rgba("grazing", 1, 1, &[255; 4], TextureOptions { anisotropy: bad, ..Default::default() })?;
            Ok(Layers { mesh: gfx.create_mesh("quad", &quad())?, layers: Vec::new() })
        })
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
        assert!(message.contains("grazing") && message.contains(&format!("anisotropy {bad}")), "{message}");
    }
}

#[test]
fn a_texture_larger_than_its_staging_buffer_goes_up_whole() {
    // 16384 × 2048 RGBA8 (128 MiB), which Vulkan uploads in chunks of rows through a 64 MiB
    // staging buffer: the first half of the rows red, the second (the last chunk) green. The
    // quad's top shows row 0, its bottom the last row; the mip chain is built from both.
    let (w, h) = (16384u32, 2048u32);
    let mut texels = vec![0u8; w as usize * h as usize * 4];
    for (row, line) in texels.chunks_exact_mut(w as usize * 4).enumerate() {
        let colour: [u8; 4] = if row < h as usize / 2 { [255, 0, 0, 255] } else { [0, 255, 0, 255] };
        line.chunks_exact_mut(4).for_each(|px| px.copy_from_slice(&colour));
    }
    let report = render_scene(&settings(), |gfx| {
        let options = TextureOptions { srgb: true, mipmaps: true, linear: true, wrap: Wrap::Clamp, anisotropy: 1 };
        let map = Arc::new(gfx.create_texture_rgba("tall", w, h, &texels, options)?);
        assert_eq!(map.mip_levels(), 15);
        let desc = MaterialDesc { diffuse: Vec4::ONE, diffuse_map: Some(map), lit: false, ..Default::default() };
        Ok(Lit {
            mesh: gfx.create_mesh("quad", &quad())?,
            material: gfx.create_material("tall", &desc)?,
            ambient: Vec3::ZERO,
            light: false,
        })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let (top, bottom) = (report.image.get_pixel(16, 4).0, report.image.get_pixel(16, 28).0);
    assert!(top[0] > 250 && top[1] < 5, "the first chunk's rows at the top: {top:?}");
    assert!(bottom[1] > 250 && bottom[0] < 5, "the last chunk's rows at the bottom: {bottom:?}");
}
