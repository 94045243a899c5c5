//! `Pass`: the draw calls of one frame, recorded into the frame's command buffer.

use std::ops::Range;

use ash::vk;
use bytemuck::Pod;

use glam::{Mat4, Vec3};

use super::gfx::{Core, Gfx};
use super::light::Light;
use super::material::{AlphaMode, Material};
use super::mesh::Mesh;
use super::mesh_data::Topology;
use super::resources::{Buffer, Pipeline};
use super::scene::{DrawHeader, PipelineKey, SceneFrame, topology_code};
use super::text::{Font, TextFrame, TextStyle};
use crate::backend::vulkan::{Device, FrameTarget};

/// Vertex buffers one draw may bind.
pub const MAX_VERTEX_BUFFERS: usize = 16;

/// Raw access to the frame being recorded, for users who record Vulkan commands themselves.
/// Rendering is active (dynamic rendering, viewport flipped to +Y up, scissor full).
pub struct RawFrame<'a> {
    /// The backend device (`device.raw` is the `ash::Device`).
    pub device: &'a Device,
    /// The command buffer, recording.
    pub command_buffer: vk::CommandBuffer,
    /// The colour image frames end up in, its view, format and size.
    pub target: &'a FrameTarget,
    /// Samples per pixel of the attachments (pipelines must match).
    pub samples: vk::SampleCountFlags,
}

/// Records draws into the current frame. Obtained through the app layer's `Frame`.
pub struct Pass<'a> {
    gfx: &'a Gfx,
    cmd: vk::CommandBuffer,
    target: FrameTarget,
    bound: vk::Pipeline,
    scene: SceneFrame,
    text: TextFrame,
    font: Option<std::sync::Arc<Font>>,
    overlay: Vec<String>,
    pub(crate) overlay_on: bool,
    text_error: Option<crate::Error>,
}

impl<'a> Pass<'a> {
    pub(crate) fn new(gfx: &'a Gfx, cmd: vk::CommandBuffer, target: FrameTarget) -> Self {
        Pass {
            gfx,
            cmd,
            target,
            bound: vk::Pipeline::null(),
            scene: gfx.take_scene_frame(),
            text: gfx.take_text_frame(),
            font: None,
            overlay: Vec::new(),
            overlay_on: false,
            text_error: None,
        }
    }

    /// Draws `text` with the built-in font at pixel `(x, y)` from the top-left (`\n` starts a
    /// new line). All text of a frame is batched and drawn after the scene.
    pub fn draw_text(&mut self, text: &str, x: f32, y: f32, style: &TextStyle) {
        if self.font.is_none() {
            match self.gfx.builtin_font() {
                Ok(f) => self.font = Some(f),
                Err(e) => {
                    self.text_error.get_or_insert(e);
                    return;
                }
            }
        }
        if let Some(font) = self.font.clone() {
            self.draw_text_with(&font, text, x, y, style);
        }
    }

