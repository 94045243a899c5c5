//! The meshes example (the thesis' "02 Meshes") against references, normal and debug mode
//! (wireframe: a looser tolerance, since line rasterization differs between drivers).

#[allow(dead_code)]
#[path = "../examples/meshes.rs"]
mod meshes;

use lucerna::Settings;
use lucerna::testing::{Tolerance, assert_scene};

fn small() -> Settings {
    Settings { width: 200, height: 150, frames: 30, ..meshes::settings() }
}

#[test]
fn meshes_frame_30_matches_its_reference() {
    assert_scene("meshes", &small(), meshes::Meshes::new, Tolerance::default());
}

#[test]
fn meshes_in_debug_mode_draws_wireframe() {
    let tolerance = Tolerance { channel: 8, max_bad_fraction: 0.01 };
    let wire = assert_scene(
        "meshes_wireframe",
        &small(),
        |gfx| {
            meshes::Meshes::new(gfx).map(|mut m| {
                m.wireframe = true;
                m
            })
        },
        tolerance,
    );
    // In wireframe the sky shows between the lines where the floor, the die and the cubes were
    // filled: most of the picture changes.
    let filled = lucerna::testing::render_scene(&small(), meshes::Meshes::new).map(|r| r.image).unwrap_or_default();
    let changed = wire.pixels().zip(filled.pixels()).filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 24)).count();
    let total = (wire.width() * wire.height()) as usize;
    assert!(changed > total / 2, "wireframe changes {changed} of {total} pixels of the filled picture");
}

#[test]
fn the_die_is_a_closed_outward_icosahedron() {
    let die = meshes::icosahedron();
    assert!(die.validate("die").is_ok());
    assert_eq!(die.triangles().len(), 20);
    for [a, b, c] in die.triangles() {
        let (pa, pb, pc) = (die.positions[a as usize], die.positions[b as usize], die.positions[c as usize]);
        assert!((pb - pa).cross(pc - pa).dot(pa + pb + pc) > 0.0, "face winds inward");
        for p in [pa, pb, pc] {
            assert!((p.length() - 1.0).abs() < 1e-5, "vertex off the unit sphere");
        }
    }
}
