//! Image files (PNG, JPEG) decoded to RGBA8 within a load's limits, so a decompression bomb
//! or absurd dimensions are an error instead of an exhausted machine.
//!
//! An image decodes into one buffer: its pixels land there in the file's own layout (grey, grey
//! and alpha, RGB, 16-bit) and are widened or narrowed to RGBA8 in place. The 16384 × 16384 grey
//! PNG that once took three copies at once now peaks at its RGBA8 size.

use std::path::Path;

use image::{ColorType, ImageDecoder, ImageReader, RgbaImage};

use super::file::{self, FileError};
use super::limits::{Budget, LoadLimits, MAX_IMAGE_SIDE, Overrun};
use crate::error::{Error, Result};

/// Largest width or height accepted (also the largest 2D image Vulkan devices commonly allow).
pub const MAX_DIMENSION: u32 = MAX_IMAGE_SIDE;

/// Loads a PNG or JPEG file as RGBA8 (grey, grey+alpha, palette, RGB and 16-bit are converted;
/// interlaced PNGs decode too) within the default [`LoadLimits`]. The error names the file.
pub fn load_image(path: impl AsRef<Path>) -> Result<RgbaImage> {
    load_image_with(path, &LoadLimits::default())
}

/// [`load_image`] within `limits`.
pub fn load_image_with(path: impl AsRef<Path>, limits: &LoadLimits) -> Result<RgbaImage> {
    let path = path.as_ref();
    let mut budget = Budget::new(limits);
    load_budgeted(path, &mut budget)
}

/// Decodes PNG or JPEG bytes held in memory (within the default limits); `name` names them in
/// errors.
pub fn decode_image(name: &str, bytes: &[u8]) -> Result<RgbaImage> {
    decode_image_with(name, bytes, &LoadLimits::default())
}

/// [`decode_image`] within `limits`.
pub fn decode_image_with(name: &str, bytes: &[u8], limits: &LoadLimits) -> Result<RgbaImage> {
    decode_budgeted(bytes, &mut Budget::new(limits)).map_err(|e| e.into_error(Path::new(name)))
}

/// An image file read and decoded, spending `budget`.
pub(crate) fn load_budgeted(path: &Path, budget: &mut Budget) -> Result<RgbaImage> {
    let bytes = file::read(path, budget).map_err(|e| match e {
        FileError::Io(source) => Error::io(path, source),
        FileError::Limit(over) => over.into_error(path, "the file"),
        FileError::NotRegular(kind) => {
            Error::io(path, std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("is {kind}, not a regular file")))
        }
    })?;
    decode_budgeted(&bytes, budget).map_err(|e| e.into_error(path))
}

/// Why bytes did not decode.
#[derive(Debug)]
pub(crate) enum DecodeError {
    /// The codec's reason.
    Image(image::ImageError),
    /// The image passes a limit.
    Limit(Overrun),
}

impl DecodeError {
    /// The error of an image named `path`.
    pub fn into_error(self, path: &Path) -> Error {
        match self {
            DecodeError::Image(source) => Error::Image { path: path.to_path_buf(), source },
            DecodeError::Limit(over) => over.into_error(path, "the image"),
        }
    }

    /// The reason, in words.
    pub fn reason(&self) -> String {
        match self {
            DecodeError::Image(e) => e.to_string(),
            DecodeError::Limit(over) => over.to_string(),
        }
    }
}

/// PNG or JPEG bytes decoded to RGBA8, the image's pixels and bytes spent from `budget` before
/// anything is allocated.
pub(crate) fn decode_budgeted(bytes: &[u8], budget: &mut Budget) -> Result<RgbaImage, DecodeError> {
    let mut reader = ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| DecodeError::Image(e.into()))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_DIMENSION);
    limits.max_image_height = Some(MAX_DIMENSION);
    // The decoder's own allocations (the pixels, PNG text chunks, JPEG scans) stay within what
    // the load has left to decode.
    limits.max_alloc = Some(budget.limits().decoded_bytes.min(8 << 30));
    reader.limits(limits);
    let decoder = reader.into_decoder().map_err(DecodeError::Image)?;
    let (width, height) = decoder.dimensions();
    budget.image(width, height).map_err(DecodeError::Limit)?;
    let pixels = width as usize * height as usize;
    let color = decoder.color_type();
    let native = usize::try_from(decoder.total_bytes()).unwrap_or(usize::MAX);
    // A 16-bit image decodes to more than its RGBA8 result before it is narrowed.
    let extra = (native as u64).saturating_sub(pixels as u64 * 4);
    if extra > 0 {
        budget
            .decoded(|| format!("a {width} × {height} 16-bit image, before it is narrowed to 8 bits"), extra)
            .map_err(DecodeError::Limit)?;
    }
    let Some(widen) = Widen::of(color) else {
        // Not from PNG or JPEG in practice (float formats): the library's conversion.
        let decoded = image::DynamicImage::from_decoder(decoder).map_err(DecodeError::Image)?;
        return Ok(decoded.to_rgba8());
    };
    let mut buffer = vec![0u8; native.max(pixels * 4)];
    decoder.read_image(&mut buffer[..native]).map_err(DecodeError::Image)?;
    widen.to_rgba8_in_place(&mut buffer, pixels);
    buffer.truncate(pixels * 4);
    RgbaImage::from_raw(width, height, buffer).ok_or_else(|| {
        DecodeError::Image(image::ImageError::Parameter(image::error::ParameterError::from_kind(
            image::error::ParameterErrorKind::DimensionMismatch,
        )))
    })
}

