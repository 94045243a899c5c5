//! The scene batch on GL: the same shaders (`lit.vert`, `lit.frag` and their variants in their
//! GL form), the same batch as Vulkan ([`SceneBatch`]), the same instanced draws. Absent vertex
//! attributes read a constant generic value (what Vulkan's stride-0 default binding gives);
//! render state is set per draw from the same `PipelineKey::state`.

use std::collections::HashMap;

use glam::Vec4;
use glow::HasContext;

use super::program;
use super::shadow::GlShadows;
use super::state::{self, bind_texture};
use super::stream::Stream;
use super::target::Target;
use super::timing::FrameTimer;
use crate::backend::batch::{
    ABSENT_COLOR, ABSENT_NORMAL, ABSENT_UV, ATTRIBUTE_SIZES, GpuMark, GpuSky, INSTANCE_SIZE, LIGHT_SIZE, LightLayout, MAX_UNIFORM_LIGHTS,
    MaterialBinding, PipelineKey, PreparedDraw, SKY_STATE, SceneBatch, SceneSpecialization, TANGENT_LOCATION, TextureBinding,
    scene_specialization, shadow,
};
use crate::backend::desc::Topology;
use crate::backend::shader::specialize_gl;
use crate::error::{Error, Result};
use crate::shaders::builtin_gl;

/// GL bindings of the lit shaders' resources (`set × 8 + binding`, see `lucerna_build::gl`).
const FRAME_UNIFORMS: u32 = 0;
const UNIFORM_LIGHTS: u32 = 1;
const STORAGE_LIGHTS: u32 = 2;
const SHADOW_VIEWS: u32 = 3;
const MATERIAL_UNIFORMS: u32 = 8;
/// The material's maps (diffuse, specular, normal, emissive, occlusion) at units 9–13.
const FIRST_MAP_UNIT: u32 = 9;
/// The texture units of `shaders/include/ibl.glsl`'s environment atlas and split-sum table.
const ENVIRONMENT_UNITS: [u32; 2] = [5, 6];
/// Bytes of the lit shaders' uniform light block.
const UNIFORM_LIGHTS_SIZE: usize = MAX_UNIFORM_LIGHTS * LIGHT_SIZE as usize;
/// The vertex-buffer binding of the instance stream (locations 4–8).
const INSTANCE_BINDING: u32 = 4;
/// The points vertex stage's size attribute: a constant generic value per draw.
const POINT_SIZE_LOCATION: u32 = 9;
/// The vertex-buffer binding of a normal-mapped mesh's tangents (location 10).
const TANGENT_BINDING: u32 = 5;
/// The sky's cube map (`sky_cube.frag`, set 0 binding 0).
const SKY_MAP_UNIT: u32 = 0;

/// What selects a program: the fragment shader and its specialization (the pipeline key's
/// render state is set per draw instead).
type ProgramKey = ((&'static str, &'static str), SceneSpecialization);

pub(crate) struct GlScene {
    /// One linked program per shader variant, made at first use.
    programs: HashMap<ProgramKey, glow::Program>,
    vao: glow::VertexArray,
    frame_uniforms: Stream,
    uniform_lights: Stream,
    storage_lights: Stream,
    instances: Stream,
    shadow_views: Stream,
    shadows: GlShadows,
    /// The sky's programs, gradient and cube map (each made at first use), and its uniforms.
    sky: [Option<glow::Program>; 2],
    sky_uniforms: Stream,
    draws: Vec<PreparedDraw>,
    casters: Vec<PreparedDraw>,
}

