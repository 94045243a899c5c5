//! `Pass`: the draws of one frame. User-pipeline draws go to the backend at once; scene and
//! text draws are collected into the frame's batches and drawn when the pass finishes (scene,
//! then text over it) — the frame plan, written once for both backends.

use std::ops::Range;

use bytemuck::Pod;
use glam::{Mat4, Vec3, Vec4};

use super::environment::Environment;
use super::fog::Fog;
use super::gfx::Gfx;
use super::light::Light;
use super::material::{AlphaMode, Material};
use super::mesh::Mesh;
use super::resources::{Buffer, Pipeline};
use super::shadow::{self, DebugView, ShadowSettings, ShadowedLight};
use super::sky::Sky;
use super::text::{Font, TextStyle};
use super::tonemap::Tonemap;
use crate::backend::batch::{DebugBatch, DrawHeader, Instance, PipelineKey, SceneBatch, TextBatch};
use crate::backend::{CustomDraw, MAX_VERTEX_BUFFERS};
use std::sync::Arc;

/// Records draws into the current frame. Obtained through the app layer's `Frame`.
pub struct Pass<'a> {
    pub(crate) gfx: &'a Gfx,
    size: (u32, u32),
    scene: SceneBatch,
    text: TextBatch,
    overlay: Vec<String>,
    /// Lights added with shadows this frame, planned when the pass finishes (the camera may
    /// be set after them).
    shadowed: Vec<ShadowedLight>,
    /// A caster was drawn before the first shadowed light (its bounds were not kept: they are
    /// only while a frame has shadows, so frames without pay nothing for them).
    untracked_casters: bool,
    /// The frame's sky (its GPU form needs the camera, which may be set after it).
    sky: Option<Sky>,
    /// `DebugView::ShadowMaps`: the maps are shown once they are planned.
    show_shadow_maps: bool,
    pub(crate) overlay_on: bool,
    /// The first error of a draw that could not be recorded, returned when the pass finishes.
    error: Option<crate::Error>,
    /// The frame's environment, held until the frame is submitted (the batch has its handles).
    environment: Option<Arc<Environment>>,
    /// Draws the app's culling left out ([`Pass::count_culled`]).
    culled: u64,
    /// The frame's debug lines and points (`render::debug_draw`).
    pub(crate) debug: DebugBatch,
    /// The frame's UI triangles (feature `ui`: egui's meshes, added when the frame's UI ends).
    pub(crate) ui: crate::backend::batch::UiBatch,
    /// Debug shapes added now are depth-tested.
    pub(crate) debug_depth_test: bool,
    /// Debug mode: every model's bounds and every light are drawn as debug shapes too.
    pub(crate) debug_scene: bool,
}

impl<'a> Pass<'a> {
    /// A pass of the frame being recorded (`drawn`), or one that only warms pipelines.
    pub(crate) fn new(gfx: &'a Gfx, size: (u32, u32), drawn: bool) -> Self {
        let super::gfx::FrameBatches { mut scene, text, debug, ui } = gfx.take_batches(drawn);
        // No environment until one is set: the bindings hold the white texture (never read).
        let white = gfx.white_handle();
        scene.environment = ([white, white], 0.0);
        Pass {
            gfx,
            size,
            scene,
            text,
            overlay: Vec::new(),
            shadowed: Vec::new(),
            untracked_casters: false,
            sky: None,
            show_shadow_maps: false,
            overlay_on: false,
            error: None,
            environment: None,
            culled: 0,
            debug,
            ui,
            debug_depth_test: true,
            debug_scene: false,
        }
    }

    /// Draws `text` with the built-in font at pixel `(x, y)` from the top-left (`\n` starts a
    /// new line). All text of a frame is batched and drawn after the scene.
    pub fn draw_text(&mut self, text: &str, x: f32, y: f32, style: &TextStyle) {
        let font = self.gfx.builtin_font();
        self.draw_text_with(&font, text, x, y, style);
    }

