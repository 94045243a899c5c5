//! The scene batch: meshes drawn with materials under a camera and lights.
//!
//! Opaque and cut-out draws are grouped as they arrive by pipeline, material and mesh, each
//! group one instanced draw (model matrices in a per-frame instance stream, read by the vertex
//! stage only); blended draws come after them, back to front. The per-frame uniforms and the
//! lights (no fixed cap) are laid out here for `shaders/include/frame.glsl` and `phong.glsl`.

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, UVec4, Vec2, Vec3, Vec4};

use super::MaterialBinding;
use super::arena::InstanceArena;
use super::shadow::{ShadowInset, ShadowSignature, ShadowView};
use crate::backend::desc::{Blend, Cull, RenderState, Topology};

/// Attribute streams a mesh can have: position, normal, colour, uv, tangent.
pub const ATTRIBUTE_STREAMS: usize = 5;

/// Bytes per vertex of each attribute stream of a mesh: position, normal, colour, uv, tangent.
pub const ATTRIBUTE_SIZES: [u32; ATTRIBUTE_STREAMS] = [12, 12, 16, 8, 16];

/// The vertex-shader location of the tangent stream (`shaders/include/lit_vert.glsl`): after
/// the instance's (4–8) and the point size (9), read by the normal-mapped variants only.
pub const TANGENT_LOCATION: u32 = 10;

/// What the lit shaders read for an attribute a mesh lacks (both backends): normal +Y, white,
/// uv 0. (Tangents are never absent where they are read: see [`PipelineKey::normal_map`].)
pub const ABSENT_NORMAL: Vec3 = Vec3::Y;
/// See [`ABSENT_NORMAL`].
pub const ABSENT_COLOR: Vec4 = Vec4::ONE;
/// See [`ABSENT_NORMAL`].
pub const ABSENT_UV: Vec2 = Vec2::ZERO;

/// Per-frame uniforms (`shaders/include/frame.glsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    view_projection: Mat4,
    camera_position: Vec4,
    ambient: Vec4,
    counts: UVec4,
    fog_color: Vec4,
    fog: Vec4,
    exposure: Vec4,
}

/// A frame's distance fog as the lit shaders read it (`shaders/include/frame.glsl`): its form
/// (a specialization constant, [`LightLayout::fog`]), linear colour and parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GpuFog {
    /// [`GpuFog::NONE`], [`GpuFog::LINEAR`], [`GpuFog::EXPONENTIAL`] or
    /// [`GpuFog::EXPONENTIAL_SQUARED`].
    pub mode: u32,
    /// rgb linear colour.
    pub color: Vec4,
    /// x end, y 1/(end − start) (linear); z density (exponential forms).
    pub params: Vec4,
}

impl GpuFog {
    /// No fog: the shaders skip it entirely.
    pub const NONE: u32 = 0;
    /// Linear from start to end.
    pub const LINEAR: u32 = 1;
    /// `e^(−density·d)`.
    pub const EXPONENTIAL: u32 = 2;
    /// `e^(−(density·d)²)`.
    pub const EXPONENTIAL_SQUARED: u32 = 3;
}

/// The frame's sky as `shaders/sky.vert`, `sky.frag` and `sky_cube.frag` read it (push
/// constants, 112 bytes; a cube map reads `zenith` as its tint):
/// drawn after the opaque draws, before the blended ones.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct GpuSky {
    /// Clip → world, to turn each pixel into a view direction.
    pub inverse_view_projection: Mat4,
    /// rgb linear colour straight up.
    pub zenith: Vec4,
    /// rgb linear colour at the horizon.
    pub horizon: Vec4,
    /// rgb linear colour straight down.
    pub ground: Vec4,
}

/// The sky's render state (both backends): behind everything drawn, writing no depth.
pub const SKY_STATE: RenderState = RenderState {
    topology: Topology::Triangles,
    cull: Cull::None,
    wireframe: false,
    depth_test: true,
    depth_write: false,
    blend: Blend::Opaque,
};

/// Size of [`FrameUniforms`] in bytes.
pub const FRAME_UNIFORMS_SIZE: u64 = std::mem::size_of::<FrameUniforms>() as u64;

/// One light as the fragment shader reads it (std430, 96 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz position.
    pub position: Vec4,
    /// xyz unit direction of travel.
    pub direction: Vec4,
    /// rgb linear colour × intensity.
    pub color: Vec4,
    /// constant, linear, quadratic, kind (0 directional, 1 point, 2 spot).
    pub attenuation: Vec4,
    /// cos(inner), cos(outer), 1/range (> 0: a `(1 − d/range)²` window), 1/(cos(inner) −
    /// cos(outer)) (spot lights).
    pub cone: Vec4,
    /// x its first shadow view (< 0: casts none), y how many (cascades; 6 cube faces; 1), z
    /// its filter (0 bilinear, 1 tent, 2 nearest: `render::shadow::ShadowFilter`).
    pub shadow: Vec4,
}

const _: () = assert!(std::mem::size_of::<GpuLight>() == 96);

impl GpuLight {
    /// What [`GpuLight::shadow`] holds for a light without shadows.
    pub const NO_SHADOW: Vec4 = Vec4::new(-1.0, 0.0, 0.0, 0.0);
}

/// Lights the lit shaders' uniform block holds (`MAX_UNIFORM_LIGHTS` in
/// `shaders/include/phong.glsl`); a frame with more reads them from a storage buffer.
pub const MAX_UNIFORM_LIGHTS: usize = 128;

/// A kind with more lights than this has its count read at run time instead of fixed in the
/// shader (a fixed count folds the shader's loops: fast to run, slower to build for large
/// counts).
pub const MAX_FIXED_LIGHTS: u32 = 16;

