//! The examples as users run them: arguments, output files, exit codes and the validation line.

use std::path::PathBuf;
use std::process::{Command, Output};

fn example(name: &str) -> PathBuf {
    // tests run from target/<profile>/deps/; cargo builds examples into target/<profile>/examples/.
    let exe = std::env::current_exe().unwrap_or_default();
    let profile_dir = exe.parent().and_then(|p| p.parent()).map(PathBuf::from).unwrap_or_default();
    profile_dir.join("examples").join(name)
}

fn run(name: &str, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(example(name));
    cmd.args(args).env("LUCERNA_VALIDATION", "1").env_remove("LUCERNA_HEADLESS");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().unwrap_or_else(|e| panic!("cannot run example {name} ({}): {e}", example(name).display()))
}

/// The summary line a clean run ends with on the backend this test run uses.
fn clean_summary() -> &'static str {
    match lucerna::testing::active_backend() {
        lucerna::backend::select::BackendKind::Vulkan => "lucerna: validation: 0 errors, 0 warnings",
        lucerna::backend::select::BackendKind::Gl => "lucerna: gl debug: 0 errors, 0 warnings",
    }
}

fn last_stderr_line(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or_default().to_string()
}

#[test]
fn triangle_headless_writes_a_png_and_ends_with_the_validation_line() {
    let dir = std::env::temp_dir().join(format!("lucerna-cli-{}", std::process::id()));
    let out_path = dir.join("t.png");
    let out = run("triangle", &["--headless", "--out", out_path.to_str().unwrap_or_default(), "--size", "64x48", "--frames", "2"], &[]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(last_stderr_line(&out), clean_summary());
    let image = lucerna::testing::load_png(&out_path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(image.dimensions(), (64, 48));
    assert!(image.pixels().all(|p| p.0[3] == 255), "PNGs are written opaque");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_cube_example_renders_its_reference() {
    let dir = std::env::temp_dir().join(format!("lucerna-cli-cube-{}", std::process::id()));
    let out_path = dir.join("cube.png");
    let out = run("cube", &["--headless", "--out", out_path.to_str().unwrap_or_default(), "--size", "160x120", "--frames", "30"], &[]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(last_stderr_line(&out), clean_summary());
    let image = lucerna::testing::load_png(&out_path).unwrap_or_else(|e| panic!("{e}"));
    lucerna::testing::assert_reference("cube", &image, lucerna::testing::Tolerance::default());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_arguments_exit_1_with_a_message_not_a_panic() {
    for args in [&["--size", "huge"][..], &["--frames", "-3"], &["--what"], &["--out"]] {
        let out = run("triangle", args, &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("error:") && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn an_unknown_device_name_lists_the_devices_found() {
    // Vulkan device selection: forced to Vulkan whichever backend the rest of the run uses.
    let env = [("LUCERNA_DEVICE", "no-such-gpu"), ("LUCERNA_BACKEND", "vulkan")];
    let out = run("triangle", &["--headless", "--size", "8x8", "--out", "/dev/null"], &env);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no-such-gpu") && stderr.contains("devices found: ["), "{stderr}");
    assert_eq!(last_stderr_line(&out), "lucerna: validation: 0 errors, 0 warnings", "error exits end with the line too");
}

#[test]
fn an_unwritable_output_path_is_an_error_naming_it() {
    let out = run("triangle", &["--headless", "--size", "8x8", "--out", "/proc/lucerna/nope.png"], &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("/proc/lucerna"), "{stderr}");
}

#[test]
fn triangle_raw_writes_the_same_picture() {
    let dir = std::env::temp_dir().join(format!("lucerna-cli-raw-{}", std::process::id()));
    let (a, b) = (dir.join("engine.png"), dir.join("raw.png"));
    let engine = run("triangle", &["--headless", "--size", "96x64", "--out", a.to_str().unwrap_or_default()], &[]);
    let raw = run("triangle_raw", &["--size", "96x64", "--out", b.to_str().unwrap_or_default()], &[]);
    assert_eq!((engine.status.code(), raw.status.code()), (Some(0), Some(0)));
    let (a, b) = (lucerna::testing::load_png(&a), lucerna::testing::load_png(&b));
    assert!(matches!((&a, &b), (Ok(x), Ok(y)) if x == y), "the two paths differ");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_missing_validation_layer_is_an_error_when_forced_and_a_warning_otherwise() {
    // The loader (1.3.234+) hides every layer with this filter, as if none were installed.
    // A Vulkan matter: forced to Vulkan whichever backend the rest of the run uses.
    let hide = ("VK_LOADER_LAYERS_DISABLE", "~all~");
    let vulkan = ("LUCERNA_BACKEND", "vulkan");
    let forced = run("triangle", &["--headless", "--size", "8x8", "--out", "/dev/null"], &[hide, vulkan]);
    let stderr = String::from_utf8_lossy(&forced.stderr);
    assert_eq!(forced.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("VK_LAYER_KHRONOS_validation") && stderr.contains("not installed"), "{stderr}");
    if cfg!(debug_assertions) {
        let auto = run("triangle", &["--headless", "--size", "8x8", "--out", "/dev/null"], &[hide, vulkan, ("LUCERNA_VALIDATION", "")]);
        let stderr = String::from_utf8_lossy(&auto.stderr);
        assert_eq!(auto.status.code(), Some(0), "{stderr}");
        assert!(stderr.contains("warn") && stderr.contains("running without it"), "{stderr}");
    }
}

#[test]
fn validation_off_prints_no_summary_and_lucerna_headless_needs_no_flag() {
    let dir = std::env::temp_dir().join(format!("lucerna-cli-env-{}", std::process::id()));
    let out_path = dir.join("env.png");
    let out = run(
        "triangle",
        &["--size", "16x16", "--out", out_path.to_str().unwrap_or_default()],
        &[("LUCERNA_VALIDATION", "0"), ("LUCERNA_HEADLESS", "1"), ("DISPLAY", "")],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("lucerna: validation:") && !stderr.contains("lucerna: gl debug:"), "{stderr}");
    assert!(out_path.exists(), "LUCERNA_HEADLESS=1 must render headless");
    let _ = std::fs::remove_dir_all(dir);
}

/// Windowed runs of every example under X11 (Xvfb in `make test`), closed by `--frames`, back to
/// back: each window is the X server's only client, so this is where a server that resets
/// between clients refuses one (`scripts/with-display.sh` starts Xvfb with `-noreset`).
/// `LUCERNA_WINDOWED_ROUNDS=N` repeats the whole set N times in a row (`make windowed` runs 20).
#[test]
fn examples_run_windowed_and_close_after_their_frames() {
    if std::env::var_os("DISPLAY").is_none() {
        assert!(std::env::var("LUCERNA_REQUIRE_DISPLAY").as_deref() != Ok("1"), "DISPLAY is unset but LUCERNA_REQUIRE_DISPLAY=1");
        eprintln!("skipped: no DISPLAY (make test runs this under Xvfb)");
        return;
    }
    let rounds: u32 = match std::env::var("LUCERNA_WINDOWED_ROUNDS") {
        Ok(v) => v.parse().unwrap_or_else(|_| panic!("LUCERNA_WINDOWED_ROUNDS={v:?}: not a whole number")),
        Err(_) => 1,
    };
    let data = |rel: &str| format!("{}/tests/data/obj/{rel}", env!("CARGO_MANIFEST_DIR"));
    let spot = data("spot/spot_triangulated.obj");
    let texture = data("spot/spot_texture.png");
    // (The showcase needs the ui and physics features: `make showcase` runs it in a window.)
    let runs: [(&str, Vec<&str>); 8] = [
        ("cube", vec!["--frames", "5"]),
        ("triangle", vec!["--frames", "5"]),
        ("text", vec!["--frames", "5"]),
        ("terrain", vec!["--frames", "5"]),
        ("voxels", vec!["--frames", "5"]),
        ("caves", vec!["--frames", "5"]),
        ("meshes", vec!["--frames", "5"]),
        ("viewer", vec![&spot, "--texture", &texture, "--frames", "5"]),
    ];
    for round in 1..=rounds {
        for (name, args) in &runs {
            let out = run(name, args, &[]);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(0), "{name} windowed, round {round} of {rounds}: {stderr}");
            assert_eq!(last_stderr_line(&out), clean_summary(), "{name} windowed, round {round} of {rounds}");
        }
    }
    if rounds > 1 {
        println!("windowed: {} example runs in {rounds} rounds, all passed", rounds as usize * runs.len());
    }
}

/// Without a Vulkan driver the engine falls back to GL (when compiled in), says so, and renders;
/// with neither it fails with one error naming each backend tried.
#[test]
fn without_vulkan_the_gl_backend_takes_over_and_without_either_the_error_lists_both() {
    let no_vulkan = ("VK_ICD_FILENAMES", "/nonexistent/icd.json");
    let dir = std::env::temp_dir().join(format!("lucerna-cli-fallback-{}", std::process::id()));
    let png = dir.join("fallback.png");
    let mut cmd = Command::new(example("triangle"));
    cmd.args(["--headless", "--size", "32x24", "--out", png.to_str().unwrap_or_default()]);
    cmd.env("LUCERNA_VALIDATION", "1").env("LUCERNA_LOG", "warn").env_remove("LUCERNA_BACKEND").env(no_vulkan.0, no_vulkan.1);
    let out = cmd.output().unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    if cfg!(feature = "opengl") {
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        assert!(stderr.contains("backend: gl (after vulkan:"), "the fallback is logged: {stderr}");
        assert_eq!(last_stderr_line(&out), "lucerna: gl debug: 0 errors, 0 warnings");
        assert!(png.exists());
    } else {
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("no graphics backend could start: vulkan: ") && stderr.contains("gl: the GL backend is not compiled in"),
            "{stderr}"
        );
    }
    // Neither: no Vulkan driver and no EGL vendor library for glvnd to load.
    cmd.env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl.json");
    let out = cmd.output().unwrap_or_else(|e| panic!("{e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no graphics backend could start: vulkan: ") && stderr.contains("; gl: "), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_input_script_walks_the_terrain_camera_and_a_bad_one_names_its_line() {
    let dir = std::env::temp_dir().join(format!("lucerna-cli-input-{}", std::process::id()));
    let (walked, still) = (dir.join("w.png"), dir.join("s.png"));
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/input/walk.txt");
    let common = ["--headless", "--frames", "120", "--size", "96x64"];
    let a = run("terrain", &[&common[..], &["--input", script, "--out", walked.to_str().unwrap_or_default()]].concat(), &[]);
    let b = run("terrain", &[&common[..], &["--out", still.to_str().unwrap_or_default()]].concat(), &[]);
    assert_eq!((a.status.code(), b.status.code()), (Some(0), Some(0)), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(last_stderr_line(&a), clean_summary());
    let (a, b) = (lucerna::testing::load_png(&walked), lucerna::testing::load_png(&still));
    assert!(matches!((&a, &b), (Ok(x), Ok(y)) if x != y), "the script moved nothing");
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "frame 1 press W\nframe 2 hop\n").unwrap_or_default();
    let out = run("terrain", &["--headless", "--size", "8x8", "--input", bad.to_str().unwrap_or_default()], &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("bad.txt:2") && stderr.contains("hop"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_viewer_refuses_a_reference_out_of_the_folder_unless_told_to_trust_it() {
    // A copy of the triangle sample whose buffer lies in a sibling folder.
    let dir = std::env::temp_dir().join(format!("lucerna-cli-references-{}", std::process::id()));
    let (model, shared) = (dir.join("model"), dir.join("shared"));
    std::fs::create_dir_all(&model).unwrap();
    std::fs::create_dir_all(&shared).unwrap();
    let sample = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf/Triangle.gltf");
    let text = std::fs::read_to_string(&sample).unwrap();
    let uri = text.split("\"uri\"").nth(1).and_then(|rest| rest.split('"').nth(1)).unwrap_or_default().to_string();
    assert!(uri.starts_with("data:"), "the sample embeds its buffer");
    let bytes = base64_payload(&uri);
    std::fs::write(shared.join("tri.bin"), bytes).unwrap();
    let path = model.join("m.gltf");
    std::fs::write(&path, text.replace(&uri, "../shared/tri.bin")).unwrap();
    let out_png = dir.join("out.png");
    let (path_arg, out_arg) = (path.to_str().unwrap_or_default(), out_png.to_str().unwrap_or_default());
    let args = vec![path_arg, "--headless", "--size", "64x48", "--out", out_arg];
    let refused = run("viewer", &args, &[]);
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("buffers[0].uri: `../shared/tri.bin` leads outside the model's folder"), "{stderr}");
    assert!(!out_png.exists(), "no picture for a refused model");
    for trust in ["anywhere", shared.to_str().unwrap_or_default()] {
        let trusted = run("viewer", &[args.as_slice(), &["--references", trust]].concat(), &[]);
        assert_eq!(trusted.status.code(), Some(0), "--references {trust}: {}", String::from_utf8_lossy(&trusted.stderr));
        assert!(out_png.exists());
        let _ = std::fs::remove_file(&out_png);
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The bytes of a base64 `data:` URI.
fn base64_payload(uri: &str) -> Vec<u8> {
    use base64::Engine;
    base64::engine::general_purpose::STANDARD.decode(uri.split(',').nth(1).unwrap_or_default()).unwrap()
}
