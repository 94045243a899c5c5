//! The scene batch on Vulkan: the lit shaders' pipelines (one per [`PipelineKey`] and
//! [`LightLayout`], made at first use), the frame set (uniforms, lights in a uniform block or,
//! past [`MAX_UNIFORM_LIGHTS`], a storage buffer) and the instance stream of each frame in
//! flight, and the recording of the batch's instanced draws.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

use super::map::TargetFormat;
use super::shadow::ShadowRenderer;
use crate::backend::batch::{
    ABSENT_COLOR, ABSENT_NORMAL, ABSENT_UV, ATTRIBUTE_SIZES, FRAME_UNIFORMS_SIZE, GpuSky, INSET_STATE, INSTANCE_SIZE, InstanceArena,
    LIGHT_SIZE, LightLayout, MAX_UNIFORM_LIGHTS, MaterialBinding, PipelineKey, PreparedDraw, SHADOW_VIEWS_SIZE, SKY_STATE, SceneBatch,
    ShadowInset, TANGENT_LOCATION, TextureBinding, TextureHandle, scene_specialization, shadow,
};
use crate::backend::desc::{Topology, VertexAttribute, VertexFormat, VertexLayout};
use crate::backend::vulkan::descriptor::PooledSet;
use crate::backend::vulkan::{
    BufferDesc, Device, FRAMES_IN_FLIGHT, GraphicsPipelineDesc, MemoryIntent, Owned, RawBuffer, RawImage, RawPipeline,
};
use crate::error::{Error, Result};
use crate::shaders::builtin;

/// One frame in flight's buffers and the set binding them.
struct Slot {
    uniforms: Owned<RawBuffer>,
    uniform_lights: Owned<RawBuffer>,
    storage_lights: Owned<RawBuffer>,
    storage_capacity: u64,
    instances: Owned<RawBuffer>,
    instance_capacity: u64,
    shadow_views: Owned<RawBuffer>,
    /// The shadow array view the set binds (re-pointed when the array grows).
    shadow_image: vk::ImageView,
    /// The environment atlas and split-sum table the set binds (bindings 5 and 6; written
    /// before the slot's first draw, re-pointed when the frame's environment changes).
    environment: [TextureHandle; 2],
    set: Owned<PooledSet>,
    /// The shadow-map insets' set (`DebugView::ShadowMaps`, made at first use) and the array
    /// view it binds.
    inset_set: Option<(Owned<PooledSet>, vk::ImageView)>,
}

/// Bytes of the lit shaders' uniform light block (all of it is bound, whatever the frame uses).
const UNIFORM_LIGHTS_SIZE: u64 = MAX_UNIFORM_LIGHTS as u64 * LIGHT_SIZE;

/// The vertex binding of a point draw's size: one `f32` read by every vertex (stride 0),
/// written after the frame's instances.
const POINT_SIZE_BINDING: u32 = 5;

/// The vertex binding of a normal-mapped mesh's tangent stream (its own buffer's).
const TANGENT_BINDING: u32 = 6;

/// Where each absent attribute's default sits in the defaults buffer (normal +Y, white, uv 0).
const DEFAULT_OFFSETS: [u64; 4] = [0, 0, 12, 28];

pub(crate) struct SceneRenderer {
    device: Arc<Device>,
    frame_layout: vk::DescriptorSetLayout,
    /// The lit shaders' set 1 (material uniforms, diffuse and specular maps).
    pub material_layout: vk::DescriptorSetLayout,
    pipelines: HashMap<(PipelineKey, LightLayout), Owned<RawPipeline>>,
    defaults: Owned<RawBuffer>,
    slots: Vec<Slot>,
    target: TargetFormat,
    /// The last frame's draw list (its allocation is reused).
    draws: Vec<PreparedDraw>,
    /// The frame's shadow casters (reused likewise).
    casters: Vec<PreparedDraw>,
    /// The shadow-map insets' pipeline and sampler (no comparison), made at first use.
    insets: Option<(Owned<RawPipeline>, Owned<vk::Sampler>)>,
    /// The sky's pipelines, gradient and cube map, each made at first use.
    sky: [Option<Owned<RawPipeline>>; 2],
    /// The cube-map sky's set layout: one sampled texture, as the text atlas's (whose sets
    /// `Backend::create_atlas_binding` makes: identically defined layouts are compatible).
    sky_map_layout: vk::DescriptorSetLayout,
    shadows: ShadowRenderer,
    /// A white 1×1 texture bound where a batch names no environment texture (one recorded
    /// without the render layer, whose frames always name some): set 0 must be complete.
    fallback: (Owned<RawImage>, Owned<vk::Sampler>),
}

