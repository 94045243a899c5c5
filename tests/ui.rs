//! The egui integration (feature `ui`): a small egui window against one reference on both
//! backends, a scripted click on a checkbox that turns a light off (and the picture with it),
//! a key typed into a text field that never reaches `Input`, hi-DPI scaling, and the UI's draws
//! in the frame statistics.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use lucerna::input::InputScript;
use lucerna::prelude::*;
use lucerna::testing::{Tolerance, assert_scene, render_scene};
use lucerna::ui::egui;

/// What the app saw, shared with the test.
#[derive(Default)]
struct Seen {
    /// The checkbox's rectangle in points (from the last frame).
    checkbox: Option<egui::Rect>,
    /// The text field's rectangle in points.
    field: Option<egui::Rect>,
    /// Frames in which `Input` had W pressed.
    w_pressed: u32,
    /// The light's state at the end.
    light: bool,
    /// The field's text at the end.
    text: String,
}

/// A lit cube under a light that an egui checkbox turns on and off, and a text field.
struct Panel {
    cube: Arc<Model>,
    light: bool,
    text: String,
    seen: Rc<RefCell<Seen>>,
    scale: f32,
}

impl App for Panel {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        frame.ctx().set_ui_scale(self.scale);
        Camera::look_at(Vec3::new(1.5, 1.5, 3.0), Vec3::ZERO).apply(frame);
        frame.set_ambient(Vec3::splat(0.05));
        if self.light {
            frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.6)));
        }
        self.cube.draw(frame, Mat4::IDENTITY);
        let ui = frame.ui();
        let mut seen = self.seen.borrow_mut();
        egui::Window::new("Lights").fixed_pos([8.0, 8.0]).auto_sized().show(&ui, |ui| {
            seen.checkbox = Some(ui.checkbox(&mut self.light, "sun").rect);
            seen.field = Some(ui.add(egui::TextEdit::singleline(&mut self.text).desired_width(100.0)).rect);
        });
        if frame.input().key_pressed(Key::KeyW) {
            seen.w_pressed += 1;
        }
        seen.light = self.light;
        seen.text = self.text.clone();
        Ok(())
    }
}

fn settings(script: Option<InputScript>) -> Settings {
    Settings { width: 320, height: 240, frames: 12, input: script, ..Default::default() }
}

fn panel(seen: &Rc<RefCell<Seen>>, scale: f32) -> impl FnOnce(&mut Gfx) -> lucerna::Result<Panel> + use<> {
    let seen = seen.clone();
    move |gfx| {
        let white = MaterialDesc { diffuse: Vec4::new(0.8, 0.8, 0.8, 1.0), ..Default::default() };
        Ok(Panel { cube: Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &white)?, light: true, text: String::new(), seen, scale })
    }
}

