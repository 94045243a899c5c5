//! glTF 2.0 loading (`.gltf` with external or base64 buffers, and `.glb`) into CPU data:
//! [`GltfData`] of nodes, scenes, meshes, metallic-roughness materials, decoded images,
//! cameras, `KHR_lights_punctual` lights and animations.
//!
//! Parsing and JSON validation are the `gltf` crate's; lucerna resolves buffers and images
//! itself (`source`: confined to the model's folder, read no further than declared), charges
//! what the file will make to the load's limits before making it (`budget`), and checks every
//! view and accessor against the bytes behind it before reading (`check`), so malformed files
//! fail with [`Error::Gltf`] naming the file and the JSON path instead of panicking or
//! allocating what a count claims; a refused reference is [`Error::Reference`] and a limit
//! passed [`Error::Limit`].

mod animation;
mod budget;
mod check;
mod material;
mod mesh;
mod skin;
mod source;

use std::collections::BTreeSet;
use std::path::Path;

use glam::{Mat4, Quat, Vec3};

pub use animation::{AnimationData, ChannelData, Interpolation, Property};
pub use material::{PbrMaterialData, SamplerData, TextureData, TextureRef};
pub use mesh::GltfMesh;
pub use skin::{SkinData, Skinning, skin_mesh};

use crate::asset::limits::{Budget, LoadLimits, Overrun};
use crate::asset::reference::{Confinement, ReferencePolicy};
use crate::error::{Error, Result};

/// Extensions lucerna maps (others in `extensionsUsed` are ignored with one warning).
pub const SUPPORTED_EXTENSIONS: &[&str] = &["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"];

/// A loaded glTF file on the CPU.
#[derive(Debug, Clone, Default)]
pub struct GltfData {
    /// Every node, indexed as in the file.
    pub nodes: Vec<NodeData>,
    /// Scenes: root nodes each.
    pub scenes: Vec<SceneData>,
    /// The scene to show (the file's `scene`, else the first; 0 when there are none).
    pub default_scene: usize,
    /// Meshes, indexed as in the file.
    pub meshes: Vec<GltfMesh>,
    /// Materials, indexed as in the file.
    pub materials: Vec<PbrMaterialData>,
    /// Textures: an image and how it is sampled.
    pub textures: Vec<TextureData>,
    /// Images, decoded to RGBA8.
    pub images: Vec<image::RgbaImage>,
    /// Cameras.
    pub cameras: Vec<CameraData>,
    /// `KHR_lights_punctual` lights.
    pub lights: Vec<LightData>,
    /// Animations.
    pub animations: Vec<AnimationData>,
    /// Skins: joints and inverse bind matrices.
    pub skins: Vec<SkinData>,
}

/// A scene: the nodes at its top.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneData {
    /// Its name (may be empty).
    pub name: String,
    /// Root node indices.
    pub roots: Vec<usize>,
}

/// A node's transform relative to its parent, as the file gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeTransform {
    /// A matrix (column-major, as in the file).
    Matrix(Mat4),
    /// Translation, rotation, scale (applied scale first).
    Trs {
        /// Translation.
        translation: Vec3,
        /// Rotation (unit quaternion).
        rotation: Quat,
        /// Scale.
        scale: Vec3,
    },
}

impl NodeTransform {
    /// The matrix it stands for.
    pub fn matrix(&self) -> Mat4 {
        match *self {
            NodeTransform::Matrix(m) => m,
            NodeTransform::Trs { translation, rotation, scale } => Mat4::from_scale_rotation_translation(scale, rotation, translation),
        }
    }
}

/// A node of the file's hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeData {
    /// Its name (may be empty).
    pub name: String,
    /// Its transform relative to its parent.
    pub transform: NodeTransform,
    /// Child node indices.
    pub children: Vec<usize>,
    /// The mesh it shows.
    pub mesh: Option<usize>,
    /// The camera it holds (looking down its −Z).
    pub camera: Option<usize>,
    /// The light it holds (shining down its −Z).
    pub light: Option<usize>,
    /// The skin that deforms its mesh.
    pub skin: Option<usize>,
}

