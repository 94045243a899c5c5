//! The scene benchmark: `cargo run --release --example bench -- --scene NAME --frames N`.
//!
//! Headless, 800×600 by default, validation off. One line per measurement:
//! `scene=NAME path=engine|raw backend=vulkan fps=F ms_per_frame=F cpu_ms_per_frame=F first_frame_ms=F`
//! then, for scenes with a raw path, `scene=NAME ratio=R` (engine fps / raw fps, same run).
//!
//! fps and ms_per_frame are over frames 2..=N (steady state); cpu_ms_per_frame is the calling
//! thread's CPU time per frame (recording and submitting, waits excluded); first_frame_ms is from
//! the start of that path's run (instance creation included) until its first frame had finished.
//! For `triangle` and the anchor scenes, a last line gives the time from starting a fresh process
//! until its first frame has finished: `scene=NAME process_start_to_first_frame_ms=F`.
//! With `--features opengl`, `triangle` and the anchor scenes also run the engine on the GL
//! backend in the same rounds: a `backend=gl` line and `scene=NAME gl_vs_vulkan=R`.
//! Each path runs three times, interleaved (raw, engine, raw, engine, …); the fastest run is
//! reported, so a burst of machine noise hurts neither side alone — except for the anchor scenes.
//!
//! The anchor scenes (`cubes-1k`, `cubes-10k`, `terrain-256`, `sphere-100k`: the definitions of
//! `../shared/bench/scenes`, in `support/anchor.rs`) compare `examples/anchor.rs` — the scene as a
//! user writes it with the public API — with `support/raw_anchor.rs`, the cheapest correct raw
//! renderer of it (the limit), 150 frames per run by default; medians of nine rounds (which path
//! runs first alternates), and `cpu_ns_per_entity`. Their
//! `ratio` is the median of the rounds' own engine/raw ratios (a round's two runs are seconds
//! apart, so drift of the machine's speed between rounds cancels), then `rounds=` lists them;
//! `gl_vs_vulkan_paired` is the same for GL.

#[allow(dead_code)]
#[path = "triangle.rs"]
mod triangle;

#[allow(dead_code)]
#[path = "triangle_raw.rs"]
mod triangle_raw;

// The showcase needs the ui and physics features (`make bench` builds them for its scene).
#[cfg(all(feature = "ui", feature = "physics"))]
#[allow(dead_code)]
#[path = "showcase.rs"]
mod showcase;

#[allow(dead_code)]
#[path = "viewer.rs"]
mod viewer;

#[allow(dead_code)]
#[path = "anchor.rs"]
mod anchor_scenes;

#[allow(dead_code)]
#[path = "support/raw_anchor.rs"]
mod raw_anchor;

#[path = "support/scene_benches.rs"]
mod scene_benches;

/// The anchor scene definitions, where `raw_anchor` looks for them (`super::anchor`).
use anchor_scenes::anchor;

use std::process::ExitCode;
use std::time::Duration;

use lucerna::app::Args;
use lucerna::scene::{Model, ModelOptions};
use lucerna::{Settings, ValidationMode};

const SCENES: &str = "triangle, text-10k, showcase, cubes-1k, cubes-10k, terrain-256, sphere-100k, shadows, model, obj-load, gltf-load, nodes-10k, pbr, noise, procedural";

/// Interleaved runs per path; the fastest of each is reported.
const ROUNDS: usize = 3;

/// Rounds of an anchor scene: their paired ratios' median is its figure. Nine short rounds,
/// not three long ones: consecutive runs of the same program differ by up to 25 % on this
/// machine kind (other tenants), a burst lands on one side of a round, and only a median of
/// many rounds stays put.
const ANCHOR_ROUNDS: usize = 9;

/// Frames per run of an anchor scene unless `--frames` says otherwise (nine rounds of two or
/// three runs each keep `terrain-256` under ten minutes on lavapipe).
const ANCHOR_FRAMES: u32 = 150;

/// One path's figures.
#[derive(Clone, Copy)]
struct Figures {
    fps: f64,
    cpu_ms_per_frame: f64,
    first_frame_ms: f64,
}

impl Figures {
    fn new(frames: u32, steady: Duration, steady_cpu: Duration, first_frame: Duration) -> Self {
        let steady_frames = f64::from(frames.saturating_sub(1).max(1));
        let secs = steady.as_secs_f64().max(1e-9);
        Figures {
            fps: steady_frames / secs,
            cpu_ms_per_frame: steady_cpu.as_secs_f64() * 1000.0 / steady_frames,
            first_frame_ms: first_frame.as_secs_f64() * 1000.0,
        }
    }

