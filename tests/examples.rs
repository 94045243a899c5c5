//! The examples as a curriculum: the first one stays short, and the ones written against the
//! high-level API name no Vulkan type (they run unchanged on GL).

/// Lines of code in an example: not blank, not a comment, not a `use` line.
fn code_lines(source: &str) -> Vec<&str> {
    source
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("//") && !l.starts_with("use ") && !l.starts_with("#["))
        .collect()
}

fn example(name: &str) -> String {
    let path = format!("{}/examples/{name}.rs", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn the_first_example_draws_a_lit_textured_cube_in_at_most_twelve_lines() {
    let source = example("cube");
    let lines = code_lines(&source);
    assert!(lines.len() <= 12, "cube.rs has {} lines of code:\n{}", lines.len(), lines.join("\n"));
    for needed in ["load_texture", "Model::from_mesh", "Camera::look_at", "Light::", ".draw("] {
        assert!(source.contains(needed), "cube.rs should show {needed}");
    }
}

#[test]
fn high_level_examples_name_no_vulkan_type() {
    for name in ["cube", "triangle", "text", "showcase", "meshes", "viewer", "terrain", "voxels", "caves", "anchor"] {
        let source = example(name);
        for (i, line) in source.lines().enumerate() {
            assert!(!line.contains("vk::") && !line.contains("ash::"), "examples/{name}.rs:{}: {line}", i + 1);
        }
    }
}

#[test]
fn counting_skips_comments_blank_and_use_lines() {
    assert_eq!(code_lines("//! doc\nuse a::b;\n\nfn main() {\n    // note\n}\n"), vec!["fn main() {", "}"]);
}
