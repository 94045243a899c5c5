//! Polygon triangulation by ear clipping on the polygon's own plane, so concave faces (which a
//! triangle fan gets wrong) become triangles that cover exactly the polygon's area.
//!
//! Small faces (the n-gons models are made of) are clipped here, an ear at a time: simple, and
//! quadratic in the corners. A face of more than [`SMALL_FACE`] corners — a scanned outline, a
//! hostile file's one face of 200,000 — is cut into monotone pieces by a sweep (`monotone.rs`):
//! O(n log n) whatever its shape. (Ear clipping with a z-order hash, as mapbox's earcut does,
//! is fast on most outlines but quadratic on a star, whose ears are long slivers: 9 s for
//! 200,000 corners.)

mod monotone;
mod status;

use glam::{Vec2, Vec3};

/// Most corners a face may have to be clipped here rather than by `earcut`.
pub const SMALL_FACE: usize = 64;

/// Triangulates a simple polygon given by its corners in order. Returns index triples into
/// `points`, with the polygon's own winding. Degenerate input (collinear, self-intersecting)
/// falls back to a fan for whatever ears cannot be found.
pub fn triangulate(points: &[Vec3]) -> Vec<[usize; 3]> {
    let n = points.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    // Newell's method: a robust normal for any planar (or nearly planar) polygon.
    let mut normal = Vec3::ZERO;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        normal += Vec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    let Some(normal) = normal.try_normalize() else {
        return fan(n); // zero area: nothing better to do
    };
    // An orthonormal basis of the plane; projected 2D winding is counter-clockwise.
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let flat: Vec<Vec2> = points.iter().map(|p| Vec2::new(p.dot(u), p.dot(v))).collect();
    if n > SMALL_FACE {
        let wide: Vec<glam::DVec2> = flat.iter().map(|p| p.as_dvec2()).collect();
        return monotone::triangulate(&wide);
    }

    let mut remaining: Vec<usize> = (0..n).collect();
    let mut triangles = Vec::with_capacity(n - 2);
    let mut guard = 0;
    while remaining.len() > 3 && guard < n * n {
        guard += 1;
        let m = remaining.len();
        let ear = (0..m).find(|&k| is_ear(&flat, &remaining, k));
        match ear {
            Some(k) => {
                let (a, b, c) = (remaining[(k + m - 1) % m], remaining[k], remaining[(k + 1) % m]);
                triangles.push([a, b, c]);
                remaining.remove(k);
            }
            None => break,
        }
    }
    if remaining.len() >= 3 {
        // Whatever is left (3 corners, or a degenerate rest): fan it.
        for k in 1..remaining.len() - 1 {
            triangles.push([remaining[0], remaining[k], remaining[k + 1]]);
        }
    }
    triangles
}

fn fan(n: usize) -> Vec<[usize; 3]> {
    (1..n - 1).map(|k| [0, k, k + 1]).collect()
}

fn cross(o: Vec2, a: Vec2, b: Vec2) -> f32 {
    (a - o).perp_dot(b - o)
}