    fn line(&self, scene: &str, path: &str) -> String {
        self.line_on(scene, path, "vulkan")
    }

    fn line_on(&self, scene: &str, path: &str, backend: &str) -> String {
        format!(
            "scene={scene} path={path} backend={backend} fps={:.1} ms_per_frame={:.3} cpu_ms_per_frame={:.3} first_frame_ms={:.1}",
            self.fps,
            1000.0 / self.fps,
            self.cpu_ms_per_frame,
            self.first_frame_ms
        )
    }
}

fn best(a: Option<Figures>, b: Figures) -> Figures {
    match a {
        Some(a) if a.fps >= b.fps => a,
        _ => b,
    }
}

fn engine<A: lucerna::App>(settings: &Settings, init: impl FnOnce(&mut lucerna::Gfx) -> lucerna::Result<A>) -> lucerna::Result<Figures> {
    let r = lucerna::run_headless(settings, init)?;
    Ok(Figures::new(r.frames, r.steady_time, r.steady_cpu_time, r.first_frame))
}

/// The engine path again on the OpenGL backend, when it is compiled in (`--features opengl`):
/// one more interleaved run per round, so both backends see the same machine noise.
#[derive(Default)]
struct GlSide(Option<Figures>);

impl GlSide {
    #[allow(unused_variables)] // settings and init are unused without the opengl feature
    fn round<A: lucerna::App>(
        &mut self,
        settings: &Settings,
        init: impl FnOnce(&mut lucerna::Gfx) -> lucerna::Result<A>,
    ) -> lucerna::Result<()> {
        #[cfg(feature = "opengl")]
        {
            let gl = Settings { backend: Some(lucerna::backend::select::BackendKind::Gl), ..settings.clone() };
            self.0 = Some(best(self.0.take(), engine(&gl, init)?));
        }
        Ok(())
    }

    /// Prints `backend=gl` and `scene=NAME gl_vs_vulkan=R` (GL fps / Vulkan fps, same run).
    fn report(&self, scene: &str, vulkan: &Figures) {
        match &self.0 {
            Some(gl) => {
                println!("{}", gl.line_on(scene, "engine", "gl"));
                println!("scene={scene} gl_vs_vulkan={:.3}", gl.fps / vulkan.fps);
            }
            None => println!("scene={scene} backend=gl skipped (build with --features opengl)"),
        }
    }
}

