//! Triangulation of large polygons in O(n log n): the polygon is cut into y-monotone pieces
//! by a sweep from top to bottom (de Berg et al., *Computational Geometry*, chapter 3: each
//! split and merge vertex gets a diagonal to the nearest vertex the sweep has seen between it
//! and the edge to its left), then each piece is triangulated in linear time with a stack.
//!
//! Vertices are ordered by (y descending, x ascending, index), so equal coordinates (horizontal
//! edges, repeated points) have a consistent order. Nothing here assumes the polygon is simple
//! for termination: the sweep status ends on any order (see [`super::status`]), the pieces are
//! traced through a permutation of half-edges (every walk closes), and the stack algorithm pops
//! what it pushed. A self-intersecting face yields triangles of no particular meaning, in
//! O(n log n) all the same.

use std::cmp::Ordering;

use glam::DVec2;

use super::status::Status;

/// Triangles (index triples into `points`, counter-clockwise) of the polygon `points`, whose
/// corners run counter-clockwise.
pub(super) fn triangulate(points: &[DVec2]) -> Vec<[usize; 3]> {
    let n = points.len();
    if n < 3 {
        return Vec::new();
    }
    let order = sweep_order(points);
    let mut rank = vec![0usize; n];
    for (r, &v) in order.iter().enumerate() {
        rank[v] = r;
    }
    let diagonals = monotone_diagonals(points, &order, &rank);
    let mut triangles = Vec::with_capacity(n - 2);
    for piece in pieces(points, n, &diagonals) {
        triangulate_monotone(points, &rank, &piece, &mut triangles);
    }
    triangles
}

/// Vertex indices from the top of the sweep to its bottom.
fn sweep_order(points: &[DVec2]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_unstable_by(|&a, &b| above(points, a, b));
    order
}

/// `a` before `b` in the sweep (`Less`): higher, or as high and further left, or the same point
/// and first in the polygon.
fn above(points: &[DVec2], a: usize, b: usize) -> Ordering {
    let (p, q) = (points[a], points[b]);
    q.y.total_cmp(&p.y).then(p.x.total_cmp(&q.x)).then(a.cmp(&b))
}

/// Twice the signed area of `a b c`: positive when they turn counter-clockwise.
fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Start,
    Split,
    End,
    Merge,
    /// On the left boundary (the interior to its right): the polygon runs down through it.
    LeftRegular,
    RightRegular,
}

/// The diagonals that cut the polygon into y-monotone pieces.
fn monotone_diagonals(points: &[DVec2], order: &[usize], rank: &[usize]) -> Vec<(usize, usize)> {
    let n = points.len();
    let prev = |v: usize| (v + n - 1) % n;
    let next = |v: usize| (v + 1) % n;
    let kind = |v: usize| {
        let (u, w) = (prev(v), next(v));
        let (u_below, w_below) = (rank[u] > rank[v], rank[w] > rank[v]);
        let convex = orient(points[u], points[v], points[w]) >= 0.0;
        match (u_below, w_below) {
            (true, true) if convex => Kind::Start,
            (true, true) => Kind::Split,
            (false, false) if convex => Kind::End,
            (false, false) => Kind::Merge,
            (false, true) => Kind::LeftRegular,
            (true, false) => Kind::RightRegular,
        }
    };
    let kinds: Vec<Kind> = (0..n).map(kind).collect();
    // Edge e runs from vertex e to vertex e + 1.
    let mut status = Status::new(n);
    let mut helper: Vec<Option<usize>> = vec![None; n];
    let mut diagonals = Vec::new();
    // Where edge e crosses the horizontal line through p (a horizontal edge: at p, clamped).
    let x_at = |e: usize, p: DVec2| {
        let (a, b) = (points[e], points[next(e)]);
        if a.y == b.y {
            return p.x.clamp(a.x.min(b.x), a.x.max(b.x));
        }
        let t = ((p.y - a.y) / (b.y - a.y)).clamp(0.0, 1.0);
        a.x + t * (b.x - a.x)
    };
    let left_of = |e: usize, p: DVec2| x_at(e, p) < p.x;
    let link_merge_helper = |diagonals: &mut Vec<(usize, usize)>, helper: &[Option<usize>], e: usize, v: usize| {
        if let Some(h) = helper[e]
            && kinds[h] == Kind::Merge
        {
            diagonals.push((v, h));
        }
    };
    for &v in order {
        let p = points[v];
        match kinds[v] {
            Kind::Start => {
                status.insert(v, |other| left_of(other, p));
                helper[v] = Some(v);
            }
            Kind::End => {
                link_merge_helper(&mut diagonals, &helper, prev(v), v);
                status.remove(prev(v));
            }
            Kind::Split => {
                if let Some(left) = status.rightmost_left(|e| left_of(e, p)) {
                    if let Some(h) = helper[left] {
                        diagonals.push((v, h));
                    }
                    helper[left] = Some(v);
                }
                status.insert(v, |other| left_of(other, p));
                helper[v] = Some(v);
            }
            Kind::Merge => {
                link_merge_helper(&mut diagonals, &helper, prev(v), v);
                status.remove(prev(v));
                if let Some(left) = status.rightmost_left(|e| left_of(e, p)) {
                    link_merge_helper(&mut diagonals, &helper, left, v);
                    helper[left] = Some(v);
                }
            }
            Kind::LeftRegular => {
                link_merge_helper(&mut diagonals, &helper, prev(v), v);
                status.remove(prev(v));
                status.insert(v, |other| left_of(other, p));
                helper[v] = Some(v);
            }
            Kind::RightRegular => {
                if let Some(left) = status.rightmost_left(|e| left_of(e, p)) {
                    link_merge_helper(&mut diagonals, &helper, left, v);
                    helper[left] = Some(v);
                }
            }
        }
    }
    diagonals.retain(|&(a, b)| a != b && next(a) != b && next(b) != a);
    diagonals
}

