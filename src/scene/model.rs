//! `Model`: meshes with their materials, loaded from an OBJ (textures included) or built from
//! `MeshData`; `Entity`: a model placed in the world. Loading the same file twice shares the
//! GPU resources (the context's asset cache, keyed by path and options).

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Mat4, Vec4};

use super::transform::Transform;
use crate::asset::{Budget, LoadLimits, MaterialData, ModelData, ObjOptions, ReferencePolicy, load_obj};
use crate::error::{Error, Result};
use crate::render::gfx::canonical;
use crate::render::texture::TextureAlpha;
use crate::render::{AlphaMode, Bounds, Gfx, Material, MaterialDesc, Mesh, MeshData, Pass, Texture, TextureOptions};

/// How to load a model.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct ModelOptions {
    /// Flat normals where the file has none (default smooth).
    pub flat_normals: bool,
    /// A diffuse map for materials that have none (e.g. Spot ships a texture but no .mtl):
    /// the app's own choice, read wherever it is.
    pub diffuse_map: Option<PathBuf>,
    /// Where the file's material libraries and textures may lie (default: inside its folder).
    pub references: ReferencePolicy,
    /// Bounds on the load, textures included (default [`LoadLimits::default`]).
    pub limits: LoadLimits,
}

/// Meshes and the materials they use, on the GPU.
pub struct Model {
    /// `(mesh, index into materials)`.
    pub meshes: Vec<(Mesh, usize)>,
    /// Materials (at least one).
    pub materials: Vec<Arc<Material>>,
    /// Bounds over every mesh.
    pub bounds: Option<Bounds>,
}

impl Model {
    /// Loads an OBJ file (and its materials and textures), or returns the already loaded one.
    pub fn load(gfx: &Gfx, path: impl AsRef<Path>) -> Result<Arc<Model>> {
        Model::load_with(gfx, path, &ModelOptions::default())
    }

    /// [`Model::load`] with options.
    pub fn load_with(gfx: &Gfx, path: impl AsRef<Path>, options: &ModelOptions) -> Result<Arc<Model>> {
        let path = path.as_ref();
        let key = format!("model:{}:{options:?}", canonical(path).display());
        gfx.cached(&key, || {
            let obj = ObjOptions { flat_normals: options.flat_normals, references: options.references.clone(), limits: options.limits };
            let data = load_obj(path, &obj)?;
            Model::from_data(gfx, &path.display().to_string(), &data, options)
        })
    }

    /// Uploads model data loaded earlier, its textures read within `options.limits`. Only the
    /// materials some mesh uses are made (a library may hold thousands).
    pub fn from_data(gfx: &Gfx, name: &str, data: &ModelData, options: &ModelOptions) -> Result<Model> {
        let mut budget = Budget::new(&options.limits);
        // Each mesh's material: its own (made on first use), or the default one.
        let mut made: Vec<Option<usize>> = vec![None; data.materials.len() + 1];
        let default = MaterialData::default();
        let mut materials = Vec::new();
        let mut meshes = Vec::new();
        for (i, mesh) in data.meshes.iter().enumerate() {
            let source = mesh.material.filter(|&m| m < data.materials.len()).unwrap_or(data.materials.len());
            let material = match made[source] {
                Some(index) => index,
                None => {
                    let (label, m) = match data.materials.get(source) {
                        Some(m) => (format!("{name}.material {source} ({})", m.name), m),
                        None => (format!("{name}.default material"), &default),
                    };
                    materials.push(Arc::new(upload_material(gfx, &label, m, options, &mut budget)?));
                    made[source] = Some(materials.len() - 1);
                    materials.len() - 1
                }
            };
            let mesh_name = format!("{name}.mesh {i} ({})", mesh.name);
            let normal_mapped = materials.get(material).is_some_and(|m| m.maps[2]);
            let gpu = gfx.create_mesh(&mesh_name, &*with_tangents(&mesh_name, &mesh.data, normal_mapped)?)?;
            meshes.push((gpu, material));
        }
        Ok(Model { meshes, materials, bounds: data.bounds() })
    }

    /// A model of one mesh and one material (shared like a loaded one: `Arc<Model>`, which
    /// entities hold).
    /// A normal-mapped material gets tangents made for the mesh where it has none.
    #[track_caller]
    pub fn from_mesh(gfx: &Gfx, name: &str, data: &MeshData, material: &MaterialDesc) -> Result<Arc<Model>> {
        let mesh = gfx.create_mesh(name, &*with_tangents(name, data, material.normal_map.is_some())?)?;
        let material = Arc::new(gfx.create_material(&format!("{name}.material"), material)?);
        Ok(Arc::new(Model { bounds: mesh.bounds, meshes: vec![(mesh, 0)], materials: vec![material] }))
    }

    /// Queues every mesh at `transform` (instanced with other draws of the same model).
    pub fn draw(&self, pass: &mut Pass<'_>, transform: Mat4) {
        self.draw_tinted(pass, transform, Vec4::ONE);
    }

    /// [`Model::draw`] in a colour of its own: `tint` (sRGB, alpha) multiplies every material's
    /// colour for this copy only; copies in different tints are still one instanced draw.
    pub fn draw_tinted(&self, pass: &mut Pass<'_>, transform: Mat4, tint: Vec4) {
        self.draw_linear(pass, transform, crate::color::linear_rgba(tint));
    }