/// The specialization value meaning "read the count from the frame uniforms".
const LIGHTS_DYNAMIC: u32 = u32::MAX;

/// How a frame's lights reach the lit shaders: how many of each kind (directional, point,
/// spot), whether they are in the storage buffer (more than [`MAX_UNIFORM_LIGHTS`]), which
/// falloff forms the point and spot lights use — and the frame's fog form, the other per-frame
/// choice the shaders fold. Part of the scene pipelines' cache key: a new layout builds new
/// pipelines at first use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct LightLayout {
    /// Lights of each kind, `MAX_FIXED_LIGHTS + 1` standing for "more" (read at run time).
    pub counts: [u32; 3],
    /// The lights are in the storage buffer.
    pub storage: bool,
    /// Some light has a range (a `(1 − d/range)²` window).
    pub windowed: bool,
    /// Some light has an inverse-polynomial falloff other than 1 (a division per fragment).
    pub inverse: bool,
    /// The fog's form ([`GpuFog::mode`]); [`GpuFog::NONE`] costs nothing per fragment.
    pub fog: u32,
    /// Lights of each kind that cast shadows (the first ones of their kind, [`SceneBatch::prepare`]):
    /// the shaders look shadows up for those alone, a choice made when the pipeline is built —
    /// llvmpipe runs both sides of a branch it cannot prove the same for every pixel.
    pub shadowed: [u32; 3],
    /// The shadow-cascade debug view is on.
    pub debug_cascades: bool,
    /// The frame's tonemap (`render::tonemap::Tonemap::mode`; 0 off).
    pub tonemap: u32,
    /// The frame has an environment (image-based light for metallic-roughness materials).
    pub ibl: bool,
    /// Which shadowed lights filter with the tent (`render::shadow::ShadowFilter::Tent`): bit
    /// `d` for the `d`-th shadowed directional light, `4 + p` for the `p`-th point light,
    /// `8 + s` for the `s`-th spot light (`SHADOW_TENT` in `shaders/include/shadow.glsl`).
    pub tent: u32,
    /// Which shadowed lights take the nearest texel's comparison alone
    /// (`render::shadow::ShadowFilter::Nearest`), bits as [`Self::tent`]'s (`SHADOW_NEAREST`).
    pub nearest: u32,
}

impl LightLayout {
    /// The lit shaders' light, fog, shadow, debug-view and tonemap specialization constants
    /// and image-based light (ids 4–9, 11–15, 17, 19–21).
    pub fn specialization(&self) -> [(u32, u32); 15] {
        let count = |n: u32| if n > MAX_FIXED_LIGHTS { LIGHTS_DYNAMIC } else { n };
        [
            (4, count(self.counts[0])),
            (5, count(self.counts[1])),
            (6, count(self.counts[2])),
            (7, self.storage as u32),
            (8, self.windowed as u32),
            (9, self.inverse as u32),
            (11, self.fog),
            (12, self.shadowed[0]),
            (13, self.shadowed[1]),
            (14, self.shadowed[2]),
            (15, self.debug_cascades as u32),
            (17, self.tent),
            (19, self.tonemap),
            (20, self.ibl as u32),
            (21, self.nearest),
        ]
    }
}

/// A scene pipeline's specialization constants: `(constant_id, value)`.
pub type SceneSpecialization = [(u32, u32); 22];

/// All specialization constants of a scene pipeline: the draw's and the frame's lights'.
pub fn scene_specialization(key: &PipelineKey, lights: &LightLayout) -> SceneSpecialization {
    let (k, l) = (key.specialization(), lights.specialization());
    [
        k[0], k[1], k[2], k[3], k[4], k[5], k[6], l[0], l[1], l[2], l[3], l[4], l[5], l[6], l[7], l[8], l[9], l[10], l[11], l[12], l[13],
        l[14],
    ]
}

/// A light's kind as `shaders/include/phong.glsl` numbers it: 0 directional, 1 point, 2 spot.
fn light_kind(light: &GpuLight) -> u32 {
    light.attenuation.w as u32
}

/// Whether a light casts shadows (has shadow views).
fn casts(light: &GpuLight) -> bool {
    light.shadow.x >= 0.0
}

/// Bytes of one [`GpuLight`].
pub const LIGHT_SIZE: u64 = std::mem::size_of::<GpuLight>() as u64;

/// Per-instance data (`shaders/include/lit_vert.glsl`, locations 4–8): 80 bytes, the matrix
/// and colour only. What is the same for every instance of a draw (a point mesh's size) is in
/// its [`DrawHeader`] instead: each byte here is written, copied and fetched per instance.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Instance {
    model: Mat4,
    /// The material's diffuse colour × the instance's tint: linear (converted once per
    /// instance, not per vertex or fragment), and alpha.
    color: Vec4,
}

const _: () = assert!(std::mem::size_of::<Instance>() == 80);

impl Instance {
    /// One copy at `model`, in `color` (linear).
    pub fn new(model: Mat4, color: Vec4) -> Self {
        Instance { model, color }
    }
}

/// Bytes of one [`Instance`].
pub const INSTANCE_SIZE: u64 = std::mem::size_of::<Instance>() as u64;