fn run() -> lucerna::Result<()> {
    let args = Args::parse_with(std::env::args().skip(1), &["scene", "path"])?;
    if args.help {
        println!("bench: --scene {{{SCENES}}} --frames N (default 1000; anchor scenes {ANCHOR_FRAMES}) --size WxH (default 800x600)");
        println!("       anchor scenes: --path engine|raw runs one path once (for profilers)");
        return Ok(());
    }
    let scene = args.extra("scene").unwrap_or("triangle").to_string();
    let anchor = anchor_scenes::SCENES.contains(&scene.as_str());
    let frames = args.frames.unwrap_or(if anchor { ANCHOR_FRAMES } else { 1000 });
    let (width, height) = args.size.unwrap_or((800, 600));
    let base = Settings { width, height, frames, headless: true, validation: ValidationMode::Off, ..Settings::default() };
    match scene.as_str() {
        "triangle" => {
            let settings = Settings { clear_color: triangle::CLEAR, ..base };
            let (mut raw, mut eng, mut gl) = (None, None, GlSide::default());
            for _ in 0..ROUNDS {
                let r = triangle_raw::render(width, height, frames, ValidationMode::Off)?;
                raw = Some(best(raw, Figures::new(r.frames, r.steady_time, r.steady_cpu_time, r.first_frame)));
                eng = Some(best(eng, engine(&settings, triangle::Triangle::new)?));
                gl.round(&settings, triangle::Triangle::new)?;
            }
            if let (Some(raw), Some(eng)) = (raw, eng) {
                println!("{}", eng.line(&scene, "engine"));
                println!("{}", raw.line(&scene, "raw"));
                println!("scene={scene} ratio={:.3}", eng.fps / raw.fps);
                gl.report(&scene, &eng);
                println!("scene={scene} process_start_to_first_frame_ms={:.1}", process_start_to_first_frame(None)?.as_secs_f64() * 1000.0);
            }
        }
        #[cfg(all(feature = "ui", feature = "physics"))]
        "showcase" => {
            // The inspector closed: the figure is the scene's (the target: 30 fps at 800x600).
            let settings = Settings { clear_color: showcase::settings().clear_color, msaa: showcase::settings().msaa, ..base };
            let first = engine(&settings, |gfx| showcase::Showcase::with_inspector(gfx, Some(false)))?;
            let second = engine(&settings, |gfx| showcase::Showcase::with_inspector(gfx, Some(false)))?;
            println!("{}", best(Some(first), second).line(&scene, "engine"));
        }
        #[cfg(not(all(feature = "ui", feature = "physics")))]
        "showcase" => {
            return Err(lucerna::Error::InvalidArgument("--scene showcase needs --features ui,physics".into()));
        }
        _ if anchor => match args.extra("path") {
            Some(_) => anchor_path(&scene, args.choice("path", &["engine", "raw"])?, frames)?,
            None => anchor_bench(&scene, frames)?,
        },
        "model" => {
            let spot = data_path("spot/spot_triangulated.obj");
            let options = ModelOptions { diffuse_map: Some(data_path("spot/spot_texture.png")), ..Default::default() };
            let first = engine(&base, |gfx| viewer::Viewer::new(gfx, &spot, &options))?;
            let second = engine(&base, |gfx| viewer::Viewer::new(gfx, &spot, &options))?;
            println!("{}", best(Some(first), second).line(&scene, "engine"));
        }
        "obj-load" => {
            obj_load(&data_path("big/plane.obj"))?;
            let generated = std::env::temp_dir().join("lucerna-bench-grid.obj");
            write_grid_obj(&generated, 700)?;
            obj_load(&generated)?;
            let _ = std::fs::remove_file(&generated);
            // One concave face of 200,000 corners (a star): triangulation at scale.
            let star = std::env::temp_dir().join("lucerna-bench-star.obj");
            write_star_obj(&star, 200_000)?;
            obj_load(&star)?;
            let _ = std::fs::remove_file(&star);
        }
        "gltf-load" => {
            let largest = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf/TextureCoordinateTest.gltf");
            scene_benches::gltf_load(&largest, None)?;
            let generated = std::env::temp_dir().join("lucerna-bench-grid.glb");
            let png = scene_benches::write_grid_glb(&generated, 700, 1024)?;
            scene_benches::gltf_load(&generated, Some(&png))?;
            let _ = std::fs::remove_file(&generated);
            scene_benches::large_png_decode()?;
        }
        "nodes-10k" => scene_benches::nodes_bench(&Settings { frames: args.frames.unwrap_or(300), ..base.clone() })?,
        "text-10k" => {
            let settings = Settings { clear_color: triangle::CLEAR, ..base };
            let (mut plain, mut text) = (None, None);
            let mut draws = 0;
            for _ in 0..ROUNDS {
                plain = Some(best(plain, engine(&settings, triangle::Triangle::new)?));
                let r = lucerna::run_headless(&settings, |gfx| triangle::Triangle::new(gfx).map(|t| TextLoad { triangle: t, draws: 0 }))?;
                text = Some(best(text, Figures::new(r.frames, r.steady_time, r.steady_cpu_time, r.first_frame)));
                draws = TEXT_DRAWS.load(std::sync::atomic::Ordering::Relaxed);
            }
            if let (Some(plain), Some(text)) = (plain, text) {
                println!("{}", text.line(&scene, "engine"));
                println!(
                    "scene={scene} chars_per_frame=10000 text_draw_calls={draws} added_ms_per_frame={:.3} added_cpu_ms_per_frame={:.3}",
                    1000.0 / text.fps - 1000.0 / plain.fps,
                    text.cpu_ms_per_frame - plain.cpu_ms_per_frame
                );
            }
        }
        "shadows" => shadows_bench(args.frames.unwrap_or(SHADOW_FRAMES))?,
        "pbr" => pbr_bench(args.frames.unwrap_or(ANCHOR_FRAMES))?,
        "noise" => noise_bench(),
        "procedural" => procedural_bench()?,
        other => return Err(lucerna::Error::InvalidArgument(format!("unknown scene {other:?}; scenes: {SCENES}"))),
    }
    Ok(())
}

fn data_path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/obj").join(rel)
}

/// The median of a few figures by fps (the anchor scenes' targets are medians).
fn median(mut runs: Vec<Figures>) -> Option<Figures> {
    runs.sort_by(|a, b| a.fps.total_cmp(&b.fps));
    runs.get(runs.len() / 2).copied()
}

/// `a[k].fps / b[k].fps` for each round both have.
fn paired_ratios(a: &[Figures], b: &[Figures]) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a.fps / b.fps).collect()
}

