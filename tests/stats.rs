//! Frame statistics against scenes whose counts are known: instancing (a thousand cubes are one
//! draw), materials and blending (binds and pipelines), strips with restarts, lines and points,
//! text batching, culled draws, pipelines created only while they are new, and `Frame::stats`
//! giving the previous frame's figures.

use std::sync::{Arc, Mutex};

use lucerna::prelude::*;
use lucerna::procedural::plane;
use lucerna::render::{FrameStats, TextStyle, Topology};
use lucerna::testing::render_scene;

struct Scene {
    cube: Arc<Model>,
    glass: Arc<Model>,
    strip: Arc<Model>,
    wire: Arc<Model>,
    text: bool,
    seen: Arc<Mutex<Vec<FrameStats>>>,
}

fn scene(gfx: &mut Gfx, text: bool, seen: Arc<Mutex<Vec<FrameStats>>>) -> lucerna::Result<Scene> {
    let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(0.1), &MaterialDesc::default())?;
    let glass = Model::from_mesh(
        gfx,
        "glass",
        &MeshData::cube(0.2),
        &MaterialDesc { alpha: AlphaMode::Blend, diffuse: Vec4::new(1.0, 1.0, 1.0, 0.5), ..Default::default() },
    )?;
    // A 5 × 4 vertex grid as triangle strips with restarts: 2 · 4 · 3 = 24 triangles.
    let strip = Model::from_mesh(gfx, "strip", &plane(5, 4, Vec2::splat(1.0)), &MaterialDesc::default())?;
    let lines = MeshData {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
        indices: vec![0, 1, 2, 3],
        topology: Topology::LineStrip,
        ..Default::default()
    };
    let wire = Model::from_mesh(gfx, "wire", &lines, &MaterialDesc::colored())?;
    Ok(Scene { cube, glass, strip, wire, text, seen })
}

impl App for Scene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.seen.lock().unwrap().push(frame.stats());
        Camera::look_at(Vec3::new(0.0, 3.0, 8.0), Vec3::ZERO).apply(frame);
        frame.add_light(Light::directional(Vec3::new(-0.3, -1.0, -0.2)));
        for i in 0..1000 {
            let at = Vec3::new((i % 10) as f32 - 5.0, (i / 100) as f32 * 0.3, ((i / 10) % 10) as f32 - 5.0) * 0.4;
            self.cube.draw(frame, Mat4::from_translation(at));
        }
        for x in [-1.0, 1.0] {
            self.glass.draw(frame, Mat4::from_translation(Vec3::new(x, 0.5, 2.0)));
        }
        self.strip.draw(frame, Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)));
        self.wire.draw(frame, Mat4::IDENTITY);
        if self.text {
            let line = "0123456789".repeat(100);
            for row in 0..10 {
                frame.draw_text(&line, 0.0, row as f32 * 9.0, &TextStyle::default());
            }
        }
        Ok(())
    }
}

fn run(frames: u32, text: bool) -> (lucerna::app::HeadlessReport, Vec<FrameStats>) {
    run_timed(frames, text, false)
}

fn run_timed(frames: u32, text: bool, gpu_timing: bool) -> (lucerna::app::HeadlessReport, Vec<FrameStats>) {
    let seen = Arc::new(Mutex::new(Vec::new()));
    let settings = Settings { width: 96, height: 64, frames, gpu_timing, ..Default::default() };
    let report = render_scene(&settings, |gfx| scene(gfx, text, seen.clone())).unwrap();
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let seen = seen.lock().unwrap().clone();
    (report, seen)
}

