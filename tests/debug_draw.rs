//! Debug drawing: the example's picture on both backends (one reference), exact counts in the
//! frame statistics (one draw per kind, every segment and point), the depth test on and off,
//! point sizes clamped to the device's range, and debug mode drawing bounds and lights.

#[allow(dead_code)]
#[path = "../examples/debug_draw.rs"]
mod debug_draw;

use std::sync::Arc;

use lucerna::prelude::*;
use lucerna::render::Attenuation;
use lucerna::testing::{Tolerance, assert_scene, render_scene};

fn small() -> Settings {
    Settings { width: 200, height: 150, ..debug_draw::settings() }
}

#[test]
fn the_debug_draw_example_matches_its_reference() {
    // Lines are rasterized by each driver's own rules: llvmpipe's GL puts 293 of the 30,000
    // pixels (1%) one pixel off Vulkan's, all on lines (which cover 16% of the picture, with the
    // cube); Vulkan is exact. 2% still fails when any one shape is missing.
    assert_scene("debug_draw", &small(), debug_draw::DebugDraw::new, Tolerance { channel: 8, max_bad_fraction: 0.02 });
}

#[test]
fn each_kind_is_one_draw_and_every_segment_and_point_is_counted() {
    let report = render_scene(&small(), debug_draw::DebugDraw::new).unwrap_or_else(|e| panic!("{e}"));
    let s = report.last_stats;
    // Depth-tested lines, lines on top, points: three draws; the cube is one more.
    assert_eq!((s.debug_draws, s.scene_draws), (3, 1), "{s:?}");
    // Grid 2·13, axes 3, two boxes 12 each, sphere 3·32, arrow 1 + 4, helix 48, frustum 12,
    // the line on top 1.
    assert_eq!(s.lines, 26 + 3 + 24 + 96 + 5 + 48 + 12 + 1, "{s:?}");
    assert_eq!(s.points, 4);
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
}

/// A unit cube at the origin seen straight on through an orthographic camera (one unit is 10
/// pixels), with a red line behind it along x.
struct Behind {
    cube: Arc<Model>,
    on_top: bool,
}

impl App for Behind {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        frame.set_camera(
            Mat4::orthographic_rh(-2.0, 2.0, -2.0, 2.0, 0.1, 10.0) * Mat4::look_at_rh(Vec3::Z * 5.0, Vec3::ZERO, Vec3::Y),
            Vec3::Z * 5.0,
        );
        self.cube.draw(frame, Mat4::IDENTITY);
        frame.set_debug_depth_test(!self.on_top);
        frame.debug_line(Vec3::new(-1.5, 0.0, -1.0), Vec3::new(1.5, 0.0, -1.0), Vec4::new(1.0, 0.0, 0.0, 1.0));
        Ok(())
    }
}

fn behind(on_top: bool) -> image::RgbaImage {
    let settings = Settings { width: 40, height: 40, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let white = MaterialDesc { lit: false, diffuse: Vec4::ONE, ..Default::default() };
        Ok(Behind { cube: Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &white)?, on_top })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    report.image
}

/// Red pixels in the row band around the line.
fn red_in_columns(image: &image::RgbaImage, columns: std::ops::Range<u32>) -> usize {
    columns
        .flat_map(|x| (18..22).map(move |y| (x, y)))
        .filter(|&(x, y)| matches!(image.get_pixel(x, y).0, [r, g, _, _] if r > 200 && g < 50))
        .count()
}

#[test]
fn depth_tested_lines_hide_behind_the_scene_and_lines_on_top_do_not() {
    let (tested, on_top) = (behind(false), behind(true));
    // The cube covers columns 15..25; the line runs from column 5 to 35.
    assert!(red_in_columns(&tested, 6..14) >= 8, "the line shows beside the cube");
    assert_eq!(red_in_columns(&tested, 16..24), 0, "the cube hides the line behind it");
    assert!(red_in_columns(&on_top, 16..24) >= 8, "on top, the line crosses the cube");
    assert_eq!(tested.get_pixel(20, 16).0, [255, 255, 255, 255], "the cube is drawn");
}

/// One white debug point `size` pixels wide in the middle of a 32 × 16 target.
struct Dot(f32);

impl App for Dot {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        // One world unit per pixel; a point on a pixel corner covers whole pixels.
        frame.set_camera(Mat4::orthographic_rh(0.0, 32.0, 0.0, 16.0, -1.0, 1.0), Vec3::Z);
        frame.debug_point(Vec3::new(16.0, 8.0, 0.0), self.0, Vec4::ONE);
        Ok(())
    }
}

/// White pixels of a frame with one point of `size`, and the device's point size range.
fn dot(size: f32) -> (usize, (f32, f32)) {
    let settings = Settings { width: 32, height: 16, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let mut range = (0.0, 0.0);
    let report = render_scene(&settings, |gfx| {
        range = (gfx.clamp_point_size(0.0), gfx.clamp_point_size(f32::INFINITY));
        assert_eq!(gfx.clamp_point_size(f32::NAN), range.0, "NaN is the smallest size");
        Ok(Dot(size))
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    (report.image.pixels().filter(|p| p.0[0] > 200).count(), range)
}

#[test]
fn points_are_as_wide_as_asked_within_the_device_range() {
    let (six, range) = dot(6.0);
    assert!(range.0 >= 1.0 && range.1 >= 32.0, "lavapipe draws large points (Vulkan largePoints, GL): {range:?}");
    assert_eq!(six, 36, "a 6-pixel point covers 6 × 6 pixels");
    // A size past the range is clamped, not dropped: the point covers the whole target.
    assert_eq!(dot(1.0e9).0, 32 * 16);
}

/// One cube and one point light with a range; debug mode from the second frame.
struct Annotated {
    cube: Arc<Model>,
    debug: bool,
}

impl App for Annotated {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let debug = self.debug;
        frame.ctx().set_debug_mode(debug);
        Camera::look_at(Vec3::new(2.0, 2.0, 4.0), Vec3::ZERO).apply(frame);
        frame.add_light(Light::point(Vec3::new(0.0, 2.0, 0.0)).with_attenuation(Attenuation::range(3.0)));
        self.cube.draw(frame, Mat4::IDENTITY);
        Ok(())
    }
}

fn annotated(debug: bool) -> lucerna::render::FrameStats {
    let settings = Settings { width: 64, height: 48, frames: 2, ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        Ok(Annotated { cube: Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?, debug })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    report.last_stats
}

#[test]
fn debug_mode_draws_each_models_bounds_and_each_lights_reach() {
    let (plain, debug) = (annotated(false), annotated(true));
    assert_eq!((plain.lines, plain.points, plain.debug_draws), (0, 0, 0));
    // The cube's box (12 edges), the light's reach (a sphere, 3 · 32) and position (a point).
    assert_eq!((debug.lines, debug.points, debug.debug_draws), (12 + 96, 1, 2), "{debug:?}");
}
