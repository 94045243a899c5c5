//! What a user hits when asking too much: a buffer larger than the device can hold is an error
//! naming it and the line that made it (not an abort, not a validation error), and the frames
//! after it draw on. (The resize storm and minimise/restore are in `tests/windowed.rs`.)

use lucerna::backend::select::BackendKind;
use lucerna::prelude::*;
use lucerna::testing::render_scene;

/// Bytes past what the device takes in one buffer: its largest heap (Vulkan) or GL's 2 GiB size
/// limit, and at least 3 GiB. The zeroed allocation is lazy: untouched pages cost no memory.
fn too_many_bytes(gfx: &Gfx) -> usize {
    let heap = gfx.device().map_or(0, |d| d.memory_limits.largest_heap.min(d.memory_limits.max_buffer_size));
    (heap as usize + (1 << 20)).max(3 << 30)
}

#[test]
fn a_buffer_larger_than_the_device_holds_is_an_error_and_frames_go_on() {
    let mut message = String::new();
    let mut line = 0;
    let settings = Settings { width: 16, height: 16, frames: 3, clear_color: [0.0, 0.5, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let bytes = vec![0u8; too_many_bytes(gfx)];
        line = line!() + 1;
        match gfx.create_vertex_buffer("huge", &bytes) {
            Ok(_) => panic!("a {} byte buffer on {:?} was made", bytes.len(), gfx.backend()),
            Err(e) => message = e.to_string(),
        }
        Ok(|_: &mut Frame<'_>| Ok(()))
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let site = format!("huge (tests/robustness.rs:{line})");
    assert!(message.contains(&site) && message.contains("do not fit"), "the error names the buffer and its line: {message}");
    assert_eq!(report.frames, 3);
    let [r, g, b, _] = report.image.get_pixel(8, 8).0;
    assert!(r == 0 && g > 100 && b == 0, "the frames after it still draw (cleared green): {:?}", [r, g, b]);
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    if lucerna::testing::active_backend() == BackendKind::Vulkan {
        println!("{message}");
    }
}
