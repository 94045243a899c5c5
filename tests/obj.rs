//! OBJ/MTL conversion on real files (tests/data/obj, see tests/data/MANIFEST.md): every file
//! loads into a plausible model or fails with an error naming the file (and line).

use std::path::{Path, PathBuf};

use lucerna::asset::{ModelData, ObjOptions, load_obj};
use lucerna::glam::{Vec3, Vec4};
use lucerna::render::Topology;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/obj").join(rel)
}

fn load(rel: &str) -> ModelData {
    load_obj(data(rel), &ObjOptions::default()).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn triangle_count(m: &ModelData) -> usize {
    m.meshes.iter().filter(|m| m.data.topology == Topology::Triangles).map(|m| m.data.indices.len() / 3).sum()
}

/// Invariants every loaded model must hold.
fn assert_plausible(rel: &str, model: &ModelData) {
    assert!(!model.meshes.is_empty(), "{rel}: no meshes");
    for mesh in &model.meshes {
        let d = &mesh.data;
        assert!(d.validate(rel).is_ok(), "{rel}: {:?}", d.validate(rel).err());
        assert!(d.positions.iter().all(|p| p.is_finite()), "{rel}: non-finite position");
        if d.topology == Topology::Triangles {
            let normals = d.normals.as_ref().unwrap_or_else(|| panic!("{rel}: triangles without normals"));
            assert!(normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-3), "{rel}: normals must be unit length");
        }
        if let Some(m) = mesh.material {
            assert!(m < model.materials.len(), "{rel}: material index out of range");
        }
    }
}

#[test]
fn every_test_data_file_loads_or_names_file_and_line() {
    // test-nan.obj: line 14's `1.#IND` is not a number at all (lines 12-13 hold nan and inf).
    let expected_errors = [("tinyobjloader/test-nan.obj", ":14:"), ("tinyobjloader/issue-140-zero-face-idx.obj", ":16:")];
    let mut files = Vec::new();
    collect(&data(""), &mut files);
    files.sort();
    assert!(files.len() >= 25, "found only {} OBJ files", files.len());
    let mut summary = Vec::new();
    for path in &files {
        let rel = path.strip_prefix(data("")).unwrap_or(path).to_string_lossy().replace('\\', "/");
        match load_obj(path, &ObjOptions::default()) {
            Ok(model) => {
                assert!(!expected_errors.iter().any(|(f, _)| *f == rel), "{rel} should have been rejected");
                assert_plausible(&rel, &model);
                summary.push(format!("{rel}: {} meshes, {} triangles", model.meshes.len(), triangle_count(&model)));
            }
            Err(e) => {
                let msg = e.to_string();
                let (_, line) =
                    expected_errors.iter().find(|(f, _)| *f == rel).unwrap_or_else(|| panic!("{rel} failed unexpectedly: {msg}"));
                assert!(msg.contains(&*path.to_string_lossy()) && msg.contains(line), "{rel}: error must name file and line {line}: {msg}");
                summary.push(format!("{rel}: error: {msg}"));
            }
        }
    }
    println!("{}", summary.join("\n"));
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|e| e == "obj") {
            out.push(p);
        }
    }
}

#[test]
fn quads_and_ngons_are_triangulated_to_n_minus_2_triangles() {
    assert_eq!(triangle_count(&load("tinyobjloader/cube.obj")), 12);
    assert_eq!(triangle_count(&load("spot/spot_quadrangulated.obj")), 2 * 2928);
    // tetris: 16 non-convex polygons; each n-gon gives n-2 triangles.
    let text = std::fs::read_to_string(data("ngon/tetris.obj")).unwrap_or_default();
    let expected: usize = text.lines().filter(|l| l.starts_with("f ")).map(|l| l.split_whitespace().count() - 1 - 2).sum();
    assert_eq!(triangle_count(&load("ngon/tetris.obj")), expected);
}

#[test]
fn concave_faces_are_covered_exactly() {
    for rel in ["assimp/concave_polygon.obj", "ngon/tetris.obj"] {
        let model = load(rel);
        let text = std::fs::read_to_string(data(rel)).unwrap_or_default();
        let positions: Vec<Vec3> = text
            .lines()
            .filter_map(|l| l.strip_prefix("v "))
            .map(|l| {
                let c: Vec<f32> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
                Vec3::new(c[0], c[1], c[2])
            })
            .collect();
        // Area of every polygon (Newell) against the summed area of the triangles made.
        let mut polygon_area = 0.0f64;
        for face in text.lines().filter_map(|l| l.strip_prefix("f ")) {
            let idx: Vec<usize> =
                face.split_whitespace().filter_map(|c| c.split('/').next()?.parse::<usize>().ok()).map(|i| i - 1).collect();
            let mut n = Vec3::ZERO;
            for k in 0..idx.len() {
                n += positions[idx[k]].cross(positions[idx[(k + 1) % idx.len()]]);
            }
            polygon_area += f64::from(n.length()) * 0.5;
        }
        let mut triangle_area = 0.0f64;
        for mesh in &model.meshes {
            let p = &mesh.data.positions;
            for t in mesh.data.indices.chunks_exact(3) {
                let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                triangle_area += f64::from((b - a).cross(c - a).length()) * 0.5;
            }
        }
        let rel_err = (triangle_area - polygon_area).abs() / polygon_area;
        assert!(rel_err < 1e-4, "{rel}: triangles cover {triangle_area}, polygons {polygon_area} (fan triangulation overlaps)");
    }
}

