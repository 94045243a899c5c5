//! glTF metallic-roughness materials and texture samplers as plain data.

use glam::{Vec2, Vec3, Vec4};

use crate::backend::desc::Wrap;
use crate::render::AlphaMode;

/// A texture a material uses: which one, through which `TEXCOORD_n`, and its
/// `KHR_texture_transform` (offset, rotation in radians, scale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureRef {
    /// Index into [`GltfData::textures`](super::GltfData::textures).
    pub texture: usize,
    /// Which texture coordinate set.
    pub tex_coord: u32,
    /// `KHR_texture_transform` offset, rotation and scale (identity when absent).
    pub transform: (Vec2, f32, Vec2),
}

impl TextureRef {
    /// `uv` through the texture transform (scale, then rotate, then offset, as the extension says).
    pub fn transform_uv(&self, uv: Vec2) -> Vec2 {
        let (offset, rotation, scale) = self.transform;
        let (s, c) = rotation.sin_cos();
        let scaled = uv * scale;
        offset + Vec2::new(c * scaled.x + s * scaled.y, -s * scaled.x + c * scaled.y)
    }

    /// Whether the transform is the identity.
    pub fn is_identity(&self) -> bool {
        self.transform == (Vec2::ZERO, 0.0, Vec2::ONE)
    }
}

/// A metallic-roughness material (colours linear, as glTF gives them).
#[derive(Debug, Clone, PartialEq)]
pub struct PbrMaterialData {
    /// Its name (may be empty).
    pub name: String,
    /// Base colour (linear RGB) and alpha.
    pub base_color: Vec4,
    /// Base colour map (sRGB).
    pub base_color_texture: Option<TextureRef>,
    /// Metalness, 0..1.
    pub metallic: f32,
    /// Perceptual roughness, 0..1.
    pub roughness: f32,
    /// Roughness (green) and metalness (blue) map.
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Tangent-space normal map.
    pub normal_texture: Option<TextureRef>,
    /// Scales the normal map's x and y.
    pub normal_scale: f32,
    /// Ambient occlusion (red).
    pub occlusion_texture: Option<TextureRef>,
    /// How much occlusion applies.
    pub occlusion_strength: f32,
    /// Emitted light (linear RGB), `KHR_materials_emissive_strength` folded in.
    pub emissive: Vec3,
    /// Emissive map (sRGB).
    pub emissive_texture: Option<TextureRef>,
    /// Alpha handling.
    pub alpha: AlphaMode,
    /// Both faces drawn (and lit).
    pub double_sided: bool,
}

impl Default for PbrMaterialData {
    /// The spec's default material: white, fully metallic, fully rough, opaque.
    fn default() -> Self {
        PbrMaterialData {
            name: String::new(),
            base_color: Vec4::ONE,
            base_color_texture: None,
            metallic: 1.0,
            roughness: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive: Vec3::ZERO,
            emissive_texture: None,
            alpha: AlphaMode::Opaque,
            double_sided: false,
        }
    }
}

/// How a texture is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerData {
    /// Wrap along u.
    pub wrap_s: Wrap,
    /// Wrap along v.
    pub wrap_t: Wrap,
    /// Linear (`true`) or nearest magnification.
    pub mag_linear: bool,
    /// Linear or nearest minification.
    pub min_linear: bool,
    /// Whether minification uses mipmaps (the filter's `_MIPMAP_` forms, or none given).
    pub mipmaps: bool,
}

impl Default for SamplerData {
    /// What the spec leaves to the implementation: repeat, linear, trilinear.
    fn default() -> Self {
        SamplerData { wrap_s: Wrap::Repeat, wrap_t: Wrap::Repeat, mag_linear: true, min_linear: true, mipmaps: true }
    }
}

/// A texture: an image and its sampler.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureData {
    /// Index into [`GltfData::images`](super::GltfData::images).
    pub image: usize,
    /// How it is sampled.
    pub sampler: SamplerData,
}

pub(super) fn texture(texture: &gltf::Texture<'_>) -> TextureData {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let sampler = texture.sampler();
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
        WrappingMode::ClampToEdge => Wrap::Clamp,
    };
    let (min_linear, mipmaps) = match sampler.min_filter() {
        None => (true, true),
        Some(MinFilter::Nearest) => (false, false),
        Some(MinFilter::Linear) => (true, false),
        Some(MinFilter::NearestMipmapNearest | MinFilter::NearestMipmapLinear) => (false, true),
        Some(MinFilter::LinearMipmapNearest | MinFilter::LinearMipmapLinear) => (true, true),
    };
    TextureData {
        image: texture.source().index(),
        sampler: SamplerData {
            wrap_s: wrap(sampler.wrap_s()),
            wrap_t: wrap(sampler.wrap_t()),
            mag_linear: sampler.mag_filter() != Some(MagFilter::Nearest),
            min_linear,
            mipmaps,
        },
    }
}

fn texture_ref(info: &gltf::texture::Info<'_>) -> TextureRef {
    let transform = info.texture_transform().map_or((Vec2::ZERO, 0.0, Vec2::ONE), |t| (t.offset().into(), t.rotation(), t.scale().into()));
    let tex_coord = info.texture_transform().and_then(|t| t.tex_coord()).unwrap_or(info.tex_coord());
    TextureRef { texture: info.texture().index(), tex_coord, transform }
}

pub(super) fn material(m: &gltf::Material<'_>) -> PbrMaterialData {
    let pbr = m.pbr_metallic_roughness();
    let plain = |texture: gltf::Texture<'_>, tex_coord: u32| TextureRef {
        texture: texture.index(),
        tex_coord,
        transform: (Vec2::ZERO, 0.0, Vec2::ONE),
    };
    PbrMaterialData {
        name: m.name().unwrap_or_default().to_string(),
        base_color: Vec4::from_array(pbr.base_color_factor()),
        base_color_texture: pbr.base_color_texture().as_ref().map(texture_ref),
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        metallic_roughness_texture: pbr.metallic_roughness_texture().as_ref().map(texture_ref),
        normal_texture: m.normal_texture().map(|t| plain(t.texture(), t.tex_coord())),
        normal_scale: m.normal_texture().map_or(1.0, |t| t.scale()),
        occlusion_texture: m.occlusion_texture().map(|t| plain(t.texture(), t.tex_coord())),
        occlusion_strength: m.occlusion_texture().map_or(1.0, |t| t.strength()),
        emissive: Vec3::from_array(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0),
        emissive_texture: m.emissive_texture().as_ref().map(texture_ref),
        alpha: match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask(m.alpha_cutoff().unwrap_or(0.5)),
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        },
        double_sided: m.double_sided(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_transforms_follow_the_extensions_example() {
        // KHR_texture_transform's example: offset (0, 1), rotation 90°, scale 0.5 uses the
        // lower-left quadrant of the image: u in 0..0.5, v in 0.5..1.
        let t = TextureRef { texture: 0, tex_coord: 0, transform: (Vec2::new(0.0, 1.0), std::f32::consts::FRAC_PI_2, Vec2::splat(0.5)) };
        for (uv, expected) in [
            (Vec2::ZERO, Vec2::new(0.0, 1.0)),
            (Vec2::X, Vec2::new(0.0, 0.5)),
            (Vec2::ONE, Vec2::new(0.5, 0.5)),
            (Vec2::Y, Vec2::new(0.5, 1.0)),
        ] {
            assert!((t.transform_uv(uv) - expected).abs().max_element() < 1e-6, "{uv} → {}", t.transform_uv(uv));
        }
    }
}
