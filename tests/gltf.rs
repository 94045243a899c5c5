//! glTF loading: the sample files' declared contents (nodes, hierarchy, world transforms worked
//! out by hand, vertex and index counts, bounds, materials, samplers, cameras, animations),
//! one malformed file per rule with the error it must give, and a mutation fuzz test.

use std::path::Path;

use lucerna::asset::gltf::{Interpolation, NodeTransform, Projection, Property};
use lucerna::asset::{GltfData, load_gltf};
use lucerna::glam::{Quat, Vec3, Vec4};
use lucerna::render::{AlphaMode, Topology, Wrap};

fn sample(name: &str) -> GltfData {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf").join(name);
    load_gltf(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn box_has_its_y_up_root_and_one_red_mesh() {
    let d = sample("Box.gltf");
    assert_eq!((d.nodes.len(), d.scenes.len(), d.roots(0)), (2, 1, vec![0]));
    assert_eq!(d.nodes[0].children, vec![1]);
    // The root's matrix turns Z-up into Y-up: +Y goes to −Z, +Z to +Y (worked out from the file).
    let world = d.world_matrices(0)[1].expect("node 1 is in the scene");
    assert!(close(world.transform_vector3(Vec3::Y), Vec3::NEG_Z) && close(world.transform_vector3(Vec3::Z), Vec3::Y));
    let mesh = &d.meshes[0].primitives[0];
    assert_eq!((mesh.data.positions.len(), mesh.data.indices.len(), mesh.data.topology), (24, 36, Topology::Triangles));
    let bounds = mesh.data.bounds().unwrap();
    assert!(close(bounds.min, Vec3::splat(-0.5)) && close(bounds.max, Vec3::splat(0.5)));
    let material = &d.materials[mesh.material.unwrap()];
    assert_eq!(material.base_color, Vec4::new(0.8, 0.0, 0.0, 1.0));
    assert_eq!((material.alpha, material.double_sided), (AlphaMode::Opaque, false));
}

#[test]
fn textured_box_has_its_image_and_sampler() {
    let d = sample("BoxTextured.gltf");
    assert_eq!((d.textures.len(), d.images.len()), (1, 1));
    assert_eq!(d.images[0].dimensions(), (211, 211));
    let s = d.textures[0].sampler;
    // magFilter LINEAR, minFilter NEAREST_MIPMAP_LINEAR, wrap REPEAT both ways.
    assert_eq!((s.mag_linear, s.min_linear, s.mipmaps, s.wrap_s, s.wrap_t), (true, false, true, Wrap::Repeat, Wrap::Repeat));
    let mesh = &d.meshes[0].primitives[0].data;
    assert_eq!(mesh.uvs.as_ref().map(Vec::len), Some(24));
    assert_eq!(d.materials[0].base_color_texture.map(|t| (t.texture, t.tex_coord)), Some((0, 0)));
}

#[test]
fn cameras_have_both_projections_and_trs_nodes_compose() {
    let d = sample("Cameras.gltf");
    assert_eq!(d.cameras[0].projection, Projection::Perspective { yfov: 0.7, aspect: Some(1.0), znear: 0.01, zfar: Some(100.0) });
    assert_eq!(d.cameras[1].projection, Projection::Orthographic { xmag: 1.0, ymag: 1.0, znear: 0.01, zfar: 100.0 });
    assert_eq!((d.nodes[1].camera, d.nodes[2].camera), (Some(0), Some(1)));
    // Node 0's quaternion (x, 0, 0, w) = (-0.383, 0, 0, 0.924), about −45° about X, takes +Y to
    // (0, 1 − 2x², 2xw) (the rotation matrix of a quaternion about X, worked out by hand).
    let world = d.world_matrices(0)[0].unwrap();
    let (x, w) = (-0.38291097f32, 0.92378527f32);
    assert!(
        close(world.transform_vector3(Vec3::Y), Vec3::new(0.0, 1.0 - 2.0 * x * x, 2.0 * x * w)),
        "{}",
        world.transform_vector3(Vec3::Y)
    );
    assert!(close(d.world_matrices(0)[1].unwrap().transform_point3(Vec3::ZERO), Vec3::new(0.5, 0.5, 3.0)));
}

#[test]
fn hierarchies_list_children_and_names() {
    let d = sample("TextureCoordinateTest.gltf");
    let root = d.node_named("RootNode").unwrap();
    assert_eq!(d.nodes[root].children.len(), 5);
    let top_left = d.node_named("TopLeftNode").unwrap();
    assert_eq!(d.meshes[d.nodes[top_left].mesh.unwrap()].name, "TopLeftMesh");
    assert!(d.materials[0].double_sided, "BackPlaneMaterial is double-sided");
    let r = sample("RiggedSimple.gltf");
    assert_eq!((r.nodes.len(), r.skins.len(), r.skins[0].joints.len()), (5, 1, 2));
    // Depth 4: node 0 → 4 → 2 → 3.
    assert_eq!((r.nodes[0].children.clone(), r.nodes[4].children.clone(), r.nodes[2].children.clone()), (vec![4, 1], vec![2], vec![3]));
    assert!(matches!(r.nodes[0].transform, NodeTransform::Matrix(_)) && matches!(r.nodes[2].transform, NodeTransform::Trs { .. }));
}

#[test]
fn meshes_without_indices_sparse_accessors_and_vertex_colours_load() {
    let t = sample("TriangleWithoutIndices.gltf");
    assert_eq!(t.meshes[0].primitives[0].data.indices, vec![0, 1, 2]);
    let s = sample("SimpleSparseAccessor.gltf");
    // The sparse part lifts some vertices from y = 0..2 up to y = 4, the declared max.
    let b = s.meshes[0].primitives[0].data.bounds().unwrap();
    assert!(close(b.max, Vec3::new(6.0, 4.0, 0.0)), "{b:?}");
    let c = sample("BoxVertexColors.gltf");
    let colors = c.meshes[0].primitives[0].data.colors.as_ref().expect("COLOR_0");
    assert!(colors.iter().all(|c| c.w == 1.0) && colors.iter().any(|c| c.x > 0.9) && colors.iter().any(|c| c.x < 0.1));
    assert_eq!(c.meshes[0].primitives[0].material, None);
}

#[test]
fn animations_have_their_channels_and_sample_between_keys() {
    let d = sample("BoxAnimated.gltf");
    assert_eq!(d.animations.len(), 2);
    let rotation = &d.animations[0].channels[0];
    assert_eq!(
        (rotation.node, rotation.property, rotation.interpolation, rotation.times.clone()),
        (2, Property::Rotation, Interpolation::Linear, vec![1.25, 2.5])
    );
    // Halfway between the identity and a half turn about X: a quarter turn, +Y to +Z.
    let q = Quat::from_vec4(rotation.sample(1.875));
    assert!(close(q * Vec3::Y, Vec3::Z), "{}", q * Vec3::Y);
    let translation = &d.animations[1].channels[0];
    assert_eq!(translation.property, Property::Translation);
    assert!((translation.sample(0.625).y - 1.26).abs() < 1e-5, "halfway from 0 to 2.52");
    assert!((d.animations[1].duration() - 3.70833).abs() < 1e-4);
    let r = sample("RiggedSimple.gltf");
    assert_eq!(r.animations[0].channels.len(), 6);
}

#[test]
fn glb_files_load_from_their_binary_chunk() {
    let d = load_gltf(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf/triangle.glb")).unwrap();
    assert_eq!(d.meshes[0].primitives[0].data.positions.len(), 3);
    assert_eq!((d.nodes.len(), d.meshes[0].primitives[0].data.indices.clone()), (1, vec![0, 1, 2]));
}

#[test]
fn every_sample_file_loads() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf");
    let mut loaded = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "gltf") {
            let d = load_gltf(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(!d.meshes.is_empty(), "{}", path.display());
            loaded += 1;
        }
    }
    assert_eq!(loaded, 12);
}

/// Each malformed file fails naming the file, the JSON path (or GLB) and the rule it breaks.
#[test]
fn malformed_files_fail_with_the_path_and_the_reason() {
    let cases = [
        ("index_out_of_range.gltf", "meshes[0].primitives[0].indices", "index 7 is past the 3 vertices"),
        ("view_past_buffer.gltf", "bufferViews[1]", "past the end of buffer 0"),
        ("accessor_past_view.gltf", "accessors[1].count", "but buffer view 1 has 36"),
        ("absurd_vertex_count.gltf", "accessors[1].count", "1000000000 elements"),
        ("cyclic_nodes.gltf", "nodes[1].children", "cycle"),
        ("missing_buffer_file.gltf", "buffers[0].uri", "not_here.bin"),
        ("bad_base64.gltf", "buffers[0].uri", "bad base64"),
        ("unknown_required_extension.gltf", "extensionsRequired[0]", "EXT_made_up"),
        ("position_wrong_type.gltf", "attributes.POSITION", "expected [Vec3] of [F32]"),
        ("no_position.gltf", "POSITION", "Missing"),
        ("dangling_accessor_index.gltf", "meshes[0].primitives[0].attributes.POSITION", "accessor 9 does not exist"),
        ("short_buffer.gltf", "buffers[0].byteLength", "declares 4000 bytes"),
        ("truncated_chunk.glb", "GLB", "ChunkLength"),
    ];
    for (file, at, why) in cases {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf").join(file);
        let message = match load_gltf(&path) {
            Ok(_) => panic!("{file} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(message.contains(file) && message.contains(at) && message.contains(why), "{file}: {message}");
    }
}

/// A small deterministic generator (xorshift64*), so a failing mutation can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Every number and every object field in `value`, as JSON pointers.
fn pointers(value: &serde_json::Value, at: String, numbers: &mut Vec<String>, fields: &mut Vec<String>) {
    match value {
        serde_json::Value::Number(_) => numbers.push(at),
        serde_json::Value::Array(items) => items.iter().enumerate().for_each(|(i, v)| pointers(v, format!("{at}/{i}"), numbers, fields)),
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let child = format!("{at}/{k}");
                fields.push(child.clone());
                pointers(v, child, numbers, fields);
            }
        }
        _ => {}
    }
}

fn remove(value: &mut serde_json::Value, pointer: &str) {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    if let Some(serde_json::Value::Object(map)) = value.pointer_mut(parent) {
        map.remove(key);
    }
}

/// Mutations of every sample file — numbers (counts, offsets, indices, strides) replaced by
/// boundary values, fields removed, bytes flipped — never panic or hang, and every failure is
/// a glTF error that names a place in the file.
#[test]
fn mutated_files_fail_cleanly() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf");
    let extremes: [i64; 9] = [0, 1, -1, 3, 255, 65_536, 1 << 31, 1_000_000_000, 4_294_967_295];
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let (mut ok, mut failed) = (0, 0);
    let mut names: Vec<_> =
        std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "gltf")).collect();
    names.sort();
    for path in names {
        let text = std::fs::read(&path).unwrap();
        let json: serde_json::Value = serde_json::from_slice(&text).unwrap();
        let (mut numbers, mut fields) = (Vec::new(), Vec::new());
        pointers(&json, String::new(), &mut numbers, &mut fields);
        for round in 0..200 {
            let mutated = match round % 3 {
                0 => {
                    let mut j = json.clone();
                    for _ in 0..1 + rng.below(3) {
                        let at = &numbers[rng.below(numbers.len())];
                        *j.pointer_mut(at).unwrap() = serde_json::json!(extremes[rng.below(extremes.len())]);
                    }
                    serde_json::to_vec(&j).unwrap()
                }
                1 => {
                    let mut j = json.clone();
                    remove(&mut j, &fields[rng.below(fields.len())]);
                    serde_json::to_vec(&j).unwrap()
                }
                _ => {
                    let mut bytes = text.clone();
                    for _ in 0..1 + rng.below(8) {
                        let i = rng.below(bytes.len());
                        bytes[i] ^= 1 << rng.below(8);
                    }
                    bytes
                }
            };
            let name = format!("{} (round {round})", path.display());
            let result = std::panic::catch_unwind(|| lucerna::asset::gltf::parse_gltf(&name, &mutated, &folder));
            match result {
                Ok(Ok(_)) => ok += 1,
                Ok(Err(lucerna::Error::Gltf { at, reason, .. } | lucerna::Error::Limit { at, reason, .. })) => {
                    assert!(!at.is_empty() && !reason.is_empty(), "{name}: empty location or reason");
                    failed += 1;
                }
                Ok(Err(other)) => panic!("{name}: not a glTF error: {other}"),
                Err(_) => panic!("{name}: the loader panicked; mutated file:\n{}", String::from_utf8_lossy(&mutated)),
            }
        }
    }
    // Both outcomes occur, so the mutations reach past the JSON parser.
    assert!(ok > 50 && failed > 200, "{ok} loaded, {failed} failed");
}

