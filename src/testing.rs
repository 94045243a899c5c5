//! Reference-image tests, for lucerna's own scenes and for yours.
//!
//! ```no_run
//! # use lucerna::prelude::*;
//! # struct MyScene;
//! # impl App for MyScene { fn render(&mut self, _: &mut Frame<'_>) -> lucerna::Result<()> { Ok(()) } }
//! #[test]
//! fn my_scene_matches_its_reference() {
//!     let settings = Settings { width: 160, height: 120, frames: 30, ..Default::default() };
//!     lucerna::testing::assert_scene("my_scene", &settings, |_gfx| Ok(MyScene), lucerna::testing::Tolerance::default());
//! }
//! ```
//!
//! The scene is rendered headless with validation on (any validation message, or GL debug
//! error or warning on the GL backend, fails the test)
//! and compared with `tests/reference/NAME.png` under the crate root. On a mismatch the actual
//! image and a diff image are written to `target/lucerna-test-output/NAME.actual.png` and
//! `NAME.diff.png`, and the test fails with the mismatch figures. `LUCERNA_BLESS=1 cargo test`
//! rewrites the references of the tests that ran; a missing reference fails, naming that command.

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};

use crate::app::{App, HeadlessReport, Settings, run_headless};
use crate::backend::ValidationMode;
use crate::backend::select::{self, BackendKind};
use crate::error::Result;
use crate::render::{Gfx, save_png};

/// How far an image may be from its reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// A pixel matches when no channel (R, G, B) differs by more than this (0–255).
    pub channel: u8,
    /// The images match when at most this fraction of pixels do not (0.0–1.0).
    pub max_bad_fraction: f64,
}

impl Tolerance {
    /// Byte-identical.
    pub const EXACT: Tolerance = Tolerance { channel: 0, max_bad_fraction: 0.0 };
}

impl Default for Tolerance {
    /// ±2 per channel (rounding differences between drivers) on all but 0.1 % of the pixels
    /// (edge pixels whose coverage a rasterizer may decide differently).
    fn default() -> Self {
        Tolerance { channel: 2, max_bad_fraction: 0.001 }
    }
}

/// The outcome of comparing two images.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Pixels outside the per-channel tolerance.
    pub bad_pixels: u64,
    /// All pixels.
    pub total_pixels: u64,
    /// The largest channel difference anywhere.
    pub max_channel_diff: u8,
    /// Red where pixels differ beyond tolerance (brighter = larger), the actual image dimmed elsewhere.
    pub diff: RgbaImage,
}

impl Comparison {
    /// Whether this comparison is within `tolerance`.
    pub fn passes(&self, tolerance: Tolerance) -> bool {
        self.bad_pixels as f64 <= tolerance.max_bad_fraction * self.total_pixels as f64
    }
}

/// Compares `actual` with `expected` pixel by pixel (alpha ignored: targets are written opaque).
/// `Err` when the sizes differ.
pub fn compare(actual: &RgbaImage, expected: &RgbaImage, tolerance: Tolerance) -> std::result::Result<Comparison, String> {
    if actual.dimensions() != expected.dimensions() {
        return Err(format!(
            "size {}x{} differs from the reference's {}x{}",
            actual.width(),
            actual.height(),
            expected.width(),
            expected.height()
        ));
    }
    let mut diff = RgbaImage::new(actual.width(), actual.height());
    let mut bad_pixels = 0;
    let mut max_channel_diff = 0;
    for ((a, e), d) in actual.pixels().zip(expected.pixels()).zip(diff.pixels_mut()) {
        let delta = (0..3).map(|c| a.0[c].abs_diff(e.0[c])).max().unwrap_or(0);
        max_channel_diff = max_channel_diff.max(delta);
        *d = if delta > tolerance.channel {
            bad_pixels += 1;
            Rgba([128u8.saturating_add(delta / 2), 0, 0, 255])
        } else {
            let grey = ((u16::from(a.0[0]) + u16::from(a.0[1]) + u16::from(a.0[2])) / 12) as u8;
            Rgba([grey, grey, grey, 255])
        };
    }
    Ok(Comparison { bad_pixels, total_pixels: u64::from(actual.width()) * u64::from(actual.height()), max_channel_diff, diff })
}