/// What selects a scene pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Bit `a` set for each attribute stream the mesh has (position, normal, colour, uv).
    pub mask: u8,
    /// The mesh's topology.
    pub topology: Topology,
    /// Alpha blended (sorted, no depth write).
    pub blend: bool,
    /// Alpha cut-out (the shader variant that discards).
    pub cutout: bool,
    /// Back faces drawn.
    pub double_sided: bool,
    /// Debug wireframe.
    pub wireframe: bool,
    /// The material samples a diffuse map (else its colour alone).
    pub diffuse_map: bool,
    /// The material samples a specular map.
    pub specular_map: bool,
    /// The material samples a normal map (and the mesh has tangents: without them the draw
    /// is made without the map, and the frame fails naming both).
    pub normal_map: bool,
    /// The material samples an emissive map.
    pub emissive_map: bool,
    /// The material samples an ambient-occlusion map.
    pub occlusion_map: bool,
    /// Lit (else the unlit colour).
    pub lit: bool,
    /// Lit by metallic-roughness (Cook-Torrance) instead of Phong.
    pub pbr: bool,
}

/// The lit fragment shader's specialization constants (`shaders/include/lit_frag.glsl`).
const SPEC_DIFFUSE_MAP: u32 = 0;
const SPEC_SPECULAR_MAP: u32 = 1;
const SPEC_EMISSIVE_MAP: u32 = 2;
const SPEC_LIT: u32 = 3;
const SPEC_BACK_FACES: u32 = 10;
const SPEC_OCCLUSION_MAP: u32 = 16;
const SPEC_PBR: u32 = 18;

impl PipelineKey {
    /// The lit shaders' specialization constants for this key: only what the draw uses is
    /// shaded (no sampling of absent maps, no lights for unlit materials, no facing test where
    /// back faces are culled). Vertex colours select the shader files instead
    /// ([`Self::vertex_shader`]): they change the stages' interface.
    pub fn specialization(&self) -> [(u32, u32); 7] {
        [
            (SPEC_DIFFUSE_MAP, self.diffuse_map as u32),
            (SPEC_SPECULAR_MAP, self.specular_map as u32),
            (SPEC_EMISSIVE_MAP, self.emissive_map as u32),
            (SPEC_LIT, self.lit as u32),
            (SPEC_BACK_FACES, (self.state().cull == Cull::None) as u32),
            (SPEC_OCCLUSION_MAP, self.occlusion_map as u32),
            (SPEC_PBR, self.pbr as u32),
        ]
    }

    /// The fixed-function state this key draws with: culling only for single-sided, filled
    /// triangles; depth written unless blended.
    pub fn state(&self) -> RenderState {
        let triangles = self.topology.is_triangles();
        RenderState {
            topology: self.topology,
            cull: if self.double_sided || !triangles || self.wireframe { Cull::None } else { Cull::Back },
            wireframe: self.wireframe && triangles,
            depth_test: true,
            depth_write: !self.blend,
            blend: if self.blend { Blend::Alpha } else { Blend::Opaque },
        }
    }

    /// The mesh has vertex colours (attribute stream 2).
    pub fn vertex_colors(&self) -> bool {
        self.mask & (1 << 2) != 0
    }

    /// The built-in vertex shader this key uses: with a point size for points, the colour
    /// interpolated (`_colored`) for meshes with vertex colours, else flat per instance (a
    /// varying written or not costs llvmpipe per vertex, so each variant declares only its own).
    /// Normal-mapped meshes add a tangent (`_normal_mapped`, triangles only).
    pub fn vertex_shader(&self) -> &'static str {
        match (self.topology == Topology::Points, self.vertex_colors(), self.normal_map) {
            (false, false, false) => "lit.vert",
            (false, true, false) => "lit_colored.vert",
            (false, false, true) => "lit_normal_mapped.vert",
            (false, true, true) => "lit_colored_normal_mapped.vert",
            (true, false, _) => "lit_points.vert",
            (true, true, _) => "lit_points_colored.vert",
        }
    }

    /// The built-in fragment shader this key uses (matching [`Self::vertex_shader`]'s colour
    /// and tangent).
    pub fn fragment_shader(&self) -> &'static str {
        let normal_map = self.normal_map && self.topology != Topology::Points;
        match (self.cutout, self.vertex_colors(), normal_map) {
            (false, false, false) => "lit.frag",
            (false, true, false) => "lit_colored.frag",
            (true, false, false) => "lit_mask.frag",
            (true, true, false) => "lit_mask_colored.frag",
            (false, false, true) => "lit_normal_mapped.frag",
            (false, true, true) => "lit_colored_normal_mapped.frag",
            (true, false, true) => "lit_mask_normal_mapped.frag",
            (true, true, true) => "lit_mask_colored_normal_mapped.frag",
        }
    }

    /// A debug name for the pipeline.
    pub fn name(&self) -> String {
        format!(
            "scene.lit mask{:05b} {:?} blend{} ds{} wire{} maps{}{}{}{}{} lit{} pbr{}",
            self.mask,
            self.topology,
            self.blend as u8,
            self.double_sided as u8,
            self.wireframe as u8,
            self.diffuse_map as u8,
            self.specular_map as u8,
            self.normal_map as u8,
            self.emissive_map as u8,
            self.occlusion_map as u8,
            self.lit as u8,
            self.pbr as u8
        )
    }
}

/// What one draw of a mesh with a material needs, as copies of handles.
#[derive(Debug, Clone, Copy)]
pub struct DrawHeader {
    /// Pipeline selection.
    pub key: PipelineKey,
    /// The mesh's vertex buffer (every present attribute stream in it).
    pub vertex_buffer: u64,
    /// Byte offset of each attribute stream in it (position, normal, colour, uv, tangent),
    /// `None` when absent.
    pub offsets: [Option<u64>; ATTRIBUTE_STREAMS],
    /// The mesh's `u32` index buffer.
    pub index_buffer: u64,
    /// Indices to draw.
    pub index_count: u32,
    /// Primitives one instance makes (for [`SceneBatch::stats`]).
    pub primitives: u32,
    /// The material.
    pub material: MaterialBinding,
    /// Diameter of points in pixels (point meshes; the points vertex stage reads it at
    /// location 9 as one value for the whole draw).
    pub point_size: f32,
}

