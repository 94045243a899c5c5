//! Phong correctness: a flat quad lit by one light of each kind, rendered on lavapipe, against
//! the Phong equation evaluated on the CPU for the same pixels.
//!
//! Tolerance: ±3 of 255 per channel after sRGB encoding (interpolated positions and normals,
//! and the GPU's own sRGB rounding, differ slightly from the CPU's).

use std::sync::{Arc, Mutex};

use lucerna::glam::{Mat4, Vec2, Vec3};
use lucerna::prelude::*;
use lucerna::render::light::linear_rgb;
use lucerna::render::{Attenuation, Light, Material, MaterialDesc, Mesh, MeshData};
use lucerna::testing::render_scene;

const SIZE: u32 = 64;
const EYE: Vec3 = Vec3::new(0.0, 0.0, 5.0);
const KD: Vec3 = Vec3::splat(0.8);
const KS: Vec3 = Vec3::splat(0.5);
const SHININESS: f32 = 16.0;
const AMBIENT: Vec3 = Vec3::splat(0.1);

struct Quad {
    mesh: Mesh,
    material: Material,
    lights: Vec<Light>,
}

impl Quad {
    fn new(gfx: &mut Gfx, light: Light) -> lucerna::Result<Self> {
        Quad::with_lights(gfx, vec![light])
    }

    fn with_lights(gfx: &mut Gfx, lights: Vec<Light>) -> lucerna::Result<Self> {
        let data = MeshData {
            positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
            normals: Some(vec![Vec3::Z; 4]),
            uvs: Some(vec![Vec2::ZERO; 4]),
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        };
        let mesh = gfx.create_mesh("quad", &data)?;
        let material = gfx.create_material(
            "quad.material",
            &MaterialDesc { diffuse: KD.extend(1.0), specular: KS, shininess: SHININESS, ..Default::default() },
        )?;
        Ok(Quad { mesh, material, lights })
    }
}

impl Quad {
    /// The frame's draws (also what `Gfx::warm_up` is given).
    fn record(&self, pass: &mut Pass<'_>) {
        let projection = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0);
        pass.set_camera(projection * Mat4::look_at_rh(EYE, Vec3::ZERO, Vec3::Y), EYE);
        pass.set_ambient(AMBIENT);
        for light in &self.lights {
            pass.add_light(*light);
        }
        pass.draw_mesh(&self.mesh, &self.material, Mat4::IDENTITY);
    }
}

impl App for Quad {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.record(frame);
        Ok(())
    }
}

/// The shader's Phong, on the CPU (linear colour): ambient plus every light.
fn phong(lights: &[Light], p: Vec3) -> Vec3 {
    linear_rgb(AMBIENT) * linear_rgb(KD) + lights.iter().map(|l| phong_light(l, p)).sum::<Vec3>()
}

/// One light's diffuse and specular term.
fn phong_light(light: &Light, p: Vec3) -> Vec3 {
    let (kd, ks) = (linear_rgb(KD), linear_rgb(KS));
    let n = Vec3::Z;
    let v = (EYE - p).normalize();
    let (l, fall, color) = match *light {
        Light::Directional { direction, color, intensity } => (-direction.normalize(), 1.0, linear_rgb(color) * intensity),
        Light::Point { position, color, intensity, attenuation: a } => {
            let d = (position - p).length();
            ((position - p) / d, falloff(a, d), linear_rgb(color) * intensity)
        }
        Light::Spot { position, direction, inner, outer, color, intensity, attenuation: a } => {
            let d = (position - p).length();
            let l = (position - p) / d;
            let c = (-l).dot(direction.normalize());
            let cone = ((c - outer.cos()) / (inner.cos() - outer.cos())).clamp(0.0, 1.0);
            (l, cone * falloff(a, d), linear_rgb(color) * intensity)
        }
    };
    let lambert = n.dot(l).max(0.0);
    let r = -l - 2.0 * (-l).dot(n) * n;
    let spec = if lambert > 0.0 { r.dot(v).max(0.0).powf(SHININESS) } else { 0.0 };
    (kd * lambert + ks * spec) * color * fall
}

/// The falloff, written out here (not `Attenuation::at`) so the test is independent of it.
fn falloff(a: Attenuation, d: f32) -> f32 {
    match a {
        Attenuation::Inverse { constant, linear, quadratic } => 1.0 / (constant + linear * d + quadratic * d * d),
        Attenuation::Range(r) => (1.0 - d / r).clamp(0.0, 1.0).powi(2),
    }
}