/// Where references live and where failures are written.
#[derive(Debug, Clone)]
pub struct Dirs {
    /// `tests/reference/` under the crate being tested.
    pub references: PathBuf,
    /// `target/lucerna-test-output/`.
    pub output: PathBuf,
}

impl Dirs {
    /// The defaults for the crate under test (`CARGO_MANIFEST_DIR`, `CARGO_TARGET_DIR`).
    pub fn from_env() -> Self {
        let root = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("."));
        let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
        Dirs { references: root.join("tests").join("reference"), output: target.join("lucerna-test-output") }
    }
}

/// Checks `image` against the reference `NAME.png`: `Ok` when within `tolerance` (or blessed),
/// `Err(message)` with the figures and the paths of the actual and diff images otherwise.
/// `bless` (normally `LUCERNA_BLESS=1`, see [`blessing`]) rewrites the reference instead.
pub fn check_reference(name: &str, image: &RgbaImage, tolerance: Tolerance, dirs: &Dirs, bless: bool) -> std::result::Result<(), String> {
    let reference = dirs.references.join(format!("{name}.png"));
    if bless {
        save_png(image, &reference).map_err(|e| e.to_string())?;
        eprintln!("lucerna: blessed {}", reference.display());
        return Ok(());
    }
    let expected = match image::open(&reference) {
        Ok(img) => img.to_rgba8(),
        Err(image::ImageError::IoError(e)) if e.kind() == std::io::ErrorKind::NotFound => {
            let actual = write_output(dirs, name, "actual", image);
            return Err(format!(
                "no reference image {} (rendered image: {actual}); create it with `LUCERNA_BLESS=1 cargo test`, then look at it before committing",
                reference.display()
            ));
        }
        Err(e) => return Err(format!("{}: {e}", reference.display())),
    };
    let comparison = match compare(image, &expected, tolerance) {
        Ok(c) => c,
        Err(why) => {
            let actual = write_output(dirs, name, "actual", image);
            return Err(format!("{name}: {why} (actual: {actual})"));
        }
    };
    if comparison.passes(tolerance) {
        return Ok(());
    }
    let actual = write_output(dirs, name, "actual", image);
    let diff = write_output(dirs, name, "diff", &comparison.diff);
    Err(format!(
        "{name}: {} of {} pixels ({:.3}%) differ by more than {} per channel (allowed {:.3}%); largest difference {}. actual: {actual}, diff: {diff}, reference: {}",
        comparison.bad_pixels,
        comparison.total_pixels,
        100.0 * comparison.bad_pixels as f64 / comparison.total_pixels as f64,
        tolerance.channel,
        100.0 * tolerance.max_bad_fraction,
        comparison.max_channel_diff,
        reference.display()
    ))
}

fn write_output(dirs: &Dirs, name: &str, kind: &str, image: &RgbaImage) -> String {
    let path = dirs.output.join(format!("{name}.{kind}.png"));
    match save_png(image, &path) {
        Ok(()) => path.display().to_string(),
        Err(e) => format!("(could not write {}: {e})", path.display()),
    }
}

/// The backend test renders use here: `LUCERNA_BACKEND` when set, else Vulkan (what a machine
/// with a Vulkan device picks). Tests use it to state per-backend tolerances.
pub fn active_backend() -> BackendKind {
    select::requested(None).ok().flatten().unwrap_or(BackendKind::Vulkan)
}

/// Renders a scene headless with validation forced on. `settings.frames` frames are rendered;
/// the report holds the last.
pub fn render_scene<A: App>(settings: &Settings, init: impl FnOnce(&mut Gfx) -> Result<A>) -> Result<HeadlessReport> {
    let settings = Settings { headless: true, validation: ValidationMode::On, out: None, ..settings.clone() };
    run_headless(&settings, init)
}

