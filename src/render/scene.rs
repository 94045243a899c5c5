//! The scene renderer: meshes drawn with materials under a camera and lights.
//!
//! Draws are collected during `render` and recorded when the frame's pass finishes: opaque and
//! cut-out draws grouped by pipeline, material and mesh, each group one instanced draw (model
//! matrices in a per-frame instance buffer, read by the vertex stage only); blended draws after
//! them, back to front. Per-frame data (camera, ambient, lights in a storage buffer: no fixed
//! light cap) lives in one buffer set per frame in flight.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, UVec4, Vec3, Vec4};

use super::binding::MaterialBinding;
use super::light::GpuLight;
use super::mesh::{ABSENT_COLOR, ABSENT_NORMAL, ABSENT_UV, ATTRIBUTE_SIZES};
use super::mesh_data::Topology;
use super::shaders::builtin;
use super::texture::Texture;
use crate::backend::vulkan::descriptor::{PooledSet, create_set_layout};
use crate::backend::vulkan::{
    Blend, BufferDesc, Device, FRAMES_IN_FLIGHT, Garbage, GraphicsPipelineDesc, MemoryIntent, RawBuffer, RawPipeline, VertexAttribute,
    VertexLayout,
};
use crate::error::{Error, Result};

/// Per-frame uniforms (`shaders/include/frame.glsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct FrameUniforms {
    view_projection: Mat4,
    camera_position: Vec4,
    ambient: Vec4,
    counts: UVec4,
}

/// Size of [`FrameUniforms`] in bytes.
pub(crate) const FRAME_UNIFORMS_SIZE: u64 = std::mem::size_of::<FrameUniforms>() as u64;

/// Per-instance data (`shaders/lit.vert`, locations 4–8): 80 bytes.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Instance {
    model: Mat4,
    params: Vec4,
}

pub(crate) const INSTANCE_SIZE: u64 = std::mem::size_of::<Instance>() as u64;
const LIGHT_SIZE: u64 = std::mem::size_of::<GpuLight>() as u64;

/// What selects a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct PipelineKey {
    pub mask: u8,
    pub topology: u8,
    pub blend: bool,
    pub cutout: bool,
    pub double_sided: bool,
    pub wireframe: bool,
}

/// What one draw of a mesh with a material needs, as copies of handles (the resources outlive
/// the frame through deferred destruction, so no borrow is held). Buffers are the backend's
/// handles as numbers (`Buffer::raw_handle`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct DrawHeader {
    pub key: PipelineKey,
    pub vertex_buffer: u64,
    pub offsets: [Option<u64>; 4],
    pub index_buffer: u64,
    pub index_count: u32,
    pub material: MaterialBinding,
}

/// One instanced draw of a frame: its header, first instance and instance count.
pub(crate) type PreparedDraw = (DrawHeader, u32, u32);

/// Draws of one mesh with one material under one pipeline: one instanced draw.
#[derive(Debug, Clone)]
struct Group {
    header: DrawHeader,
    instances: Vec<Instance>,
}

/// (pipeline key, material id, mesh id): what makes draws mergeable.
type GroupId = (PipelineKey, u64, u64);

/// The scene state of one frame, filled by the pass. Opaque and cut-out draws are grouped as
/// they arrive (no sort, one copy of each matrix); blended ones are kept apart for sorting.
/// Its allocations are reused frame after frame.
#[derive(Debug, Clone)]
pub(crate) struct SceneFrame {
    groups: Vec<Group>,
    group_index: HashMap<GroupId, usize>,
    last: Option<(GroupId, usize)>,
    blended: Vec<(DrawHeader, Instance, f32)>,
    pub lights: Vec<GpuLight>,
    pub view_projection: Mat4,
    pub camera_position: Vec3,
    pub ambient: Vec3,
    pub wireframe: bool,
}