#[test]
fn a_known_scene_counts_exactly() {
    let (report, _) = run(2, false);
    let s = report.last_stats;
    // 1000 cubes of one mesh and material: one draw. Two blended boxes: one draw each (sorted).
    // The strip and the line strip: one each.
    assert_eq!((s.scene_draws, s.draw_calls, s.text_draws), (5, 5, 0), "{s:?}");
    assert_eq!(s.instances, 1000 + 2 + 1 + 1);
    assert_eq!(s.triangles, 1000 * 12 + 2 * 12 + 24, "cubes, boxes, the strip between its restarts");
    assert_eq!((s.lines, s.points), (3, 0));
    // Four keys in draw order: lit cubes, the lit strip (its topology), the unlit line strip,
    // then the blended boxes (drawn last, one key for both): four binds.
    assert_eq!(s.pipelines_bound, 4, "{s:?}");
    assert_eq!(s.material_binds, 4, "cube, glass (both boxes share it), strip, wire: {s:?}");
    assert_eq!(s.pipelines_created, 0, "the second frame builds nothing new");
    assert!(s.bytes_uploaded >= 1004 * 80, "every instance's 80 bytes at least: {}", s.bytes_uploaded);
    assert!(s.cpu_record > std::time::Duration::ZERO);
    // The totals sum the two frames; only the first created pipelines.
    assert_eq!((report.stats.frames, report.stats.instances), (2, 2 * 1004));
    // Vulkan builds a pipeline per key (4), GL a program per shader variant (lit and unlit: 2).
    assert!(report.stats.pipelines_created >= 2, "{:?}", report.stats);
}

#[test]
fn ten_thousand_characters_are_one_text_draw() {
    let (report, _) = run(1, true);
    assert_eq!(report.last_stats.text_draws, 1, "{:?}", report.last_stats);
    assert_eq!(report.last_stats.draw_calls, 6);
}

#[test]
fn a_frame_sees_the_previous_frames_figures() {
    let (report, seen) = run(3, false);
    assert_eq!(seen.len(), 3);
    assert_eq!(seen[0], FrameStats::default(), "nothing before the first frame");
    assert_eq!(seen[1].instances, 1004);
    assert!(seen[1].pipelines_created >= 2 && seen[2].pipelines_created == 0);
    assert_eq!(seen[2].scene_draws, report.last_stats.scene_draws);
}

#[test]
fn gpu_time_is_measured_once_a_frame_has_finished() {
    let (untimed, _) = run(4, false);
    assert!(untimed.last_stats.gpu_time.is_none(), "off unless asked for");
    let (report, seen) = run_timed(4, false, true);
    // Frame 2 is recorded after frame 0's fence: from then on the time is known (lavapipe has
    // timestamps; GL timer queries).
    assert!(seen[0].gpu_time.is_none() && seen[1].gpu_time.is_none(), "{:?}", seen[1].gpu_time);
    let t = report.last_stats.gpu_time.expect("measured by the fourth frame");
    assert!(t > std::time::Duration::ZERO && t < std::time::Duration::from_secs(5), "{t:?}");
    assert!(report.stats.gpu_time.is_some_and(|total| total >= t));
}

/// A cube moving over a ground under a shadowed sun (so every frame redraws its shadow map),
/// with a line of text.
struct Shadowed {
    cube: Arc<Model>,
    ground: Arc<Model>,
}

impl App for Shadowed {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        Camera::look_at(Vec3::new(0.0, 3.0, 6.0), Vec3::ZERO).apply(frame);
        frame.add_shadowed_light(Light::directional(Vec3::new(-0.3, -1.0, -0.2)), lucerna::render::ShadowSettings::default());
        let x = frame.time() as f32;
        self.cube.draw(frame, Mat4::from_translation(Vec3::new(x, 0.5, 0.0)));
        self.ground.draw(frame, Mat4::from_scale(Vec3::new(8.0, 0.1, 8.0)));
        frame.draw_text("gpu passes", 2.0, 2.0, &TextStyle::default());
        Ok(())
    }
}

#[test]
fn gpu_time_is_split_into_shadow_scene_and_overlay_passes() {
    let settings = Settings { width: 96, height: 64, frames: 5, gpu_timing: true, ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        Ok(Shadowed { cube: cube.clone(), ground: cube })
    })
    .unwrap();
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    let s = report.last_stats;
    let (total, passes) = (s.gpu_time.expect("measured"), s.gpu_passes.expect("measured per pass"));
    let zero = std::time::Duration::ZERO;
    assert!(passes.shadows > zero && passes.scene > zero && passes.overlay > zero, "{passes:?}");
    // The passes do not overlap: together they are at most the frame.
    assert!(passes.shadows + passes.scene + passes.overlay <= total, "{passes:?} in {total:?}");
    assert!(report.stats.gpu_passes.is_some_and(|sum| sum.scene >= passes.scene));
}