/// One instanced draw of a frame: its header, first instance and instance count.
pub type PreparedDraw = (DrawHeader, u32, u32);

/// Draws of one mesh with one material under one pipeline: one instanced draw, or two when
/// some of its instances arrived after another group's had been written to the arena.
#[derive(Debug)]
struct Group {
    header: DrawHeader,
    /// Its instances in the arena: `run.0..run.0 + run.1`.
    run: (u32, u32),
    /// The rest, copied into the stream after the arena's.
    instances: Vec<Instance>,
}

/// (material id, mesh id, wireframe): what makes draws mergeable (their pipeline key follows).
type GroupId = (u64, u64, bool);

/// The scene state of one frame, filled by the pass. Opaque and cut-out draws are grouped as
/// they arrive (no sort, one copy of each matrix); blended ones are kept apart for sorting.
/// Its allocations are reused frame after frame.
#[derive(Debug)]
pub struct SceneBatch {
    groups: Vec<Group>,
    group_index: HashMap<GroupId, usize>,
    last: Option<(GroupId, usize)>,
    /// This frame's instance stream, where the backend maps one ([`InstanceArena`]).
    arena: Option<InstanceArena>,
    /// The group whose run ends at the arena's end (the only one that can grow it).
    tail: Option<usize>,
    blended: Vec<(DrawHeader, Instance, f32)>,
    /// Instance lists of last frame's groups, emptied, for this frame's: without them every
    /// frame would grow each list from nothing (a third of the CPU time of 10,000 entities).
    spare: Vec<Vec<Instance>>,
    /// This frame's lights.
    pub lights: Vec<GpuLight>,
    /// The camera's view-projection matrix.
    pub view_projection: Mat4,
    /// The camera's world position.
    pub camera_position: Vec3,
    /// Ambient light, sRGB.
    pub ambient: Vec3,
    /// Debug wireframe for this frame's draws.
    pub wireframe: bool,
    /// This frame's distance fog (mode [`GpuFog::NONE`]: none).
    pub fog: GpuFog,
    /// This frame's shadow views, in layer order (`super::shadow`).
    pub shadow_views: Vec<ShadowView>,
    /// World-space box around every shadow caster drawn this frame (`min`, `max`), for
    /// skipping views that hold none.
    pub caster_bounds: Option<(Vec3, Vec3)>,
    /// Shadow maps to show on screen this frame (`DebugView::ShadowMaps`), after the scene.
    pub shadow_insets: Vec<ShadowInset>,
    /// The casters added so far ([`Self::add_caster`]).
    pub caster_signature: ShadowSignature,
    /// What this frame's shadow maps hold (its views over its casters), when every caster was
    /// tracked: the backends skip drawing maps that already hold it.
    pub shadow_signature: Option<ShadowSignature>,
    /// This frame's sky, if it has one.
    pub sky: Option<GpuSky>,
    /// Its cube map (`shaders/sky_cube.frag`), when it has one: else the gradient (`sky.frag`).
    pub sky_map: Option<super::TextureBinding>,
    /// Tint pixels by shadow cascade (a debug view).
    pub debug_cascades: bool,
    /// This frame's tonemap mode (0 off) and exposure.
    pub tonemap: (u32, f32),
    /// The environment's prefiltered atlas and split-sum table (`shaders/include/ibl.glsl`,
    /// set 0 bindings 5 and 6): white 1×1 textures when the frame has none (the render layer
    /// sets them every frame), and its intensity (0: none).
    pub environment: ([super::TextureHandle; 2], f32),
}

impl Default for SceneBatch {
    fn default() -> Self {
        SceneBatch {
            groups: Vec::new(),
            group_index: HashMap::new(),
            last: None,
            arena: None,
            tail: None,
            blended: Vec::new(),
            spare: Vec::new(),
            lights: Vec::new(),
            view_projection: Mat4::IDENTITY,
            camera_position: Vec3::ZERO,
            ambient: Vec3::splat(0.1),
            wireframe: false,
            fog: GpuFog::default(),
            shadow_views: Vec::new(),
            caster_bounds: None,
            caster_signature: ShadowSignature::default(),
            shadow_signature: None,
            shadow_insets: Vec::new(),
            sky: None,
            sky_map: None,
            debug_cascades: false,
            tonemap: (0, 1.0),
            environment: Default::default(),
        }
    }
}

impl SceneBatch {
    /// Queues one draw. `ids` are the material's and mesh's ids (what groups draws); `color`
    /// is the instance's colour (linear: the material's diffuse colour × its tint); `center` is
    /// the mesh's world-space centre (for sorting blended draws).
    pub fn push(&mut self, header: DrawHeader, ids: (u64, u64), transform: Mat4, color: Vec4, center: Vec3) {
        let blend = header.key.blend;
        self.push_lazy(ids, blend, || header, Instance::new(transform, color), center);
    }

