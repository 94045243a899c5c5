//! glTF files on the GPU: [`GltfScene`] uploads a loaded file's meshes, textures and materials
//! once (shared like other assets), and [`GltfScene::instantiate`] adds its node tree to a
//! [`SceneGraph`] as a subtree, with models, lights and cameras attached. [`GltfInstance::animate`]
//! poses the instance at a time of one of the file's animations.
//!
//! Materials are metallic-roughness ([`MetallicRoughness`]): base colour and map, metalness and
//! roughness with their map, normal, occlusion (with its strength) and emissive maps
//! (`KHR_materials_emissive_strength` folded in), alpha modes and double-sidedness, as the file
//! gives them.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{Quat, Vec3, Vec4};

use super::graph::{Lens, LocalTransform, NodeId, SceneGraph};
use super::model::{Model, with_tangents};
use super::transform::Transform;
use crate::asset::gltf::{AnimationData, LightKind, NodeTransform, PbrMaterialData, Projection, Property, TextureRef};
use crate::asset::{Budget, GltfData, GltfOptions, LoadLimits, load_gltf_with};
use crate::color::linear_to_srgb;
use crate::error::{Error, Result};
use crate::render::gfx::canonical;
use crate::render::{Attenuation, Gfx, Light, MaterialDesc, MetallicRoughness, Texture, TextureOptions};

/// A glTF file on the GPU: one [`Model`] per glTF mesh, and the file's data for instancing
/// and animation.
pub struct GltfScene {
    /// The file as loaded (nodes, cameras, lights, animations; its images are on the GPU, and
    /// `images` is empty).
    pub data: GltfData,
    /// One model per glTF mesh (`None` for a mesh with nothing drawable).
    pub models: Vec<Option<Arc<Model>>>,
    /// For each model, the primitive each of its meshes was made from.
    primitives: Vec<Vec<usize>>,
}

/// A glTF scene added to a graph.
#[derive(Debug, Clone)]
pub struct GltfInstance {
    /// The node holding the instance (its transform places the whole file).
    pub root: NodeId,
    /// The graph node of each file node (`None` for nodes outside the instanced scene).
    pub nodes: Vec<Option<NodeId>>,
}

impl GltfScene {
    /// Loads a `.gltf` or `.glb` file as an untrusted file (the default [`GltfOptions`]) and
    /// uploads it, or returns the already loaded one.
    pub fn load(gfx: &Gfx, path: impl AsRef<Path>) -> Result<Arc<GltfScene>> {
        GltfScene::load_with(gfx, path, &GltfOptions::default())
    }

    /// [`GltfScene::load`] with options: where its files may lie, and the load's limits.
    pub fn load_with(gfx: &Gfx, path: impl AsRef<Path>, options: &GltfOptions) -> Result<Arc<GltfScene>> {
        let path = path.as_ref();
        let key = format!("gltf:{}:{options:?}", canonical(path).display());
        gfx.cached(&key, || GltfScene::from_data_within(gfx, &path.display().to_string(), load_gltf_with(path, options)?, &options.limits))
    }

    /// Uploads glTF data loaded earlier; `name` prefixes the GPU objects' names. The images
    /// go to the GPU and leave the CPU: the scene's `data.images` is empty. Textures naming
    /// the same image with the same sampling share one GPU texture; those made stay within the
    /// default [`LoadLimits::decoded_bytes`] (4 bytes a pixel).
    pub fn from_data(gfx: &Gfx, name: &str, data: GltfData) -> Result<GltfScene> {
        GltfScene::from_data_within(gfx, name, data, &LoadLimits::default())
    }

    /// [`GltfScene::from_data`] with the GPU textures it makes within `limits`: 4,096 textures
    /// of one image would otherwise be 4,096 copies of it.
    pub fn from_data_within(gfx: &Gfx, name: &str, mut data: GltfData, limits: &LoadLimits) -> Result<GltfScene> {
        let mut textures = Textures { gfx, data: &data, name, made: HashMap::new(), budget: Budget::new(limits) };
        let mut materials = Vec::new();
        for (i, m) in data.materials.iter().enumerate() {
            let desc = material_desc(m, &mut textures)?;
            materials
                .push((Arc::new(gfx.create_material(&format!("{name}.materials[{i}] ({})", m.name), &desc)?), desc.normal_map.is_some()));
        }
        let default = PbrMaterialData::default();
        let default_desc = material_desc(&default, &mut textures)?;
        let default_material = Arc::new(gfx.create_material(&format!("{name}.default material"), &default_desc)?);
        let (mut models, mut primitives) = (Vec::new(), Vec::new());
        for (m, mesh) in data.meshes.iter().enumerate() {
            let mut model = Model { meshes: Vec::new(), materials: Vec::new(), bounds: None };
            let mut made = Vec::new();
            for (p, primitive) in mesh.primitives.iter().enumerate() {
                if primitive.data.indices.is_empty() {
                    continue;
                }
                made.push(p);
                let (material, normal_mapped) =
                    primitive.material.and_then(|i| materials.get(i)).cloned().unwrap_or((default_material.clone(), false));
                let mesh_name = format!("{name}.meshes[{m}].primitives[{p}] ({})", mesh.name);
                let gpu = gfx.create_mesh(&mesh_name, &*with_tangents(&mesh_name, &primitive.data, normal_mapped)?)?;
                model.bounds = match (model.bounds, gpu.bounds) {
                    (Some(a), Some(b)) => Some(a.union(&b)),
                    (a, b) => a.or(b),
                };
                model.materials.push(material);
                model.meshes.push((gpu, model.materials.len() - 1));
            }
            models.push((!model.meshes.is_empty()).then(|| Arc::new(model)));
            primitives.push(made);
        }
        drop(textures);
        data.images = Vec::new();
        Ok(GltfScene { data, models, primitives })
    }

