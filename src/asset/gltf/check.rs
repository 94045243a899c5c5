//! Checks the `gltf` crate's validation leaves to the loader, made before any accessor is read:
//! every buffer view lies inside its buffer's bytes, every accessor (and sparse part) inside
//! its view, counts are bounded by the bytes that back them (a declared 10⁹ vertices is refused
//! before anything is allocated), attributes have the types the spec allows, and the node
//! graph is a forest (no cycles, one parent per node).

use gltf::accessor::{DataType, Dimensions};

use super::Located;

/// Most elements an accessor without a buffer view (all zeros, maybe sparse) may declare.
const MAX_VIEWLESS_ELEMENTS: usize = 1 << 24;

/// What the `gltf` crate (1.4) assumes without checking, and panics on: primitive `POSITION`
/// indices name accessors that exist (its validation indexes the array with them), animation
/// channels target nodes that exist with a known path, and each image has a `uri` or a `bufferView` with a `mimeType`. Runs before its validation.
pub(super) fn crate_preconditions(root: &gltf::json::Root) -> Result<(), Located> {
    // Its animation validation checks the samplers but not the channels' targets.
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let at = format!("animations[{a}].channels[{c}].target");
            if channel.target.node.value() >= root.nodes.len() {
                return Err(Located::new(
                    format!("{at}.node"),
                    format!("node {} does not exist (the file has {})", channel.target.node.value(), root.nodes.len()),
                ));
            }
            if !matches!(channel.target.path, gltf::json::validation::Checked::Valid(_)) {
                return Err(Located::new(format!("{at}.path"), "is not translation, rotation, scale or weights"));
            }
        }
    }
    for (i, image) in root.images.iter().enumerate() {
        match (&image.uri, &image.buffer_view, &image.mime_type) {
            (Some(_), _, _) | (None, Some(_), Some(_)) => {}
            (None, Some(_), None) => {
                return Err(Located::new(format!("images[{i}].mimeType"), "an image in a buffer view needs a mimeType"));
            }
            (None, None, _) => return Err(Located::new(format!("images[{i}]"), "has neither a uri nor a bufferView")),
        }
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = primitive.attributes.get(&gltf::json::validation::Checked::Valid(gltf::Semantic::Positions));
            if let Some(index) = position
                && index.value() >= root.accessors.len()
            {
                return Err(Located::new(
                    format!("meshes[{m}].primitives[{p}].attributes.POSITION"),
                    format!("accessor {} does not exist (the file has {})", index.value(), root.accessors.len()),
                ));
            }
        }
    }
    Ok(())
}

/// Buffer views against the buffers' decoded bytes.
pub(super) fn views(document: &gltf::Document, buffers: &[Vec<u8>]) -> Result<(), Located> {
    for view in document.views() {
        let at = format!("bufferViews[{}]", view.index());
        let have = buffers.get(view.buffer().index()).map_or(0, Vec::len);
        let end = view.offset().checked_add(view.length());
        if end.is_none_or(|end| end > have) {
            return Err(Located::new(
                at,
                format!(
                    "bytes {}..{} lie past the end of buffer {} ({have} bytes)",
                    view.offset(),
                    view.offset() as u128 + view.length() as u128,
                    view.buffer().index()
                ),
            ));
        }
        if let Some(stride) = view.stride()
            && !(4..=252).contains(&stride)
        {
            return Err(Located::new(format!("{at}.byteStride"), format!("{stride} is outside 4..=252")));
        }
    }
    Ok(())
}

/// Every accessor against its view (and its sparse parts against theirs).
pub(super) fn accessors(document: &gltf::Document) -> Result<(), Located> {
    for accessor in document.accessors() {
        let at = format!("accessors[{}]", accessor.index());
        let element = accessor.size();
        let count = accessor.count();
        if count == 0 {
            // The spec's minimum; the crate's reader computes `count - 1`.
            return Err(Located::new(format!("{at}.count"), "is 0 (at least 1)"));
        }
        match accessor.view() {
            Some(view) => {
                let stride = view.stride().unwrap_or(element);
                if stride < element {
                    return Err(Located::new(
                        format!("{at}.bufferView"),
                        format!("the view's byteStride {stride} is less than one element ({element} bytes)"),
                    ));
                }
                let needed = (count as u128 - 1) * stride as u128 + element as u128;
                if accessor.offset() as u128 + needed > view.length() as u128 {
                    return Err(Located::new(
                        format!("{at}.count"),
                        format!(
                            "{count} elements of {element} bytes (stride {stride}) from byte {} need {} bytes, but buffer view {} has {}",
                            accessor.offset(),
                            accessor.offset() as u128 + needed,
                            view.index(),
                            view.length()
                        ),
                    ));
                }
            }
            None if count > MAX_VIEWLESS_ELEMENTS => {
                return Err(Located::new(
                    format!("{at}.count"),
                    format!("{count} elements with no buffer view (at most {MAX_VIEWLESS_ELEMENTS})"),
                ));
            }
            None => {}
        }
        if let Some(sparse) = accessor.sparse() {
            let at = format!("{at}.sparse");
            if sparse.count() == 0 {
                return Err(Located::new(format!("{at}.count"), "is 0 (at least 1)"));
            }
            if sparse.count() > count {
                return Err(Located::new(format!("{at}.count"), format!("{} replaced elements in an accessor of {count}", sparse.count())));
            }
            let index_size = match sparse.indices().index_type() {
                gltf::accessor::sparse::IndexType::U8 => 1,
                gltf::accessor::sparse::IndexType::U16 => 2,
                gltf::accessor::sparse::IndexType::U32 => 4,
            };
            let indices = sparse.indices();
            inside(&format!("{at}.indices"), indices.view().length(), indices.offset(), sparse.count(), index_size)?;
            let values = sparse.values();
            inside(&format!("{at}.values"), values.view().length(), values.offset(), sparse.count(), element)?;
        }
    }
    Ok(())
}

