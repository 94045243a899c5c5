//! Rigid-body physics: `cargo run --release --features physics --example physics`. 300 boxes and
//! balls fall onto a procedural terrain (its heightfield collider is made from the terrain's own
//! mesh) and tumble into its valleys, under a sun casting shadows. rapier steps in `tick` at the
//! fixed rate, so `--headless --frames 300` is the same picture on every run. Click a body to
//! pick it (a ray cast into the physics world): it turns white and jumps.

use std::process::ExitCode;
use std::sync::Arc;

use lucerna::physics::{Body, BodyDesc, Physics, Shape};
use lucerna::prelude::*;
use lucerna::procedural::{Palette, TerrainDesc, shapes, terrain, thesis_heights};

#[path = "support/hash.rs"]
mod hash;
use hash::hash01;

/// Bodies dropped.
pub const BODIES: usize = 300;
/// Half the size of a box, and a ball's radius.
const HALF: f32 = 0.35;

/// The terrain, the bodies and what draws them.
pub struct PhysicsDemo {
    physics: Physics,
    terrain: Arc<Model>,
    cube: Arc<Model>,
    ball: Arc<Model>,
    /// (body, is a box, sRGB tint).
    bodies: Vec<(Body, bool, Vec4)>,
    picked: Option<Body>,
    camera: Camera,
}

impl PhysicsDemo {
    /// Builds the terrain and its collider, and the bodies above it.
    pub fn new(gfx: &mut Gfx) -> lucerna::Result<Self> {
        let desc = TerrainDesc { columns: 64, rows: 64, size: Vec2::splat(36.0), palette: Palette::Blended };
        let mesh = terrain(&desc, thesis_heights(11, 14.0, 2.5));
        let mut physics = Physics::new();
        physics.add(&BodyDesc::fixed(Shape::terrain(&desc, &mesh)?).named("terrain"))?;
        let ground = MaterialDesc { diffuse: Vec4::ONE, specular: Vec3::splat(0.05), shininess: 8.0, ..Default::default() };
        let terrain = Model::from_mesh(gfx, "terrain", &mesh, &ground)?;
        let plastic = MaterialDesc { specular: Vec3::splat(0.4), shininess: 32.0, ..Default::default() };
        let cube = Model::from_mesh(gfx, "box", &MeshData::cube(HALF * 2.0), &plastic)?;
        let ball = Model::from_mesh(gfx, "ball", &shapes::cube_sphere(8, HALF), &plastic)?;
        let mut bodies = Vec::with_capacity(BODIES);
        for i in 0..BODIES {
            // A 10 × 10 grid of columns, three bodies high, a little jittered and turned.
            let (col, row, layer) = (i % 10, (i / 10) % 10, i / 100);
            let at = Vec3::new(
                (col as f32 - 4.5) * 2.2 + (hash01(i, 1) - 0.5),
                6.0 + layer as f32 * 2.0 + hash01(i, 2) * 1.5,
                (row as f32 - 4.5) * 2.2 + (hash01(i, 3) - 0.5),
            );
            let turn = Quat::from_euler(EulerRot::XYZ, hash01(i, 4) * 3.0, hash01(i, 5) * 3.0, 0.0);
            let is_box = i % 2 == 0;
            let shape = if is_box { Shape::Cuboid(Vec3::splat(HALF)) } else { Shape::Ball(HALF) };
            let body = physics.add(&BodyDesc::dynamic(shape).at(at).rotated(turn).named(format!("body {i}")))?;
            let hue = hash01(i, 6);
            let tint = Vec4::new(0.55 + 0.4 * hue, 0.35 + 0.5 * (1.0 - hue), 0.3 + 0.5 * hash01(i, 7), 1.0);
            bodies.push((body, is_box, tint));
        }
        let camera = Camera::look_at(Vec3::new(0.0, 17.0, 27.0), Vec3::new(0.0, 0.5, 0.0));
        Ok(PhysicsDemo { physics, terrain, cube, ball, bodies, picked: None, camera })
    }

    /// The simulation (for tests).
    pub fn physics(&self) -> &Physics {
        &self.physics
    }
}

impl App for PhysicsDemo {
    fn tick(&mut self, _ctx: &mut Context, _time: f64, dt: f64) {
        self.physics.step(dt);
    }

    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        if let (true, Some(cursor)) = (frame.input().button_pressed(MouseButton::Left), frame.input().cursor()) {
            let ray = self.camera.ray(cursor, frame.size());
            self.picked = self.physics.cast_ray(&ray, 200.0).map(|hit| hit.body).filter(|b| self.bodies.iter().any(|(x, _, _)| x == b));
            if let Some(body) = self.picked {
                let kick = self.physics.velocity(body).unwrap_or_default() + Vec3::Y * 6.0;
                if let Some(b) = self.physics.rapier().bodies.get_mut(body.handle()) {
                    b.set_linvel(lucerna::physics::rapier3d::math::Vector::from_array(kick.to_array()), true);
                }
            }
        }
        self.camera.apply(frame);
        frame.set_ambient(Vec3::splat(0.3));
        frame.set_sky(Sky::gradient(Vec3::new(0.25, 0.45, 0.8), Vec3::new(0.75, 0.82, 0.9), Vec3::new(0.4, 0.38, 0.35)));
        let sun = Light::directional(Vec3::new(-0.5, -1.0, -0.35)).with_color(Vec3::new(1.0, 0.95, 0.85));
        frame.add_shadowed_light(sun, ShadowSettings { distance: 60.0, ..ShadowSettings::default() });
        self.terrain.draw(frame, Mat4::IDENTITY);
        for &(body, is_box, tint) in &self.bodies {
            let Some(t) = self.physics.transform(body) else { continue };
            let tint = if Some(body) == self.picked { Vec4::ONE } else { tint };
            let model = if is_box { &self.cube } else { &self.ball };
            model.draw_tinted(frame, Mat4::from_rotation_translation(t.rotation, t.translation), tint);
        }
        Ok(())
    }
}

/// The example's window.
pub fn settings() -> Settings {
    Settings { title: "lucerna: physics".into(), clear_color: [0.6, 0.72, 0.88, 1.0], ..Default::default() }
}

#[allow(dead_code)] // unused when tests include this file as a module
fn main() -> ExitCode {
    lucerna::run_main(settings(), PhysicsDemo::new)
}
