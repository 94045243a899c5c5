//! Model files from someone else, tried as a hostile user would (issue 29): every file a model
//! names stays inside its folder unless the app says otherwise, only regular files are read and
//! never past their declared size, and each load stays within its `LoadLimits`. Each case is
//! written to a folder of its own (symbolic links, FIFOs and sparse files made on the spot) and
//! must end in a picture's worth of data or in an error naming the file, the place and the reason.

use std::path::{Path, PathBuf};

use lucerna::Error;
use lucerna::asset::{GltfOptions, LoadLimits, ObjOptions, ReferencePolicy, load_gltf, load_gltf_with, load_obj};

/// A fresh folder for one case, with a `model/` folder inside.
fn case(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lucerna-untrusted-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("model")).unwrap();
    std::fs::canonicalize(dir).unwrap()
}

/// A triangle's positions then its u16 indices (and padding): 44 bytes.
fn triangle_bytes() -> Vec<u8> {
    let mut bytes: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|f| f.to_le_bytes()).collect();
    bytes.extend([0u16, 1, 2, 0].iter().flat_map(|i| i.to_le_bytes()));
    bytes
}

/// A glTF of one triangle whose buffer is `buffer_uri` (declaring `length` bytes) and, when
/// given, a base colour map from `image_uri`.
fn triangle_gltf(buffer_uri: &str, length: u64, image_uri: Option<&str>) -> String {
    let image = image_uri.map_or(String::new(), |uri| {
        format!(r#", "images": [{{"uri": "{uri}"}}], "textures": [{{"source": 0}}], "materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}}]"#)
    });
    let material = if image_uri.is_some() { r#", "material": 0"# } else { "" };
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1{material}}}]}}],
        "buffers": [{{"uri": "{buffer_uri}", "byteLength": {length}}}],
        "bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}],
        "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
                      {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}]{image}}}"#
    )
}

fn write(path: &Path, contents: impl AsRef<[u8]>) -> PathBuf {
    std::fs::write(path, contents).unwrap();
    path.to_path_buf()
}

fn symlink(target: impl AsRef<Path>, link: &Path) {
    std::os::unix::fs::symlink(target, link).unwrap();
}