/// The checkbox's and the field's centres in pixels, from a run without input.
fn layout() -> (egui::Pos2, egui::Pos2) {
    let seen = Rc::new(RefCell::new(Seen::default()));
    let report = render_scene(&settings(None), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    let seen = seen.borrow();
    (seen.checkbox.expect("the checkbox was laid out").center(), seen.field.expect("the field was laid out").center())
}

#[test]
fn a_small_egui_window_matches_its_reference() {
    let seen = Rc::new(RefCell::new(Seen::default()));
    // egui's text is antialiased by coverage: GL and Vulkan rasterize the same triangles with
    // the same rules, so the tolerance is for a few edge pixels, not for missing widgets.
    assert_scene("ui_window", &settings(None), panel(&seen, 1.0), Tolerance { channel: 8, max_bad_fraction: 0.01 });
}

#[test]
fn a_scripted_click_on_the_checkbox_turns_the_light_off() {
    let (checkbox, _) = layout();
    let seen = Rc::new(RefCell::new(Seen::default()));
    let lit = render_scene(&settings(None), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert!(seen.borrow().light);
    let script = InputScript::new().at_frame(4).cursor(f64::from(checkbox.x), f64::from(checkbox.y)).at_frame(5).click(
        MouseButton::Left,
        f64::from(checkbox.x),
        f64::from(checkbox.y),
    );
    let seen = Rc::new(RefCell::new(Seen::default()));
    let dark = render_scene(&settings(Some(script)), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert!(!seen.borrow().light, "the click unchecked the sun");
    assert_eq!((dark.validation.errors, dark.validation.warnings), (0, 0));
    // The cube's lit face is bright with the sun and only ambient without it.
    let luma = |image: &image::RgbaImage| {
        let p = image.get_pixel(200, 150).0;
        u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])
    };
    assert!(luma(&lit.image) > luma(&dark.image) + 150, "lit {} vs dark {}", luma(&lit.image), luma(&dark.image));
}

#[test]
fn keys_typed_into_a_focused_text_field_do_not_reach_input() {
    let (_, field) = layout();
    let (x, y) = (f64::from(field.x), f64::from(field.y));
    // Focused: W and A type "wa"; the app's input never sees W pressed.
    let typed = InputScript::new()
        .at_frame(2)
        .cursor(x, y)
        .at_frame(3)
        .click(MouseButton::Left, x, y)
        .at_frame(6)
        .press(Key::KeyW)
        .at_frame(7)
        .release(Key::KeyW)
        .press(Key::KeyA)
        .at_frame(8)
        .release(Key::KeyA);
    let seen = Rc::new(RefCell::new(Seen::default()));
    let report = render_scene(&settings(Some(typed)), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    assert_eq!(seen.borrow().text, "wa");
    assert_eq!(seen.borrow().w_pressed, 0, "W went to the text field, not to Input");
    // Without the click nothing has focus: W reaches Input and the field stays empty.
    let free = InputScript::new().at_frame(6).press(Key::KeyW).at_frame(7).release(Key::KeyW);
    let seen = Rc::new(RefCell::new(Seen::default()));
    render_scene(&settings(Some(free)), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((seen.borrow().w_pressed, seen.borrow().text.as_str()), (1, ""));
}

/// Where the egui window ends, in pixels: the last column of its title row and the last row of
/// its left column that are not the clear colour (the cube is to the right of that column).
fn ui_extent(scale: f32) -> (u32, u32) {
    let seen = Rc::new(RefCell::new(Seen::default()));
    let image = render_scene(&settings(None), panel(&seen, scale)).unwrap_or_else(|e| panic!("{e}")).image;
    let background = *image.get_pixel(image.width() - 1, 0);
    let (row, column) = ((12.0 * scale) as u32, (12.0 * scale) as u32);
    let width = (0..image.width()).rev().find(|&x| image.get_pixel(x, row) != &background).unwrap_or(0);
    let height = (0..image.height()).rev().find(|&y| image.get_pixel(column, y) != &background).unwrap_or(0);
    assert!(width + 1 < image.width() && height + 1 < image.height(), "the window fits the target at scale {scale}");
    (width, height)
}

#[test]
fn a_scale_of_two_draws_the_ui_twice_as_large() {
    let one = ui_extent(1.0);
    let two = ui_extent(2.0);
    assert!(one.0 > 40 && one.1 > 30, "the window is drawn: {one:?}");
    // The window starts at 8 points: its far edges move from 8 + w to 2·(8 + w) pixels.
    let ratio = (two.0 as f32 / one.0 as f32, two.1 as f32 / one.1 as f32);
    assert!((ratio.0 - 2.0).abs() < 0.05 && (ratio.1 - 2.0).abs() < 0.05, "{one:?} → {two:?}");
}

#[test]
fn ui_draws_are_counted_in_the_frame_statistics() {
    let seen = Rc::new(RefCell::new(Seen::default()));
    let report = render_scene(&settings(None), panel(&seen, 1.0)).unwrap_or_else(|e| panic!("{e}"));
    let s = report.last_stats;
    assert!(s.ui_draws >= 1 && s.ui_triangles > 100, "{s:?}");
    assert_eq!(s.draw_calls, s.scene_draws + s.ui_draws + s.text_draws + s.debug_draws, "{s:?}");
}

#[allow(dead_code)]
#[path = "../examples/inspector.rs"]
mod inspector;

fn inspector_settings(script: Option<InputScript>) -> Settings {
    Settings { width: 480, height: 360, frames: 20, input: script, ..inspector::settings() }
}

#[test]
fn the_inspector_example_matches_its_reference() {
    // The inspector prints the previous frame's statistics, and Vulkan splits one draw group
    // more than GL (its instance stream is written as draws arrive, and the turntable
    // interleaves cubes and spheres): "draws 11 (scene 4" against "draws 10 (scene 3", about
    // 200 pixels of glyphs. 0.5% (860 pixels) holds that and fails on a missing line of text.
    assert_scene("inspector", &inspector_settings(None), inspector::Inspector::new, Tolerance { channel: 8, max_bad_fraction: 0.005 });
}

#[test]
fn f2_closes_the_inspector() {
    let open = render_scene(&inspector_settings(None), inspector::Inspector::new).unwrap_or_else(|e| panic!("{e}"));
    assert!(open.last_stats.ui_draws > 0 && open.last_stats.ui_triangles > 500, "{:?}", open.last_stats);
    let script = InputScript::new().at_frame(5).press(Key::F2).at_frame(6).release(Key::F2);
    let closed = render_scene(&inspector_settings(Some(script)), inspector::Inspector::new).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((closed.last_stats.ui_draws, closed.last_stats.ui_triangles), (0, 0));
    assert_eq!((closed.validation.errors, closed.validation.warnings), (0, 0));
}

/// The left part of the picture (the scene, clear of the inspector) after a drag at `at`.
fn after_drag(at: Option<(f64, f64)>) -> image::RgbaImage {
    let script = at.map(|(x, y)| {
        let mut s = InputScript::new().at_frame(3).cursor(x, y).at_frame(4).button_down(MouseButton::Left);
        for frame in 5..10 {
            s = s.at_frame(frame).mouse_move(0.0, 10.0);
        }
        s.at_frame(10).button_up(MouseButton::Left)
    });
    let report = render_scene(&inspector_settings(script), inspector::Inspector::new).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    image::imageops::crop_imm(&report.image, 0, 0, 160, 360).to_image()
}

#[test]
fn a_drag_over_the_inspector_does_not_orbit_the_camera() {
    let still = after_drag(None);
    // Over the inspector's window (x 180..460): the UI takes the press, the camera stays.
    assert!(after_drag(Some((320.0, 200.0))) == still, "the camera moved under a drag on the inspector");
    // Over the scene: the camera orbits and the picture changes.
    assert!(after_drag(Some((60.0, 300.0))) != still, "a drag on the scene orbits the camera");
}