    /// [`Model::draw_tinted`] with the tint already linear.
    pub(crate) fn draw_linear(&self, pass: &mut Pass<'_>, transform: Mat4, linear_tint: Vec4) {
        for (mesh, material) in &self.meshes {
            if let Some(material) = self.materials.get(*material) {
                pass.draw_mesh_linear(mesh, material, transform, linear_tint);
            }
        }
    }
}

/// A model placed in the world, in a colour of its own.
#[derive(Clone)]
pub struct Entity {
    /// What is drawn (shared between entities).
    pub model: Arc<Model>,
    /// Where.
    pub transform: Transform,
    /// Multiplies the model's colours (sRGB, alpha); white leaves them as they are.
    tint: Vec4,
    /// `tint` as the shaders take it, converted when it is set rather than every frame.
    linear_tint: Vec4,
}

impl Entity {
    /// `model` at `transform`, untinted.
    pub fn new(model: Arc<Model>, transform: Transform) -> Self {
        Entity { model, transform, tint: Vec4::ONE, linear_tint: Vec4::ONE }
    }

    /// The same entity tinted `tint` (sRGB, alpha).
    pub fn with_tint(mut self, tint: Vec4) -> Self {
        self.set_tint(tint);
        self
    }

    /// The tint (sRGB, alpha) that multiplies the model's colours; white leaves them as they are.
    pub fn tint(&self) -> Vec4 {
        self.tint
    }

    /// Sets the tint (sRGB, alpha).
    pub fn set_tint(&mut self, tint: Vec4) {
        self.tint = tint;
        self.linear_tint = crate::color::linear_rgba(tint);
    }

    /// Queues the entity's draws.
    pub fn draw(&self, pass: &mut Pass<'_>) {
        self.model.draw_linear(pass, self.transform.matrix(), self.linear_tint);
    }
}

/// `data`, with MikkTSpace tangents added when a normal map needs them and it has none
/// (borrowed as it is otherwise). A mesh that cannot have them fails naming it.
pub(crate) fn with_tangents<'a>(name: &str, data: &'a MeshData, normal_mapped: bool) -> Result<Cow<'a, MeshData>> {
    if !normal_mapped || data.tangents.is_some() || !data.topology.is_triangles() {
        return Ok(Cow::Borrowed(data));
    }
    let mut data = data.clone();
    data.compute_tangents().map_err(|e| Error::InvalidArgument(format!("mesh {name} has a normal-mapped material, but {e}")))?;
    Ok(Cow::Owned(data))
}

/// A texture file, shared with every other user of the same file; `None` (with a warning
/// naming the file) when it cannot be read or decoded, so the model still loads. Passing a
/// limit of the load is an error.
fn texture(gfx: &Gfx, path: Option<&Path>, srgb: bool, budget: &mut Budget) -> Result<Option<Arc<Texture>>> {
    let Some(path) = path else { return Ok(None) };
    match gfx.load_texture_within(path, TextureOptions { srgb, ..Default::default() }, budget) {
        Ok(t) => Ok(Some(t)),
        Err(e @ Error::Limit { .. }) => Err(e),
        Err(e) => {
            log::warn!("texture {}: {e}; using a neutral texture", path.display());
            Ok(None)
        }
    }
}

fn upload_material(gfx: &Gfx, name: &str, m: &MaterialData, options: &ModelOptions, budget: &mut Budget) -> Result<Material> {
    let diffuse_path = m.diffuse_map.clone().or_else(|| options.diffuse_map.clone());
    let diffuse = texture(gfx, diffuse_path.as_deref(), true, budget)?;
    let specular = texture(gfx, m.specular_map.as_deref(), false, budget)?;
    let normal = texture(gfx, m.normal_map.as_deref(), false, budget)?;
    let emissive_map = texture(gfx, m.emissive_map.as_deref(), true, budget)?;
    let alpha = match diffuse.as_ref().map(|t| t.alpha) {
        _ if m.alpha < 1.0 => AlphaMode::Blend,
        Some(TextureAlpha::Translucent) => AlphaMode::Blend,
        Some(TextureAlpha::CutOut) => AlphaMode::Mask(0.5),
        _ => AlphaMode::Opaque,
    };
    // A diffuse map replaces Kd's colour in most exporters' intent; keep Kd only untextured.
    let diffuse_color = if diffuse.is_some() { Vec4::new(1.0, 1.0, 1.0, m.alpha) } else { m.diffuse.extend(m.alpha) };
    gfx.create_material(
        name,
        &MaterialDesc {
            diffuse: diffuse_color,
            specular: m.specular,
            shininess: m.shininess,
            diffuse_map: diffuse,
            specular_map: specular,
            normal_map: normal,
            normal_scale: m.normal_scale,
            // map_Ke with a black (or no) Ke: the map is meant to show.
            emissive: if emissive_map.is_some() && m.emissive == glam::Vec3::ZERO { glam::Vec3::ONE } else { m.emissive },
            emissive_map,
            occlusion_map: None,
            alpha,
            lit: true,
            double_sided: alpha != AlphaMode::Opaque,
            pbr: None,
        },
    )
}