impl Default for SceneFrame {
    fn default() -> Self {
        SceneFrame {
            groups: Vec::new(),
            group_index: HashMap::new(),
            last: None,
            blended: Vec::new(),
            lights: Vec::new(),
            view_projection: Mat4::IDENTITY,
            camera_position: Vec3::ZERO,
            ambient: Vec3::splat(0.1),
            wireframe: false,
        }
    }
}

impl SceneFrame {
    /// Queues one draw. `center` is the mesh's world-space centre (for sorting blended draws).
    pub fn push(&mut self, header: DrawHeader, ids: (u64, u64), transform: Mat4, point_size: f32, center: Vec3) {
        let instance = Instance { model: transform, params: Vec4::new(point_size, 0.0, 0.0, 0.0) };
        if header.key.blend {
            let distance = center.distance_squared(self.camera_position);
            self.blended.push((header, instance, distance));
            return;
        }
        let id = (header.key, ids.0, ids.1);
        let index = match self.last {
            Some((last, i)) if last == id => i,
            _ => {
                let next = self.groups.len();
                let i = *self.group_index.entry(id).or_insert(next);
                if i == next {
                    self.groups.push(Group { header, instances: Vec::new() });
                }
                self.last = Some((id, i));
                i
            }
        };
        self.groups[index].instances.push(instance);
    }

    /// Empties the frame for reuse, keeping its allocations.
    pub fn clear(&mut self) {
        self.groups.clear();
        self.group_index.clear();
        self.last = None;
        self.blended.clear();
        self.lights.clear();
        let defaults = SceneFrame::default();
        (self.view_projection, self.camera_position, self.ambient, self.wireframe) =
            (defaults.view_projection, defaults.camera_position, defaults.ambient, defaults.wireframe);
    }

    pub fn is_empty(&self) -> bool {
        self.groups.is_empty() && self.blended.is_empty()
    }

    /// Sorts blended draws back to front and lists the frame's draws: opaque groups in arrival
    /// order, then blended ones, with their ranges in the instance stream ([`Self::write_instances`]).
    pub fn prepare(&mut self, draws: &mut Vec<PreparedDraw>) -> usize {
        self.blended.sort_by(|a, b| b.2.total_cmp(&a.2));
        draws.clear();
        let mut first = 0u32;
        for g in &self.groups {
            draws.push((g.header, first, g.instances.len() as u32));
            first += g.instances.len() as u32;
        }
        for (header, _, _) in &self.blended {
            draws.push((*header, first, 1));
            first += 1;
        }
        first as usize
    }

    /// Writes every instance, in [`Self::prepare`] order, into `out` (at least `count × INSTANCE_SIZE` bytes).
    pub fn write_instances(&self, out: &mut [u8]) {
        let mut offset = 0;
        let mut put = |bytes: &[u8]| {
            out[offset..offset + bytes.len()].copy_from_slice(bytes);
            offset += bytes.len();
        };
        for g in &self.groups {
            put(bytemuck::cast_slice(&g.instances));
        }
        for (_, instance, _) in &self.blended {
            put(bytemuck::bytes_of(instance));
        }
    }

    /// The frame's uniform block.
    pub fn uniforms(&self) -> FrameUniforms {
        FrameUniforms {
            view_projection: self.view_projection,
            camera_position: self.camera_position.extend(1.0),
            ambient: super::light::linear_rgb(self.ambient).extend(1.0),
            counts: UVec4::new(self.lights.len() as u32, 0, 0, 0),
        }
    }
}

struct Slot {
    uniforms: RawBuffer,
    lights: RawBuffer,
    light_capacity: u64,
    instances: RawBuffer,
    instance_capacity: u64,
    set: PooledSet,
}

