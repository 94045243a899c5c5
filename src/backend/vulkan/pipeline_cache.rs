//! The device's `VkPipelineCache`, kept on disk between runs so that a pipeline compiled once
//! is loaded, not compiled, by the next process (on a GPU that is most of the first frame).
//!
//! The file lives in the user's cache directory — `$LUCERNA_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/lucerna`, else `$HOME/.cache/lucerna` — never in a repository, and its name
//! carries the vendor, device, driver version and `pipelineCacheUUID`, so another GPU or driver
//! never reads it. `LUCERNA_CACHE_DIR=off` (or empty) keeps the cache in memory only.
//!
//! A cache is an optimisation: a missing, foreign or corrupt file is skipped with a warning
//! (the header is checked here before the driver sees it, as the spec advises), and a failed
//! write only warns. The file is replaced atomically (written beside it, then renamed), so
//! processes sharing it never read half a file.

use std::path::{Path, PathBuf};

use ash::vk;

use crate::error::{Result, VkResultExt};

/// Bytes of `VkPipelineCacheHeaderVersionOne`: length, version, vendor, device, UUID.
const HEADER_SIZE: usize = 16 + vk::UUID_SIZE;

/// A pipeline cache and the file it came from and goes back to.
pub struct DiskPipelineCache {
    /// The cache every pipeline of the device is created through.
    pub handle: vk::PipelineCache,
    /// Where it is saved; `None`: in memory only.
    path: Option<PathBuf>,
    /// Bytes loaded at start (a save writes only when the driver's data differ in size).
    loaded: usize,
    /// The file was unreadable or foreign: rewrite it even with no pipelines in it, so the
    /// warning is not repeated every run (drivers without a cache, like lavapipe, return
    /// just the header).
    replace_file: bool,
}

impl DiskPipelineCache {
    /// Creates the cache, seeded from this device's file when there is a valid one.
    pub fn new(raw: &ash::Device, properties: &vk::PhysicalDeviceProperties) -> Result<Self> {
        let path = cache_dir().map(|dir| dir.join(file_name(properties)));
        let loaded = path.as_deref().map(|p| load(p, properties));
        let replace_file = matches!(loaded, Some(Err(())));
        let data = loaded.and_then(|l| l.ok()).unwrap_or_default();
        let info = vk::PipelineCacheCreateInfo::default().initial_data(&data);
        // SAFETY: valid create info; `data` is empty or has this device's header.
        let handle = match unsafe { raw.create_pipeline_cache(&info, None) } {
            Ok(handle) => handle,
            // A driver may still reject data with a valid header: start empty then.
            Err(_) if !data.is_empty() => {
                log::warn!("lucerna: the driver rejected the pipeline cache; starting an empty one");
                let empty = vk::PipelineCacheCreateInfo::default();
                unsafe { raw.create_pipeline_cache(&empty, None) }.vk("vkCreatePipelineCache", "pipeline cache")?
            }
            Err(e) => return Err(e).vk("vkCreatePipelineCache", "pipeline cache"),
        };
        Ok(DiskPipelineCache { handle, path, loaded: data.len(), replace_file })
    }

    /// Writes the cache to its file (if it has one and it grew), then destroys it.
    ///
    /// # Safety
    /// No pipeline creation may use the cache any more.
    pub unsafe fn save_and_destroy(&mut self, raw: &ash::Device) {
        if let Some(path) = &self.path {
            // SAFETY: the cache belongs to `raw`.
            match unsafe { raw.get_pipeline_cache_data(self.handle) } {
                Ok(data) if self.replace_file || (data.len() > HEADER_SIZE && data.len() != self.loaded) => save(path, &data),
                Ok(_) => {}
                Err(e) => log::warn!("lucerna: vkGetPipelineCacheData failed ({e}); the pipeline cache is not saved"),
            }
        }
        // SAFETY: the caller guarantees no further use.
        unsafe { raw.destroy_pipeline_cache(self.handle, None) };
        self.handle = vk::PipelineCache::null();
    }

    /// The file this cache is saved to, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
}

/// The directory of lucerna's caches, or `None` when caching to disk is off or no home is known.
pub fn cache_dir() -> Option<PathBuf> {
    let non_empty = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(dir) = std::env::var_os("LUCERNA_CACHE_DIR") {
        return (!dir.is_empty() && dir != "off").then(|| PathBuf::from(dir));
    }
    if let Some(xdg) = non_empty("XDG_CACHE_HOME") {
        return Some(PathBuf::from(xdg).join("lucerna"));
    }
    non_empty("HOME").map(|home| PathBuf::from(home).join(".cache").join("lucerna"))
}

