//! Shadow views on Vulkan: the depth array they render into, their depth-only pipelines, and
//! their own command buffer per frame slot, submitted before the frame's (the frame's
//! rendering has begun by the time the scene batch arrives, and the views must come first).
//!
//! The array is one image for every frame: each frame's shadow commands first wait for the
//! previous frame's fragment reads (a barrier in submission order), then overwrite it. It
//! grows (a new image, the old one deferred) when a frame needs more layers or texels; the
//! frame sets are re-pointed at it as each slot comes round.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;
use ash::vk::Handle;

use crate::backend::batch::GpuMark;
use crate::backend::batch::{INSTANCE_SIZE, PreparedDraw, SHADOW_STATE, ShadowSignature, ShadowView, shadow};
use crate::backend::desc::{RenderState, Topology, VertexAttribute, VertexFormat, VertexLayout};
use crate::backend::vulkan::barrier::{ImageState, image_barrier, transition};
use crate::backend::vulkan::frame::write_mark;
use crate::backend::vulkan::{DEPTH_FORMAT, Device, FRAMES_IN_FLIGHT, GraphicsPipelineDesc, ImageDesc, Owned, RawImage, RawPipeline};
use crate::error::{Error, Result, VkResultExt};
use crate::shaders::builtin;

/// Bytes pushed per view: its view-projection matrix.
const PUSH_SIZE: u32 = 64;

struct Commands {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    /// Recorded this frame, not yet taken for submission.
    pending: bool,
    /// What they draw.
    signature: Option<ShadowSignature>,
}

/// The depth array and what it holds.
struct Maps {
    image: Owned<RawImage>,
    size: u32,
    layers: u32,
}

/// What selects a caster pipeline: its topology, whether it is cut out (the alpha test), and
/// whether its mesh has texture coordinates (their stream's stride).
type CasterKey = (Topology, bool, bool);

pub(crate) struct ShadowRenderer {
    device: Arc<Device>,
    pipelines: HashMap<CasterKey, Owned<RawPipeline>>,
    /// The scene's material set layout: cut-out casters bind their material as set 1.
    material_layout: vk::DescriptorSetLayout,
    maps: Maps,
    sampler: Owned<vk::Sampler>,
    commands: Vec<Commands>,
    /// What the array holds: the signature of the views last drawn into it.
    drawn: Option<ShadowSignature>,
    /// The frame's timestamp queries (`FrameRing::timing_queries`) while GPU time is measured.
    pub timing: Option<(vk::QueryPool, u32)>,
}

impl ShadowRenderer {
    /// Forgets the casters' pipelines (hot reload: made again at next use).
    pub fn forget_pipelines(&mut self) {
        self.pipelines.clear();
    }

    pub fn new(device: Arc<Device>, material_layout: vk::DescriptorSetLayout) -> Result<Self> {
        // A 1×1 array until a frame has shadows: the lit shaders' set always binds one.
        let maps = create_maps(&device, 1, 1)?;
        device.one_shot("shadow maps.initial layout", |cmd| {
            let barrier = image_barrier(maps.image.handle, vk::ImageAspectFlags::DEPTH, ImageState::Undefined, ImageState::ShaderRead);
            // SAFETY: cmd is recording; the image is new.
            unsafe { transition(&device.raw, cmd, &[barrier]) };
        })?;
        // Nearest: the shaders filter (`shadow.glsl`, gathers), so every device filters alike.
        let filter = vk::Filter::NEAREST;
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(filter)
            .min_filter(filter)
            .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .compare_enable(true)
            .compare_op(vk::CompareOp::LESS_OR_EQUAL)
            .max_lod(0.0);
        // SAFETY: valid create info.
        let sampler = unsafe { device.raw.create_sampler(&info, None) }.vk("vkCreateSampler", "shadow maps.sampler")?;
        device.set_name(sampler, "shadow maps.sampler");
        let sampler = Owned::new(&device, sampler);
        let mut renderer = ShadowRenderer {
            device,
            pipelines: HashMap::new(),
            material_layout,
            maps,
            sampler,
            commands: Vec::new(),
            drawn: None,
            timing: None,
        };
        for i in 0..FRAMES_IN_FLIGHT {
            let commands = renderer.create_commands(i)?;
            renderer.commands.push(commands);
        }
        Ok(renderer)
    }

