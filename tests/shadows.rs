//! Shadows from each light type, checked against geometry computed on the CPU: a cube hovers
//! over a ground plane; for ground points whose ray to the light passes through the cube (and
//! whose neighbours' rays do too), the shadowed picture must have lost the light's whole
//! contribution there (it equals the picture with the light off), and for points whose rays
//! and neighbours' rays all miss it, nothing (it equals the picture without shadows). Also: no
//! acne on a plane lit at a grazing angle, cascades that hold still while the camera creeps, and
//! a reference picture per light type and of the `shadows` example (the same on Vulkan and GL).

#[allow(dead_code)]
#[path = "../examples/shadows.rs"]
mod shadows_example;

use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};
use lucerna::image::RgbaImage;
use lucerna::prelude::*;
use lucerna::procedural::shapes::plane;
use lucerna::render::shadow::{CameraFrustum, light_views};
use lucerna::render::{AlphaMode, Attenuation, DebugView, ShadowFilter, ShadowSettings, TextureOptions, Wrap};
use lucerna::testing::{Tolerance, assert_scene, render_scene};

const SIZE: (u32, u32) = (160, 120);
/// The cube: centre and half size (it hovers, its underside at y = 0.8).
const CUBE: (Vec3, f32) = (Vec3::new(0.0, 1.3, 0.0), 0.5);
/// Per channel, of 255.
const TOLERANCE: i32 = 3;

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 7.0, 8.0), Vec3::new(0.0, 0.0, 0.5))
}

#[derive(Clone, Copy, PartialEq)]
enum Lit {
    /// Only the ambient light.
    Off,
    /// The light, casting no shadow.
    Unshadowed,
    /// The light with its shadow.
    Shadowed,
    /// The light with its shadow, after a black sun with 2048² cascades: the light's views then
    /// use a corner of larger layers (the resolutions of one frame differ).
    ShadowedInLargerLayers,
    /// The light with its shadow, in the shadow-cascade debug view.
    CascadeView,
    /// The light with its shadow, its maps shown small along the bottom.
    MapsView,
    /// The light with its shadow filtered so (and, with `coarse`, maps of 64² texels, a few
    /// pixels each, so that the filter's edge shows).
    Filtered(ShadowFilter, bool),
    /// The light with one shadow map over a world box (ShadowSettings::region).
    Region(Bounds),
}

struct Scene {
    ground: Mesh,
    cube: Mesh,
    material: Material,
    light: Light,
    lit: Lit,
    camera: Camera,
    /// Where the cube is (CUBE's centre unless a test moves it).
    cube_at: Vec3,
}

impl App for Scene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.15));
        match self.lit {
            Lit::Off => {}
            Lit::Unshadowed => frame.add_light(self.light),
            Lit::Shadowed => frame.add_shadowed_light(self.light, ShadowSettings::default()),
            Lit::CascadeView => {
                frame.set_debug_view(DebugView::ShadowCascades);
                frame.add_shadowed_light(self.light, ShadowSettings::default());
            }
            Lit::MapsView => {
                frame.set_debug_view(DebugView::ShadowMaps);
                frame.add_shadowed_light(self.light, ShadowSettings::default());
            }
            Lit::Filtered(filter, coarse) => {
                let settings = ShadowSettings { filter, ..ShadowSettings::default() };
                frame.add_shadowed_light(self.light, if coarse { settings.with_resolution(64) } else { settings });
            }
            Lit::Region(region) => {
                frame.add_shadowed_light(self.light, ShadowSettings { region: Some(region), ..ShadowSettings::default() })
            }
            Lit::ShadowedInLargerLayers => {
                let black_sun = Light::directional(Vec3::NEG_Y).with_intensity(0.0);
                frame.add_shadowed_light(black_sun, ShadowSettings::default().with_resolution(2048));
                frame.add_shadowed_light(self.light, ShadowSettings::default());
            }
        }
        frame.draw_mesh(&self.ground, &self.material, Mat4::IDENTITY);
        frame.draw_mesh(&self.cube, &self.material, Mat4::from_translation(self.cube_at));
        Ok(())
    }
}