    /// Adds scene `scene` of the file (its default scene: [`GltfData::default_scene`]) under
    /// `parent`, in a node named `name` that holds it.
    pub fn instantiate(&self, graph: &mut SceneGraph, parent: Option<NodeId>, name: &str, scene: usize) -> Result<GltfInstance> {
        let root = graph.add(parent, name, LocalTransform::Trs(Transform::default()))?;
        let mut nodes = vec![None; self.data.nodes.len()];
        let mut stack: Vec<(usize, NodeId)> = self.data.roots(scene).into_iter().rev().map(|r| (r, root)).collect();
        while let Some((index, parent)) = stack.pop() {
            let node = self.data.nodes.get(index).ok_or_else(|| Error::InvalidArgument(format!("{name}: node {index} does not exist")))?;
            let local = match node.transform {
                NodeTransform::Matrix(m) => LocalTransform::Matrix(m),
                NodeTransform::Trs { translation, rotation, scale } => LocalTransform::Trs(Transform { translation, rotation, scale }),
            };
            let label = if node.name.is_empty() { format!("node {index}") } else { node.name.clone() };
            let id = graph.add(Some(parent), label, local)?;
            let attached = graph.get_mut(id)?;
            attached.model = node.mesh.and_then(|m| self.models.get(m).cloned().flatten()).map(|m| (m, Vec4::ONE));
            attached.light = node.light.and_then(|l| self.data.lights.get(l)).map(light);
            attached.lens = node.camera.and_then(|c| self.data.cameras.get(c)).map(|c| lens(&c.projection));
            nodes[index] = Some(id);
            stack.extend(node.children.iter().rev().map(|&c| (c, id)));
        }
        Ok(GltfInstance { root, nodes })
    }
}

impl GltfInstance {
    /// Deforms every skinned mesh of the instance by its skin's joints as they are now (call
    /// after [`SceneGraph::update`], then update again is not needed: only models change). The
    /// meshes are skinned on the CPU and uploaded anew ([`crate::asset::gltf::skin_mesh`]);
    /// returns how many were. A skin naming a node outside the instance leaves its mesh as it is.
    pub fn skin(&self, gfx: &Gfx, scene: &GltfScene, graph: &mut SceneGraph) -> Result<usize> {
        let mut skinned = 0;
        for (index, node) in scene.data.nodes.iter().enumerate() {
            let (Some(mesh), Some(skin), Some(Some(id))) = (node.mesh, node.skin, self.nodes.get(index)) else { continue };
            let (Some(skin), Some(Some(model)), Some(made)) =
                (scene.data.skins.get(skin), scene.models.get(mesh), scene.primitives.get(mesh))
            else {
                continue;
            };
            let to_mesh_space = graph.get(*id)?.world().inverse();
            let mut joints = Vec::with_capacity(skin.joints.len());
            for (j, &joint) in skin.joints.iter().enumerate() {
                let Some(Some(joint_id)) = self.nodes.get(joint) else { return Ok(skinned) };
                joints.push(
                    to_mesh_space * graph.get(*joint_id)?.world() * skin.inverse_bind.get(j).copied().unwrap_or(glam::Mat4::IDENTITY),
                );
            }
            let source = &scene.data.meshes[mesh];
            let mut posed = Model { meshes: Vec::new(), materials: model.materials.clone(), bounds: None };
            for (slot, &p) in made.iter().enumerate() {
                let primitive = &source.primitives[p];
                let data = match source.skinning.get(p).and_then(Option::as_ref) {
                    Some(weights) => crate::asset::gltf::skin_mesh(&primitive.data, weights, &joints)?,
                    None => primitive.data.clone(),
                };
                let normal_mapped = model.materials.get(model.meshes[slot].1).is_some_and(|m| m.maps[2]);
                let gpu =
                    gfx.create_mesh(&format!("{} (skinned)", primitive.name), &*with_tangents(&primitive.name, &data, normal_mapped)?)?;
                posed.bounds = match (posed.bounds, gpu.bounds) {
                    (Some(a), Some(b)) => Some(a.union(&b)),
                    (a, b) => a.or(b),
                };
                posed.meshes.push((gpu, model.meshes[slot].1));
            }
            let tint = graph.get(*id)?.model.as_ref().map_or(Vec4::ONE, |m| m.1);
            graph.get_mut(*id)?.model = Some((Arc::new(posed), tint));
            skinned += 1;
        }
        Ok(skinned)
    }

