//! The first example: a lit, textured cube, seen by a camera circling it — what most programs
//! start from. Twelve lines: a texture from a file, a model from a mesh and a material, and a
//! closure that draws it each frame under a camera and a sun.
//!
//! `cargo run --example cube` (window) or `cargo run --example cube -- --headless --out cube.png`.

use lucerna::prelude::*;

fn main() -> std::process::ExitCode {
    lucerna::run_main(Settings { title: "lucerna: cube".into(), clear_color: [0.12, 0.14, 0.18, 1.0], ..Default::default() }, |gfx| {
        let stone = gfx.load_texture(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/textures/stone.jpg"))?;
        let cube = Model::from_mesh(gfx, "cube", &MeshData::cube(1.0), &MaterialDesc::textured(stone))?;
        Ok(move |frame: &mut Frame<'_>| {
            Camera::look_at(Quat::from_rotation_y(frame.time() as f32 * 0.5) * Vec3::new(1.5, 1.2, 2.1), Vec3::ZERO).apply(frame);
            frame.add_light(Light::directional(Vec3::new(-0.4, -1.0, -0.6)));
            cube.draw(frame, Mat4::IDENTITY);
            Ok(())
        })
    })
}
