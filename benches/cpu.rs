//! CPU micro-benchmarks (criterion): the work lucerna does on the CPU outside the driver —
//! image comparison, shader reflection, noise, terrain, voxel meshing, surface nets.
//! `cargo bench --bench cpu`. (Comparisons with other crates: `bench --scene noise`.)

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use image::{Rgba, RgbaImage};
use lucerna::backend::shader::reflect;
use lucerna::render::shaders::SHADERS;
use lucerna::testing::{Tolerance, compare};

fn reference_compare(c: &mut Criterion) {
    let a = RgbaImage::from_fn(800, 600, |x, y| Rgba([(x % 256) as u8, (y % 256) as u8, 40, 255]));
    let b = RgbaImage::from_fn(800, 600, |x, y| Rgba([(x % 256) as u8, (y % 256) as u8, if (x + y) % 97 == 0 { 90 } else { 41 }, 255]));
    c.bench_function("compare 800x600", |bench| bench.iter(|| compare(black_box(&a), black_box(&b), Tolerance::default())));
}

fn shader_reflection(c: &mut Criterion) {
    c.bench_function("reflect built-in shaders", |bench| {
        bench.iter(|| {
            SHADERS.iter().map(|(name, bytes)| reflect(name, black_box(bytes)).map(|i| i.inputs.len()).unwrap_or(0)).sum::<usize>()
        })
    });
}

fn noise(c: &mut Criterion) {
    let perlin = lucerna::procedural::Perlin::new(1);
    c.bench_function("perlin3 x1000", |b| b.iter(|| (0..1000).map(|i| perlin.noise3(i as f32 * 0.013, 0.5, 0.25)).sum::<f32>()));
    let fbm = lucerna::procedural::Fbm::new(1, 6);
    c.bench_function("fbm3 grid 256x256x6", |b| b.iter(|| fbm.grid3((0.1, 0.2, 0.3), 0.05, 256, 256)));
}

fn meshing(c: &mut Criterion) {
    use lucerna::glam::{IVec3, UVec3, Vec2, Vec3};
    use lucerna::procedural::{Atlas, Chunk, TerrainDesc, mesh_chunk, surface_nets, terrain, thesis_heights};
    let desc = TerrainDesc { columns: 256, rows: 256, size: Vec2::splat(256.0), ..Default::default() };
    let heights = thesis_heights(1, 40.0, 8.0);
    c.bench_function("terrain 256x256", |b| b.iter(|| terrain(&desc, &heights)));
    let chunk = Chunk::generate(IVec3::ZERO, 32, |p| u8::from(p.y < 16 + (p.x + p.z) % 5));
    let atlas = Atlas { tiles: 4, tile: |_, _| 0 };
    c.bench_function("voxel chunk 32^3", |b| b.iter(|| mesh_chunk(&chunk, |_| 0, &atlas)));
    c.bench_function("surface nets sphere 32^3", |b| {
        b.iter(|| surface_nets(|p| p.length() - 10.0, Vec3::splat(-12.0), Vec3::splat(12.0), UVec3::splat(32)))
    });
}

criterion_group!(cpu, reference_compare, shader_reflection, noise, meshing);
criterion_main!(cpu);