fn encode(linear: f32) -> f32 {
    let c = linear.clamp(0.0, 1.0);
    255.0 * if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

fn check(name: &str, light: Light) {
    check_lights(name, vec![light]);
}

fn check_lights(name: &str, lights: Vec<Light>) {
    let settings = Settings { width: SIZE, height: SIZE, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| Quad::with_lights(gfx, lights.clone())).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "{name}: validation");
    let mut worst = 0.0f32;
    let mut lit_pixels = 0;
    for py in (2..SIZE).step_by(5) {
        for px in (2..SIZE).step_by(5) {
            // Pixel centre → world on the quad (ortho camera covers -1..1, +Y up, rows top-first).
            let p = Vec3::new(-1.0 + (px as f32 + 0.5) * 2.0 / SIZE as f32, 1.0 - (py as f32 + 0.5) * 2.0 / SIZE as f32, 0.0);
            let expected = phong(&lights, p);
            let got = report.image.get_pixel(px, py).0;
            for c in 0..3 {
                let diff = (encode(expected[c]) - f32::from(got[c])).abs();
                worst = worst.max(diff);
                assert!(diff <= 3.0, "{name}: pixel ({px},{py}) channel {c}: GPU {} vs CPU {:.1}", got[c], encode(expected[c]));
            }
            if expected.x > linear_rgb(AMBIENT).x * linear_rgb(KD).x * 1.5 {
                lit_pixels += 1;
            }
        }
    }
    assert!(lit_pixels > 10, "{name}: the light must actually reach the quad ({lit_pixels} lit samples)");
    println!("{name}: worst difference {worst:.2}/255 over {} samples", ((SIZE - 2) / 5 + 1).pow(2));
}

#[test]
fn point_light_matches_the_cpu_phong() {
    check(
        "point",
        Light::Point { position: Vec3::new(0.3, -0.2, 1.0), color: Vec3::ONE, intensity: 1.0, attenuation: Attenuation::default() },
    );
}

#[test]
fn spot_light_matches_the_cpu_phong() {
    check(
        "spot",
        Light::Spot {
            position: Vec3::new(0.0, 0.0, 2.0),
            direction: Vec3::new(0.15, 0.05, -1.0),
            inner: 12f32.to_radians(),
            outer: 22f32.to_radians(),
            color: Vec3::new(1.0, 0.9, 0.7),
            intensity: 1.5,
            attenuation: Attenuation::default(),
        },
    );
}

#[test]
fn directional_light_matches_the_cpu_phong() {
    check("directional", Light::Directional { direction: Vec3::new(-0.3, -0.5, -1.0), color: Vec3::new(0.9, 0.95, 1.0), intensity: 0.8 });
}

#[test]
fn many_lights_in_one_frame() {
    // 100 dim point lights (no fixed cap): the quad gets brighter than with one.
    struct Many(Quad);
    impl App for Many {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            self.0.render(frame)?;
            for i in 0..99 {
                let a = i as f32 * 0.3;
                frame.add_light(Light::Point {
                    position: Vec3::new(a.cos(), a.sin(), 1.5),
                    color: Vec3::ONE,
                    intensity: 0.02,
                    attenuation: Attenuation::default(),
                });
            }
            Ok(())
        }
    }
    let one = Light::Point { position: Vec3::new(0.0, 0.0, 1.5), color: Vec3::ONE, intensity: 0.02, attenuation: Attenuation::default() };
    let settings = Settings { width: 16, height: 16, ..Default::default() };
    let single = render_scene(&settings, |gfx| Quad::new(gfx, one)).map(|r| r.image.get_pixel(8, 8).0[0]).unwrap_or_else(|e| panic!("{e}"));
    let report = render_scene(&settings, |gfx| Quad::new(gfx, one).map(Many)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors, 0);
    assert!(report.image.get_pixel(8, 8).0[0] > single + 40, "100 lights must add up: {} vs {single}", report.image.get_pixel(8, 8).0[0]);
}

