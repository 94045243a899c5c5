//! `FrameStats`: what a frame drew and cost, counted from its batches the same way on every
//! backend (the draws the backends make are the batch's prepared draws, one call each).

use std::time::Duration;

/// What one frame drew and cost (the app layer's `Frame::stats` gives the previous frame's,
/// `HeadlessReport::stats` the sum over a run).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameStats {
    /// Frames counted (1 for a frame's own figures; the run's length for totals).
    pub frames: u64,
    /// Draw calls: scene draws (each instanced), the sky, debug shapes and text batches.
    pub draw_calls: u64,
    /// Scene draw calls alone.
    pub scene_draws: u64,
    /// Text draw calls (one per font in use).
    pub text_draws: u64,
    /// Debug-draw calls (one per kind in use: lines or points, depth-tested or on top).
    pub debug_draws: u64,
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
}

impl FrameStats {
    /// Adds `other`'s counts and times to these (for run totals).
    pub fn add(&mut self, other: &FrameStats) {
        self.frames += other.frames;
        self.draw_calls += other.draw_calls;
        self.scene_draws += other.scene_draws;
        self.text_draws += other.text_draws;
        self.debug_draws += other.debug_draws;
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
                let gpu = self.gpu_time.map_or("-".to_string(), |t| format!("{:.2} ms", t.as_secs_f64() * 1000.0));
                format!("  cpu {:.2} ms  gpu {gpu}", self.cpu_record.as_secs_f64() * 1000.0)
            } else {
                String::new()
            }
        )
    }
}