/// A scene whose cube moves to `to` at frame `at` (1-based), standing still before and after.
struct Moving {
    scene: Scene,
    frame: u32,
    at: u32,
    to: Vec3,
}

impl App for Moving {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.frame += 1;
        if self.frame >= self.at {
            self.scene.cube_at = self.to;
        }
        self.scene.render(frame)
    }
}

fn lights() -> [(&'static str, Light); 3] {
    [
        ("directional", Light::directional(Vec3::new(-0.5, -1.0, -0.3)).with_intensity(0.8)),
        ("spot", Light::spot(Vec3::new(0.6, 4.5, 0.4), Vec3::new(-0.12, -1.0, -0.08)).with_cone(0.45, 0.6)),
        ("point", Light::point(Vec3::new(-0.7, 3.2, 0.6)).with_attenuation(Attenuation::range(12.0)).with_intensity(1.5)),
    ]
}

fn settings() -> Settings {
    Settings { width: SIZE.0, height: SIZE.1, clear_color: [0.0, 0.0, 0.0, 1.0], ..Default::default() }
}

fn init(light: Light, lit: Lit, camera: Camera) -> impl FnOnce(&mut Gfx) -> lucerna::Result<Scene> {
    move |gfx| {
        // Matte: the lit ground is one flat colour (no highlight), so any acne shows.
        let desc = MaterialDesc { diffuse: Vec4::new(0.8, 0.8, 0.8, 1.0), specular: Vec3::ZERO, ..Default::default() };
        Ok(Scene {
            ground: gfx.create_mesh("ground", &plane(2, 2, Vec2::splat(16.0)))?,
            cube: gfx.create_mesh("cube", &MeshData::cube(2.0 * CUBE.1))?,
            material: gfx.create_material("matte", &desc)?,
            light,
            lit,
            camera,
            cube_at: CUBE.0,
        })
    }
}

fn render(light: Light, lit: Lit, camera: Camera) -> RgbaImage {
    let report = render_scene(&settings(), init(light, lit, camera)).expect("the scene renders");
    assert_eq!(report.validation.errors + report.validation.warnings, 0, "validation messages");
    report.image
}

/// Whether the segment from `from` to `to` passes through the cube (slab test).
fn hits_cube(from: Vec3, to: Vec3) -> bool {
    let (center, half) = CUBE;
    let (lo, hi) = (center - Vec3::splat(half), center + Vec3::splat(half));
    let d = to - from;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for axis in 0..3 {
        if d[axis].abs() < 1e-9 {
            if from[axis] < lo[axis] || from[axis] > hi[axis] {
                return false;
            }
            continue;
        }
        let (a, b) = ((lo[axis] - from[axis]) / d[axis], (hi[axis] - from[axis]) / d[axis]);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    t0 <= t1
}

/// Where `light` comes from, seen from ground point `g`: its position, or far up its direction.
fn light_source(light: &Light, g: Vec3) -> Vec3 {
    match *light {
        Light::Directional { direction, .. } => g - direction.normalize() * 100.0,
        Light::Point { position, .. } | Light::Spot { position, .. } => position,
    }
}

/// A pixel's column and row (rows from the top).
type Pixel = (u32, u32);

/// The pixel ground point `g` lands on.
fn pixel(camera: &Camera, g: Vec3) -> Option<(u32, u32)> {
    let ndc = camera.view_projection(SIZE.0 as f32 / SIZE.1 as f32).project_point3(g);
    let (x, y) = ((ndc.x + 1.0) * 0.5 * SIZE.0 as f32, (1.0 - ndc.y) * 0.5 * SIZE.1 as f32);
    (x >= 1.0 && y >= 1.0 && x < SIZE.0 as f32 - 1.0 && y < SIZE.1 as f32 - 1.0).then_some((x as u32, y as u32))
}

/// Ground points on a grid, split into those surely in the cube's shadow and those surely out
/// of it (every point within `margin` agrees), seen by the camera past the cube.
fn regions(light: &Light, camera: &Camera, margin: f32) -> (Vec<Pixel>, Vec<Pixel>) {
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    let ring: Vec<Vec3> =
        (0..8).map(|i| i as f32 * std::f32::consts::TAU / 8.0).map(|a| Vec3::new(a.cos(), 0.0, a.sin()) * margin).collect();
    for i in -30..=30 {
        for j in -30..=30 {
            let g = Vec3::new(i as f32 * 0.2, 0.0, j as f32 * 0.2);
            let Some(p) = pixel(camera, g) else { continue };
            if hits_cube(camera.position, g) || ring.iter().any(|o| hits_cube(camera.position, g + *o)) {
                continue;
            }
            let shadowed = |q: Vec3| hits_cube(q, light_source(light, q));
            let here = shadowed(g);
            if ring.iter().all(|o| shadowed(g + *o) == here) {
                if here { inside.push(p) } else { outside.push(p) }
            }
        }
    }
    (inside, outside)
}

fn rgb(image: &RgbaImage, (x, y): (u32, u32)) -> [i32; 3] {
    let p = image.get_pixel(x, y).0;
    [p[0] as i32, p[1] as i32, p[2] as i32]
}

#[test]
fn each_light_type_darkens_exactly_its_shadow_on_the_ground() {
    let camera = camera();
    for (name, light) in lights() {
        let (inside, outside) = regions(&light, &camera, 0.25);
        assert!(inside.len() >= 8 && outside.len() >= 40, "{name}: {} points inside, {} outside", inside.len(), outside.len());
        let off = render(light, Lit::Off, camera);
        let unshadowed = render(light, Lit::Unshadowed, camera);
        for (lit, shadowed) in [
            (Lit::Shadowed, render(light, Lit::Shadowed, camera)),
            (Lit::ShadowedInLargerLayers, render(light, Lit::ShadowedInLargerLayers, camera)),
            (Lit::Filtered(ShadowFilter::Tent, false), render(light, Lit::Filtered(ShadowFilter::Tent, false), camera)),
        ] {
            let name = match lit {
                Lit::Shadowed => name.to_string(),
                Lit::ShadowedInLargerLayers => format!("{name} (in larger layers)"),
                _ => format!("{name} (tent filter)"),
            };
            for &p in &inside {
                let (o, u, s) = (rgb(&off, p), rgb(&unshadowed, p), rgb(&shadowed, p));
                for c in 0..3 {
                    let contribution = u[c] - o[c];
                    assert!(contribution > 10, "{name}: the light adds little at {p:?} ({o:?} → {u:?}): a weak test");
                    assert!(u[c] - s[c] >= contribution - TOLERANCE, "{name}: {p:?} in shadow is {s:?}, lit {u:?}, unlit {o:?}");
                }
            }
            for &p in &outside {
                let (u, s) = (rgb(&unshadowed, p), rgb(&shadowed, p));
                assert!((0..3).all(|c| (u[c] - s[c]).abs() <= TOLERANCE), "{name}: {p:?} out of shadow is {s:?}, unshadowed {u:?}");
            }
        }
    }
}

/// Pixels of `shadowed` in a penumbra: darker than `unshadowed` but by less than the light's
/// contribution (`unshadowed − off`), both by a margin.
fn penumbra(off: &RgbaImage, unshadowed: &RgbaImage, shadowed: &RgbaImage) -> usize {
    let pixels = off.enumerate_pixels().map(|(x, y, _)| (x, y));
    pixels
        .filter(|&p| {
            let (o, u, s) = (rgb(off, p)[1], rgb(unshadowed, p)[1], rgb(shadowed, p)[1]);
            u - o > 20 && s < u - TOLERANCE && s > o + TOLERANCE
        })
        .count()
}

#[test]
fn a_region_map_shadows_what_it_covers_and_lights_everything_beyond_it() {
    let camera = camera();
    let (_, sun) = lights()[0];
    let (inside, outside) = regions(&sun, &camera, 0.25);
    let off = render(sun, Lit::Off, camera);
    let unshadowed = render(sun, Lit::Unshadowed, camera);
    // Over the cube and its shadow: the same shadow as the cascades'.
    let covering = render(sun, Lit::Region(Bounds { min: Vec3::new(-4.0, -0.5, -4.0), max: Vec3::new(4.0, 2.0, 4.0) }), camera);
    for &p in &inside {
        let (o, u, s) = (rgb(&off, p), rgb(&unshadowed, p), rgb(&covering, p));
        assert!((0..3).all(|c| u[c] - s[c] >= u[c] - o[c] - TOLERANCE), "{p:?} in shadow is {s:?}, lit {u:?}, unlit {o:?}");
    }
    // Beyond the box (here a corner of the ground, away from the cube), everything is lit: the
    // cube casts nothing, and ground outside the map is not shaded by its edge texels.
    let elsewhere = render(sun, Lit::Region(Bounds { min: Vec3::new(5.0, -0.5, 5.0), max: Vec3::new(8.0, 0.5, 8.0) }), camera);
    for (name, image) in [("covering", &covering), ("elsewhere", &elsewhere)] {
        let points = if name == "covering" { outside.clone() } else { [inside.clone(), outside.clone()].concat() };
        for p in points {
            let (u, s) = (rgb(&unshadowed, p), rgb(image, p));
            assert!((0..3).all(|c| (u[c] - s[c]).abs() <= TOLERANCE), "{name}: {p:?} is {s:?}, unshadowed {u:?}");
        }
    }
}

/// The scene lit by a scene graph's light node instead (`SceneGraph::add_lights`).
struct GraphLit {
    scene: Scene,
    graph: SceneGraph,
}

impl App for GraphLit {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.graph.update();
        self.graph.add_lights(frame);
        self.scene.render(frame)
    }
}

#[test]
fn a_graph_light_casts_shadows_when_its_node_says_so() {
    // The inspector's "casts shadows" box is Node::casts_shadows: on, the graph's light
    // draws exactly the shadowed picture; off, exactly the unshadowed one.
    let camera = camera();
    for (name, light) in lights() {
        let graph_lit = |casts: bool| {
            let report = render_scene(&settings(), |gfx| {
                let scene = init(light, Lit::Off, camera)(gfx)?;
                let mut graph = SceneGraph::new();
                let node = graph.add(None, "light", LocalTransform::Matrix(Mat4::IDENTITY))?;
                let node = graph.get_mut(node)?;
                (node.light, node.casts_shadows) = (Some(light), casts);
                Ok(GraphLit { scene, graph })
            });
            report.expect("renders").image
        };
        assert!(graph_lit(true) == render(light, Lit::Shadowed, camera), "{name}: casting");
        assert!(graph_lit(false) == render(light, Lit::Unshadowed, camera), "{name}: not casting");
    }
}

#[test]
fn the_tent_filter_softens_shadow_edges_over_more_pixels_than_the_bilinear_one() {
    let camera = camera();
    for (name, light) in lights() {
        let (off, unshadowed) = (render(light, Lit::Off, camera), render(light, Lit::Unshadowed, camera));
        let bilinear = penumbra(&off, &unshadowed, &render(light, Lit::Filtered(ShadowFilter::Bilinear, true), camera));
        let tent = penumbra(&off, &unshadowed, &render(light, Lit::Filtered(ShadowFilter::Tent, true), camera));
        // The tent's edge is two texels wide, the bilinear one's one texel.
        assert!(bilinear > 0, "{name}: no penumbra at all with 64² maps");
        assert!(tent as f32 > 1.3 * bilinear as f32, "{name}: penumbra pixels: tent {tent}, bilinear {bilinear}");
    }
}

#[test]
fn the_nearest_filter_casts_the_same_shadow_with_hard_edges() {
    let camera = camera();
    for (name, light) in lights() {
        let (off, unshadowed) = (render(light, Lit::Off, camera), render(light, Lit::Unshadowed, camera));
        let bilinear = render(light, Lit::Filtered(ShadowFilter::Bilinear, true), camera);
        let nearest = render(light, Lit::Filtered(ShadowFilter::Nearest, true), camera);
        // How much light the shadow takes, summed over the pixels the light reaches (1 a pixel
        // fully shadowed): bilinear filtering spreads an edge, it keeps the amount.
        let taken = |image: &RgbaImage| {
            off.enumerate_pixels()
                .map(|(x, y, _)| {
                    let (o, u, s) = (rgb(&off, (x, y))[1], rgb(&unshadowed, (x, y))[1], rgb(image, (x, y))[1]);
                    if u - o > 20 { ((u - s) as f32 / (u - o) as f32).clamp(0.0, 1.0) } else { 0.0 }
                })
                .sum::<f32>()
        };
        let (soft, hard) = (taken(&bilinear), taken(&nearest));
        assert!(soft > 40.0, "{name}: a shadow to compare ({soft} pixels' worth)");
        // (Spot and point: within 5%; the sun's 64² cascade has texels several pixels wide, and
        // whole texels add up to a third more.)
        assert!((hard - soft).abs() < 0.4 * soft, "{name}: light taken: nearest {hard:.0} pixels' worth, bilinear {soft:.0}");
        // Hard edges: no pixel between lit and shadowed (bilinear's edge has hundreds).
        let (edge, soft_edge) = (penumbra(&off, &unshadowed, &nearest), penumbra(&off, &unshadowed, &bilinear));
        assert!(edge * 20 <= soft_edge && soft_edge > 20, "{name}: penumbra pixels: nearest {edge}, bilinear {soft_edge}");
    }
}

/// A ground under a sun straight above, and a cut-out quad hovering over it whose texture is
/// transparent on its left half (u < 0.5) and opaque on its right.
struct Leaf {
    ground: Mesh,
    leaf: Mesh,
    matte: Material,
    cutout: Material,
    light: Option<bool>, // None: no light; Some(shadows)
}

impl App for Leaf {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        camera().apply(frame);
        frame.set_ambient(Vec3::splat(0.15));
        let sun = Light::directional(Vec3::NEG_Y).with_intensity(0.8);
        match self.light {
            Some(true) => frame.add_shadowed_light(sun, ShadowSettings::default()),
            Some(false) => frame.add_light(sun),
            None => {}
        }
        frame.draw_mesh(&self.ground, &self.matte, Mat4::IDENTITY);
        frame.draw_mesh(&self.leaf, &self.cutout, Mat4::from_translation(Vec3::new(0.0, 1.3, 0.0)));
        Ok(())
    }
}