/// The sparse indices of `accessor` (read from `buffers`) are all below its count: the
/// reader would write past the element array otherwise.
pub(super) fn sparse_indices(accessor: &gltf::Accessor<'_>, buffers: &[Vec<u8>], at: &str) -> Result<(), Located> {
    let Some(sparse) = accessor.sparse() else { return Ok(()) };
    let indices = sparse.indices();
    let view = indices.view();
    let Some(bytes) = buffers.get(view.buffer().index()) else { return Ok(()) };
    let start = view.offset() + indices.offset();
    let read = |i: usize| -> usize {
        match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => bytes[start + i] as usize,
            gltf::accessor::sparse::IndexType::U16 => u16::from_le_bytes([bytes[start + 2 * i], bytes[start + 2 * i + 1]]) as usize,
            gltf::accessor::sparse::IndexType::U32 => {
                u32::from_le_bytes([bytes[start + 4 * i], bytes[start + 4 * i + 1], bytes[start + 4 * i + 2], bytes[start + 4 * i + 3]])
                    as usize
            }
        }
    };
    match (0..sparse.count()).map(read).find(|&i| i >= accessor.count()) {
        Some(bad) => {
            Err(Located::new(format!("{at}.sparse.indices"), format!("index {bad} is past the accessor's {} elements", accessor.count())))
        }
        None => Ok(()),
    }
}

fn inside(at: &str, view_length: usize, offset: usize, count: usize, size: usize) -> Result<(), Located> {
    let needed = offset as u128 + count as u128 * size as u128;
    if needed > view_length as u128 {
        return Err(Located::new(
            at,
            format!("{count} entries of {size} bytes from byte {offset} need {needed} bytes, but the view has {view_length}"),
        ));
    }
    Ok(())
}

/// `accessor` is one of `types` with one of `dimensions` (what the reader will assume).
pub(super) fn shape(accessor: &gltf::Accessor<'_>, at: &str, types: &[DataType], dimensions: &[Dimensions]) -> Result<(), Located> {
    let (t, d) = (accessor.data_type(), accessor.dimensions());
    if !types.contains(&t) || !dimensions.contains(&d) {
        return Err(Located::new(at, format!("accessor {} is {d:?} of {t:?}, expected {dimensions:?} of {types:?}", accessor.index())));
    }
    Ok(())
}

/// Nodes form a forest: each node is a child at most once, and no node is its own ancestor.
pub(super) fn node_forest(document: &gltf::Document) -> Result<(), Located> {
    let count = document.nodes().len();
    let mut parent = vec![None; count];
    for node in document.nodes() {
        for child in node.children() {
            if let Some(other) = parent[child.index()] {
                return Err(Located::new(
                    format!("nodes[{}].children", node.index()),
                    format!("node {} is already a child of node {other} (a node has one parent)", child.index()),
                ));
            }
            parent[child.index()] = Some(node.index());
        }
    }
    // With one parent each, a cycle is a walk up that meets itself. Walks stop at nodes
    // already known to reach a root, so the whole check is linear in the node count.
    let (unknown, on_walk, rooted) = (0u8, 1u8, 2u8);
    let mut state = vec![unknown; count];
    for start in 0..count {
        let mut walk = Vec::new();
        let mut at = Some(start);
        while let Some(node) = at {
            if state[node] == rooted {
                break;
            }
            if state[node] == on_walk {
                return Err(Located::new(
                    format!("nodes[{node}].children"),
                    format!("node {node} is its own ancestor (the node graph has a cycle)"),
                ));
            }
            state[node] = on_walk;
            walk.push(node);
            at = parent[node];
        }
        for node in walk {
            state[node] = rooted;
        }
    }
    Ok(())
}
