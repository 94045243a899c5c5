//! Vertex layouts from attribute formats.

use ash::vk;

use crate::backend::vulkan::{VertexAttribute, VertexLayout};

/// Byte size of a vertex attribute format lucerna supports in layouts.
pub fn format_size(format: vk::Format) -> u32 {
    match format {
        vk::Format::R32_SFLOAT | vk::Format::R32_UINT | vk::Format::R8G8B8A8_UNORM => 4,
        vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32_SFLOAT => 12,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        other => panic!("vertex format {other:?} is not supported by VertexLayout::interleaved; build the VertexLayout by hand"),
    }
}

impl VertexLayout {
    /// One interleaved buffer (binding 0) whose attributes are at locations 0, 1, 2… in order,
    /// tightly packed: `interleaved(&[R32G32_SFLOAT, R32G32B32_SFLOAT])` is a `vec2` then a `vec3`.
    pub fn interleaved(formats: &[vk::Format]) -> Self {
        let mut offset = 0;
        let attributes = formats
            .iter()
            .enumerate()
            .map(|(i, &format)| {
                let a = VertexAttribute { location: i as u32, binding: 0, format, offset };
                offset += format_size(format);
                a
            })
            .collect();
        VertexLayout { strides: vec![offset], instance_bindings: Vec::new(), attributes }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_offsets_and_stride() {
        let layout = VertexLayout::interleaved(&[vk::Format::R32G32_SFLOAT, vk::Format::R32G32B32_SFLOAT]);
        assert_eq!(layout.strides, vec![20]);
        assert_eq!(layout.attributes[1].offset, 8);
        assert_eq!(layout.attributes[1].location, 1);
    }
}
