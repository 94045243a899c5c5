//! How much one load may read and make: [`LoadLimits`], and the budget a load spends them from.
//!
//! A model file from someone else can be small and still ask for a lot: a 260 KB PNG that
//! decodes to a gigabyte, one accessor drawn by thousands of meshes, a million empty objects,
//! a material library named ten thousand times. Every loader charges what it is about to read
//! or make to a [`Budget`] first, so such a file is an error naming the limit it passed before
//! the memory is taken. The defaults keep one load of an untrusted file within about 2 GiB
//! resident on lavapipe (decoded data on the CPU, and again on the "GPU", which is host memory
//! there); an app loading files it trusts raises them.

/// Most pixels one side of an image may have (also the largest 2D image Vulkan devices
/// commonly allow).
pub const MAX_IMAGE_SIDE: u32 = 16384;

const MIB: u64 = 1 << 20;

/// Limits on one load (a model with its material libraries, buffers and images, or one image
/// file). Going past one is [`Error::Limit`](crate::Error::Limit), naming the file, the limit
/// and the value. Each is overridable: `LoadLimits { decoded_bytes: 4 << 30, ..Default::default() }`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LoadLimits {
    /// Bytes of any one file read: the model, a material library, a glTF buffer or an image
    /// file (a glTF buffer reads only its declared `byteLength`, which must be within this).
    /// Default 256 MiB.
    pub file_bytes: u64,
    /// Bytes read from all of a load's files together. Default 512 MiB.
    pub read_bytes: u64,
    /// Pixels of all the images one load decodes together (each also at most 16384 on a side).
    /// Default 128 Mi pixels (a 16384 × 8192 image, or 32 of 2048 × 2048).
    pub image_pixels: u64,
    /// Bytes of everything one load decodes: images (4 per pixel, RGBA8), vertices, indices,
    /// animation keys and skins. Default 512 MiB.
    pub decoded_bytes: u64,
    /// Objects one load may make, each GPU objects or tracks of its own whatever its size:
    /// meshes (a glTF primitive each), materials (an OBJ's: those its meshes use), textures,
    /// skins and animation channels. Default 65,536.
    pub objects: u64,
}

impl Default for LoadLimits {
    fn default() -> Self {
        LoadLimits { file_bytes: 256 * MIB, read_bytes: 512 * MIB, image_pixels: 128 * MIB, decoded_bytes: 512 * MIB, objects: 65_536 }
    }
}

impl LoadLimits {
    /// No limit but what the machine has (and 16384 pixels on an image's side): for files the
    /// app made or trusts.
    pub fn unlimited() -> Self {
        LoadLimits { file_bytes: u64::MAX, read_bytes: u64::MAX, image_pixels: u64::MAX, decoded_bytes: u64::MAX, objects: u64::MAX }
    }
}

/// A limit a load went past: which, what was asked, and how much was allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Overrun {
    /// The [`LoadLimits`] field.
    pub limit: &'static str,
    /// What needed it ("a 16384 × 16384 image", "the file").
    pub what: String,
    /// What the load would have used, counting what it used before.
    pub value: u64,
    /// The limit.
    pub max: u64,
}

impl std::fmt::Display for Overrun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let unit = |n: u64| match self.limit {
            "image_pixels" => format!("{n} pixels"),
            "objects" => format!("{n} objects"),
            _ if n >= 10 * MIB => format!("{} MiB", n / MIB),
            _ => format!("{n} bytes"),
        };
        write!(
            f,
            "{} takes the load to {}, past LoadLimits::{} = {} (raise it in the load options to load this file)",
            self.what,
            unit(self.value),
            self.limit,
            unit(self.max)
        )
    }
}

impl Overrun {
    /// The [`Error::Limit`](crate::Error::Limit) of a load of `path`, at `at` in it.
    pub fn into_error(self, path: &std::path::Path, at: impl Into<String>) -> crate::Error {
        crate::Error::Limit {
            path: path.to_path_buf(),
            at: at.into(),
            limit: self.limit,
            value: self.value,
            max: self.max,
            reason: self.to_string(),
        }
    }
}

/// What one load has spent of its limits so far.
#[derive(Debug, Clone)]
pub(crate) struct Budget {
    limits: LoadLimits,
    read: u64,
    pixels: u64,
    decoded: u64,
    objects: u64,
}

impl Budget {
    /// A fresh budget of `limits`.
    pub fn new(limits: &LoadLimits) -> Self {
        Budget { limits: *limits, read: 0, pixels: 0, decoded: 0, objects: 0 }
    }