/// The median of some figures (0 for none).
fn median_of(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.get(sorted.len() / 2).copied().unwrap_or(0.0)
}

/// `0.981,1.002,0.990`.
fn list(values: &[f64]) -> String {
    values.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(",")
}

/// Runs of the `shadows` bench scene: each frame count of one [`anchor_scenes::Alternating`]
/// run, a multiple of its turns.
const SHADOW_FRAMES: u32 = 600;

/// `cubes-1k` with a cascaded sun shadow and a spot shadow against the same lights casting
/// none, measured in one run that switches between the two every few frames
/// ([`anchor_scenes::Alternating`]): separate runs, even interleaved, differ by a third on this
/// machine, the turns of one run by a few hundredths. `ANCHOR_ROUNDS / 3` runs per backend
/// (Vulkan, and GL when compiled in); medians of the share of the shadowed frame the shadows
/// take (`1 − fps_shadowed / fps_plain`). Twice: the scene still (its maps drawn once, then
/// reused) and with one cube turning (drawn every frame).
fn shadows_bench(frames: u32) -> lucerna::Result<()> {
    for moving in [false, true] {
        let settings = Settings { frames, headless: true, validation: ValidationMode::Off, ..anchor_scenes::settings() };
        let name = if moving { "shadows-moving" } else { "shadows" };
        #[allow(unused_mut)] // GL only with the opengl feature
        let mut backends = vec![("vulkan", settings.clone())];
        #[cfg(feature = "opengl")]
        backends.push(("gl", Settings { backend: Some(lucerna::backend::select::BackendKind::Gl), ..settings.clone() }));
        for (backend, settings) in backends {
            let (mut on, mut off, mut shares) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..(ANCHOR_ROUNDS / 3).max(1) {
                let result = std::sync::Arc::new(std::sync::Mutex::new(None));
                let slot = result.clone();
                lucerna::run_headless(&settings, move |gfx| {
                    let mut app = anchor_scenes::Alternating::new(gfx, moving)?;
                    Ok(move |frame: &mut lucerna::Frame<'_>| {
                        lucerna::App::render(&mut app, frame)?;
                        *slot.lock().unwrap_or_else(|e| e.into_inner()) = Some((app.fps(), app.share()));
                        Ok(())
                    })
                })?;
                let figures = *result.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(([fps_on, fps_off], share)) = figures {
                    on.push(fps_on);
                    off.push(fps_off);
                    shares.push(share);
                }
            }
            println!(
                "scene={name} backend={backend} fps_shadowed={:.1} fps_plain={:.1} shadow_share_of_frame={:.3} runs={}",
                median_of(&on),
                median_of(&off),
                median_of(&shares),
                list(&shares)
            );
        }
        if !cfg!(feature = "opengl") {
            println!("scene={name} backend=gl skipped (build with --features opengl)");
        }
    }
    Ok(())
}

/// An anchor scene: the public-API app of `examples/anchor.rs` against the limit renderer of
/// `support/raw_anchor.rs` (and GL when compiled in), alternated `ANCHOR_ROUNDS` times; medians.
/// `cubes-1k` and `sphere-100k` with metallic-roughness materials (dielectric, roughness 0.5)
/// against the same scenes in Phong: five rounds each, which shading runs first alternating;
/// `pbr_vs_phong` is the median of the rounds' fps ratios.
fn pbr_bench(frames: u32) -> lucerna::Result<()> {
    let settings = Settings { frames, headless: true, validation: ValidationMode::Off, ..anchor_scenes::settings() };
    for scene in ["cubes-1k", "sphere-100k"] {
        let (mut phong, mut pbr) = (Vec::new(), Vec::new());
        let run = |shading| engine(&settings, |gfx| anchor_scenes::AnchorScene::shaded(gfx, scene, shading));
        for round in 0..5 {
            let metal = Some(lucerna::render::MetallicRoughness::new(0.0, 0.5));
            if round % 2 == 0 {
                phong.push(run(None)?);
                pbr.push(run(metal)?);
            } else {
                pbr.push(run(metal)?);
                phong.push(run(None)?);
            }
        }
        let ratios = paired_ratios(&pbr, &phong);
        let (Some(phong), Some(pbr)) = (median(phong), median(pbr)) else { continue };
        println!("{}", pbr.line(scene, "engine-pbr"));
        println!("{}", phong.line(scene, "engine"));
        println!("scene={scene} pbr_vs_phong={:.3} rounds={}", median_of(&ratios), list(&ratios));
    }
    Ok(())
}

