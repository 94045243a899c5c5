//! `Environment`: a sky prefiltered for image-based light ([`crate::render::ibl`]), which lights
//! metallic-roughness materials from every direction: diffuse irradiance and specular
//! reflections blurred by roughness, through the split-sum BRDF table. Made once from six cube
//! faces or an equirectangular panorama (the same inputs as a cube-map [`Sky`](crate::render::Sky));
//! [`Pass::set_environment`](crate::render::Pass::set_environment) uses it for a frame.

use std::path::Path;
use std::sync::Arc;

use image::RgbaImage;

use super::cube_map::faces_from_equirectangular;
use super::gfx::Gfx;
use super::ibl::{brdf_table, prefilter_atlas};
use super::texture::Texture;
use crate::backend::batch::TextureHandle;
use crate::backend::desc::{TextureOptions, Wrap};
use crate::error::{Error, Result};

/// Default height of each prefiltered block (its width is twice that).
pub const DEFAULT_BLOCK_HEIGHT: u32 = 64;

/// A prefiltered environment on the GPU. Share it with `Arc<Environment>`.
pub struct Environment {
    atlas: Texture,
    table: Arc<Texture>,
}

impl Environment {
    /// The atlas's size in pixels (`2h × 7h`, see [`crate::render::ibl`]).
    pub fn atlas_size(&self) -> (u32, u32) {
        self.atlas.size()
    }

    pub(crate) fn handles(&self) -> [TextureHandle; 2] {
        [self.atlas.handle(), self.table.handle()]
    }
}

impl Gfx {
    /// Prefilters six sky faces (sRGB, square, one size, [`FACE_NAMES`](super::cube_map::FACE_NAMES) order) into an
    /// environment with blocks `block_height` pixels high (the split-sum table is made once per
    /// `Gfx` and shared).
    pub fn create_environment(&self, name: &str, faces: &[RgbaImage; 6], block_height: u32) -> Result<Environment> {
        super::cube_map::check_faces(&format!("environment {name}"), faces, 4096)?;
        if !(4..=1024).contains(&block_height) {
            return Err(Error::InvalidArgument(format!("environment {name}: block height {block_height} must be 4..=1024")));
        }
        let atlas = prefilter_atlas(faces, block_height);
        // Repeat: longitude wraps across the seam (the shader keeps latitude inside a block).
        let options = TextureOptions { srgb: true, mipmaps: false, linear: true, wrap: Wrap::Repeat, anisotropy: 1 };
        let atlas = self.create_texture(&format!("{name}.environment atlas"), &atlas, options)?;
        let table = self.cached("ibl:split-sum table", || {
            self.create_texture(
                "split-sum BRDF table",
                &brdf_table(),
                TextureOptions { srgb: false, mipmaps: false, linear: true, wrap: Wrap::Clamp, anisotropy: 1 },
            )
        })?;
        Ok(Environment { atlas, table })
    }

    /// [`Gfx::create_environment`] from an equirectangular panorama (twice as wide as tall),
    /// cut into faces of a quarter of its width (at most 256).
    pub fn environment_from_equirectangular(&self, name: &str, panorama: &RgbaImage, block_height: u32) -> Result<Environment> {
        if panorama.width() != 2 * panorama.height() || panorama.height() == 0 {
            return Err(Error::InvalidArgument(format!(
                "equirectangular image {name} is {}x{}: it must be twice as wide as it is tall",
                panorama.width(),
                panorama.height()
            )));
        }
        let face = (panorama.width() / 4).clamp(1, 256);
        self.create_environment(name, &faces_from_equirectangular(panorama, face), block_height)
    }

    /// The neutral studio environment ([`crate::render::ibl::studio_panorama`]), made once per
    /// `Gfx` and shared.
    pub fn studio_environment(&self) -> Result<Arc<Environment>> {
        self.cached("environment:studio", || {
            self.environment_from_equirectangular("studio", &super::ibl::studio_panorama(128), DEFAULT_BLOCK_HEIGHT)
        })
    }

    /// Loads an equirectangular panorama (PNG or JPEG) as an environment, once per path (the
    /// asset cache: prefiltering is done at the first load only).
    pub fn load_environment(&self, path: impl AsRef<Path>) -> Result<Arc<Environment>> {
        let path = path.as_ref();
        let key = format!("environment:{}", super::gfx::canonical(path).display());
        self.cached(&key, || {
            let panorama = crate::asset::load_image(path)?;
            self.environment_from_equirectangular(&path.display().to_string(), &panorama, DEFAULT_BLOCK_HEIGHT)
        })
    }
}