#[test]
fn cut_out_casters_let_light_through_their_holes() {
    let leaf = |light: Option<bool>| {
        let report = render_scene(&settings(), move |gfx| {
            let matte = MaterialDesc { diffuse: Vec4::new(0.8, 0.8, 0.8, 1.0), specular: Vec3::ZERO, ..Default::default() };
            let texels = [255, 255, 255, 0, 40, 120, 40, 255]; // transparent, then opaque green
            let options = TextureOptions { mipmaps: false, linear: false, wrap: Wrap::Clamp, ..Default::default() };
            let map = std::sync::Arc::new(gfx.create_texture_rgba("leaf", 2, 1, &texels, options)?);
            let cutout = MaterialDesc { alpha: AlphaMode::Mask(0.5), double_sided: true, ..MaterialDesc::textured(map) };
            Ok(Leaf {
                ground: gfx.create_mesh("ground", &plane(2, 2, Vec2::splat(16.0)))?,
                leaf: gfx.create_mesh("leaf", &plane(2, 2, Vec2::splat(1.6)))?,
                matte: gfx.create_material("matte", &matte)?,
                cutout: gfx.create_material("leaf", &cutout)?,
                light,
            })
        });
        let report = report.expect("renders");
        assert_eq!(report.validation.errors + report.validation.warnings, 0);
        report.image
    };
    let (off, unshadowed, shadowed) = (leaf(None), leaf(Some(false)), leaf(Some(true)));
    let (mut under_hole, mut under_leaf) = (0, 0);
    for i in -5..=5 {
        for j in -5..=5 {
            // The quad spans −0.8..0.8; its left half (x < 0) is the hole. Away from its edges.
            let g = Vec3::new(i as f32 * 0.13, 0.0, j as f32 * 0.13);
            if g.x.abs() < 0.12 {
                continue;
            }
            let Some(p) = pixel(&camera(), g) else { continue };
            let (o, u, s) = (rgb(&off, p), rgb(&unshadowed, p), rgb(&shadowed, p));
            if g.x < 0.0 {
                assert!((0..3).all(|c| (u[c] - s[c]).abs() <= TOLERANCE), "under the hole {g}: {s:?}, unshadowed {u:?}");
                under_hole += 1;
            } else {
                assert!((0..3).all(|c| (s[c] - o[c]).abs() <= TOLERANCE), "under the leaf {g}: {s:?}, unlit {o:?}");
                under_leaf += 1;
            }
        }
    }
    assert!(under_hole > 30 && under_leaf > 30, "{under_hole} points under the hole, {under_leaf} under the leaf");
}

