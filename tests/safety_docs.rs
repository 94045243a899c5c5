//! Every `unsafe fn` in the library says, in a `# Safety` section of its doc comment, what its
//! caller must guarantee (clippy's `missing_safety_doc` checks public functions only).

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `file:line` of each `unsafe fn` whose doc comment (the `///` lines above it, attributes
/// skipped) has no `# Safety` heading.
fn undocumented(source: &str, file: &str) -> Vec<String> {
    let lines: Vec<&str> = source.lines().collect();
    let mut missing = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let code = line.trim_start();
        let declares = code.split("//").next().unwrap_or_default();
        let is_unsafe_fn = ["unsafe fn ", "unsafe extern \"C\" fn ", "unsafe extern \"system\" fn "]
            .iter()
            .any(|p| declares.starts_with(p) || declares.contains(&format!("pub {p}")) || declares.contains(&format!("pub(crate) {p}")));
        if !is_unsafe_fn {
            continue;
        }
        let mut documented = false;
        for above in lines[..i].iter().rev().map(|l| l.trim_start()) {
            if above.starts_with("#[") {
                continue;
            }
            if !above.starts_with("///") {
                break;
            }
            if above.trim_start_matches('/').trim() == "# Safety" {
                documented = true;
            }
        }
        if !documented {
            missing.push(format!("{file}:{}: {}", i + 1, code));
        }
    }
    missing
}

#[test]
fn every_unsafe_fn_has_a_safety_section() {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    assert!(files.len() > 20, "found only {} source files", files.len());
    let mut missing = Vec::new();
    for file in &files {
        let source = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        missing.extend(undocumented(&source, &file.display().to_string()));
    }
    assert!(missing.is_empty(), "unsafe fns without a `# Safety` doc section:\n{}", missing.join("\n"));
}

#[test]
fn the_check_itself_finds_a_missing_section_and_accepts_a_present_one() {
    let bad = "/// Does a thing.\n#[inline]\npub unsafe fn thing() {}\n";
    let good = "/// Does a thing.\n///\n/// # Safety\n/// The caller holds the lock.\npub(crate) unsafe fn thing() {}\n";
    assert_eq!(undocumented(bad, "bad.rs"), vec!["bad.rs:3: pub unsafe fn thing() {}".to_string()]);
    assert!(undocumented(good, "good.rs").is_empty());
}