    fn create_commands(&self, i: usize) -> Result<Commands> {
        let raw = &self.device.raw;
        let info =
            vk::CommandPoolCreateInfo::default().queue_family_index(self.device.queue_family).flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid create infos; the pool is destroyed if the buffer fails.
        unsafe {
            let pool = raw.create_command_pool(&info, None).vk("vkCreateCommandPool", "shadow pool")?;
            self.device.set_name(pool, &format!("frame {i} shadow pool"));
            let alloc =
                vk::CommandBufferAllocateInfo::default().command_pool(pool).level(vk::CommandBufferLevel::PRIMARY).command_buffer_count(1);
            match raw.allocate_command_buffers(&alloc) {
                Ok(c) => {
                    self.device.set_name(c[0], &format!("frame {i} shadow commands"));
                    Ok(Commands { pool, cmd: c[0], pending: false, signature: None })
                }
                Err(r) => {
                    raw.destroy_command_pool(pool, None);
                    Err(r).vk("vkAllocateCommandBuffers", "shadow commands")
                }
            }
        }
    }

    /// The array's view and sampler, as the frame sets bind them.
    pub fn binding(&self) -> vk::DescriptorImageInfo {
        vk::DescriptorImageInfo {
            sampler: *self.sampler,
            image_view: self.maps.image.view,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }
    }

    /// The frame's shadow commands, once recorded (for the submit, before the frame's own).
    /// From then on the array holds what they draw.
    pub fn take_commands(&mut self, slot: usize) -> Option<vk::CommandBuffer> {
        let c = self.commands.get_mut(slot)?;
        let taken = std::mem::take(&mut c.pending).then_some(c.cmd);
        if taken.is_some() {
            self.drawn = c.signature;
        }
        taken
    }

    /// Makes sure the array holds `views` (growing it), then records every view's depth pass of
    /// the `casters` into slot `slot`'s shadow commands — unless the array already holds what
    /// `signature` names (an earlier frame drew the same views of the same casters: nothing is
    /// recorded, and the frame reads the maps as they are). Vertex buffers 0–3 come as in the
    /// scene draws (`buffers_of`), the instances from `instances`.
    pub fn record(
        &mut self,
        slot: usize,
        (views, signature): (&[ShadowView], Option<ShadowSignature>),
        casters: &[PreparedDraw],
        instances: vk::Buffer,
        buffers_of: impl Fn(&PreparedDraw) -> ([vk::Buffer; 4], [u64; 4]),
    ) -> Result<()> {
        let size = shadow::shadow_map_size(views);
        if size == 0 {
            // Every view is empty: nothing to draw, the shaders read them as lit.
            return Ok(());
        }
        let layers = shadow::layer_count(views);
        if size > self.maps.size || layers > self.maps.layers {
            let max = self.device.properties.limits.max_image_dimension2_d;
            if size > max {
                return Err(Error::InvalidArgument(format!("shadow maps of {size} texels exceed the device's {max}")));
            }
            // Grown, not shrunk: a frame with fewer views reuses the larger array.
            self.maps = create_maps(&self.device, size.max(self.maps.size), layers.max(self.maps.layers))?;
            self.drawn = None;
        }
        if signature.is_some() && signature == self.drawn {
            return Ok(());
        }
        // Until these commands have run, the array holds neither the old nor the new views.
        self.drawn = None;
        let device = self.device.clone();
        let raw = &device.raw;
        let commands = &mut self.commands[slot];
        // SAFETY: the slot's previous frame has finished (its fence was waited at begin_frame).
        unsafe {
            raw.reset_command_pool(commands.pool, vk::CommandPoolResetFlags::empty()).vk("vkResetCommandPool", "shadow pool")?;
            let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            raw.begin_command_buffer(commands.cmd, &info).vk("vkBeginCommandBuffer", "shadow commands")?;
        }
        let cmd = commands.cmd;
        write_mark(&device, cmd, self.timing, GpuMark::ShadowStart);
        let image = self.maps.image.handle;
        let depth = vk::ImageAspectFlags::DEPTH;
        // Earlier frames' reads first; the old contents are not needed.
        let to_write =
            image_barrier(image, depth, ImageState::ShaderRead, ImageState::DepthAttachment).old_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: cmd is recording.
        unsafe { transition(raw, cmd, &[to_write]) };
        for (layer, view) in shadow::drawn_views(views) {
            let target = self.maps.image.layer_views[layer];
            // SAFETY: cmd is recording; the layer view is of the image just transitioned.
            unsafe { self.record_view(cmd, target, view, casters, instances, &buffers_of)? };
        }
        let to_read = image_barrier(image, depth, ImageState::DepthAttachment, ImageState::ShaderRead);
        // SAFETY: cmd is recording.
        unsafe { transition(raw, cmd, &[to_read]) };
        write_mark(&device, cmd, self.timing, GpuMark::ShadowEnd);
        // SAFETY: cmd is recording.
        unsafe { raw.end_command_buffer(cmd) }.vk("vkEndCommandBuffer", "shadow commands")?;
        self.commands[slot].pending = true;
        self.commands[slot].signature = signature;
        Ok(())
    }

