//! The triangle of `triangle.rs`, written only against the backend layer (`lucerna::backend::vulkan`):
//! instance, device, offscreen target, frames in flight, pipeline, barriers and read-back by
//! hand. It is documentation of what the engine does per frame, and the bench's baseline.
//!
//! It always renders offscreen (windowing is the app layer's job):
//! `cargo run --example triangle_raw -- --frames 10 --out raw.png --size 320x240`.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use bytemuck::{Pod, Zeroable};
use lucerna::backend::vulkan::barrier::ImageState;
use lucerna::backend::vulkan::target::begin_rendering;
use lucerna::backend::vulkan::{Device, FrameRing, GraphicsPipelineDesc, Instance, InstanceDesc, OffscreenTarget, Readback, vk};
use lucerna::backend::{RenderState, ValidationMode, VertexFormat, VertexLayout};

mod shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex([f32; 2], [f32; 3]);

const VERTICES: [Vertex; 3] =
    [Vertex([-0.5, -0.5], [1.0, 0.0, 0.0]), Vertex([0.5, -0.5], [0.0, 1.0, 0.0]), Vertex([0.0, 0.5], [0.0, 0.0, 1.0])];

/// Background: sRGB 0.1 grey, as a linear clear value.
const CLEAR_LINEAR: [f32; 4] = [0.010_022_826, 0.010_022_826, 0.010_022_826, 1.0];

/// What a raw run produced and how long it took.
pub struct RawRun {
    /// The last frame.
    pub image: image::RgbaImage,
    /// From the call until the first frame had finished.
    pub first_frame: Duration,
    /// Wall time of frames 2..=N.
    pub steady_time: Duration,
    /// Thread CPU time of frames 2..=N.
    pub steady_cpu_time: Duration,
    /// Frames rendered.
    pub frames: u32,
}

/// Renders `frames` frames of the triangle at `width × height` and returns the last one.
pub fn render(width: u32, height: u32, frames: u32, validation: ValidationMode) -> lucerna::Result<RawRun> {
    let start = Instant::now();
    let instance = Instance::new(&InstanceDesc { app_name: "triangle_raw", validation, surface_extensions: &[] })?;
    let device = Device::new(instance, None)?;
    let extent = vk::Extent2D { width, height };
    let mut target = OffscreenTarget::new(&device, "raw", extent, vk::SampleCountFlags::TYPE_1)?;
    let readback = Readback::new(&device, "raw readback", extent, target.color.format)?;
    let vertices = device.create_buffer_with_data("raw.vertices", vk::BufferUsageFlags::VERTEX_BUFFER, bytemuck::cast_slice(&VERTICES))?;
    let pipeline = device.create_graphics_pipeline(&GraphicsPipelineDesc {
        name: "raw triangle",
        vertex_spirv: shaders::get("triangle.vert").unwrap_or_default(),
        fragment_spirv: shaders::get("triangle.frag").unwrap_or_default(),
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x3]),
        state: RenderState { depth_test: false, ..Default::default() },
        ..Default::default()
    })?;
    let mut ring = FrameRing::new(&device)?;

    let mut first_frame = Duration::ZERO;
    let mut steady = (Instant::now(), lucerna::app::clock::thread_cpu_time());
    for k in 0..frames {
        let last = k + 1 == frames;
        ring.wait_current(&device)?;
        let cmd = ring.begin(&device)?;
        let fence = ring.current().fence;
        // SAFETY: cmd is recording; every handle is alive until the device is idle below.
        unsafe {
            begin_rendering(&device, cmd, &target.frame_target(), &mut target.attachments, target.color_state, CLEAR_LINEAR);
            device.raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.handle);
            device.raw.cmd_bind_vertex_buffers(cmd, 0, &[vertices.handle], &[0]);
            device.raw.cmd_draw(cmd, 3, 1, 0, 0);
            device.raw.cmd_end_rendering(cmd);
            target.color_state = ImageState::ColorAttachment;
            if last {
                readback.record_copy(&device, cmd, target.color.handle, ImageState::ColorAttachment);
                target.color_state = ImageState::TransferSrc;
            }
        }
        ring.submit(&device, None, None)?;
        if k == 0 {
            // SAFETY: the fence was just submitted.
            unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.map_err(|result| lucerna::Error::Vulkan {
                call: "vkWaitForFences",
                object: "raw frame".into(),
                result,
            })?;
            first_frame = start.elapsed();
            steady = (Instant::now(), lucerna::app::clock::thread_cpu_time());
        }
    }
    ring.wait_all(&device)?;
    let steady_time = steady.0.elapsed();
    let steady_cpu_time = lucerna::app::clock::thread_cpu_time().saturating_sub(steady.1);
    let image = readback.to_rgba();
    device.wait_idle()?;
    // SAFETY: the device is idle; explicit destruction is the backend's lifetime policy.
    unsafe {
        ring.destroy(&device);
        device.destroy_pipeline(pipeline);
        device.destroy_buffer(vertices);
        readback.destroy(&device);
        target.destroy(&device);
    }
    Ok(RawRun { image: image?, first_frame, steady_time, steady_cpu_time, frames })
}

#[allow(dead_code)] // unused when tests and the bench include this file as a module
fn main() -> ExitCode {
    let program = lucerna::app::args::program_name();
    let run = || -> lucerna::Result<()> {
        let args = lucerna::app::Args::parse(std::env::args().skip(1))?;
        if args.help {
            println!("{program}: {}", lucerna::app::args::USAGE);
            return Ok(());
        }
        let (w, h) = args.size.unwrap_or((800, 600));
        let run = render(w, h, args.frames.unwrap_or(1), ValidationMode::Auto)?;
        let out = args.out.unwrap_or_else(|| format!("{program}.png").into());
        lucerna::render::save_png(&run.image, &out)?;
        println!("lucerna: wrote {} ({w}x{h}, frame {})", out.display(), run.frames);
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{program}: error: {e}");
            ExitCode::FAILURE
        }
    }
}
