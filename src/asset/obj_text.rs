//! The text of an OBJ file as real files come, made into what tobj reads: the bytes decoded
//! (UTF-8, UTF-16 with a byte-order mark, and anything else lossily — Latin-1 names and
//! comments are common), vertex colours completed where only some vertices have them, and a
//! file of bare vertices read as the point cloud it is. Each pass returns the text unchanged
//! (borrowed) when it has nothing to do. A [`Census`] of the statements says, before tobj
//! parses anything, how much the file will make.

use std::borrow::Cow;

/// The file's text: UTF-16 (either order) when it starts with a byte-order mark, else UTF-8
/// with any UTF-8 mark dropped and bytes that are not UTF-8 replaced by U+FFFD. A replaced
/// byte in a number still fails that statement, naming its line; in a comment or a name it
/// only changes the name.
pub fn decode(bytes: &[u8]) -> Cow<'_, str> {
    let utf16 = |units: Vec<u16>| Cow::Owned(char::decode_utf16(units).map(|c| c.unwrap_or('\u{fffd}')).collect());
    match bytes {
        [0xff, 0xfe, rest @ ..] => utf16(rest.chunks_exact(2).map(|p| u16::from_le_bytes([p[0], p[1]])).collect()),
        [0xfe, 0xff, rest @ ..] => utf16(rest.chunks_exact(2).map(|p| u16::from_be_bytes([p[0], p[1]])).collect()),
        [0xef, 0xbb, 0xbf, rest @ ..] => String::from_utf8_lossy(rest),
        _ => String::from_utf8_lossy(bytes),
    }
}

/// The numbers of a `v` statement, or `None` for other lines.
fn vertex_numbers(line: &str) -> Option<usize> {
    let mut words = line.split_whitespace();
    (words.next() == Some("v")).then(|| words.count())
}

/// Where some vertices carry a colour (`v x y z r g b`) and others do not, the others get
/// white, as if written `v x y z 1 1 1`: tobj keeps colours only when every vertex has one.
pub fn complete_vertex_colours(text: &str) -> Cow<'_, str> {
    let (mut coloured, mut plain) = (false, false);
    for n in text.lines().filter_map(vertex_numbers) {
        coloured |= n == 6;
        plain |= n == 3;
    }
    if !(coloured && plain) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    for line in text.lines() {
        out.push_str(line);
        if vertex_numbers(line) == Some(3) {
            out.push_str(" 1 1 1");
        }
        out.push('\n');
    }
    Cow::Owned(out)
}

/// A file of vertices and no face, line or point statement is a point cloud (as assimp reads
/// it): every vertex becomes a point.
pub fn points_for_bare_vertices(text: &str) -> Cow<'_, str> {
    let mut vertices = 0usize;
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => vertices += 1,
            Some("f" | "l" | "p") => return Cow::Borrowed(text),
            _ => {}
        }
    }
    if vertices == 0 {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8 * vertices);
    out.push_str(text);
    if !text.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(&format!("p {}\n", (1..=vertices).map(|i| i.to_string()).collect::<Vec<_>>().join(" ")));
    Cow::Owned(out)
}

/// How many of each statement an OBJ (or MTL) text holds, counted before it is parsed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Census {
    /// `v`, `vt` and `vn` statements.
    pub vertices: u64,
    /// `v` statements alone (a file of nothing else is a point cloud of them).
    pub positions: u64,
    /// Corners of `f`, `l` and `p` statements (each becomes a vertex and an index, or more).
    pub corners: u64,
    /// `o`, `g` and `usemtl` statements: each may start a mesh of its own.
    pub groups: u64,
    /// `newmtl` statements (in an MTL).
    pub materials: u64,
    /// The 1-based line of each `mtllib` statement, in order.
    pub mtllibs: Vec<usize>,
}

/// Counts `text`'s statements.
pub fn census(text: &str) -> Census {
    let mut c = Census::default();
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                c.vertices += 1;
                c.positions += 1;
            }
            Some("vt" | "vn") => c.vertices += 1,
            Some("f" | "l" | "p") => c.corners += words.count() as u64,
            Some("o" | "g" | "usemtl") => c.groups += 1,
            Some("newmtl") => c.materials += 1,
            Some("mtllib") => c.mtllibs.push(i + 1),
            _ => {}
        }
    }
    c
}

/// The 1-based line of the first statement `keyword` (any of them) in material `material`'s
/// block of an MTL text.
pub fn material_statement_line(text: &str, material: &str, keywords: &[&str]) -> Option<usize> {
    let mut inside = false;
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("newmtl") => inside = line.trim_start()["newmtl".len()..].trim() == material,
            Some(word) if inside && keywords.contains(&word) => return Some(i + 1),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_with_a_mark_in_either_order_and_latin1_bytes_decode() {
        let le: Vec<u8> = [0xff, 0xfe].into_iter().chain("v 1 2 3\n".encode_utf16().flat_map(u16::to_le_bytes)).collect();
        let be: Vec<u8> = [0xfe, 0xff].into_iter().chain("v 1 2 3\n".encode_utf16().flat_map(u16::to_be_bytes)).collect();
        assert_eq!(decode(&le), "v 1 2 3\n");
        assert_eq!(decode(&be), "v 1 2 3\n");
        assert_eq!(decode(b"\xef\xbb\xbfo x\n"), "o x\n");
        assert_eq!(decode(b"o caf\xe9\n"), "o caf\u{fffd}\n");
    }

    #[test]
    fn colours_are_completed_only_where_some_vertices_have_them() {
        assert_eq!(complete_vertex_colours("v 0 0 0 1 0 0\nv 1 0 0\n"), "v 0 0 0 1 0 0\nv 1 0 0 1 1 1\n");
        assert!(matches!(complete_vertex_colours("v 0 0 0\nv 1 0 0\n"), Cow::Borrowed(_)));
    }

    #[test]
    fn a_census_counts_statements_and_finds_lines() {
        let text = "mtllib a.mtl\nv 0 0 0\nvt 0 0\no x\nf 1 1 1 1\nl 1 1\nusemtl m\nmtllib b c.mtl\n";
        let c = census(text);
        assert_eq!((c.vertices, c.positions, c.corners, c.groups, c.mtllibs), (2, 1, 6, 2, vec![1, 8]));
        let mtl = "newmtl a\nmap_Kd a.png\nnewmtl my wood\nKd 1 1 1\nbump -bm 2 n.png\n";
        assert_eq!(census(mtl).materials, 2);
        assert_eq!(material_statement_line(mtl, "my wood", &["map_Bump", "bump"]), Some(5));
        assert_eq!(material_statement_line(mtl, "a", &["map_Kd"]), Some(2));
        assert_eq!(material_statement_line(mtl, "a", &["bump"]), None, "not in another material's block");
    }

    #[test]
    fn bare_vertices_become_points_and_files_with_faces_stay() {
        assert_eq!(points_for_bare_vertices("v 0 0 0\nv 1 0 0"), "v 0 0 0\nv 1 0 0\np 1 2\n");
        assert!(matches!(points_for_bare_vertices("v 0 0 0\nf 1 1 1\n"), Cow::Borrowed(_)));
        assert!(matches!(points_for_bare_vertices("# nothing\n"), Cow::Borrowed(_)));
    }
}
