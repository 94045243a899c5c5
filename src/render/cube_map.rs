//! `CubeMap`: six square images around the viewer, sampled by direction: the sky's
//! [`Sky::CubeMap`](crate::render::Sky::CubeMap), and later image-based ambient light. Made
//! from six face images or from one equirectangular (longitude × latitude) panorama.
//!
//! Faces come in the usual skybox order +X (right), −X (left), +Y (top), −Y (bottom), +Z
//! (front), −Z (back), each as seen from inside the cube. Cube maps are laid out left-handed
//! (how Vulkan and GL pick a face and a texel for a direction); lucerna's world is
//! right-handed, so the sky turns z: the front face is what a camera looking down −Z (the
//! default) sees, with +X to its right and every face unmirrored. [`face_at`] is that mapping
//! on the CPU.

use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec3};
use image::RgbaImage;

use super::gfx::Gfx;
use crate::backend::batch::TextureBinding;
use crate::backend::desc::TextureOptions;
use crate::backend::object::{GpuBinding, GpuTexture};
use crate::color::{linear_to_srgb_channel, srgb_to_linear};
use crate::error::{Error, Result};

/// The faces' names, in their order.
pub const FACE_NAMES: [&str; 6] = ["+X (right)", "-X (left)", "+Y (top)", "-Y (bottom)", "+Z (front)", "-Z (back)"];

/// A cube map on the GPU. Share it with `Arc<CubeMap>`.
pub struct CubeMap {
    pub(crate) gpu: GpuTexture,
    pub(crate) binding: GpuBinding,
}

impl CubeMap {
    /// The side of each face in pixels.
    pub fn size(&self) -> u32 {
        self.gpu.width
    }

    /// Mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.gpu.mip_levels
    }

    pub(crate) fn texture_binding(&self) -> TextureBinding {
        TextureBinding { set: self.binding.handle, texture: self.gpu.handle }
    }
}

/// The face and the texture coordinates (0..1, v down) a world direction looks up: the
/// Vulkan/GL face selection, applied to the direction with z turned (see the module docs).
pub fn face_at(direction: Vec3) -> (usize, Vec2) {
    let r = Vec3::new(direction.x, direction.y, -direction.z);
    let a = r.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if r.x >= 0.0 { (0, -r.z, -r.y, a.x) } else { (1, r.z, -r.y, a.x) }
    } else if a.y >= a.z {
        if r.y >= 0.0 { (2, r.x, r.z, a.y) } else { (3, r.x, -r.z, a.y) }
    } else if r.z >= 0.0 {
        (4, r.x, -r.y, a.z)
    } else {
        (5, -r.x, -r.y, a.z)
    };
    (face, Vec2::new(sc / ma + 1.0, tc / ma + 1.0) * 0.5)
}

/// The world direction (not normalised) through texture coordinates `uv` of `face`: the
/// inverse of [`face_at`].
pub fn direction_of(face: usize, uv: Vec2) -> Vec3 {
    let (sc, tc) = (uv.x * 2.0 - 1.0, uv.y * 2.0 - 1.0);
    let r = match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    };
    Vec3::new(r.x, r.y, -r.z)
}

/// Where an equirectangular panorama holds a world direction (0..1, v down): its centre
/// column looks down −Z, u grows toward +X (to the right of that view), v from straight up
/// (0) to straight down (1).
pub fn equirectangular_at(direction: Vec3) -> Vec2 {
    let d = direction.normalize_or(Vec3::NEG_Z);
    Vec2::new(0.5 + d.x.atan2(-d.z) / std::f32::consts::TAU, d.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI)
}

