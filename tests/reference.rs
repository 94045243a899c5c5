//! Reference-image tests of the examples, rendered headless on lavapipe with validation on.
//!
//! Tolerance: `Tolerance::default()` (±2 per channel on all but 0.1 % of pixels) unless stated.

#[allow(dead_code)]
#[path = "../examples/triangle.rs"]
mod triangle;

#[allow(dead_code)]
#[path = "../examples/triangle_raw.rs"]
mod triangle_raw;

use lucerna::ValidationMode;
use lucerna::testing::{Tolerance, assert_reference, assert_scene, compare, render_scene};
use lucerna::{Msaa, Settings};

const W: u32 = 160;
const H: u32 = 120;

fn small(settings: Settings, frames: u32) -> Settings {
    Settings { width: W, height: H, frames, ..settings }
}

#[test]
fn triangle_matches_its_reference() {
    let image = assert_scene("triangle", &small(triangle::settings(), 1), triangle::Triangle::new, Tolerance::default());
    // Sanity of the reference itself: background in the corner, the vertex colours near the corners.
    let px = |x: u32, y: u32| image.get_pixel(x, y).0;
    let corner = px(0, 0);
    assert!((25..=26).contains(&corner[0]) && corner[0] == corner[2], "sRGB 0.1 clear colour round-trips to 25.5/255: {corner:?}");
    assert!(px(W / 2, 34)[2] > 200, "blue apex at the top (+Y up): {:?}", px(W / 2, 34));
    let bottom_left = px(W / 4 + 3, H * 3 / 4 - 2);
    assert!(bottom_left[0] > 200 && bottom_left[2] < 60, "red at the bottom left: {bottom_left:?}");
}

#[test]
fn triangle_raw_matches_the_same_reference_and_the_engine_exactly() {
    let raw = match triangle_raw::render(W, H, 3, ValidationMode::On) {
        Ok(r) => r,
        Err(e) => panic!("triangle_raw failed: {e}"),
    };
    assert_reference("triangle", &raw.image, Tolerance::default());
    let engine = render_scene(&small(triangle::settings(), 3), triangle::Triangle::new).map(|r| r.image);
    let engine = engine.unwrap_or_else(|e| panic!("engine triangle failed: {e}"));
    let same = compare(&raw.image, &engine, Tolerance::EXACT).map(|c| c.bad_pixels);
    assert_eq!(same, Ok(0), "the raw and engine paths must produce identical pixels");
}

#[test]
fn triangle_with_4x_msaa_matches_its_reference() {
    let settings = Settings { msaa: Msaa::X4, ..small(triangle::settings(), 1) };
    let image = assert_scene("triangle_msaa4", &settings, triangle::Triangle::new, Tolerance::default());
    // Resolved edges hold blends of triangle and background that 1x cannot produce.
    let plain = render_scene(&small(triangle::settings(), 1), triangle::Triangle::new).map(|r| r.image);
    let differs = plain.map(|p| compare(&image, &p, Tolerance::EXACT).map(|c| c.bad_pixels));
    assert!(matches!(differs, Ok(Ok(n)) if n > 20), "MSAA must change edge pixels: {differs:?}");
}

/// The escape hatch: the triangle recorded with raw Vulkan calls from inside `render`.
struct RawDraw(triangle::Triangle);

impl lucerna::App for RawDraw {
    fn render(&mut self, frame: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
        use lucerna::ash::vk;
        let raw = frame.raw().ok_or_else(|| lucerna::Error::InvalidArgument("raw Vulkan needs the Vulkan backend".into()))?;
        let (device, cmd) = (&raw.device.raw, raw.command_buffer);
        let (pipeline, _layout) =
            raw.pipeline(&self.0.pipeline).ok_or_else(|| lucerna::Error::InvalidArgument("not a Vulkan pipeline".into()))?;
        let vertices = raw.buffer(&self.0.vertices);
        // SAFETY: rendering is active on `cmd`; the pipeline and buffer live past the frame.
        unsafe {
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
            device.cmd_bind_vertex_buffers(cmd, 0, &[vertices], &[0]);
            device.cmd_draw(cmd, 3, 1, 0, 0);
        }
        Ok(())
    }
}

#[test]
#[cfg_attr(feature = "opengl", ignore = "raw Vulkan: the Vulkan passes of make test run it")]
fn raw_vulkan_from_inside_render_draws_the_same_triangle() {
    let settings = small(triangle::settings(), 1);
    assert_scene("triangle", &settings, |gfx| triangle::Triangle::new(gfx).map(RawDraw), Tolerance::default());
}
