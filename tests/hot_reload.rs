//! Shader hot reload (`--features hot-reload`), in a headless run: a pipeline loaded from a
//! temporary shader file; a bad edit leaves the picture as it was with the compiler's error
//! (file:line and message) drawn in the frame; a good edit changes the picture. On Vulkan and,
//! with `LUCERNA_BACKEND=gl`, on GL.

#![cfg(feature = "hot-reload")]

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use lucerna::prelude::*;
use lucerna::render::ShaderPipeline;
use lucerna::testing::render_scene;

const VERTEX: &str = "#version 450
// A triangle covering the target, from the vertex index alone.
void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
";

fn fragment(color: &str) -> String {
    format!("#version 450\nlayout(location = 0) out vec4 out_color;\n\nvoid main() {{\n    out_color = vec4({color}, 1.0);\n}}\n")
}

/// A line 5 that does not compile.
const BROKEN: &str =
    "#version 450\nlayout(location = 0) out vec4 out_color;\n\nvoid main() {\n    out_color = vec4(undefined_colour, 1.0);\n}\n";

/// A fresh folder for this test's shaders (under the target dir, removed first).
fn shader_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` over `path` the way editors save: a new file renamed over the old.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Per frame: the pipeline's error and reload count.
type Seen = Arc<Mutex<Vec<(Option<String>, u64)>>>;

/// Frames: 0 draws the red shader; frame 1 saves a broken edit, frame 3 a green one. Each save
/// waits (up to 10 s) for the watcher to see it, so the next frame reloads: deterministic.
struct Edited {
    pipeline: ShaderPipeline,
    fragment: PathBuf,
    shots: PathBuf,
    /// Per frame: the pipeline's error and reload count as the frame began.
    seen: Seen,
}

impl Edited {
    fn save_and_wait(&self, text: &str) {
        save(&self.fragment, text);
        let start = Instant::now();
        while !self.pipeline.changed_on_disk() {
            assert!(start.elapsed() < Duration::from_secs(10), "the watcher never saw {}", self.fragment.display());
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

impl App for Edited {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.seen.lock().unwrap().push((self.pipeline.error(), self.pipeline.reloads()));
        frame.draw(&self.pipeline.pipeline(), &[], 0..3);
        let index = frame.ctx().frame_index();
        frame.screenshot(self.shots.join(format!("{index}.png")));
        match index {
            1 => self.save_and_wait(BROKEN),
            3 => self.save_and_wait(&fragment("0.0, 1.0, 0.0")),
            _ => {}
        }
        Ok(())
    }
}

#[test]
fn a_bad_edit_keeps_the_picture_and_shows_its_error_and_a_good_edit_changes_it() {
    let dir = shader_dir("hot_reload");
    let (vertex, fragment_path) = (dir.join("fill.vert"), dir.join("fill.frag"));
    std::fs::write(&vertex, VERTEX).unwrap();
    std::fs::write(&fragment_path, fragment("1.0, 0.0, 0.0")).unwrap();
    let shots = dir.join("frames");
    let seen = Arc::new(Mutex::new(Vec::new()));
    let settings = Settings { width: 320, height: 160, frames: 5, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let desc = PipelineDesc { name: "fill", cull: Cull::None, depth_test: false, depth_write: false, ..Default::default() };
        let pipeline = gfx.load_pipeline(&desc, &vertex, &fragment_path)?;
        Ok(Edited { pipeline, fragment: fragment_path.clone(), shots: shots.clone(), seen: seen.clone() })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let seen = seen.lock().unwrap().clone();
    let reloads: Vec<u64> = seen.iter().map(|s| s.1).collect();
    assert_eq!(reloads, [0, 0, 0, 0, 1], "one rebuild: the good edit's (the broken one builds nothing)");
    assert!(seen[..2].iter().chain(&seen[4..]).all(|s| s.0.is_none()), "{seen:?}");
    for (error, _) in &seen[2..4] {
        let error = error.as_deref().unwrap_or_default();
        assert!(error.contains("fill.frag:5") && error.contains("undefined_colour"), "the error names file, line and cause: {error}");
    }
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    let frame = |i: u32| lucerna::testing::load_png(&shots.join(format!("{i}.png"))).unwrap();
    let red = [255, 0, 0, 255];
    let green = [0, 255, 0, 255];
    // Frames 0 and 1: red, nothing else.
    for i in [0, 1] {
        assert!(frame(i).pixels().all(|p| p.0 == red), "frame {i} is all red");
    }
    // Frames 2 and 3: the broken edit failed; the red pipeline still draws, the error is at the
    // bottom, in text.
    for i in [2, 3] {
        let image = frame(i);
        assert_eq!(image.get_pixel(160, 20).0, red, "frame {i}: the last good pipeline still draws");
        let text = (80..160).flat_map(|y| (0..320).map(move |x| (x, y))).filter(|&(x, y)| image.get_pixel(x, y).0 != red).count();
        assert!(text > 200, "frame {i}: the error is drawn at the bottom ({text} pixels)");
    }
    // Frame 4: the good edit draws green everywhere, and the error is gone.
    assert!(report.image.pixels().all(|p| p.0 == green), "the green edit fills the last frame");
}

#[test]
fn a_first_compile_that_fails_or_a_missing_file_is_an_error_naming_it() {
    let dir = shader_dir("hot_reload_first");
    let (vertex, broken) = (dir.join("fill.vert"), dir.join("broken.frag"));
    std::fs::write(&vertex, VERTEX).unwrap();
    std::fs::write(&broken, BROKEN).unwrap();
    let errors = Arc::new(Mutex::new(Vec::new()));
    let seen = errors.clone();
    let report = render_scene(&Settings { width: 8, height: 8, ..Default::default() }, |gfx| {
        let desc = PipelineDesc { name: "fill", ..Default::default() };
        for fragment in [broken.clone(), dir.join("missing.frag")] {
            match gfx.load_pipeline(&desc, &vertex, &fragment) {
                Ok(_) => panic!("{} loaded", fragment.display()),
                Err(e) => seen.lock().unwrap().push(e.to_string()),
            }
        }
        Ok(|_: &mut Frame<'_>| Ok(()))
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    let errors = errors.lock().unwrap();
    assert!(errors[0].contains("fill") && errors[0].contains("broken.frag:5") && errors[0].contains("undefined_colour"), "{}", errors[0]);
    assert!(errors[1].contains("missing.frag"), "{}", errors[1]);
}

/// Copies lucerna's built-in shader sources (and their include/) into `dir`.
fn copy_builtin_shaders(dir: &Path) {
    let source = Path::new(lucerna::shaders::SOURCE_DIR);
    for sub in ["", "include"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for entry in std::fs::read_dir(source.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            if path.is_file() {
                std::fs::copy(&path, dir.join(sub).join(path.file_name().unwrap())).unwrap();
            }
        }
    }
}

/// A white debug line across the middle; frame 1 breaks the built-in `debug.frag`, frame 3
/// makes it draw red.
struct EditedBuiltin {
    fragment: PathBuf,
    shots: PathBuf,
    /// A lit cube top left: its pipeline is rebuilt from the reloaded (unchanged) lit shaders.
    cube: std::sync::Arc<Model>,
}

impl EditedBuiltin {
    fn save_and_wait(&self, frame: &Frame<'_>, text: &str) {
        save(&self.fragment, text);
        let start = Instant::now();
        while !frame.gfx().shader_changes_pending() {
            assert!(start.elapsed() < Duration::from_secs(10), "the watcher never saw {}", self.fragment.display());
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

impl App for EditedBuiltin {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        frame.set_camera(Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0), Vec3::Z);
        frame.add_light(Light::directional(Vec3::new(-0.3, -0.5, -1.0)));
        self.cube.draw(frame, Mat4::from_translation(Vec3::new(-0.8, 0.8, 0.0)) * Mat4::from_scale(Vec3::splat(0.2)));
        frame.set_debug_depth_test(false);
        for y in [0.49, 0.5, 0.51] {
            frame.debug_line(Vec3::new(-1.0, y, 0.0), Vec3::new(1.0, y, 0.0), Vec4::ONE);
        }
        let index = frame.ctx().frame_index();
        frame.screenshot(self.shots.join(format!("{index}.png")));
        match index {
            1 => self.save_and_wait(frame, BROKEN),
            3 => self.save_and_wait(frame, "#version 450\nlayout(location = 0) in vec4 v_color;\nlayout(location = 0) out vec4 out_color;\n\nvoid main() {\n    out_color = vec4(1.0, 0.0, 0.0, v_color.a);\n}\n"),
            _ => {}
        }
        Ok(())
    }
}

#[test]
fn built_in_shaders_reload_from_a_watched_copy_of_their_sources() {
    let dir = shader_dir("hot_reload_builtin");
    copy_builtin_shaders(&dir);
    let shots = dir.join("frames");
    let settings = Settings { width: 320, height: 160, frames: 5, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        gfx.watch_builtin_shaders(&dir)?;
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::default())?;
        Ok(EditedBuiltin { fragment: dir.join("debug.frag"), shots: shots.clone(), cube })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((report.validation.errors, report.validation.warnings), (0, 0));
    let frame = |i: u32| lucerna::testing::load_png(&shots.join(format!("{i}.png"))).unwrap();
    // The line is 40 pixels from the top (y = 0.5 of −1..1 over 160 rows).
    let line = |image: &image::RgbaImage| image.get_pixel(160, 40).0;
    for i in [0, 1] {
        assert_eq!(line(&frame(i)), [255, 255, 255, 255], "frame {i}: the embedded debug.frag");
    }
    for i in [2, 3] {
        let image = frame(i);
        assert_eq!(line(&image), [255, 255, 255, 255], "frame {i}: the broken edit changes nothing");
        let text =
            (80..160).flat_map(|y| (0..320).map(move |x| (x, y))).filter(|&(x, y)| image.get_pixel(x, y).0 != [0, 0, 0, 255]).count();
        assert!(text > 200, "frame {i}: the error is drawn ({text} pixels)");
    }
    assert_eq!(line(&report.image), [255, 0, 0, 255], "the good edit draws the line red");
    // The lit cube's pipeline was made again from the recompiled lit shaders: the same pixels.
    let cube = |image: &image::RgbaImage| {
        (8..24).flat_map(|y| (16..48).map(move |x| (x, y))).map(|(x, y)| image.get_pixel(x, y).0).collect::<Vec<_>>()
    };
    assert!(cube(&frame(0)).iter().any(|p| *p != [0, 0, 0, 255]), "the cube is drawn");
    assert_eq!(cube(&frame(0)), cube(&report.image), "the reloaded lit shaders draw the cube as before");
    assert!(report.last_stats.pipelines_created >= 1, "the cube's pipeline was made again: {:?}", report.last_stats);
    assert!(report.image.pixels().skip(100 * 320).all(|p| p.0 == [0, 0, 0, 255]), "and the error is gone");
}