impl SceneRenderer {
    pub fn new(device: Arc<Device>, target: TargetFormat) -> Result<Self> {
        let vf = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let f = vk::ShaderStageFlags::FRAGMENT;
        let frame_layout = device.create_set_layout(
            "scene.frame layout",
            &[
                (0, vk::DescriptorType::UNIFORM_BUFFER, vf),
                (1, vk::DescriptorType::UNIFORM_BUFFER, f),
                (2, vk::DescriptorType::STORAGE_BUFFER, f),
                (3, vk::DescriptorType::UNIFORM_BUFFER, f),
                (4, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (5, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (6, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
            ],
        )?;
        let material_layout = device.create_set_layout(
            "scene.material layout",
            &[
                (0, vk::DescriptorType::UNIFORM_BUFFER, f),
                (1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (2, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (3, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (4, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (5, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
            ],
        )?;
        let mut defaults = Vec::new();
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_NORMAL));
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_COLOR));
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_UV));
        let defaults = device.create_buffer_with_data("scene.default attributes", vk::BufferUsageFlags::VERTEX_BUFFER, &defaults)?;
        let shadows = ShadowRenderer::new(device.clone(), material_layout)?;
        let sky_map_layout = device.create_set_layout("sky.map layout", &[(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f)])?;
        let fallback = (
            Owned::new(&device, device.create_texture("scene.fallback texture", 1, 1, &[255; 4], false, false)?),
            Owned::new(&device, device.create_sampler("scene.fallback sampler", true, vk::SamplerAddressMode::CLAMP_TO_EDGE, 1)?),
        );
        let mut renderer = SceneRenderer {
            fallback,
            defaults: Owned::new(&device, defaults),
            device,
            frame_layout,
            material_layout,
            pipelines: HashMap::new(),
            slots: Vec::new(),
            target,
            draws: Vec::new(),
            casters: Vec::new(),
            sky: [None, None],
            insets: None,
            sky_map_layout,
            shadows,
        };
        for i in 0..FRAMES_IN_FLIGHT {
            let slot = renderer.create_slot(i, 16, 1024)?;
            renderer.slots.push(slot);
        }
        Ok(renderer)
    }

    fn create_slot(&self, i: usize, lights: u64, instances: u64) -> Result<Slot> {
        let d = &self.device;
        let upload = |name: &str, size: u64, usage| -> Result<Owned<RawBuffer>> {
            Ok(Owned::new(d, d.create_buffer(&BufferDesc { name, size, usage, intent: MemoryIntent::Upload })?))
        };
        let uniforms = upload(&format!("scene.frame {i}.uniforms"), 256, vk::BufferUsageFlags::UNIFORM_BUFFER)?;
        let uniform_lights = upload(&format!("scene.frame {i}.lights"), UNIFORM_LIGHTS_SIZE, vk::BufferUsageFlags::UNIFORM_BUFFER)?;
        let storage_lights = upload(&format!("scene.frame {i}.many lights"), lights * LIGHT_SIZE, vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let instance_buf = upload(&format!("scene.frame {i}.instances"), instances * INSTANCE_SIZE, vk::BufferUsageFlags::VERTEX_BUFFER)?;
        let shadow_views = upload(&format!("scene.frame {i}.shadow views"), SHADOW_VIEWS_SIZE, vk::BufferUsageFlags::UNIFORM_BUFFER)?;
        let set = Owned::new(d, d.allocate_set(self.frame_layout, &format!("scene.frame {i}.set"))?);
        let mut slot = Slot {
            uniforms,
            uniform_lights,
            storage_lights,
            storage_capacity: lights,
            instances: instance_buf,
            instance_capacity: instances,
            shadow_views,
            shadow_image: vk::ImageView::null(),
            environment: [TextureHandle::default(); 2],
            set,
            inset_set: None,
        };
        self.write_frame_set(&slot);
        write_shadow_binding(&self.device, self.shadows.binding(), &mut slot);
        Ok(slot)
    }

    fn write_frame_set(&self, slot: &Slot) {
        let ubo = [vk::DescriptorBufferInfo { buffer: slot.uniforms.handle, offset: 0, range: FRAME_UNIFORMS_SIZE }];
        let lights = [vk::DescriptorBufferInfo { buffer: slot.uniform_lights.handle, offset: 0, range: UNIFORM_LIGHTS_SIZE }];
        let ssbo = [vk::DescriptorBufferInfo { buffer: slot.storage_lights.handle, offset: 0, range: vk::WHOLE_SIZE }];
        let views = [vk::DescriptorBufferInfo { buffer: slot.shadow_views.handle, offset: 0, range: SHADOW_VIEWS_SIZE }];
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&ubo),
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&lights),
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(2)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&ssbo),
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(3)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&views),
        ];
        // SAFETY: the set is not in use (its frame's fence was waited, or it is new).
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
    }

    /// A material's descriptor set: its uniform block (binding 0) and its maps (1–5).
    pub fn material_set(&self, name: &str, material: &MaterialBinding) -> Result<Owned<PooledSet>> {
        let set = Owned::new(&self.device, self.device.allocate_set(self.material_layout, &format!("{name}.set"))?);
        let buffer_info = [vk::DescriptorBufferInfo { buffer: vk::Buffer::from_raw(material.uniforms), offset: 0, range: vk::WHOLE_SIZE }];
        let images = material.maps.map(|t| {
            [vk::DescriptorImageInfo {
                sampler: vk::Sampler::from_raw(t.sampler),
                image_view: vk::ImageView::from_raw(t.image),
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            }]
        });
        let mut writes = vec![
            vk::WriteDescriptorSet::default()
                .dst_set(set.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&buffer_info),
        ];
        for (binding, image) in (1..).zip(&images) {
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_set(set.set)
                    .dst_binding(binding)
                    .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                    .image_info(image),
            );
        }
        // SAFETY: the set is new and unused.
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
        Ok(set)
    }

    fn pipeline(&mut self, key: PipelineKey, lights: LightLayout) -> Result<&RawPipeline> {
        if !self.pipelines.contains_key(&(key, lights)) {
            let pipeline = self.create_pipeline(key, lights)?;
            self.pipelines.insert((key, lights), Owned::new(&self.device, pipeline));
        }
        self.pipelines.get(&(key, lights)).map(|p| &**p).ok_or_else(|| Error::InvalidArgument("pipeline cache".into()))
    }

    fn create_pipeline(&self, key: PipelineKey, lights: LightLayout) -> Result<RawPipeline> {
        let stride = |slot: usize| if key.mask & (1 << slot) != 0 { ATTRIBUTE_SIZES[slot] } else { 0 };
        let attr = |location: u32, format: VertexFormat| VertexAttribute { location, binding: location, format, offset: 0 };
        let mut attributes = vec![
            attr(0, VertexFormat::Float32x3),
            attr(1, VertexFormat::Float32x3),
            attr(2, VertexFormat::Float32x4),
            attr(3, VertexFormat::Float32x2),
        ];
        // The instance: four matrix columns and the colour (locations 4–8).
        for column in 0..5u32 {
            attributes.push(VertexAttribute { location: 4 + column, binding: 4, format: VertexFormat::Float32x4, offset: column * 16 });
        }
        let mut strides = vec![ATTRIBUTE_SIZES[0], stride(1), stride(2), stride(3), INSTANCE_SIZE as u32];
        if key.topology == Topology::Points {
            attributes.push(VertexAttribute { location: 9, binding: POINT_SIZE_BINDING, format: VertexFormat::Float32, offset: 0 });
            strides.push(0);
        } else if key.normal_map {
            let binding = TANGENT_BINDING;
            attributes.push(VertexAttribute { location: TANGENT_LOCATION, binding, format: VertexFormat::Float32x4, offset: 0 });
            strides.extend([0, ATTRIBUTE_SIZES[4]]); // binding 5 (the point size) unused
        }
        let vertex_layout = VertexLayout { strides, instance_bindings: vec![4], attributes };
        let name = key.name();
        let layouts = [self.frame_layout, self.material_layout];
        let specialization = scene_specialization(&key, &lights);
        self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
            name: &name,
            vertex_spirv: builtin(key.vertex_shader())?,
            fragment_spirv: builtin(key.fragment_shader())?,
            vertex_layout,
            state: key.state(),
            push_constant_size: 0,
            specialization: &specialization,
            set_layouts: &layouts,
            color_format: self.target.color,
            samples: self.target.samples,
            ..Default::default()
        })
    }

    /// Creates, without recording anything, the pipeline of every draw in `batch`
    /// (`Backend::warm_scene`); returns how many were new.
    pub fn warm(&mut self, batch: &mut SceneBatch) -> Result<usize> {
        let mut draws = std::mem::take(&mut self.draws);
        batch.prepare(&mut draws);
        let lights = batch.light_layout();
        let before = self.pipelines.len();
        let built = draws.iter().try_for_each(|&(item, _, _)| self.pipeline(item.key, lights).map(drop));
        self.draws = draws;
        built.map(|()| self.pipelines.len() - before)
    }

    /// Forgets every pipeline made from the built-in shaders (hot reload): each is made again
    /// at its next use, from the shaders as they are then. The old ones are released once the
    /// frames using them have finished.
    pub fn forget_pipelines(&mut self) {
        self.pipelines.clear();
        self.sky = [None, None];
        self.insets = None;
        self.shadows.forget_pipelines();
    }

    /// Pipelines created so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// Records the frame's scene draws into `cmd` (inside rendering). `slot_index` is the
    /// frame-in-flight index; `timing` its timestamp queries (the shadow commands mark theirs).
    pub fn record(
        &mut self,
        cmd: vk::CommandBuffer,
        slot_index: usize,
        batch: &mut SceneBatch,
        timing: Option<(vk::QueryPool, u32)>,
    ) -> Result<()> {
        self.shadows.timing = timing;
        if batch.is_empty() {
            return Ok(());
        }
        let mut draws = std::mem::take(&mut self.draws);
        let total = batch.prepare(&mut draws);
        let lights = batch.light_layout();
        self.upload_frame_data(slot_index, batch, &draws, total)?;
        let fallback = TextureHandle { image: self.fallback.0.view.as_raw(), sampler: self.fallback.1.as_raw() };
        let environment = batch.environment.0.map(|t| if t.image == 0 { fallback } else { t });
        if self.slots[slot_index].environment != environment {
            write_environment_binding(&self.device, environment, &mut self.slots[slot_index]);
        }
        if !batch.shadow_views.is_empty() {
            self.record_shadows(slot_index, batch, &draws)?;
        }

        let device = self.device.clone();
        let raw = &device.raw;
        let frame_set = self.slots[slot_index].set.set;
        let instance_buffer = self.slots[slot_index].instances.handle;
        let defaults = self.defaults.handle;
        let mut point_size_offset = total as u64 * INSTANCE_SIZE;
        let (mut bound_pipeline, mut bound_material) = (vk::Pipeline::null(), vk::DescriptorSet::null());
        let sky_at = batch.sky.map(|_| SceneBatch::sky_position(&draws));
        for (i, &(item, first_instance, count)) in draws.iter().enumerate() {
            if sky_at == Some(i)
                && let Some(sky) = &batch.sky
            {
                self.record_sky(cmd, sky, batch.sky_map)?;
                bound_pipeline = vk::Pipeline::null();
            }
            let pipeline = self.pipeline(item.key, lights)?;
            let (handle, layout) = (pipeline.handle, pipeline.layout);
            let material_set = vk::DescriptorSet::from_raw(item.material.set);
            // SAFETY: cmd is recording inside rendering; every handle is kept alive by deferred destruction.
            unsafe {
                if handle != bound_pipeline {
                    raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, handle);
                    raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &[frame_set, material_set], &[]);
                    bound_pipeline = handle;
                    bound_material = material_set;
                } else if material_set != bound_material {
                    raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 1, &[material_set], &[]);
                    bound_material = material_set;
                }
                let (attributes, attribute_offsets) = attribute_buffers(&item, defaults);
                let mut buffers = [defaults; 7];
                let mut offsets = [0u64; 7];
                buffers[..4].copy_from_slice(&attributes);
                offsets[..4].copy_from_slice(&attribute_offsets);
                buffers[4] = instance_buffer;
                if item.key.topology == Topology::Points {
                    // Where `upload_frame_data` wrote this draw's size, in the same order.
                    buffers[5] = instance_buffer;
                    offsets[5] = point_size_offset;
                    point_size_offset += 4;
                }
                if item.key.normal_map {
                    // Keys ask for a normal map only where the mesh has tangents (render::Pass).
                    buffers[TANGENT_BINDING as usize] = vk::Buffer::from_raw(item.vertex_buffer);
                    offsets[TANGENT_BINDING as usize] = item.offsets[4].unwrap_or(0);
                }
                raw.cmd_bind_vertex_buffers(cmd, 0, &buffers, &offsets);
                raw.cmd_bind_index_buffer(cmd, vk::Buffer::from_raw(item.index_buffer), 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, item.index_count, count, 0, 0, first_instance);
            }
        }
        if sky_at == Some(draws.len())
            && let Some(sky) = &batch.sky
        {
            self.record_sky(cmd, sky, batch.sky_map)?;
        }
        self.draws = draws;
        if !batch.shadow_insets.is_empty() {
            self.record_insets(cmd, slot_index, &batch.shadow_insets)?;
        }
        Ok(())
    }

    /// Draws the shadow maps small over the frame (`DebugView::ShadowMaps`): the array through
    /// a sampler without comparison, one quad per inset.
    fn record_insets(&mut self, cmd: vk::CommandBuffer, slot_index: usize, insets: &[ShadowInset]) -> Result<()> {
        if self.insets.is_none() {
            let layouts = [self.sky_map_layout];
            let pipeline = self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
                name: "shadow insets",
                vertex_spirv: builtin("shadow_inset.vert")?,
                fragment_spirv: builtin("shadow_inset.frag")?,
                state: INSET_STATE,
                push_constant_size: std::mem::size_of::<ShadowInset>() as u32,
                set_layouts: &layouts,
                color_format: self.target.color,
                samples: self.target.samples,
                ..Default::default()
            })?;
            let pipeline = Owned::new(&self.device, pipeline);
            let sampler = self.device.create_sampler("shadow insets.sampler", false, vk::SamplerAddressMode::CLAMP_TO_EDGE, 1)?;
            self.insets = Some((pipeline, Owned::new(&self.device, sampler)));
        }
        let Some((pipeline, sampler)) = &self.insets else { return Ok(()) };
        let view = self.shadows.binding().image_view;
        let slot = &mut self.slots[slot_index];
        if slot.inset_set.as_ref().is_none_or(|(_, bound)| *bound != view) {
            // The slot's previous frame has finished (its fence was waited): its set is free.
            let set = match slot.inset_set.take() {
                Some((set, _)) => set,
                None => Owned::new(&self.device, self.device.allocate_set(self.sky_map_layout, "shadow insets.set")?),
            };
            let image =
                [vk::DescriptorImageInfo { sampler: **sampler, image_view: view, image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL }];
            let write = vk::WriteDescriptorSet::default()
                .dst_set(set.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(&image);
            // SAFETY: the set is not in use by any pending frame (see above).
            unsafe { self.device.raw.update_descriptor_sets(&[write], &[]) };
            slot.inset_set = Some((set, view));
        }
        let Some((set, _)) = &slot.inset_set else { return Ok(()) };
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; the array is in the shader-read layout
        // (the shadow commands, submitted first, left it so) and outlives the frame.
        unsafe {
            raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
            raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.layout, 0, &[set.set], &[]);
            let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
            for inset in insets {
                raw.cmd_push_constants(cmd, pipeline.layout, stages, 0, bytemuck::bytes_of(inset));
                raw.cmd_draw(cmd, 4, 1, 0, 0);
            }
        }
        Ok(())
    }

    /// Draws the sky (one triangle at the far plane, its own pipeline made at first use), with
    /// its cube map's set when it has one.
    fn record_sky(&mut self, cmd: vk::CommandBuffer, sky: &GpuSky, map: Option<TextureBinding>) -> Result<()> {
        let slot = usize::from(map.is_some());
        if self.sky[slot].is_none() {
            let layouts = [self.sky_map_layout];
            let pipeline = self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
                name: if map.is_some() { "sky.cube map" } else { "sky" },
                vertex_spirv: builtin("sky.vert")?,
                fragment_spirv: builtin(if map.is_some() { "sky_cube.frag" } else { "sky.frag" })?,
                state: SKY_STATE,
                push_constant_size: std::mem::size_of::<GpuSky>() as u32,
                set_layouts: if map.is_some() { &layouts } else { &[] },
                color_format: self.target.color,
                samples: self.target.samples,
                ..Default::default()
            })?;
            self.sky[slot] = Some(Owned::new(&self.device, pipeline));
        }
        let Some(pipeline) = &self.sky[slot] else { return Ok(()) };
        let raw = &self.device.raw;
        // SAFETY: cmd is recording inside rendering; the pipeline and the cube map's set outlive
        // the frame (deferred destruction).
        unsafe {
            raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
            if let Some(map) = map {
                let set = vk::DescriptorSet::from_raw(map.set);
                raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.layout, 0, &[set], &[]);
            }
            let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
            raw.cmd_push_constants(cmd, pipeline.layout, stages, 0, bytemuck::bytes_of(sky));
            raw.cmd_draw(cmd, 3, 1, 0, 0);
        }
        Ok(())
    }

    /// Records the frame's shadow views (their own commands, submitted first) and points the
    /// slot's set at the shadow array they drew into.
    fn record_shadows(&mut self, slot_index: usize, batch: &SceneBatch, draws: &[PreparedDraw]) -> Result<()> {
        let mut casters = std::mem::take(&mut self.casters);
        casters.clear();
        casters.extend(shadow::shadow_casters(draws).copied());
        let instances = self.slots[slot_index].instances.handle;
        let defaults = self.defaults.handle;
        let recorded = self
            .shadows
            .record(slot_index, (&batch.shadow_views, batch.shadow_signature), &casters, instances, |d| attribute_buffers(&d.0, defaults));
        self.casters = casters;
        recorded?;
        write(&mut self.slots[slot_index].shadow_views, bytemuck::cast_slice(&shadow::gpu_shadow_views(&batch.shadow_views)))?;
        let binding = self.shadows.binding();
        if self.slots[slot_index].shadow_image != binding.image_view {
            write_shadow_binding(&self.device, binding, &mut self.slots[slot_index]);
        }
        Ok(())
    }

    /// This frame's shadow commands, if it has any (submitted before the frame's own).
    pub fn take_shadow_commands(&mut self, slot_index: usize) -> Option<vk::CommandBuffer> {
        self.shadows.take_commands(slot_index)
    }

    /// The instance stream of frame slot `slot_index` as an arena for the frame's scene batch.
    /// The caller is inside that slot's frame: its fence has been waited.
    pub fn instance_arena(&mut self, slot_index: usize) -> Option<InstanceArena> {
        let mapped = self.slots.get_mut(slot_index)?.instances.mapped_mut()?;
        // SAFETY: the GPU is done with the slot (its fence was waited) and it is handed out once
        // per frame; the buffer stays mapped until this frame's `upload_frame_data`, which
        // takes the arena's instances over before it replaces the buffer.
        unsafe { InstanceArena::new(mapped.as_mut_ptr(), mapped.len()) }
    }

    /// Writes the frame's uniforms, lights, instances (after those the batch wrote into the
    /// arena) and, after the instances, the size of each point draw in draw order.
    fn upload_frame_data(&mut self, slot_index: usize, batch: &SceneBatch, draws: &[PreparedDraw], instance_count: usize) -> Result<()> {
        let many = batch.lights.len() > MAX_UNIFORM_LIGHTS;
        let need_lights = if many { batch.lights.len() as u64 } else { 1 };
        let point_sizes = draws.iter().filter(|(h, _, _)| h.key.topology == Topology::Points).map(|(h, _, _)| h.point_size);
        let instance_bytes = instance_count as u64 * INSTANCE_SIZE;
        let need_instances = (instance_bytes + point_sizes.clone().count() as u64 * 4).div_ceil(INSTANCE_SIZE).max(1);
        let slot = &mut self.slots[slot_index];
        let in_arena = match batch.arena() {
            Some(arena) if slot.instances.mapped_mut().map(|m| m.as_ptr()) != Some(arena.base()) => {
                return Err(Error::InvalidArgument(format!("{}: the scene batch wrote into another frame's stream", slot.instances.name)));
            }
            Some(arena) => arena.len() * INSTANCE_SIZE as usize,
            None => 0,
        };
        if need_lights > slot.storage_capacity || need_instances > slot.instance_capacity {
            let lights = need_lights.max(slot.storage_capacity).next_power_of_two();
            let inst = need_instances.max(slot.instance_capacity).next_power_of_two();
            let fresh = self.create_slot(slot_index, lights, inst)?;
            // The old slot's buffers and set are deferred: the frame before may still read them.
            let mut old = std::mem::replace(&mut self.slots[slot_index], fresh);
            // What the batch wrote into the old stream moves with it.
            if let (Some(from), Some(to)) = (old.instances.mapped_mut(), self.slots[slot_index].instances.mapped_mut()) {
                to[..in_arena].copy_from_slice(&from[..in_arena]);
            }
        }
        let slot = &mut self.slots[slot_index];
        write(&mut slot.uniforms, bytemuck::bytes_of(&batch.uniforms()))?;
        let lights = if many { &mut slot.storage_lights } else { &mut slot.uniform_lights };
        write(lights, bytemuck::cast_slice(&batch.lights))?;
        // Instances straight into the mapped buffer: groups in order, then blended back to front.
        match slot.instances.mapped_mut() {
            Some(mapped) => {
                batch.write_instances(mapped);
                let sizes = mapped[instance_bytes as usize..].chunks_exact_mut(4);
                for (out, size) in sizes.zip(point_sizes) {
                    out.copy_from_slice(&size.to_ne_bytes());
                }
            }
            None => return Err(Error::InvalidArgument(format!("{}: not host-visible", slot.instances.name))),
        }
        Ok(())
    }
}