#[test]
fn a_plane_lit_at_a_grazing_angle_shows_no_acne() {
    let camera = camera();
    // 15° above the horizon: the slope that makes acne.
    let light = Light::directional(Vec3::new(-1.0, -0.27, -0.2));
    let (_, outside) = regions(&light, &camera, 0.25);
    let (image, unshadowed) = (render(light, Lit::Shadowed, camera), render(light, Lit::Unshadowed, camera));
    let values: Vec<f64> = outside.iter().map(|&p| rgb(&image, p)[1] as f64).collect();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
    let lit = outside.iter().map(|&p| rgb(&unshadowed, p)[1] as f64).sum::<f64>() / values.len() as f64;
    assert!(lit > 60.0, "the lit ground is bright enough to show acne: {lit}");
    assert!(variance < 1.0, "the lit ground varies by {variance} (mean {mean}) over {} points", values.len());
    // Acne filtered to an even grey is acne too: the plane keeps all of its light.
    assert!((mean - lit).abs() < 1.0, "the lit ground is {mean} with shadows, {lit} without");
}

#[test]
fn a_plane_under_low_point_and_spot_lights_shows_no_acne() {
    let camera = camera();
    // Low over the ground: far from them it is lit at grazing angles (80° from its normal).
    let point = Light::point(Vec3::new(-1.5, 0.7, 1.0)).with_attenuation(Attenuation::range(14.0)).with_intensity(2.0);
    let spot = Light::spot(Vec3::new(-4.0, 1.2, 2.0), Vec3::new(1.0, -0.25, -0.3)).with_cone(0.5, 0.7).with_intensity(2.0);
    for (name, light) in [("point", point), ("spot", spot)] {
        let (_, outside) = regions(&light, &camera, 0.25);
        let (image, unshadowed) = (render(light, Lit::Shadowed, camera), render(light, Lit::Unshadowed, camera));
        let lit = outside.iter().filter(|&&p| rgb(&unshadowed, p)[1] > 60).count();
        assert!(lit > 100, "{name}: {lit} lit points");
        for &p in &outside {
            let (u, s) = (rgb(&unshadowed, p), rgb(&image, p));
            assert!((0..3).all(|c| (u[c] - s[c]).abs() <= TOLERANCE), "{name}: acne at {p:?}: {s:?}, unshadowed {u:?}");
        }
    }
}