fn anchor_bench(scene: &str, frames: u32) -> lucerna::Result<()> {
    let settings = Settings { frames, headless: true, validation: ValidationMode::Off, ..anchor_scenes::settings() };
    let (mut raw, mut eng, mut gl) = (Vec::new(), Vec::new(), Vec::new());
    let raw_run = || -> lucerna::Result<Figures> {
        let r = raw_anchor::render(scene, frames, ValidationMode::Off)?;
        Ok(Figures::new(r.frames, r.steady, r.steady_cpu, r.first_frame))
    };
    let engine_run = || engine(&settings, |gfx| anchor_scenes::AnchorScene::new(gfx, scene));
    for round in 0..ANCHOR_ROUNDS {
        // Which path runs first alternates, so a bias of the order (a warmer cache, a clock
        // that ramps) falls on both sides alike.
        if round % 2 == 0 {
            raw.push(raw_run()?);
            eng.push(engine_run()?);
        } else {
            eng.push(engine_run()?);
            raw.push(raw_run()?);
        }
        let mut side = GlSide::default();
        side.round(&settings, |gfx| anchor_scenes::AnchorScene::new(gfx, scene))?;
        gl.extend(side.0);
    }
    // Ratios pair the runs of one round (seconds apart), so drift of the machine's speed between
    // rounds cancels; the figure is their median, the rounds' ratios follow it.
    let ratios = paired_ratios(&eng, &raw);
    let gl_ratios = paired_ratios(&gl, &eng);
    let (Some(raw), Some(eng)) = (median(raw), median(eng)) else { return Ok(()) };
    println!("{}", eng.line(scene, "engine"));
    println!("{}", raw.line(scene, "raw"));
    println!("scene={scene} ratio={:.3} rounds={}", median_of(&ratios), list(&ratios));
    let entities = if scene.starts_with("cubes") { scene.trim_start_matches("cubes-").replace('k', "000").parse().unwrap_or(1) } else { 1 };
    println!("scene={scene} entities={entities} cpu_ns_per_entity={:.0}", eng.cpu_ms_per_frame * 1e6 / f64::from(entities));
    GlSide(median(gl)).report(scene, &eng);
    if !gl_ratios.is_empty() {
        println!("scene={scene} gl_vs_vulkan_paired={:.3} rounds={}", median_of(&gl_ratios), list(&gl_ratios));
    }
    let first = process_start_to_first_frame(Some(scene))?;
    println!("scene={scene} process_start_to_first_frame_ms={:.1}", first.as_secs_f64() * 1000.0);
    Ok(())
}

/// One path of an anchor scene, once: what a profiler looks at.
fn anchor_path(scene: &str, path: &str, frames: u32) -> lucerna::Result<()> {
    let figures = if path == "raw" {
        let r = raw_anchor::render(scene, frames, ValidationMode::Off)?;
        Figures::new(r.frames, r.steady, r.steady_cpu, r.first_frame)
    } else {
        let settings = Settings { frames, headless: true, validation: ValidationMode::Off, ..anchor_scenes::settings() };
        engine(&settings, |gfx| anchor_scenes::AnchorScene::new(gfx, scene))?
    };
    println!("{}", figures.line(scene, path));
    Ok(())
}

/// Times tobj alone, lucerna's CPU loader, and `Model::load` (parse + triangulate + normals +
/// upload) on one file; prints MB/s and the ratio to tobj.
fn obj_load(path: &std::path::Path) -> lucerna::Result<()> {
    let mb = std::fs::metadata(path).map_err(|e| lucerna::Error::io_error(path, e))?.len() as f64 / 1e6;
    let best_of = |f: &mut dyn FnMut() -> lucerna::Result<()>| -> lucerna::Result<f64> {
        let mut best = f64::MAX;
        for _ in 0..3 {
            let start = std::time::Instant::now();
            f()?;
            best = best.min(start.elapsed().as_secs_f64());
        }
        Ok(best)
    };
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: false, ignore_lines: false };
    let tobj_s =
        best_of(&mut || tobj::load_obj(path, &options).map(drop).map_err(|e| lucerna::Error::InvalidArgument(format!("tobj: {e}"))))?;
    let cpu_s = best_of(&mut || lucerna::asset::load_obj(path, &Default::default()).map(drop))?;
    let settings = Settings { width: 8, height: 8, headless: true, validation: ValidationMode::Off, ..Settings::default() };
    let mut upload_s = 0.0;
    lucerna::run_headless(&settings, |gfx| {
        upload_s = best_of(&mut || {
            // A fresh load each time (the cache would return the first one).
            let data = lucerna::asset::load_obj(path, &Default::default())?;
            Model::from_data(gfx, "bench", &data, &ModelOptions::default()).map(drop)
        })?;
        Ok(NoOp)
    })?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    println!(
        "scene=obj-load file={name} size_mb={mb:.1} lucerna_cpu_ms={:.0} tobj_mb_per_s={:.1} lucerna_cpu_mb_per_s={:.1} model_load_mb_per_s={:.1} ratio_cpu={:.2} ratio_model={:.2}",
        cpu_s * 1e3,
        mb / tobj_s,
        mb / cpu_s,
        mb / upload_s,
        cpu_s / tobj_s,
        upload_s / tobj_s
    );
    Ok(())
}

