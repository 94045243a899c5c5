//! Where a glTF file's bytes come from: the GLB binary chunk, base64 `data:` URIs, or files
//! next to the `.gltf` (percent-encoded names decoded). Each failure names the JSON path.

use std::path::{Path, PathBuf};

use base64::Engine;

use super::Located;

/// The bytes a `uri` names: a `data:` URI decoded, or a file relative to `folder`.
pub(super) fn uri_bytes(folder: &Path, uri: &str, at: &str) -> Result<Vec<u8>, Located> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest.split_once(',').ok_or_else(|| Located::new(at, "a data URI without a ',' before its payload"))?;
        if !header.ends_with(";base64") {
            return Err(Located::new(at, format!("data URI `{}` is not base64 (only base64 data URIs are supported)", clip(header))));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(payload.trim_end())
            .map_err(|e| Located::new(at, format!("bad base64 in the data URI: {e}")));
    }
    let path = file_path(folder, uri).map_err(|why| Located::new(at, why))?;
    std::fs::read(&path).map_err(|e| Located::new(at, format!("cannot read {}: {e}", path.display())))
}

/// `uri` as a path below `folder` (percent-decoded; other schemes refused).
fn file_path(folder: &Path, uri: &str) -> Result<PathBuf, String> {
    if let Some((scheme, _)) = uri.split_once("://") {
        if scheme != "file" {
            return Err(format!("URI scheme `{scheme}` is not supported (only relative files and data URIs)"));
        }
    }
    let decoded = urlencoding::decode(uri).map_err(|e| format!("URI `{}` is not valid percent-encoded UTF-8: {e}", clip(uri)))?;
    Ok(folder.join(decoded.as_ref()))
}

/// At most 60 characters of `s`, for messages about data that may be megabytes long.
fn clip(s: &str) -> String {
    if s.chars().count() <= 60 { s.to_string() } else { format!("{}…", s.chars().take(60).collect::<String>()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_uris_decode_and_bad_base64_is_named() {
        let here = Path::new(".");
        assert_eq!(uri_bytes(here, "data:application/octet-stream;base64,AAEC", "buffers[0].uri").unwrap(), vec![0, 1, 2]);
        let e = uri_bytes(here, "data:application/octet-stream;base64,A*EC", "buffers[0].uri").unwrap_err();
        assert!(e.at == "buffers[0].uri" && e.reason.contains("bad base64"), "{e:?}");
        let e = uri_bytes(here, "data:text/plain,hello", "images[1].uri").unwrap_err();
        assert!(e.reason.contains("not base64"), "{e:?}");
    }

    #[test]
    fn files_are_percent_decoded_and_other_schemes_refused() {
        assert_eq!(file_path(Path::new("a"), "My%20Box.bin").unwrap(), Path::new("a/My Box.bin"));
        assert!(file_path(Path::new("a"), "https://example.com/x.bin").unwrap_err().contains("https"));
    }
}