    /// Draws `text` with `font` (see [`Pass::draw_text`]).
    pub fn draw_text_with(&mut self, font: &Font, text: &str, x: f32, y: f32, style: &TextStyle) {
        let solid = self.gfx.builtin_font().solid_uv();
        let mut boxes = std::mem::take(&mut self.text.boxes);
        font.layout_text(text, glam::Vec2::new(x, y), style, self.text.glyphs(font.id, font.binding), &mut boxes, solid);
        self.text.boxes = boxes;
    }

    /// Adds a line to the debug overlay (top-left, drawn last). It shows when the overlay is on:
    /// in a window by default, in debug mode (F3), or headless with `--overlay`.
    pub fn debug_text(&mut self, line: impl Into<String>) {
        self.overlay.push(line.into());
    }

    /// Whether the debug overlay is shown this frame.
    pub fn overlay_enabled(&self) -> bool {
        self.overlay_on
    }

    /// The camera for this frame's scene draws: its view-projection matrix and world position.
    pub fn set_camera(&mut self, view_projection: Mat4, position: Vec3) {
        self.scene.view_projection = view_projection;
        self.scene.camera_position = position;
    }

    /// Ambient light (sRGB) for this frame; default 0.1 grey.
    pub fn set_ambient(&mut self, color: Vec3) {
        self.scene.ambient = color;
    }

    /// Distance fog for this frame's scene draws (default: none). A fog with bad parameters
    /// (see [`Fog::check`]) draws none and fails the frame with the reason.
    pub fn set_fog(&mut self, fog: Fog) {
        match fog.check() {
            Ok(()) => self.scene.fog = fog.to_gpu(),
            Err(e) => {
                self.error.get_or_insert(e);
            }
        }
    }

    /// Lights this frame's metallic-roughness materials by `environment` as well (diffuse and
    /// specular image-based light, scaled by `intensity`, > 0), on top of the ambient colour
    /// and the lights. Phong materials are not changed. A bad intensity lights nothing by it and
    /// fails the frame with the reason.
    pub fn set_environment(&mut self, environment: &Arc<Environment>, intensity: f32) {
        if !(intensity.is_finite() && intensity > 0.0) {
            self.error
                .get_or_insert(crate::Error::InvalidArgument(format!("environment intensity {intensity} must be finite and above 0")));
            return;
        }
        self.scene.environment = (environment.handles(), intensity);
        self.environment = Some(environment.clone());
    }

    /// Counts `draws` the app's culling left out this frame, for the frame statistics
    /// ([`crate::scene::SceneGraph::draw`] does).
    pub fn count_culled(&mut self, draws: usize) {
        self.culled += draws as u64;
    }

    /// Maps this frame's lit colour through `tonemap` after scaling it by `exposure` (> 0; 1
    /// leaves it as lit). See [`crate::render::tonemap`]. A bad exposure maps nothing and fails
    /// the frame with the reason.
    pub fn set_tonemap(&mut self, tonemap: Tonemap, exposure: f32) {
        if !(exposure.is_finite() && exposure > 0.0) {
            self.error.get_or_insert(crate::Error::InvalidArgument(format!("tonemap exposure {exposure} must be finite and above 0")));
            return;
        }
        self.scene.tonemap = (tonemap.mode(), exposure);
    }

    /// Draws `sky` where this frame's scene leaves the background (after the opaque draws, at
    /// the far plane). A sky with bad colours draws none and fails the frame with the reason.
    pub fn set_sky(&mut self, sky: Sky) {
        match sky.check() {
            Ok(()) => self.sky = Some(sky),
            Err(e) => {
                self.error.get_or_insert(e);
            }
        }
    }

    /// Shows `view` this frame (see [`DebugView`]; in a window, F4 cycles them in debug mode).
    pub fn set_debug_view(&mut self, view: DebugView) {
        self.scene.debug_cascades = view == DebugView::ShadowCascades;
        self.show_shadow_maps = view == DebugView::ShadowMaps;
    }

