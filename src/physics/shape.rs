//! Collision shapes from lucerna's own data: primitives, convex hulls and triangle meshes of
//! [`MeshData`], and heightfields straight from a procedural terrain.

use glam::{Vec2, Vec3};
use rapier3d::prelude::{Array2, ColliderBuilder, SharedShape};

use super::convert::to_rapier;
use crate::error::{Error, Result};
use crate::procedural::TerrainDesc;
use crate::render::{Bounds, MeshData};

/// A collider's shape, in the body's space.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box of these half extents.
    Cuboid(Vec3),
    /// A sphere of this radius.
    Ball(f32),
    /// A capsule along +Y: the half height of its cylinder, its radius.
    Capsule {
        /// Half the length of the straight part.
        half_height: f32,
        /// Radius of the caps and the cylinder.
        radius: f32,
    },
    /// The convex hull of these points.
    ConvexHull(Vec<Vec3>),
    /// These triangles (fixed and kinematic bodies; a dynamic body should use a hull).
    TriMesh {
        /// Vertex positions.
        positions: Vec<Vec3>,
        /// Triangles as indices into `positions`.
        triangles: Vec<[u32; 3]>,
    },
    /// A grid of heights centred on the origin: `rows` along Z, `columns` along X, row-major
    /// (as [`crate::procedural::terrain()`] lays out its vertices), spanning `size`.
    HeightField {
        /// `rows × columns` heights, row after row.
        heights: Vec<f32>,
        /// Heights along Z.
        rows: usize,
        /// Heights along X.
        columns: usize,
        /// World size along X and Z.
        size: Vec2,
    },
}

impl Shape {
    /// The convex hull of a mesh's positions (`name` names it in errors: points all on one
    /// plane have no volume, and no hull a body could rest on).
    pub fn convex_hull(name: &str, mesh: &MeshData) -> Result<Shape> {
        let shape = Shape::ConvexHull(mesh.positions.clone());
        shape.shared(name)?;
        Ok(shape)
    }

    /// A mesh's triangles (strips and lists; lines and points have none: an error naming it).
    pub fn trimesh(name: &str, mesh: &MeshData) -> Result<Shape> {
        if !mesh.topology.is_triangles() {
            return Err(Error::InvalidArgument(format!("{name}: a {:?} mesh has no triangles to collide with", mesh.topology)));
        }
        let triangles = mesh.triangles();
        if triangles.is_empty() {
            return Err(Error::InvalidArgument(format!("{name}: the mesh has no triangles")));
        }
        Ok(Shape::TriMesh { positions: mesh.positions.clone(), triangles })
    }

    /// The heightfield of a terrain built by [`crate::procedural::terrain()`] from `desc`: its
    /// vertices' heights, on the same grid (each cell is split along the other diagonal from
    /// the mesh's strips, so inside a cell the two can differ by the cell's curvature).
    pub fn terrain(desc: &TerrainDesc, mesh: &MeshData) -> Result<Shape> {
        let (columns, rows) = (desc.columns.max(2), desc.rows.max(2));
        if mesh.positions.len() != columns * rows {
            return Err(Error::InvalidArgument(format!(
                "terrain heightfield: the mesh has {} vertices, its {columns} × {rows} description {}",
                mesh.positions.len(),
                columns * rows
            )));
        }
        let heights = mesh.positions.iter().map(|p| p.y).collect();
        Ok(Shape::HeightField { heights, rows, columns, size: desc.size })
    }

    /// Its bounds in its own space.
    pub fn bounds(&self, name: &str) -> Result<Bounds> {
        let aabb = self.shared(name)?.compute_local_aabb();
        Ok(Bounds { min: Vec3::from_array(aabb.mins.to_array()), max: Vec3::from_array(aabb.maxs.to_array()) })
    }

