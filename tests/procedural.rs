//! Procedural scenes against references: terrain (and its strip wireframe), voxels, caves.

#[allow(dead_code)]
#[path = "../examples/terrain.rs"]
mod terrain;

#[allow(dead_code)]
#[path = "../examples/voxels.rs"]
mod voxels;

#[allow(dead_code)]
#[path = "../examples/caves.rs"]
mod caves;

use lucerna::Settings;
use lucerna::testing::{Tolerance, assert_scene};

fn small(settings: Settings) -> Settings {
    Settings { width: 160, height: 120, ..settings }
}

#[test]
fn terrain_matches_its_reference() {
    assert_scene("terrain", &small(terrain::settings()), |gfx| terrain::Terrain::new(gfx, 150), Tolerance::default());
}

#[test]
fn terrain_debug_mode_shows_the_strips_as_wireframe() {
    // Lines rasterize differently between drivers: ±8 on 1 % of pixels. GL's llvmpipe picks
    // other pixels for about 2 % of this grid of thin lines than lavapipe (scattered single
    // pixels, measured 2.1 %): 3 % there.
    let lines = if lucerna::testing::active_backend() == lucerna::backend::select::BackendKind::Gl { 0.03 } else { 0.01 };
    let tolerance = Tolerance { channel: 8, max_bad_fraction: lines };
    assert_scene(
        "terrain_wireframe",
        &small(terrain::settings()),
        |gfx| {
            let mut t = terrain::Terrain::new(gfx, 40)?;
            t.wireframe = true;
            t.lighting = false;
            Ok(t)
        },
        tolerance,
    );
}

#[test]
fn voxels_match_their_reference() {
    assert_scene("voxels", &small(voxels::settings()), voxels::Voxels::new, Tolerance::default());
}

#[test]
fn caves_match_their_reference() {
    assert_scene("caves", &small(caves::settings()), caves::Caves::new, Tolerance::default());
}
