//! Shadows: what a light's shadow map looks like ([`ShadowSettings`]) and the frame's plan of
//! shadow views (`backend::batch::ShadowView`), made once here for both backends:
//!
//! - a **directional** light gets up to four cascades, slices of the camera's view out to
//!   [`ShadowSettings::distance`], each an orthographic view around the slice's bounding
//!   sphere. The sphere's radius does not change as the camera turns and its centre is snapped
//!   to whole texels in the light's space, so shadow edges stay put while the camera moves;
//! - a **spot** light gets one perspective view through its cone;
//! - a **point** light gets six, one per cube face (90° and a little more, so filtering at a
//!   face's edge stays inside it).
//!
//! The shaders filter every lookup themselves ([`ShadowFilter`]): the 2×2 texels around it
//! weighted bilinearly by default, a 3×3-texel tent when asked. At most
//! [`MAX_SHADOWED_LIGHTS`] lights cast shadows in a frame: the first ones added with shadows,
//! in order; the rest are lit without, and the log says so once.

use std::sync::atomic::{AtomicBool, Ordering};

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::light::{Attenuation, Light};
use super::mesh_data::Bounds;
use crate::backend::batch::shadow::box_in_view;
use crate::backend::batch::shadow::{drawn_views, shadow_map_size, view_slots};
use crate::backend::batch::{CASCADE_SLOTS, MAX_SHADOWED_LIGHTS, SceneBatch, ShadowInset, ShadowView};
use crate::error::{Error, Result};

/// What the frame shows instead of (or over) its plain shading, to see how it is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DebugView {
    /// The picture as it is.
    #[default]
    Off,
    /// Every lit pixel tinted by the shadow cascade of the frame's first shadowed directional
    /// light it reads: red, green, blue, yellow from the nearest; untinted beyond them.
    ShadowCascades,
    /// The frame's shadow maps themselves, small along the bottom edge in the order of their
    /// slots (nearest cascades first): depth in grey, near dark and far light.
    ShadowMaps,
}

/// Lays out the insets of [`DebugView::ShadowMaps`] for a `size` target: one square per drawn
/// view along the bottom edge, at most a quarter of the height, eight at most.
pub(crate) fn plan_insets(batch: &mut SceneBatch, size: (u32, u32)) {
    batch.shadow_insets.clear();
    let drawn: Vec<(usize, &ShadowView)> = drawn_views(&batch.shadow_views).take(8).collect();
    if drawn.is_empty() || size.0 == 0 || size.1 == 0 {
        return;
    }
    let map_size = shadow_map_size(&batch.shadow_views).max(1) as f32;
    let (w, h) = (size.0 as f32, size.1 as f32);
    let gap = 4.0;
    let side = (h / 4.0).min((w - gap) / drawn.len() as f32 - gap).max(8.0);
    let insets: Vec<ShadowInset> = drawn
        .iter()
        .enumerate()
        .map(|(i, (layer, view))| {
            let x0 = gap + i as f32 * (side + gap);
            let (y0, y1) = (h - gap - side, h - gap);
            // Pixels (rows down) to clip space (+Y up).
            let ndc = |x: f32, y: f32| Vec2::new(x / w * 2.0 - 1.0, 1.0 - y / h * 2.0);
            let (a, b) = (ndc(x0, y1), ndc(x0 + side, y0));
            ShadowInset {
                rect: Vec4::new(a.x, a.y, b.x, b.y),
                layer: Vec4::new(*layer as f32, view.resolution as f32 / map_size, 0.0, 0.0),
            }
        })
        .collect();
    batch.shadow_insets = insets;
}