    /// The limits it spends.
    pub fn limits(&self) -> &LoadLimits {
        &self.limits
    }

    /// `bytes` more read from files (each file also within `file_bytes`: [`Budget::file`]).
    pub fn read(&mut self, what: impl FnOnce() -> String, bytes: u64) -> Result<(), Overrun> {
        spend(&mut self.read, bytes, self.limits.read_bytes, "read_bytes", what)
    }

    /// One file of `bytes` fits `file_bytes` (nothing is spent).
    pub fn file(&self, what: impl FnOnce() -> String, bytes: u64) -> Result<(), Overrun> {
        let mut used = 0;
        spend(&mut used, bytes, self.limits.file_bytes, "file_bytes", what)
    }

    /// An image of `width × height` pixels about to be decoded to RGBA8: its pixels and its
    /// bytes.
    pub fn image(&mut self, width: u32, height: u32) -> Result<(), Overrun> {
        let pixels = u64::from(width) * u64::from(height);
        let what = || format!("a {width} × {height} image");
        spend(&mut self.pixels, pixels, self.limits.image_pixels, "image_pixels", what)?;
        spend(&mut self.decoded, pixels * 4, self.limits.decoded_bytes, "decoded_bytes", what)
    }

    /// `bytes` more of decoded data (vertices, indices, keys).
    pub fn decoded(&mut self, what: impl FnOnce() -> String, bytes: u64) -> Result<(), Overrun> {
        spend(&mut self.decoded, bytes, self.limits.decoded_bytes, "decoded_bytes", what)
    }

    /// `count` more objects (meshes, materials, textures, animations).
    pub fn objects(&mut self, what: impl FnOnce() -> String, count: u64) -> Result<(), Overrun> {
        spend(&mut self.objects, count, self.limits.objects, "objects", what)
    }
}

/// Adds `amount` to `used` when the sum stays within `max`; the overrun otherwise (nothing
/// spent).
fn spend(used: &mut u64, amount: u64, max: u64, limit: &'static str, what: impl FnOnce() -> String) -> Result<(), Overrun> {
    let value = used.saturating_add(amount);
    if value > max {
        return Err(Overrun { limit, what: what(), value, max });
    }
    *used = value;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_spends_until_a_limit_and_names_it() {
        let mut budget = Budget::new(&LoadLimits { decoded_bytes: 100, ..Default::default() });
        assert!(budget.decoded(|| "positions".into(), 60).is_ok());
        let over = budget.decoded(|| "normals".into(), 41).unwrap_err();
        assert_eq!((over.limit, over.value, over.max), ("decoded_bytes", 101, 100));
        assert_eq!(
            over.to_string(),
            "normals takes the load to 101 bytes, past LoadLimits::decoded_bytes = 100 bytes (raise it in the load options to load this file)"
        );
        assert!(budget.decoded(|| "normals".into(), 40).is_ok(), "a refused charge spends nothing");
    }

    #[test]
    fn an_image_spends_pixels_and_four_bytes_each() {
        let mut budget = Budget::new(&LoadLimits::default());
        assert!(budget.image(8192, 8192).is_ok());
        let over = budget.image(16384, 16384).unwrap_err();
        assert_eq!(over.limit, "image_pixels");
        assert!(over.to_string().starts_with("a 16384 × 16384 image takes the load to 335544320 pixels"), "{over}");
        let mut budget = Budget::new(&LoadLimits { image_pixels: u64::MAX, ..Default::default() });
        assert_eq!(budget.image(16384, 16384).unwrap_err().limit, "decoded_bytes");
    }

    #[test]
    fn files_are_measured_one_by_one_and_reads_add_up() {
        let mut budget = Budget::new(&LoadLimits { file_bytes: 10, read_bytes: 15, ..Default::default() });
        assert!(budget.file(|| "a".into(), 10).is_ok() && budget.file(|| "a".into(), 10).is_ok());
        assert_eq!(budget.file(|| "the file".into(), 11).unwrap_err().limit, "file_bytes");
        assert!(budget.read(|| "a".into(), 10).is_ok());
        assert_eq!(budget.read(|| "b".into(), 10).unwrap_err().value, 20);
        assert!(LoadLimits::unlimited().objects == u64::MAX && Budget::new(&LoadLimits::unlimited()).image(16384, 16384).is_ok());
    }
}
