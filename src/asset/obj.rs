//! Wavefront OBJ + MTL loading into CPU data: [`ModelData`] of meshes and materials.
//!
//! Parsing is tobj's; lucerna adds what it lacks: faces of four or more corners are ear-clipped
//! on their plane (tobj only fans, which is wrong for concave faces), `l` polylines and `p`
//! point lists of any length, missing normals (smooth, or flat on request), texture paths
//! relative to the `.mtl` with backslashes and spaces, and errors that name the file and line.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use super::file::{self, FileError};
use super::limits::{Budget, LoadLimits};
use super::mtl::Libraries;
use super::reference::{Confinement, ReferencePolicy};
use super::triangulate::triangulate;
use crate::error::{Error, Result};
use crate::render::{MeshData, Topology};

/// How to load an OBJ.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct ObjOptions {
    /// Generate flat (per-face) normals where the file has none; default smooth.
    pub flat_normals: bool,
    /// Where its material libraries and textures may lie (default: inside its folder).
    pub references: ReferencePolicy,
    /// Bounds on the load (default [`LoadLimits::default`]).
    pub limits: LoadLimits,
}

/// A material from an MTL file (colours sRGB, as written in the file).
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialData {
    /// `newmtl` name.
    pub name: String,
    /// `Kd`.
    pub diffuse: Vec3,
    /// `Ks`.
    pub specular: Vec3,
    /// `Ns`.
    pub shininess: f32,
    /// `d` (1 opaque).
    pub alpha: f32,
    /// `map_Kd`, resolved against the MTL's folder.
    pub diffuse_map: Option<PathBuf>,
    /// `map_Ks`, resolved against the MTL's folder.
    pub specular_map: Option<PathBuf>,
    /// `norm` / `map_Bump` / `bump`: a tangent-space normal map.
    pub normal_map: Option<PathBuf>,
    /// The normal map's `-bm` multiplier (1 when absent).
    pub normal_scale: f32,
    /// `Ke` (black when absent).
    pub emissive: Vec3,
    /// `map_Ke`, resolved against the MTL's folder.
    pub emissive_map: Option<PathBuf>,
}

impl Default for MaterialData {
    fn default() -> Self {
        MaterialData {
            name: "default".into(),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::splat(0.2),
            shininess: 32.0,
            alpha: 1.0,
            diffuse_map: None,
            specular_map: None,
            normal_map: None,
            normal_scale: 1.0,
            emissive: Vec3::ZERO,
            emissive_map: None,
        }
    }
}

/// One mesh of a model and the material it uses.
#[derive(Debug, Clone)]
pub struct ModelMesh {
    /// The OBJ object/group name.
    pub name: String,
    /// Its geometry.
    pub data: MeshData,
    /// Index into [`ModelData::materials`].
    pub material: Option<usize>,
}

/// A loaded model file on the CPU.
#[derive(Debug, Clone, Default)]
pub struct ModelData {
    /// Meshes, one per object/group/material and primitive kind.
    pub meshes: Vec<ModelMesh>,
    /// Materials.
    pub materials: Vec<MaterialData>,
}

impl ModelData {
    /// Bounds over every mesh.
    pub fn bounds(&self) -> Option<crate::render::Bounds> {
        self.meshes.iter().filter_map(|m| m.data.bounds()).reduce(|a, b| a.union(&b))
    }
}

/// Bytes one face corner may cost at the peak of a load: its index, tobj's vertex for it with
/// the map entry that makes it unique, and the mesh vertex it becomes. Measured: 118 per corner
/// for a soup of unshared triangles, 85 for a 700 × 700 grid of quads with UVs.
const CORNER_BYTES: u64 = 128;
/// Bytes one `v`, `vt` or `vn` statement may cost once parsed (three floats, and a colour).
const VERTEX_BYTES: u64 = 24;
/// Bytes an `o`, `g` or `usemtl` statement may cost once parsed: a tobj model and the mesh it
/// becomes, empty.
const GROUP_BYTES: u64 = 256;