/// Six `size × size` faces cut from an equirectangular panorama (sRGB), each texel the
/// panorama filtered bilinearly in linear light at its centre's direction.
pub fn faces_from_equirectangular(panorama: &RgbaImage, size: u32) -> [RgbaImage; 6] {
    let to_linear: Vec<f32> = (0..=255u8).map(|b| srgb_to_linear(f32::from(b) / 255.0)).collect();
    let (w, h) = (panorama.width() as i64, panorama.height() as i64);
    let texel = |x: i64, y: i64| panorama.get_pixel(x.rem_euclid(w) as u32, y.clamp(0, h - 1) as u32).0;
    let sample = |uv: Vec2| -> [u8; 4] {
        let (fx, fy) = (uv.x * w as f32 - 0.5, uv.y * h as f32 - 0.5);
        let (x0, y0) = (fx.floor() as i64, fy.floor() as i64);
        let (tx, ty) = (fx - fx.floor(), fy - fy.floor());
        let corners = [texel(x0, y0), texel(x0 + 1, y0), texel(x0, y0 + 1), texel(x0 + 1, y0 + 1)];
        let mut out = [0u8; 4];
        for (c, slot) in out.iter_mut().enumerate() {
            let at = |k: usize| {
                let v = corners[k][c];
                if c < 3 { to_linear[v as usize] } else { f32::from(v) / 255.0 }
            };
            let top = at(0) * (1.0 - tx) + at(1) * tx;
            let bottom = at(2) * (1.0 - tx) + at(3) * tx;
            let linear = top * (1.0 - ty) + bottom * ty;
            let encoded = if c < 3 { linear_to_srgb_channel(linear) } else { linear };
            *slot = (encoded * 255.0).round().clamp(0.0, 255.0) as u8;
        }
        out
    };
    std::array::from_fn(|face| {
        RgbaImage::from_fn(size, size, |x, y| {
            let uv = Vec2::new((x as f32 + 0.5) / size as f32, (y as f32 + 0.5) / size as f32);
            image::Rgba(sample(equirectangular_at(direction_of(face, uv))))
        })
    })
}

/// Checks that six faces are square, of one size, 1..=`max` pixels; `what` names them
/// ("cube map sky") in the error, which names the face too.
pub(crate) fn check_faces(what: &str, faces: &[RgbaImage; 6], max: u32) -> Result<()> {
    let size = faces[0].width();
    for (face, image) in FACE_NAMES.iter().zip(faces) {
        if image.width() != image.height() || image.width() != size || size == 0 || size > max {
            return Err(Error::InvalidArgument(format!(
                "{what}: face {face} is {}x{}; every face must be square, 1..={max} pixels, and the size of the first ({size}x{size})",
                image.width(),
                image.height()
            )));
        }
    }
    Ok(())
}

impl Gfx {
    /// A cube map from six square faces of one size, in [`FACE_NAMES`] order (sRGB colour,
    /// mipmapped). A face of another size, or not square, fails naming it.
    pub fn create_cube_map(&self, name: &str, faces: &[RgbaImage; 6]) -> Result<CubeMap> {
        check_faces(&format!("cube map {name}"), faces, 16384)?;
        let size = faces[0].width();
        let bytes: Vec<u8> = faces.iter().flat_map(|f| f.as_raw().iter().copied()).collect();
        let options = TextureOptions { wrap: crate::backend::desc::Wrap::Clamp, ..Default::default() };
        let gpu = self.backend.create_cube_texture(name, size, &bytes, options)?;
        let binding = self.backend.create_atlas_binding(name, &gpu.handle)?;
        Ok(CubeMap { gpu, binding })
    }

    /// Loads six face images (PNG or JPEG; see [`Gfx::create_cube_map`]). A file that cannot
    /// be read or decoded fails naming it.
    pub fn load_cube_map(&self, paths: [&Path; 6]) -> Result<Arc<CubeMap>> {
        let mut images = Vec::with_capacity(6);
        for path in paths {
            images.push(crate::asset::load_image(path)?);
        }
        let faces: [RgbaImage; 6] = images.try_into().map_err(|_| Error::InvalidArgument("cube map: six faces".into()))?;
        Ok(Arc::new(self.create_cube_map(&paths[0].display().to_string(), &faces)?))
    }