    /// Adds a light for this frame (any number).
    pub fn add_light(&mut self, light: Light) {
        if self.debug_scene {
            self.debug_light(&light);
        }
        self.scene.lights.push(light.to_gpu());
    }

    /// Adds a light that casts shadows, made as `settings` say (see [`crate::render::shadow`]:
    /// at most [`MAX_SHADOWED_LIGHTS`](crate::backend::batch::MAX_SHADOWED_LIGHTS) per frame,
    /// the first ones added). Settings out of range add the light without shadows and fail
    /// the frame with the reason.
    pub fn add_shadowed_light(&mut self, light: Light, settings: ShadowSettings) {
        let index = self.scene.lights.len();
        if self.debug_scene {
            self.debug_light(&light);
        }
        self.scene.lights.push(light.to_gpu());
        match settings.check() {
            Ok(()) => self.shadowed.push(ShadowedLight { index, light, settings }),
            Err(e) => {
                self.error.get_or_insert(e);
            }
        }
    }

    /// Draws every triangle as lines (debug mode), this frame.
    pub fn set_wireframe(&mut self, on: bool) {
        self.scene.wireframe = on;
    }

    /// Draws `mesh` with `material` at `transform`. Draws of the same mesh and material are
    /// merged into one instanced draw when the pass finishes.
    pub fn draw_mesh(&mut self, mesh: &Mesh, material: &Material, transform: Mat4) {
        self.draw_mesh_tinted(mesh, material, transform, Vec4::ONE);
    }

    /// [`Pass::draw_mesh`] with this instance's colour multiplied by `tint` (sRGB, alpha): so
    /// many copies of one mesh and material in many colours are still one instanced draw.
    pub fn draw_mesh_tinted(&mut self, mesh: &Mesh, material: &Material, transform: Mat4, tint: Vec4) {
        // Linear here, once per instance, not per vertex or fragment in the shader.
        self.draw_mesh_linear(mesh, material, transform, crate::color::linear_rgba(tint));
    }

    /// [`Pass::draw_mesh_tinted`] with the tint already linear.
    pub(crate) fn draw_mesh_linear(&mut self, mesh: &Mesh, material: &Material, transform: Mat4, linear_tint: Vec4) {
        let blend = material.alpha == AlphaMode::Blend;
        let wireframe = self.scene.wireframe;
        let [diffuse_map, specular_map, wants_normal_map, emissive_map, occlusion_map] = material.maps;
        let normal_map = wants_normal_map && mesh.topology.is_triangles() && mesh.has_tangents();
        if wants_normal_map && mesh.topology.is_triangles() && !mesh.has_tangents() && self.error.is_none() {
            self.missing_tangents(mesh, material);
        }
        let gfx = self.gfx;
        // Only a draw that starts a group (or is blended) needs its header (this function runs
        // per instance: what only a group needs stays in here).
        let header = || DrawHeader {
            key: PipelineKey {
                mask: mesh.attribute_mask(),
                topology: mesh.topology,
                blend,
                cutout: matches!(material.alpha, AlphaMode::Mask(_)),
                double_sided: material.double_sided,
                wireframe,
                diffuse_map,
                specular_map,
                normal_map,
                emissive_map,
                occlusion_map,
                lit: material.lit,
                pbr: material.pbr,
            },
            vertex_buffer: mesh.vertices.raw_handle(),
            offsets: mesh.offsets,
            index_buffer: mesh.indices.raw_handle(),
            index_count: mesh.index_count,
            primitives: mesh.primitive_count,
            material: material.binding,
            point_size: if mesh.topology == crate::render::Topology::Points { gfx.clamp_point_size(mesh.point_size) } else { 1.0 },
        };
        let center = if blend { transform.transform_point3(mesh.bounds.map_or(Vec3::ZERO, |b| b.center())) } else { Vec3::ZERO };
        let instance = Instance::new(transform, linear_tint * material.diffuse);
        // Casters' world box, so that shadow views holding none are skipped.
        if material.lit && !blend && mesh.topology.is_triangles() {
            match (&mesh.bounds, self.shadowed.is_empty()) {
                (_, true) => self.untracked_casters = true,
                (Some(b), false) => {
                    let world = b.transformed(transform);
                    self.scene.add_caster(world.min, world.max, (mesh.id, material.id), &transform);
                }
                (None, false) => {}
            }
        }
        if self.debug_scene {
            self.debug_mesh_bounds(mesh, transform);
        }
        self.scene.push_lazy((material.id, mesh.id), blend, header, instance, center);
    }

