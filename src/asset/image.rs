//! Image files (PNG, JPEG) decoded to RGBA8 with limits, so a decompression bomb or absurd
//! dimensions are an error instead of an exhausted machine.

use std::io::{BufRead, Seek};
use std::path::Path;

use image::{ImageReader, RgbaImage};

use crate::error::{Error, Result};

/// Largest width or height accepted (also the largest 2D image Vulkan devices commonly allow).
pub const MAX_DIMENSION: u32 = 16384;
/// Most bytes a decoder may allocate for one image.
pub const MAX_DECODE_BYTES: u64 = 1 << 30;

/// Loads a PNG or JPEG file as RGBA8 (grey, grey+alpha, palette, RGB and 16-bit are converted;
/// interlaced PNGs decode too). The error names the file.
pub fn load_image(path: impl AsRef<Path>) -> Result<RgbaImage> {
    let path = path.as_ref();
    let reader = ImageReader::open(path).map_err(|e| Error::io(path, e))?;
    decode(reader, path)
}

/// Decodes PNG or JPEG bytes held in memory (same limits); `name` names them in errors.
pub fn decode_image(name: &str, bytes: &[u8]) -> Result<RgbaImage> {
    decode(ImageReader::new(std::io::Cursor::new(bytes)), Path::new(name))
}

fn decode<R: BufRead + Seek>(reader: ImageReader<R>, path: &Path) -> Result<RgbaImage> {
    let mut reader = reader.with_guessed_format().map_err(|e| Error::io(path, e))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_DIMENSION);
    limits.max_image_height = Some(MAX_DIMENSION);
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    reader.limits(limits);
    let decoded = reader.decode().map_err(|source| Error::Image { path: path.to_path_buf(), source })?;
    Ok(decoded.to_rgba8())
}