#[test]
fn missing_normals_are_generated_smooth_or_flat() {
    let smooth = load("spot/spot_triangulated.obj");
    let flat = load_obj(data("spot/spot_triangulated.obj"), &ObjOptions { flat_normals: true, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(triangle_count(&smooth), 5856);
    assert_eq!(flat.meshes[0].data.positions.len(), 5856 * 3, "flat normals unshare vertices");
    assert!(smooth.meshes[0].data.positions.len() < flat.meshes[0].data.positions.len());
    assert!(smooth.meshes[0].data.uvs.is_some(), "spot has texture coordinates");
}

#[test]
fn materials_colours_maps_and_paths() {
    let cube = load("learn-wgpu-cube/cube.obj");
    let m = &cube.materials[0];
    assert!(m.diffuse_map.as_ref().is_some_and(|p| p.ends_with("learn-wgpu-cube/cube-diffuse.jpg") && p.exists()), "{m:?}");
    assert!(m.normal_map.as_ref().is_some_and(|p| p.ends_with("cube-normal.png")), "map_Bump kept for normal mapping: {m:?}");
    let spaced = load("tinyobjloader/texture-filename-with-whitespace.obj");
    assert!(
        spaced.materials.iter().any(|m| m.diffuse_map.as_ref().is_some_and(|p| p.to_string_lossy().ends_with("texture 01.png"))),
        "{:?}",
        spaced.materials
    );
    let colored = load("tinyobjloader/cube.obj");
    assert!(colored.materials.iter().any(|m| m.name == "red" && m.diffuse.x > 0.9 && m.diffuse.y < 0.1));
    assert!(colored.meshes.len() >= 3, "groups / materials stay apart");
    assert_eq!(m.emissive, Vec3::ZERO, "Ke 0 0 0");
    let dir = std::env::temp_dir().join(format!("lucerna-ke-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("glow.mtl"), "newmtl glow\nKd 0.1 0.1 0.1\nKe 1.0 0.5 0.25\n").unwrap();
    std::fs::write(dir.join("glow.obj"), "mtllib glow.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl glow\nf 1 2 3\n").unwrap();
    let glow = load_obj(dir.join("glow.obj"), &Default::default()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(glow.materials[0].emissive, Vec3::new(1.0, 0.5, 0.25), "Ke");
}

/// Writes `mtl` and a one-triangle OBJ using it into a fresh folder; returns the OBJ's path.
fn with_mtl(tag: &str, mtl: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lucerna-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    std::fs::write(dir.join("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n").unwrap();
    dir.join("m.obj")
}

#[test]
fn texture_options_are_parsed_and_bump_multipliers_kept() {
    let maps =
        with_mtl("maps", "newmtl m\nmap_Kd -s 2 2 1 -clamp on wood grain.png\nmap_Bump -bm 0.4 bricks_n.png\nmap_Ke -o 0.5 glow.png\n");
    let model = load_obj(&maps, &Default::default()).unwrap();
    let m = &model.materials[0];
    assert!(m.diffuse_map.as_ref().is_some_and(|p| p.ends_with("wood grain.png")), "options skipped, spaces kept: {m:?}");
    assert!(m.normal_map.as_ref().is_some_and(|p| p.ends_with("bricks_n.png")), "{m:?}");
    assert_eq!(m.normal_scale, 0.4, "-bm");
    assert!(m.emissive_map.as_ref().is_some_and(|p| p.ends_with("glow.png")), "map_Ke: {m:?}");
    // `norm` is the normal map's own keyword and wins over map_Bump.
    let norm = with_mtl("norm", "newmtl m\nmap_Bump height.png\nnorm -bm 2 normals.png\n");
    let m = &load_obj(&norm, &Default::default()).unwrap().materials[0];
    assert!(m.normal_map.as_ref().is_some_and(|p| p.ends_with("normals.png")) && m.normal_scale == 2.0, "{m:?}");
    // A bad option names the MTL file, the material and the statement.
    let bad = with_mtl("bad-bm", "newmtl rough\nmap_Bump -bm lots n.png\n");
    let e = load_obj(&bad, &Default::default()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("m.mtl") && e.contains("material rough") && e.contains("-bm takes a number, not 'lots'"), "{e}");
    for obj in [maps, norm, bad] {
        let _ = obj.parent().map(std::fs::remove_dir_all);
    }
}

#[test]
fn vertex_colours_lines_points_and_negative_indices() {
    let vc = load("tinyobjloader/cube-vertexcol.obj");
    assert!(vc.meshes.iter().all(|m| m.data.colors.is_some()));
    let lines = load("tinyobjloader/line-prim.obj");
    assert_eq!(lines.meshes[0].data.topology, Topology::Lines);
    assert_eq!(lines.meshes[0].data.indices.len(), 2 * 6, "two 4-vertex polylines = 6 segments");
    let points = load("tinyobjloader/points-prim.obj");
    assert_eq!((points.meshes[0].data.topology, points.meshes[0].data.point_size), (Topology::Points, 4.0));
    assert_eq!(points.meshes[0].data.indices.len(), 8);
    let neg = load("tobj/lines.obj");
    assert_eq!(neg.meshes[0].data.indices.len(), 6);
    assert_eq!(triangle_count(&load("tobj/triangle.obj")), 1);
}

/// A file written for lucerna's tests (`tests/data/lucerna/obj/`, see its README).
fn own(name: &str) -> ModelData {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/obj").join(name);
    load_obj(&path, &ObjOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn a_file_of_bare_vertices_loads_as_a_point_cloud() {
    let cloud = own("point_cloud.obj");
    assert_eq!(cloud.meshes.len(), 1);
    let data = &cloud.meshes[0].data;
    assert_eq!((data.topology, data.positions.len()), (Topology::Points, 5));
    let mut indices = data.indices.clone();
    indices.sort_unstable();
    assert_eq!(indices, [0, 1, 2, 3, 4], "every vertex once");
    assert_eq!(data.positions[4], Vec3::ONE);
}

#[test]
fn vertices_without_a_colour_default_to_white_when_others_have_one() {
    let model = own("some_vertex_colours.obj");
    let data = &model.meshes[0].data;
    let colors = data.colors.as_ref().expect("the file's colours are kept");
    let of = |p: Vec3| colors[data.positions.iter().position(|&q| q == p).expect("the vertex")];
    assert_eq!(of(Vec3::ZERO), Vec4::new(1.0, 0.0, 0.0, 1.0));
    assert_eq!(of(Vec3::X), Vec4::ONE);
    assert_eq!(of(Vec3::Y), Vec4::ONE);
}

#[test]
fn latin1_names_and_utf16_files_load() {
    let latin1 = own("latin1_names.obj");
    assert_eq!(triangle_count(&latin1), 1);
    assert!(latin1.meshes[0].name.starts_with("cr") || latin1.meshes[0].name.starts_with("caf"), "{}", latin1.meshes[0].name);
    assert!(latin1.meshes[0].name.contains('\u{fffd}'), "the Latin-1 byte is replaced: {}", latin1.meshes[0].name);
    let utf16 = own("utf16_bom.obj");
    assert_eq!(triangle_count(&utf16), 2, "one quad");
    assert_eq!(utf16.meshes[0].data.positions.len(), 4);
}

#[test]
fn a_byte_that_is_not_utf8_in_a_number_still_fails_naming_its_line() {
    let path = std::env::temp_dir().join(format!("lucerna-bad-number-{}.obj", std::process::id()));
    std::fs::write(&path, b"v 0 0 0\nv 1 0 0\nv 0 1\xe9 0\nf 1 2 3\n").expect("temp file");
    let e = load_obj(&path, &ObjOptions::default()).err().map(|e| e.to_string()).unwrap_or_default();
    let _ = std::fs::remove_file(&path);
    assert!(e.contains(&format!("{}:3:", path.display())) && e.contains("position"), "{e}");
}

#[test]
fn unreadable_files_name_the_path() {
    let e = load_obj(Path::new("/nonexistent/model.obj"), &ObjOptions::default()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("/nonexistent/model.obj"), "{e}");
}

#[test]
fn nan_and_inf_coordinates_are_rejected_with_their_line() {
    let path = std::env::temp_dir().join(format!("lucerna-nan-{}.obj", std::process::id()));
    std::fs::write(&path, "# comment\nv 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n").unwrap_or_else(|e| panic!("{e}"));
    let e = load_obj(&path, &ObjOptions::default()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains(":3:") && e.contains("non-finite"), "{e}");
    let _ = std::fs::remove_file(path);
}
