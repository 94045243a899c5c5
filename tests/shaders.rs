//! Every compiled shader module: SPIR-V header, entry point, and the interface the host code
//! relies on (vertex inputs, fragment outputs, push-constant sizes).

use lucerna::backend::shader::{Stage, reflect, spirv_words};
use lucerna::render::shaders::SHADERS;

mod example_shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

fn all() -> impl Iterator<Item = (&'static str, &'static [u8])> {
    SHADERS.iter().chain(example_shaders::SHADERS.iter()).copied()
}

#[test]
fn every_module_is_spirv_with_a_main_entry_point_of_its_stage() {
    let mut count = 0;
    for (name, bytes) in all() {
        let words = spirv_words(name, bytes).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(words[0], 0x0723_0203, "{name}: magic");
        let info = reflect(name, bytes).unwrap_or_else(|e| panic!("{e}"));
        let stage = match name.rsplit('.').next() {
            Some("vert") => Stage::Vertex,
            Some("frag") => Stage::Fragment,
            Some("comp") => Stage::Compute,
            _ => panic!("{name}: unknown extension"),
        };
        assert!(info.entry_points.contains(&(stage, "main".to_string())), "{name}: entry points {:?}", info.entry_points);
        count += 1;
    }
    assert!(count >= 4, "expected the built-in and example shaders, found {count}");
}

#[test]
fn interfaces_match_the_host_layouts() {
    let info = |name: &str| {
        let bytes = all().find(|(n, _)| *n == name).map(|(_, b)| b).unwrap_or_else(|| panic!("{name} not compiled"));
        reflect(name, bytes).unwrap_or_else(|e| panic!("{e}"))
    };
    // colored: vec3 position + vec3 colour, one mat4 (64 bytes) pushed by the showcase.
    let colored = info("colored.vert");
    assert_eq!(colored.inputs, vec![0, 1]);
    assert_eq!(colored.push_constant_size, 64);
    assert_eq!(info("colored.frag").outputs, vec![0]);
    // triangle: vec2 position + vec3 colour, no push constants.
    let triangle = info("triangle.vert");
    assert_eq!(triangle.inputs, vec![0, 1]);
    assert_eq!(triangle.push_constant_size, 0);
    assert_eq!(triangle.outputs, vec![0]);
    assert_eq!(info("triangle.frag").inputs, vec![0]);
}

#[test]
fn malformed_modules_are_rejected_with_the_shader_named() {
    let err = spirv_words("broken.vert", &[1, 2, 3]).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("broken.vert") && err.contains("not a SPIR-V module"), "{err}");
    let err = spirv_words("zeros.frag", &[0; 20]).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("zeros.frag") && err.contains("magic"), "{err}");
}