/// A camera's projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Perspective.
    Perspective {
        /// Vertical field of view, radians.
        yfov: f32,
        /// Width / height, when the file fixes it.
        aspect: Option<f32>,
        /// Near plane.
        znear: f32,
        /// Far plane (`None`: infinite).
        zfar: Option<f32>,
    },
    /// Orthographic.
    Orthographic {
        /// Half width.
        xmag: f32,
        /// Half height.
        ymag: f32,
        /// Near plane.
        znear: f32,
        /// Far plane.
        zfar: f32,
    },
}

/// A camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraData {
    /// Its name (may be empty).
    pub name: String,
    /// Its lens.
    pub projection: Projection,
}

/// What kind of punctual light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// Parallel light along the node's −Z.
    Directional,
    /// Light from the node's origin.
    Point,
    /// A cone along the node's −Z.
    Spot {
        /// Full-intensity half angle (radians).
        inner: f32,
        /// Zero-intensity half angle (radians).
        outer: f32,
    },
}

/// A `KHR_lights_punctual` light.
#[derive(Debug, Clone, PartialEq)]
pub struct LightData {
    /// Its name (may be empty).
    pub name: String,
    /// Its kind.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Candela (point, spot) or lux (directional).
    pub intensity: f32,
    /// Where it fades to zero (`None`: inverse square, unbounded).
    pub range: Option<f32>,
}

/// A failure inside a file: where (JSON path or GLB chunk), why, and what kind of failure;
/// [`located`] adds the file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Located {
    at: String,
    reason: String,
    kind: Kind,
}

/// What a [`Located`] failure is.
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// The file is malformed or unsupported.
    Malformed,
    /// A reference the load's policy refuses (the reference as written).
    Refused(String),
    /// A limit passed.
    Limit(Overrun),
}

impl Located {
    fn new(at: impl Into<String>, reason: impl Into<String>) -> Self {
        Located { at: at.into(), reason: reason.into(), kind: Kind::Malformed }
    }

    fn refused(at: impl Into<String>, reference: impl Into<String>, reason: impl Into<String>) -> Self {
        Located { at: at.into(), reason: reason.into(), kind: Kind::Refused(reference.into()) }
    }

    fn limit(at: impl Into<String>, over: Overrun) -> Self {
        Located { at: at.into(), reason: over.to_string(), kind: Kind::Limit(over) }
    }
}

fn located(path: &Path) -> impl Fn(Located) -> Error + '_ {
    move |l| match l.kind {
        Kind::Malformed => Error::Gltf { path: path.to_path_buf(), at: l.at, reason: l.reason },
        Kind::Refused(reference) => Error::Reference { model: path.to_path_buf(), at: l.at, reference, reason: l.reason },
        Kind::Limit(over) => over.into_error(path, l.at),
    }
}

/// How to load a glTF file: which files it may name, and how much it may read and make.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct GltfOptions {
    /// Where its buffers and images may lie (default: inside its folder).
    pub references: ReferencePolicy,
    /// Bounds on the load (default [`LoadLimits::default`]).
    pub limits: LoadLimits,
}

/// Loads a `.gltf` or `.glb` file, its buffers and its images, as an untrusted file (the
/// default [`GltfOptions`]).
pub fn load_gltf(path: impl AsRef<Path>) -> Result<GltfData> {
    load_gltf_with(path, &GltfOptions::default())
}

/// [`load_gltf`] with options.
pub fn load_gltf_with(path: impl AsRef<Path>, options: &GltfOptions) -> Result<GltfData> {
    let path = path.as_ref();
    let mut budget = Budget::new(&options.limits);
    let bytes = crate::asset::file::read(path, &mut budget).map_err(|e| match e {
        crate::asset::file::FileError::Io(source) => Error::io(path, source),
        crate::asset::file::FileError::Limit(over) => over.into_error(path, "the file"),
        other => Error::Gltf { path: path.to_path_buf(), at: "the file".into(), reason: other.reason(path) },
    })?;
    let folder = path.parent().unwrap_or(Path::new(""));
    parse(bytes, &Confinement::new(folder, &options.references), &mut budget).map_err(located(path))
}

