//! Bitmap-font text: the built-in 8×8 font (public-domain `font8x8` glyphs, ASCII and Latin-1,
//! embedded), user PNG atlases with a grid description, layout and measuring, and batched
//! drawing (one draw per font per frame, boxes in one more).

use std::sync::Arc;

use glam::{Vec2, Vec4};

use super::texture::{Texture, TextureOptions, Wrap};
use crate::backend::batch::{TextVertex, TextureBinding};
use crate::backend::object::GpuBinding;
use crate::color::linear_rgb;
use crate::error::{Error, Result};

/// Where glyphs sit in an atlas image: cell `i` (code point `first + i`) has its top-left at
/// `origin + (i % per_row, i / per_row) · stride` and is `cell` pixels big. The thesis' font:
/// `cell (7, 11), origin (98, 66), stride (14, 13), first 0, per_row 16`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridLayout {
    /// Glyph cell size in pixels.
    pub cell: (u32, u32),
    /// Top-left of cell 0.
    pub origin: (u32, u32),
    /// Distance between neighbouring cells.
    pub stride: (u32, u32),
    /// Code point of cell 0.
    pub first: u32,
    /// Cells per row.
    pub per_row: u32,
    /// Number of glyphs.
    pub count: u32,
}

impl GridLayout {
    /// Checks every cell lies inside a `width × height` image.
    pub fn validate(&self, name: &str, width: u32, height: u32) -> Result<()> {
        let bad = |why: String| Err(Error::InvalidArgument(format!("font {name}: {why}")));
        if self.cell.0 == 0 || self.cell.1 == 0 || self.per_row == 0 || self.count == 0 {
            return bad(format!("cell size {:?}, {} per row and {} glyphs must all be non-zero", self.cell, self.per_row, self.count));
        }
        let last = self.count - 1;
        let right =
            u64::from(self.origin.0) + u64::from(self.per_row.min(self.count) - 1) * u64::from(self.stride.0) + u64::from(self.cell.0);
        let bottom = u64::from(self.origin.1) + u64::from(last / self.per_row) * u64::from(self.stride.1) + u64::from(self.cell.1);
        if right > u64::from(width) || bottom > u64::from(height) {
            return bad(format!("the grid reaches {right}x{bottom} pixels but the image is {width}x{height}: cells lie outside it"));
        }
        Ok(())
    }

    fn cell_rect(&self, i: u32) -> (u32, u32) {
        (self.origin.0 + (i % self.per_row) * self.stride.0, self.origin.1 + (i / self.per_row) * self.stride.1)
    }
}

/// A bitmap font on the GPU.
pub struct Font {
    /// Keeps the atlas alive as long as the font.
    _texture: Arc<Texture>,
    pub(crate) binding: TextureBinding,
    /// The backend's binding of the atlas.
    _bind_object: GpuBinding,
    layout: GridLayout,
    atlas_size: Vec2,
    replacement: u32,
    /// Glyph cell size in pixels (advance and line height at scale 1).
    pub cell: (u32, u32),
    pub(crate) id: u64,
}

/// How text looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextStyle {
    /// Whole-number pixel scale (crisp: nearest filtering).
    pub scale: u32,
    /// sRGB colour and alpha.
    pub color: Vec4,
    /// A box behind the text (sRGB + alpha), for legibility.
    pub background: Option<Vec4>,
    /// Pixels of box around the text.
    pub padding: u32,
}

impl Default for TextStyle {
    fn default() -> Self {
        TextStyle { scale: 1, color: Vec4::ONE, background: None, padding: 2 }
    }
}

/// The size in pixels `text` takes with a font of `cell` pixels at `scale` (lines split at `\n`;
/// `u32::MAX` for sizes past it).
pub fn measure(text: &str, cell: (u32, u32), scale: u32) -> (u32, u32) {
    let lines = text.split('\n');
    let (mut width, mut count) = (0u32, 0u32);
    for line in lines {
        width = width.max(u32::try_from(line.chars().count()).unwrap_or(u32::MAX));
        count = count.saturating_add(1);
    }
    (width.saturating_mul(cell.0).saturating_mul(scale), count.saturating_mul(cell.1).saturating_mul(scale))
}

/// The built-in font's atlas: 16 × 16 cells of 8 × 8 px for code points 0–255; cell 0x7F holds
/// the replacement glyph (a hollow box) and cell 0x80 is solid (for boxes).
pub fn builtin_atlas() -> image::RgbaImage {
    let mut image = image::RgbaImage::new(128, 128);
    let mut put = |cell: u32, rows: [u8; 8]| {
        let (cx, cy) = ((cell % 16) * 8, (cell / 16) * 8);
        for (y, row) in rows.iter().enumerate() {
            for x in 0..8 {
                let on = row & (1 << x) != 0; // font8x8: bit 0 is the leftmost pixel
                image.put_pixel(cx + x, cy + y as u32, image::Rgba([255, 255, 255, if on { 255 } else { 0 }]));
            }
        }
    };
    for (c, rows) in font8x8::legacy::BASIC_LEGACY.iter().enumerate() {
        put(c as u32, *rows);
    }
    for (i, rows) in font8x8::legacy::LATIN_LEGACY.iter().enumerate() {
        put(0xA0 + i as u32, *rows);
    }
    put(0x7F, [0x7E, 0x42, 0x42, 0x42, 0x42, 0x42, 0x7E, 0x00]);
    put(0x80, [0xFF; 8]);
    image
}

/// The built-in font's grid.
pub const BUILTIN_LAYOUT: GridLayout = GridLayout { cell: (8, 8), origin: (0, 0), stride: (8, 8), first: 0, per_row: 16, count: 256 };
/// The cell the built-in font draws for code points it lacks.
pub(crate) const BUILTIN_REPLACEMENT: u32 = 0x7F;
const SOLID_CELL: u32 = 0x80;