/// Points a slot's set at the shadow array `binding`. The set is not in use (its frame's
/// fence was waited, or it is new) and not yet bound this frame.
fn write_shadow_binding(device: &Device, binding: vk::DescriptorImageInfo, slot: &mut Slot) {
    let image = [binding];
    let write = vk::WriteDescriptorSet::default()
        .dst_set(slot.set.set)
        .dst_binding(4)
        .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
        .image_info(&image);
    // SAFETY: see above.
    unsafe { device.raw.update_descriptor_sets(&[write], &[]) };
    slot.shadow_image = binding.image_view;
}

/// Points a slot's set at the frame's environment textures (bindings 5 and 6); the set is not
/// in use (its frame's fence was waited, or it is new) and not yet bound this frame.
fn write_environment_binding(device: &Device, textures: [TextureHandle; 2], slot: &mut Slot) {
    let images = textures.map(|t| {
        [vk::DescriptorImageInfo {
            sampler: vk::Sampler::from_raw(t.sampler),
            image_view: vk::ImageView::from_raw(t.image),
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }]
    });
    let writes = [5, 6].map(|binding| {
        vk::WriteDescriptorSet::default()
            .dst_set(slot.set.set)
            .dst_binding(binding)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&images[binding as usize - 5])
    });
    // SAFETY: see above.
    unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
    slot.environment = textures;
}

