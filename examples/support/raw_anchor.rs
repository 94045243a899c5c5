//! The bench's limit for the anchor scenes: the cheapest correct renderer of them on the
//! machine, written against the Vulkan backend layer only — what `../shared/bench/vkbench` does
//! with ash: one uniform block (camera, one directional and four point lights), Blinn-Phong per
//! fragment (`examples/shaders/anchor_*`), one instanced draw for the cubes or one draw for a
//! mesh, two frames in flight, the command buffer re-recorded each frame, no read-back while
//! timing. It draws into lucerna's offscreen target (sRGB colour, 32-bit depth), as the engine
//! does, so the ratio compares like with like.

use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use lucerna::backend::vulkan::barrier::ImageState;
use lucerna::backend::vulkan::target::begin_rendering;
use lucerna::backend::vulkan::{Device, FrameRing, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget, vk};
use lucerna::backend::{RenderState, ValidationMode, VertexAttribute, VertexFormat, VertexLayout};
use lucerna::glam::{Mat4, Vec3, Vec4};

use super::anchor;

mod shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

/// The uniform block of `examples/shaders/include/anchor.glsl` (std140).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_projection: Mat4,
    eye: Vec4,
    direction: Vec4,
    direction_color: Vec4,
    points: [[Vec4; 2]; 4],
}

const _: () = assert!(std::mem::size_of::<Globals>() == 240);

/// Per-draw push constants of `anchor_mesh.vert`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Draw {
    model: Mat4,
    color: Vec4,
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

/// What one scene draws: interleaved position + normal, colours (per vertex, or one white),
/// indices, instances (cubes) or one model and colour (meshes).
struct Drawing {
    vertices: Vec<[Vec3; 2]>,
    colors: Vec<Vec3>,
    indices: Vec<u32>,
    instances: Vec<(Mat4, Vec4)>,
    color: Vec4,
    scene: anchor::Scene,
}

fn drawing(name: &str) -> lucerna::Result<Drawing> {
    let interleave = |g: &anchor::Geometry| g.positions.iter().zip(&g.normals).map(|(&p, &n)| [p, n]).collect::<Vec<_>>();
    Ok(match name {
        "cubes-1k" | "cubes-10k" => {
            let (cubes, scene) = anchor::cube_grid(if name == "cubes-1k" { 1_000 } else { 10_000 });
            let cube = anchor::cube();
            let instances = cubes.iter().map(|c| (c.matrix(), c.color.extend(1.0))).collect();
            Drawing { vertices: interleave(&cube), colors: vec![], indices: cube.indices, instances, color: Vec4::ONE, scene }
        }
        "terrain-256" => {
            let (g, scene) = anchor::terrain(256);
            Drawing { vertices: interleave(&g), colors: g.colors.clone(), indices: g.indices, instances: vec![], color: Vec4::ONE, scene }
        }
        "sphere-100k" => {
            let (g, scene) = anchor::sphere(224);
            let color = anchor::SPHERE_COLOR.extend(1.0);
            Drawing { vertices: interleave(&g), colors: vec![Vec3::ONE], indices: g.indices, instances: vec![], color, scene }
        }
        other => return Err(lucerna::Error::InvalidArgument(format!("no raw path for scene {other:?}"))),
    })
}

fn globals(scene: &anchor::Scene) -> Globals {
    let l = &scene.lights;
    Globals {
        view_projection: scene.camera.view_projection(),
        eye: scene.camera.eye.extend(1.0),
        direction: l.direction.extend(0.0),
        direction_color: l.direction_color.extend(l.ambient),
        points: l.points.map(|p| [p.position.extend(p.radius), p.color.extend(1.0)]),
    }
}

