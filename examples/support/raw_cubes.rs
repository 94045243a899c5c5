//! The bench's baseline for `cubes-*` and `terrain-256`: the same lit mesh as the engine scene,
//! drawn as one instanced draw recorded by hand against the backend layer, with every buffer
//! and descriptor set built once (no scene walk, no per-frame uploads).

use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use lucerna::backend::vulkan::barrier::ImageState;
use lucerna::backend::vulkan::target::begin_rendering;
use lucerna::backend::vulkan::{Device, FrameRing, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget, RawBuffer, vk};
use lucerna::backend::{RenderState, ValidationMode, VertexAttribute, VertexFormat, VertexLayout};
use lucerna::glam::{Mat4, UVec4, Vec3, Vec4};
use lucerna::render::MeshData;
use lucerna::render::shaders::builtin;

/// Frame uniforms, lights, material and instance layouts of `shaders/lit.*`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct FrameUniforms {
    view_projection: Mat4,
    camera_position: Vec4,
    ambient: Vec4,
    counts: UVec4,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct GpuLight([Vec4; 5]);

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MaterialUniforms([Vec4; 3]);

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct InstanceData {
    model: Mat4,
    params: Vec4,
    tint: Vec4,
}

/// Steady-state timing of a raw run.
pub struct RawTiming {
    /// Frames rendered.
    pub frames: u32,
    /// Wall time of frames 2..=N.
    pub steady: Duration,
    /// Thread CPU time of frames 2..=N.
    pub steady_cpu: Duration,
    /// From the call to the first finished frame.
    pub first_frame: Duration,
}

/// What the scene draws: a mesh (positions, normals, uvs; colours optional), its instances,
/// the camera and the lights (engine-identical values, passed in by the bench so both paths
/// render the same picture).
pub struct CubeScene {
    /// The mesh.
    pub mesh: MeshData,
    /// Model matrices.
    pub models: Vec<Mat4>,
    /// Projection × view.
    pub view_projection: Mat4,
    /// Eye.
    pub eye: Vec3,
    /// Lights as the shader reads them (5 vec4 each).
    pub lights: Vec<[Vec4; 5]>,
    /// Linear ambient.
    pub ambient: Vec3,
    /// Material block (3 vec4).
    pub material: [Vec4; 3],
}

fn upload(device: &Device, name: &str, usage: vk::BufferUsageFlags, bytes: &[u8]) -> lucerna::Result<RawBuffer> {
    device.create_buffer_with_data(name, usage, bytes)
}

