//! The text batch: box quads, then glyph quads per font, packed into one vertex stream with one
//! draw per non-empty part (`shaders/text.vert`: pixel positions, atlas uvs, linear colours).

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec4};

use super::TextureBinding;
use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// How text is drawn, on both backends: triangles, no culling, no depth, alpha blended.
pub const TEXT_STATE: RenderState = RenderState {
    topology: Topology::Triangles,
    cull: Cull::None,
    wireframe: false,
    depth_test: false,
    depth_write: false,
    blend: Blend::Alpha,
};

/// One corner of a glyph or box quad.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct TextVertex {
    /// Pixels from the target's top-left.
    pub position: Vec2,
    /// Atlas coordinates.
    pub uv: Vec2,
    /// Linear colour and alpha.
    pub color: Vec4,
}

/// Bytes of one text vertex.
pub const TEXT_VERTEX_SIZE: u64 = std::mem::size_of::<TextVertex>() as u64;

/// One text draw: the atlas, first vertex and vertex count.
pub type TextDraw = (TextureBinding, u32, u32);

/// Everything text of one frame: box quads (drawn with `boxes_atlas`, whose solid cell they
/// sample), then glyph quads per font. Its allocations are reused frame after frame.
#[derive(Debug, Default)]
pub struct TextBatch {
    /// Background boxes.
    pub boxes: Vec<TextVertex>,
    /// The atlas the boxes sample (the built-in font's).
    pub boxes_atlas: TextureBinding,
    /// (font id, atlas, glyph quads) per font, in first-use order.
    pub batches: Vec<(u64, TextureBinding, Vec<TextVertex>)>,
}

impl TextBatch {
    /// The glyph quads of the font with `id` (drawn from `atlas`), created on first use.
    pub fn glyphs(&mut self, id: u64, atlas: TextureBinding) -> &mut Vec<TextVertex> {
        let i = match self.batches.iter().position(|(font, _, _)| *font == id) {
            Some(i) => i,
            None => {
                self.batches.push((id, atlas, Vec::new()));
                self.batches.len() - 1
            }
        };
        &mut self.batches[i].2
    }

    /// Nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty() && self.batches.iter().all(|(_, _, v)| v.is_empty())
    }

    /// Empties the batch for reuse, keeping its allocations.
    pub fn clear(&mut self) {
        self.boxes.clear();
        self.batches.clear();
    }

    /// Vertices in all: boxes, then every font's glyphs.
    pub fn vertex_count(&self) -> usize {
        self.boxes.len() + self.batches.iter().map(|(_, _, v)| v.len()).sum::<usize>()
    }

    /// Writes every vertex into `out` (at least [`Self::vertex_count`] × [`TEXT_VERTEX_SIZE`]
    /// bytes) and lists one draw per non-empty part.
    pub fn pack(&self, out: &mut [u8], draws: &mut Vec<TextDraw>) {
        draws.clear();
        let mut offset = 0usize;
        let mut push = |verts: &[TextVertex], binding: TextureBinding| {
            if verts.is_empty() {
                return;
            }
            let bytes: &[u8] = bytemuck::cast_slice(verts);
            let start = offset * TEXT_VERTEX_SIZE as usize;
            out[start..start + bytes.len()].copy_from_slice(bytes);
            draws.push((binding, offset as u32, verts.len() as u32));
            offset += verts.len();
        };
        push(&self.boxes, self.boxes_atlas);
        for (_, binding, verts) in &self.batches {
            push(verts, *binding);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_come_first_then_one_draw_per_font_that_has_glyphs() {
        let atlas = |set| TextureBinding { set, ..Default::default() };
        let v = TextVertex { position: Vec2::ZERO, uv: Vec2::ZERO, color: Vec4::ONE };
        let mut batch = TextBatch { boxes_atlas: atlas(1), ..Default::default() };
        batch.boxes.extend([v; 6]);
        batch.glyphs(10, atlas(2)).extend([v; 12]);
        batch.glyphs(11, atlas(3));
        batch.glyphs(10, atlas(2)).extend([v; 6]);
        let mut out = vec![0u8; batch.vertex_count() * TEXT_VERTEX_SIZE as usize];
        let mut draws = Vec::new();
        batch.pack(&mut out, &mut draws);
        let summary: Vec<(u64, u32, u32)> = draws.iter().map(|(b, first, n)| (b.set, *first, *n)).collect();
        assert_eq!(summary, vec![(1, 0, 6), (2, 6, 18)], "the empty font draws nothing");
    }
}
