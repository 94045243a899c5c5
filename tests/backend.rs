//! The renderer boundary itself (`lucerna::backend::Backend`), driven directly on the backend
//! this run uses (Vulkan; GL in `make test`'s GL pass): every method, one frame with a user
//! draw, a scene batch and a text batch, read back and checked pixel by pixel.

use lucerna::backend::batch::{DrawHeader, GpuLight, MaterialBinding, PipelineKey, SceneBatch, TextBatch, TextVertex, TextureBinding};
use lucerna::backend::object::GpuPipeline;
use lucerna::backend::{
    Backend, BufferUsage, CustomDraw, GfxDesc, PipelineDesc, TextureOptions, Topology, ValidationMode, VertexFormat, VertexLayout,
};
use lucerna::glam::{Mat4, Vec2, Vec3, Vec4};

mod shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

const W: u32 = 64;
const H: u32 = 48;

fn open() -> Box<dyn Backend> {
    let desc = GfxDesc { width: W, height: H, clear_color: [0.0, 0.0, 0.0, 1.0], validation: ValidationMode::On, ..Default::default() };
    lucerna::backend::select::open_headless(&desc).unwrap_or_else(|e| panic!("no backend: {e}"))
}

fn bytes<T: bytemuck::Pod>(v: &[T]) -> &[u8] {
    bytemuck::cast_slice(v)
}