/// Renders `frames` frames of scene `name` (one of the anchor scenes) at the anchor size.
pub fn render(name: &str, frames: u32, validation: ValidationMode) -> lucerna::Result<RawTiming> {
    let start = Instant::now();
    let d = drawing(name)?;
    let instance = Instance::new(&InstanceDesc { app_name: "raw anchor", validation, surface_extensions: &[] })?;
    let device = Device::new(instance, None)?;
    let extent = vk::Extent2D { width: anchor::WIDTH, height: anchor::HEIGHT };
    let mut target = OffscreenTarget::new(&device, "raw anchor", extent, vk::SampleCountFlags::TYPE_1)?;
    let upload = |name: &str, usage, bytes: &[u8]| device.create_buffer_with_data(name, usage, bytes);
    let vertices = upload("raw.vertices", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(&d.vertices))?;
    let indices = upload("raw.indices", vk::BufferUsageFlags::INDEX_BUFFER, bytemuck::cast_slice(&d.indices))?;
    let cubes = !d.instances.is_empty();
    let extra: Vec<u8> = if cubes {
        d.instances
            .iter()
            .flat_map(|(m, c)| bytemuck::bytes_of(m).iter().chain(bytemuck::bytes_of(c)).copied().collect::<Vec<u8>>())
            .collect()
    } else {
        bytemuck::cast_slice(&d.colors).to_vec()
    };
    let extra = upload("raw.instances or colours", vk::BufferUsageFlags::VERTEX_BUFFER, &extra)?;
    let globals_buffer = upload("raw.globals", vk::BufferUsageFlags::UNIFORM_BUFFER, bytemuck::bytes_of(&globals(&d.scene)))?;
    let vf = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
    let set_layout = device.create_set_layout("raw.globals layout", &[(0, vk::DescriptorType::UNIFORM_BUFFER, vf)])?;
    let set = device.allocate_set(set_layout, "raw.globals set")?;
    let info = [vk::DescriptorBufferInfo { buffer: globals_buffer.handle, offset: 0, range: vk::WHOLE_SIZE }];
    let write = [vk::WriteDescriptorSet::default()
        .dst_set(set.set)
        .dst_binding(0)
        .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
        .buffer_info(&info)];
    // SAFETY: a new, unused set.
    unsafe { device.raw.update_descriptor_sets(&write, &[]) };

    let attr = |location: u32, binding: u32, format: VertexFormat, offset: u32| VertexAttribute { location, binding, format, offset };
    let mut attributes = vec![attr(0, 0, VertexFormat::Float32x3, 0), attr(1, 0, VertexFormat::Float32x3, 12)];
    let (vertex_spirv, strides, instance_bindings) = if cubes {
        for c in 0..5 {
            attributes.push(attr(2 + c, 1, VertexFormat::Float32x4, c * 16));
        }
        ("anchor_inst.vert", vec![24, 80], vec![1])
    } else {
        attributes.push(attr(2, 1, VertexFormat::Float32x3, 0));
        // A mesh without vertex colours reads one white colour for every vertex (stride 0).
        ("anchor_mesh.vert", vec![24, if d.colors.len() == 1 { 0 } else { 12 }], vec![])
    };
    let layouts = [set_layout];
    let pipeline = device.create_graphics_pipeline(&GraphicsPipelineDesc {
        name: "raw anchor",
        vertex_spirv: shaders::get(vertex_spirv).unwrap_or_default(),
        fragment_spirv: shaders::get("anchor_lit.frag").unwrap_or_default(),
        vertex_layout: VertexLayout { strides, instance_bindings, attributes },
        state: RenderState::default(),
        push_constant_size: if cubes { 0 } else { std::mem::size_of::<Draw>() as u32 },
        set_layouts: &layouts,
        ..Default::default()
    })?;
    let mut ring = FrameRing::new(&device)?;
    let draw = Draw { model: Mat4::IDENTITY, color: d.color };
    let (index_count, instance_count) = (d.indices.len() as u32, d.instances.len().max(1) as u32);
    let mut first_frame = Duration::ZERO;
    let mut steady = (Instant::now(), lucerna::app::clock::thread_cpu_time());
    for k in 0..frames {
        ring.wait_current(&device)?;
        let cmd = ring.begin(&device)?;
        let fence = ring.current().fence;
        let raw = &device.raw;
        // SAFETY: cmd is recording; every handle lives until the device is idle below.
        unsafe {
            begin_rendering(&device, cmd, &target.frame_target(), &mut target.attachments, target.color_state, [0.0, 0.0, 0.0, 1.0]);
            raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
            raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.layout, 0, &[set.set], &[]);
            raw.cmd_bind_vertex_buffers(cmd, 0, &[vertices.handle, extra.handle], &[0, 0]);
            raw.cmd_bind_index_buffer(cmd, indices.handle, 0, vk::IndexType::UINT32);
            if !cubes {
                raw.cmd_push_constants(cmd, pipeline.layout, vf, 0, bytemuck::bytes_of(&draw));
            }
            raw.cmd_draw_indexed(cmd, index_count, instance_count, 0, 0, 0);
            raw.cmd_end_rendering(cmd);
        }
        target.color_state = ImageState::ColorAttachment;
        ring.submit(&device, None, None)?;
        if k == 0 {
            // SAFETY: the fence belongs to this device.
            unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.map_err(|result| lucerna::Error::Vulkan {
                call: "vkWaitForFences",
                object: "raw anchor".into(),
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
        device.destroy_now(set.into());
        device.raw.destroy_descriptor_set_layout(set_layout, None);
        for b in [vertices, indices, extra, globals_buffer] {
            device.destroy_buffer(b);
        }
        target.destroy(&device);
    }
    Ok(timing)
}
