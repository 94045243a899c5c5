//! Bitmap-font text: the built-in 8 × 8 font (ASCII and Latin-1) at scales 1–3 with colours and
//! background boxes, a user atlas laid out like the thesis' font (7 × 11 cells at
//! x = 98 + 14·(c & 0xF), y = 66 + 13·(c >> 4)), measured layout, a replacement glyph for
//! characters outside the font, and the debug overlay (always on here).

use lucerna::glam::{Vec4, vec4};
use lucerna::prelude::*;
use lucerna::render::{Font, GridLayout, TextStyle};

/// The thesis font's grid.
pub const THESIS_LAYOUT: GridLayout = GridLayout { cell: (7, 11), origin: (98, 66), stride: (14, 13), first: 0, per_row: 16, count: 128 };

/// A user atlas in the thesis layout, drawn from the built-in glyphs made bold (a stand-in for a
/// font artist's PNG; `gfx.load_font(path, layout)` reads the same thing from a file).
pub fn thesis_style_atlas() -> image::RgbaImage {
    let builtin = lucerna::render::text::builtin_atlas();
    let mut atlas = image::RgbaImage::from_pixel(98 + 14 * 16, 66 + 13 * 8, image::Rgba([0, 0, 0, 0]));
    for c in 0..128u32 {
        let (ox, oy) = (98 + 14 * (c & 0xF), 66 + 13 * (c >> 4));
        for y in 0..8 {
            for x in 0..8 {
                let on = builtin.get_pixel((c % 16) * 8 + x, (c / 16) * 8 + y).0[3] > 0;
                if on {
                    for dx in 0..2 {
                        let px = (x + dx).min(6);
                        atlas.put_pixel(ox + px, oy + 1 + y, image::Rgba([255, 255, 255, 255]));
                    }
                }
            }
        }
    }
    atlas
}

/// The text sample scene.
pub struct Text {
    user: Font,
}

impl Text {
    /// Builds the user atlas font.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        Ok(Text { user: gfx.font_from_image("thesis-layout atlas", &thesis_style_atlas(), THESIS_LAYOUT)? })
    }
}

impl App for Text {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let white = TextStyle::default();
        frame.draw_text("lucerna: bitmap text, scale 1 - ASCII !\"#$%&'()*+,-./0123456789", 8.0, 32.0, &white);
        frame.draw_text("Latin-1: àéîõü ÀÉÎÕÜ çñß ¿¡ £¥©®°±µ", 8.0, 44.0, &white);
        frame.draw_text("outside the font: ☃ → □", 8.0, 56.0, &TextStyle { color: vec4(1.0, 0.6, 0.6, 1.0), ..white });
        frame.draw_text("scale 2", 8.0, 70.0, &TextStyle { scale: 2, color: vec4(0.5, 0.9, 1.0, 1.0), ..white });
        let boxed = TextStyle { scale: 3, color: Vec4::new(1.0, 0.9, 0.3, 1.0), background: Some(vec4(0.2, 0.1, 0.3, 0.9)), padding: 4 };
        frame.draw_text("scale 3, boxed", 8.0, 96.0, &boxed);
        let message = "user atlas (thesis layout 7x11)\nmulti-line, measured:";
        let (w, h) = self.user.measure(message, 1);
        let user = TextStyle { color: vec4(0.7, 1.0, 0.6, 1.0), background: Some(vec4(0.0, 0.0, 0.0, 0.5)), ..white };
        frame.draw_text_with(&self.user, message, 8.0, 136.0, &user);
        frame.draw_text(&format!("{w} x {h} px"), 8.0 + w as f32 + 8.0, 136.0 + 11.0, &white);
        frame.debug_text("debug_text: a line of the overlay");
        Ok(())
    }
}

/// The window; the overlay is on (headless too, with virtual-clock figures).
pub fn settings() -> Settings {
    Settings {
        title: "lucerna: text".into(),
        width: 480,
        height: 200,
        clear_color: [0.12, 0.13, 0.16, 1.0],
        overlay: Some(true),
        ..Default::default()
    }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> std::process::ExitCode {
    lucerna::run_main(settings(), Text::new)
}
