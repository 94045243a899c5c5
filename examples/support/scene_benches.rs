//! The glTF and scene-graph bench scenes: `gltf-load` (load time and MB/s, split into parse,
//! image decoding and upload, against the `gltf` crate reading the same file alone) and
//! `nodes-10k` (a 10,000-node hierarchy of depth 5 with 1 % of the nodes moving per frame: CPU
//! time for propagation, culling and recording).

use std::path::Path;
use std::time::{Duration, Instant};

use lucerna::prelude::*;
use lucerna::scene::{DrawStats, UpdateStats};

/// Writes a GLB of a `side × side` vertex grid (positions, normals, UVs, u32 indices) with a
/// `image_side²` PNG base colour map, both in the binary chunk; returns the PNG's bytes.
pub fn write_grid_glb(path: &Path, side: u32, image_side: u32) -> lucerna::Result<Vec<u8>> {
    let mut bin = Vec::new();
    let n = side * side;
    for y in 0..side {
        for x in 0..side {
            let (u, v) = (x as f32 / (side - 1) as f32, y as f32 / (side - 1) as f32);
            let height = (u * 12.0).sin() * (v * 9.0).cos() * 0.05;
            for f in [u - 0.5, height, v - 0.5, 0.0, 1.0, 0.0, u, v] {
                bin.extend_from_slice(&f.to_le_bytes());
            }
        }
    }
    let vertex_bytes = bin.len();
    let mut index_count = 0;
    for y in 0..side - 1 {
        for x in 0..side - 1 {
            let i = y * side + x;
            for k in [i, i + side, i + 1, i + 1, i + side, i + side + 1] {
                bin.extend_from_slice(&k.to_le_bytes());
                index_count += 1;
            }
        }
    }
    let index_bytes = bin.len() - vertex_bytes;
    let mut png = Vec::new();
    let image =
        image::RgbaImage::from_fn(image_side, image_side, |x, y| image::Rgba([(x * 7) as u8, (y * 5) as u8, ((x ^ y) * 3) as u8, 255]));
    image::DynamicImage::ImageRgba8(image)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| lucerna::Error::InvalidArgument(format!("encoding the bench image: {e}")))?;
    let image_offset = bin.len();
    bin.extend_from_slice(&png);
    bin.resize(bin.len().next_multiple_of(4), 0);
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0}}],
        "textures": [{"source": 0}],
        "images": [{"bufferView": 2, "mimeType": "image/png"}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": vertex_bytes, "byteStride": 32},
            {"buffer": 0, "byteOffset": vertex_bytes, "byteLength": index_bytes},
            {"buffer": 0, "byteOffset": image_offset, "byteLength": png.len()},
        ],
        "accessors": [
            {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": [-0.5, -0.05, -0.5], "max": [0.5, 0.05, 0.5]},
            {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 0, "byteOffset": 24, "componentType": 5126, "count": n, "type": "VEC2"},
            {"bufferView": 1, "componentType": 5125, "count": index_count, "type": "SCALAR"},
        ],
    });
    let mut text = serde_json::to_vec(&json).map_err(|e| lucerna::Error::InvalidArgument(e.to_string()))?;
    text.resize(text.len().next_multiple_of(4), b' ');
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&((12 + 8 + text.len() + 8 + bin.len()) as u32).to_le_bytes());
    glb.extend_from_slice(&(text.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&text);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    std::fs::write(path, &glb).map_err(|e| lucerna::Error::io_error(path, e))?;
    Ok(png)
}