    /// The error of a normal-mapped material drawn on a mesh without tangents (once a frame).
    #[cold]
    #[inline(never)]
    fn missing_tangents(&mut self, mesh: &Mesh, material: &Material) {
        self.error = Some(crate::Error::InvalidArgument(format!(
            "mesh {} has no tangents, which material {}'s normal map needs (drawn without it): call \
             MeshData::compute_tangents before Gfx::create_mesh (Model::from_mesh and OBJ loading do)",
            mesh.name, material.name
        )));
    }

    /// Debug mode's box around a drawn mesh (out of the per-instance path).
    #[cold]
    #[inline(never)]
    fn debug_mesh_bounds(&mut self, mesh: &Mesh, transform: Mat4) {
        if let Some(b) = &mesh.bounds {
            let world = b.transformed(transform);
            self.debug_bounds(world.min, world.max);
        }
    }

    /// Draws the collected batches. Called once when the frame's `render` returns.
    pub(crate) fn finish(mut self) -> crate::Result<()> {
        #[cfg(feature = "hot-reload")]
        self.draw_shader_errors();
        if self.overlay_on && !self.overlay.is_empty() {
            let lines = std::mem::take(&mut self.overlay).join("\n");
            let style = TextStyle { scale: 1, color: glam::Vec4::ONE, background: Some(glam::Vec4::new(0.0, 0.0, 0.0, 0.6)), padding: 3 };
            self.draw_text(&lines, 6.0, 6.0, &style);
        }
        shadow::plan(&mut self.scene, &self.shadowed, !self.untracked_casters);
        if self.show_shadow_maps {
            shadow::plan_insets(&mut self.scene, self.size);
        }
        self.scene.sky = self.sky.as_ref().map(|s| s.to_gpu(self.scene.view_projection));
        self.scene.sky_map = self.sky.as_ref().and_then(Sky::map_binding);
        self.debug.view_projection = self.scene.view_projection;
        let mut batches = self.take_all();
        let drawn = self.gfx.draw_batches(&mut batches, self.culled);
        self.gfx.recycle_batches(batches);
        match self.error.take() {
            Some(e) => drawn.and(Err(e)),
            None => drawn,
        }
    }

    /// Builds the pipelines of the draws collected so far, drawing nothing ([`Gfx::warm_up`]).
    pub(crate) fn warm(mut self) -> crate::Result<usize> {
        shadow::plan(&mut self.scene, &self.shadowed, !self.untracked_casters);
        let built = self.gfx.warm_batch(&mut self.scene);
        self.recycle();
        match self.error.take() {
            Some(e) => Err(e),
            None => built,
        }
    }

    /// Every failing shader edit's message at the bottom of the frame, shown whether or not the
    /// overlay is (`render::hot_reload`).
    #[cfg(feature = "hot-reload")]
    fn draw_shader_errors(&mut self) {
        let errors = self.gfx.shader_errors();
        if errors.is_empty() {
            return;
        }
        // Wrapped to the frame's width in the 8-pixel font, so the line numbers stay in view.
        let columns = ((self.size.0 as usize).saturating_sub(12) / 8).max(16);
        let wrapped: Vec<String> = errors
            .iter()
            .flat_map(|e| e.lines())
            .flat_map(|line| line.chars().collect::<Vec<_>>().chunks(columns).map(|c| c.iter().collect::<String>()).collect::<Vec<_>>())
            .collect();
        let text = wrapped.join("\n");
        let lines = wrapped.len() as f32;
        let style = TextStyle {
            scale: 1,
            color: glam::Vec4::new(1.0, 0.45, 0.4, 1.0),
            background: Some(glam::Vec4::new(0.0, 0.0, 0.0, 0.8)),
            padding: 3,
        };
        let y = self.size.1 as f32 - lines * 9.0 - 6.0;
        self.draw_text(&text, 6.0, y.max(0.0), &style);
    }

