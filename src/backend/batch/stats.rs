//! `FrameStats`: what a frame drew and cost, counted from its batches the same way on every
//! backend (the draws the backends make are the batch's prepared draws, one call each).

use std::time::Duration;

/// What one frame drew and cost (the app layer's `Frame::stats` gives the previous frame's,
/// `HeadlessReport::stats` the sum over a run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameStats {
    /// Frames counted (1 for a frame's own figures; the run's length for totals).
    pub frames: u64,
    /// Draw calls: scene draws (each instanced), the sky, debug shapes, UI and text batches.
    pub draw_calls: u64,
    /// Scene draw calls alone.
    pub scene_draws: u64,
    /// Text draw calls (one per font in use).
    pub text_draws: u64,
    /// Debug-draw calls (one per kind in use: lines or points, depth-tested or on top).
    pub debug_draws: u64,
    /// UI draw calls (one per texture and clip rectangle in a row, feature `ui`).
    pub ui_draws: u64,
    /// UI triangles drawn (not in `triangles`, which counts the scene's).
    pub ui_triangles: u64,
    /// Instances drawn by the scene draws.
    pub instances: u64,
    /// Triangles drawn (all instances; strips count `n − 2` per strip).
    pub triangles: u64,
    /// Line segments drawn (line meshes' and debug lines).
    pub lines: u64,
    /// Points drawn (point meshes' and debug points).
    pub points: u64,
    /// Times a pipeline was bound (a change of shader variant or render state between draws).
    pub pipelines_bound: u64,
    /// Scene pipelines created during the frame (Vulkan: one per shader variant and render
    /// state; GL: one program per shader variant, states being set per draw).
    pub pipelines_created: u64,
    /// Times a material's uniforms and maps were bound.
    pub material_binds: u64,
    /// Bytes written for the GPU: instances, frame uniforms, lights, shadow views.
    pub bytes_uploaded: u64,
    /// Draws left out by culling (reported by the culling code through the render layer's `Pass::count_culled`).
    pub culled_draws: u64,
    /// Shadow views planned (maps drawn or reused).
    pub shadow_views: u64,
    /// CPU time recording the frame: the app's `render`, and the frame's commands.
    pub cpu_record: Duration,
    /// GPU time of the latest frame the device had finished when this one was recorded (Vulkan
    /// timestamps, GL timer queries; up to two frames behind; `None` where not measured). In
    /// totals, the sum of those.
    pub gpu_time: Option<Duration>,
    /// The same frame's GPU time per pass (summed in totals).
    pub gpu_passes: Option<GpuPassTimes>,
}

/// GPU time of one frame's passes, in the order they run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GpuPassTimes {
    /// Drawing the shadow maps (zero when the frame drew none or reused them).
    pub shadows: Duration,
    /// The main pass up to the end of the scene: user draws, lit and unlit draws, sky, blended.
    pub scene: Duration,
    /// The rest: debug shapes, text, and the read-back copy of captured frames.
    pub overlay: Duration,
}

/// Where a frame takes its GPU timestamps, the same on both backends: Vulkan's shadow commands
/// run before the frame's own, GL draws its shadow maps inside the scene's draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpuMark {
    /// The shadow views begin (frames that draw some).
    ShadowStart,
    /// The shadow views end.
    ShadowEnd,
    /// The frame's main pass begins.
    MainStart,
    /// The scene batch has been drawn (user draws, scene, sky, blended).
    SceneEnd,
    /// The frame's commands end (debug shapes, text and the read-back copy before).
    FrameEnd,
}

/// Timestamps a frame takes.
pub const GPU_MARKS: usize = 5;

impl GpuPassTimes {
    /// The frame's total and per-pass times from its marks in nanoseconds (by [`GpuMark`] order;
    /// `None` where not written): `None` unless the main, scene-end and frame-end marks are
    /// there. Shadow time inside the main pass (GL) is taken out of the scene's.
    pub fn from_marks(ns: &[Option<u64>; GPU_MARKS]) -> Option<(Duration, GpuPassTimes)> {
        let at = |m: GpuMark| ns[m as usize];
        let span = |a: u64, b: u64| Duration::from_nanos(b.saturating_sub(a));
        let (main, scene_end, end) = (at(GpuMark::MainStart)?, at(GpuMark::SceneEnd)?, at(GpuMark::FrameEnd)?);
        let shadows = at(GpuMark::ShadowStart).zip(at(GpuMark::ShadowEnd));
        let inside = shadows.map_or(Duration::ZERO, |(a, b)| span(a.max(main), b.min(scene_end)));
        let start = shadows.map_or(main, |(a, _)| a.min(main));
        let passes = GpuPassTimes {
            shadows: shadows.map_or(Duration::ZERO, |(a, b)| span(a, b)),
            scene: span(main, scene_end).saturating_sub(inside),
            overlay: span(scene_end, end),
        };
        Some((span(start, end), passes))
    }