struct NoOp;

impl lucerna::App for NoOp {
    fn render(&mut self, _: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
        Ok(())
    }
}

/// Writes an OBJ grid of `n × n` vertices, texture coordinates and quads (≈ 50 MB at n = 700).
fn write_grid_obj(path: &std::path::Path, n: usize) -> lucerna::Result<()> {
    use std::io::Write;
    let file = std::fs::File::create(path).map_err(|e| lucerna::Error::io_error(path, e))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e| lucerna::Error::io_error(path, e);
    for z in 0..n {
        for x in 0..n {
            let h = ((x as f32 * 0.05).sin() * (z as f32 * 0.07).cos()) * 2.0;
            writeln!(w, "v {:.5} {:.5} {:.5}", x as f32 * 0.1, h, z as f32 * 0.1).map_err(io)?;
        }
    }
    for z in 0..n {
        for x in 0..n {
            writeln!(w, "vt {:.5} {:.5}", x as f32 / n as f32, z as f32 / n as f32).map_err(io)?;
        }
    }
    for z in 0..n - 1 {
        for x in 0..n - 1 {
            let i = z * n + x + 1;
            writeln!(w, "f {a}/{a} {b}/{b} {c}/{c} {d}/{d}", a = i, b = i + n, c = i + n + 1, d = i + 1).map_err(io)?;
        }
    }
    w.flush().map_err(io)
}

/// Writes an OBJ of one face: a star of `n` corners alternating between radii 1 and 0.6.
fn write_star_obj(path: &std::path::Path, n: usize) -> lucerna::Result<()> {
    use std::io::Write;
    let file = std::fs::File::create(path).map_err(|e| lucerna::Error::io_error(path, e))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e| lucerna::Error::io_error(path, e);
    for i in 0..n {
        let (s, c) = (std::f64::consts::TAU * i as f64 / n as f64).sin_cos();
        let r = if i % 2 == 0 { 1.0 } else { 0.6 };
        writeln!(w, "v {:.7} {:.7} 0", r * c, r * s).map_err(io)?;
    }
    write!(w, "f").map_err(io)?;
    for i in 1..=n {
        write!(w, " {i}").map_err(io)?;
    }
    writeln!(w).map_err(io)?;
    w.flush().map_err(io)
}

/// Text draw calls of the last measured frame (reported by `TextLoad`).
static TEXT_DRAWS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

/// The triangle plus 10,000 characters of text per frame (125 lines of 80).
struct TextLoad {
    triangle: triangle::Triangle,
    draws: u32,
}

impl lucerna::App for TextLoad {
    fn render(&mut self, frame: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
        self.triangle.render(frame)?;
        let line: String = (0..80).map(|i| char::from(b'!' + (i % 90) as u8)).collect();
        let style = lucerna::render::TextStyle::default();
        for row in 0..125 {
            frame.draw_text(&line, 0.0, row as f32 * 4.8, &style);
        }
        self.draws = frame.gfx().text_draw_calls();
        TEXT_DRAWS.store(self.draws, std::sync::atomic::Ordering::Relaxed);
        Ok(())
    }
}