/// The pieces the polygon's edges and `diagonals` bound, each as its vertices counter-clockwise.
/// Half-edges leave each vertex in angular order; a walk turns, at each vertex, to the half-edge
/// just clockwise of the one it came back along. That makes "next" a permutation, so every walk
/// closes; a walk that meets the outside of the boundary is not a piece.
fn pieces(points: &[DVec2], n: usize, diagonals: &[(usize, usize)]) -> Vec<Vec<usize>> {
    // Half-edge 2k runs along the k-th segment, 2k + 1 back along it. Segments: the boundary
    // (k < n, forward = inside) then the diagonals.
    let segments: Vec<(usize, usize)> = (0..n).map(|v| (v, (v + 1) % n)).chain(diagonals.iter().copied()).collect();
    let from = |h: usize| if h % 2 == 0 { segments[h / 2].0 } else { segments[h / 2].1 };
    let to = |h: usize| if h % 2 == 0 { segments[h / 2].1 } else { segments[h / 2].0 };
    let outside = |h: usize| h / 2 < n && h % 2 == 1;
    let count = 2 * segments.len();
    // Outgoing half-edges of every vertex, counter-clockwise by angle.
    let mut outgoing: Vec<Vec<usize>> = vec![Vec::new(); n];
    for h in 0..count {
        outgoing[from(h)].push(h);
    }
    let mut position = vec![0usize; count];
    for list in &mut outgoing {
        list.sort_by(|&a, &b| {
            let angle = |h: usize| {
                let d = points[to(h)] - points[from(h)];
                d.y.atan2(d.x)
            };
            angle(a).total_cmp(&angle(b)).then(a.cmp(&b))
        });
        for (i, &h) in list.iter().enumerate() {
            position[h] = i;
        }
    }
    let next = |h: usize| {
        let twin = h ^ 1;
        let around = &outgoing[to(h)];
        around[(position[twin] + around.len() - 1) % around.len()]
    };
    let mut seen = vec![false; count];
    let mut out = Vec::new();
    for start in 0..count {
        if seen[start] || outside(start) {
            continue;
        }
        let (mut piece, mut inside, mut h) = (Vec::new(), true, start);
        loop {
            seen[h] = true;
            inside &= !outside(h);
            piece.push(from(h));
            h = next(h);
            if h == start {
                break;
            }
        }
        if inside && piece.len() >= 3 {
            out.push(piece);
        }
    }
    out
}

