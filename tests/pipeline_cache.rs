//! The on-disk pipeline cache (`backend::vulkan::pipeline_cache`): it lives where
//! `LUCERNA_CACHE_DIR` says, a corrupt file neither fails nor changes a render and is replaced
//! by a valid one, and a render seeded from the file is the same to the byte.
//!
//! One test in this binary: it sets `LUCERNA_CACHE_DIR` before any thread reads it.

use std::path::PathBuf;

use lucerna::backend::BackendKind;
use lucerna::backend::vulkan::pipeline_cache::header_mismatch;
use lucerna::prelude::*;

use lucerna::testing::render_scene;

/// A lit sphere; `found` receives the cache file of the device and whether its header suits it
/// (`None`: no file).
struct Sphere {
    mesh: Mesh,
    material: Material,
}

fn sphere(gfx: &mut Gfx, found: &mut Option<(PathBuf, Option<String>)>) -> lucerna::Result<Sphere> {
    let device = gfx.device().expect("a Vulkan device");
    let path = device.pipeline_cache_path().expect("LUCERNA_CACHE_DIR is set").to_path_buf();
    let header = std::fs::read(&path).ok().map(|data| header_mismatch(&data, &device.properties).unwrap_or_default());
    *found = Some((path, header));
    let mesh = gfx.create_mesh("sphere", &lucerna::procedural::cube_sphere(8, 1.0))?;
    let material = gfx.create_material("sphere", &MaterialDesc { diffuse: Vec3::new(0.8, 0.3, 0.2).extend(1.0), ..Default::default() })?;
    Ok(Sphere { mesh, material })
}

impl App for Sphere {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let eye = Vec3::new(0.0, 0.0, 3.0);
        frame.set_camera(Mat4::perspective_rh(1.0, 1.0, 0.1, 10.0) * Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y), eye);
        frame.add_light(Light::directional(Vec3::new(-1.0, -1.0, -1.0)));
        frame.draw_mesh(&self.mesh, &self.material, Mat4::IDENTITY);
        Ok(())
    }
}

/// Renders the sphere; returns the image and what was found of the cache file at start.
fn render() -> (image::RgbaImage, PathBuf, Option<String>) {
    let settings = Settings { width: 48, height: 48, frames: 2, ..Default::default() };
    let mut found = None;
    let report = render_scene(&settings, |gfx| sphere(gfx, &mut found)).unwrap_or_else(|e| panic!("render: {e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation: {}", report.validation);
    let (path, header) = found.expect("init ran");
    (report.image, path, header)
}

#[test]
fn pipeline_cache_survives_corruption_and_does_not_change_pixels() {
    if lucerna::testing::active_backend() != BackendKind::Vulkan {
        eprintln!("pipeline cache: Vulkan only; skipped on this backend");
        return;
    }
    let dir = std::env::temp_dir().join(format!("lucerna-pipeline-cache-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // SAFETY: the only test of this binary, before it starts any thread that reads the environment.
    unsafe { std::env::set_var("LUCERNA_CACHE_DIR", &dir) };

    let (first, path, header) = render();
    assert!(path.starts_with(&dir), "{} is not under LUCERNA_CACHE_DIR {}", path.display(), dir.display());
    assert_eq!(header, None, "no cache file before the first run");
    assert!(first.pixels().any(|p| p.0[0] > 100), "the sphere is lit");

    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap_or_else(|e| panic!("{}: {e}", parent.display()));
    }
    std::fs::write(&path, b"not a pipeline cache").unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (corrupt, _, header) = render();
    assert!(header.as_deref().is_some_and(|why| why.contains("20 bytes")), "the corrupt file was read: {header:?}");
    assert!(first == corrupt, "a corrupt cache changed the render");

    let (seeded, _, header) = render();
    assert_eq!(header.as_deref(), Some(""), "the corrupt file was replaced by one this device accepts");
    assert!(first == seeded, "a render seeded from the cache differs");
    let _ = std::fs::remove_dir_all(&dir);
}