/// The centre of the pixels that lost more than half of the light, against the unshadowed picture.
fn shadow_centroid(shadowed: &RgbaImage, unshadowed: &RgbaImage, off: &RgbaImage) -> Vec2 {
    let (mut sum, mut n) = (Vec2::ZERO, 0.0);
    for (x, y, p) in shadowed.enumerate_pixels() {
        let (u, o) = (unshadowed.get_pixel(x, y).0[1] as f32, off.get_pixel(x, y).0[1] as f32);
        if u - o > 20.0 && (p.0[1] as f32) < (u + o) / 2.0 {
            sum += Vec2::new(x as f32, y as f32);
            n += 1.0;
        }
    }
    assert!(n > 50.0, "a shadow of {n} pixels");
    sum / n
}

#[test]
fn cascaded_shadows_hold_still_while_the_camera_creeps() {
    let light = lights()[0].1;
    let a = camera();
    let mut centroids = Vec::new();
    // Moves far below a texel of the nearest cascade (about 1 cm here).
    for step in [0.0, 0.0007, 0.0014] {
        let camera = Camera { position: a.position + Vec3::new(step, 0.0, 0.0), ..a };
        let (off, unshadowed, shadowed) =
            (render(light, Lit::Off, camera), render(light, Lit::Unshadowed, camera), render(light, Lit::Shadowed, camera));
        centroids.push(shadow_centroid(&shadowed, &unshadowed, &off));
    }
    for c in &centroids[1..] {
        assert!(c.distance(centroids[0]) <= 1.0, "the shadow moved from {} to {c}", centroids[0]);
    }
}

