//! Emits the static archives `shaderc` (with `prefer-static-linking`) needs on Debian.

use std::path::{Path, PathBuf};

/// In link order: glslang's front end first, SPIRV-Tools last (each uses the ones after it).
const ARCHIVES: &[&str] =
    &["glslang", "MachineIndependent", "OSDependent", "GenericCodeGen", "OGLCompiler", "SPIRV", "HLSL", "SPIRV-Tools-opt", "SPIRV-Tools"];

fn main() {
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    if std::env::var_os("CARGO_FEATURE_BUILD_FROM_SOURCE").is_some() {
        return;
    }
    let dir = library_dir();
    for name in ARCHIVES {
        if !dir.join(format!("lib{name}.a")).exists() {
            println!(
                "cargo:warning=lucerna-shaderc-link: {} has no lib{name}.a; install libshaderc-dev glslang-dev spirv-tools (scripts/install-deps.sh) or enable the build-from-source feature",
                dir.display()
            );
        }
    }
    println!("cargo:rustc-link-search=native={}", dir.display());
    for name in ARCHIVES {
        println!("cargo:rustc-link-lib=static={name}");
    }
    println!("cargo:rustc-link-lib=dylib=stdc++");
}

/// `SHADERC_LIB_DIR` when set, else the first multiarch directory that holds glslang.
fn library_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("SHADERC_LIB_DIR") {
        return PathBuf::from(dir);
    }
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let candidates = [format!("/usr/lib/{arch}-linux-gnu"), "/usr/lib64".to_string(), "/usr/lib".to_string(), "/usr/local/lib".to_string()];
    candidates
        .iter()
        .map(PathBuf::from)
        .find(|d| Path::new(d).join("libglslang.a").exists())
        .unwrap_or_else(|| PathBuf::from(&candidates[0]))
}
