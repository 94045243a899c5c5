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
            assert!(!names_path(line, "vk") && !names_path(line, "ash"), "examples/{name}.rs:{}: {line}", i + 1);
        }
    }
}

/// Whether `line` names a path starting at the crate or module `root` (`vk::Format`, `ash::Device`),
/// as a whole identifier: `hash::hash01` does not name `ash`.
fn names_path(line: &str, root: &str) -> bool {
    let needle = format!("{root}::");
    line.match_indices(&needle).any(|(at, _)| !line[..at].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_'))
}

#[test]
fn a_path_counts_only_as_a_whole_identifier() {
    assert!(names_path("let f = vk::Format::R8;", "vk"));
    assert!(names_path("use ash::Device;", "ash"));
    assert!(names_path("(ash::vk::Format)", "ash"));
    assert!(!names_path("use hash::hash01;", "ash"));
    assert!(!names_path("let x = my_vk::thing;", "vk"));
}

#[test]
fn counting_skips_comments_blank_and_use_lines() {
    assert_eq!(code_lines("//! doc\nuse a::b;\n\nfn main() {\n    // note\n}\n"), vec!["fn main() {", "}"]);
}
