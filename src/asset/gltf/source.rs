//! Where a glTF file's bytes come from: the GLB binary chunk, base64 `data:` URIs, or files
//! the `.gltf` names (percent-encoded names decoded), each confined to the model's folder by
//! the load's [`ReferencePolicy`](crate::asset::ReferencePolicy) and read no further than its
//! declared `byteLength`; images decoded within the load's limits. Each failure names the JSON
//! path.

use std::path::PathBuf;

use base64::Engine;

use super::Located;
use crate::asset::file::{self, FileError};
use crate::asset::limits::Budget;
use crate::asset::reference::Confinement;

/// Each buffer's bytes; the GLB chunk is moved, not copied (only the first buffer may use it).
pub(super) fn buffers(
    document: &gltf::Document,
    blob: &mut Option<Vec<u8>>,
    confinement: &Confinement,
    budget: &mut Budget,
) -> Result<Vec<Vec<u8>>, Located> {
    let mut out = Vec::new();
    for buffer in document.buffers() {
        let at = format!("buffers[{}]", buffer.index());
        let declared = buffer.length() as u64;
        let bytes = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| Located::new(&at, "refers to the GLB binary chunk, but the file has none (or another buffer took it)"))?,
            gltf::buffer::Source::Uri(uri) => match data_uri(uri, &format!("{at}.uri"))? {
                Some(bytes) => bytes,
                None => {
                    let path = file_path(confinement, uri, &format!("{at}.uri"))?;
                    file::read_prefix(&path, declared, budget).map_err(|e| file_error(e, &path, &format!("{at}.uri")))?
                }
            },
        };
        if (bytes.len() as u64) < declared {
            return Err(Located::new(format!("{at}.byteLength"), format!("declares {declared} bytes, but its data has {}", bytes.len())));
        }
        out.push(bytes);
    }
    Ok(out)
}

/// Each image decoded to RGBA8, its pixels spent from `budget` before it is decoded.
pub(super) fn images(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
    confinement: &Confinement,
    budget: &mut Budget,
) -> Result<Vec<image::RgbaImage>, Located> {
    let mut out = Vec::new();
    for image in document.images() {
        let at = format!("images[{}]", image.index());
        let decoded = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let buffer = &buffers[view.buffer().index()];
                decode(&buffer[view.offset()..view.offset() + view.length()], &at, budget)?
            }
            gltf::image::Source::Uri { uri, .. } => match data_uri(uri, &format!("{at}.uri"))? {
                Some(bytes) => decode(&bytes, &at, budget)?,
                None => {
                    let path = file_path(confinement, uri, &format!("{at}.uri"))?;
                    let bytes = file::read(&path, budget).map_err(|e| file_error(e, &path, &format!("{at}.uri")))?;
                    decode(&bytes, &at, budget)?
                }
            },
        };
        out.push(decoded);
    }
    Ok(out)
}

fn decode(bytes: &[u8], at: &str, budget: &mut Budget) -> Result<image::RgbaImage, Located> {
    crate::asset::image::decode_budgeted(bytes, budget).map_err(|e| match e {
        crate::asset::image::DecodeError::Limit(over) => Located::limit(at, over),
        other => Located::new(at, format!("cannot decode the image: {}", other.reason())),
    })
}

fn file_error(e: FileError, path: &std::path::Path, at: &str) -> Located {
    match e {
        FileError::Limit(over) => Located::limit(at, over),
        other => Located::new(at, other.reason(path)),
    }
}

/// The bytes of a base64 `data:` URI; `None` for any other URI.
fn data_uri(uri: &str, at: &str) -> Result<Option<Vec<u8>>, Located> {
    let Some(rest) = uri.strip_prefix("data:") else { return Ok(None) };
    let (header, payload) = rest.split_once(',').ok_or_else(|| Located::new(at, "a data URI without a ',' before its payload"))?;
    if !header.ends_with(";base64") {
        return Err(Located::new(at, format!("data URI `{}` is not base64 (only base64 data URIs are supported)", clip(header))));
    }
    base64::engine::general_purpose::STANDARD
        .decode(payload.trim_end())
        .map(Some)
        .map_err(|e| Located::new(at, format!("bad base64 in the data URI: {e}")))
}

/// The file a (non-`data:`) `uri` names, percent-decoded, as the load's confinement allows it;
/// other schemes refused.
fn file_path(confinement: &Confinement, uri: &str, at: &str) -> Result<PathBuf, Located> {
    let decoded =
        urlencoding::decode(uri).map_err(|e| Located::new(at, format!("URI `{}` is not valid percent-encoded UTF-8: {e}", clip(uri))))?;
    let path = match uri.split_once("://") {
        Some(("file", _)) if !confinement.allows_absolute() => {
            return Err(Located::refused(at, clip(uri), format!("is a file:// URI; {}", confinement.rule())));
        }
        Some(("file", _)) => decoded.strip_prefix("file://").unwrap_or(&decoded).to_string(),
        Some((scheme, _)) => {
            return Err(Located::new(at, format!("URI scheme `{scheme}` is not supported (only relative files and data URIs)")));
        }
        None => decoded.into_owned(),
    };
    confinement.resolve(confinement.folder(), &path).map_err(|reason| Located::refused(at, clip(uri), reason))
}

/// At most 60 characters of `s`, for messages about data that may be megabytes long.
fn clip(s: &str) -> String {
    if s.chars().count() <= 60 { s.to_string() } else { format!("{}…", s.chars().take(60).collect::<String>()) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::ReferencePolicy;

    #[test]
    fn data_uris_decode_and_bad_base64_is_named() {
        assert_eq!(data_uri("data:application/octet-stream;base64,AAEC", "buffers[0].uri").unwrap(), Some(vec![0, 1, 2]));
        let e = data_uri("data:application/octet-stream;base64,A*EC", "buffers[0].uri").unwrap_err();
        assert!(e.at == "buffers[0].uri" && e.reason.contains("bad base64"), "{e:?}");
        let e = data_uri("data:text/plain,hello", "images[1].uri").unwrap_err();
        assert!(e.reason.contains("not base64"), "{e:?}");
        assert_eq!(data_uri("box.bin", "buffers[0].uri").unwrap(), None);
    }

    #[test]
    fn files_are_percent_decoded_confined_and_other_schemes_refused() {
        let here = std::env::temp_dir().join(format!("lucerna-gltf-source-{}", std::process::id()));
        std::fs::create_dir_all(&here).unwrap();
        let confined = Confinement::new(&here, &ReferencePolicy::Confined);
        let folder = confined.folder().to_path_buf();
        assert_eq!(file_path(&confined, "My%20Box.bin", "b").unwrap(), folder.join("My Box.bin"));
        assert!(file_path(&confined, "https://example.com/x.bin", "b").unwrap_err().reason.contains("https"));
        let e = file_path(&confined, "file:///etc/passwd", "buffers[0].uri").unwrap_err();
        assert!(e.reason.starts_with("is a file:// URI") && e.at == "buffers[0].uri", "{e:?}");
        let e = file_path(&confined, "%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/etc/passwd", "b").unwrap_err();
        assert!(e.reason.starts_with("leads outside the model's folder"), "{e:?}");
        let anywhere = Confinement::new(&here, &ReferencePolicy::Anywhere);
        assert_eq!(file_path(&anywhere, "file:///etc/pass%77d", "b").unwrap(), PathBuf::from("/etc/passwd"));
        let _ = std::fs::remove_dir_all(&here);
    }
}