fn own(name: &str) -> GltfData {
    load_gltf(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lucerna/gltf").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn alpha_modes_and_metallic_roughness_factors_are_read() {
    let a = own("alpha_modes.gltf");
    let modes: Vec<_> = a.materials.iter().map(|m| (m.alpha, m.double_sided)).collect();
    assert_eq!(modes, vec![(AlphaMode::Opaque, false), (AlphaMode::Mask(0.5), true), (AlphaMode::Blend, false)]);
    assert_eq!(a.images[0].get_pixel(31, 0).0[3], 255, "the ramp's opaque end");
    let s = own("metal_rough_spheres.gltf");
    assert_eq!((s.nodes.len(), s.materials.len(), s.meshes.len()), (25, 25, 25));
    let m = &s.materials[s.meshes[s.nodes[s.node_named("metallic 3 roughness 1").unwrap()].mesh.unwrap()].primitives[0].material.unwrap()];
    assert_eq!((m.metallic, m.roughness), (0.75, 0.25));
}

#[test]
fn generated_tangents_match_the_ones_a_file_gives() {
    let d = own("normal_mapped_planes.gltf");
    let (mut generated, given) = (d.meshes[0].primitives[0].data.clone(), &d.meshes[1].primitives[0].data);
    assert!(generated.tangents.is_none() && given.tangents.is_some());
    generated.compute_tangents().unwrap();
    for (a, b) in generated.tangents.unwrap().iter().zip(given.tangents.as_ref().unwrap()) {
        assert!((*a - *b).abs().max_element() < 1e-4, "{a} vs {b}");
    }
    assert!(d.materials[0].normal_texture.is_some());
}

/// Joint matrices of `skin` for world matrices `world` (the mesh node's inverse world × the
/// joint's world × its inverse bind matrix).
fn joint_matrices(d: &GltfData, world: &[Option<lucerna::glam::Mat4>], mesh_node: usize) -> Vec<lucerna::glam::Mat4> {
    let skin = &d.skins[d.nodes[mesh_node].skin.unwrap()];
    let to_mesh = world[mesh_node].unwrap().inverse();
    skin.joints.iter().zip(&skin.inverse_bind).map(|(&j, ib)| to_mesh * world[j].unwrap() * *ib).collect()
}

#[test]
fn a_skin_in_its_bind_pose_leaves_the_mesh_and_a_turned_joint_bends_it() {
    use lucerna::asset::gltf::skin_mesh;
    let mut d = sample("SimpleSkin.gltf");
    let mesh = &d.meshes[0];
    let (data, weights) = (mesh.primitives[0].data.clone(), mesh.skinning[0].clone().expect("JOINTS_0 and WEIGHTS_0"));
    assert_eq!((weights.joints.len(), data.positions.len()), (24, 24), "the flat-shaded mesh's vertices keep their weights");
    let bind = skin_mesh(&data, &weights, &joint_matrices(&d, &d.world_matrices(0), 0)).unwrap();
    for (a, b) in bind.positions.iter().zip(&data.positions) {
        assert!((*a - *b).length() < 1e-5, "bind pose moved {b} to {a}");
    }
    // Turn joint node 2 (at y = 1) a quarter about Z: a vertex weighted to it alone, at the top
    // (y = 2), swings to y = 1 and x = ∓1; one weighted to the root joint stays.
    d.nodes[2].transform =
        NodeTransform::Trs { translation: Vec3::ZERO, rotation: Quat::from_rotation_z(std::f32::consts::FRAC_PI_2), scale: Vec3::ONE };
    let bent = skin_mesh(&data, &weights, &joint_matrices(&d, &d.world_matrices(0), 0)).unwrap();
    let (mut swung, mut stayed) = (0, 0);
    for (i, p) in data.positions.iter().enumerate() {
        let w = weights.weights[i] / (weights.weights[i].x + weights.weights[i].y + weights.weights[i].z + weights.weights[i].w);
        let on_joint_1 = (0..4).map(|k| if weights.joints[i][k] == 1 { w[k] } else { 0.0 }).sum::<f32>();
        if on_joint_1 > 0.999 && p.y > 1.9 {
            let expected = Vec3::new(-(p.y - 1.0), 1.0 + p.x, p.z);
            assert!((bent.positions[i] - expected).length() < 1e-4, "vertex {i}: {} vs {expected}", bent.positions[i]);
            swung += 1;
        }
        if on_joint_1 < 0.001 {
            assert!((bent.positions[i] - *p).length() < 1e-5, "vertex {i} on the root joint moved");
            stayed += 1;
        }
    }
    assert!(swung >= 2 && stayed >= 2, "{swung} vertices swung, {stayed} stayed");
}