/// The vertex buffers and offsets of a draw's four attribute streams (absent ones read the
/// defaults buffer with stride 0).
fn attribute_buffers(item: &crate::backend::batch::DrawHeader, defaults: vk::Buffer) -> ([vk::Buffer; 4], [u64; 4]) {
    let mut buffers = [defaults; 4];
    let mut offsets = [0u64; 4];
    for a in 0..4 {
        match item.offsets[a] {
            Some(o) => {
                buffers[a] = vk::Buffer::from_raw(item.vertex_buffer);
                offsets[a] = o;
            }
            None => offsets[a] = DEFAULT_OFFSETS[a],
        }
    }
    (buffers, offsets)
}

fn write(buffer: &mut RawBuffer, bytes: &[u8]) -> Result<()> {
    match buffer.mapped_mut() {
        Some(mapped) => {
            mapped[..bytes.len()].copy_from_slice(bytes);
            Ok(())
        }
        None => Err(Error::InvalidArgument(format!("{}: not host-visible", buffer.name))),
    }
}

impl Drop for SceneRenderer {
    fn drop(&mut self) {
        // The pipelines, buffers and sets are `Owned` (deferred); the layouts may go now: sets
        // made from them stay valid, and none is written after the renderer is gone.
        // SAFETY: no pipeline is created from them after this.
        unsafe {
            self.device.raw.destroy_descriptor_set_layout(self.frame_layout, None);
            self.device.raw.destroy_descriptor_set_layout(self.material_layout, None);
            self.device.raw.destroy_descriptor_set_layout(self.sky_map_layout, None);
        }
    }
}
