//! Materials: Phong (diffuse colour or map, specular colour or map, shininess) or
//! metallic-roughness ([`MetallicRoughness`]: Cook-Torrance, as glTF's), normal, emissive and
//! ambient-occlusion maps, unlit vertex colour, alpha cut-out and blending.
//! Bound once per group of draws, never per draw.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec4};

use super::resources::Buffer;
use super::texture::Texture;
use crate::backend::batch::{MATERIAL_MAPS, MaterialBinding};
use crate::backend::object::GpuBinding;
use crate::color::linear_rgb;

/// How a material's alpha is used.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AlphaMode {
    /// Alpha ignored.
    #[default]
    Opaque,
    /// Fragments with alpha below the threshold are discarded (foliage, fences).
    Mask(f32),
    /// Blended over what is behind; drawn after opaque draws, back to front.
    Blend,
}

/// Metallic-roughness shading (glTF's): Cook-Torrance with the GGX distribution,
/// height-correlated Smith visibility and Schlick's Fresnel, in place of Phong. The material's
/// diffuse colour and map are the base colour; its specular map, when set, is the
/// metallic-roughness map (roughness in green, metalness in blue, multiplying the factors);
/// `specular` and `shininess` are unused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetallicRoughness {
    /// Metalness, 0 (dielectric: 4 % reflectance) to 1 (metal: the base colour reflects).
    pub metallic: f32,
    /// Perceptual roughness, 0 (mirror; clamped to 0.045) to 1.
    pub roughness: f32,
    /// How much the occlusion map darkens the ambient light (glTF's `strength`).
    pub occlusion_strength: f32,
}

impl MetallicRoughness {
    /// `metallic` and `roughness`, full occlusion strength.
    pub fn new(metallic: f32, roughness: f32) -> Self {
        MetallicRoughness { metallic, roughness, occlusion_strength: 1.0 }
    }
}

/// What a material is made of. Colours are sRGB (as in MTL files and colour pickers).
#[derive(Clone)]
pub struct MaterialDesc {
    /// Diffuse colour (sRGB) and alpha; multiplies the diffuse map and vertex colours.
    pub diffuse: Vec4,
    /// Specular colour (sRGB); multiplies the specular map.
    pub specular: Vec3,
    /// Phong exponent.
    pub shininess: f32,
    /// Diffuse (colour) map, sampled as sRGB.
    pub diffuse_map: Option<Arc<Texture>>,
    /// Specular (data) map, sampled linear.
    pub specular_map: Option<Arc<Texture>>,
    /// Tangent-space normal map (load it with `srgb: false`: it is data), OpenGL convention
    /// (green up; see [`crate::render::tangent`]). Meshes drawn with it need tangents:
    /// [`Model`](crate::scene::Model) makes them, or [`MeshData::compute_tangents`](crate::render::MeshData::compute_tangents).
    /// A texel of (128, 128, 255) is the unperturbed normal.
    pub normal_map: Option<Arc<Texture>>,
    /// Multiplies the normal map's x and y (MTL `-bm`): 0 flattens it, 2 doubles the relief.
    pub normal_scale: f32,
    /// Emissive map (sRGB), multiplied by [`MaterialDesc::emissive`] (set that to white to
    /// show the map as it is). MTL `map_Ke`.
    pub emissive_map: Option<Arc<Texture>>,
    /// Ambient-occlusion map (data, red channel): scales the ambient light only, as baked
    /// occlusion stands for the light that reaches a crease from everywhere.
    pub occlusion_map: Option<Arc<Texture>>,
    /// Alpha handling.
    pub alpha: AlphaMode,
    /// Phong-lit (`true`) or unlit colour (the thesis' "colored").
    pub lit: bool,
    /// Draw back faces too (leaves, cloth, open meshes).
    pub double_sided: bool,
    /// Light the surface gives off itself (sRGB; black: none), added after lighting: no light
    /// or shadow dims it, fog still does. MTL `Ke`.
    pub emissive: Vec3,
    /// Metallic-roughness shading instead of Phong (`None`: Phong).
    pub pbr: Option<MetallicRoughness>,
}

