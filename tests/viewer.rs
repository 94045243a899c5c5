//! The viewer example on real models, against reference images (Tolerance::default()), plus
//! the asset cache: loading the same file twice shares the GPU model.

#[allow(dead_code)]
#[path = "../examples/viewer.rs"]
mod viewer;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use lucerna::Settings;
use lucerna::scene::{Model, ModelOptions};
use lucerna::testing::{Tolerance, assert_scene, render_scene};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/obj").join(rel)
}

fn small() -> Settings {
    Settings { width: 160, height: 120, ..viewer::settings() }
}

#[test]
fn viewer_on_spot_matches_its_reference() {
    let options = ModelOptions { diffuse_map: Some(data("spot/spot_texture.png")), ..Default::default() };
    assert_scene(
        "viewer_spot",
        &small(),
        |gfx| viewer::Viewer::new(gfx, &data("spot/spot_triangulated.obj"), &options),
        Tolerance::default(),
    );
}

#[test]
fn viewer_on_an_ngon_model_matches_its_reference() {
    let options = ModelOptions { flat_normals: true, ..Default::default() };
    assert_scene(
        "viewer_hexasphere",
        &small(),
        |gfx| viewer::Viewer::new(gfx, &data("ngon/hexaSphere.obj"), &options),
        Tolerance::default(),
    );
}

#[test]
fn a_missing_texture_warns_and_the_model_still_loads() {
    // The MTL names textures that are not shipped: neutral fallback, no error.
    let report = render_scene(&small(), |gfx| {
        viewer::Viewer::new(gfx, &data("tinyobjloader/texture-filename-with-whitespace.obj"), &ModelOptions::default())
    });
    assert!(report.is_ok_and(|r| r.validation.errors == 0));
}

#[test]
fn loading_the_same_path_twice_shares_the_model() {
    struct Nothing;
    impl lucerna::App for Nothing {
        fn render(&mut self, _: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
            Ok(())
        }
    }
    let result = render_scene(&Settings { width: 8, height: 8, ..Default::default() }, |gfx| {
        let a = Model::load(gfx, data("learn-wgpu-cube/cube.obj"))?;
        let b = Model::load(gfx, data("learn-wgpu-cube/../learn-wgpu-cube/cube.obj"))?;
        assert!(Arc::ptr_eq(&a, &b), "same file, same model");
        let c = Model::load_with(gfx, data("learn-wgpu-cube/cube.obj"), &ModelOptions { flat_normals: true, ..Default::default() })?;
        assert!(!Arc::ptr_eq(&a, &c), "other options, other model");
        Ok(Nothing)
    });
    assert!(result.is_ok());
}

/// As a new user would: the viewer on every OBJ of the test data renders validation-clean, or
/// (for the two malformed files) fails with the loader's error.
#[test]
fn the_viewer_renders_every_test_model() {
    let mut files = Vec::new();
    let mut stack = vec![data("")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "obj") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 25);
    let settings = Settings { width: 48, height: 36, msaa: lucerna::Msaa::X1, ..viewer::settings() };
    for path in files {
        let result = render_scene(&settings, |gfx| viewer::Viewer::new(gfx, &path, &ModelOptions::default()));
        let name = path.display().to_string();
        match result {
            Ok(report) => assert_eq!(report.validation.errors + report.validation.warnings, 0, "{name}"),
            Err(e) => assert!(name.ends_with("test-nan.obj") || name.ends_with("issue-140-zero-face-idx.obj"), "{name}: {e}"),
        }
    }
}

fn gltf(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf").join(name)
}

#[test]
fn viewer_on_a_textured_gltf_box_matches_its_reference() {
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &gltf("BoxTextured.gltf"), &ModelOptions::default());
    assert_scene("viewer_gltf_box_textured", &small(), init, Tolerance::default());
}

#[test]
fn viewer_on_a_gltf_node_hierarchy_matches_its_reference() {
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &gltf("TextureCoordinateTest.gltf"), &ModelOptions::default());
    assert_scene("viewer_gltf_texture_coordinates", &small(), init, Tolerance::default());
}

#[test]
fn viewer_plays_a_gltf_animation_on_the_virtual_clock() {
    // Frame 90 is t = 1.5 s: the inner box a fifth of the way through its half turn and the
    // outer one lifted to 2.52 (BoxAnimated's channels, sampled on the virtual clock).
    let settings = Settings { frames: 90, ..small() };
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &gltf("BoxAnimated.gltf"), &ModelOptions::default());
    let at_90 = assert_scene("viewer_gltf_box_animated", &settings, init, Tolerance::default());
    let at_1 = render_scene(&small(), init).unwrap().image;
    assert_ne!(at_90, at_1, "the animation moved the boxes");
}

#[test]
fn viewer_renders_every_gltf_sample_validation_clean() {
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(gltf("")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "gltf")).collect();
    files.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf/triangle.glb"));
    let tiny = Settings { width: 64, height: 48, ..viewer::settings() };
    for file in &files {
        let report = render_scene(&tiny, |gfx| viewer::Viewer::new(gfx, file, &ModelOptions::default()))
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(report.validation.errors + report.validation.warnings, 0, "{}", file.display());
        // Something other than the clear colour is on screen: the scene was framed.
        let clear = report.image.get_pixel(0, 0);
        assert!(report.image.pixels().filter(|p| *p != clear).count() > 64 * 48 / 50, "{} shows nothing", file.display());
    }
    assert_eq!(files.len(), 13);
}

#[test]
fn viewer_reports_a_malformed_gltf_naming_the_path() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf/index_out_of_range.gltf");
    let e = render_scene(&small(), |gfx| viewer::Viewer::new(gfx, &file, &ModelOptions::default())).err().expect("fails").to_string();
    assert!(e.contains("index_out_of_range.gltf") && e.contains("meshes[0].primitives[0].indices"), "{e}");
}

fn own_gltf(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf").join(name)
}

#[test]
fn viewer_on_metallic_roughness_spheres_matches_its_reference() {
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &own_gltf("metal_rough_spheres.gltf"), &ModelOptions::default());
    assert_scene(
        "viewer_gltf_metal_rough_spheres",
        &Settings { width: 200, height: 150, ..viewer::settings() },
        init,
        Tolerance::default(),
    );
}

#[test]
fn viewer_on_gltf_alpha_modes_matches_its_reference() {
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &own_gltf("alpha_modes.gltf"), &ModelOptions::default());
    assert_scene("viewer_gltf_alpha_modes", &small(), init, Tolerance::default());
}

#[test]
fn viewer_on_normal_mapped_gltf_planes_matches_its_reference() {
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &own_gltf("normal_mapped_planes.gltf"), &ModelOptions::default());
    assert_scene("viewer_gltf_normal_mapped_planes", &small(), init, Tolerance::default());
}

#[test]
fn viewer_skins_a_rigged_gltf_model_on_the_virtual_clock() {
    // Frame 60 (t = 1 s): RiggedSimple's upper joint has turned, bending the cylinder.
    let init = |gfx: &mut lucerna::Gfx| viewer::Viewer::new(gfx, &gltf("RiggedSimple.gltf"), &ModelOptions::default());
    let bent = assert_scene("viewer_gltf_rigged_simple", &Settings { frames: 60, ..small() }, init, Tolerance::default());
    let start = render_scene(&small(), init).unwrap().image;
    let changed = bent.pixels().zip(start.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 200, "the skin moved the mesh: {changed} pixels changed");
}