/// How a light's shadow map is made. `ShadowSettings::default()` suits scenes measured in
/// metres; every field can be changed on its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowSettings {
    /// Texels per side of each map (cascade, cone, cube face); `None`: 2048 for directional
    /// lights, 1024 for spot lights, 512 for point lights. 16..=8192.
    pub resolution: Option<u32>,
    /// Constant depth bias of the casters, in units of the depth buffer's smallest step
    /// (default 2).
    pub depth_bias: f32,
    /// Depth bias of the casters per unit of their depth slope (default 2): surfaces at a
    /// grazing angle to the light need more.
    pub slope_bias: f32,
    /// How far receivers move along their normal before the lookup, in texels of the map
    /// (default 1.5): what removes acne without lifting shadows off their casters.
    pub normal_offset: f32,
    /// Directional lights: cascades, 1..=4 (default 4).
    pub cascades: u32,
    /// Directional lights: how far from the camera shadows reach (default 60 units).
    pub distance: f32,
    /// Spot and point lights: the near plane of their views (default 0.05 units); casters
    /// closer to the light than this cast nothing.
    pub near: f32,
    /// How the map's depth comparisons are filtered into a soft edge (default
    /// [`ShadowFilter::Bilinear`]).
    pub filter: ShadowFilter,
    /// Directional lights: one map over this world box instead of cascades that follow the
    /// camera (default `None`: cascades). For a bounded scene (an island, a room) the map then
    /// does not change as the camera moves, so a still scene draws it once and reuses it every
    /// frame after; the box's receivers get the map's texel size everywhere. Outside the box
    /// (seen from the light) surfaces are lit.
    pub region: Option<Bounds>,
}

/// How a shadow lookup filters the map's depth comparisons, in the shader (the same on every
/// device: lavapipe cannot filter depth formats, so no hardware filtering is used).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShadowFilter {
    /// The 2×2 texels around the point, weighted bilinearly: edges one texel wide. One
    /// gather per pixel.
    #[default]
    Bilinear,
    /// A 3×3-texel tent: edges two texels wide and smoother where the map is magnified (close
    /// to a spot or point light, or a low resolution). Four gathers per pixel: on lavapipe the
    /// `shadows` bench scene's shadows take 0.44 of its frame with it, 0.33 with
    /// [`ShadowFilter::Bilinear`].
    Tent,
    /// The nearest texel's comparison alone: hard edges, stepped where a map texel covers
    /// several pixels. One depth comparison per pixel, the cheapest lookup: on lavapipe it
    /// takes a tenth off the showcase's frame against [`ShadowFilter::Bilinear`] (its maps'
    /// texels are about a pixel wide there, so the edges look the same).
    Nearest,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            resolution: None,
            depth_bias: 2.0,
            slope_bias: 2.0,
            normal_offset: 1.5,
            cascades: 4,
            distance: 60.0,
            near: 0.05,
            filter: ShadowFilter::Bilinear,
            region: None,
        }
    }
}

impl ShadowSettings {
    /// The default settings with maps of `texels` per side.
    pub fn with_resolution(self, texels: u32) -> Self {
        ShadowSettings { resolution: Some(texels), ..self }
    }

    /// The map side this light gets.
    pub fn resolution_for(&self, light: &Light) -> u32 {
        self.resolution.unwrap_or(match light {
            Light::Directional { .. } => 2048,
            Light::Spot { .. } => 1024,
            Light::Point { .. } => 512,
        })
    }

    /// `Ok` when every field is in range; else which one is not, and why.
    pub fn check(&self) -> Result<()> {
        let bad = |what: String| Err(Error::InvalidArgument(format!("shadow settings: {what}")));
        if let Some(r) = self.resolution
            && !(16..=8192).contains(&r)
        {
            return bad(format!("resolution {r} is outside 16..=8192"));
        }
        if !(1..=4).contains(&self.cascades) {
            return bad(format!("cascades {} is outside 1..=4", self.cascades));
        }
        for (name, value) in [("depth_bias", self.depth_bias), ("slope_bias", self.slope_bias), ("normal_offset", self.normal_offset)] {
            if !value.is_finite() || value < 0.0 {
                return bad(format!("{name} {value} must be finite and not negative"));
            }
        }
        if !self.distance.is_finite() || self.distance <= 0.0 {
            return bad(format!("distance {} must be finite and positive", self.distance));
        }
        if !self.near.is_finite() || self.near <= 0.0 {
            return bad(format!("near {} must be finite and positive", self.near));
        }
        if let Some(Bounds { min, max }) = self.region
            && !(min.is_finite() && max.is_finite() && min.cmplt(max).all())
        {
            return bad(format!("region {min}..{max} must be finite and span a volume"));
        }
        Ok(())
    }
}