/// Loads an OBJ file (and its MTL libraries) as an untrusted file: every library and texture
/// it names must lie where `options.references` allows, and the load stays within
/// `options.limits`, its statements counted before any is parsed.
pub fn load_obj(path: impl AsRef<Path>, options: &ObjOptions) -> Result<ModelData> {
    let path = path.as_ref();
    let mut budget = Budget::new(&options.limits);
    let bytes = file::read(path, &mut budget).map_err(|e| match e {
        FileError::Io(source) => Error::io(path, source),
        FileError::Limit(over) => over.into_error(path, "the file"),
        other => model_error(path, None, &other.reason(path)),
    })?;
    let text = super::obj_text::decode(&bytes);
    let census = super::obj_text::census(&text);
    // A file of bare vertices becomes a point per vertex.
    let corners = if census.corners == 0 { census.positions } else { census.corners };
    let bytes = census.vertices * VERTEX_BYTES + corners * CORNER_BYTES + census.groups * GROUP_BYTES;
    let charged = budget.decoded(
        || {
            format!(
                "its {} vertices, {corners} face corners and {} objects, groups and material switches, parsed",
                census.vertices, census.groups
            )
        },
        bytes,
    );
    charged.map_err(|over| over.into_error(path, "the file"))?;
    let text = super::obj_text::points_for_bare_vertices(&text);
    let text = super::obj_text::complete_vertex_colours(&text);
    let text = expand_polylines_and_points(&text);
    let folder = path.parent().unwrap_or(Path::new(""));
    let confinement = Confinement::new(folder, &options.references);
    // tobj's loader is a `Fn`: the libraries and the budget it spends are borrowed per call.
    let state = std::cell::RefCell::new((Libraries::new(path, &confinement, census.mtllibs), budget));
    let load_options = tobj::LoadOptions { single_index: true, triangulate: false, ignore_points: false, ignore_lines: false };
    let mut reader = std::io::BufReader::new(text.as_bytes());
    let loaded = tobj::load_obj_buf(&mut reader, &load_options, |mtl| {
        let (libraries, budget) = &mut *state.borrow_mut();
        libraries.load(mtl, budget)
    });
    let (libraries, mut budget) = state.into_inner();
    let (models, materials) = loaded.map_err(|e| diagnose(path, &text, e))?;
    let materials = match materials {
        Ok(list) => libraries.materials(&list)?,
        Err(tobj::LoadError::OpenFileFailed) => libraries.materials(&[])?, // a failure, or warned: missing
        Err(e) => {
            libraries.materials(&[])?;
            log::warn!("{}: material library: {e}; using default materials", path.display());
            Vec::new()
        }
    };
    // Non-finite numbers parse (as NaN / inf): reject them, naming the line (found only then).
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    if !models.iter().all(|m| finite(&m.mesh.positions) && finite(&m.mesh.normals) && finite(&m.mesh.texcoords)) {
        let (line, what) = first_non_finite_vertex(&text).unwrap_or((0, "a vertex"));
        return Err(model_error(path, (line > 0).then_some(line), &format!("{what} has a non-finite coordinate (nan or inf)")));
    }
    let mut out = ModelData { meshes: Vec::new(), materials };
    for model in &models {
        convert_mesh(path, model, options, &mut out)?;
    }
    if out.meshes.is_empty() {
        return Err(model_error(path, None, "no faces, lines or points"));
    }
    // What the model will make on the GPU: its meshes and the materials they use.
    let mut used: Vec<Option<usize>> = out.meshes.iter().map(|m| m.material).collect();
    used.sort_unstable();
    used.dedup();
    let (meshes, materials) = (out.meshes.len() as u64, used.len() as u64);
    budget
        .objects(|| format!("its {meshes} meshes and the {materials} materials they use"), meshes + materials)
        .map_err(|over| over.into_error(path, "the file"))?;
    Ok(out)
}

fn model_error(path: &Path, line: Option<usize>, reason: &str) -> Error {
    Error::Model { path: path.to_path_buf(), line, reason: reason.to_string() }
}

fn first_non_finite_vertex(text: &str) -> Option<(usize, &'static str)> {
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let what = match words.next() {
            Some("v") => "vertex position",
            Some("vn") => "normal",
            Some("vt") => "texture coordinate",
            _ => continue,
        };
        let lower = line.to_ascii_lowercase();
        if lower.contains("nan") || lower.contains("inf") || lower.contains("#ind") {
            return Some((i + 1, what));
        }
        if words.filter_map(|w| w.parse::<f32>().ok()).any(|v| !v.is_finite()) {
            return Some((i + 1, what));
        }
    }
    None
}