/// Triangulates a y-monotone piece (its vertices counter-clockwise) with the stack algorithm,
/// appending counter-clockwise triangles to `out`.
fn triangulate_monotone(points: &[DVec2], rank: &[usize], piece: &[usize], out: &mut Vec<[usize; 3]>) {
    let m = piece.len();
    let mut emit = |a: usize, b: usize, c: usize| {
        out.push(if orient(points[a], points[b], points[c]) < 0.0 { [a, c, b] } else { [a, b, c] });
    };
    if m == 3 {
        emit(piece[0], piece[1], piece[2]);
        return;
    }
    // Counter-clockwise from the top, the walk goes down the left chain, then up the right.
    let top = (0..m).min_by_key(|&i| rank[piece[i]]).unwrap_or(0);
    let bottom = (0..m).max_by_key(|&i| rank[piece[i]]).unwrap_or(0);
    let mut on_left = vec![false; m];
    let mut i = (top + 1) % m;
    while i != bottom && i != top {
        on_left[i] = true;
        i = (i + 1) % m;
    }
    let mut sorted: Vec<usize> = (0..m).collect();
    sorted.sort_unstable_by_key(|&i| rank[piece[i]]);
    let vertex = |i: usize| piece[i];
    let mut stack: Vec<usize> = vec![sorted[0], sorted[1]];
    for &j in &sorted[2..m - 1] {
        let top_of_stack = *stack.last().unwrap_or(&sorted[0]);
        if on_left[j] != on_left[top_of_stack] {
            // The other chain: fan from j to everything on the stack.
            for pair in stack.windows(2) {
                emit(vertex(j), vertex(pair[0]), vertex(pair[1]));
            }
            stack.clear();
            stack.extend([top_of_stack, j]);
        } else {
            let Some(mut last) = stack.pop() else { break };
            while let Some(&s) = stack.last() {
                let turn = orient(points[vertex(s)], points[vertex(last)], points[vertex(j)]);
                let inside = if on_left[j] { turn > 0.0 } else { turn < 0.0 };
                if !inside {
                    break;
                }
                emit(vertex(j), vertex(last), vertex(s));
                last = s;
                stack.pop();
            }
            stack.extend([last, j]);
        }
    }
    let last = sorted[m - 1];
    for pair in stack.windows(2) {
        emit(vertex(last), vertex(pair[0]), vertex(pair[1]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(points: &[DVec2], tris: &[[usize; 3]]) -> f64 {
        tris.iter().map(|t| orient(points[t[0]], points[t[1]], points[t[2]]) * 0.5).sum()
    }

    fn polygon_area(points: &[DVec2]) -> f64 {
        (0..points.len()).map(|i| points[i].perp_dot(points[(i + 1) % points.len()])).sum::<f64>() * 0.5
    }

    #[test]
    fn simple_polygons_are_covered_exactly() {
        let shapes: Vec<Vec<DVec2>> = vec![
            // A square, an L, a "W" (two merge-like notches on top), an "M" (split below).
            vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 1.0)],
            [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)].map(|(x, y)| DVec2::new(x, y)).to_vec(),
            [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (3.0, 1.0), (2.0, 3.0), (1.0, 1.0), (0.0, 3.0)].map(|(x, y)| DVec2::new(x, y)).to_vec(),
            [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 3.0), (-1.0, 3.0)].map(|(x, y)| DVec2::new(x, y)).to_vec(),
            // Horizontal edges and equal heights everywhere (a staircase).
            [(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0), (1.0, 1.0), (0.0, 1.0)]
                .map(|(x, y)| DVec2::new(x, y))
                .to_vec(),
        ];
        for (k, shape) in shapes.iter().enumerate() {
            let tris = triangulate(shape);
            assert_eq!(tris.len(), shape.len() - 2, "shape {k}");
            assert!(tris.iter().all(|t| orient(shape[t[0]], shape[t[1]], shape[t[2]]) > 0.0), "shape {k}: {tris:?}");
            assert!((area(shape, &tris) - polygon_area(shape)).abs() < 1e-9, "shape {k}");
        }
    }

    #[test]
    fn random_star_shaped_polygons_are_covered_exactly() {
        // Star-shaped about the origin (so simple), with random radii.
        let mut seed = 7u64;
        let mut random = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [200, 3000] {
            let shape: Vec<DVec2> = (0..n)
                .map(|i| {
                    let angle = std::f64::consts::TAU * i as f64 / n as f64;
                    let r = 0.1 + 0.9 * random();
                    DVec2::new(r * angle.cos(), r * angle.sin())
                })
                .collect();
            let tris = triangulate(&shape);
            assert_eq!(tris.len(), n - 2, "n={n}");
            assert!((area(&shape, &tris) - polygon_area(&shape)).abs() < 1e-9, "n={n}");
        }
    }

    #[test]
    fn a_double_comb_of_equal_heights_is_covered_exactly() {
        // Teeth up and down on integer coordinates: hundreds of split and merge vertices at the
        // same heights, and horizontal edges everywhere.
        let teeth = 300;
        let mut shape = Vec::new();
        for k in 0..teeth {
            let x = 2.0 * k as f64;
            shape.extend([DVec2::new(x, 0.0), DVec2::new(x, -3.0), DVec2::new(x + 1.0, -3.0), DVec2::new(x + 1.0, 0.0)]);
        }
        for k in (0..teeth).rev() {
            let x = 2.0 * k as f64;
            shape.extend([DVec2::new(x + 1.0, 1.0), DVec2::new(x + 1.0, 4.0), DVec2::new(x, 4.0), DVec2::new(x, 1.0)]);
        }
        let tris = triangulate(&shape);
        assert_eq!(tris.len(), shape.len() - 2);
        assert!((area(&shape, &tris) - polygon_area(&shape)).abs() < 1e-9, "{} against {}", area(&shape, &tris), polygon_area(&shape));
    }

    #[test]
    fn a_self_intersecting_bow_tie_ends_with_bounded_output() {
        let bow = [(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)].map(|(x, y)| DVec2::new(x, y));
        assert!(triangulate(&bow).len() <= 4);
        // Random points in random order: a tangle of crossing edges, still O(n log n) and sane.
        let mut seed = 12345u64;
        let tangle: Vec<DVec2> = (0..5000)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                DVec2::new((seed >> 40) as f64, ((seed >> 16) & 0xffffff) as f64)
            })
            .collect();
        assert!(triangulate(&tangle).len() <= 2 * tangle.len());
    }
}