pub(crate) struct SceneRenderer {
    device: Arc<Device>,
    pub frame_layout: vk::DescriptorSetLayout,
    pub material_layout: vk::DescriptorSetLayout,
    pipelines: HashMap<PipelineKey, RawPipeline>,
    defaults: RawBuffer,
    pub white: Arc<Texture>,
    slots: Vec<Slot>,
    color_format: vk::Format,
    samples: vk::SampleCountFlags,
    /// The last frame's draw list (its allocation is reused).
    draws: Vec<PreparedDraw>,
}

/// Default attribute values for meshes that lack them: normal +Y, white, uv 0.
const DEFAULT_OFFSETS: [u64; 4] = [0, 0, 12, 28];

impl SceneRenderer {
    pub fn new(device: Arc<Device>, color_format: vk::Format, samples: vk::SampleCountFlags, white: Texture) -> Result<Self> {
        let vf = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let f = vk::ShaderStageFlags::FRAGMENT;
        let frame_layout = create_set_layout(
            &device,
            "scene.frame layout",
            &[(0, vk::DescriptorType::UNIFORM_BUFFER, vf), (1, vk::DescriptorType::STORAGE_BUFFER, f)],
        )?;
        let material_layout = create_set_layout(
            &device,
            "scene.material layout",
            &[
                (0, vk::DescriptorType::UNIFORM_BUFFER, f),
                (1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
                (2, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
            ],
        )?;
        let mut defaults = Vec::new();
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_NORMAL));
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_COLOR));
        defaults.extend_from_slice(bytemuck::bytes_of(&ABSENT_UV));
        let defaults = device.create_buffer_with_data("scene.default attributes", vk::BufferUsageFlags::VERTEX_BUFFER, &defaults)?;
        let mut renderer = SceneRenderer {
            device: device.clone(),
            frame_layout,
            material_layout,
            pipelines: HashMap::new(),
            defaults,
            white: Arc::new(white),
            slots: Vec::new(),
            color_format,
            samples,
            draws: Vec::new(),
        };
        for i in 0..FRAMES_IN_FLIGHT {
            let slot = renderer.create_slot(i, 16, 1024)?;
            renderer.slots.push(slot);
        }
        Ok(renderer)
    }

    fn create_slot(&self, i: usize, lights: u64, instances: u64) -> Result<Slot> {
        let d = &self.device;
        let upload = |name: &str, size: u64, usage| d.create_buffer(&BufferDesc { name, size, usage, intent: MemoryIntent::Upload });
        let uniforms = upload(&format!("scene.frame {i}.uniforms"), 256, vk::BufferUsageFlags::UNIFORM_BUFFER)?;
        let light_buf = upload(&format!("scene.frame {i}.lights"), lights * LIGHT_SIZE, vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let instance_buf = upload(&format!("scene.frame {i}.instances"), instances * INSTANCE_SIZE, vk::BufferUsageFlags::VERTEX_BUFFER)?;
        let set =
            d.descriptors.lock().unwrap_or_else(|e| e.into_inner()).allocate(d, self.frame_layout, &format!("scene.frame {i}.set"))?;
        let slot = Slot { uniforms, lights: light_buf, light_capacity: lights, instances: instance_buf, instance_capacity: instances, set };
        self.write_frame_set(&slot);
        Ok(slot)
    }

    fn write_frame_set(&self, slot: &Slot) {
        let ubo = [vk::DescriptorBufferInfo { buffer: slot.uniforms.handle, offset: 0, range: FRAME_UNIFORMS_SIZE }];
        let ssbo = [vk::DescriptorBufferInfo { buffer: slot.lights.handle, offset: 0, range: vk::WHOLE_SIZE }];
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&ubo),
            vk::WriteDescriptorSet::default()
                .dst_set(slot.set.set)
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&ssbo),
        ];
        // SAFETY: the set is not in use (its frame's fence was waited, or it is new).
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
    }

    fn pipeline(&mut self, key: PipelineKey) -> Result<&RawPipeline> {
        if !self.pipelines.contains_key(&key) {
            let pipeline = self.create_pipeline(key)?;
            self.pipelines.insert(key, pipeline);
        }
        self.pipelines.get(&key).ok_or_else(|| Error::InvalidArgument("pipeline cache".into()))
    }

    fn create_pipeline(&self, key: PipelineKey) -> Result<RawPipeline> {
        let stride = |slot: usize| if key.mask & (1 << slot) != 0 { ATTRIBUTE_SIZES[slot] } else { 0 };
        let attr = |location: u32, format: vk::Format| VertexAttribute { location, binding: location, format, offset: 0 };
        let mut attributes = vec![
            attr(0, vk::Format::R32G32B32_SFLOAT),
            attr(1, vk::Format::R32G32B32_SFLOAT),
            attr(2, vk::Format::R32G32B32A32_SFLOAT),
            attr(3, vk::Format::R32G32_SFLOAT),
        ];
        for column in 0..5u32 {
            attributes.push(VertexAttribute {
                location: 4 + column,
                binding: 4,
                format: vk::Format::R32G32B32A32_SFLOAT,
                offset: column * 16,
            });
        }
        let layout = VertexLayout {
            strides: vec![ATTRIBUTE_SIZES[0], stride(1), stride(2), stride(3), INSTANCE_SIZE as u32],
            instance_bindings: vec![4],
            attributes,
        };
        let (topology, restart) = match key.topology {
            1 => (vk::PrimitiveTopology::TRIANGLE_STRIP, true),
            2 => (vk::PrimitiveTopology::LINE_LIST, false),
            3 => (vk::PrimitiveTopology::POINT_LIST, false),
            _ => (vk::PrimitiveTopology::TRIANGLE_LIST, false),
        };
        let triangles = key.topology <= 1;
        let name = format!(
            "scene.lit mask{:04b} topo{} blend{} ds{} wire{}",
            key.mask, key.topology, key.blend as u8, key.double_sided as u8, key.wireframe as u8
        );
        let layouts = [self.frame_layout, self.material_layout];
        self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
            name: &name,
            vertex_spirv: builtin("lit.vert")?,
            fragment_spirv: builtin(if key.cutout { "lit_mask.frag" } else { "lit.frag" })?,
            vertex_gl: None,
            fragment_gl: None,
            vertex_layout: layout,
            topology,
            primitive_restart: restart,
            polygon_mode: if key.wireframe && triangles && self.device.features.fill_mode_non_solid {
                vk::PolygonMode::LINE
            } else {
                vk::PolygonMode::FILL
            },
            cull_mode: if key.double_sided || !triangles || key.wireframe { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK },
            depth_test: true,
            depth_write: !key.blend,
            blend: if key.blend { Blend::Alpha } else { Blend::Opaque },
            push_constant_size: 0,
            set_layouts: &layouts,
            color_format: self.color_format,
            depth_format: crate::backend::vulkan::DEPTH_FORMAT,
            samples: self.samples,
        })
    }

    /// Records the frame's scene draws into `cmd` (inside rendering). `slot` is the frame-in-flight index.
    pub fn record(&mut self, cmd: vk::CommandBuffer, slot_index: usize, frame: &mut SceneFrame) -> Result<()> {
        if frame.is_empty() {
            return Ok(());
        }
        let mut draws = std::mem::take(&mut self.draws);
        let total = frame.prepare(&mut draws);
        self.upload_frame_data(slot_index, frame, total)?;

        let device = self.device.clone();
        let raw = &device.raw;
        let frame_set = self.slots[slot_index].set.set;
        let instance_buffer = self.slots[slot_index].instances.handle;
        let defaults = self.defaults.handle;
        let (mut bound_pipeline, mut bound_material) = (vk::Pipeline::null(), vk::DescriptorSet::null());
        for &(item, first_instance, count) in &draws {
            let pipeline = self.pipeline(item.key)?;
            let (handle, layout) = (pipeline.handle, pipeline.layout);
            #[allow(irrefutable_let_patterns)] // one variant without the opengl feature
            let MaterialBinding::Vulkan(material_set) = item.material else { continue };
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
                let mut buffers = [defaults; 5];
                let mut offsets = [0u64; 5];
                for a in 0..4 {
                    match item.offsets[a] {
                        Some(o) => {
                            buffers[a] = vk::Buffer::from_raw(item.vertex_buffer);
                            offsets[a] = o;
                        }
                        None => offsets[a] = DEFAULT_OFFSETS[a],
                    }
                }
                buffers[4] = instance_buffer;
                raw.cmd_bind_vertex_buffers(cmd, 0, &buffers, &offsets);
                raw.cmd_bind_index_buffer(cmd, vk::Buffer::from_raw(item.index_buffer), 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, item.index_count, count, 0, 0, first_instance);
            }
        }
        self.draws = draws;
        Ok(())
    }

    fn upload_frame_data(&mut self, slot_index: usize, frame: &SceneFrame, instance_count: usize) -> Result<()> {
        let need_lights = (frame.lights.len() as u64).max(1);
        let need_instances = (instance_count as u64).max(1);
        let slot = &self.slots[slot_index];
        if need_lights > slot.light_capacity || need_instances > slot.instance_capacity {
            let lights = need_lights.max(slot.light_capacity).next_power_of_two();
            let inst = need_instances.max(slot.instance_capacity).next_power_of_two();
            let fresh = self.create_slot(slot_index, lights, inst)?;
            let old = std::mem::replace(&mut self.slots[slot_index], fresh);
            for b in [old.uniforms, old.lights, old.instances] {
                self.device.defer_destroy(Garbage::Buffer(b));
            }
            self.device.defer_destroy(Garbage::DescriptorSet(old.set));
        }
        let slot = &mut self.slots[slot_index];
        write(&mut slot.uniforms, 0, bytemuck::bytes_of(&frame.uniforms()))?;
        write(&mut slot.lights, 0, bytemuck::cast_slice(&frame.lights))?;
        // Instances straight into the mapped buffer: groups in order, then blended back to front.
        match slot.instances.mapped_mut() {
            Some(mapped) => frame.write_instances(mapped),
            None => return Err(Error::InvalidArgument(format!("{}: not host-visible", slot.instances.name))),
        }
        Ok(())
    }
}