/// Renders a scene, asserts it raised no validation message, and compares its last frame with
/// the reference `NAME.png`. Panics (fails the test) with the figures on a mismatch.
pub fn assert_scene<A: App>(name: &str, settings: &Settings, init: impl FnOnce(&mut Gfx) -> Result<A>, tolerance: Tolerance) -> RgbaImage {
    let report = match render_scene(settings, init) {
        Ok(r) => r,
        Err(e) => panic!("{name}: rendering failed: {e}"),
    };
    assert_eq!(
        report.validation.errors + report.validation.warnings,
        0,
        "{name}: validation reported {} (see the messages above)",
        report.validation
    );
    assert_reference(name, &report.image, tolerance);
    report.image
}

/// Compares with the reference `NAME.png` under [`Dirs::from_env`]; panics with the figures on a mismatch.
pub fn assert_reference(name: &str, image: &RgbaImage, tolerance: Tolerance) {
    if let Err(message) = check_reference(name, image, tolerance, &Dirs::from_env(), blessing()) {
        panic!("{message}");
    }
}

/// True when `LUCERNA_BLESS=1`: reference checks rewrite their references.
pub fn blessing() -> bool {
    std::env::var("LUCERNA_BLESS").is_ok_and(|v| v == "1")
}

/// Loads a PNG as RGBA8 (for tests that compare against files of their own).
pub fn load_png(path: &Path) -> Result<RgbaImage> {
    image::open(path).map(|i| i.to_rgba8()).map_err(|source| crate::Error::Image { path: path.to_path_buf(), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, v: u8) -> RgbaImage {
        RgbaImage::from_pixel(w, h, Rgba([v, v, v, 255]))
    }

    #[test]
    fn identical_images_pass_exactly() {
        let c = compare(&solid(4, 4, 10), &solid(4, 4, 10), Tolerance::EXACT).ok();
        assert!(c.is_some_and(|c| c.bad_pixels == 0 && c.passes(Tolerance::EXACT)));
    }

    #[test]
    fn differences_beyond_the_tolerance_fail_and_are_counted() {
        let mut a = solid(10, 10, 100);
        a.put_pixel(3, 3, Rgba([103, 100, 100, 255])); // within ±3 only
        a.put_pixel(4, 4, Rgba([200, 100, 100, 255]));
        let c = compare(&a, &solid(10, 10, 100), Tolerance { channel: 3, max_bad_fraction: 0.0 }).ok();
        let c = c.as_ref();
        assert_eq!(c.map(|c| (c.bad_pixels, c.max_channel_diff)), Some((1, 100)));
        assert_eq!(c.map(|c| c.passes(Tolerance { channel: 3, max_bad_fraction: 0.0 })), Some(false));
        assert_eq!(c.map(|c| c.passes(Tolerance { channel: 3, max_bad_fraction: 0.01 })), Some(true));
        assert_eq!(c.map(|c| c.diff.get_pixel(4, 4).0[0] > 128), Some(true));
    }

    #[test]
    fn size_mismatch_is_an_error() {
        assert!(compare(&solid(2, 2, 0), &solid(3, 2, 0), Tolerance::default()).is_err());
    }

    #[test]
    fn a_missing_reference_names_the_bless_command_and_a_mismatch_writes_actual_and_diff() {
        let root = std::env::temp_dir().join(format!("lucerna-testing-{}", std::process::id()));
        let dirs = Dirs { references: root.join("reference"), output: root.join("output") };
        let missing = check_reference("nothing_here", &solid(2, 2, 0), Tolerance::default(), &dirs, false).err().unwrap_or_default();
        assert!(missing.contains("LUCERNA_BLESS=1 cargo test"), "{missing}");
        assert!(save_png(&solid(8, 8, 0), &dirs.references.join("dark.png")).is_ok());
        let mismatch = check_reference("dark", &solid(8, 8, 255), Tolerance::default(), &dirs, false).err().unwrap_or_default();
        assert!(mismatch.contains("64 of 64 pixels"), "{mismatch}");
        assert!(dirs.output.join("dark.actual.png").exists() && dirs.output.join("dark.diff.png").exists());
        assert!(check_reference("dark", &solid(8, 8, 1), Tolerance::default(), &dirs, false).is_ok());
        let _ = std::fs::remove_dir_all(root);
    }
}