/// `pipelines-VENDOR-DEVICE-DRIVER-UUID.bin`, all hex: one file per device and driver build.
pub fn file_name(properties: &vk::PhysicalDeviceProperties) -> String {
    let uuid: String = properties.pipeline_cache_uuid.iter().map(|b| format!("{b:02x}")).collect();
    format!("pipelines-{:04x}-{:04x}-{:08x}-{uuid}.bin", properties.vendor_id, properties.device_id, properties.driver_version)
}

/// Why `data` cannot seed a cache of the device with `properties`, or `None` if it can.
pub fn header_mismatch(data: &[u8], properties: &vk::PhysicalDeviceProperties) -> Option<String> {
    if data.len() < HEADER_SIZE {
        return Some(format!("{} bytes, shorter than the {HEADER_SIZE}-byte header", data.len()));
    }
    let word = |i: usize| u32::from_le_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
    let (length, version, vendor, device) = (word(0), word(4), word(8), word(12));
    if (length as usize) < HEADER_SIZE || length as usize > data.len() {
        return Some(format!("header length {length}"));
    }
    if version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Some(format!("header version {version}"));
    }
    if vendor != properties.vendor_id || device != properties.device_id {
        return Some(format!("made for device {vendor:04x}:{device:04x}"));
    }
    if data[16..HEADER_SIZE] != properties.pipeline_cache_uuid {
        return Some("made by another driver build (pipelineCacheUUID)".into());
    }
    None
}

/// The file's bytes if they suit this device (empty when there is no file yet); `Err` when
/// it cannot be used, with a warning saying why.
fn load(path: &Path, properties: &vk::PhysicalDeviceProperties) -> std::result::Result<Vec<u8>, ()> {
    let data = match std::fs::read(path) {
        Ok(data) => data,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => {
            log::warn!("lucerna: pipeline cache {}: {e}; starting empty", path.display());
            return Err(());
        }
    };
    match header_mismatch(&data, properties) {
        None => Ok(data),
        Some(why) => {
            log::warn!("lucerna: pipeline cache {}: {why}; starting empty (it is rewritten at exit)", path.display());
            Err(())
        }
    }
}

/// Writes `data` to `path` atomically: a temporary file beside it, then a rename.
fn save(path: &Path, data: &[u8]) {
    static SAVES: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = SAVES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let temporary = path.with_extension(format!("tmp.{}.{n}", std::process::id()));
    let result = path
        .parent()
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|()| std::fs::write(&temporary, data))
        .and_then(|()| std::fs::rename(&temporary, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&temporary);
        log::warn!("lucerna: pipeline cache {} not saved: {e}", path.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn properties() -> vk::PhysicalDeviceProperties {
        vk::PhysicalDeviceProperties {
            vendor_id: 0x10005,
            device_id: 0,
            driver_version: 1,
            pipeline_cache_uuid: *b"0123456789abcdef",
            ..Default::default()
        }
    }

    fn header(p: &vk::PhysicalDeviceProperties) -> Vec<u8> {
        let mut data = Vec::new();
        for word in [HEADER_SIZE as u32, 1, p.vendor_id, p.device_id] {
            data.extend_from_slice(&word.to_le_bytes());
        }
        data.extend_from_slice(&p.pipeline_cache_uuid);
        data.extend_from_slice(b"driver data");
        data
    }

    #[test]
    fn a_header_of_this_device_and_driver_is_accepted() {
        assert_eq!(header_mismatch(&header(&properties()), &properties()), None);
    }

    #[test]
    fn foreign_short_or_corrupt_data_is_refused_with_the_reason() {
        let p = properties();
        let short = header_mismatch(&header(&p)[..20], &p).unwrap();
        assert!(short.contains("20 bytes"), "{short}");
        let mut other_device = p;
        other_device.device_id = 7;
        let foreign = header_mismatch(&header(&other_device), &p).unwrap();
        assert!(foreign.contains("10005:0007"), "{foreign}");
        let mut other_driver = p;
        other_driver.pipeline_cache_uuid = [0; 16];
        assert!(header_mismatch(&header(&other_driver), &p).unwrap().contains("pipelineCacheUUID"));
        let mut bad_length = header(&p);
        bad_length[0] = 0xff;
        assert!(header_mismatch(&bad_length, &p).unwrap().contains("header length"));
        let mut bad_version = header(&p);
        bad_version[4] = 9;
        assert!(header_mismatch(&bad_version, &p).unwrap().contains("header version 9"));
    }

    #[test]
    fn the_file_name_names_vendor_device_driver_and_uuid() {
        assert_eq!(file_name(&properties()), "pipelines-10005-0000-00000001-30313233343536373839616263646566.bin");
    }
}