fn best_of(runs: usize, f: &mut dyn FnMut() -> lucerna::Result<()>) -> lucerna::Result<f64> {
    let mut best = f64::MAX;
    for _ in 0..runs {
        let start = Instant::now();
        f()?;
        best = best.min(start.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// `f`'s result, the peak resident memory of the process while it ran and how far that peak
/// rose above what was resident before, in MiB (Linux: writing 5 to `/proc/self/clear_refs`
/// resets the peak; NaN where that is not possible).
pub fn peak_rss<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let status = |field: &str| -> Option<f64> {
        let text = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = text.lines().find(|l| l.starts_with(field))?;
        Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? / 1024.0)
    };
    let reset = std::fs::write("/proc/self/clear_refs", "5").is_ok();
    let before = status("VmRSS:");
    let result = f();
    match (reset, before, status("VmHWM:")) {
        (true, Some(before), Some(peak)) => (result, peak, peak - before),
        _ => (result, f64::NAN, f64::NAN),
    }
}

/// Peak memory decoding a 16384 × 16384 grey PNG to RGBA8 with the limits lifted: the pixels
/// once (1024 MiB) plus the decoder's rows, where it once took three copies.
pub fn large_png_decode() -> lucerna::Result<()> {
    let side = lucerna::asset::MAX_IMAGE_SIDE;
    let mut png = Vec::new();
    {
        let encoder = image::codecs::png::PngEncoder::new_with_quality(
            &mut png,
            image::codecs::png::CompressionType::Default,
            image::codecs::png::FilterType::NoFilter,
        );
        let grey = vec![128u8; (side * side) as usize];
        image::ImageEncoder::write_image(encoder, &grey, side, side, image::ExtendedColorType::L8)
            .map_err(|source| lucerna::Error::Image { path: "generated.png".into(), source })?;
    }
    let limits = lucerna::asset::LoadLimits::unlimited();
    let start = Instant::now();
    let (decoded, peak, added) = peak_rss(|| lucerna::asset::decode_image_with("16k grey", &png, &limits));
    let decode_s = start.elapsed().as_secs_f64();
    let decoded = decoded?;
    let rgba_mib = decoded.as_raw().len() as f64 / (1 << 20) as f64;
    // Then to the GPU (mipmapped), the CPU copy held meanwhile: on lavapipe the image is host
    // memory too (4/3 of the pixels with its mips), and the staging buffer at most 64 MiB.
    let settings =
        lucerna::Settings { width: 64, height: 64, headless: true, validation: lucerna::ValidationMode::Off, ..Default::default() };
    let (mut upload_s, mut upload_added) = (0.0, 0.0);
    lucerna::run_headless(&settings, |gfx| {
        let start = Instant::now();
        let (texture, _, added) = peak_rss(|| gfx.create_texture("16k grey", &decoded, lucerna::render::TextureOptions::default()));
        (upload_s, upload_added) = (start.elapsed().as_secs_f64(), added);
        drop(texture?);
        Ok(Nothing)
    })?;
    println!(
        "scene=gltf-load image=png-16k-grey png_kb={} rgba_mib={rgba_mib:.0} decode_ms={:.0} decode_peak_rss_mib={peak:.0} decode_added_rss_mib={added:.0} copies={:.2} upload_ms={:.0} upload_added_rss_mib={upload_added:.0}",
        png.len() / 1024,
        decode_s * 1e3,
        added / rgba_mib,
        upload_s * 1e3
    );
    Ok(())
}

/// Loads `path` (and uploads it headless), best of three each, and prints the split and the
/// peak resident memory of a load.
pub fn gltf_load(path: &Path, png: Option<&[u8]>) -> lucerna::Result<()> {
    let bytes = std::fs::read(path).map_err(|e| lucerna::Error::io_error(path, e))?;
    let mb = bytes.len() as f64 / 1e6;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    // The reference: the gltf crate reading the file and collecting positions, normals, UVs and
    // indices into vectors, with no checks and no images: the least a loader on top of it does.
    let crate_s = best_of(3, &mut || {
        let bytes = std::fs::read(path).map_err(|e| lucerna::Error::io_error(path, e))?;
        let g = gltf::Gltf::from_slice(&bytes).map_err(|e| lucerna::Error::InvalidArgument(e.to_string()))?;
        let blob = g.blob.as_deref();
        for mesh in g.document.meshes() {
            for p in mesh.primitives() {
                let r = p.reader(|_| blob);
                let positions: Vec<[f32; 3]> = r.read_positions().map(Iterator::collect).unwrap_or_default();
                let normals: Vec<[f32; 3]> = r.read_normals().map(Iterator::collect).unwrap_or_default();
                let uvs: Vec<[f32; 2]> = r.read_tex_coords(0).map(|t| t.into_f32().collect()).unwrap_or_default();
                let indices: Vec<u32> = r.read_indices().map(|i| i.into_u32().collect()).unwrap_or_default();
                std::hint::black_box((positions, normals, uvs, indices));
            }
        }
        Ok(())
    })?;
    let cpu_s = best_of(3, &mut || lucerna::asset::load_gltf(path).map(drop))?;
    let decode_s = match png {
        Some(png) => best_of(3, &mut || lucerna::asset::decode_image("bench image", png).map(drop))?,
        None => 0.0,
    };
    let (data, load_peak, load_added) = peak_rss(|| lucerna::asset::load_gltf(path));
    let data = data?;
    let settings =
        lucerna::Settings { width: 64, height: 64, headless: true, validation: lucerna::ValidationMode::Off, ..Default::default() };
    let mut upload_s = f64::MAX;
    let (mut scene_peak, mut scene_added) = (0.0, 0.0);
    lucerna::run_headless(&settings, |gfx| {
        for _ in 0..3 {
            let start = Instant::now();
            let scene = GltfScene::from_data(gfx, "bench", data.clone())?;
            gfx.wait_idle()?;
            upload_s = upload_s.min(start.elapsed().as_secs_f64());
            drop(scene);
        }
        gfx.wait_idle()?;
        // A whole `GltfScene::load`: read, decode, upload.
        let (scene, peak, added) = peak_rss(|| GltfScene::load(gfx, path));
        (scene_peak, scene_added) = (peak, added);
        drop(scene?);
        Ok(Nothing)
    })?;
    let vertices: usize = data.meshes.iter().flat_map(|m| &m.primitives).map(|p| p.data.positions.len()).sum();
    println!(
        "scene=gltf-load file={name} mb={mb:.2} vertices={vertices} load_ms={:.1} mb_per_s={:.0} parse_ms={:.1} decode_images_ms={:.1} upload_ms={:.1} gltf_crate_read_ms={:.1} vs_gltf_crate={:.2} load_peak_rss_mib={load_peak:.0} load_added_rss_mib={load_added:.0} scene_load_peak_rss_mib={scene_peak:.0} scene_load_added_rss_mib={scene_added:.0}",
        cpu_s * 1e3,
        mb / cpu_s,
        (cpu_s - decode_s) * 1e3,
        decode_s * 1e3,
        upload_s * 1e3,
        crate_s * 1e3,
        cpu_s / crate_s
    );
    Ok(())
}

struct Nothing;

impl App for Nothing {
    fn render(&mut self, _: &mut Frame<'_>) -> lucerna::Result<()> {
        Ok(())
    }
}

/// Nodes in the `nodes-10k` tree and how many move each frame (1 %).
const NODES: usize = 10_000;
const MOVING: usize = NODES / 100;

/// 10,000 nodes, branching 10 below one root (levels of 1, 10, 100, 1000, 8889: depth 5), a
/// small cube at every leaf; 100 nodes chosen afresh each frame (a fixed sequence) turn.
pub struct NodesScene {
    graph: SceneGraph,
    nodes: Vec<NodeId>,
    seed: u64,
    /// CPU time in propagation and culling (the `draw` call, which also queues the draws).
    pub graph_time: Duration,
    /// Frames rendered.
    pub frames: u32,
    /// What the last frame's update and draw did.
    pub last: (UpdateStats, DrawStats),
}

impl NodesScene {
    /// Builds the tree.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(0.02), &MaterialDesc::default())?;
        let mut graph = SceneGraph::new();
        let mut nodes = vec![graph.add(None, "root", LocalTransform::Trs(Transform::default()))?];
        let mut parent = 0;
        while nodes.len() < NODES {
            let depth_offset = (nodes.len() % 10) as f32 * 0.1 - 0.45;
            let t = Transform::from_translation(Vec3::new(depth_offset, -0.1, (nodes.len() / 10 % 10) as f32 * 0.01)).with_scale(0.9);
            let id = graph.add(Some(nodes[parent]), format!("n{}", nodes.len()), LocalTransform::Trs(t))?;
            nodes.push(id);
            if nodes.len() % 10 == 1 {
                parent += 1;
            }
        }
        for &id in &nodes {
            if graph.get(id)?.children().is_empty() {
                graph.get_mut(id)?.model = Some((cube.clone(), Vec4::ONE));
            }
        }
        Ok(NodesScene { graph, nodes, seed: 0x9e37_79b9_7f4a_7c15, graph_time: Duration::ZERO, frames: 0, last: Default::default() })
    }
}