fn write(buffer: &mut RawBuffer, offset: usize, bytes: &[u8]) -> Result<()> {
    match buffer.mapped_mut() {
        Some(mapped) => {
            mapped[offset..offset + bytes.len()].copy_from_slice(bytes);
            Ok(())
        }
        None => Err(Error::InvalidArgument(format!("{}: not host-visible", buffer.name))),
    }
}

impl Drop for SceneRenderer {
    fn drop(&mut self) {
        // Gfx idles the device before dropping its scene renderer.
        let device = self.device.clone();
        unsafe {
            for (_, p) in self.pipelines.drain() {
                device.destroy_pipeline(p);
            }
            for slot in self.slots.drain(..) {
                device.destroy_buffer(slot.uniforms);
                device.destroy_buffer(slot.lights);
                device.destroy_buffer(slot.instances);
                device.defer_destroy(Garbage::DescriptorSet(slot.set));
            }
            let defaults = std::mem::replace(&mut self.defaults, placeholder_buffer());
            device.destroy_buffer(defaults);
            device.raw.destroy_descriptor_set_layout(self.frame_layout, None);
            device.raw.destroy_descriptor_set_layout(self.material_layout, None);
        }
    }
}

fn placeholder_buffer() -> RawBuffer {
    RawBuffer::placeholder()
}

/// Topology as a pipeline-key number.
pub(crate) fn topology_code(t: Topology) -> u8 {
    match t {
        Topology::Triangles => 0,
        Topology::TriangleStrip => 1,
        Topology::Lines => 2,
        Topology::Points { .. } => 3,
    }
}