    /// # Safety
    /// `cmd` is recording outside rendering; `target` is a layer in the depth-attachment layout.
    unsafe fn record_view(
        &mut self,
        cmd: vk::CommandBuffer,
        target: vk::ImageView,
        view: &ShadowView,
        casters: &[PreparedDraw],
        instances: vk::Buffer,
        buffers_of: &impl Fn(&PreparedDraw) -> ([vk::Buffer; 4], [u64; 4]),
    ) -> Result<()> {
        let device = self.device.clone();
        let raw = &device.raw;
        let res = view.resolution;
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(target)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } });
        let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width: res, height: res } };
        let info = vk::RenderingInfo::default().render_area(area).layer_count(1).depth_attachment(&depth);
        // +Y up, as the frame's viewport: row 0 is the view's top (what shadow.glsl samples).
        let viewport = vk::Viewport { x: 0.0, y: res as f32, width: res as f32, height: -(res as f32), min_depth: 0.0, max_depth: 1.0 };
        // SAFETY: (the caller's) cmd is recording outside rendering; every handle outlives the frame.
        unsafe {
            raw.cmd_begin_rendering(cmd, &info);
            raw.cmd_set_viewport(cmd, 0, &[viewport]);
            raw.cmd_set_scissor(cmd, 0, &[area]);
            raw.cmd_set_depth_bias(cmd, view.depth_bias, 0.0, view.slope_bias);
        }
        let mut bound = vk::Pipeline::null();
        for draw in casters {
            let (header, first_instance, count) = *draw;
            let cutout = header.key.cutout;
            let pipeline = self.pipeline((header.key.topology, cutout, cutout && header.offsets[3].is_some()))?;
            let (handle, layout) = (pipeline.handle, pipeline.layout);
            let (buffers, offsets) = buffers_of(draw);
            // SAFETY: inside the rendering begun above.
            unsafe {
                if handle != bound {
                    raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, handle);
                    let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
                    raw.cmd_push_constants(cmd, layout, stages, 0, bytemuck::bytes_of(&view.view_projection));
                    bound = handle;
                }
                if cutout {
                    // The material's set, as the scene binds it (set 1); set 0 is not used.
                    let set = vk::DescriptorSet::from_raw(header.material.set);
                    raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 1, &[set], &[]);
                }
                let all = [buffers[0], buffers[1], buffers[2], buffers[3], instances];
                let all_offsets = [offsets[0], offsets[1], offsets[2], offsets[3], 0];
                raw.cmd_bind_vertex_buffers(cmd, 0, &all, &all_offsets);
                raw.cmd_bind_index_buffer(cmd, vk::Buffer::from_raw(header.index_buffer), 0, vk::IndexType::UINT32);
                raw.cmd_draw_indexed(cmd, header.index_count, count, 0, 0, first_instance);
            }
        }
        // SAFETY: ends the rendering begun above.
        unsafe { raw.cmd_end_rendering(cmd) };
        Ok(())
    }

    fn pipeline(&mut self, key: CasterKey) -> Result<&RawPipeline> {
        if !self.pipelines.contains_key(&key) {
            let pipeline = self.create_pipeline(key)?;
            self.pipelines.insert(key, Owned::new(&self.device, pipeline));
        }
        self.pipelines.get(&key).map(|p| &**p).ok_or_else(|| Error::InvalidArgument("shadow pipeline cache".into()))
    }

    fn create_pipeline(&self, (topology, cutout, uv): CasterKey) -> Result<RawPipeline> {
        let mut attributes = vec![VertexAttribute { location: 0, binding: 0, format: VertexFormat::Float32x3, offset: 0 }];
        for column in 0..4u32 {
            attributes.push(VertexAttribute { location: 4 + column, binding: 4, format: VertexFormat::Float32x4, offset: column * 16 });
        }
        if cutout {
            attributes.push(VertexAttribute { location: 3, binding: 3, format: VertexFormat::Float32x2, offset: 0 });
            attributes.push(VertexAttribute { location: 8, binding: 4, format: VertexFormat::Float32x4, offset: 64 });
        }
        // Bindings 1–2 (normal, colour) are bound as for the scene draws but not read; the uv
        // (3) is read by cut-out casters, from the defaults (stride 0) when the mesh has none.
        let uv_stride = if uv { 8 } else { 0 };
        let vertex_layout =
            VertexLayout { strides: vec![12, 0, 0, uv_stride, INSTANCE_SIZE as u32], instance_bindings: vec![4], attributes };
        let name = format!("shadow view {topology:?}{}", if cutout { " cut-out" } else { "" });
        let layouts = [self.material_layout, self.material_layout];
        let (vertex, fragment) = if cutout { ("shadow_mask.vert", "shadow_mask.frag") } else { ("shadow.vert", "shadow.frag") };
        self.device.create_graphics_pipeline(&GraphicsPipelineDesc {
            name: &name,
            vertex_spirv: builtin(vertex)?,
            fragment_spirv: builtin(fragment)?,
            vertex_layout,
            state: RenderState { topology, ..SHADOW_STATE },
            push_constant_size: PUSH_SIZE,
            // Set 1 is the material's; set 0 is there only because sets count from it.
            set_layouts: if cutout { &layouts } else { &[] },
            color_format: vk::Format::UNDEFINED,
            dynamic_depth_bias: true,
            ..Default::default()
        })
    }
}

fn create_maps(device: &Arc<Device>, size: u32, layers: u32) -> Result<Maps> {
    let image = device.create_image(&ImageDesc {
        name: "shadow maps",
        extent: vk::Extent2D { width: size, height: size },
        format: DEPTH_FORMAT,
        usage: vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        samples: vk::SampleCountFlags::TYPE_1,
        mip_levels: 1,
        layers: Some(layers),
        cube: false,
    })?;
    Ok(Maps { image: Owned::new(device, image), size, layers })
}

impl Drop for ShadowRenderer {
    fn drop(&mut self) {
        // The pools' buffers may be in flight: wait (the renderer goes only with its context).
        let _ = self.device.wait_idle();
        for c in self.commands.drain(..) {
            // SAFETY: the device is idle.
            unsafe { self.device.raw.destroy_command_pool(c.pool, None) };
        }
    }
}
