//! What each fuzz target does with its input, shared with `tests/fuzz_regressions.rs`, which
//! replays every finding kept under `tests/data/fuzz/TARGET/` through the same function. Each
//! function must return (an error is a fine outcome) without a panic, a hang, or an allocation
//! past what the loads' limits allow.

#![allow(dead_code)] // each target uses one function

use std::path::PathBuf;

use lucerna::asset::{GltfOptions, LoadLimits, ObjOptions};

/// The loads' limits: 64 MiB decoded, 16 Mi pixels, 4 MiB files. An allocation of more than
/// 256 MiB (`make fuzz` sets `-malloc_limit_mb=256`) means a budget did not hold.
pub fn limits() -> LoadLimits {
    LoadLimits { file_bytes: 4 << 20, read_bytes: 16 << 20, image_pixels: 16 << 20, decoded_bytes: 64 << 20, objects: 4096 }
}

/// `/dev/shm/lucerna-fuzz-NAME-PID/model` (the temporary folder when there is no /dev/shm),
/// made once, holding `files`.
fn scratch(name: &str, files: &[(&str, &[u8])]) -> PathBuf {
    let base = if std::path::Path::new("/dev/shm").is_dir() { PathBuf::from("/dev/shm") } else { std::env::temp_dir() };
    let dir = base.join(format!("lucerna-fuzz-{name}-{}", std::process::id())).join("model");
    if !dir.is_dir() {
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        for (file, bytes) in files {
            std::fs::write(dir.join(file), bytes).expect("a scratch file");
        }
    }
    dir
}

/// A 4 × 4 PNG, for models that name one.
fn small_png() -> Vec<u8> {
    let mut png = Vec::new();
    let image = image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 100, 50, 255]));
    image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).expect("an encoded PNG");
    png
}

/// OBJ and MTL text through `load_obj`: the input is an OBJ, then optionally a NUL byte and the
/// MTL it names as `m.mtl` (the OBJ is given `mtllib m.mtl` first); `t.png` lies beside them.
pub fn obj(data: &[u8]) {
    let dir = scratch("obj", &[("t.png", &small_png())]);
    let (obj, mtl) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let mut text = b"mtllib m.mtl\n".to_vec();
    text.extend_from_slice(obj);
    std::fs::write(dir.join("m.obj"), &text).expect("the model");
    std::fs::write(dir.join("m.mtl"), mtl).expect("its library");
    let options = ObjOptions { limits: limits(), ..Default::default() };
    if let Ok(model) = lucerna::asset::load_obj(dir.join("m.obj"), &options) {
        for mesh in &model.meshes {
            assert!(mesh.data.validate("fuzzed").is_ok(), "a loaded mesh is valid");
        }
    }
}

/// glTF JSON or GLB bytes through lucerna's checks (`parse_gltf_with`), in a folder holding a
/// buffer `b.bin` (4096 floats) and an image `t.png` that the file may name.
pub fn gltf(data: &[u8]) {
    let bin: Vec<u8> = (0..4096u32).flat_map(|i| (i as f32 * 0.25).to_le_bytes()).collect();
    let dir = scratch("gltf", &[("b.bin", &bin), ("t.png", &small_png())]);
    let options = GltfOptions { limits: limits(), ..Default::default() };
    if let Ok(gltf) = lucerna::asset::gltf::parse_gltf_with("fuzzed.gltf", data, &dir, &options) {
        for mesh in &gltf.meshes {
            for primitive in &mesh.primitives {
                assert!(primitive.data.validate("fuzzed").is_ok(), "a loaded primitive is valid");
            }
        }
        let _ = gltf.world_matrices(gltf.default_scene);
    }
}

/// PNG or JPEG bytes through `decode_image_with` and the limits.
pub fn image(data: &[u8]) {
    if let Ok(image) = lucerna::asset::decode_image_with("fuzzed", data, &limits()) {
        assert_eq!(image.as_raw().len() as u64, u64::from(image.width()) * u64::from(image.height()) * 4);
    }
}

/// An input script (`frame 10 press W`) through `InputScript::parse`, then played into an
/// `Input` for 64 frames.
pub fn input_script(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(script) = lucerna::input::InputScript::parse("fuzzed", text) {
        let mut input = lucerna::input::Input::default();
        for frame in 0..64 {
            script.apply(frame, &mut input);
            input.end_frame();
        }
        let _ = script.events_at(u64::MAX).count();
    }
}

/// A bitmap font's grid description (`GridLayout`, twelve little-endian words: cell, origin,
/// stride, first, per row, count, atlas width and height, scale) checked against its atlas,
/// then the rest of the input measured as text with that cell size and scale.
pub fn font_layout(data: &[u8]) {
    let word = |i: usize| {
        let mut bytes = [0u8; 4];
        for (k, b) in bytes.iter_mut().enumerate() {
            *b = data.get(4 * i + k).copied().unwrap_or(0);
        }
        u32::from_le_bytes(bytes)
    };
    let layout = lucerna::render::text::GridLayout {
        cell: (word(0), word(1)),
        origin: (word(2), word(3)),
        stride: (word(4), word(5)),
        first: word(6),
        per_row: word(7),
        count: word(8),
    };
    let (width, height) = (word(9) % 16385, word(10) % 16385);
    let _ = layout.validate("fuzzed", width, height);
    let text = String::from_utf8_lossy(data.get(48..).unwrap_or_default());
    let _ = lucerna::render::text::measure(&text, layout.cell, word(11));
}