/// Renders `frames` frames of `scene` at `width × height`, validation `validation`.
pub fn render(scene: &CubeScene, width: u32, height: u32, frames: u32, validation: ValidationMode) -> lucerna::Result<RawTiming> {
    let start = Instant::now();
    let instance = Instance::new(&InstanceDesc { app_name: "raw cubes", validation, surface_extensions: &[] })?;
    let device = Device::new(instance, None)?;
    let extent = vk::Extent2D { width, height };
    let mut target = OffscreenTarget::new(&device, "raw cubes", extent, vk::SampleCountFlags::TYPE_1)?;
    let cube = &scene.mesh;
    let positions = upload(&device, "raw.positions", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(&cube.positions))?;
    let normals =
        upload(&device, "raw.normals", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(cube.normals.as_deref().unwrap_or(&[])))?;
    let uvs = upload(&device, "raw.uvs", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(cube.uvs.as_deref().unwrap_or(&[])))?;
    let colors: &[Vec4] = cube.colors.as_deref().unwrap_or(&[Vec4::ONE]);
    let color_stride = if cube.colors.is_some() { 16 } else { 0 };
    let white_color = upload(&device, "raw.colors", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(colors))?;
    let indices = upload(&device, "raw.indices", vk::BufferUsageFlags::INDEX_BUFFER, bytemuck::cast_slice(&cube.indices))?;
    let instances: Vec<InstanceData> = scene.models.iter().map(|&model| InstanceData { model, params: Vec4::X, tint: Vec4::ONE }).collect();
    let instance_buffer = upload(&device, "raw.instances", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(&instances))?;
    let uniforms = FrameUniforms {
        view_projection: scene.view_projection,
        camera_position: scene.eye.extend(1.0),
        ambient: scene.ambient.extend(1.0),
        counts: UVec4::new(scene.lights.len() as u32, 0, 0, 0),
    };
    let frame_ubo = upload(&device, "raw.frame", vk::BufferUsageFlags::UNIFORM_BUFFER, bytemuck::bytes_of(&uniforms))?;
    let lights: Vec<GpuLight> = scene.lights.iter().map(|l| GpuLight(*l)).collect();
    let light_ssbo = upload(&device, "raw.lights", vk::BufferUsageFlags::STORAGE_BUFFER, bytemuck::cast_slice(&lights))?;
    let material_ubo =
        upload(&device, "raw.material", vk::BufferUsageFlags::UNIFORM_BUFFER, bytemuck::bytes_of(&MaterialUniforms(scene.material)))?;
    let texture = device.create_texture("raw.white texture", 1, 1, &[255; 4], true, false)?;
    let sampler = device.create_sampler("raw.sampler", true, vk::SamplerAddressMode::REPEAT)?;

    let vf = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
    let f = vk::ShaderStageFlags::FRAGMENT;
    let frame_layout = device.create_set_layout(
        "raw.frame layout",
        &[(0, vk::DescriptorType::UNIFORM_BUFFER, vf), (1, vk::DescriptorType::STORAGE_BUFFER, f)],
    )?;
    let material_layout = device.create_set_layout(
        "raw.material layout",
        &[
            (0, vk::DescriptorType::UNIFORM_BUFFER, f),
            (1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
            (2, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, f),
        ],
    )?;
    let (frame_set, material_set) =
        (device.allocate_set(frame_layout, "raw.frame set")?, device.allocate_set(material_layout, "raw.material set")?);
    let buf = |b: &RawBuffer| [vk::DescriptorBufferInfo { buffer: b.handle, offset: 0, range: vk::WHOLE_SIZE }];
    let (fb, lb, mb) = (buf(&frame_ubo), buf(&light_ssbo), buf(&material_ubo));
    let image = [vk::DescriptorImageInfo { sampler, image_view: texture.view, image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL }];
    let writes = [
        vk::WriteDescriptorSet::default()
            .dst_set(frame_set.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
            .buffer_info(&fb),
        vk::WriteDescriptorSet::default()
            .dst_set(frame_set.set)
            .dst_binding(1)
            .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
            .buffer_info(&lb),
        vk::WriteDescriptorSet::default()
            .dst_set(material_set.set)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
            .buffer_info(&mb),
        vk::WriteDescriptorSet::default()
            .dst_set(material_set.set)
            .dst_binding(1)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&image),
        vk::WriteDescriptorSet::default()
            .dst_set(material_set.set)
            .dst_binding(2)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&image),
    ];
    // SAFETY: new, unused sets.
    unsafe { device.raw.update_descriptor_sets(&writes, &[]) };

    let attr = |location: u32, binding: u32, format: VertexFormat, offset: u32| VertexAttribute { location, binding, format, offset };
    let mut attributes = vec![
        attr(0, 0, VertexFormat::Float32x3, 0),
        attr(1, 1, VertexFormat::Float32x3, 0),
        attr(2, 2, VertexFormat::Float32x4, 0),
        attr(3, 3, VertexFormat::Float32x2, 0),
    ];
    for c in 0..6 {
        attributes.push(attr(4 + c, 4, VertexFormat::Float32x4, c * 16));
    }
    let layouts = [frame_layout, material_layout];
    let pipeline = device.create_graphics_pipeline(&GraphicsPipelineDesc {
        name: "raw cubes",
        vertex_spirv: builtin("lit.vert")?,
        fragment_spirv: builtin("lit.frag")?,
        vertex_layout: VertexLayout { strides: vec![12, 12, color_stride, 8, 96], instance_bindings: vec![4], attributes },
        state: RenderState { topology: cube.topology, ..Default::default() },
        set_layouts: &layouts,
        ..Default::default()
    })?;
    let mut ring = FrameRing::new(&device)?;
    let clear = [0.0, 0.0, 0.0, 1.0];
    let count = instances.len() as u32;
    let mut first_frame = Duration::ZERO;
    let mut steady = (Instant::now(), lucerna::app::clock::thread_cpu_time());
    for k in 0..frames {
        ring.wait_current(&device)?;
        let cmd = ring.begin(&device)?;
        let fence = ring.current().fence;
        // SAFETY: cmd is recording; every handle lives until the device is idle below.
        unsafe {
            begin_rendering(&device, cmd, &target.frame_target(), &mut target.attachments, target.color_state, clear);
            let raw = &device.raw;
            raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
            raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.layout, 0, &[frame_set.set, material_set.set], &[]);
            let buffers = [positions.handle, normals.handle, white_color.handle, uvs.handle, instance_buffer.handle];
            raw.cmd_bind_vertex_buffers(cmd, 0, &buffers, &[0; 5]);
            raw.cmd_bind_index_buffer(cmd, indices.handle, 0, vk::IndexType::UINT32);
            raw.cmd_draw_indexed(cmd, cube.indices.len() as u32, count, 0, 0, 0);
            raw.cmd_end_rendering(cmd);
        }
        target.color_state = ImageState::ColorAttachment;
        ring.submit(&device, None, None)?;
        if k == 0 {
            unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.map_err(|result| lucerna::Error::Vulkan {
                call: "vkWaitForFences",
                object: "raw cubes".into(),
                result,
            })?;
            first_frame = start.elapsed();
            steady = (Instant::now(), lucerna::app::clock::thread_cpu_time());
        }
    }
    ring.wait_all(&device)?;
    let timing = RawTiming {
        frames,
        steady: steady.0.elapsed(),
        steady_cpu: lucerna::app::clock::thread_cpu_time().saturating_sub(steady.1),
        first_frame,
    };
    device.wait_idle()?;
    // SAFETY: idle device; the backend's explicit destruction.
    unsafe {
        ring.destroy(&device);
        device.destroy_pipeline(pipeline);
        device.raw.destroy_descriptor_set_layout(frame_layout, None);
        device.raw.destroy_descriptor_set_layout(material_layout, None);
        device.raw.destroy_sampler(sampler, None);
        device.destroy_image(texture);
        for b in [positions, normals, uvs, white_color, indices, instance_buffer, frame_ubo, light_ssbo, material_ubo] {
            device.destroy_buffer(b);
        }
        target.destroy(&device);
    }
    Ok(timing)
}
