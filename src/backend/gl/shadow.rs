//! Shadow views on GL: the same depth array layout as Vulkan (`backend::batch::shadow`), one
//! framebuffer re-pointed at each layer, and the same depth-only shaders (`shadow.vert`,
//! `shadow.frag`) with the view's matrix fed through the push-constant block. The maps are
//! drawn +Y up like the frame (`glClipControl(UPPER_LEFT)`), so the lit shaders sample them
//! exactly as on Vulkan.

use glow::HasContext;

use super::program;
use super::state;
use super::stream::Stream;
use super::target::Target;
use crate::backend::batch::{
    ATTRIBUTE_SIZES, INSET_STATE, INSTANCE_SIZE, PreparedDraw, SHADOW_STATE, ShadowInset, ShadowSignature, ShadowView, shadow,
};
use crate::error::{Error, Result};
use crate::shaders::builtin_gl;

/// The texture unit the lit shaders' `shadow_maps` reads (set 0, binding 4).
pub const SHADOW_UNIT: u32 = 4;
/// Where the insets read the array (`shadow_inset.frag`, set 0 binding 0), uncompared.
const INSET_UNIT: u32 = 0;

pub(crate) struct GlShadows {
    texture: Option<(glow::Texture, u32, u32)>,
    framebuffer: glow::Framebuffer,
    /// The casters' programs: opaque and cut out (made at first use).
    programs: [Option<glow::Program>; 2],
    push: Stream,
    /// What the array holds: the signature of the views last drawn into it.
    drawn: Option<ShadowSignature>,
    /// The framebuffer was found complete with the array attached.
    checked: bool,
    /// The shadow-map insets' program and sampler (no comparison), made at first use.
    insets: Option<(glow::Program, glow::Sampler)>,
}