impl Font {
    /// A font on `texture`, bound for drawing by `bind_object` (the backend's atlas binding).
    pub(crate) fn new(texture: Arc<Texture>, layout: GridLayout, replacement: u32, bind_object: GpuBinding) -> Self {
        let (w, h) = texture.size();
        let binding = TextureBinding { set: bind_object.handle, texture: texture.handle() };
        Font {
            _texture: texture,
            binding,
            _bind_object: bind_object,
            layout,
            atlas_size: Vec2::new(w as f32, h as f32),
            replacement,
            cell: layout.cell,
            id: super::mesh::next_id(),
        }
    }

    /// The size in pixels `text` takes at `scale`.
    pub fn measure(&self, text: &str, scale: u32) -> (u32, u32) {
        measure(text, self.cell, scale)
    }

    fn glyph_index(&self, c: char) -> u32 {
        let code = c as u32;
        let inside = code >= self.layout.first && code - self.layout.first < self.layout.count;
        // The built-in atlas keeps DEL and the C1 controls for its replacement and solid cells.
        let reserved = self.layout == BUILTIN_LAYOUT && (code == 0x7F || (0x80..0xA0).contains(&code));
        if inside && !reserved { code - self.layout.first } else { self.replacement }
    }

    fn uv_rect(&self, index: u32) -> (Vec2, Vec2) {
        let (x, y) = self.layout.cell_rect(index);
        let min = Vec2::new(x as f32, y as f32) / self.atlas_size;
        let max = Vec2::new((x + self.layout.cell.0) as f32, (y + self.layout.cell.1) as f32) / self.atlas_size;
        (min, max)
    }

    /// Appends the quads of `text` at pixel `at` (top-left) to `glyphs`, and its box (from
    /// `solid`, the built-in font's solid cell) to `boxes`.
    pub(crate) fn layout_text(
        &self,
        text: &str,
        at: Vec2,
        style: &TextStyle,
        glyphs: &mut Vec<TextVertex>,
        boxes: &mut Vec<TextVertex>,
        solid: (Vec2, Vec2),
    ) {
        let (x, y) = (at.x, at.y);
        let scale = style.scale.max(1) as f32;
        let (cw, ch) = (self.cell.0 as f32 * scale, self.cell.1 as f32 * scale);
        if let Some(bg) = style.background {
            let (w, h) = self.measure(text, style.scale.max(1));
            let p = style.padding as f32;
            let center = (solid.0 + solid.1) * 0.5; // any texel of the solid cell
            quad(boxes, Vec2::new(x - p, y - p), Vec2::new(x + w as f32 + p, y + h as f32 + p), (center, center), linear(bg));
        }
        let color = linear(style.color);
        for (row, line) in text.split('\n').enumerate() {
            for (col, c) in line.chars().enumerate() {
                if c == ' ' {
                    continue;
                }
                let min = Vec2::new(x + col as f32 * cw, y + row as f32 * ch);
                quad(glyphs, min, min + Vec2::new(cw, ch), self.uv_rect(self.glyph_index(c)), color);
            }
        }
    }

    pub(crate) fn solid_uv(&self) -> (Vec2, Vec2) {
        self.uv_rect(SOLID_CELL)
    }
}

fn linear(c: Vec4) -> Vec4 {
    linear_rgb(c.truncate()).extend(c.w)
}

fn quad(out: &mut Vec<TextVertex>, min: Vec2, max: Vec2, uv: (Vec2, Vec2), color: Vec4) {
    let v = |p: Vec2, t: Vec2| TextVertex { position: p, uv: t, color };
    let (a, b, c, d) = (
        v(min, uv.0),
        v(Vec2::new(max.x, min.y), Vec2::new(uv.1.x, uv.0.y)),
        v(max, uv.1),
        v(Vec2::new(min.x, max.y), Vec2::new(uv.0.x, uv.1.y)),
    );
    out.extend_from_slice(&[a, d, c, a, c, b]);
}

/// How font atlases are sampled: crisp (nearest), no mips, clamped.
pub(crate) const ATLAS_OPTIONS: TextureOptions =
    TextureOptions { srgb: true, mipmaps: false, linear: false, wrap: Wrap::Clamp, anisotropy: 1 };

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measuring_counts_the_longest_line_and_the_lines() {
        assert_eq!(measure("abc\nde", (8, 8), 2), (48, 32));
        assert_eq!(measure("", (7, 11), 1), (0, 11));
    }

    #[test]
    fn a_grid_reaching_outside_the_image_is_an_error() {
        let thesis = GridLayout { cell: (7, 11), origin: (98, 66), stride: (14, 13), first: 0, per_row: 16, count: 128 };
        assert!(thesis.validate("thesis.png", 98 + 14 * 15 + 7, 66 + 13 * 7 + 11).is_ok());
        let e = thesis.validate("thesis.png", 256, 128).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("thesis.png") && e.contains("outside"), "{e}");
    }

    #[test]
    fn the_builtin_atlas_has_glyphs_a_replacement_and_a_solid_cell() {
        let atlas = builtin_atlas();
        let lit = |cell: u32| (0..64).filter(|i| atlas.get_pixel((cell % 16) * 8 + i % 8, (cell / 16) * 8 + i / 8).0[3] == 255).count();
        assert_eq!(lit(b' ' as u32), 0);
        assert!(lit(b'A' as u32) > 10 && lit(0xE9) > 8, "ASCII and Latin-1 (é) glyphs");
        assert_eq!(lit(0x80), 64);
        assert!(lit(0x7F) > 10);
    }
}
