//! egui's output on the GPU: its textures as lucerna textures (each with the one-texture binding
//! the UI batch draws from), its meshes into the frame's UI batch.

use std::collections::HashMap;

use glam::Vec2;

use crate::backend::batch::TextureBinding;
use crate::backend::batch::ui::{clip_to_target, ui_vertex};
use crate::backend::object::GpuBinding;
use crate::backend::{TextureOptions, Wrap};
use crate::error::{Error, Result};
use crate::render::{Gfx, Pass, Texture};

/// One egui texture: the GPU copy, its binding, and the pixels (for partial updates).
pub(crate) struct UiTexture {
    // Binding first: it drops before the texture it binds.
    _bind_object: GpuBinding,
    _texture: Texture,
    binding: TextureBinding,
    size: [usize; 2],
    /// Premultiplied sRGB RGBA8, rows top-first.
    pixels: Vec<u8>,
}

/// Applies one texture change: a whole new image, or a patch of one already there (the pixels
/// kept on the CPU are patched and the texture made again: egui patches its font atlas when new
/// glyphs appear, a few times in a run).
pub(crate) fn apply_delta(
    textures: &mut HashMap<egui::TextureId, UiTexture>,
    gfx: &Gfx,
    id: egui::TextureId,
    delta: &egui::epaint::ImageDelta,
) -> Result<()> {
    let egui::ImageData::Color(image) = &delta.image;
    let patch: Vec<u8> = image.pixels().iter().flat_map(|c| c.to_array()).collect();
    let (size, pixels) = match (delta.pos, textures.get(&id)) {
        (None, _) => (image.resolution(), patch),
        (Some([x, y]), Some(old)) => {
            let [w, h] = image.resolution();
            if x + w > old.size[0] || y + h > old.size[1] {
                return Err(Error::InvalidArgument(format!(
                    "egui texture {id:?}: a {w}x{h} patch at ({x}, {y}) is outside its {}x{} image",
                    old.size[0], old.size[1]
                )));
            }
            let mut pixels = old.pixels.clone();
            for row in 0..h {
                let at = ((y + row) * old.size[0] + x) * 4;
                pixels[at..at + w * 4].copy_from_slice(&patch[row * w * 4..(row + 1) * w * 4]);
            }
            (old.size, pixels)
        }
        (Some(_), None) => return Err(Error::InvalidArgument(format!("egui texture {id:?}: a patch for a texture never set"))),
    };
    let name = format!("egui texture {id:?}");
    let options = lucerna_options(&delta.options);
    let texture = gfx.create_texture_rgba(&name, size[0] as u32, size[1] as u32, &pixels, options)?;
    let bind_object = gfx.backend.create_atlas_binding(&name, &texture.handle())?;
    let binding = TextureBinding { set: bind_object.handle, texture: texture.handle() };
    textures.insert(id, UiTexture { _bind_object: bind_object, _texture: texture, binding, size, pixels });
    Ok(())
}

/// How lucerna samples an egui texture: sRGB colour (egui's colours are), no mipmaps, egui's
/// filter and wrap.
fn lucerna_options(options: &egui::TextureOptions) -> TextureOptions {
    let wrap = match options.wrap_mode {
        egui::TextureWrapMode::ClampToEdge => Wrap::Clamp,
        egui::TextureWrapMode::Repeat => Wrap::Repeat,
        egui::TextureWrapMode::MirroredRepeat => Wrap::Mirror,
    };
    TextureOptions { srgb: true, mipmaps: false, linear: options.magnification == egui::TextureFilter::Linear, wrap, anisotropy: 1 }
}

/// Adds egui's tessellated meshes to the pass's UI batch, in pixels. A mesh naming a texture
/// egui never set (a `TextureId::User` lucerna was not given) is an error naming it.
pub(crate) fn add_meshes(
    textures: &HashMap<egui::TextureId, UiTexture>,
    pass: &mut Pass<'_>,
    primitives: &[egui::ClippedPrimitive],
    pixels_per_point: f32,
) -> Result<()> {
    let size = pass.size();
    let mut vertices = Vec::new();
    for primitive in primitives {
        let egui::epaint::Primitive::Mesh(mesh) = &primitive.primitive else {
            return Err(Error::InvalidArgument("egui paint callbacks are not supported by lucerna's UI painter".into()));
        };
        let texture = textures.get(&mesh.texture_id).ok_or_else(|| {
            Error::InvalidArgument(format!(
                "egui mesh uses texture {:?}, which egui never uploaded (lucerna takes no user textures in egui yet)",
                mesh.texture_id
            ))
        })?;
        let clip = primitive.clip_rect;
        let clip = clip_to_target(
            Vec2::new(clip.min.x, clip.min.y) * pixels_per_point,
            Vec2::new(clip.max.x, clip.max.y) * pixels_per_point,
            size,
        );
        vertices.clear();
        vertices.extend(
            mesh.vertices
                .iter()
                .map(|v| ui_vertex(Vec2::new(v.pos.x, v.pos.y) * pixels_per_point, Vec2::new(v.uv.x, v.uv.y), v.color.to_array())),
        );
        pass.ui.push_mesh(texture.binding, clip, &vertices, &mesh.indices);
    }
    Ok(())
}