fn fifo(path: &Path) {
    let c = std::ffi::CString::new(path.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo {}", path.display());
}

/// The reference error of a load: (model, where, the reference, why).
fn refused(result: lucerna::Result<impl std::fmt::Debug>) -> (PathBuf, String, String, String) {
    match result {
        Err(Error::Reference { model, at, reference, reason }) => (model, at, reference, reason),
        other => panic!("expected a refused reference, got {other:?}"),
    }
}

fn png(width: u32, height: u32) -> Vec<u8> {
    let mut bytes = Vec::new();
    image::GrayImage::from_pixel(width, height, image::Luma([200]))
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .unwrap();
    bytes
}

#[test]
fn gltf_references_stay_in_the_models_folder() {
    let dir = case("gltf-refs");
    let model = dir.join("model");
    std::fs::create_dir_all(dir.join("shared")).unwrap();
    write(&dir.join("shared/tri.bin"), triangle_bytes());
    write(&dir.join("secret.txt"), "not for models");
    symlink(dir.join("secret.txt"), &model.join("innocent.bin"));
    let escapes = [
        ("/etc/passwd", "is an absolute path"),
        ("../../../../../../../../etc/passwd", "leads outside the model's folder"),
        ("%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/etc/passwd", "leads outside the model's folder"),
        ("file:///etc/passwd", "is a file:// URI"),
        ("innocent.bin", "through a symbolic link"),
        ("../shared/tri.bin", "leads outside the model's folder"),
    ];
    for (uri, why) in escapes {
        let path = write(&model.join("m.gltf"), triangle_gltf(uri, 44, None));
        let (named, at, reference, reason) = refused(load_gltf(&path));
        assert_eq!((named.as_path(), at.as_str(), reference.as_str()), (path.as_path(), "buffers[0].uri", uri), "{uri}");
        assert!(reason.contains(why) && reason.contains(&format!("inside its folder {}", model.display())), "{uri}: {reason}");
        let message = load_gltf(&path).unwrap_err().to_string();
        assert!(message.starts_with(&format!("{}: buffers[0].uri: `{uri}` ", path.display())) && message.contains(why), "{message}");
    }
    // An image escaping is refused the same way, at its own JSON path.
    write(&model.join("tri.bin"), triangle_bytes());
    let path = write(&model.join("m.gltf"), triangle_gltf("tri.bin", 44, Some("../secret.txt")));
    assert_eq!(refused(load_gltf(&path)).1, "images[0].uri");
    // A model that trusts a shared folder, or anything, reaches it.
    let path = write(&model.join("m.gltf"), triangle_gltf("../shared/tri.bin", 44, None));
    let within = GltfOptions { references: ReferencePolicy::Within(vec![dir.join("shared")]), ..Default::default() };
    assert_eq!(load_gltf_with(&path, &within).unwrap().meshes[0].primitives[0].data.positions.len(), 3);
    let anywhere = GltfOptions { references: ReferencePolicy::Anywhere, ..Default::default() };
    assert!(load_gltf_with(&path, &anywhere).is_ok());
    let elsewhere = GltfOptions { references: ReferencePolicy::Within(vec![dir.join("model")]), ..Default::default() };
    assert!(refused(load_gltf_with(&path, &elsewhere)).3.contains("ReferencePolicy::Within"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn only_regular_files_are_read_and_never_past_their_declared_length() {
    let dir = case("gltf-reads");
    let model = dir.join("model");
    fifo(&model.join("fifo.bin"));
    std::fs::create_dir_all(model.join("sub")).unwrap();
    let anywhere = GltfOptions { references: ReferencePolicy::Anywhere, ..Default::default() };
    let cases = [
        ("fifo.bin", "is a FIFO (named pipe), not a regular file"),
        ("sub", "is a folder, not a regular file"),
        ("/dev/zero", "is a character device"),
    ];
    for (uri, why) in cases {
        let path = write(&model.join("m.gltf"), triangle_gltf(uri, 44, None));
        match load_gltf_with(&path, &anywhere) {
            Err(Error::Gltf { at, reason, .. }) => assert!(at == "buffers[0].uri" && reason.contains(why), "{uri}: {at}: {reason}"),
            other => panic!("{uri}: {other:?}"),
        }
    }
    // The model itself must be a regular file too.
    let device = model.join("zero.gltf");
    symlink("/dev/zero", &device);
    let message = load_gltf(&device).unwrap_err().to_string();
    assert!(message.contains("zero.gltf is a character device, not a regular file"), "{message}");
    // 100 GiB of holes behind 44 real bytes: a buffer declaring 44 reads 44.
    let big = model.join("big.bin");
    std::fs::write(&big, triangle_bytes()).unwrap();
    std::fs::OpenOptions::new().write(true).open(&big).unwrap().set_len(100 << 30).unwrap();
    let path = write(&model.join("m.gltf"), triangle_gltf("big.bin", 44, None));
    assert_eq!(load_gltf(&path).unwrap().meshes[0].primitives[0].data.indices, vec![0, 1, 2]);
    // Declaring all of it passes the file limit, by its declared size, before a byte is read.
    let path = write(&model.join("m.gltf"), triangle_gltf("big.bin", 100 << 30, None));
    match load_gltf(&path) {
        Err(Error::Limit { limit: "file_bytes", value, max, at, .. }) => {
            assert_eq!((value, max, at.as_str()), (100 << 30, LoadLimits::default().file_bytes, "buffers[0].uri"))
        }
        other => panic!("{other:?}"),
    }
    // A shorter file than declared is the error it always was.
    write(&model.join("short.bin"), &triangle_bytes()[..20]);
    let path = write(&model.join("m.gltf"), triangle_gltf("short.bin", 44, None));
    match load_gltf(&path) {
        Err(Error::Gltf { at, reason, .. }) => assert!(at == "buffers[0].byteLength" && reason == "declares 44 bytes, but its data has 20"),
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn images_decode_within_the_loads_pixel_and_byte_budget() {
    let dir = case("gltf-images");
    let model = dir.join("model");
    write(&model.join("tri.bin"), triangle_bytes());
    write(&model.join("grey.png"), png(512, 256));
    let path = write(&model.join("m.gltf"), triangle_gltf("tri.bin", 44, Some("grey.png")));
    let image = &load_gltf(&path).unwrap().images[0];
    assert_eq!((image.dimensions(), image.get_pixel(3, 3).0), ((512, 256), [200, 200, 200, 255]), "grey widened to RGBA");
    let tight = GltfOptions { limits: LoadLimits { image_pixels: 512 * 255, ..Default::default() }, ..Default::default() };
    match load_gltf_with(&path, &tight) {
        Err(Error::Limit { limit: "image_pixels", value, max, at, path: p, reason }) => {
            assert_eq!((value, max, at.as_str(), p), (512 * 256, 512 * 255, "images[0]", path.clone()));
            assert!(reason.starts_with("a 512 × 256 image takes the load to 131072 pixels, past LoadLimits::image_pixels"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // The same image named 300 times: each decode is spent, until the byte budget ends it.
    let many: Vec<String> = (0..300).map(|_| r#"{"uri": "grey.png"}"#.to_string()).collect();
    let json = triangle_gltf("tri.bin", 44, Some("grey.png"))
        .replace(r#""images": [{"uri": "grey.png"}]"#, &format!(r#""images": [{}]"#, many.join(",")));
    let path = write(&model.join("many.gltf"), json);
    // (The budget's slack is the JSON's parsed form, spent first.)
    let budget =
        GltfOptions { limits: LoadLimits { decoded_bytes: 100 * 512 * 256 * 4 + (256 << 10), ..Default::default() }, ..Default::default() };
    match load_gltf_with(&path, &budget) {
        Err(Error::Limit { limit: "decoded_bytes", at, .. }) => assert_eq!(at, "images[100]"),
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn small_gltf_files_that_ask_for_a_lot_are_refused_before_allocating() {
    let dir = case("gltf-bombs");
    let model = dir.join("model");
    write(&model.join("tri.bin"), triangle_bytes());
    // 16M positions with no buffer view (zeros but one sparse value), drawn by 64 primitives.
    let sparse = r#"{"componentType": 5126, "count": 16777216, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0],
        "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}}}"#;
    let primitives = vec![r#"{"attributes": {"POSITION": 2}}"#; 64].join(",");
    let json = triangle_gltf("tri.bin", 44, None)
        .replace(r#""type": "SCALAR"}]"#, &format!(r#""type": "SCALAR"}}, {sparse}]"#))
        .replace(r#"[{"attributes": {"POSITION": 0}, "indices": 1}]"#, &format!("[{primitives}]"));
    let path = write(&model.join("sparse.gltf"), json);
    match load_gltf(&path) {
        Err(Error::Limit { limit: "decoded_bytes", at, .. }) => assert!(at.starts_with("meshes[0].primitives["), "{at}"),
        other => panic!("{}", other.map(|_| "loaded".to_string()).unwrap_or_else(|e| e.to_string())),
    }
    // 100,000 meshes of one triangle: more objects than a load makes by default.
    let meshes = vec![r#"{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}"#; 100_000].join(",");
    let json = triangle_gltf("tri.bin", 44, None)
        .replace(r#""meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]"#, &format!(r#""meshes": [{meshes}]"#));
    let path = write(&model.join("many.gltf"), json);
    match load_gltf(&path) {
        Err(Error::Limit { limit: "objects", value, at, .. }) => assert_eq!((value, at.as_str()), (100_000, "document")),
        other => panic!("{}", other.map(|_| "loaded".to_string()).unwrap_or_else(|e| e.to_string())),
    }
    // 1.2 million empty nodes: the parsed JSON alone would pass the decoded budget.
    let nodes = vec!["{}"; 1_200_000].join(",");
    let json = triangle_gltf("tri.bin", 44, None).replace(r#""nodes": [{"mesh": 0}]"#, &format!(r#""nodes": [{{"mesh": 0}}, {nodes}]"#));
    let path = write(&model.join("nodes.gltf"), json);
    match load_gltf(&path) {
        Err(Error::Limit { limit: "decoded_bytes", at, reason, .. }) => {
            assert!(at == "JSON" && reason.contains("objects and"), "{at}: {reason}")
        }
        other => panic!("{}", other.map(|_| "loaded".to_string()).unwrap_or_else(|e| e.to_string())),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

const OBJ_TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

#[test]
fn obj_libraries_and_maps_stay_in_the_models_folder() {
    let dir = case("obj-refs");
    let model = dir.join("model");
    write(&dir.join("secret.mtl"), "newmtl a\nKd 1 0 0\n");
    let path = write(&model.join("m.obj"), format!("mtllib /etc/passwd\n{OBJ_TRIANGLE}f 1 2 3\n"));
    let (named, at, reference, reason) = refused(load_obj(&path, &ObjOptions::default()));
    assert_eq!((named, at.as_str(), reference.as_str()), (path.clone(), "line 1 (mtllib)", "/etc/passwd"));
    assert!(reason.starts_with("is an absolute path"), "{reason}");
    let path = write(&model.join("m.obj"), format!("# a comment\nmtllib ..\\secret.mtl\n{OBJ_TRIANGLE}usemtl a\nf 1 2 3\n"));
    let (_, at, _, reason) = refused(load_obj(&path, &ObjOptions::default()));
    assert!(at == "line 2 (mtllib)" && reason.starts_with("leads outside the model's folder"), "{at}: {reason}");
    let anywhere = ObjOptions { references: ReferencePolicy::Anywhere, ..Default::default() };
    assert_eq!(load_obj(&path, &anywhere).unwrap().materials[0].diffuse, lucerna::glam::Vec3::X, "trusted: the library is read");
    // A map in a library climbing out is named with the library's line, against the model.
    write(&model.join("m.mtl"), "newmtl a\nKd 1 1 1\nmap_Kd -s 1 1 ../../../../../../etc/hostname\n");
    let path = write(&model.join("m.obj"), format!("mtllib m.mtl\n{OBJ_TRIANGLE}usemtl a\nf 1/1 2/2 3/3\n"));
    let (named, at, reference, _) = refused(load_obj(&path, &ObjOptions::default()));
    assert_eq!((named, at.as_str(), reference.as_str()), (path.clone(), "m.mtl line 3 (map_Kd)", "../../../../../../etc/hostname"));
    // Links out of the folder (to a device, to a file) are refused like paths.
    symlink("/dev/zero", &model.join("zero.png"));
    write(&model.join("m.mtl"), "newmtl a\nbump -bm 2 zero.png\n");
    let (_, at, _, reason) = refused(load_obj(&path, &ObjOptions::default()));
    assert!(at == "m.mtl line 2 (map_Bump)" && reason.contains("(to /dev/zero)"), "{at}: {reason}");
    // Maps inside the folder resolve, in a subfolder too; a missing library is only a warning.
    std::fs::create_dir_all(model.join("textures")).unwrap();
    write(&model.join("m.mtl"), "newmtl a\nmap_Kd textures\\wood.png\n");
    let loaded = load_obj(&path, &ObjOptions::default()).unwrap();
    assert_eq!(loaded.materials[0].diffuse_map.as_deref(), Some(model.join("textures/wood.png").as_path()));
    let path = write(&model.join("m.obj"), format!("mtllib missing.mtl\n{OBJ_TRIANGLE}f 1 2 3\n"));
    assert!(load_obj(&path, &ObjOptions::default()).unwrap().materials.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn obj_reads_are_regular_and_bounded() {
    let dir = case("obj-reads");
    let model = dir.join("model");
    fifo(&model.join("m.mtl"));
    let path = write(&model.join("m.obj"), format!("mtllib m.mtl\n{OBJ_TRIANGLE}f 1 2 3\n"));
    match load_obj(&path, &ObjOptions::default()) {
        Err(Error::Model { line: Some(1), reason, .. }) => {
            assert!(reason.contains("is a FIFO (named pipe), not a regular file"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    fifo(&model.join("fifo.obj"));
    let message = load_obj(model.join("fifo.obj"), &ObjOptions::default()).unwrap_err().to_string();
    assert!(message.ends_with("fifo.obj is a FIFO (named pipe), not a regular file"), "{message}");
    // A library named 1,000 times is read once; 300 libraries of 1,000 materials each are
    // parsed until the budget ends the load.
    std::fs::remove_file(model.join("m.mtl")).unwrap();
    let library: String = (0..1000).map(|i| format!("newmtl m{i}\nKd 1 0 0\n")).collect();
    write(&model.join("m.mtl"), &library);
    let path = write(&model.join("m.obj"), format!("{}{OBJ_TRIANGLE}usemtl m1\nf 1 2 3\n", "mtllib m.mtl\n".repeat(1000)));
    assert_eq!(load_obj(&path, &ObjOptions::default()).unwrap().materials.len(), 1000);
    for k in 0..300 {
        write(&model.join(format!("m{k}.mtl")), &library);
    }
    let libraries: String = (0..300).map(|k| format!("mtllib m{k}.mtl\n")).collect();
    let path = write(&model.join("m.obj"), format!("{libraries}{OBJ_TRIANGLE}usemtl m1\nf 1 2 3\n"));
    match load_obj(&path, &ObjOptions { limits: LoadLimits { decoded_bytes: 64 << 20, ..Default::default() }, ..Default::default() }) {
        Err(Error::Limit { limit: "decoded_bytes", at, .. }) => assert_eq!(at, "line 88 (mtllib)"),
        other => panic!("{}", other.map(|_| "loaded".to_string()).unwrap_or_else(|e| e.to_string())),
    }
    // 100,000 objects of one face each: 100,000 meshes and a default material to make.
    let objects: String = (0..100_000).map(|i| format!("o x{i}\nf 1 2 3\n")).collect();
    let path = write(&model.join("many.obj"), format!("{OBJ_TRIANGLE}{objects}"));
    match load_obj(&path, &ObjOptions::default()) {
        Err(Error::Limit { limit: "objects", value: 100_001, at, .. }) => assert_eq!(at, "the file"),
        other => panic!("{}", other.map(|_| "loaded".to_string()).unwrap_or_else(|e| e.to_string())),
    }
    let generous = ObjOptions { limits: LoadLimits { objects: 200_000, ..Default::default() }, ..Default::default() };
    assert_eq!(load_obj(&path, &generous).unwrap().meshes.len(), 100_000, "within raised limits it loads");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_face_of_twenty_thousand_corners_is_triangulated_exactly() {
    // A star: every other corner reflex, the ears long slivers (what makes ear clipping slow).
    let dir = case("obj-star");
    let n = 20_000;
    let corners: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let (s, c) = (std::f64::consts::TAU * i as f64 / n as f64).sin_cos();
            let r = if i % 2 == 0 { 1.0 } else { 0.6 };
            (r * c, r * s)
        })
        .collect();
    let mut text: String = corners.iter().map(|(x, y)| format!("v {x:.7} {y:.7} 0\n")).collect();
    text.push_str(&format!("f {}\n", (1..=n).map(|i| i.to_string()).collect::<Vec<_>>().join(" ")));
    let path = write(&dir.join("model/star.obj"), text);
    let mesh = &load_obj(&path, &ObjOptions::default()).unwrap().meshes[0].data;
    assert_eq!(mesh.indices.len(), 3 * (n - 2));
    let p = |i: u32| mesh.positions[i as usize].as_dvec3();
    let mut area = 0.0;
    for t in mesh.indices.chunks_exact(3) {
        let z = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).z * 0.5;
        assert!(z > -1e-9, "every triangle faces +z, as the face does: {t:?}");
        area += z;
    }
    let polygon: f64 = (0..n).map(|i| corners[i].0 * corners[(i + 1) % n].1 - corners[(i + 1) % n].0 * corners[i].1).sum::<f64>() * 0.5;
    assert!((area - polygon).abs() < 1e-4 * polygon, "triangles cover {area}, the face {polygon}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn textures_of_one_image_share_one_gpu_copy_and_copies_are_budgeted() {
    use lucerna::prelude::*;
    use lucerna::scene::GltfScene;
    let dir = case("gltf-texture-copies");
    let model = dir.join("model");
    write(&model.join("tri.bin"), triangle_bytes());
    write(&model.join("grey.png"), png(256, 256));
    // 50 textures of the one image, each the map of a material of its own; 256 KiB per copy.
    let textures = |sampler: &dyn Fn(usize) -> &'static str| -> String {
        let textures: Vec<String> = (0..50).map(|i| format!(r#"{{"source": 0{}}}"#, sampler(i))).collect();
        let materials: Vec<String> =
            (0..50).map(|i| format!(r#"{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": {i}}}}}}}"#)).collect();
        let primitives: Vec<String> =
            (0..50).map(|i| format!(r#"{{"attributes": {{"POSITION": 0}}, "indices": 1, "material": {i}}}"#)).collect();
        triangle_gltf("tri.bin", 44, Some("grey.png"))
            .replace(
                r#""textures": [{"source": 0}]"#,
                &format!(r#""textures": [{}], "samplers": [{{"wrapS": 33071}}]"#, textures.join(",")),
            )
            .replace(
                r#""materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]"#,
                &format!(r#""materials": [{}]"#, materials.join(",")),
            )
            .replace(r#"[{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]"#, &format!("[{}]", primitives.join(",")))
    };
    let shared = write(&model.join("shared.gltf"), textures(&|_| ""));
    let two_ways = write(&model.join("two.gltf"), textures(&|i| if i == 7 { r#", "sampler": 0"# } else { "" }));
    let options = GltfOptions { limits: LoadLimits { decoded_bytes: 480 << 10, ..Default::default() }, ..Default::default() };
    let mut outcome = (String::new(), String::new());
    let settings = Settings { width: 16, height: 16, frames: 1, ..Default::default() };
    lucerna::testing::render_scene(&settings, |gfx| {
        let scene = GltfScene::load_with(gfx, &shared, &options)?;
        outcome.0 = format!("{} materials", scene.models[0].as_ref().map_or(0, |m| m.materials.len()));
        outcome.1 = match GltfScene::load_with(gfx, &two_ways, &options) {
            Ok(_) => "loaded".into(),
            Err(e) => e.to_string(),
        };
        Ok(|_: &mut Frame<'_>| Ok(()))
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(outcome.0, "50 materials", "one copy of the image serves all 50");
    assert!(
        outcome.1.contains(
            "textures[7]: a 256 × 256 texture of images[0] on the GPU takes the load to 524288 bytes, past LoadLimits::decoded_bytes"
        ),
        "a second way of sampling it is a second copy, and two pass the limit: {}",
        outcome.1
    );
    let _ = std::fs::remove_dir_all(&dir);
}