    /// Poses the instance at `time` seconds of `animation` (held at its ends): each channel
    /// sets its node's translation, rotation or scale. Morph-target weights are not applied.
    pub fn animate(&self, graph: &mut SceneGraph, animation: &AnimationData, time: f32) -> Result<()> {
        for channel in &animation.channels {
            let Some(Some(id)) = self.nodes.get(channel.node) else { continue };
            let mut t = match graph.get(*id)?.local() {
                LocalTransform::Trs(t) => t,
                LocalTransform::Matrix(m) => {
                    let (scale, rotation, translation) = m.to_scale_rotation_translation();
                    Transform { translation, rotation, scale }
                }
            };
            let v = channel.sample(time);
            match channel.property {
                Property::Translation => t.translation = v.truncate(),
                Property::Rotation => t.rotation = Quat::from_vec4(v).normalize(),
                Property::Scale => t.scale = v.truncate(),
                Property::Weights => continue,
            }
            graph.set_transform(*id, t)?;
        }
        Ok(())
    }
}

/// GPU textures made on first use, one per (image, sampling): textures naming the same image
/// the same way share it.
struct Textures<'a> {
    gfx: &'a Gfx,
    data: &'a GltfData,
    name: &'a str,
    made: HashMap<(usize, TextureOptions), Arc<Texture>>,
    /// What the GPU copies may take.
    budget: Budget,
}

impl Textures<'_> {
    fn get(&mut self, reference: Option<TextureRef>, srgb: bool) -> Result<Option<Arc<Texture>>> {
        let Some(r) = reference else { return Ok(None) };
        let bad = |what: &str| Error::InvalidArgument(format!("{}: textures[{}]: {what}", self.name, r.texture));
        let texture = self.data.textures.get(r.texture).ok_or_else(|| bad("does not exist"))?;
        let s = texture.sampler;
        // lucerna samplers have one wrap mode and one filter: u's, and linear if either is.
        let options = TextureOptions { srgb, mipmaps: s.mipmaps, linear: s.mag_linear || s.min_linear, wrap: s.wrap_s, anisotropy: 1 };
        if let Some(t) = self.made.get(&(texture.image, options)) {
            return Ok(Some(t.clone()));
        }
        let image = self.data.images.get(texture.image).ok_or_else(|| bad("its image does not exist"))?;
        let what = || format!("a {} × {} texture of images[{}] on the GPU", image.width(), image.height(), texture.image);
        self.budget
            .decoded(what, u64::from(image.width()) * u64::from(image.height()) * 4)
            .map_err(|over| over.into_error(Path::new(self.name), format!("textures[{}]", r.texture)))?;
        let made = Arc::new(self.gfx.create_texture(&format!("{}.textures[{}]", self.name, r.texture), image, options)?);
        self.made.insert((texture.image, options), made.clone());
        Ok(Some(made))
    }
}

/// The material a glTF material is drawn with (colours converted from glTF's linear to the
/// sRGB `MaterialDesc` takes).
fn material_desc(m: &PbrMaterialData, textures: &mut Textures<'_>) -> Result<MaterialDesc> {
    Ok(MaterialDesc {
        diffuse: linear_to_srgb(m.base_color.truncate()).extend(m.base_color.w),
        specular: Vec3::ZERO,
        shininess: 1.0,
        diffuse_map: textures.get(m.base_color_texture, true)?,
        specular_map: textures.get(m.metallic_roughness_texture, false)?,
        normal_map: textures.get(m.normal_texture, false)?,
        normal_scale: m.normal_scale,
        emissive: linear_to_srgb(m.emissive),
        emissive_map: textures.get(m.emissive_texture, true)?,
        occlusion_map: textures.get(m.occlusion_texture, false)?,
        alpha: m.alpha,
        lit: true,
        double_sided: m.double_sided,
        pbr: Some(MetallicRoughness { metallic: m.metallic, roughness: m.roughness, occlusion_strength: m.occlusion_strength }),
    })
}

fn light(l: &crate::asset::gltf::LightData) -> Light {
    let falloff = l.range.map_or(Attenuation::Inverse { constant: 1.0, linear: 0.0, quadratic: 1.0 }, Attenuation::Range);
    let light = match l.kind {
        LightKind::Directional => Light::directional(Vec3::NEG_Z),
        LightKind::Point => Light::point(Vec3::ZERO).with_attenuation(falloff),
        LightKind::Spot { inner, outer } => Light::spot(Vec3::ZERO, Vec3::NEG_Z).with_cone(inner, outer).with_attenuation(falloff),
    };
    light.with_color(linear_to_srgb(l.color)).with_intensity(l.intensity)
}

fn lens(p: &Projection) -> Lens {
    match *p {
        Projection::Perspective { yfov, znear, zfar, .. } => Lens::Perspective { fov_y: yfov, near: znear, far: zfar.unwrap_or(1000.0) },
        Projection::Orthographic { xmag, ymag, znear, zfar } => Lens::Orthographic { xmag, ymag, near: znear, far: zfar },
    }
}