/// A light added with shadows: where it is in the batch's lights, and its settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShadowedLight {
    pub index: usize,
    pub light: Light,
    pub settings: ShadowSettings,
}

static WARNED_CAP: AtomicBool = AtomicBool::new(false);

/// Plans the frame's shadow views for `lights` (under the batch's camera) and tells each light
/// which views are its own. With `bounds_known` (the batch's caster bounds cover every caster),
/// views outside them are marked empty.
pub(crate) fn plan(batch: &mut SceneBatch, lights: &[ShadowedLight], bounds_known: bool) {
    if lights.len() > MAX_SHADOWED_LIGHTS && !WARNED_CAP.swap(true, Ordering::Relaxed) {
        log::warn!(
            "{} lights with shadows in one frame: the first {MAX_SHADOWED_LIGHTS} cast them, the rest are lit without",
            lights.len()
        );
    }
    let camera = CameraFrustum::of(batch.view_projection, batch.camera_position);
    let taken = &lights[..lights.len().min(MAX_SHADOWED_LIGHTS)];
    // Each light's views at its fixed slots (backend::batch::shadow::view_slots): by kind, in
    // the order added, as the lights' shader loops meet them (the sort keeps that order).
    let mut counts = [0u32; 3];
    for s in taken {
        counts[kind(&s.light)] += 1;
    }
    let starts = view_slots(counts);
    let slots_of = [CASCADE_SLOTS, 6, 1];
    batch.shadow_views.clear();
    batch.shadow_views.resize(starts[1] + 6 * counts[1] as usize, ShadowView::unused_cascade(1));
    let mut rank = [0usize; 3];
    for shadowed in taken {
        let k = kind(&shadowed.light);
        let first = starts[k] + rank[k] * slots_of[k];
        rank[k] += 1;
        let views = light_views(&shadowed.light, &shadowed.settings, &camera);
        let count = views.len();
        for (slot, mut view) in batch.shadow_views[first..].iter_mut().zip(views) {
            view.empty = bounds_known && batch.caster_bounds.is_none_or(|(min, max)| !box_in_view(&view.view_projection, min, max));
            *slot = view;
        }
        if let Some(gpu) = batch.lights.get_mut(shadowed.index) {
            // backend::batch::GpuLight::shadow: z the filter (0 bilinear, 1 tent, 2 nearest).
            let filter = match shadowed.settings.filter {
                ShadowFilter::Bilinear => 0.0,
                ShadowFilter::Tent => 1.0,
                ShadowFilter::Nearest => 2.0,
            };
            gpu.shadow = Vec4::new(first as f32, count as f32, filter, 0.0);
        }
    }
    // Casters drawn before the first shadowed light were not tracked: draw the maps anew.
    batch.shadow_signature =
        (bounds_known && !batch.shadow_views.is_empty()).then(|| batch.caster_signature.with_views(&batch.shadow_views));
}

/// A light's kind as the shaders' loops order them: 0 directional, 1 point, 2 spot.
fn kind(light: &Light) -> usize {
    match light {
        Light::Directional { .. } => 0,
        Light::Point { .. } => 1,
        Light::Spot { .. } => 2,
    }
}