/// Best of five runs of `f`, in seconds.
fn best_time(mut f: impl FnMut()) -> f64 {
    (0..5)
        .map(|_| {
            let start = std::time::Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::MAX, f64::min)
}

/// 3D Perlin per sample and a 256 × 256 grid of 6-octave 3D fBm: lucerna, `noise`, `fastnoise-lite`.
fn noise_bench() {
    use noise::{MultiFractal, NoiseFn};
    let samples = 1_000_000usize;
    let point = |i: usize| (i as f32 * 0.0137, (i % 977) as f32 * 0.031, (i % 331) as f32 * 0.017);
    let ours = lucerna::procedural::Perlin::new(1);
    let theirs = noise::Perlin::new(1);
    let mut fast = fastnoise_lite::FastNoiseLite::with_seed(1);
    fast.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    fast.set_frequency(Some(1.0));
    let mut sink = 0.0f64;
    let t_ours = best_time(|| sink += (0..samples).map(point).map(|(x, y, z)| f64::from(ours.noise3(x, y, z))).sum::<f64>());
    let t_noise =
        best_time(|| sink += (0..samples).map(point).map(|(x, y, z)| theirs.get([f64::from(x), f64::from(y), f64::from(z)])).sum::<f64>());
    let t_fast = best_time(|| sink += (0..samples).map(point).map(|(x, y, z)| f64::from(fast.get_noise_3d(x, y, z))).sum::<f64>());
    let ns = |t: f64| t * 1e9 / samples as f64;
    println!(
        "scene=noise kind=perlin3 lucerna_ns_per_sample={:.2} noise_ns_per_sample={:.2} fastnoise_lite_ns_per_sample={:.2} ratio_vs_fastnoise_lite={:.2}",
        ns(t_ours),
        ns(t_noise),
        ns(t_fast),
        t_fast / t_ours
    );
    // fBm grids: 6 octaves, lacunarity 2, gain 0.5, on a 256 × 256 plane of 3D space.
    let fbm = lucerna::procedural::Fbm::new(1, 6);
    let nfbm = noise::Fbm::<noise::Perlin>::new(1).set_octaves(6);
    let mut ffbm = fastnoise_lite::FastNoiseLite::with_seed(1);
    ffbm.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
    ffbm.set_fractal_type(Some(fastnoise_lite::FractalType::FBm));
    ffbm.set_fractal_octaves(Some(6));
    ffbm.set_frequency(Some(1.0));
    let n = 256;
    let g_ours = best_time(|| sink += fbm.grid3((0.1, 0.2, 0.3), 0.05, n, n).iter().map(|v| f64::from(*v)).sum::<f64>());
    let g_noise = best_time(|| {
        for j in 0..n {
            for i in 0..n {
                sink += nfbm.get([0.1 + i as f64 * 0.05, 0.2 + j as f64 * 0.05, 0.3]);
            }
        }
    });
    let g_fast = best_time(|| {
        for j in 0..n {
            for i in 0..n {
                sink += f64::from(ffbm.get_noise_3d(0.1 + i as f32 * 0.05, 0.2 + j as f32 * 0.05, 0.3));
            }
        }
    });
    let per = |t: f64| t * 1e9 / (n * n * 6) as f64;
    println!(
        "scene=noise kind=fbm3-256x256x6 lucerna_ms={:.2} noise_ms={:.2} fastnoise_lite_ms={:.2} lucerna_ns_per_octave_sample={:.2} ratio_vs_fastnoise_lite={:.2}",
        g_ours * 1e3,
        g_noise * 1e3,
        g_fast * 1e3,
        per(g_ours),
        g_fast / g_ours
    );
    std::hint::black_box(sink);
}

/// Terrain generation, voxel meshing and surface nets throughput.
fn procedural_bench() -> lucerna::Result<()> {
    use lucerna::glam::{IVec3, UVec3, Vec2};
    use lucerna::procedural::{Atlas, Chunk, Fbm, TerrainDesc, mesh_chunk, surface_nets, terrain, thesis_heights};
    let desc = TerrainDesc { columns: 1024, rows: 1024, size: Vec2::splat(1024.0), ..Default::default() };
    let heights = thesis_heights(1, 40.0, 8.0);
    let mut mesh = None;
    let t_terrain = best_time(|| mesh = Some(terrain(&desc, &heights)));
    let mesh = mesh.unwrap_or_default();
    let settings = Settings { width: 8, height: 8, headless: true, validation: ValidationMode::Off, ..Settings::default() };
    let mut t_upload = 0.0;
    lucerna::run_headless(&settings, |gfx| {
        t_upload = best_time(|| {
            let _ = gfx.create_mesh("terrain", &mesh);
        });
        Ok(NoOp)
    })?;
    println!(
        "scene=procedural kind=terrain-1024 generate_ms={:.1} upload_ms={:.1} vertices={}",
        t_terrain * 1e3,
        t_upload * 1e3,
        mesh.positions.len()
    );
    let big = TerrainDesc { columns: 2048, rows: 2048, size: Vec2::splat(2048.0), ..Default::default() };
    let start = std::time::Instant::now();
    let big_mesh = terrain(&big, &heights);
    let valid = big_mesh.validate("terrain-2048").is_ok();
    println!(
        "scene=procedural kind=terrain-2048 generate_ms={:.1} vertices={} valid={valid}",
        start.elapsed().as_secs_f64() * 1e3,
        big_mesh.positions.len()
    );
    drop(big_mesh);
    let fbm = Fbm::new(3, 4);
    let world = |p: IVec3| u8::from(p.y as f32 <= 16.0 + fbm.noise2(p.x as f32 * 0.05, p.z as f32 * 0.05) * 10.0 && p.y >= 0);
    let chunks: Vec<Chunk> = (0..16).map(|i| Chunk::generate(IVec3::new(i % 4, 0, i / 4) * 32, 32, world)).collect();
    let atlas = Atlas { tiles: 4, tile: |_, _| 0 };
    let t_mesh = best_time(|| {
        for c in &chunks {
            std::hint::black_box(mesh_chunk(c, |p| if p.y < 0 { 1 } else { world(p) }, &atlas));
        }
    });
    println!("scene=procedural kind=voxel-32 chunks_per_s={:.0}", chunks.len() as f64 / t_mesh);
    let field = Fbm::new(4, 3);
    let cells = UVec3::splat(64);
    let t_nets = best_time(|| {
        std::hint::black_box(surface_nets(
            |p| p.y * 0.1 + field.noise3(p.x * 0.05, p.y * 0.05, p.z * 0.05),
            lucerna::glam::Vec3::splat(-32.0),
            lucerna::glam::Vec3::splat(32.0),
            cells,
        ));
    });
    println!("scene=procedural kind=surface-nets-64 cells_per_s={:.0}", (64u64 * 64 * 64) as f64 / t_nets);
    Ok(())
}

/// Argument that makes the bench a first-frame probe (see [`process_start_to_first_frame`]).
const PROBE: &str = "--first-frame-probe";

/// Wraps the triangle: when frame 2 starts rendering, frame 1 has finished on the GPU (headless
/// runs wait for their first frame), so that is when the probe reports.
/// An app that says `first-frame-done` when its second frame starts (the first has finished).
struct Probe<A>(A);

impl<A: lucerna::App> lucerna::App for Probe<A> {
    fn render(&mut self, frame: &mut lucerna::Frame<'_>) -> lucerna::Result<()> {
        if frame.ctx().frame_index() == 1 {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "first-frame-done");
            let _ = out.flush();
        }
        self.0.render(frame)
    }
}

