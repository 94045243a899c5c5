//! The shader compiler on real files: outputs, includes, and errors that name file and line.

use std::fs;
use std::path::PathBuf;

use lucerna_build::{BuildError, Options, compile_dir};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lucerna-build-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("src/include")).unwrap_or_else(|e| panic!("{e}"));
    dir
}

#[test]
fn compiles_sources_with_includes_and_writes_an_index() {
    let dir = scratch("ok");
    fs::write(dir.join("src/include/half.glsl"), "float half_of(float x) { return x * 0.5; }\n").unwrap_or_else(|e| panic!("{e}"));
    fs::write(
        dir.join("src/a.frag"),
        "#version 450\n#include \"half.glsl\"\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(half_of(1.0)); }\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let compiled = compile_dir(&dir.join("src"), &dir.join("out"), "shaders", &Options::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(compiled.len(), 1);
    assert_eq!(compiled[0].name, "a.frag");
    assert!(compiled[0].dependencies.iter().any(|d| d.ends_with("half.glsl")), "{:?}", compiled[0].dependencies);
    let spv = fs::read(&compiled[0].spv_path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&spv[..4], &0x0723_0203u32.to_le_bytes());
    let index = fs::read_to_string(dir.join("out/shaders.rs")).unwrap_or_else(|e| panic!("{e}"));
    assert!(index.contains("(\"a.frag\", include_bytes!("), "{index}");
    let _ = fs::remove_dir_all(dir);
}

#[test]
fn a_glsl_error_names_the_file_and_line() {
    let dir = scratch("bad");
    fs::write(dir.join("src/bad.vert"), "#version 450\nvoid main() {\n    gl_Position = vec4(undeclared);\n}\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let err = compile_dir(&dir.join("src"), &dir.join("out"), "shaders", &Options::default()).err();
    let message = err.as_ref().map(|e| e.to_string()).unwrap_or_default();
    assert!(matches!(err, Some(BuildError::Compile { .. })), "{message}");
    assert!(message.contains("bad.vert:3:") && message.contains("undeclared"), "{message}");
    let _ = fs::remove_dir_all(dir);
}

#[test]
fn a_missing_include_is_an_error_naming_it() {
    let dir = scratch("include");
    fs::write(dir.join("src/x.frag"), "#version 450\n#include \"nowhere.glsl\"\nvoid main() {}\n").unwrap_or_else(|e| panic!("{e}"));
    let message =
        compile_dir(&dir.join("src"), &dir.join("out"), "shaders", &Options::default()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("nowhere.glsl") && message.contains("x.frag"), "{message}");
    let _ = fs::remove_dir_all(dir);
}
