//! Every finding of `make fuzz` (a crash, a hang, an allocation past the limits), kept as a file
//! under `tests/data/fuzz/TARGET/`, replayed through the fuzz target's own function
//! (`fuzz/fuzz_targets/harness.rs`): each must now end, in an error or a result, without a panic.

#[path = "../fuzz/fuzz_targets/harness.rs"]
mod harness;

use std::path::Path;

/// The findings kept for `target`.
fn findings(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(target);
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().is_file() && e.path().extension().is_none_or(|x| x != "md"))
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
        .collect();
    out.sort();
    out
}

fn replay(target: &str, run: fn(&[u8])) -> usize {
    let cases = findings(target);
    for (name, bytes) in &cases {
        if std::panic::catch_unwind(|| run(bytes)).is_err() {
            panic!("tests/data/fuzz/{target}/{name}: the {target} fuzz target panicked");
        }
    }
    cases.len()
}

#[test]
fn obj_findings_end_cleanly() {
    replay("obj", harness::obj);
}

#[test]
fn gltf_findings_end_cleanly() {
    replay("gltf", harness::gltf);
}

#[test]
fn image_findings_end_cleanly() {
    replay("image", harness::image);
}

#[test]
fn input_script_findings_end_cleanly() {
    replay("input_script", harness::input_script);
}

#[test]
fn font_layout_findings_end_cleanly() {
    replay("font_layout", harness::font_layout);
}