/// The views of one light.
pub fn light_views(light: &Light, settings: &ShadowSettings, camera: &CameraFrustum) -> Vec<ShadowView> {
    let resolution = settings.resolution_for(light);
    let view = |view_projection: Mat4, normal_offset: f32| ShadowView {
        view_projection,
        resolution,
        depth_bias: settings.depth_bias,
        slope_bias: settings.slope_bias,
        normal_offset,
        empty: false,
        cascade: Vec4::ZERO,
    };
    match *light {
        Light::Directional { direction, .. } if let Some(region) = settings.region => {
            let (m, texel) = region_view(direction, region, resolution);
            // Ends at the largest float: every receiver uses this one view. The axis is the
            // camera-independent Y, so the view (and the frame's shadow signature) stays put.
            vec![ShadowView { cascade: Vec3::Y.extend(f32::MAX), ..view(m, texel * settings.normal_offset) }]
        }
        Light::Directional { direction, .. } => cascades(direction, settings, resolution, camera)
            .into_iter()
            .map(|(m, texel, end)| ShadowView { cascade: camera.axis.extend(end), ..view(m, texel * settings.normal_offset) })
            .collect(),
        Light::Spot { position, direction, outer, color, intensity, attenuation, .. } => {
            let far = reach(attenuation, color * intensity).max(settings.near * 2.0);
            // A little wider than the cone, so filtering at its edge stays inside the map.
            let fov = (2.0 * outer * (1.0 + 4.0 / resolution as f32)).clamp(0.01, 170f32.to_radians());
            let projection = Mat4::perspective_rh(fov, 1.0, settings.near, far);
            let texel = 2.0 * (fov / 2.0).tan() / resolution as f32;
            vec![view(projection * look_to(position, direction), texel * settings.normal_offset)]
        }
        Light::Point { position, color, intensity, attenuation } => {
            let far = reach(attenuation, color * intensity).max(settings.near * 2.0);
            let half = 1.0 + 5.0 / resolution as f32;
            let projection = Mat4::perspective_rh(2.0 * half.atan(), 1.0, settings.near, far);
            let texel = 2.0 * half / resolution as f32;
            CUBE_FACES.iter().map(|&axis| view(projection * look_to(position, axis), texel * settings.normal_offset)).collect()
        }
    }
}

/// The cube faces in the order the shader picks them (`shadow.glsl`): +X, −X, +Y, −Y, +Z, −Z.
pub const CUBE_FACES: [Vec3; 6] = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];

/// A view from `eye` along `direction`, with any up that is not parallel to it.
fn look_to(eye: Vec3, direction: Vec3) -> Mat4 {
    let dir = direction.try_normalize().unwrap_or(Vec3::NEG_Y);
    let up = if dir.cross(Vec3::Y).length_squared() < 1e-6 { Vec3::Z } else { Vec3::Y };
    Mat4::look_to_rh(eye, dir, up)
}

/// How far a light reaches: its range, or where its falloff × brightest channel drops below
/// one 8-bit step (at most 1000 units).
fn reach(attenuation: Attenuation, color: Vec3) -> f32 {
    match attenuation {
        Attenuation::Range(range) => range.clamp(1e-3, 1000.0),
        Attenuation::Inverse { constant, linear, quadratic } => {
            // Solve quadratic·d² + linear·d + constant = 256·brightest.
            let target = 256.0 * crate::color::linear_rgb(color).max_element().max(1e-3) - constant;
            if target <= 0.0 {
                return 1e-3;
            }
            let d = if quadratic > 1e-9 {
                (-linear + (linear * linear + 4.0 * quadratic * target).sqrt()) / (2.0 * quadratic)
            } else if linear > 1e-9 {
                target / linear
            } else {
                f32::INFINITY
            };
            d.clamp(1e-3, 1000.0)
        }
    }
}

