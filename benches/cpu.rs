//! CPU micro-benchmarks (criterion): the work lucerna does on the CPU outside the driver.
//! Later issues add noise, meshing and loading here. `cargo bench --bench cpu`.

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use image::{Rgba, RgbaImage};
use lucerna::backend::vulkan::shader::reflect;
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

criterion_group!(cpu, reference_compare, shader_reflection);
criterion_main!(cpu);