impl GlScene {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let vao = gl.create_vertex_array().map_err(|e| Error::Gl(format!("glCreateVertexArray scene: {e}")))?;
            gl.bind_vertex_array(Some(vao));
            // Locations 0–3 (position, normal, colour, uv) each from their own binding.
            for (location, components) in [(0u32, 3), (1, 3), (2, 4), (3, 2)] {
                gl.vertex_attrib_format_f32(location, components, glow::FLOAT, false, 0);
                gl.vertex_attrib_binding(location, location);
            }
            // The instance: four matrix columns and the colour (locations 4–8).
            for column in 0..5u32 {
                gl.enable_vertex_attrib_array(4 + column);
                gl.vertex_attrib_format_f32(4 + column, 4, glow::FLOAT, false, column * 16);
                gl.vertex_attrib_binding(4 + column, INSTANCE_BINDING);
            }
            gl.vertex_binding_divisor(INSTANCE_BINDING, 1);
            gl.vertex_attrib_format_f32(TANGENT_LOCATION, 4, glow::FLOAT, false, 0);
            gl.vertex_attrib_binding(TANGENT_LOCATION, TANGENT_BINDING);
            gl.bind_vertex_array(None);
            Ok(GlScene {
                programs: HashMap::new(),
                vao,
                frame_uniforms: Stream::new(gl, "scene.frame uniforms", glow::UNIFORM_BUFFER)?,
                uniform_lights: Stream::new(gl, "scene.lights", glow::UNIFORM_BUFFER)?,
                storage_lights: Stream::new(gl, "scene.many lights", glow::SHADER_STORAGE_BUFFER)?,
                instances: Stream::new(gl, "scene.instances", glow::ARRAY_BUFFER)?,
                shadow_views: Stream::new(gl, "scene.shadow views", glow::UNIFORM_BUFFER)?,
                shadows: GlShadows::new(gl)?,
                sky: [None; 2],
                sky_uniforms: Stream::new(gl, "sky uniforms", glow::UNIFORM_BUFFER)?,
                draws: Vec::new(),
                casters: Vec::new(),
            })
        }
    }

    /// Draws the frame's scene into `target` (bound).
    ///
    /// # Safety
    /// `gl` is current on this thread; every name drawn with is alive until the frame's
    /// garbage collection.
    pub unsafe fn record(&mut self, gl: &glow::Context, frame: &mut SceneBatch, target: &Target, timer: Option<&FrameTimer>) -> Result<()> {
        if frame.is_empty() {
            return Ok(());
        }
        let total = frame.prepare(&mut self.draws);
        let lights = frame.light_layout();
        // SAFETY: the caller guarantees a current context; every name drawn with is alive
        // (deletion waits for the next frame's garbage collection).
        unsafe {
            self.frame_uniforms.upload(gl, bytemuck::bytes_of(&frame.uniforms()));
            // The whole uniform block is always bound (GL reads past a short buffer undefined).
            let light_bytes: &[u8] = bytemuck::cast_slice(&frame.lights);
            if lights.storage {
                self.storage_lights.upload(gl, light_bytes);
            } else {
                self.uniform_lights.fill(gl, UNIFORM_LIGHTS_SIZE, |out| {
                    out[..light_bytes.len()].copy_from_slice(light_bytes);
                    out[light_bytes.len()..].fill(0);
                })?;
            }
            self.instances.fill(gl, total * INSTANCE_SIZE as usize, |out| frame.write_instances(out))?;
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, FRAME_UNIFORMS, Some(self.frame_uniforms.buffer));
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, UNIFORM_LIGHTS, Some(self.uniform_lights.buffer));
            gl.bind_buffer_base(glow::SHADER_STORAGE_BUFFER, STORAGE_LIGHTS, Some(self.storage_lights.buffer));
            gl.bind_vertex_array(Some(self.vao));
            // The environment atlas and split-sum table (set 0, bindings 5 and 6: units 5, 6).
            bind_texture(gl, ENVIRONMENT_UNITS[0], frame.environment.0[0]);
            bind_texture(gl, ENVIRONMENT_UNITS[1], frame.environment.0[1]);
            if !frame.shadow_views.is_empty() {
                self.casters.clear();
                self.casters.extend(shadow::shadow_casters(&self.draws).copied());
                if let Some(timer) = timer {
                    timer.mark(gl, GpuMark::ShadowStart);
                }
                self.shadows.record(gl, (&frame.shadow_views, frame.shadow_signature), &self.casters, self.instances.buffer, target)?;
                if let Some(timer) = timer {
                    timer.mark(gl, GpuMark::ShadowEnd);
                }
                self.shadow_views.upload(gl, bytemuck::cast_slice(&shadow::gpu_shadow_views(&frame.shadow_views)));
                gl.bind_buffer_base(glow::UNIFORM_BUFFER, SHADOW_VIEWS, Some(self.shadow_views.buffer));
            }
            let mut bound: Option<(glow::Program, PipelineKey)> = None;
            let mut bound_material = None;
            let sky_at = frame.sky.map(|_| SceneBatch::sky_position(&self.draws));
            for i in 0..self.draws.len() {
                if sky_at == Some(i)
                    && let Some(sky) = &frame.sky
                {
                    self.record_sky(gl, sky, frame.sky_map)?;
                    bound = None;
                }
                let (item, first_instance, count) = self.draws[i];
                let program = self.program(gl, &item.key, &lights)?;
                if bound.map(|b| b.0) != Some(program) {
                    gl.use_program(Some(program));
                }
                if bound.map(|b| b.1) != Some(item.key) {
                    state::apply(gl, &item.key.state());
                }
                bound = Some((program, item.key));
                if bound_material != Some(item.material) {
                    bind_material(gl, item.material);
                    bound_material = Some(item.material);
                }
                let vertices = state::buffer(item.vertex_buffer);
                for (a, default) in DEFAULTS.iter().enumerate() {
                    let a = a as u32;
                    match item.offsets[a as usize] {
                        Some(offset) => {
                            gl.enable_vertex_attrib_array(a);
                            gl.bind_vertex_buffer(a, vertices, offset as i32, ATTRIBUTE_SIZES[a as usize] as i32);
                        }
                        None => {
                            gl.disable_vertex_attrib_array(a);
                            gl.vertex_attrib_4_f32(a, default.x, default.y, default.z, default.w);
                        }
                    }
                }
                let instance_offset = i32::try_from(u64::from(first_instance) * INSTANCE_SIZE)
                    .map_err(|_| Error::InvalidArgument("more than 2 GiB of instances in one frame".into()))?;
                gl.bind_vertex_buffer(INSTANCE_BINDING, Some(self.instances.buffer), instance_offset, INSTANCE_SIZE as i32);
                if item.key.topology == Topology::Points {
                    gl.vertex_attrib_1_f32(POINT_SIZE_LOCATION, item.point_size);
                }
                if item.key.normal_map {
                    // Keys ask for a normal map only where the mesh has tangents (render::Pass).
                    let offset = item.offsets[4].unwrap_or(0) as i32;
                    gl.enable_vertex_attrib_array(TANGENT_LOCATION);
                    gl.bind_vertex_buffer(TANGENT_BINDING, vertices, offset, ATTRIBUTE_SIZES[4] as i32);
                }
                gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, state::buffer(item.index_buffer));
                gl.draw_elements_instanced(state::mode(item.key.topology), item.index_count as i32, glow::UNSIGNED_INT, 0, count as i32);
            }
            if sky_at == Some(self.draws.len())
                && let Some(sky) = &frame.sky
            {
                self.record_sky(gl, sky, frame.sky_map)?;
            }
            if !frame.shadow_insets.is_empty() {
                self.shadows.draw_insets(gl, &frame.shadow_insets)?;
            }
            // Only normal-mapped programs read it: leave no array enabled on a buffer that may go.
            gl.disable_vertex_attrib_array(TANGENT_LOCATION);
            gl.bind_vertex_array(None);
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
        }
        Ok(())
    }

    /// Draws the sky: one triangle at the far plane, its colours through the push-constant
    /// block, its cube map (if it has one) at unit 0.
    ///
    /// # Safety
    /// `gl` is current; the scene's vertex array is bound.
    unsafe fn record_sky(&mut self, gl: &glow::Context, sky: &GpuSky, map: Option<TextureBinding>) -> Result<()> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let (slot, fragment) = if map.is_some() { (1, "sky_cube.frag") } else { (0, "sky.frag") };
            let program = match self.sky[slot] {
                Some(p) => p,
                None => {
                    let p = program::link(gl, "sky", ("sky.vert", builtin_gl("sky.vert")?), (fragment, builtin_gl(fragment)?))?;
                    self.sky[slot] = Some(p);
                    p
                }
            };
            gl.use_program(Some(program));
            if let Some(map) = map {
                state::bind_cube_texture(gl, SKY_MAP_UNIT, map.texture);
            }
            state::apply(gl, &SKY_STATE);
            self.sky_uniforms.upload(gl, bytemuck::bytes_of(sky));
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, super::PUSH_CONSTANT_BINDING, Some(self.sky_uniforms.buffer));
            gl.draw_arrays(glow::TRIANGLES, 0, 3);
        }
        Ok(())
    }

    /// Links, without drawing, the program of every draw in `frame` (`Backend::warm_scene`);
    /// returns how many were new.
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn warm(&mut self, gl: &glow::Context, frame: &mut SceneBatch) -> Result<usize> {
        frame.prepare(&mut self.draws);
        let lights = frame.light_layout();
        let before = self.programs.len();
        for i in 0..self.draws.len() {
            let key = self.draws[i].0.key;
            // SAFETY: the caller guarantees a current context.
            unsafe { self.program(gl, &key, &lights)? };
        }
        Ok(self.programs.len() - before)
    }

    /// Deletes every program linked from the built-in shaders (hot reload): each is linked
    /// again at its next use, from the shaders as they are then.
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn forget_programs(&mut self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context; GL keeps a deleted program alive
        // while the frame's commands still use it.
        unsafe {
            for (_, program) in self.programs.drain() {
                gl.delete_program(program);
            }
            for program in self.sky.iter_mut().filter_map(Option::take) {
                gl.delete_program(program);
            }
            self.shadows.forget_programs(gl);
        }
    }

    /// Programs linked so far.
    pub fn program_count(&self) -> usize {
        self.programs.len()
    }

    /// The program of `key`'s shader variant, linked at first use.
    ///
    /// # Safety
    /// `gl` is current on this thread.
    unsafe fn program(&mut self, gl: &glow::Context, key: &PipelineKey, lights: &LightLayout) -> Result<glow::Program> {
        let shaders = (key.vertex_shader(), key.fragment_shader());
        let id = (shaders, scene_specialization(key, lights));
        if let Some(&program) = self.programs.get(&id) {
            return Ok(program);
        }
        let vertex = specialize_gl(builtin_gl(shaders.0)?, &id.1);
        let fragment = specialize_gl(builtin_gl(shaders.1)?, &id.1);
        // SAFETY: the caller guarantees a current context.
        let program = unsafe { program::link(gl, &key.name(), (shaders.0, &vertex), (shaders.1, &fragment))? };
        self.programs.insert(id, program);
        Ok(program)
    }

    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; nothing uses
    /// them afterwards (call once).
    pub unsafe fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            for program in self.programs.values() {
                gl.delete_program(*program);
            }
            gl.delete_vertex_array(self.vao);
            self.frame_uniforms.destroy(gl);
            self.uniform_lights.destroy(gl);
            self.storage_lights.destroy(gl);
            self.instances.destroy(gl);
            self.shadow_views.destroy(gl);
            self.shadows.destroy(gl);
            self.sky_uniforms.destroy(gl);
            for p in self.sky.into_iter().flatten() {
                gl.delete_program(p);
            }
        }
    }
}

/// The generic value of each absent attribute (positions are never absent).
const DEFAULTS: [Vec4; 4] = [
    Vec4::W,
    Vec4::new(ABSENT_NORMAL.x, ABSENT_NORMAL.y, ABSENT_NORMAL.z, 1.0),
    ABSENT_COLOR,
    Vec4::new(ABSENT_UV.x, ABSENT_UV.y, 0.0, 1.0),
];

/// # Safety
/// `gl` is current on this thread; every name drawn with is alive until the frame's
/// garbage collection.
pub(crate) unsafe fn bind_material(gl: &glow::Context, material: MaterialBinding) {
    // SAFETY: the caller guarantees a current context; the names are alive this frame.
    unsafe {
        gl.bind_buffer_base(glow::UNIFORM_BUFFER, MATERIAL_UNIFORMS, state::buffer(material.uniforms));
        for (unit, map) in (FIRST_MAP_UNIT..).zip(material.maps) {
            bind_texture(gl, unit, map);
        }
    }
}