/// Parses glTF or GLB bytes (within the default [`GltfOptions`]); external files are looked
/// up in `folder` and must lie inside it.
pub fn parse_gltf(name: &str, bytes: &[u8], folder: &Path) -> Result<GltfData> {
    parse_gltf_with(name, bytes, folder, &GltfOptions::default())
}

/// [`parse_gltf`] with options.
pub fn parse_gltf_with(name: &str, bytes: &[u8], folder: &Path, options: &GltfOptions) -> Result<GltfData> {
    let mut budget = Budget::new(&options.limits);
    parse(bytes.to_vec(), &Confinement::new(folder, &options.references), &mut budget).map_err(located(Path::new(name)))
}

fn parse(bytes: Vec<u8>, confinement: &Confinement, budget: &mut Budget) -> Result<GltfData, Located> {
    let (root, mut blob) = split(bytes, budget)?;
    check::crate_preconditions(&root)?;
    let document = &gltf::Document::from_json(root).map_err(parse_error)?;
    warn_unsupported_optional(document);
    let buffers = source::buffers(document, &mut blob, confinement, budget)?;
    check::views(document, &buffers)?;
    check::accessors(document)?;
    check::node_forest(document)?;
    budget::document(document, budget)?;
    let images = source::images(document, &buffers, confinement, budget)?;
    let materials = document.materials().map(|m| material::material(&m)).collect::<Vec<_>>();
    let meshes = document.meshes().map(|m| mesh::mesh(&m, &buffers, &materials)).collect::<Result<Vec<_>, _>>()?;
    let animations = document.animations().map(|a| animation::animation(&a, &buffers)).collect::<Result<Vec<_>, _>>()?;
    let scenes: Vec<SceneData> = document
        .scenes()
        .map(|s| SceneData { name: s.name().unwrap_or_default().to_string(), roots: s.nodes().map(|n| n.index()).collect() })
        .collect();
    Ok(GltfData {
        nodes: document.nodes().map(|n| node(&n)).collect(),
        default_scene: document.default_scene().map_or(0, |s| s.index()),
        scenes,
        meshes,
        materials,
        textures: document.textures().map(|t| material::texture(&t)).collect(),
        images,
        cameras: document.cameras().map(|c| camera(&c)).collect(),
        lights: document.lights().map(|l| l.map(|l| light(&l)).collect()).unwrap_or_default(),
        animations,
        skins: document.skins().map(|s| skin::skin(&s, &buffers)).collect::<Result<_, _>>()?,
    })
}

/// The JSON of a `.gltf` or `.glb` (its parse charged to `budget` first), and a GLB's binary
/// chunk: moved to the front of the file's own bytes, not copied.
fn split(mut bytes: Vec<u8>, budget: &mut Budget) -> Result<(gltf::json::Root, Option<Vec<u8>>), Located> {
    if !bytes.starts_with(b"glTF") {
        budget::json(&bytes, budget)?;
        let root = gltf::json::deserialize::from_slice(&bytes).map_err(|e| parse_error(e.into()))?;
        return Ok((root, None));
    }
    // The gltf crate (1.4.1) subtracts the header's 12 bytes from the length it declares
    // unchecked: a smaller length is refused here first.
    if let Some(length) = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        && length < 12
    {
        return Err(Located::new("GLB", format!("the header declares {length} bytes in all, less than the header's own 12")));
    }
    let (root, bin) = {
        let glb = gltf::binary::Glb::from_slice(&bytes).map_err(parse_error)?;
        budget::json(&glb.json, budget)?;
        let root: gltf::json::Root = gltf::json::deserialize::from_slice(&glb.json).map_err(|e| parse_error(e.into()))?;
        let bin = glb.bin.as_deref().map(|b| (b.as_ptr() as usize - bytes.as_ptr() as usize, b.len()));
        (root, bin)
    };
    let blob = bin.map(|(start, length)| {
        bytes.truncate(start + length);
        bytes.drain(..start);
        bytes
    });
    Ok((root, blob))
}

