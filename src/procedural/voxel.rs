//! Voxel chunks: cubes of block ids, and a mesher that emits only the faces between solid and
//! empty cells, with per-face texture-atlas coordinates. Neighbouring chunks are consulted at
//! the borders, so chunks placed side by side have no seams and no hidden faces.

use glam::{IVec3, Vec2, Vec3};

use crate::render::MeshData;

/// Block id 0 is empty.
pub const AIR: u8 = 0;

/// A `size³` chunk of block ids at a world origin (in blocks).
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// World position of block (0, 0, 0).
    pub origin: IVec3,
    /// Edge length in blocks.
    pub size: usize,
    /// Block ids, x fastest, then y, then z.
    pub blocks: Vec<u8>,
}

impl Chunk {
    /// Fills a chunk from a world function `block(world position) -> id`.
    pub fn generate(origin: IVec3, size: usize, block: impl Fn(IVec3) -> u8) -> Chunk {
        let mut blocks = Vec::with_capacity(size * size * size);
        for z in 0..size as i32 {
            for y in 0..size as i32 {
                for x in 0..size as i32 {
                    blocks.push(block(origin + IVec3::new(x, y, z)));
                }
            }
        }
        Chunk { origin, size, blocks }
    }

    /// The block at local `p`, or `None` outside the chunk.
    pub fn get(&self, p: IVec3) -> Option<u8> {
        let s = self.size as i32;
        if p.cmplt(IVec3::ZERO).any() || p.cmpge(IVec3::splat(s)).any() {
            return None;
        }
        Some(self.blocks[(p.z * s * s + p.y * s + p.x) as usize])
    }
}

/// A square texture atlas of `tiles × tiles` tiles; `tile(block, face)` picks one.
pub struct Atlas<F: Fn(u8, Face) -> u32> {
    /// Tiles per row (and column).
    pub tiles: u32,
    /// Tile index (row-major) for a block id and face.
    pub tile: F,
}

/// Which way a face points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// +Y.
    Top,
    /// −Y.
    Bottom,
    /// ±X or ±Z.
    Side,
}

/// The six face directions: (normal, the two in-face axes, counter-clockwise from outside).
const DIRECTIONS: [(IVec3, Vec3, Vec3); 6] = [
    (IVec3::X, Vec3::NEG_Z, Vec3::Y),
    (IVec3::NEG_X, Vec3::Z, Vec3::Y),
    (IVec3::Y, Vec3::X, Vec3::NEG_Z),
    (IVec3::NEG_Y, Vec3::X, Vec3::Z),
    (IVec3::Z, Vec3::X, Vec3::Y),
    (IVec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
];

/// Meshes a chunk in world coordinates. `outside(world position)` gives the block beyond the
/// chunk's border (the neighbouring chunk's, or the world function's).
pub fn mesh_chunk<F: Fn(u8, Face) -> u32>(chunk: &Chunk, outside: impl Fn(IVec3) -> u8, atlas: &Atlas<F>) -> MeshData {
    let mut mesh = MeshData { normals: Some(Vec::new()), uvs: Some(Vec::new()), ..Default::default() };
    let s = chunk.size as i32;
    let tile_size = 1.0 / atlas.tiles as f32;
    for z in 0..s {
        for y in 0..s {
            for x in 0..s {
                let local = IVec3::new(x, y, z);
                let block = chunk.blocks[(z * s * s + y * s + x) as usize];
                if block == AIR {
                    continue;
                }
                for (normal, u_axis, v_axis) in DIRECTIONS {
                    let n = local + normal;
                    let neighbour = chunk.get(n).unwrap_or_else(|| outside(chunk.origin + n));
                    if neighbour != AIR {
                        continue;
                    }
                    let face = match normal.y {
                        1 => Face::Top,
                        -1 => Face::Bottom,
                        _ => Face::Side,
                    };
                    let tile = (atlas.tile)(block, face);
                    let corner = Vec2::new((tile % atlas.tiles) as f32, (tile / atlas.tiles) as f32) * tile_size;
                    let nf = normal.as_vec3();
                    let center = (chunk.origin + local).as_vec3() + Vec3::splat(0.5) + nf * 0.5;
                    let base = mesh.positions.len() as u32;
                    for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                        mesh.positions.push(center + (u_axis * su + v_axis * sv) * 0.5);
                        mesh.normals.get_or_insert_default().push(nf);
                        // v runs down the image: the tile's top edge is the face's +v edge.
                        let uv = corner + Vec2::new((su + 1.0) * 0.5, (1.0 - sv) * 0.5) * tile_size;
                        mesh.uvs.get_or_insert_default().push(uv);
                    }
                    mesh.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
                }
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atlas() -> Atlas<impl Fn(u8, Face) -> u32> {
        Atlas { tiles: 4, tile: |block: u8, face: Face| u32::from(block) * 3 + face as u32 }
    }

    #[test]
    fn a_filled_chunk_has_only_its_outer_faces() {
        let n = 8;
        let chunk = Chunk::generate(IVec3::ZERO, n, |_| 1);
        let mesh = mesh_chunk(&chunk, |_| AIR, &atlas());
        assert_eq!(mesh.positions.len() / 4, 6 * n * n, "no internal faces");
        assert!(mesh.validate("chunk").is_ok());
        for [a, b, c] in mesh.triangles() {
            let (pa, pb, pc) = (mesh.positions[a as usize], mesh.positions[b as usize], mesh.positions[c as usize]);
            let centre = Vec3::splat(n as f32 / 2.0);
            assert!((pb - pa).cross(pc - pa).dot(pa - centre) > 0.0, "faces point outward");
        }
    }

    #[test]
    fn chunks_side_by_side_have_no_seam_faces() {
        // A slab 4 high spanning exactly the two chunks along X, endless along Z.
        let world = |p: IVec3| u8::from((0..4).contains(&p.y) && (0..16).contains(&p.x));
        let a = Chunk::generate(IVec3::ZERO, 8, world);
        let b = Chunk::generate(IVec3::new(8, 0, 0), 8, world);
        let (ma, mb) = (mesh_chunk(&a, world, &atlas()), mesh_chunk(&b, world, &atlas()));
        // Each chunk shows its top (64), bottom (64) and its outer X side only (Z continues).
        let sides = |m: &MeshData| m.normals.as_ref().map_or(0, |n| n.iter().step_by(4).filter(|n| n.x != 0.0).count());
        assert_eq!(sides(&ma), 4 * 8, "only the −X side of chunk a (the +X side touches chunk b)");
        assert_eq!(sides(&mb), 4 * 8);
        assert_eq!(ma.positions.len() / 4, 64 + 64 + 4 * 8);
    }

    #[test]
    fn atlas_coordinates_stay_inside_the_tile() {
        let chunk = Chunk::generate(IVec3::ZERO, 1, |_| 2);
        let mesh = mesh_chunk(&chunk, |_| AIR, &atlas());
        for (i, uv) in mesh.uvs.iter().flatten().enumerate() {
            let face = i / 4;
            let normal = mesh.normals.as_ref().map_or(Vec3::ZERO, |n| n[face * 4]);
            let kind = if normal.y > 0.5 {
                0
            } else if normal.y < -0.5 {
                1
            } else {
                2
            };
            let tile = 2 * 3 + kind;
            let corner = Vec2::new((tile % 4) as f32, (tile / 4) as f32) * 0.25;
            assert!(
                uv.x >= corner.x - 1e-6 && uv.x <= corner.x + 0.25 + 1e-6 && uv.y >= corner.y - 1e-6 && uv.y <= corner.y + 0.25 + 1e-6,
                "{uv}"
            );
        }
    }
}
