//! Text and the debug overlay on lavapipe: references (glyph pixels exact at integer scales),
//! odd strings, bad atlas grids, and debug mode's wireframe.

#[allow(dead_code)]
#[path = "../examples/text.rs"]
mod text;

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

use lucerna::glam::{Mat4, Vec3};
use lucerna::prelude::*;
use lucerna::render::{GridLayout, Light, MaterialDesc, TextStyle};
use lucerna::scene::{Camera, Model};
use lucerna::testing::{Tolerance, assert_scene, render_scene};

/// Every pixel within 1 of its reference, none beyond: a glyph pixel drawn, missed or moved
/// differs from the background by far more than 1. The 1 is colour rounding (blending and the
/// sRGB store), which llvmpipe computes differently on different CPUs: the references pass
/// exactly on the machines they were made on and within 1 on an AMD EPYC.
const GLYPHS_EXACT: Tolerance = Tolerance { channel: 1, max_bad_fraction: 0.0 };

#[test]
fn the_text_sample_matches_its_reference_exactly() {
    // Nearest sampling at whole-number scales: every glyph pixel is where it should be.
    assert_scene("text", &text::settings(), text::Text::new, GLYPHS_EXACT);
}

#[test]
fn the_overlay_over_a_scene_matches_its_reference() {
    let settings = Settings { width: 160, height: 120, overlay: Some(true), ..triangle::settings() };
    struct WithLine(triangle::Triangle);
    impl App for WithLine {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            self.0.render(frame)?;
            frame.debug_text("triangle: 3 vertices");
            Ok(())
        }
    }
    assert_scene("triangle_overlay", &settings, |gfx| triangle::Triangle::new(gfx).map(WithLine), GLYPHS_EXACT);
}

#[test]
fn headless_runs_show_no_overlay_unless_asked() {
    struct Lines;
    impl App for Lines {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            frame.debug_text("should not show");
            Ok(())
        }
    }
    let report = render_scene(&Settings { width: 32, height: 16, ..Default::default() }, |_| Ok(Lines)).unwrap_or_else(|e| panic!("{e}"));
    assert!(report.image.pixels().all(|p| p.0 == [0, 0, 0, 255]), "nothing but the clear colour");
}

/// One lit cube in debug mode, switched on from code.
struct DebugCube(std::sync::Arc<Model>);

impl App for DebugCube {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let camera = Camera { position: Vec3::new(1.6, 1.3, 2.2), forward: Vec3::new(-1.6, -1.3, -2.2).normalize(), ..Camera::default() };
        camera.apply(frame);
        frame.add_light(Light::Directional { direction: Vec3::new(-0.3, -1.0, -0.5), color: Vec3::ONE, intensity: 1.0 });
        self.0.draw(frame, Mat4::IDENTITY);
        Ok(())
    }

    fn tick(&mut self, ctx: &mut Context, _: f64, _: f64) {
        ctx.set_debug_mode(true);
    }
}

#[test]
fn debug_mode_draws_a_cube_as_wireframe_with_the_overlay() {
    // Lines rasterize differently between drivers: ±8 on 1 % of pixels.
    let settings = Settings { width: 160, height: 120, ..Default::default() };
    let image = assert_scene(
        "cube_debug_mode",
        &settings,
        |gfx| Model::from_mesh(gfx, "cube", &lucerna::render::MeshData::cube(1.0), &MaterialDesc::default()).map(DebugCube),
        Tolerance { channel: 8, max_bad_fraction: 0.01 },
    );
    let lit = image.pixels().filter(|p| p.0[0] > 40).count();
    assert!(lit > 100 && lit < 160 * 120 / 3, "edges only, not filled faces: {lit} bright pixels");
}

#[test]
fn odd_strings_render_without_error() {
    struct Odd;
    impl App for Odd {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            let style = TextStyle::default();
            frame.draw_text("", 0.0, 0.0, &style);
            frame.draw_text("☃ 𝄞 \u{0}\u{7f}\u{9f} 中文", 2.0, 2.0, &style);
            let long: String = (0..10_000).map(|i| char::from(b' ' + (i % 95) as u8)).collect();
            frame.draw_text(&long, 0.0, 20.0, &style);
            frame.draw_text("\n\n\n", 0.0, 40.0, &TextStyle { background: Some(lucerna::glam::Vec4::ONE), ..style });
            Ok(())
        }
    }
    let report =
        render_scene(&Settings { width: 64, height: 64, frames: 2, ..Default::default() }, |_| Ok(Odd)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    // The replacement glyph shows for the snowman: some white pixels in the first line.
    assert!((0..10).any(|y| (0..24).any(|x| report.image.get_pixel(x, y).0[0] > 200)));
}

#[test]
fn a_user_atlas_with_cells_outside_the_image_is_an_error() {
    let result = render_scene(&Settings { width: 8, height: 8, ..Default::default() }, |gfx| {
        let small = image::RgbaImage::new(64, 64);
        let err = gfx.font_from_image("tiny.png", &small, text::THESIS_LAYOUT).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("tiny.png") && err.contains("outside"), "{err}");
        let zero = GridLayout { cell: (0, 8), ..text::THESIS_LAYOUT };
        assert!(gfx.font_from_image("zero.png", &text::thesis_style_atlas(), zero).is_err());
        let missing = gfx.load_font("/nonexistent/font.png", text::THESIS_LAYOUT).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(missing.contains("/nonexistent/font.png"), "{missing}");
        triangle::Triangle::new(gfx)
    });
    assert!(result.is_ok());
}