    /// rapier's shape.
    pub(crate) fn shared(&self, name: &str) -> Result<SharedShape> {
        let bad = |why: String| Error::InvalidArgument(format!("{name}: {why}"));
        let finite = |v: f32| v.is_finite() && v > 0.0;
        Ok(match self {
            Shape::Cuboid(half) => {
                if !(finite(half.x) && finite(half.y) && finite(half.z)) {
                    return Err(bad(format!("a cuboid needs positive half extents, not {half}")));
                }
                SharedShape::cuboid(half.x, half.y, half.z)
            }
            Shape::Ball(radius) => {
                if !finite(*radius) {
                    return Err(bad(format!("a ball needs a positive radius, not {radius}")));
                }
                SharedShape::ball(*radius)
            }
            Shape::Capsule { half_height, radius } => {
                if !(finite(*radius) && half_height.is_finite() && *half_height >= 0.0) {
                    return Err(bad(format!("a capsule needs a positive radius and half height, not {radius} and {half_height}")));
                }
                SharedShape::capsule_y(*half_height, *radius)
            }
            Shape::ConvexHull(points) => {
                if !spans_volume(points) {
                    return Err(bad(format!(
                        "{} points have no convex hull with volume (fewer than four, or all on one plane)",
                        points.len()
                    )));
                }
                let points: Vec<_> = points.iter().map(|p| to_rapier(*p)).collect();
                SharedShape::convex_hull(&points)
                    .ok_or_else(|| bad(format!("{} points have no convex hull (fewer than four, or all on one plane)", points.len())))?
            }
            Shape::TriMesh { positions, triangles } => {
                if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i as usize >= positions.len())) {
                    return Err(bad(format!("triangle {t:?} indexes past the {} positions", positions.len())));
                }
                SharedShape::trimesh(positions.iter().map(|p| to_rapier(*p)).collect(), triangles.clone())
                    .map_err(|e| bad(format!("not a usable triangle mesh: {e}")))?
            }
            Shape::HeightField { heights, rows, columns, size } => {
                if *rows < 2 || *columns < 2 || heights.len() != rows * columns {
                    return Err(bad(format!(
                        "a heightfield needs at least 2 × 2 heights, {rows} × {columns} of them; it has {}",
                        heights.len()
                    )));
                }
                if heights.iter().any(|h| !h.is_finite()) || !(finite(size.x) && finite(size.y)) {
                    return Err(bad("heightfield heights and size must be finite (and the size positive)".into()));
                }
                // parry's grid is column-major, rows along Z: element (r, c) at r + c·rows.
                let mut zx = vec![0.0; heights.len()];
                for r in 0..*rows {
                    for c in 0..*columns {
                        zx[r + c * rows] = heights[r * columns + c];
                    }
                }
                SharedShape::heightfield(Array2::new(*rows, *columns, zx), rapier3d::math::Vector::new(size.x, 1.0, size.y))
            }
        })
    }

    /// A collider builder of this shape.
    pub(crate) fn collider(&self, name: &str) -> Result<ColliderBuilder> {
        Ok(ColliderBuilder::new(self.shared(name)?))
    }
}

/// Whether `points` hold four not on one plane (relative to their extent, so tiny meshes count).
fn spans_volume(points: &[Vec3]) -> bool {
    let Some(&a) = points.first() else { return false };
    let far = |from: &dyn Fn(Vec3) -> f32| points.iter().copied().max_by(|p, q| from(*p).total_cmp(&from(*q)));
    let Some(b) = far(&|p| p.distance_squared(a)) else { return false };
    let extent = a.distance(b);
    if extent.is_nan() || extent <= 0.0 {
        return false;
    }
    let axis = (b - a) / extent;
    let off_line = |p: Vec3| (p - a).cross(axis).length();
    let Some(c) = far(&off_line) else { return false };
    let normal = (b - a).cross(c - a);
    if normal.length() <= 1e-6 * extent * extent {
        return false;
    }
    let normal = normal.normalize();
    points.iter().any(|p| (*p - a).dot(normal).abs() > 1e-6 * extent)
}
