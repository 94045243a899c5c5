//! What a glTF load will allocate, charged to its [`Budget`] before it does: the JSON's parsed
//! form (from a scan of the text, before it is parsed), then the objects the file makes and the
//! vertices, indices, keys and matrices it decodes (from the document, before any accessor is
//! read). A small file can ask for a great deal — 4096 primitives drawing one 16M-vertex
//! accessor, 16M indices of one triangle shaded flat, a million empty nodes — and is refused
//! here with the limit it passes instead of exhausting the machine.

use gltf::mesh::Mode;

use super::Located;
use crate::asset::limits::Budget;

/// Bytes one JSON object may take once parsed: the largest `gltf::json` type lucerna reads
/// (a node, an accessor, a material; checked by a test), rounded up.
const JSON_OBJECT_BYTES: u64 = 512;
/// Bytes one array element may take once parsed (an index, a float, a pointer).
const JSON_ELEMENT_BYTES: u64 = 8;

/// Charges what parsing `json` will allocate: [`JSON_OBJECT_BYTES`] per `{` and
/// [`JSON_ELEMENT_BYTES`] per `,` outside strings (strings cost about their own size, which
/// the file already did).
pub(super) fn json(json: &[u8], budget: &mut Budget) -> Result<(), Located> {
    let (mut objects, mut elements) = (0u64, 0u64);
    let (mut in_string, mut escaped) = (false, false);
    for &b in json {
        if in_string {
            match b {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'{' => objects += 1,
            b',' => elements += 1,
            _ => {}
        }
    }
    let what = || format!("the JSON's {objects} objects and {elements} elements, parsed");
    budget.decoded(what, objects * JSON_OBJECT_BYTES + elements * JSON_ELEMENT_BYTES).map_err(|o| Located::limit("JSON", o))
}

/// Charges the objects the document makes (primitives, materials, textures, animation channels,
/// skins) and the bytes its meshes, animations and skins decode to.
pub(super) fn document(document: &gltf::Document, budget: &mut Budget) -> Result<(), Located> {
    let primitives: u64 = document.meshes().map(|m| m.primitives().len() as u64).sum();
    let channels: u64 = document.animations().map(|a| a.channels().count() as u64).sum();
    let objects = primitives + (document.materials().len() + document.textures().len() + document.skins().len()) as u64 + channels;
    let what = || {
        format!(
            "{primitives} primitives, {} materials, {} textures and {channels} animation channels",
            document.materials().len(),
            document.textures().len()
        )
    };
    budget.objects(what, objects).map_err(|o| Located::limit("document", o))?;
    for mesh in document.meshes() {
        for p in mesh.primitives() {
            let at = format!("meshes[{}].primitives[{}]", mesh.index(), p.index());
            let bytes = primitive_bytes(&p);
            budget.decoded(|| format!("its vertices and indices ({bytes} bytes)"), bytes).map_err(|o| Located::limit(&at, o))?;
        }
    }
    for animation in document.animations() {
        for channel in animation.channels() {
            let at = format!("animations[{}].channels[{}]", animation.index(), channel.index());
            let sampler = channel.sampler();
            // Times as f32, values as Vec4 (three per key for cubic splines, within the count).
            let bytes = sampler.input().count() as u64 * 4 + sampler.output().count() as u64 * 16;
            budget.decoded(|| format!("its keys ({bytes} bytes)"), bytes).map_err(|o| Located::limit(&at, o))?;
        }
    }
    for skin in document.skins() {
        let at = format!("skins[{}]", skin.index());
        let joints = skin.joints().len() as u64;
        let matrices = skin.inverse_bind_matrices().map_or(joints, |a| a.count() as u64);
        let bytes = matrices * 64 + joints * 8;
        budget.decoded(|| format!("its joints and matrices ({bytes} bytes)"), bytes).map_err(|o| Located::limit(&at, o))?;
    }
    Ok(())
}

/// Bytes a primitive decodes to at most, as [`MeshData`](crate::render::MeshData) and skinning:
/// its vertices (more when flat shading unshares them: one per triangle corner) and indices
/// (three per triangle when a fan becomes a list).
fn primitive_bytes(p: &gltf::Primitive<'_>) -> u64 {
    let count = |semantic: gltf::Semantic| p.get(&semantic).map_or(0, |a| a.count() as u64);
    let vertices = count(gltf::Semantic::Positions);
    let indices = p.indices().map_or(vertices, |a| a.count() as u64);
    let corners = match p.mode() {
        Mode::Triangles => indices / 3 * 3,
        Mode::TriangleStrip | Mode::TriangleFan => indices.saturating_sub(2) * 3,
        _ => indices,
    };
    let triangles = matches!(p.mode(), Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan);
    let flat = triangles && p.get(&gltf::Semantic::Normals).is_none();
    let vertices_out = if flat { corners.max(vertices) } else { vertices };
    let indices_out = if p.mode() == Mode::TriangleFan || flat { corners } else { indices + 1 };
    let has = |semantic: gltf::Semantic| p.get(&semantic).is_some();
    // Position and normal (made when absent), and what else the primitive carries.
    let mut vertex = 12 + 12;
    vertex += if p.attributes().any(|(s, _)| matches!(s, gltf::Semantic::TexCoords(_))) { 8 } else { 0 };
    vertex += if has(gltf::Semantic::Colors(0)) { 16 } else { 0 };
    vertex += if has(gltf::Semantic::Tangents) { 16 } else { 0 };
    vertex += if has(gltf::Semantic::Joints(0)) { 8 + 16 } else { 0 };
    vertices_out * vertex + indices_out * 4
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::LoadLimits;

    #[test]
    fn parsed_json_types_fit_the_per_object_charge() {
        use gltf::json;
        let sizes = [
            ("Node", size_of::<json::Node>()),
            ("Accessor", size_of::<json::Accessor>()),
            ("Material", size_of::<json::Material>()),
            ("Mesh", size_of::<json::Mesh>()),
            ("Primitive", size_of::<json::mesh::Primitive>()),
            ("Texture", size_of::<json::Texture>()),
            ("Image", size_of::<json::Image>()),
            ("Animation", size_of::<json::Animation>()),
            ("Channel", size_of::<json::animation::Channel>()),
            ("Sampler", size_of::<json::animation::Sampler>()),
            ("Skin", size_of::<json::Skin>()),
            ("Camera", size_of::<json::Camera>()),
            ("Buffer", size_of::<json::Buffer>()),
            ("View", size_of::<json::buffer::View>()),
        ];
        for (name, size) in sizes {
            assert!(size as u64 <= JSON_OBJECT_BYTES, "gltf::json::{name} is {size} bytes, more than the {JSON_OBJECT_BYTES} charged");
        }
    }

    #[test]
    fn json_objects_and_elements_are_counted_outside_strings() {
        // Two objects and three elements: the braces and commas in the string do not count.
        let text = br#"{"a": [1, 2], "name": "{,{,\",{"}, {}"#.as_slice();
        let exactly = 2 * JSON_OBJECT_BYTES + 3 * JSON_ELEMENT_BYTES;
        assert!(json(text, &mut Budget::new(&LoadLimits { decoded_bytes: exactly, ..Default::default() })).is_ok());
        assert!(json(text, &mut Budget::new(&LoadLimits { decoded_bytes: exactly - 1, ..Default::default() })).is_err());
        let e = json(&b"{},".repeat(1000), &mut Budget::new(&LoadLimits { decoded_bytes: 1000, ..Default::default() })).unwrap_err();
        assert!(e.at == "JSON" && e.reason.contains("1000 objects and 1000 elements"), "{e:?}");
    }
}