/// A layout PNG and JPEG decode to, and how one of its pixels becomes RGBA8.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Widen {
    /// Channels: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA.
    channels: usize,
    /// Bytes per channel: 1 or 2 (16-bit, native byte order).
    depth: usize,
}

impl Widen {
    fn of(color: ColorType) -> Option<Widen> {
        let (channels, depth) = match color {
            ColorType::L8 => (1, 1),
            ColorType::La8 => (2, 1),
            ColorType::Rgb8 => (3, 1),
            ColorType::Rgba8 => (4, 1),
            ColorType::L16 => (1, 2),
            ColorType::La16 => (2, 2),
            ColorType::Rgb16 => (3, 2),
            ColorType::Rgba16 => (4, 2),
            _ => return None,
        };
        Some(Widen { channels, depth })
    }

    /// `buffer` holds `pixels` pixels of this layout from its start; afterwards its first
    /// `pixels × 4` bytes are the same pixels in RGBA8. Pixels move to where they belong
    /// without a second buffer: from the last one down when they grow (a pixel's new place
    /// never reaches a pixel not yet moved), from the first one up when they shrink.
    fn to_rgba8_in_place(self, buffer: &mut [u8], pixels: usize) {
        let size = self.channels * self.depth;
        if size == 4 && self.depth == 1 {
            return; // RGBA8 already
        }
        let convert = |buffer: &mut [u8], i: usize| {
            let source = &buffer[i * size..i * size + size];
            let channel = |c: usize| match self.depth {
                1 => source[c],
                // The image crate's rounding from 16 bits to 8.
                _ => ((u32::from(u16::from_ne_bytes([source[2 * c], source[2 * c + 1]])) + 128) / 257) as u8,
            };
            let rgba = match self.channels {
                1 => [channel(0), channel(0), channel(0), 255],
                2 => [channel(0), channel(0), channel(0), channel(1)],
                3 => [channel(0), channel(1), channel(2), 255],
                _ => [channel(0), channel(1), channel(2), channel(3)],
            };
            buffer[i * 4..i * 4 + 4].copy_from_slice(&rgba);
        };
        if size < 4 {
            (0..pixels).rev().for_each(|i| convert(buffer, i));
        } else {
            (0..pixels).for_each(|i| convert(buffer, i));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each layout's pixels, widened in place, against the image crate's own conversion.
    #[test]
    fn every_layout_widens_in_place_as_the_image_crate_converts() {
        let (w, h) = (7u32, 5u32);
        let value = |i: u32| ((i * 37 + 11) as u16).wrapping_mul(251);
        let images: Vec<image::DynamicImage> = vec![
            image::GrayImage::from_fn(w, h, |x, y| image::Luma([value(x + y * w) as u8])).into(),
            image::GrayAlphaImage::from_fn(w, h, |x, y| image::LumaA([value(x) as u8, value(y) as u8])).into(),
            image::RgbImage::from_fn(w, h, |x, y| image::Rgb([x as u8 * 30, y as u8 * 40, value(x * y) as u8])).into(),
            image::ImageBuffer::<image::Luma<u16>, _>::from_fn(w, h, |x, y| image::Luma([value(x + y * w)])).into(),
            image::ImageBuffer::<image::LumaA<u16>, _>::from_fn(w, h, |x, y| image::LumaA([value(x), value(y)])).into(),
            image::ImageBuffer::<image::Rgb<u16>, _>::from_fn(w, h, |x, y| image::Rgb([value(x), value(y), value(x ^ y)])).into(),
            image::ImageBuffer::<image::Rgba<u16>, _>::from_fn(w, h, |x, y| image::Rgba([value(x), value(y), 7, value(x + y)])).into(),
        ];
        for image in images {
            let widen = Widen::of(image.color()).unwrap();
            let pixels = (w * h) as usize;
            let mut buffer = image.as_bytes().to_vec();
            buffer.resize(buffer.len().max(pixels * 4), 0);
            widen.to_rgba8_in_place(&mut buffer, pixels);
            assert_eq!(&buffer[..pixels * 4], image.to_rgba8().as_raw().as_slice(), "{:?}", image.color());
        }
    }

    #[test]
    fn an_image_past_the_budget_is_refused_before_decoding() {
        let mut png = Vec::new();
        let image = image::GrayImage::from_pixel(64, 64, image::Luma([9]));
        image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
        let limits = LoadLimits { image_pixels: 64 * 63, ..Default::default() };
        let e = decode_image_with("grey.png", &png, &limits).unwrap_err();
        assert!(matches!(&e, Error::Limit { limit: "image_pixels", value: 4096, .. }), "{e}");
        assert!(e.to_string().starts_with("grey.png: the image: a 64 × 64 image takes the load to 4096 pixels"), "{e}");
        let decoded = decode_image("grey.png", &png).unwrap();
        assert!(decoded.pixels().all(|p| p.0 == [9, 9, 9, 255]));
    }
}