    /// [`Self::push`] for the hot path: the header is made only when the draw starts a group (or
    /// is blended), since the ids and this frame's wireframe switch already say which group it
    /// joins — a draw's key follows from its mesh, its material and the switch. Always inlined:
    /// called out of line, the header's closure is built (all its captures copied) per instance.
    #[inline(always)]
    pub fn push_lazy(&mut self, ids: (u64, u64), blend: bool, header: impl FnOnce() -> DrawHeader, instance: Instance, center: Vec3) {
        if blend {
            let distance = center.distance_squared(self.camera_position);
            self.blended.push((header(), instance, distance));
            return;
        }
        let id = (ids.0, ids.1, self.wireframe);
        let index = match self.last {
            Some((last, i)) if last == id => i,
            _ => {
                let next = self.groups.len();
                let i = *self.group_index.entry(id).or_insert(next);
                if i == next {
                    self.groups.push(Group { header: header(), run: (0, 0), instances: self.spare.pop().unwrap_or_default() });
                }
                self.last = Some((id, i));
                i
            }
        };
        let group = &mut self.groups[index];
        // Straight into the stream if this group's run can grow there (it is the last one
        // written, or new), else into its list.
        if let Some(arena) = &mut self.arena {
            let fresh = group.run.1 == 0 && group.instances.is_empty();
            if (self.tail == Some(index) || fresh) && arena.push(instance) {
                if fresh {
                    group.run.0 = arena.len() as u32 - 1;
                    self.tail = Some(index);
                }
                group.run.1 += 1;
                return;
            }
        }
        group.instances.push(instance);
    }

    /// Adds a caster drawn while the frame has shadowed lights: grows [`Self::caster_bounds`]
    /// by its world box and folds its (mesh, material) ids and transform into the casters'
    /// signature.
    pub fn add_caster(&mut self, min: Vec3, max: Vec3, ids: (u64, u64), transform: &Mat4) {
        self.caster_bounds = Some(match self.caster_bounds {
            Some((a, b)) => (a.min(min), b.max(max)),
            None => (min, max),
        });
        self.caster_signature.add_caster(ids, transform);
    }

    /// Lets the batch write instances straight into `arena` (from the backend, for this frame).
    pub fn set_arena(&mut self, arena: Option<InstanceArena>) {
        self.arena = arena;
    }

    /// The arena, handed back to the backend: the first [`InstanceArena::len`] instances of the
    /// stream are already in it, and [`Self::write_instances`] writes the rest after them.
    pub fn arena(&self) -> Option<&InstanceArena> {
        self.arena.as_ref()
    }

    /// Empties the batch for reuse, keeping its allocations.
    pub fn clear(&mut self) {
        for mut group in self.groups.drain(..) {
            group.instances.clear();
            self.spare.push(group.instances);
        }
        self.group_index.clear();
        self.last = None;
        // The memory was this frame's only: the next one gets its own.
        self.arena = None;
        self.tail = None;
        self.blended.clear();
        self.lights.clear();
        self.shadow_views.clear();
        self.caster_bounds = None;
        self.caster_signature = ShadowSignature::default();
        self.shadow_signature = None;
        self.shadow_insets.clear();
        self.sky = None;
        self.sky_map = None;
        self.debug_cascades = false;
        self.tonemap = (0, 1.0);
        self.environment.1 = 0.0;
        let defaults = SceneBatch::default();
        (self.view_projection, self.camera_position, self.ambient, self.wireframe, self.fog) =
            (defaults.view_projection, defaults.camera_position, defaults.ambient, defaults.wireframe, defaults.fog);
    }