/// tobj reads `l a b c` as a polygon and ignores `p`: rewrite polylines as two-index lines and
/// point lists as one-index lines (which tobj reads as points). Only lines that need it change.
fn expand_polylines_and_points(text: &str) -> std::borrow::Cow<'_, str> {
    let needs = |line: &str| {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("p") => true,
            Some("l") => w.count() > 2,
            _ => false,
        }
    };
    if !text.lines().any(needs) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 256);
    for line in text.lines() {
        if needs(line) {
            let mut w = line.split_whitespace();
            let kind = w.next();
            let refs: Vec<&str> = w.collect();
            if kind == Some("p") {
                for r in &refs {
                    out.push_str("l ");
                    out.push_str(r);
                    out.push('\n');
                }
            } else {
                for pair in refs.windows(2) {
                    out.push_str(&format!("l {} {}\n", pair[0], pair[1]));
                }
            }
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    std::borrow::Cow::Owned(out)
}

/// Finds the line a tobj error is about, by re-reading the statements it concerns.
fn diagnose(path: &Path, text: &str, error: tobj::LoadError) -> Error {
    use tobj::LoadError as E;
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(kind) = words.next() else { continue };
        let numbers = || line.split_whitespace().skip(1).all(|w| w.parse::<f64>().is_ok());
        let bad = match kind {
            "v" => {
                v += 1;
                matches!(error, E::PositionParseError | E::ColorParseError) && (!numbers() || !(3..=7).contains(&words.count()))
            }
            "vt" => {
                vt += 1;
                matches!(error, E::TexcoordParseError) && !numbers()
            }
            "vn" => {
                vn += 1;
                matches!(error, E::NormalParseError) && (!numbers() || words.count() != 3)
            }
            "f" | "l" => words.any(|corner| !corner_ok(corner, v, vt, vn)),
            _ => false,
        };
        if bad {
            return model_error(path, Some(i + 1), &format!("{error}: `{}`", line.trim()));
        }
    }
    model_error(path, None, &error.to_string())
}

/// A face corner `v`, `v/vt`, `v//vn` or `v/vt/vn` whose indices exist (negative: relative).
fn corner_ok(corner: &str, v: i64, vt: i64, vn: i64) -> bool {
    let in_range = |s: &str, count: i64| match s.parse::<i64>() {
        Ok(i) if i > 0 => i <= count,
        Ok(i) if i < 0 => -i <= count,
        _ => false,
    };
    let mut parts = corner.split('/');
    let ok_v = parts.next().is_some_and(|s| in_range(s, v));
    let ok_vt = parts.next().is_none_or(|s| s.is_empty() || in_range(s, vt));
    let ok_vn = parts.next().is_none_or(|s| s.is_empty() || in_range(s, vn));
    ok_v && ok_vt && ok_vn
}

fn convert_mesh(path: &Path, model: &tobj::Model, options: &ObjOptions, out: &mut ModelData) -> Result<()> {
    let m = &model.mesh;
    let n = m.positions.len() / 3;
    let positions: Vec<Vec3> = m.positions.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    let normals = (m.normals.len() == m.positions.len() && n > 0)
        .then(|| m.normals.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2]).try_normalize().unwrap_or(Vec3::Y)).collect::<Vec<_>>());
    // OBJ's v runs up; lucerna's (like Vulkan's images) runs down.
    let uvs =
        (m.texcoords.len() == n * 2 && n > 0).then(|| m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], 1.0 - c[1])).collect::<Vec<_>>());
    let colors = (m.vertex_color.len() == m.positions.len() && n > 0)
        .then(|| m.vertex_color.chunks_exact(3).map(|c| Vec4::new(c[0], c[1], c[2], 1.0)).collect::<Vec<_>>());

    let (mut tris, mut lines, mut points) = (Vec::new(), Vec::new(), Vec::new());
    let arities: Vec<u32> = if m.face_arities.is_empty() { vec![3; m.indices.len() / 3] } else { m.face_arities.clone() };
    let mut start = 0usize;
    for arity in arities {
        let end = start + arity as usize;
        let Some(face) = m.indices.get(start..end) else {
            return Err(model_error(path, None, &format!("object {}: face indices end early", model.name)));
        };
        match arity {
            1 => points.push(face[0]),
            2 => lines.extend_from_slice(face),
            3 => tris.extend_from_slice(face),
            _ => {
                let corners: Vec<Vec3> = face.iter().map(|&i| positions.get(i as usize).copied().unwrap_or(Vec3::ZERO)).collect();
                for [a, b, c] in triangulate(&corners) {
                    tris.extend_from_slice(&[face[a], face[b], face[c]]);
                }
            }
        }
        start = end;
    }
    let base =
        MeshData { positions, normals, colors, uvs, tangents: None, indices: Vec::new(), topology: Topology::Triangles, point_size: 1.0 };
    // Points are drawn 4 pixels wide: visible without hiding the shape they sample.
    let parts = [(tris, Topology::Triangles, 1.0), (lines, Topology::Lines, 1.0), (points, Topology::Points, 4.0)];
    for (indices, topology, point_size) in parts {
        if indices.is_empty() {
            continue;
        }
        let mut data = MeshData { indices, topology, point_size, ..base.clone() };
        if topology == Topology::Triangles && data.normals.is_none() {
            if options.flat_normals { data.compute_flat_normals() } else { data.compute_smooth_normals() }
        }
        data.validate(&format!("{}: object {}", path.display(), model.name))?;
        out.meshes.push(ModelMesh { name: model.name.clone(), data, material: m.material_id.filter(|&i| i < out.materials.len()) });
    }
    Ok(())
}
