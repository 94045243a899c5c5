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
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, UVec4, Vec3, Vec4};

use super::light::GpuLight;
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

/// Per-instance data (`shaders/lit.vert`, locations 4–8): 80 bytes.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Instance {
    model: Mat4,
    params: Vec4,
}

const INSTANCE_SIZE: u64 = std::mem::size_of::<Instance>() as u64;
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

/// One queued draw: copies of the handles it needs (the resources outlive the frame through
/// deferred destruction, so no borrow is held).
#[derive(Debug, Clone, Copy)]
pub(crate) struct DrawItem {
    pub key: PipelineKey,
    pub mesh_id: u64,
    pub material_id: u64,
    pub vertex_buffer: vk::Buffer,
    pub offsets: [Option<u64>; 4],
    pub index_buffer: vk::Buffer,
    pub index_count: u32,
    pub material_set: vk::DescriptorSet,
    pub transform: Mat4,
    pub point_size: f32,
    pub center: Vec3,
}

/// The scene state of one frame, filled by the pass.
#[derive(Debug, Clone)]
pub(crate) struct SceneFrame {
    pub draws: Vec<DrawItem>,
    pub lights: Vec<GpuLight>,
    pub view_projection: Mat4,
    pub camera_position: Vec3,
    pub ambient: Vec3,
    pub wireframe: bool,
}

impl Default for SceneFrame {
    fn default() -> Self {
        SceneFrame {
            draws: Vec::new(),
            lights: Vec::new(),
            view_projection: Mat4::IDENTITY,
            camera_position: Vec3::ZERO,
            ambient: Vec3::splat(0.1),
            wireframe: false,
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
        defaults.extend_from_slice(bytemuck::bytes_of(&Vec3::Y));
        defaults.extend_from_slice(bytemuck::bytes_of(&Vec4::ONE));
        defaults.extend_from_slice(bytemuck::bytes_of(&glam::Vec2::ZERO));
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
        let ubo =
            [vk::DescriptorBufferInfo { buffer: slot.uniforms.handle, offset: 0, range: std::mem::size_of::<FrameUniforms>() as u64 }];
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
        let stride = |slot: u8, size: u32| if key.mask & (1 << slot) != 0 { size } else { 0 };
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
            strides: vec![12, stride(1, 12), stride(2, 16), stride(3, 8), INSTANCE_SIZE as u32],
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
    pub fn record(&mut self, cmd: vk::CommandBuffer, slot_index: usize, frame: &SceneFrame) -> Result<()> {
        if frame.draws.is_empty() {
            return Ok(());
        }
        // Opaque first, grouped; blended after, back to front.
        let eye = frame.camera_position;
        let (mut opaque, mut blended): (Vec<&DrawItem>, Vec<&DrawItem>) = frame.draws.iter().partition(|d| !d.key.blend);
        // Grouped for instancing; order within a group does not matter for opaque draws.
        // (Sorting front to back by distance as well cost 1 ms of CPU per 10k draws for ~5 % fps.)
        opaque.sort_unstable_by_key(|d| (d.key, d.material_id, d.mesh_id));
        blended.sort_by(|a, b| b.center.distance_squared(eye).total_cmp(&a.center.distance_squared(eye)));
        let mut groups: Vec<(&DrawItem, u32, u32)> = Vec::new(); // (first item, first instance, count)
        let mut instances: Vec<Instance> = Vec::with_capacity(frame.draws.len());
        for d in opaque {
            match groups.last_mut() {
                Some((first, _, count)) if first.key == d.key && first.material_id == d.material_id && first.mesh_id == d.mesh_id => {
                    *count += 1
                }
                _ => groups.push((d, instances.len() as u32, 1)),
            }
            instances.push(Instance { model: d.transform, params: Vec4::new(d.point_size, 0.0, 0.0, 0.0) });
        }
        for d in blended {
            groups.push((d, instances.len() as u32, 1));
            instances.push(Instance { model: d.transform, params: Vec4::new(d.point_size, 0.0, 0.0, 0.0) });
        }
        self.upload_frame_data(slot_index, frame, &instances)?;

        let device = self.device.clone();
        let raw = &device.raw;
        let frame_set = self.slots[slot_index].set.set;
        let instance_buffer = self.slots[slot_index].instances.handle;
        let defaults = self.defaults.handle;
        let (mut bound_pipeline, mut bound_material) = (vk::Pipeline::null(), vk::DescriptorSet::null());
        for (item, first_instance, count) in groups {
            let pipeline = self.pipeline(item.key)?;
            let (handle, layout) = (pipeline.handle, pipeline.layout);
            // SAFETY: cmd is recording inside rendering; every handle is kept alive by deferred destruction.
            unsafe {
                if handle != bound_pipeline {
                    raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, handle);
                    raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &[frame_set, item.material_set], &[]);
                    bound_pipeline = handle;
                    bound_material = item.material_set;
                } else if item.material_set != bound_material {
                    raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 1, &[item.material_set], &[]);
                    bound_material = item.material_set;
                }
                let mut buffers = [defaults; 5];
                let mut offsets = [0u64; 5];
                for a in 0..4 {
                    match item.offsets[a] {
                        Some(o) => {
                            buffers[a] = item.vertex_buffer;
                            offsets[a] = o;
                        }
                        None => offsets[a] = DEFAULT_OFFSETS[a],
                    }
                }
                buffers[4] = instance_buffer;
                raw.cmd_bind_vertex_buffers(cmd, 0, &buffers, &offsets);
                raw.cmd_bind_index_buffer(cmd, item.index_buffer, 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, item.index_count, count, 0, 0, first_instance);
            }
        }
        Ok(())
    }

    fn upload_frame_data(&mut self, slot_index: usize, frame: &SceneFrame, instances: &[Instance]) -> Result<()> {
        let need_lights = (frame.lights.len() as u64).max(1);
        let need_instances = (instances.len() as u64).max(1);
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
        let uniforms = FrameUniforms {
            view_projection: frame.view_projection,
            camera_position: frame.camera_position.extend(1.0),
            ambient: super::light::linear_rgb(frame.ambient).extend(1.0),
            counts: UVec4::new(frame.lights.len() as u32, 0, 0, 0),
        };
        write(&mut slot.uniforms, bytemuck::bytes_of(&uniforms))?;
        write(&mut slot.lights, bytemuck::cast_slice(&frame.lights))?;
        write(&mut slot.instances, bytemuck::cast_slice(instances))
    }
}

fn write(buffer: &mut RawBuffer, bytes: &[u8]) -> Result<()> {
    let name = buffer.name.clone();
    let mapped = buffer.mapped_mut().ok_or_else(|| Error::InvalidArgument(format!("{name}: not host-visible")))?;
    mapped[..bytes.len()].copy_from_slice(bytes);
    Ok(())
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