    /// No draws queued, no sky and no insets.
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty() && self.blended.is_empty() && self.sky.is_none() && self.shadow_insets.is_empty()
    }

    /// Where the sky goes in [`Self::prepare`]'s list: before the first blended draw.
    pub fn sky_position(draws: &[PreparedDraw]) -> usize {
        draws.iter().position(|(h, _, _)| h.key.blend).unwrap_or(draws.len())
    }

    /// Sorts blended draws back to front and lists the frame's draws: opaque groups in arrival
    /// order (first their runs in the arena, then what is in their lists), then blended ones,
    /// with their ranges in the instance stream ([`Self::write_instances`]). Groups the lights
    /// by kind — directional, point, spot; in each kind those casting shadows first, then in
    /// the order added — as the lit shaders read them (one branch-free loop per kind). Returns
    /// the number of instances.
    pub fn prepare(&mut self, draws: &mut Vec<PreparedDraw>) -> usize {
        self.blended.sort_by(|a, b| b.2.total_cmp(&a.2));
        self.lights.sort_by_key(|l| (light_kind(l), !casts(l)));
        draws.clear();
        for g in self.groups.iter().filter(|g| g.run.1 > 0) {
            draws.push((g.header, g.run.0, g.run.1));
        }
        let mut first = self.arena.as_ref().map_or(0, InstanceArena::len) as u32;
        for g in self.groups.iter().filter(|g| !g.instances.is_empty()) {
            draws.push((g.header, first, g.instances.len() as u32));
            first += g.instances.len() as u32;
        }
        for (header, _, _) in &self.blended {
            draws.push((*header, first, 1));
            first += 1;
        }
        first as usize
    }

    /// This frame's draw counts, in [`Self::prepare`]'s order without building its list (what
    /// the backends draw: one call per prepared draw, a pipeline bound where the key changes
    /// and a material where it changes). Text, culling, pipelines created and time are added by
    /// the render layer.
    pub fn stats(&self) -> super::FrameStats {
        let mut stats = super::FrameStats { frames: 1, shadow_views: self.shadow_views.len() as u64, ..Default::default() };
        let mut last: Option<(PipelineKey, MaterialBinding)> = None;
        let runs = self.groups.iter().filter(|g| g.run.1 > 0).map(|g| (&g.header, u64::from(g.run.1)));
        let rest = self.groups.iter().filter(|g| !g.instances.is_empty()).map(|g| (&g.header, g.instances.len() as u64));
        let blended = self.blended.iter().map(|(h, _, _)| (h, 1u64));
        for (header, count) in runs.chain(rest).chain(blended) {
            stats.scene_draws += 1;
            stats.instances += count;
            let n = u64::from(header.primitives) * count;
            match header.key.topology {
                Topology::Triangles | Topology::TriangleStrip => stats.triangles += n,
                Topology::Lines | Topology::LineStrip => stats.lines += n,
                Topology::Points => stats.points += n,
            }
            if last.map(|l| l.0) != Some(header.key) {
                stats.pipelines_bound += 1;
            }
            if last.map(|l| l.1) != Some(header.material) {
                stats.material_binds += 1;
            }
            last = Some((header.key, header.material));
        }
        stats.draw_calls = stats.scene_draws + u64::from(self.sky.is_some());
        let lights = (self.lights.len() as u64).max(1) * LIGHT_SIZE;
        stats.bytes_uploaded = stats.instances * INSTANCE_SIZE + FRAME_UNIFORMS_SIZE + lights + stats.shadow_views * 16 * 8;
        stats
    }

    /// Writes every instance not already in the arena, in [`Self::prepare`] order, into `out`
    /// (the whole stream: at least `count × INSTANCE_SIZE` bytes), after the arena's.
    pub fn write_instances(&self, out: &mut [u8]) {
        let mut offset = self.arena.as_ref().map_or(0, InstanceArena::len) * INSTANCE_SIZE as usize;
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

    fn shadowed_counts(&self) -> [u32; 3] {
        let count = |k: u32| self.lights.iter().filter(|l| light_kind(l) == k && casts(l)).count() as u32;
        [count(0), count(1), count(2)]
    }

    /// [`LightLayout::tent`] (`filter` 1) or [`LightLayout::nearest`] (2): the shadowed lights
    /// of each kind come first, in order.
    fn filter_bits(&self, filter: f32) -> u32 {
        let mut rank = [0u32; 3];
        let mut bits = 0;
        for l in self.lights.iter().filter(|l| casts(l)) {
            let kind = light_kind(l).min(2) as usize;
            if (l.shadow.z - filter).abs() < 0.5 {
                bits |= 1 << ([0, 4, 8][kind] + rank[kind]);
            }
            rank[kind] += 1;
        }
        bits
    }

    fn light_counts(&self) -> [u32; 3] {
        let count = |k: u32| self.lights.iter().filter(|l| light_kind(l) == k).count() as u32;
        [count(0), count(1), count(2)]
    }

    /// The frame's uniform block, with the count of each kind of light (grouped by
    /// [`Self::prepare`]).
    pub fn uniforms(&self) -> FrameUniforms {
        let [d, p, s] = self.light_counts();
        FrameUniforms {
            view_projection: self.view_projection,
            camera_position: self.camera_position.extend(1.0),
            ambient: crate::color::linear_rgb(self.ambient).extend(1.0),
            counts: UVec4::new(d, p, s, self.lights.len() as u32),
            fog_color: self.fog.color,
            fog: self.fog.params,
            exposure: Vec4::new(self.tonemap.1, self.environment.1, 0.0, 0.0),
        }
    }

    /// How this frame's lights reach the shaders (after [`Self::prepare`]).
    pub fn light_layout(&self) -> LightLayout {
        let counts = self.light_counts().map(|n| n.min(MAX_FIXED_LIGHTS + 1));
        let falloff = self.lights.iter().filter(|l| light_kind(l) != 0);
        let (mut windowed, mut inverse) = (false, false);
        for l in falloff {
            windowed |= l.cone.z > 0.0;
            inverse |= l.attenuation.truncate() != Vec3::X;
        }
        let shadowed = self.shadowed_counts();
        LightLayout {
            counts,
            storage: self.lights.len() > MAX_UNIFORM_LIGHTS,
            windowed,
            inverse,
            fog: self.fog.mode,
            shadowed,
            debug_cascades: self.debug_cascades,
            tonemap: self.tonemap.0,
            ibl: self.environment.1 > 0.0,
            tent: self.filter_bits(1.0),
            nearest: self.filter_bits(2.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KEY: PipelineKey = PipelineKey {
        mask: 1,
        topology: Topology::Triangles,
        blend: false,
        cutout: false,
        double_sided: false,
        wireframe: false,
        diffuse_map: false,
        specular_map: false,
        normal_map: false,
        emissive_map: false,
        occlusion_map: false,
        lit: true,
        pbr: false,
    };

    #[test]
    fn the_shader_holds_as_many_uniform_lights_as_the_host_thinks() {
        let phong = include_str!("../../../shaders/include/phong.glsl");
        assert!(phong.contains(&format!("#define MAX_UNIFORM_LIGHTS {MAX_UNIFORM_LIGHTS}\n")));
    }

    #[test]
    fn the_shader_writes_out_every_light_that_may_cast_shadows() {
        let lit = include_str!("../../../shaders/include/lit_frag.glsl");
        let count = crate::backend::batch::MAX_SHADOWED_LIGHTS;
        let last = count - 1;
        assert!(lit.contains(&format!("M({last}u)\n")) && !lit.contains(&format!("M({count}u)")));
    }

    #[test]
    fn tent_filtered_lights_set_their_bit_by_kind_and_rank() {
        let light = |kind: f32, tent: bool| GpuLight {
            position: Vec4::W,
            direction: Vec4::NEG_Y,
            color: Vec4::ONE,
            attenuation: Vec4::new(1.0, 0.0, 0.0, kind),
            cone: Vec4::ZERO,
            shadow: Vec4::new(0.0, 1.0, f32::from(u8::from(tent)), 0.0),
        };
        let mut batch = SceneBatch::default();
        // Directional (bilinear), directional (tent), point (tent), spot (tent), unshadowed
        // point, then a nearest-filtered directional and spot.
        batch.lights.extend([light(0.0, false), light(0.0, true), light(1.0, true), light(2.0, true)]);
        batch.lights.push(GpuLight { shadow: GpuLight::NO_SHADOW, ..light(1.0, false) });
        let nearest = |kind: f32| GpuLight { shadow: Vec4::new(0.0, 1.0, 2.0, 0.0), ..light(kind, false) };
        batch.lights.extend([nearest(0.0), nearest(2.0)]);
        batch.prepare(&mut Vec::new());
        assert_eq!(batch.light_layout().tent, 1 << 1 | 1 << 4 | 1 << 8);
        assert_eq!(batch.light_layout().nearest, 1 << 2 | 1 << 9, "the third directional light and the second spot");
    }

    #[test]
    fn lights_are_grouped_by_kind_and_their_layout_fixes_small_counts() {
        let light = |kind: f32, x: f32| GpuLight {
            position: Vec4::new(x, 0.0, 0.0, 1.0),
            direction: Vec4::NEG_Y,
            color: Vec4::ONE,
            attenuation: Vec4::new(1.0, 0.0, 0.0, kind),
            cone: Vec4::ZERO,
            shadow: GpuLight::NO_SHADOW,
        };
        let mut batch = SceneBatch::default();
        batch.lights.extend([light(1.0, 1.0), light(2.0, 2.0), light(0.0, 3.0), light(1.0, 4.0)]);
        batch.prepare(&mut Vec::new());
        let order: Vec<f32> = batch.lights.iter().map(|l| l.position.x).collect();
        assert_eq!(order, [3.0, 1.0, 4.0, 2.0], "directional, points in the order added, spot");
        assert_eq!(batch.uniforms().counts, UVec4::new(1, 2, 1, 4));
        let layout = batch.light_layout();
        assert_eq!(
            layout,
            LightLayout {
                counts: [1, 2, 1],
                storage: false,
                windowed: false,
                inverse: false,
                fog: 0,
                shadowed: [0; 3],
                debug_cascades: false,
                tonemap: 0,
                ibl: false,
                tent: 0,
                nearest: 0,
            }
        );
        // The light counts fixed, every other constant off.
        let specialization = layout.specialization();
        assert_eq!(specialization[..3], [(4, 1), (5, 2), (6, 1)]);
        assert_eq!(specialization[3..], [7, 8, 9, 11, 12, 13, 14, 15, 17, 19, 20, 21].map(|id| (id, 0)));
        batch.lights = (0..200).map(|i| light(1.0, i as f32)).collect();
        let many = batch.light_layout();
        let expected = LightLayout {
            counts: [0, MAX_FIXED_LIGHTS + 1, 0],
            storage: true,
            windowed: false,
            inverse: false,
            fog: 0,
            shadowed: [0; 3],
            debug_cascades: false,
            tonemap: 0,
            ibl: false,
            tent: 0,
            nearest: 0,
        };
        assert_eq!(many, expected);
        assert_eq!(many.specialization()[1], (5, u32::MAX), "many point lights: the count is read at run time");
    }

    #[test]
    fn specialization_says_what_the_draw_uses() {
        let plain = KEY.specialization();
        assert_eq!(plain, [(0, 0), (1, 0), (2, 0), (3, 1), (10, 0), (16, 0), (18, 0)], "no maps, lit by Phong, back faces culled");
        let full = PipelineKey {
            mask: 0b1111,
            diffuse_map: true,
            specular_map: true,
            emissive_map: true,
            occlusion_map: true,
            lit: false,
            pbr: true,
            double_sided: true,
            ..KEY
        }
        .specialization();
        assert_eq!(full, [(0, 1), (1, 1), (2, 1), (3, 0), (10, 1), (16, 1), (18, 1)]);
        let lines = PipelineKey { topology: Topology::Lines, ..KEY }.specialization();
        assert_eq!(lines[4], (10, 1), "lines are never culled");
        let mapped = PipelineKey { mask: 0b11011, normal_map: true, ..KEY };
        assert_eq!((mapped.vertex_shader(), mapped.fragment_shader()), ("lit_normal_mapped.vert", "lit_normal_mapped.frag"), "a tangent");
        assert_eq!(PipelineKey { topology: Topology::Points, ..KEY }.vertex_shader(), "lit_points.vert", "only points write a size");
        assert_eq!(KEY.vertex_shader(), "lit.vert");
        let colored = PipelineKey { mask: 0b0111, ..KEY };
        assert_eq!((colored.vertex_shader(), colored.fragment_shader()), ("lit_colored.vert", "lit_colored.frag"), "interpolated colour");
        let points = PipelineKey { topology: Topology::Points, cutout: true, ..colored };
        assert_eq!((points.vertex_shader(), points.fragment_shader()), ("lit_points_colored.vert", "lit_mask_colored.frag"));
    }

    fn header(blend: bool, material: u64) -> DrawHeader {
        let key = PipelineKey { blend, ..KEY };
        let material = MaterialBinding { set: material, ..Default::default() };
        DrawHeader {
            key,
            vertex_buffer: 1,
            offsets: [Some(0), None, None, None, None],
            index_buffer: 2,
            index_count: 3,
            primitives: 1,
            material,
            point_size: 1.0,
        }
    }

    #[test]
    fn draws_of_one_mesh_and_material_group_and_blended_ones_sort_back_to_front() {
        let mut batch = SceneBatch::default();
        let at = |z: f32| Mat4::from_translation(Vec3::new(0.0, 0.0, z));
        batch.push(header(false, 7), (7, 1), at(0.0), Vec4::ONE, Vec3::ZERO);
        batch.push(header(true, 8), (8, 1), at(-1.0), Vec4::ONE, Vec3::new(0.0, 0.0, -1.0));
        batch.push(header(false, 7), (7, 1), at(1.0), Vec4::ONE, Vec3::ZERO);
        batch.push(header(true, 8), (8, 1), at(-5.0), Vec4::ONE, Vec3::new(0.0, 0.0, -5.0));
        let mut draws = Vec::new();
        assert_eq!(batch.prepare(&mut draws), 4);
        let ranges: Vec<(u64, u32, u32)> = draws.iter().map(|(h, first, n)| (h.material.set, *first, *n)).collect();
        assert_eq!(ranges, vec![(7, 0, 2), (8, 2, 1), (8, 3, 1)], "one instanced opaque draw, then the blended ones");
        let mut bytes = vec![0u8; 4 * INSTANCE_SIZE as usize];
        batch.write_instances(&mut bytes);
        let instances: &[Instance] = bytemuck::cast_slice(&bytes);
        assert_eq!(instances[2].model.w_axis.z, -5.0, "the farther blended draw comes first");
        batch.clear();
        assert!(batch.is_empty() && batch.lights.is_empty());
    }

    #[test]
    fn the_wireframe_switch_splits_a_group_and_only_a_new_group_makes_a_header() {
        let mut batch = SceneBatch::default();
        let mut headers = 0;
        for wireframe in [false, false, true, true, false] {
            batch.wireframe = wireframe;
            let make = || {
                headers += 1;
                DrawHeader { key: PipelineKey { wireframe, ..KEY }, ..header(false, 7) }
            };
            batch.push_lazy((7, 1), false, make, Instance::new(Mat4::IDENTITY, Vec4::ONE), Vec3::ZERO);
        }
        let mut draws = Vec::new();
        assert_eq!(batch.prepare(&mut draws), 5);
        let shape: Vec<(bool, u32)> = draws.iter().map(|(h, _, n)| (h.key.wireframe, *n)).collect();
        assert_eq!(shape, [(false, 3), (true, 2)]);
        assert_eq!(headers, 2, "one header per group");
    }

    #[test]
    fn instances_go_straight_into_the_arena_while_their_group_is_at_its_end() {
        let mut memory = vec![Instance::new(Mat4::ZERO, Vec4::ZERO); 4];
        let mut batch = SceneBatch::default();
        // SAFETY: `memory` outlives the batch's use of it and is read only after `clear`.
        batch.set_arena(unsafe { InstanceArena::new(memory.as_mut_ptr().cast(), 4 * INSTANCE_SIZE as usize) });
        let at = |x: f32| Mat4::from_translation(Vec3::X * x);
        // Materials 7 and 9 interleaved, then 9 runs on past the arena's end.
        for (material, x) in [(7, 0.0), (9, 1.0), (7, 2.0), (9, 3.0), (9, 4.0), (9, 5.0)] {
            batch.push(header(false, material), (material, 1), at(x), Vec4::ONE, Vec3::ZERO);
        }
        let mut draws = Vec::new();
        assert_eq!(batch.prepare(&mut draws), 6);
        let ranges: Vec<(u64, u32, u32)> = draws.iter().map(|(h, first, n)| (h.material.set, *first, *n)).collect();
        // In the arena: 7's first, then 9's run (it stays at the end); 7's second came after 9's
        // run had started, and 9's last after the arena was full: both in their lists, after it.
        assert_eq!(ranges, vec![(7, 0, 1), (9, 1, 3), (7, 4, 1), (9, 5, 1)]);
        let mut stream = vec![0u8; 6 * INSTANCE_SIZE as usize];
        batch.write_instances(&mut stream);
        let listed: &[Instance] = bytemuck::cast_slice(&stream);
        assert_eq!((listed[4].model.w_axis.x, listed[5].model.w_axis.x), (2.0, 5.0), "the lists go after the arena");
        assert_eq!(listed[0].model, Mat4::ZERO, "what is in the arena is not written again");
        batch.clear();
        assert!(batch.arena().is_none(), "an arena is one frame's");
        let arena: Vec<f32> = memory.iter().map(|i| i.model.w_axis.x).collect();
        assert_eq!(arena, [0.0, 1.0, 3.0, 4.0]);
    }

    #[test]
    fn tints_do_not_split_a_group() {
        let mut batch = SceneBatch::default();
        for (i, tint) in [Vec4::X, Vec4::Y, Vec4::Z].into_iter().enumerate() {
            batch.push(header(false, 7), (7, 1), Mat4::from_translation(Vec3::X * i as f32), tint.with_w(1.0), Vec3::ZERO);
        }
        let mut draws = Vec::new();
        assert_eq!(batch.prepare(&mut draws), 3);
        assert_eq!(draws.len(), 1, "three tints, one instanced draw");
        let mut bytes = vec![0u8; 3 * INSTANCE_SIZE as usize];
        batch.write_instances(&mut bytes);
        let instances: &[Instance] = bytemuck::cast_slice(&bytes);
        assert_eq!(instances[2].color, Vec4::new(0.0, 0.0, 1.0, 1.0));
    }

    #[test]
    fn the_key_state_culls_only_single_sided_filled_triangles_and_blends_without_depth_writes() {
        let key = KEY;
        assert_eq!((key.state().cull, key.state().depth_write, key.state().blend), (Cull::Back, true, Blend::Opaque));
        assert_eq!(PipelineKey { double_sided: true, ..key }.state().cull, Cull::None);
        assert!(!PipelineKey { topology: Topology::Lines, wireframe: true, ..key }.state().wireframe, "lines stay lines");
        let blended = PipelineKey { blend: true, ..key }.state();
        assert_eq!((blended.depth_write, blended.blend), (false, Blend::Alpha));
        assert_eq!(PipelineKey { cutout: true, ..key }.fragment_shader(), "lit_mask.frag");
    }
}