impl App for NodesScene {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        let start = Instant::now();
        let turn = Quat::from_rotation_y(frame.time() as f32);
        for _ in 0..MOVING {
            self.seed ^= self.seed << 13;
            self.seed ^= self.seed >> 7;
            self.seed ^= self.seed << 17;
            let id = self.nodes[(self.seed % NODES as u64) as usize];
            let mut t = match self.graph.get(id)?.local() {
                LocalTransform::Trs(t) => t,
                LocalTransform::Matrix(_) => Transform::default(),
            };
            t.rotation = turn;
            self.graph.set_transform(id, t)?;
        }
        let update = self.graph.update();
        let camera = Camera::look_at(Vec3::new(0.0, 0.2, 1.6), Vec3::new(0.0, -0.25, 0.0));
        camera.apply(frame);
        frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.3)));
        let view_projection = camera.view_projection(frame.aspect());
        let draw = self.graph.draw(frame, view_projection);
        self.graph_time += start.elapsed();
        self.frames += 1;
        self.last = (update, draw);
        Ok(())
    }
}

/// Runs `nodes-10k` and prints CPU ms per frame: the graph's part (propagation + culling +
/// queueing) and the whole frame's recording.
pub fn nodes_bench(settings: &lucerna::Settings) -> lucerna::Result<()> {
    let mut graph_ms = 0.0;
    let mut last = Default::default();
    let report = lucerna::run_headless(settings, |gfx| {
        let scene = NodesScene::new(gfx)?;
        Ok(Probe { scene, graph_ms: &mut graph_ms, last: &mut last })
    })?;
    let frames = f64::from(report.frames.saturating_sub(1).max(1));
    let (update, draw): (UpdateStats, DrawStats) = last;
    println!(
        "scene=nodes-10k nodes={NODES} moving_per_frame={MOVING} transforms_per_frame={} drawn={} culled={} graph_cpu_ms_per_frame={graph_ms:.3} cpu_ms_per_frame={:.3} fps={:.1}",
        update.transforms,
        draw.drawn,
        draw.culled,
        report.steady_cpu_time.as_secs_f64() * 1000.0 / frames,
        report.fps()
    );
    Ok(())
}

/// Hands the scene's own timings out when the run ends.
struct Probe<'a> {
    scene: NodesScene,
    graph_ms: &'a mut f64,
    last: &'a mut (UpdateStats, DrawStats),
}

impl App for Probe<'_> {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        self.scene.render(frame)?;
        // Frames after the first (the first also builds the tree's world transforms once).
        if self.scene.frames > 1 {
            *self.graph_ms = self.scene.graph_time.as_secs_f64() * 1000.0 / f64::from(self.scene.frames - 1);
        } else {
            self.scene.graph_time = Duration::ZERO;
        }
        *self.last = self.scene.last;
        Ok(())
    }
}