impl Default for MaterialDesc {
    fn default() -> Self {
        MaterialDesc {
            diffuse: Vec4::new(0.8, 0.8, 0.8, 1.0),
            specular: Vec3::splat(0.5),
            shininess: 32.0,
            diffuse_map: None,
            specular_map: None,
            normal_map: None,
            normal_scale: 1.0,
            emissive_map: None,
            occlusion_map: None,
            alpha: AlphaMode::Opaque,
            lit: true,
            double_sided: false,
            emissive: Vec3::ZERO,
            pbr: None,
        }
    }
}

impl MaterialDesc {
    /// Its maps in [`MaterialBinding::maps`] order: diffuse, specular, normal, emissive, occlusion.
    pub(crate) fn maps(&self) -> [Option<&Arc<Texture>>; MATERIAL_MAPS] {
        [&self.diffuse_map, &self.specular_map, &self.normal_map, &self.emissive_map, &self.occlusion_map].map(Option::as_ref)
    }

    /// Checks what the shaders cannot: a finite normal scale. `name` names the material.
    pub(crate) fn check(&self, name: &str) -> crate::Result<()> {
        if !self.normal_scale.is_finite() {
            return Err(crate::Error::InvalidArgument(format!("material {name}: normal_scale {} is not finite", self.normal_scale)));
        }
        if let Some(p) = self.pbr
            && ![p.metallic, p.roughness, p.occlusion_strength].iter().all(|v| v.is_finite())
        {
            return Err(crate::Error::InvalidArgument(format!("material {name}: metallic-roughness parameters {p:?} are not finite")));
        }
        Ok(())
    }

    /// A lit material whose colour is `map` (white diffuse, the default specular).
    pub fn textured(map: Arc<Texture>) -> Self {
        MaterialDesc { diffuse: Vec4::ONE, diffuse_map: Some(map), ..Default::default() }
    }

    /// An unlit material showing vertex colours (times `diffuse`).
    pub fn colored() -> Self {
        MaterialDesc { diffuse: Vec4::ONE, lit: false, ..Default::default() }
    }
}

/// The fragment shader's material block (`shaders/lit.frag`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct MaterialUniforms {
    // The diffuse colour is not here: it is folded into each instance's colour on the CPU
    // (`Material::diffuse`), which saves the fragment stage a load and a multiply.
    pub specular: Vec4,
    /// x alpha cut-off, y 1 = lit, z normal-map scale.
    pub params: Vec4,
    /// rgb linear emitted colour.
    pub emissive: Vec4,
}

impl MaterialUniforms {
    pub fn from_desc(desc: &MaterialDesc) -> Self {
        let cutoff = match desc.alpha {
            AlphaMode::Mask(t) => t.max(1e-4),
            _ => 0.0,
        };
        let specular = match desc.pbr {
            Some(p) => Vec4::new(p.metallic.clamp(0.0, 1.0), p.roughness.clamp(0.0, 1.0), p.occlusion_strength.clamp(0.0, 1.0), 0.0),
            None => linear_rgb(desc.specular).extend(desc.shininess.max(1.0)),
        };
        MaterialUniforms {
            specular,
            params: Vec4::new(cutoff, if desc.lit { 1.0 } else { 0.0 }, desc.normal_scale, 0.0),
            emissive: linear_rgb(desc.emissive.max(Vec3::ZERO)).extend(0.0),
        }
    }
}

/// A material on the GPU: its uniform block, its maps and the backend's binding of them.
pub struct Material {
    pub(crate) binding: MaterialBinding,
    pub(crate) _bind_object: GpuBinding,
    pub(crate) _uniforms: Buffer,
    pub(crate) _textures: Vec<Arc<Texture>>,
    /// Alpha handling.
    pub alpha: AlphaMode,
    /// Back faces drawn.
    pub double_sided: bool,
    /// The diffuse colour, linear, and alpha (each instance's colour is this × its tint).
    pub(crate) diffuse: Vec4,
    /// Which maps it samples, in [`MaterialBinding::maps`] order (what its shader variant shades).
    pub(crate) maps: [bool; MATERIAL_MAPS],
    pub(crate) lit: bool,
    /// Shaded by metallic-roughness.
    pub(crate) pbr: bool,
    /// Its debug name (named in errors about its draws).
    pub(crate) name: String,
    pub(crate) id: u64,
}