    /// Loads an equirectangular panorama (twice as wide as tall) and cuts it into a cube map
    /// with faces of `face_size` pixels (a quarter of its width keeps its detail).
    pub fn load_equirectangular(&self, path: &Path, face_size: u32) -> Result<Arc<CubeMap>> {
        let panorama = crate::asset::load_image(path)?;
        Ok(Arc::new(self.cube_map_from_equirectangular(&path.display().to_string(), &panorama, face_size)?))
    }

    /// [`Gfx::load_equirectangular`] from an image in memory.
    pub fn cube_map_from_equirectangular(&self, name: &str, panorama: &RgbaImage, face_size: u32) -> Result<CubeMap> {
        if panorama.width() != 2 * panorama.height() || panorama.height() == 0 {
            return Err(Error::InvalidArgument(format!(
                "equirectangular image {name} is {}x{}: it must be twice as wide as it is tall",
                panorama.width(),
                panorama.height()
            )));
        }
        if face_size == 0 || face_size > 16384 {
            return Err(Error::InvalidArgument(format!("cube map {name}: face size {face_size} must be 1..=16384")));
        }
        self.create_cube_map(name, &faces_from_equirectangular(panorama, face_size))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_face_is_what_the_default_camera_sees_unmirrored() {
        assert_eq!(face_at(Vec3::NEG_Z), (4, Vec2::splat(0.5)));
        // Right of the view (+X) is right on the face (u up), up (+Y) is the face's top (v 0).
        let (face, uv) = face_at(Vec3::new(0.5, 0.0, -1.0));
        assert_eq!(face, 4);
        assert!(uv.x > 0.5 && (uv.y - 0.5).abs() < 1e-6, "{uv}");
        let (_, uv) = face_at(Vec3::new(0.0, 0.5, -1.0));
        assert!(uv.y < 0.5, "{uv}");
        assert_eq!(face_at(Vec3::X).0, 0);
        assert_eq!(face_at(Vec3::Y).0, 2);
        assert_eq!(face_at(Vec3::Z).0, 5, "behind the default camera: the back face");
        // Turning right to face +X: the right face, the front's right edge continuing its left.
        let (face, uv) = face_at(Vec3::new(1.0, 0.0, -0.9));
        assert_eq!(face, 0);
        assert!(uv.x < 0.1, "{uv}");
    }

    #[test]
    fn directions_and_faces_round_trip() {
        for face in 0..6 {
            for uv in [Vec2::new(0.2, 0.3), Vec2::new(0.9, 0.6), Vec2::splat(0.5)] {
                let (f, back) = face_at(direction_of(face, uv));
                assert_eq!(f, face, "{uv}");
                assert!((back - uv).length() < 1e-5, "face {face}: {uv} came back as {back}");
            }
        }
    }

    #[test]
    fn the_panorama_centre_looks_down_minus_z() {
        let uv = equirectangular_at(Vec3::NEG_Z);
        assert!((uv - Vec2::splat(0.5)).length() < 1e-6, "{uv}");
        assert!((equirectangular_at(Vec3::X).x - 0.75).abs() < 1e-6);
        assert!(equirectangular_at(Vec3::Y).y.abs() < 1e-6);
        // A panorama in two halves, left red and right blue: the front's right half is blue.
        let panorama =
            RgbaImage::from_fn(64, 32, |x, _| if x < 32 { image::Rgba([255, 0, 0, 255]) } else { image::Rgba([0, 0, 255, 255]) });
        let faces = faces_from_equirectangular(&panorama, 8);
        assert_eq!(faces[4].get_pixel(7, 4).0, [0, 0, 255, 255]);
        assert_eq!(faces[4].get_pixel(0, 4).0, [255, 0, 0, 255]);
        assert_eq!(faces[0].get_pixel(4, 4).0, [0, 0, 255, 255], "the right face: u 0.75");
    }
}