/// The camera's view volume, recovered from its view-projection matrix: the corners of its
/// near and far planes, and their distances along its axis.
#[derive(Debug, Clone, Copy)]
pub struct CameraFrustum {
    near_corners: [Vec3; 4],
    far_corners: [Vec3; 4],
    near: f32,
    far: f32,
    /// The unit direction it looks along (distances `near`, `far` and the cascade splits are
    /// measured along it from the camera's position).
    axis: Vec3,
}

impl CameraFrustum {
    /// The frustum of a camera at `position` with `view_projection` (depth 0..1).
    pub fn of(view_projection: Mat4, position: Vec3) -> CameraFrustum {
        let inverse = view_projection.inverse();
        let corner = |x: f32, y: f32, z: f32| inverse.project_point3(Vec3::new(x, y, z));
        let xy = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let near_corners = xy.map(|(x, y)| corner(x, y, 0.0));
        let far_corners = xy.map(|(x, y)| corner(x, y, 1.0));
        let center = |c: &[Vec3; 4]| c.iter().copied().sum::<Vec3>() / 4.0;
        let (cn, cf) = (center(&near_corners), center(&far_corners));
        let axis = (cf - cn).try_normalize().unwrap_or(Vec3::NEG_Z);
        let near = (cn - position).dot(axis).max(1e-4);
        let far = (cf - position).dot(axis).max(near * 1.001);
        CameraFrustum { near_corners, far_corners, near, far, axis }
    }

    /// The eight corners of the slice from `from` to `to` (distances along the axis).
    fn slice(&self, from: f32, to: f32) -> [Vec3; 8] {
        let t = |d: f32| (d - self.near) / (self.far - self.near);
        let (a, b) = (t(from), t(to));
        let mut out = [Vec3::ZERO; 8];
        for i in 0..4 {
            let (n, f) = (self.near_corners[i], self.far_corners[i]);
            out[i] = n.lerp(f, a);
            out[i + 4] = n.lerp(f, b);
        }
        out
    }
}

/// Where the cascades of a camera split its view out to `distance`: the practical scheme, half
/// logarithmic, half even (so the near cascades are small and sharp, the far ones still reach).
pub fn cascade_splits(near: f32, distance: f32, cascades: u32) -> Vec<f32> {
    let far = distance.max(near * 1.01);
    (0..=cascades)
        .map(|i| {
            let f = i as f32 / cascades as f32;
            let log = near * (far / near).powf(f);
            let even = near + (far - near) * f;
            0.75 * log + 0.25 * even
        })
        .collect()
}

/// A directional light's one view over the world box `region` (ShadowSettings::region): the
/// box as seen in the light's frame, depth from its face nearest the light to the farthest; and
/// its texel size in world units (the larger side's).
fn region_view(direction: Vec3, region: Bounds, resolution: u32) -> (Mat4, f32) {
    let light_view = look_to(Vec3::ZERO, direction);
    let Bounds { min: low, max: high } = region.transformed(light_view);
    let texel = (high.x - low.x).max(high.y - low.y) / resolution as f32;
    // The view looks along −Z: the near plane is at −high.z, the far one at −low.z.
    (Mat4::orthographic_rh(low.x, high.x, low.y, high.y, -high.z, -low.z) * light_view, texel)
}