#[test]
fn one_frame_through_the_boundary_draws_user_scene_and_text_draws_in_order() {
    let backend = open();
    assert_eq!(backend.kind(), lucerna::testing::active_backend());
    assert_eq!(backend.size(), (W, H));

    // A user pipeline: the triangle example's shaders, its triangle moved into the left half.
    let triangle: [[f32; 5]; 3] = [[-0.9, -0.8, 1.0, 0.0, 0.0], [-0.1, -0.8, 1.0, 0.0, 0.0], [-0.5, 0.8, 1.0, 0.0, 0.0]];
    let triangle = backend.create_buffer("boundary.triangle", BufferUsage::Vertex, bytes(&triangle)).unwrap_or_else(|e| panic!("{e}"));
    let desc = PipelineDesc {
        name: "boundary.triangle",
        vertex_spirv: shaders::get("triangle.vert").unwrap_or_default(),
        fragment_spirv: shaders::get("triangle.frag").unwrap_or_default(),
        vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2, VertexFormat::Float32x3]),
        depth_test: false,
        ..Default::default()
    };
    lucerna::backend::shader::check_pipeline(&desc).unwrap_or_else(|e| panic!("{e}"));
    let pipeline = backend.create_pipeline(&desc).unwrap_or_else(|e| panic!("{e}"));

    // A scene draw: an unlit green quad (positions only) over the right of the triangle, clip space.
    let quad: [Vec3; 4] = [Vec3::new(-0.3, -0.8, 0.5), Vec3::new(0.9, -0.8, 0.5), Vec3::new(0.9, 0.8, 0.5), Vec3::new(-0.3, 0.8, 0.5)];
    let vertices = backend.create_buffer("boundary.quad", BufferUsage::Vertex, bytes(&quad)).unwrap_or_else(|e| panic!("{e}"));
    let indices =
        backend.create_buffer("boundary.quad indices", BufferUsage::Index, bytes(&[0u32, 1, 2, 0, 2, 3])).unwrap_or_else(|e| panic!("{e}"));
    // The material block of shaders/lit.frag: specular + shininess, params (no cut-off). The
    // colour (linear green) is the instance's.
    // The material block of lit_frag.glsl: specular, params, emissive.
    let block: [f32; 12] = [0.5, 0.5, 0.5, 32.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let uniforms = backend.create_buffer("boundary.material", BufferUsage::Uniform, bytes(&block)).unwrap_or_else(|e| panic!("{e}"));
    let white = backend.create_texture("boundary.white", 1, 1, &[255; 4], TextureOptions { mipmaps: false, ..Default::default() });
    let white = white.unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((white.width, white.height, white.mip_levels), (1, 1, 1));
    let mut material = MaterialBinding { set: 0, uniforms: uniforms.handle, maps: [white.handle; 5] };
    let material_object = backend.create_material_binding("boundary.material", &material).unwrap_or_else(|e| panic!("{e}"));
    material.set = material_object.handle;
    let mut scene = SceneBatch::default(); // identity view-projection: positions are clip space
    scene.lights.push(GpuLight {
        position: Vec4::ZERO,
        direction: Vec4::NEG_Y,
        color: Vec4::ONE,
        attenuation: Vec4::X,
        cone: Vec4::ZERO,
        shadow: GpuLight::NO_SHADOW,
    });
    let key = PipelineKey {
        mask: 1,
        topology: Topology::Triangles,
        blend: false,
        cutout: false,
        double_sided: true,
        wireframe: false,
        diffuse_map: false,
        specular_map: false,
        normal_map: false,
        emissive_map: false,
        occlusion_map: false,
        lit: false,
        pbr: false,
    };
    let header = DrawHeader {
        key,
        vertex_buffer: vertices.handle,
        offsets: [Some(0), None, None, None, None],
        index_buffer: indices.handle,
        index_count: 6,
        primitives: 2,
        material,
        point_size: 1.0,
    };
    scene.push(header, (1, 1), Mat4::IDENTITY, Vec4::new(0.0, 1.0, 0.0, 1.0), Vec3::ZERO);

    // A text batch: one white-atlas box, linear blue, over the quad (pixels 40..48 × 20..28).
    let atlas = backend.create_atlas_binding("boundary.atlas", &white.handle).unwrap_or_else(|e| panic!("{e}"));
    let mut text = TextBatch { boxes_atlas: TextureBinding { set: atlas.handle, texture: white.handle }, ..Default::default() };
    let corner = |x: f32, y: f32| TextVertex { position: Vec2::new(x, y), uv: Vec2::splat(0.5), color: Vec4::new(0.0, 0.0, 1.0, 1.0) };
    text.boxes.extend([
        corner(40.0, 20.0),
        corner(40.0, 28.0),
        corner(48.0, 28.0),
        corner(40.0, 20.0),
        corner(48.0, 28.0),
        corner(48.0, 20.0),
    ]);

    let mut backend = backend;
    assert_eq!(backend.begin_frame().unwrap_or_else(|e| panic!("{e}")), Some((W, H)));
    let draw = CustomDraw { pipeline: &pipeline, vertex_buffers: &[triangle.handle], index_buffer: None, range: 0..3, constants: &[] };
    backend.draw(&draw).unwrap_or_else(|e| panic!("{e}"));
    backend.draw_scene(&mut scene).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(backend.draw_text(&text).unwrap_or_else(|e| panic!("{e}")), 1, "one draw for the boxes");
    let image = backend.end_frame(true).unwrap_or_else(|e| panic!("{e}")).unwrap_or_else(|| panic!("a captured frame"));
    assert_eq!(backend.frames_submitted(), 1);

    let px = |x: u32, y: u32| image.get_pixel(x, y).0;
    assert_eq!(px(12, 36), [255, 0, 0, 255], "the user triangle (red vertices), drawn first");
    assert_eq!(px(24, 38), [0, 255, 0, 255], "the scene quad, drawn after user draws, over the triangle");
    assert_eq!(px(54, 24), [0, 255, 0, 255], "the scene quad");
    assert_eq!(px(44, 24), [0, 0, 255, 255], "the text box, drawn last, over the quad");
    assert_eq!(px(2, 2), [0, 0, 0, 255], "the clear colour");

    // A second frame: resizing a headless target changes nothing; no capture, no pixels.
    backend.resize(10, 10);
    assert_eq!(backend.begin_frame().unwrap_or_else(|e| panic!("{e}")), Some((W, H)));
    let foreign = GpuPipeline { name: "foreign".into(), push_constant_size: 0, object: Box::new(()) };
    let err = backend.draw(&CustomDraw { pipeline: &foreign, ..draw }).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("foreign") && err.contains("another backend"), "{err}");
    assert!(backend.end_frame(false).unwrap_or_else(|e| panic!("{e}")).is_none());
    backend.wait_idle().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(backend.frames_submitted(), 2);
    assert_eq!(backend.validation().counts().errors + backend.validation().counts().warnings, 0);
    assert!(backend.as_any().type_id() != std::any::TypeId::of::<()>());
}