fn is_ear(flat: &[Vec2], remaining: &[usize], k: usize) -> bool {
    let m = remaining.len();
    let (ia, ib, ic) = (remaining[(k + m - 1) % m], remaining[k], remaining[(k + 1) % m]);
    let (a, b, c) = (flat[ia], flat[ib], flat[ic]);
    if cross(a, b, c) <= 0.0 {
        return false; // reflex or degenerate corner
    }
    // No other remaining corner inside (or on the edge of) the candidate triangle.
    remaining.iter().all(|&j| {
        if j == ia || j == ib || j == ic {
            return true;
        }
        let p = flat[j];
        // A corner at the same place as one of the ear's (the two ends of a bridge edge that
        // joins a hole to the outline) does not block it.
        if p == a || p == b || p == c {
            return true;
        }
        !(cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area2(points: &[Vec2]) -> f32 {
        (0..points.len()).map(|i| points[i].perp_dot(points[(i + 1) % points.len()])).sum::<f32>() * 0.5
    }

    #[test]
    fn a_concave_l_shape_is_covered_exactly_with_no_overlap() {
        // An "L": fanning from corner 0 would put a triangle outside the shape.
        let l2 = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)];
        let pts: Vec<Vec3> = l2.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        let tris = triangulate(&pts);
        assert_eq!(tris.len(), 4);
        let mut total = 0.0;
        for t in &tris {
            let tri: Vec<Vec2> = t.iter().map(|&i| pts[i].truncate()).collect();
            let a = area2(&tri);
            assert!(a > 0.0, "every triangle keeps the polygon's counter-clockwise winding: {t:?}");
            total += a;
        }
        assert!((total - 3.0).abs() < 1e-5, "triangles cover the L's area (3) exactly: {total}");
    }

    #[test]
    fn works_on_any_plane_and_keeps_winding() {
        // A concave quad (dart) in the XZ plane, seen from +Y counter-clockwise.
        let pts = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, -0.5), Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 0.0, -2.0)];
        let tris = triangulate(&pts);
        assert_eq!(tris.len(), 2);
        for [a, b, c] in tris {
            let n = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
            assert!(n.y > 0.0, "winding flipped");
        }
    }

    #[test]
    fn a_hole_joined_by_a_bridge_edge_is_left_open() {
        // Outer square 0..4 counter-clockwise, inner square 1..3 clockwise, joined at (0,0)-(1,1).
        let o = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)];
        let h = [(1.0, 1.0), (1.0, 3.0), (3.0, 3.0), (3.0, 1.0)];
        let mut ring: Vec<(f32, f32)> = o.to_vec();
        ring.push(o[0]);
        ring.extend_from_slice(&h);
        ring.push(h[0]);
        let pts: Vec<Vec3> = ring.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        let total: f32 = triangulate(&pts)
            .iter()
            .map(|t| {
                let tri: Vec<Vec2> = t.iter().map(|&i| pts[i].truncate()).collect();
                area2(&tri).abs()
            })
            .sum();
        assert!((total - 12.0).abs() < 1e-4, "16 minus the 4 of the hole: {total}");
    }

    /// Triangles of `points` (on z = 0) checked to keep the winding and to cover exactly the
    /// polygon's area (so none overlaps another or lies outside), with n − 2 of them.
    fn assert_exact_cover(points: &[Vec3], what: &str) {
        let flat: Vec<Vec2> = points.iter().map(|p| p.truncate()).collect();
        let tris = triangulate(points);
        assert_eq!(tris.len(), points.len() - 2, "{what}: a simple polygon of n corners is n - 2 triangles");
        let mut total = 0.0f64;
        for t in &tris {
            // Three corners on one line (an edge split by a corner) make a triangle of no area
            // (or a rounding error's worth either way).
            let a = area2(&t.map(|i| flat[i]));
            assert!(a > -1e-6, "{what}: triangle {t:?} is not counter-clockwise ({a})");
            total += f64::from(a);
        }
        let polygon = f64::from(area2(&flat));
        assert!((total - polygon).abs() < 1e-4 * polygon, "{what}: triangles cover {total}, the polygon {polygon}");
    }

    #[test]
    fn a_large_star_and_a_large_comb_are_covered_exactly() {
        // A star of 20,000 corners alternating between radii 1 and 0.5: every other corner reflex.
        let n = 20_000;
        let star: Vec<Vec3> = (0..n)
            .map(|i| {
                let (s, c) = (std::f32::consts::TAU * i as f32 / n as f32).sin_cos();
                let r = if i % 2 == 0 { 1.0 } else { 0.5 };
                Vec3::new(r * c, r * s, 0.0)
            })
            .collect();
        assert_exact_cover(&star, "star");
        // A comb: a base from (teeth, 0) to (0, 0), then 2,000 teeth of height 10 one unit apart.
        let teeth = 2_000;
        let mut comb = vec![Vec3::new(2.0 * teeth as f32, 0.0, 0.0), Vec3::new(2.0 * teeth as f32, 1.0, 0.0)];
        for k in (0..teeth).rev() {
            let x = 2.0 * k as f32;
            comb.extend([
                Vec3::new(x + 1.5, 1.0, 0.0),
                Vec3::new(x + 1.5, 10.0, 0.0),
                Vec3::new(x + 0.5, 10.0, 0.0),
                Vec3::new(x + 0.5, 1.0, 0.0),
            ]);
        }
        comb.extend([Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 0.0)]);
        assert!(comb.len() > SMALL_FACE);
        assert_exact_cover(&comb, "comb");
        // The same comb seen from below (clockwise on z = 0) keeps its own winding.
        let reversed: Vec<Vec3> = comb.iter().rev().copied().collect();
        for [a, b, c] in triangulate(&reversed) {
            assert!((reversed[b] - reversed[a]).cross(reversed[c] - reversed[a]).z <= 0.0, "winding flipped");
        }
    }

    #[test]
    fn large_and_small_faces_agree_on_the_area() {
        // A concave 64-gon (the clipper here) and the same outline with its edges split (earcut).
        let outline: Vec<Vec3> = (0..64)
            .map(|i| {
                let (s, c) = (std::f32::consts::TAU * i as f32 / 64.0).sin_cos();
                let r = 1.0 + 0.4 * ((i % 4) as f32 - 1.5);
                Vec3::new(r * c, r * s, 0.0)
            })
            .collect();
        let split: Vec<Vec3> =
            (0..128).map(|i| if i % 2 == 0 { outline[i / 2] } else { (outline[i / 2] + outline[(i / 2 + 1) % 64]) * 0.5 }).collect();
        assert_exact_cover(&outline, "64-gon");
        assert_exact_cover(&split, "128-gon");
    }

    #[test]
    fn a_large_hole_joined_by_a_bridge_edge_is_left_open() {
        // As the small case, with 200 corners on each ring: the sweep meets the bridge's
        // repeated points and must still leave the hole uncovered.
        let ring = |r: f32, n: usize, clockwise: bool| -> Vec<Vec3> {
            (0..n)
                .map(|i| {
                    let t = std::f32::consts::TAU * i as f32 / n as f32 * if clockwise { -1.0 } else { 1.0 };
                    Vec3::new(r * t.cos(), r * t.sin(), 0.0)
                })
                .collect()
        };
        let (outer, hole) = (ring(4.0, 200, false), ring(1.0, 200, true));
        let mut pts = outer.clone();
        pts.push(outer[0]);
        pts.extend_from_slice(&hole);
        pts.push(hole[0]);
        assert!(pts.len() > SMALL_FACE);
        let flat: Vec<Vec2> = pts.iter().map(|p| p.truncate()).collect();
        let covered: f32 = triangulate(&pts).iter().map(|t| area2(&t.map(|i| flat[i])).abs()).sum();
        let expected = area2(&outer.iter().map(|p| p.truncate()).collect::<Vec<_>>())
            - area2(&hole.iter().map(|p| p.truncate()).collect::<Vec<_>>()).abs();
        assert!((covered - expected).abs() < 1e-3 * expected, "the ring's area {expected}, covered {covered}");
    }

    #[test]
    fn degenerate_polygons_do_not_hang() {
        let line = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0];
        assert_eq!(triangulate(&line).len(), 2);
        assert!(triangulate(&[Vec3::ZERO, Vec3::X]).is_empty());
    }
}