/// A ring of dim lights of every kind, `n` in all, added in mixed order.
fn ring(n: usize) -> Vec<Light> {
    (0..n)
        .map(|i| {
            let a = i as f32 * 2.4;
            let position = Vec3::new(0.8 * a.cos(), 0.8 * a.sin(), 1.2);
            let intensity = 1.5 / n as f32;
            match i % 3 {
                0 => Light::point(position).with_intensity(intensity),
                1 => Light::spot(position, Vec3::new(-0.2 * a.cos(), -0.2 * a.sin(), -1.0)).with_cone(0.5, 0.9).with_intensity(intensity),
                _ => Light::directional(Vec3::new(0.3 * a.sin(), 0.3 * a.cos(), -1.0)).with_intensity(intensity * 0.5),
            }
        })
        .collect()
}

#[test]
fn mixed_kinds_in_any_order_match_the_cpu_phong() {
    // Grouped by kind for the shader (one loop each, counts fixed in the pipeline).
    check_lights("mixed", ring(6));
}

#[test]
fn more_lights_of_a_kind_than_a_pipeline_fixes_are_counted_at_run_time() {
    // 40 lights: 13–14 of each kind, within the uniform block but past MAX_FIXED_LIGHTS for none…
    check_lights("forty", ring(40));
    // …and 60, past it for every kind (their counts are read from the frame uniforms).
    check_lights("sixty", ring(60));
}

#[test]
fn more_lights_than_the_uniform_block_holds_come_from_the_storage_buffer() {
    check_lights("three hundred", ring(300));
}

#[test]
fn range_falloff_matches_the_cpu_phong_and_ends_at_its_range() {
    // The anchor scenes' falloff: (1 − d/r)², zero past r (the quad's far corners are out of reach).
    check_lights(
        "range",
        vec![
            Light::point(Vec3::new(-0.4, 0.3, 0.6)).with_attenuation(Attenuation::range(1.6)).with_intensity(1.2),
            Light::spot(Vec3::new(0.5, -0.2, 0.8), Vec3::new(-0.2, 0.1, -1.0))
                .with_cone(0.4, 0.8)
                .with_attenuation(Attenuation::range(2.0)),
        ],
    );
}

/// The quad, optionally warmed up in init; `counts` gets the scene pipelines that existed at
/// the start of each frame's `render`.
struct Counted {
    quad: Quad,
    counts: Arc<Mutex<Vec<usize>>>,
}

impl App for Counted {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.counts.lock().expect("counts").push(frame.gfx().scene_pipeline_count());
        self.quad.record(frame);
        Ok(())
    }
}

#[test]
fn warm_up_builds_before_the_first_frame_every_pipeline_it_needs() {
    let settings = Settings { width: SIZE, height: SIZE, frames: 3, ..Default::default() };
    let lights = vec![Light::directional(Vec3::new(-1.0, -1.0, -2.0)), Light::point(Vec3::new(0.5, 0.5, 1.0))];
    let run = |warm: bool| {
        let counts = Arc::new(Mutex::new(Vec::new()));
        let mut warmed = Vec::new();
        let report = render_scene(&settings, |gfx| {
            let quad = Quad::with_lights(gfx, lights.clone())?;
            if warm {
                warmed.push(gfx.warm_up(|pass| quad.record(pass))?);
                // The same draws again need nothing new; another light layout needs its own variant.
                warmed.push(gfx.warm_up(|pass| quad.record(pass))?);
                let spot = Light::spot(Vec3::new(0.0, 0.0, 2.0), Vec3::NEG_Z);
                warmed.push(gfx.warm_up(|pass| {
                    pass.add_light(spot);
                    quad.record(pass);
                })?);
            }
            Ok(Counted { quad, counts: counts.clone() })
        })
        .unwrap_or_else(|e| panic!("warm up: {e}"));
        assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation: {}", report.validation);
        let counts = counts.lock().expect("counts").clone();
        (report.image, warmed, counts)
    };
    let (cold_image, _, cold) = run(false);
    assert_eq!(cold, [0, 1, 1], "without a warm-up, the first frame builds the quad's one pipeline");
    let (warm_image, warmed, counts) = run(true);
    assert_eq!(warmed, [1, 0, 1], "one pipeline for the scene, none for its repeat, one for another light layout");
    assert_eq!(counts, [2, 2, 2], "the frames build nothing the warm-up did not");
    assert!(warm_image == cold_image, "a warm-up changes no pixel");
}
