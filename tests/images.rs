//! Image decoding on real files (tests/data/png): every good PngSuite file decodes to the right
//! size and colours; every corrupt one is an error naming the file; bombs are refused.

use std::path::{Path, PathBuf};

use lucerna::asset::{decode_image, load_image};

fn files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/png").join(dir);
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir).into_iter().flatten().flatten().map(|e| e.path()).collect();
    out.sort();
    out
}

#[test]
fn good_pngs_of_every_kind_decode() {
    let good = files("good");
    assert!(good.len() >= 10);
    for path in &good {
        let image = load_image(path).unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with("bas") {
            assert_eq!(image.dimensions(), (32, 32), "{name}: PngSuite basics are 32x32");
        }
        assert!(image.width() > 0 && image.height() > 0);
    }
    // 16-bit grey and 1-bit grey convert to 8-bit RGBA with R = G = B.
    for name in ["basn0g16.png", "basn0g01.png"] {
        let path = good.iter().find(|p| p.ends_with(name)).unwrap_or_else(|| panic!("{name} missing"));
        let image = load_image(path).unwrap_or_else(|e| panic!("{e}"));
        assert!(image.pixels().all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2] && p.0[3] == 255), "{name}");
    }
}

#[test]
fn corrupt_pngs_are_errors_naming_the_file() {
    let corrupt = files("corrupt");
    assert_eq!(corrupt.len(), 8);
    for path in &corrupt {
        match load_image(path) {
            Ok(image) => panic!("{} decoded to {}x{} but is corrupt", path.display(), image.width(), image.height()),
            Err(e) => assert!(e.to_string().contains(&*path.to_string_lossy()), "{e}"),
        }
    }
}

#[test]
fn a_decompression_bomb_is_refused() {
    // A valid PNG header claiming 100000 x 100000 pixels: refused before any allocation.
    let mut png = Vec::new();
    png.extend_from_slice(b"\x89PNG\r\n\x1a\n");
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(b"IHDR");
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    png.extend_from_slice(&13u32.to_be_bytes());
    png.extend_from_slice(&ihdr);
    png.extend_from_slice(&crc32(&ihdr).to_be_bytes());
    let err = decode_image("bomb.png", &png).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("bomb.png") && err.to_lowercase().contains("limit"), "{err}");
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

#[test]
fn jpeg_textures_decode() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/obj/learn-wgpu-cube/cube-diffuse.jpg");
    let image = load_image(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(image.width() > 0);
}