/// Time from spawning a fresh process (this binary as a probe, engine path, 800×600, validation
/// off) until it reports its first finished frame: exec, loader, instance, device and pipeline
/// creation included. `scene`: an anchor scene, else the triangle.
fn process_start_to_first_frame(scene: Option<&str>) -> lucerna::Result<Duration> {
    use std::io::BufRead;
    let exe = std::env::current_exe().map_err(|e| lucerna::Error::io_error("current executable", e))?;
    let start = std::time::Instant::now();
    let mut child = std::process::Command::new(&exe)
        .arg(PROBE)
        .args(scene)
        .env("LUCERNA_VALIDATION", "0")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| lucerna::Error::io_error(&exe, e))?;
    let mut line = String::new();
    if let Some(stdout) = child.stdout.take() {
        let _ = std::io::BufReader::new(stdout).read_line(&mut line);
    }
    let elapsed = start.elapsed();
    let status = child.wait().map_err(|e| lucerna::Error::io_error(&exe, e))?;
    if line.trim() != "first-frame-done" || !status.success() {
        return Err(lucerna::Error::InvalidArgument(format!("the first-frame probe failed ({status}, said {line:?})")));
    }
    Ok(elapsed)
}

fn probe(scene: Option<String>) -> lucerna::Result<()> {
    let settings =
        Settings { frames: 2, headless: true, validation: ValidationMode::Off, clear_color: triangle::CLEAR, ..Settings::default() };
    match scene {
        Some(scene) => {
            let settings = Settings { frames: 2, headless: true, validation: ValidationMode::Off, ..anchor_scenes::settings() };
            lucerna::run_headless(&settings, |gfx| anchor_scenes::AnchorScene::new(gfx, &scene).map(Probe)).map(drop)
        }
        None => lucerna::run_headless(&settings, |gfx| triangle::Triangle::new(gfx).map(Probe)).map(drop),
    }
}

fn main() -> ExitCode {
    let result = if std::env::args().nth(1).as_deref() == Some(PROBE) { probe(std::env::args().nth(2)) } else { run() };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bench: error: {e}");
            ExitCode::FAILURE
        }
    }
}
