//! Input scripts in headless runs: an FPS camera walks forward under a held W by exactly its
//! speed × the ticks' time, an orbit camera turns under a scripted drag by exactly its
//! sensitivity × the motion, and the terrain example walked by `tests/data/input/walk.txt`
//! differs from the unwalked one and equals its reference.

use std::sync::{Arc, Mutex};

use lucerna::input::InputScript;
use lucerna::prelude::*;
use lucerna::testing::{Tolerance, assert_scene, render_scene};

#[allow(dead_code)]
#[path = "../examples/terrain.rs"]
mod terrain;

/// Records where its cameras end up: an FPS camera moved in `tick`, an orbit camera in `render`.
struct Cameras {
    fps: FpsCamera,
    orbit: OrbitCamera,
    out: Arc<Mutex<(FpsCamera, OrbitCamera, u32)>>,
}

impl App for Cameras {
    fn tick(&mut self, ctx: &mut Context, _time: f64, dt: f64) {
        self.fps.update(ctx.input(), dt as f32);
        self.out.lock().unwrap().2 += 1;
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let input = frame.input().clone();
        self.orbit.update(&input);
        let mut out = self.out.lock().unwrap();
        (out.0, out.1) = (self.fps, self.orbit);
        Ok(())
    }
}

fn run(script: InputScript, frames: u32) -> (FpsCamera, OrbitCamera, u32) {
    let out = Arc::new(Mutex::new((FpsCamera::default(), OrbitCamera::default(), 0)));
    let settings = Settings { width: 32, height: 32, frames, input: Some(script), ..Default::default() };
    let report =
        render_scene(&settings, |_| Ok(Cameras { fps: FpsCamera::default(), orbit: OrbitCamera::default(), out: out.clone() })).unwrap();
    assert_eq!(report.validation.errors, 0);
    *out.lock().unwrap()
}

#[test]
fn an_fps_camera_walks_forward_under_a_held_w() {
    let (fps, _, ticks) = run(InputScript::new().press(Key::KeyW), 61);
    // W is down from frame 0: every tick (100 Hz over t = 0..1 s) moves 10 units/s down −Z.
    let walked = FpsCamera::default().position.z - fps.position.z;
    assert!((walked - 10.0 * 0.01 * ticks as f32).abs() < 1e-4, "{walked} after {ticks} ticks");
    assert!(ticks >= 100 && fps.position.x.abs() < 1e-6);
    let (still, _, _) = run(InputScript::new(), 61);
    assert_eq!(still.position, FpsCamera::default().position, "no script, no motion");
    // Released at frame 30: it stops where it was at that frame.
    let (stopped, _, _) = run(InputScript::new().press(Key::KeyW).at_frame(30).release(Key::KeyW), 61);
    assert!(stopped.position.z > fps.position.z + 4.0, "{} vs {}", stopped.position.z, fps.position.z);
}

#[test]
fn an_orbit_camera_turns_under_a_scripted_drag() {
    let mut script = InputScript::new().at_frame(1).button_down(MouseButton::Left);
    for frame in 2..12 {
        script = script.at_frame(frame).mouse_move(9.0, -2.0);
    }
    let script = script.at_frame(12).button_up(MouseButton::Left).at_frame(14).mouse_move(50.0, 50.0);
    let (_, orbit, _) = run(script, 16);
    let start = OrbitCamera::default();
    // Ten frames of (9, -2) while held: yaw −0.3 × 90, pitch +0.3 × −20; the motion after the
    // release does not turn it.
    assert!((orbit.yaw - (start.yaw - 27.0)).abs() < 1e-4, "{}", orbit.yaw);
    assert!((orbit.pitch - (start.pitch - 6.0)).abs() < 1e-4, "{}", orbit.pitch);
    let (_, zoomed, _) = run(InputScript::new().at_frame(3).wheel(2.0), 5);
    assert!((zoomed.distance - start.distance * 0.81).abs() < 1e-4, "two lines in: 0.9²");
}

#[test]
fn the_walk_script_moves_the_terrain_camera() {
    let walk = InputScript::load(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/input/walk.txt")).unwrap();
    let base = Settings { width: 160, height: 120, frames: 120, ..terrain::settings() };
    let walked = assert_scene(
        "terrain_walked",
        &Settings { input: Some(walk), ..base.clone() },
        |gfx| terrain::Terrain::new(gfx, 150),
        Tolerance::default(),
    );
    let still = render_scene(&base, |gfx| terrain::Terrain::new(gfx, 150)).unwrap().image;
    let changed = walked.pixels().zip(still.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 160 * 120 / 4, "the walk changed {changed} pixels");
}