/// Each cascade's view-projection, the world size of one of its texels and the distance along
/// the camera's axis where it ends.
fn cascades(direction: Vec3, settings: &ShadowSettings, resolution: u32, camera: &CameraFrustum) -> Vec<(Mat4, f32, f32)> {
    let light_view = look_to(Vec3::ZERO, direction);
    let splits = cascade_splits(camera.near, settings.distance.min(camera.far), settings.cascades);
    splits
        .windows(2)
        .map(|pair| {
            let corners = camera.slice(pair[0], pair[1]);
            let center = corners.iter().copied().sum::<Vec3>() / 8.0;
            let radius = corners.iter().map(|c| c.distance(center)).fold(0.0f32, f32::max);
            // Rounded up, so float noise in the corners does not change the scale frame to frame.
            let radius = (radius * 16.0).ceil() / 16.0;
            let texel = 2.0 * radius / resolution as f32;
            let c = light_view.transform_point3(center);
            let snapped = Vec3::new((c.x / texel).floor() * texel, (c.y / texel).floor() * texel, c.z);
            // Casters between the light and the slice count too: reach far towards the light.
            let toward_light = radius + 2.0 * settings.distance;
            let projection = Mat4::orthographic_rh(
                snapped.x - radius,
                snapped.x + radius,
                snapped.y - radius,
                snapped.y + radius,
                -(snapped.z + toward_light),
                -(snapped.z - radius),
            );
            (projection * light_view, texel, pair[1])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Camera;

    fn camera() -> CameraFrustum {
        let cam = Camera::look_at(Vec3::new(0.0, 5.0, 10.0), Vec3::ZERO);
        CameraFrustum::of(cam.view_projection(1.5), cam.position)
    }

    #[test]
    fn the_frustum_recovers_the_cameras_planes() {
        let f = camera();
        // The far plane through a float inverse is good to a few tenths of a percent.
        assert!((f.near - 0.1).abs() < 1e-3 && (f.far - 1000.0).abs() < 5.0, "near {} far {}", f.near, f.far);
    }

    #[test]
    fn splits_cover_the_distance_growing_outwards() {
        let s = cascade_splits(0.1, 60.0, 4);
        assert_eq!(s.len(), 5);
        assert!((s[0] - 0.1).abs() < 1e-5 && (s[4] - 60.0).abs() < 1e-3);
        assert!(s.windows(3).all(|w| w[2] - w[1] > w[1] - w[0]), "each cascade deeper than the one before: {s:?}");
    }

    #[test]
    fn every_point_of_a_slice_lands_inside_its_cascade() {
        let settings = ShadowSettings::default();
        let f = camera();
        let splits = cascade_splits(f.near, settings.distance, settings.cascades);
        let views = cascades(Vec3::new(-0.3, -1.0, -0.5), &settings, 2048, &f);
        for (i, (m, _, _)) in views.iter().enumerate() {
            for c in f.slice(splits[i], splits[i + 1]) {
                let p = m.project_point3(c);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z), "cascade {i}: {p}");
            }
        }
    }

    #[test]
    fn a_sub_texel_camera_move_keeps_the_cascades_on_the_same_texel_grid() {
        let settings = ShadowSettings::default();
        let a = Camera::look_at(Vec3::new(0.0, 5.0, 10.0), Vec3::ZERO);
        let b = Camera { position: a.position + Vec3::new(0.001, 0.0, 0.0), ..a };
        let va = cascades(Vec3::new(-0.3, -1.0, -0.5), &settings, 2048, &CameraFrustum::of(a.view_projection(1.5), a.position));
        let vb = cascades(Vec3::new(-0.3, -1.0, -0.5), &settings, 2048, &CameraFrustum::of(b.view_projection(1.5), b.position));
        for ((ma, ta, _), (mb, _, _)) in va.iter().zip(&vb) {
            // The same world point lands a whole number of texels apart (here: the same texel).
            let texels = |m: &Mat4| m.project_point3(Vec3::new(1.0, 0.0, 1.0)).truncate() * 1024.0;
            let d = texels(ma) - texels(mb);
            assert!((d - d.round()).abs().max_element() < 1e-2, "moved by {d} texels (texel {ta})");
        }
    }

    #[test]
    fn a_region_gets_one_view_that_holds_it_whatever_the_camera() {
        let region = Bounds { min: Vec3::new(-20.0, -3.0, -20.0), max: Vec3::new(20.0, 8.0, 20.0) };
        let settings = ShadowSettings { region: Some(region), ..ShadowSettings::default() };
        let sun = Light::directional(Vec3::new(-0.45, -0.75, -0.5));
        let other = Camera::look_at(Vec3::new(30.0, 2.0, -4.0), Vec3::new(0.0, 1.0, 5.0));
        let views = light_views(&sun, &settings, &camera());
        let moved = light_views(&sun, &settings, &CameraFrustum::of(other.view_projection(1.0), other.position));
        assert_eq!(views.len(), 1);
        assert_eq!(views, moved, "the camera does not move a region's view");
        assert_eq!(views[0].cascade.w, f32::MAX, "every receiver uses it");
        for i in 0..8 {
            let pick = |bit: usize, a: f32, b: f32| if i & bit == 0 { a } else { b };
            let corner =
                Vec3::new(pick(1, region.min.x, region.max.x), pick(2, region.min.y, region.max.y), pick(4, region.min.z, region.max.z));
            let p = views[0].view_projection.project_point3(corner);
            assert!(p.x.abs() <= 1.0 + 1e-5 && p.y.abs() <= 1.0 + 1e-5 && (-1e-5..=1.0 + 1e-5).contains(&p.z), "corner {corner}: {p}");
        }
        // Its normal offset is in the region's texels: 1.5 × (a side of 40 to 65 units) / 2048.
        assert!((0.029..0.048).contains(&views[0].normal_offset), "{}", views[0].normal_offset);
        let flat = ShadowSettings { region: Some(Bounds { min: Vec3::ZERO, max: Vec3::new(1.0, 0.0, 1.0) }), ..settings };
        let message = flat.check().expect_err("a flat region").to_string();
        assert!(message.contains("region") && message.contains("span a volume"), "{message}");
    }

    #[test]
    fn point_lights_get_six_faces_and_spot_lights_one_view() {
        let s = ShadowSettings::default();
        let f = camera();
        let point = light_views(&Light::point(Vec3::Y), &s, &f);
        assert_eq!((point.len(), point[0].resolution), (6, 512));
        let spot = light_views(&Light::spot(Vec3::Y, Vec3::NEG_Y), &s.with_resolution(256), &f);
        assert_eq!((spot.len(), spot[0].resolution), (1, 256));
        // A point straight below a spot light lands in the middle of its map.
        let p = spot[0].view_projection.project_point3(Vec3::ZERO);
        assert!(p.x.abs() < 1e-4 && p.y.abs() < 1e-4 && p.z > 0.0 && p.z < 1.0, "{p}");
        // Each face of a point light sees the point along its axis in the middle.
        for (face, axis) in point.iter().zip(CUBE_FACES) {
            let p = face.view_projection.project_point3(Vec3::Y + axis);
            assert!(p.x.abs() < 1e-4 && p.y.abs() < 1e-4 && p.z > 0.0 && p.z < 1.0, "{axis}: {p}");
        }
    }

    #[test]
    fn views_sit_at_fixed_slots_by_kind_whatever_order_lights_come_in() {
        let mut batch = SceneBatch::default();
        let cam = Camera::look_at(Vec3::new(0.0, 5.0, 10.0), Vec3::ZERO);
        (batch.view_projection, batch.camera_position) = (cam.view_projection(1.5), cam.position);
        let lamp = Light::point(Vec3::new(0.0, 3.0, 0.0)).with_attenuation(Attenuation::range(10.0));
        let sun = Light::directional(Vec3::new(-0.3, -1.0, -0.2));
        let spot = Light::spot(Vec3::new(0.0, 4.0, 2.0), Vec3::NEG_Y);
        let two = ShadowSettings { cascades: 2, ..ShadowSettings::default() };
        let lights = [(lamp, ShadowSettings::default()), (sun, two), (spot, ShadowSettings::default())];
        let shadowed: Vec<ShadowedLight> =
            lights.iter().enumerate().map(|(index, &(light, settings))| ShadowedLight { index, light, settings }).collect();
        for (light, _) in lights {
            batch.lights.push(light.to_gpu());
        }
        plan(&mut batch, &shadowed, false);
        // The sun's two cascades and two unused slots, the spot, then the lamp's six faces.
        assert_eq!(batch.shadow_views.len(), 4 + 1 + 6);
        assert_eq!(batch.lights[1].shadow, Vec4::new(0.0, 2.0, 0.0, 0.0), "the sun: slots 0-1");
        assert_eq!(batch.lights[2].shadow, Vec4::new(4.0, 1.0, 0.0, 0.0), "the spot: slot 4");
        assert_eq!(batch.lights[0].shadow, Vec4::new(5.0, 6.0, 0.0, 0.0), "the lamp: slots 5-10");
        let unused = &batch.shadow_views[2..4];
        assert!(unused.iter().all(|v| v.empty && v.cascade.w == f32::MAX), "unused cascade slots are never picked or drawn");
        let ends: Vec<f32> = batch.shadow_views[..2].iter().map(|v| v.cascade.w).collect();
        assert!(ends[0] > 0.0 && ends[1] > ends[0], "cascades end further and further along the camera's axis: {ends:?}");
        assert!((batch.shadow_views[0].cascade.truncate() - (Vec3::ZERO - cam.position).normalize()).length() < 1e-4);
    }

    #[test]
    fn views_without_a_caster_in_them_are_marked_empty() {
        let mut batch = SceneBatch::default();
        let cam = Camera::look_at(Vec3::new(0.0, 5.0, 10.0), Vec3::ZERO);
        (batch.view_projection, batch.camera_position) = (cam.view_projection(1.5), cam.position);
        let lamp = Light::point(Vec3::new(0.0, 3.0, 0.0)).with_attenuation(Attenuation::range(10.0));
        batch.lights.push(lamp.to_gpu());
        // Everything lies below the lamp: its +Y face sees nothing.
        batch.add_caster(Vec3::new(-5.0, -1.0, -5.0), Vec3::new(5.0, 1.0, 5.0), (1, 1), &Mat4::IDENTITY);
        plan(&mut batch, &[ShadowedLight { index: 0, light: lamp, settings: ShadowSettings::default() }], true);
        let empty: Vec<bool> = batch.shadow_views.iter().map(|v| v.empty).collect();
        assert_eq!(empty, [false, false, true, false, false, false], "faces +X, -X, +Y, -Y, +Z, -Z");
        assert_eq!(batch.lights[0].shadow, Vec4::new(0.0, 6.0, 0.0, 0.0), "its views: the first six");
        let mut none = SceneBatch::default();
        none.lights.push(lamp.to_gpu());
        let shadowed = [ShadowedLight { index: 0, light: lamp, settings: ShadowSettings::default() }];
        plan(&mut none, &shadowed, true);
        assert!(none.shadow_views.iter().all(|v| v.empty), "no casters at all: nothing to draw");
        none.shadow_views.clear();
        plan(&mut none, &shadowed, false);
        assert!(none.shadow_views.iter().all(|v| !v.empty), "casters drawn before the light: every view is drawn");
    }

    #[test]
    fn the_reach_of_a_light_is_its_range_or_where_it_fades_out() {
        assert_eq!(reach(Attenuation::range(7.0), Vec3::ONE), 7.0);
        let d = reach(Attenuation::default(), Vec3::ONE);
        assert!((Attenuation::default().at(d) * 256.0 - 1.0).abs() < 1e-3, "at {d}");
    }

    #[test]
    fn bad_settings_say_which_field() {
        let e = |s: ShadowSettings| s.check().unwrap_err().to_string();
        assert!(e(ShadowSettings { cascades: 0, ..Default::default() }).contains("cascades 0"));
        assert!(e(ShadowSettings::default().with_resolution(9000)).contains("resolution 9000"));
        assert!(e(ShadowSettings { normal_offset: f32::NAN, ..Default::default() }).contains("normal_offset"));
        assert!(ShadowSettings::default().check().is_ok());
    }
}
