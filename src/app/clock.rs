//! The fixed-step tick clock (accumulator, as in the thesis engine) and the FPS meter.

/// Runs `tick` at a fixed rate: tick `n` happens at time `n · step`, and every tick due at or
/// before a frame's time runs before that frame is rendered. Integer tick numbers keep it exact.
#[derive(Debug, Clone)]
pub struct FixedStep {
    step: f64,
    next_tick: u64,
}

/// Ticks later than this behind the frame clock are dropped (a stalled debugger, a slow frame):
/// the simulation slows down instead of spiralling.
const MAX_TICKS_PER_FRAME: u64 = 25;

impl FixedStep {
    /// A clock ticking at `rate` Hz.
    pub fn new(rate: f64) -> Self {
        let rate = if rate.is_finite() && rate > 0.0 { rate } else { 100.0 };
        FixedStep { step: 1.0 / rate, next_tick: 0 }
    }

    /// Seconds per tick.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Calls `tick(time, dt)` for every tick due at `now` (seconds).
    pub fn advance(&mut self, now: f64, mut tick: impl FnMut(f64, f64)) {
        let due = (now / self.step + 1e-9).floor().max(-1.0) as i64 + 1;
        let due = due.max(0) as u64;
        if due > self.next_tick + MAX_TICKS_PER_FRAME {
            self.next_tick = due - MAX_TICKS_PER_FRAME;
        }
        while self.next_tick < due {
            tick(self.next_tick as f64 * self.step, self.step);
            self.next_tick += 1;
        }
    }
}

/// Frames per second and frame time, averaged over about half a second.
#[derive(Debug, Clone, Default)]
pub struct FpsMeter {
    window_start: f64,
    frames_in_window: u32,
    fps: f64,
    frame_ms: f64,
    last: Option<f64>,
}

impl FpsMeter {
    /// Records a frame finished at `now` (seconds).
    pub fn frame(&mut self, now: f64) {
        if let Some(last) = self.last {
            let dt_ms = (now - last) * 1000.0;
            // Exponential average: stable to read, quick to follow changes.
            self.frame_ms = if self.frame_ms == 0.0 { dt_ms } else { self.frame_ms * 0.9 + dt_ms * 0.1 };
        } else {
            self.window_start = now;
        }
        self.last = Some(now);
        self.frames_in_window += 1;
        let elapsed = now - self.window_start;
        if elapsed >= 0.5 {
            self.fps = f64::from(self.frames_in_window - 1).max(0.0) / elapsed;
            self.window_start = now;
            self.frames_in_window = 1;
        }
    }

    /// Frames per second over the last half second (0 until measured).
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// Smoothed frame time in milliseconds.
    pub fn frame_ms(&self) -> f64 {
        self.frame_ms
    }
}

/// CPU time consumed by the calling thread so far (zero where the clock is unavailable).
pub fn thread_cpu_time() -> std::time::Duration {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid out-pointer.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0;
    if ok { std::time::Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32) } else { std::time::Duration::ZERO }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_at_a_fixed_rate_whatever_the_frame_times() {
        let mut clock = FixedStep::new(100.0);
        let mut times = Vec::new();
        clock.advance(0.0, |t, _| times.push(t));
        assert_eq!(times, vec![0.0]);
        clock.advance(1.0 / 60.0, |t, _| times.push(t));
        assert_eq!(times.len(), 2); // 0.00 and 0.01
        for frame in 2..=60 {
            clock.advance(f64::from(frame) / 60.0, |t, _| times.push(t));
        }
        assert_eq!(times.len(), 101); // ticks 0..=100, none twice
        assert!(times.windows(2).all(|w| (w[1] - w[0] - 0.01).abs() < 1e-12));
        assert!((times[100] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_long_stall_drops_ticks_instead_of_spiralling() {
        let mut clock = FixedStep::new(100.0);
        let mut n = 0;
        clock.advance(100.0, |_, _| n += 1);
        assert_eq!(n, MAX_TICKS_PER_FRAME);
    }

    #[test]
    fn fps_meter_measures_a_steady_rate() {
        let mut m = FpsMeter::default();
        for i in 0..=60 {
            m.frame(i as f64 / 60.0);
        }
        assert!((m.fps() - 60.0).abs() < 1.0, "{}", m.fps());
        assert!((m.frame_ms() - 16.67).abs() < 0.1, "{}", m.frame_ms());
    }
}