#[test]
fn a_cube_over_a_plane_under_each_light_matches_its_reference() {
    for (name, light) in lights() {
        assert_scene(&format!("shadow_{name}"), &settings(), init(light, Lit::Shadowed, camera()), Tolerance::default());
    }
}

#[test]
fn bad_shadow_settings_fail_the_frame_with_the_reason() {
    struct Bad;
    impl App for Bad {
        fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
            frame.add_shadowed_light(Light::directional(Vec3::NEG_Y), ShadowSettings { cascades: 9, ..Default::default() });
            Ok(())
        }
    }
    let error = render_scene(&settings(), |_| Ok(Bad)).err().expect("the frame fails");
    assert!(error.to_string().contains("cascades 9 is outside 1..=4"), "{error}");
}

#[test]
fn still_frames_reuse_their_shadow_maps_and_a_moved_caster_redraws_them() {
    // Frames after the first draw the same views of the same casters: the maps are kept, and
    // each frame must still equal a frame drawn from scratch. Then the cube moves (frame 3 of
    // 5): the maps must follow it.
    let moved = CUBE.0 + Vec3::new(0.8, 0.0, -0.5);
    let five = Settings { frames: 5, ..settings() };
    for (name, light) in lights() {
        let fresh = render(light, Lit::Shadowed, camera());
        let still =
            render_scene(&five, |gfx| init(light, Lit::Shadowed, camera())(gfx).map(|scene| Moving { scene, frame: 0, at: 99, to: moved }));
        let still = still.expect("renders").image;
        assert!(fresh == still, "{name}: five still frames differ from one fresh frame");
        let moving =
            render_scene(&five, |gfx| init(light, Lit::Shadowed, camera())(gfx).map(|scene| Moving { scene, frame: 0, at: 3, to: moved }));
        let moving = moving.expect("renders").image;
        let fresh_moved =
            render_scene(&settings(), |gfx| init(light, Lit::Shadowed, camera())(gfx).map(|scene| Scene { cube_at: moved, ..scene }));
        let fresh_moved = fresh_moved.expect("renders").image;
        let stale = moving.pixels().zip(fresh_moved.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(stale, 0, "{name}: pixels of the moved cube's frame that differ from a fresh frame of it");
        assert!(fresh_moved != fresh, "{name}: moving the cube changes the picture");
    }
}

#[test]
fn the_shadow_map_debug_view_shows_each_map_along_the_bottom() {
    for (name, light) in lights() {
        let (shown, plain) = (render(light, Lit::MapsView, camera()), render(light, Lit::Shadowed, camera()));
        // Insets: squares of a quarter of the height at most (less when many), 4 px apart, from
        // the bottom-left corner. The first one's top: where the picture stops changing above it.
        let (w, h) = SIZE;
        let top = (0..h - 4).rev().take_while(|&y| shown.get_pixel(10, y) != plain.get_pixel(10, y)).last().unwrap_or(h);
        let side = h - 4 - top;
        assert!((16..=h / 4).contains(&side), "{name}: the first inset is {side} px high");
        let changed: Vec<(u32, u32)> =
            shown.enumerate_pixels().zip(plain.pixels()).filter(|((_, _, a), b)| a != b).map(|((x, y, _), _)| (x, y)).collect();
        assert!(
            changed.iter().all(|&(_, y)| y >= top - 1),
            "{name}: only the insets' rows change: {:?}",
            changed.iter().find(|p| p.1 < top - 1)
        );
        // The first inset's frame, and inside it depth in grey, with the cube nearer the light
        // (darker) than the ground.
        let [r, g, b] = rgb(&shown, (4, top + side / 2));
        assert!(r > 200 && g > 150 && b < 160, "{name}: the first inset's frame ({r}, {g}, {b})");
        let inside: Vec<[i32; 3]> =
            (top + 3..top + side - 3).flat_map(|y| (7..side + 1).map(move |x| (x, y))).map(|p| rgb(&shown, p)).collect();
        assert!(inside.iter().all(|[r, g, b]| r == g && g == b), "{name}: the map is shown in grey");
        // Over every inset's middle rows, the grey pixels: the cube, nearer the light, shows
        // darker than the ground (or than nothing drawn, white).
        let band: Vec<i32> = (top + side / 3..top + 2 * side / 3)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|p| rgb(&shown, p))
            .filter(|[r, g, b]| r == g && g == b)
            .map(|[v, _, _]| v)
            .collect();
        let (darkest, lightest) = band.iter().fold((255, 0), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
        println!("{name}: greys {darkest}..{lightest} over {} pixels", band.len());
        assert!(lightest > darkest + 60, "{name}: the cube shows darker than the ground in its maps ({darkest}..{lightest})");
    }
}

#[test]
fn the_shadows_example_at_frame_30_matches_its_reference() {
    let settings = Settings { width: 200, height: 150, frames: 30, ..shadows_example::settings() };
    assert_scene("shadows_example", &settings, shadows_example::Shadows::new, Tolerance::default());
}

/// The cascade (0 nearest) of `light` a ground point reads, computed on the CPU from the same
/// plan: the first whose end along the camera's axis lies beyond the point (and whose view
/// holds it); `None` beyond them all.
fn cascade_of(light: &Light, camera: &Camera, g: Vec3) -> Option<usize> {
    let vp = camera.view_projection(SIZE.0 as f32 / SIZE.1 as f32);
    let views = light_views(light, &ShadowSettings::default(), &CameraFrustum::of(vp, camera.position));
    let chosen = views.iter().position(|v| (g - camera.position).dot(v.cascade.truncate()) <= v.cascade.w)?;
    let p = views[chosen].view_projection.project_point3(g);
    assert!(p.x.abs() < 1.0 && p.y.abs() < 1.0 && (0.0..=1.0).contains(&p.z), "cascade {chosen} holds the ground point {g}");
    Some(chosen)
}

#[test]
fn the_cascade_debug_view_tints_each_pixel_by_the_cascade_it_reads() {
    let (light, camera) = (lights()[0].1, camera());
    let image = render(light, Lit::CascadeView, camera);
    let ring = [Vec3::X, Vec3::NEG_X, Vec3::Z, Vec3::NEG_Z].map(|d| d * 0.3);
    let mut seen = [0; 4];
    for i in -30..=30 {
        for j in -30..=30 {
            let g = Vec3::new(i as f32 * 0.25, 0.0, j as f32 * 0.25);
            let Some(p) = pixel(&camera, g) else { continue };
            let Some(cascade) = cascade_of(&light, &camera, g) else { continue };
            if hits_cube(camera.position, g) || ring.iter().any(|o| cascade_of(&light, &camera, g + *o) != Some(cascade)) {
                continue;
            }
            // Red, green, blue, yellow: the dominant channel(s) say which.
            let [r, gr, b] = rgb(&image, p);
            let tint = match (r > b + 20, gr > b + 20, b > r + 20 && b > gr) {
                (true, false, _) => 0,
                (false, true, _) => 1,
                (_, _, true) => 2,
                (true, true, _) => 3,
                _ => panic!("pixel {p:?} ({r}, {gr}, {b}) shows no cascade tint; cascade {cascade} expected"),
            };
            assert_eq!(tint, cascade, "pixel {p:?} of ground point {g}: ({r}, {gr}, {b})");
            seen[cascade] += 1;
        }
    }
    assert!(seen.iter().filter(|&&n| n > 20).count() >= 2, "at least two cascades on screen: {seen:?}");
}