    fn add(&mut self, other: &GpuPassTimes) {
        self.shadows += other.shadows;
        self.scene += other.scene;
        self.overlay += other.overlay;
    }
}

impl FrameStats {
    /// Adds `other`'s counts and times to these (for run totals).
    pub fn add(&mut self, other: &FrameStats) {
        self.frames += other.frames;
        self.draw_calls += other.draw_calls;
        self.scene_draws += other.scene_draws;
        self.text_draws += other.text_draws;
        self.debug_draws += other.debug_draws;
        self.ui_draws += other.ui_draws;
        self.ui_triangles += other.ui_triangles;
        self.instances += other.instances;
        self.triangles += other.triangles;
        self.lines += other.lines;
        self.points += other.points;
        self.pipelines_bound += other.pipelines_bound;
        self.pipelines_created += other.pipelines_created;
        self.material_binds += other.material_binds;
        self.bytes_uploaded += other.bytes_uploaded;
        self.culled_draws += other.culled_draws;
        self.shadow_views += other.shadow_views;
        self.cpu_record += other.cpu_record;
        self.gpu_time = match (self.gpu_time, other.gpu_time) {
            (Some(a), Some(b)) => Some(a + b),
            (a, b) => a.or(b),
        };
        self.gpu_passes = match (self.gpu_passes, other.gpu_passes) {
            (Some(mut a), Some(b)) => {
                a.add(&b);
                Some(a)
            }
            (a, b) => a.or(b),
        };
    }

    /// One line for the debug overlay; `times` adds the CPU and GPU times (left out headless,
    /// where the overlay must be the same every run).
    pub fn overlay_line(&self, times: bool) -> String {
        let k = |n: u64| if n >= 10_000 { format!("{}k", n / 1000) } else { n.to_string() };
        format!(
            "draws {}  inst {}  tris {}  pipes {}/{} new  mats {}  up {} KB  culled {}{}",
            self.draw_calls,
            k(self.instances),
            k(self.triangles),
            self.pipelines_bound,
            self.pipelines_created,
            self.material_binds,
            self.bytes_uploaded / 1024,
            self.culled_draws,
            if times {
                let ms = |t: Duration| t.as_secs_f64() * 1000.0;
                let mut gpu = self.gpu_time.map_or("-".to_string(), |t| format!("{:.2} ms", ms(t)));
                if let Some(p) = self.gpu_passes {
                    gpu += &format!(" (shadows {:.2}, scene {:.2}, overlay {:.2})", ms(p.shadows), ms(p.scene), ms(p.overlay));
                }
                format!("  cpu {:.2} ms  gpu {gpu}", self.cpu_record.as_secs_f64() * 1000.0)
            } else {
                String::new()
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(n: u64) -> Duration {
        Duration::from_millis(n)
    }

    #[test]
    fn passes_split_the_frame_whether_shadows_come_before_or_inside_the_main_pass() {
        let m = |n: u64| Some(n * 1_000_000);
        // Vulkan: shadows 0-3 ms, then main 3-10 (scene to 8).
        let (total, p) = GpuPassTimes::from_marks(&[m(0), m(3), m(3), m(8), m(10)]).unwrap();
        assert_eq!((total, p), (ms(10), GpuPassTimes { shadows: ms(3), scene: ms(5), overlay: ms(2) }));
        // GL: main 0-10, shadows 1-4 inside the scene (to 8).
        let (total, p) = GpuPassTimes::from_marks(&[m(1), m(4), m(0), m(8), m(10)]).unwrap();
        assert_eq!((total, p), (ms(10), GpuPassTimes { shadows: ms(3), scene: ms(5), overlay: ms(2) }));
        // No shadows; a missing scene end gives nothing.
        assert_eq!(GpuPassTimes::from_marks(&[None, None, m(0), m(6), m(7)]).unwrap().1.shadows, Duration::ZERO);
        assert_eq!(GpuPassTimes::from_marks(&[None, None, m(0), None, m(7)]), None);
    }
}
