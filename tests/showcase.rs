//! The showcase (features `ui` and `physics`): its frame against a reference on both backends,
//! deterministic headless frames, the crate heap at rest before the first frame, what it draws
//! (thousands of instances in a few draws, two shadowed lights), and the inspector when asked.

#[allow(dead_code)]
#[path = "../examples/showcase.rs"]
mod showcase;

use lucerna::Settings;
use lucerna::testing::{Tolerance, assert_scene, render_scene};

fn small(frames: u32) -> Settings {
    Settings { width: 200, height: 150, frames, ..showcase::settings() }
}

#[test]
fn the_showcase_matches_its_reference() {
    // Shadow and normal-map edges land a texel apart between drivers' rasterizers, and the
    // scattered rocks are a few pixels each: ±8 per channel on all but 1% of the pixels.
    assert_scene("showcase", &small(30), showcase::Showcase::new, Tolerance { channel: 8, max_bad_fraction: 0.01 });
}

#[test]
fn headless_frames_are_deterministic_and_the_camera_moves() {
    let first = render_scene(&small(12), showcase::Showcase::new).unwrap_or_else(|e| panic!("{e}"));
    let second = render_scene(&small(12), showcase::Showcase::new).unwrap_or_else(|e| panic!("{e}"));
    assert!(first.image.as_raw() == second.image.as_raw(), "frame 12 differs between two runs");
    let other = render_scene(&small(13), showcase::Showcase::new).unwrap_or_else(|e| panic!("{e}"));
    assert!(other.image.as_raw() != first.image.as_raw(), "frame 13 should differ from frame 12 (the orbit)");
    assert_eq!((first.validation.errors, first.validation.warnings), (0, 0));
}

#[test]
fn the_crates_are_at_rest_and_everything_is_drawn_in_a_few_draws() {
    let mut fastest = None;
    let report = render_scene(&small(2), |gfx| {
        let scene = showcase::Showcase::new(gfx)?;
        // Every crate lies still on the island (the heap settled while loading).
        let physics = scene.physics();
        let mut speeds: Vec<f32> = scene.crates().iter().map(|&c| physics.velocity(c).map_or(f32::INFINITY, |v| v.length())).collect();
        speeds.sort_by(f32::total_cmp);
        fastest = Some((speeds[speeds.len() / 2], speeds[speeds.len() - 1]));
        Ok(scene)
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // The heap settled while loading, then was put to sleep: no crate jitters on its contacts.
    let (median, max) = fastest.expect("measured");
    assert!(median == 0.0 && max == 0.0, "crate speeds: median {median} m/s, fastest {max} m/s");
    let s = report.last_stats;
    // Island, sea, cow, crates, rocks and bushes (instanced; a group may split in two), and the sky.
    assert!(s.instances >= (showcase::SCATTERED + showcase::CRATES + 3) as u64 - 50, "{s:?}");
    assert!(s.scene_draws <= 10, "thousands of instances in a few draws: {s:?}");
    assert_eq!(s.ui_draws, 0, "the inspector is closed headless");
    assert!(s.shadow_views >= 2, "the sun and the spot light cast shadows: {s:?}");
}

#[test]
fn the_shadow_maps_are_drawn_once_while_the_camera_orbits() {
    // The sun's map covers the island (a region, not cascades that follow the camera), the spot
    // light stands still and the crates sleep: every frame after the first reuses the maps.
    let settings = Settings { gpu_timing: true, ..small(8) };
    let report = render_scene(&settings, showcase::Showcase::new).unwrap_or_else(|e| panic!("{e}"));
    let passes = report.last_stats.gpu_passes.expect("the frame's GPU time is measured");
    // Vulkan: no shadow commands at all; GL: its timer marks around nothing (tens of ns).
    assert!(passes.scene > std::time::Duration::ZERO && passes.shadows * 100 < passes.scene, "{:?}", report.last_stats);
}

#[test]
fn the_inspector_opens_when_asked() {
    let report = render_scene(&small(3), |gfx| showcase::Showcase::with_inspector(gfx, Some(true))).unwrap_or_else(|e| panic!("{e}"));
    assert!(report.last_stats.ui_draws > 0, "{:?}", report.last_stats);
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
}