    /// Draws `text` with `font` (see [`Pass::draw_text`]).
    pub fn draw_text_with(&mut self, font: &Font, text: &str, x: f32, y: f32, style: &TextStyle) {
        let solid = match &self.font {
            Some(f) => f.solid_uv(),
            None => match self.gfx.builtin_font() {
                Ok(f) => {
                    let uv = f.solid_uv();
                    self.font = Some(f);
                    uv
                }
                Err(e) => {
                    self.text_error.get_or_insert(e);
                    return;
                }
            },
        };
        let mut boxes = std::mem::take(&mut self.text.boxes);
        font.layout_text(text, glam::Vec2::new(x, y), style, self.text.batch(font), &mut boxes, solid);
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

    /// Adds a light for this frame (any number).
    pub fn add_light(&mut self, light: Light) {
        self.scene.lights.push(light.to_gpu());
    }

    /// Draws every triangle as lines (debug mode), this frame.
    pub fn set_wireframe(&mut self, on: bool) {
        self.scene.wireframe = on;
    }

    /// Draws `mesh` with `material` at `transform`. Draws of the same mesh and material are
    /// merged into one instanced draw when the pass finishes.
    pub fn draw_mesh(&mut self, mesh: &Mesh, material: &Material, transform: Mat4) {
        let blend = material.alpha == AlphaMode::Blend;
        let key = PipelineKey {
            mask: mesh.attribute_mask(),
            topology: topology_code(mesh.topology),
            blend,
            cutout: matches!(material.alpha, AlphaMode::Mask(_)),
            double_sided: material.double_sided,
            wireframe: self.scene.wireframe,
        };
        let header = DrawHeader {
            key,
            vertex_buffer: mesh.vertices.raw_handle(),
            offsets: mesh.offsets,
            index_buffer: mesh.indices.raw_handle(),
            index_count: mesh.index_count,
            material: material.binding,
        };
        let point_size = if let Topology::Points { size } = mesh.topology { size } else { 1.0 };
        let center = if blend { transform.transform_point3(mesh.bounds.map_or(Vec3::ZERO, |b| b.center())) } else { Vec3::ZERO };
        self.scene.push(header, (material.id, mesh.id), transform, point_size, center);
    }

    /// Records the collected scene draws. Called once when the frame's `render` returns.
    pub(crate) fn finish(mut self) -> crate::Result<()> {
        let result = self.gfx.record_scene(self.cmd, &mut self.scene);
        self.gfx.recycle_scene_frame(std::mem::take(&mut self.scene));
        if self.overlay_on && !self.overlay.is_empty() {
            let lines = std::mem::take(&mut self.overlay).join("\n");
            let style = TextStyle { scale: 1, color: glam::Vec4::ONE, background: Some(glam::Vec4::new(0.0, 0.0, 0.0, 0.6)), padding: 3 };
            self.draw_text(&lines, 6.0, 6.0, &style);
        }
        let text = self.gfx.record_text(self.cmd, self.target.extent, &self.text);
        self.gfx.recycle_text_frame(std::mem::take(&mut self.text));
        match self.text_error.take() {
            Some(e) => result.and(Err(e)),
            None => result.and(text),
        }
    }

    /// The graphics context (create resources mid-frame).
    pub fn gfx(&self) -> &Gfx {
        self.gfx
    }

    /// Size of the target in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.target.extent.width, self.target.extent.height)
    }

    /// Width divided by height.
    pub fn aspect(&self) -> f32 {
        self.target.extent.width as f32 / self.target.extent.height.max(1) as f32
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
            "pipeline {} declares {} bytes of push constants but {} were pushed: set GraphicsPipelineDesc::push_constant_size",
            pipeline.name(),
            pipeline.push_constant_size(),
            constants.len()
        );
        match &self.gfx.core {
            Core::Vulkan(v) => {
                let raw = &v.device().raw;
                self.bind(raw, pipeline, vertex_buffers);
                // SAFETY: cmd is recording inside rendering; the buffers outlive the frame (deferred destruction).
                unsafe {
                    if !constants.is_empty() {
                        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
                        raw.cmd_push_constants(self.cmd, pipeline.layout(), stages, 0, constants);
                    }
                    match index_buffer {
                        Some(indices) => {
                            raw.cmd_bind_index_buffer(self.cmd, indices.handle(), 0, vk::IndexType::UINT32);
                            raw.cmd_draw_indexed(self.cmd, range.len() as u32, 1, range.start, 0, 0);
                        }
                        None => raw.cmd_draw(self.cmd, range.len() as u32, 1, range.start, 0),
                    }
                }
            }
            #[cfg(feature = "opengl")]
            Core::Gl(g) => g.draw_custom(pipeline, vertex_buffers, index_buffer, range, constants),
        }
    }

    /// Raw Vulkan access to this frame (the escape hatch); `None` on the GL backend. Bind what
    /// you need: afterwards the pass assumes nothing about the bound state and rebinds on its next draw.
    pub fn raw(&mut self) -> Option<RawFrame<'_>> {
        self.bound = vk::Pipeline::null();
        let device = self.gfx.device()?;
        Some(RawFrame { device, command_buffer: self.cmd, target: &self.target, samples: self.gfx.samples() })
    }

    fn bind(&mut self, raw: &ash::Device, pipeline: &Pipeline, vertex_buffers: &[&Buffer]) {
        if self.bound != pipeline.handle() {
            unsafe { raw.cmd_bind_pipeline(self.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle()) };
            self.bound = pipeline.handle();
        }
        if !vertex_buffers.is_empty() {
            let mut handles = [vk::Buffer::null(); MAX_VERTEX_BUFFERS];
            for (slot, buffer) in handles.iter_mut().zip(vertex_buffers) {
                *slot = buffer.handle();
            }
            let n = vertex_buffers.len();
            unsafe { raw.cmd_bind_vertex_buffers(self.cmd, 0, &handles[..n], &[0; MAX_VERTEX_BUFFERS][..n]) };
        }
    }
}