    fn take_all(&mut self) -> super::gfx::FrameBatches {
        super::gfx::FrameBatches {
            scene: std::mem::take(&mut self.scene),
            text: std::mem::take(&mut self.text),
            debug: std::mem::take(&mut self.debug),
            ui: std::mem::take(&mut self.ui),
        }
    }

    fn recycle(&mut self) {
        let batches = self.take_all();
        self.gfx.recycle_batches(batches);
    }

    /// The camera position set for this frame (the inspector shows it).
    #[cfg(feature = "ui")]
    pub(crate) fn camera_position(&self) -> glam::Vec3 {
        self.scene.camera_position
    }

    /// The graphics context (create resources mid-frame).
    pub fn gfx(&self) -> &Gfx {
        self.gfx
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Width divided by height.
    pub fn aspect(&self) -> f32 {
        self.size.0 as f32 / self.size.1.max(1) as f32
    }

    /// Draws `vertices` of `vertex_buffers` with `pipeline`.
    pub fn draw(&mut self, pipeline: &Pipeline, vertex_buffers: &[&Buffer], vertices: Range<u32>) {
        self.custom_draw(pipeline, vertex_buffers, None, vertices, &[]);
    }

    /// Draws with `pipeline` after pushing `constants` (a `#[repr(C)]` Pod struct matching the
    /// shader's push-constant block).
    pub fn draw_with<T: Pod>(&mut self, pipeline: &Pipeline, vertex_buffers: &[&Buffer], vertices: Range<u32>, constants: &T) {
        self.custom_draw(pipeline, vertex_buffers, None, vertices, bytemuck::bytes_of(constants));
    }

    /// Draws `indices` of `index_buffer` (u32) after pushing `constants`.
    pub fn draw_indexed<T: Pod>(
        &mut self,
        pipeline: &Pipeline,
        vertex_buffers: &[&Buffer],
        index_buffer: &Buffer,
        indices: Range<u32>,
        constants: &T,
    ) {
        self.custom_draw(pipeline, vertex_buffers, Some(index_buffer), indices, bytemuck::bytes_of(constants));
    }

    fn custom_draw(
        &mut self,
        pipeline: &Pipeline,
        vertex_buffers: &[&Buffer],
        index_buffer: Option<&Buffer>,
        range: Range<u32>,
        constants: &[u8],
    ) {
        // 16 is Vulkan's guaranteed minimum of vertex bindings; no allocation per draw.
        assert!(vertex_buffers.len() <= MAX_VERTEX_BUFFERS, "at most {MAX_VERTEX_BUFFERS} vertex buffers per draw");
        assert!(
            constants.len() as u32 <= pipeline.push_constant_size(),
            "pipeline {} declares {} bytes of push constants but {} were pushed: set PipelineDesc::push_constant_size",
            pipeline.name(),
            pipeline.push_constant_size(),
            constants.len()
        );
        let mut handles = [0u64; MAX_VERTEX_BUFFERS];
        for (slot, buffer) in handles.iter_mut().zip(vertex_buffers) {
            *slot = buffer.raw_handle();
        }
        let draw = CustomDraw {
            pipeline: &pipeline.gpu,
            vertex_buffers: &handles[..vertex_buffers.len()],
            index_buffer: index_buffer.map(Buffer::raw_handle),
            range,
            constants,
        };
        if let Err(e) = self.gfx.backend.draw(&draw) {
            self.error.get_or_insert(e);
        }
    }
}