impl GltfData {
    /// The roots of scene `scene`; with no scenes in the file, every node without a parent.
    pub fn roots(&self, scene: usize) -> Vec<usize> {
        if let Some(s) = self.scenes.get(scene) {
            return s.roots.clone();
        }
        let children: BTreeSet<usize> = self.nodes.iter().flat_map(|n| n.children.iter().copied()).collect();
        (0..self.nodes.len()).filter(|i| !children.contains(i)).collect()
    }

    /// The first node named `name`.
    pub fn node_named(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// World matrices of every node reachable from scene `scene`'s roots (`None` elsewhere).
    pub fn world_matrices(&self, scene: usize) -> Vec<Option<Mat4>> {
        let mut world = vec![None; self.nodes.len()];
        let mut stack: Vec<(usize, Mat4)> = self.roots(scene).into_iter().map(|r| (r, Mat4::IDENTITY)).collect();
        while let Some((i, parent)) = stack.pop() {
            let m = parent * self.nodes[i].transform.matrix();
            world[i] = Some(m);
            stack.extend(self.nodes[i].children.iter().map(|&c| (c, m)));
        }
        world
    }
}

fn parse_error(e: gltf::Error) -> Located {
    match e {
        gltf::Error::Validation(errors) => {
            let more = if errors.len() > 1 { format!(" (and {} more)", errors.len() - 1) } else { String::new() };
            match errors.into_iter().next() {
                Some((path, error)) => Located::new(path.as_str(), format!("{error}{more}")),
                None => Located::new("document", "invalid"),
            }
        }
        gltf::Error::Binary(e) => Located::new("GLB", format!("{e:?}")),
        gltf::Error::Deserialize(e) => Located::new(format!("JSON line {} column {}", e.line(), e.column()), e.to_string()),
        other => Located::new("document", other.to_string()),
    }
}

fn warn_unsupported_optional(document: &gltf::Document) {
    let ignored: Vec<&str> = document.extensions_used().filter(|e| !SUPPORTED_EXTENSIONS.contains(e)).collect();
    if !ignored.is_empty() {
        log::warn!("glTF extensions not supported, ignored (they are optional in this file): {}", ignored.join(", "));
    }
}

fn node(node: &gltf::Node<'_>) -> NodeData {
    let transform = match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => NodeTransform::Matrix(Mat4::from_cols_array_2d(&matrix)),
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => {
            NodeTransform::Trs { translation: translation.into(), rotation: Quat::from_array(rotation).normalize(), scale: scale.into() }
        }
    };
    NodeData {
        name: node.name().unwrap_or_default().to_string(),
        transform,
        children: node.children().map(|c| c.index()).collect(),
        mesh: node.mesh().map(|m| m.index()),
        camera: node.camera().map(|c| c.index()),
        light: node.light().map(|l| l.index()),
        skin: node.skin().map(|s| s.index()),
    }
}

fn camera(camera: &gltf::Camera<'_>) -> CameraData {
    let projection = match camera.projection() {
        gltf::camera::Projection::Perspective(p) => {
            Projection::Perspective { yfov: p.yfov(), aspect: p.aspect_ratio(), znear: p.znear(), zfar: p.zfar() }
        }
        gltf::camera::Projection::Orthographic(o) => {
            Projection::Orthographic { xmag: o.xmag(), ymag: o.ymag(), znear: o.znear(), zfar: o.zfar() }
        }
    };
    CameraData { name: camera.name().unwrap_or_default().to_string(), projection }
}

fn light(light: &gltf::khr_lights_punctual::Light<'_>) -> LightData {
    let kind = match light.kind() {
        gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional,
        gltf::khr_lights_punctual::Kind::Point => LightKind::Point,
        gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            LightKind::Spot { inner: inner_cone_angle, outer: outer_cone_angle }
        }
    };
    LightData {
        name: light.name().unwrap_or_default().to_string(),
        kind,
        color: light.color().into(),
        intensity: light.intensity(),
        range: light.range(),
    }
}