impl GlShadows {
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn new(gl: &glow::Context) -> Result<Self> {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let framebuffer = gl.create_framebuffer().map_err(|e| Error::Gl(format!("glCreateFramebuffer shadow maps: {e}")))?;
            let push = Stream::new(gl, "shadow view", glow::UNIFORM_BUFFER)?;
            Ok(GlShadows { texture: None, framebuffer, programs: [None; 2], push, drawn: None, checked: false, insets: None })
        }
    }

    /// Draws every view's depth pass of the `casters` (instances from `instances`), then binds
    /// `target` again and the array at [`SHADOW_UNIT`]. (The target is passed in, not queried:
    /// a `glGet` waits for Mesa's GL thread to drain.) When the array already holds what
    /// `signature` names, it is only bound.
    ///
    /// # Safety
    /// `gl` is current; the scene's vertex array is bound; every name drawn with is alive.
    pub unsafe fn record(
        &mut self,
        gl: &glow::Context,
        (views, signature): (&[ShadowView], Option<ShadowSignature>),
        casters: &[PreparedDraw],
        instances: glow::Buffer,
        target: &Target,
    ) -> Result<()> {
        // SAFETY: the caller guarantees a current context and live names.
        unsafe {
            let size = shadow::shadow_map_size(views);
            if size == 0 {
                // Every view is empty: nothing to draw, the shaders read them as lit.
                return Ok(());
            }
            let texture = self.maps(gl, size, shadow::layer_count(views))?;
            if signature.is_some() && signature == self.drawn {
                gl.active_texture(glow::TEXTURE0 + SHADOW_UNIT);
                gl.bind_texture(glow::TEXTURE_2D_ARRAY, Some(texture));
                gl.bind_sampler(SHADOW_UNIT, None);
                return Ok(());
            }
            self.drawn = None;
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.framebuffer));
            gl.draw_buffer(glow::NONE);
            gl.read_buffer(glow::NONE);
            state::apply(gl, &SHADOW_STATE);
            gl.enable(glow::POLYGON_OFFSET_FILL);
            gl.enable(glow::SCISSOR_TEST);
            for (layer, view) in shadow::drawn_views(views) {
                gl.framebuffer_texture_layer(glow::FRAMEBUFFER, glow::DEPTH_ATTACHMENT, Some(texture), 0, layer as i32);
                // Checked once per array: every layer of it attaches alike, and the check is a
                // query, which waits for Mesa's GL thread to drain.
                if !self.checked {
                    let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
                    if status != glow::FRAMEBUFFER_COMPLETE {
                        return Err(Error::Gl(format!("shadow map layer {layer}: framebuffer incomplete (0x{status:x})")));
                    }
                    self.checked = true;
                }
                let res = view.resolution as i32;
                gl.viewport(0, 0, res, res);
                gl.scissor(0, 0, res, res);
                gl.clear_depth(1.0);
                gl.clear(glow::DEPTH_BUFFER_BIT);
                gl.polygon_offset(view.slope_bias, view.depth_bias);
                self.push.upload(gl, bytemuck::bytes_of(&view.view_projection));
                gl.bind_buffer_base(glow::UNIFORM_BUFFER, super::PUSH_CONSTANT_BINDING, Some(self.push.buffer));
                let mut bound = None;
                for &(header, first_instance, count) in casters {
                    let cutout = header.key.cutout;
                    if bound != Some(cutout) {
                        gl.use_program(Some(self.program(gl, cutout)?));
                        bound = Some(cutout);
                    }
                    gl.enable_vertex_attrib_array(0);
                    let offset = header.offsets[0].unwrap_or(0) as i32;
                    gl.bind_vertex_buffer(0, state::buffer(header.vertex_buffer), offset, ATTRIBUTE_SIZES[0] as i32);
                    if cutout {
                        // The material as the scene binds it, and the uv (location 3) or (0, 0).
                        super::scene::bind_material(gl, header.material);
                        match header.offsets[3] {
                            Some(uv) => {
                                gl.enable_vertex_attrib_array(3);
                                gl.bind_vertex_buffer(3, state::buffer(header.vertex_buffer), uv as i32, ATTRIBUTE_SIZES[3] as i32);
                            }
                            None => {
                                gl.disable_vertex_attrib_array(3);
                                gl.vertex_attrib_4_f32(3, 0.0, 0.0, 0.0, 1.0);
                            }
                        }
                    }
                    let instance_offset = i32::try_from(u64::from(first_instance) * INSTANCE_SIZE)
                        .map_err(|_| Error::InvalidArgument("more than 2 GiB of instances in one frame".into()))?;
                    gl.bind_vertex_buffer(4, Some(instances), instance_offset, INSTANCE_SIZE as i32);
                    gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, state::buffer(header.index_buffer));
                    let mode = state::mode(header.key.topology);
                    gl.draw_elements_instanced(mode, header.index_count as i32, glow::UNSIGNED_INT, 0, count as i32);
                }
            }
            gl.disable(glow::SCISSOR_TEST);
            gl.disable(glow::POLYGON_OFFSET_FILL);
            self.drawn = signature;
            target.rebind(gl);
            gl.active_texture(glow::TEXTURE0 + SHADOW_UNIT);
            gl.bind_texture(glow::TEXTURE_2D_ARRAY, Some(texture));
            gl.bind_sampler(SHADOW_UNIT, None);
        }
        Ok(())
    }

    /// Draws the shadow maps small over the frame (`DebugView::ShadowMaps`): the array at unit
    /// 0 through a sampler without comparison, one quad per inset.
    ///
    /// # Safety
    /// `gl` is current; the target is bound.
    pub unsafe fn draw_insets(&mut self, gl: &glow::Context, insets: &[ShadowInset]) -> Result<()> {
        let Some((texture, _, _)) = self.texture else { return Ok(()) };
        // SAFETY: the caller guarantees a current context.
        unsafe {
            let (program, sampler) = match self.insets {
                Some(made) => made,
                None => {
                    let (vs, fs) = (builtin_gl("shadow_inset.vert")?, builtin_gl("shadow_inset.frag")?);
                    let program = program::link(gl, "shadow insets", ("shadow_inset.vert", vs), ("shadow_inset.frag", fs))?;
                    let sampler = gl.create_sampler().map_err(|e| Error::Gl(format!("glCreateSampler shadow insets: {e}")))?;
                    for (name, value) in [
                        (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
                        (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
                        (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
                        (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
                        (glow::TEXTURE_COMPARE_MODE, glow::NONE),
                    ] {
                        gl.sampler_parameter_i32(sampler, name, value as i32);
                    }
                    self.insets = Some((program, sampler));
                    (program, sampler)
                }
            };
            gl.use_program(Some(program));
            state::apply(gl, &INSET_STATE);
            gl.active_texture(glow::TEXTURE0 + INSET_UNIT);
            gl.bind_texture(glow::TEXTURE_2D_ARRAY, Some(texture));
            gl.bind_sampler(INSET_UNIT, Some(sampler));
            for inset in insets {
                self.push.upload(gl, bytemuck::bytes_of(inset));
                gl.bind_buffer_base(glow::UNIFORM_BUFFER, super::PUSH_CONSTANT_BINDING, Some(self.push.buffer));
                gl.draw_arrays(glow::TRIANGLE_STRIP, 0, 4);
            }
            gl.bind_sampler(INSET_UNIT, None);
        }
        Ok(())
    }

    /// The depth array, grown to hold `size`² texels × `layers` (never shrunk).
    ///
    /// # Safety
    /// `gl` is current.
    unsafe fn maps(&mut self, gl: &glow::Context, size: u32, layers: u32) -> Result<glow::Texture> {
        if let Some((texture, have_size, have_layers)) = self.texture
            && have_size >= size
            && have_layers >= layers
        {
            return Ok(texture);
        }
        let (old_size, old_layers) = self.texture.map_or((0, 0), |t| (t.1, t.2));
        let (size, layers) = (size.max(old_size), layers.max(old_layers));
        // SAFETY: the caller guarantees a current context; the old texture is only read by
        // commands already issued, which GL orders before its deletion.
        unsafe {
            let max = gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE) as u32;
            if size > max {
                return Err(Error::InvalidArgument(format!("shadow maps of {size} texels exceed the context's {max}")));
            }
            if let Some((old, _, _)) = self.texture.take() {
                gl.delete_texture(old);
            }
            self.drawn = None;
            self.checked = false;
            let texture = gl.create_texture().map_err(|e| Error::Gl(format!("glCreateTexture shadow maps: {e}")))?;
            gl.bind_texture(glow::TEXTURE_2D_ARRAY, Some(texture));
            gl.tex_storage_3d(glow::TEXTURE_2D_ARRAY, 1, glow::DEPTH_COMPONENT32F, size as i32, size as i32, layers as i32);
            for (name, value) in [
                // The shaders filter (gathers), as on Vulkan.
                (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
                (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
                (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
                (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
                (glow::TEXTURE_COMPARE_MODE, glow::COMPARE_REF_TO_TEXTURE),
                (glow::TEXTURE_COMPARE_FUNC, glow::LEQUAL),
            ] {
                gl.tex_parameter_i32(glow::TEXTURE_2D_ARRAY, name, value as i32);
            }
            gl.object_label(glow::TEXTURE, texture.0.get(), Some("shadow maps"));
            self.texture = Some((texture, size, layers));
            Ok(texture)
        }
    }

    /// # Safety
    /// `gl` is current.
    unsafe fn program(&mut self, gl: &glow::Context, cutout: bool) -> Result<glow::Program> {
        if let Some(p) = self.programs[usize::from(cutout)] {
            return Ok(p);
        }
        let (vs, fs) = if cutout { ("shadow_mask.vert", "shadow_mask.frag") } else { ("shadow.vert", "shadow.frag") };
        // SAFETY: the caller guarantees a current context.
        let program = unsafe { program::link(gl, "shadow view", (vs, builtin_gl(vs)?), (fs, builtin_gl(fs)?))? };
        self.programs[usize::from(cutout)] = Some(program);
        Ok(program)
    }

    /// Deletes the casters' and insets' programs (hot reload: linked again at next use).
    ///
    /// # Safety
    /// `gl` is current on this thread.
    pub unsafe fn forget_programs(&mut self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            for program in self.programs.iter_mut().filter_map(Option::take) {
                gl.delete_program(program);
            }
            if let Some((program, sampler)) = self.insets.take() {
                gl.delete_program(program);
                gl.delete_sampler(sampler);
            }
        }
    }

    /// # Safety
    /// `gl` is the context these names were made in, current on this thread; call once.
    pub unsafe fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the caller guarantees a current context.
        unsafe {
            if let Some((texture, _, _)) = self.texture {
                gl.delete_texture(texture);
            }
            for program in self.programs.into_iter().flatten() {
                gl.delete_program(program);
            }
            if let Some((program, sampler)) = self.insets {
                gl.delete_program(program);
                gl.delete_sampler(sampler);
            }
            gl.delete_framebuffer(self.framebuffer);
            self.push.destroy(gl);
        }
    }
}
