//! Point meshes: each drawn `point_size` pixels wide, the size a per-draw value (not per
//! instance), so two meshes of different sizes in one frame keep their own.

use lucerna::glam::{Mat4, Vec3, Vec4};
use lucerna::prelude::*;
use lucerna::render::{Material, MaterialDesc, Mesh, MeshData, Topology};
use lucerna::testing::render_scene;

const SIZE: (u32, u32) = (64, 32);

struct Points {
    small: Mesh,
    large: Mesh,
    white: Material,
}

impl App for Points {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        // One world unit per pixel; the points sit on pixel corners, so an even size covers
        // whole pixels.
        let projection = Mat4::orthographic_rh(0.0, SIZE.0 as f32, 0.0, SIZE.1 as f32, -1.0, 1.0);
        frame.set_camera(projection, Vec3::Z);
        // Two instances of each, so a per-instance size would show as well.
        for x in [0.0, 32.0] {
            frame.draw_mesh(&self.small, &self.white, Mat4::from_translation(Vec3::new(x, 0.0, 0.0)));
            frame.draw_mesh(&self.large, &self.white, Mat4::from_translation(Vec3::new(x, 0.0, 0.0)));
        }
        Ok(())
    }
}

fn point(at: Vec3, size: f32) -> MeshData {
    MeshData { positions: vec![at], indices: vec![0], topology: Topology::Points, point_size: size, ..Default::default() }
}

/// White pixels in the `w`-wide column band from `x0`.
fn white_in(image: &lucerna::image::RgbaImage, x0: u32, w: u32) -> usize {
    (x0..x0 + w).flat_map(|x| (0..image.height()).map(move |y| (x, y))).filter(|&(x, y)| image.get_pixel(x, y).0[0] > 200).count()
}

#[test]
fn each_point_mesh_is_as_wide_as_its_own_point_size() {
    let settings = Settings { width: SIZE.0, height: SIZE.1, clear_color: [0.0, 0.0, 1.0, 1.0], ..Default::default() };
    let report = render_scene(&settings, |gfx| {
        let white = gfx.create_material("white", &MaterialDesc { diffuse: Vec4::ONE, lit: false, ..Default::default() })?;
        Ok(Points {
            small: gfx.create_mesh("small point", &point(Vec3::new(8.0, 16.0, 0.0), 4.0))?,
            large: gfx.create_mesh("large point", &point(Vec3::new(20.0, 16.0, 0.0), 10.0))?,
            white,
        })
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.validation.errors + report.validation.warnings, 0);
    // Each copy: the small point in columns 0..14, the large one in 14..32 (then again + 32).
    for copy in [0, 32] {
        assert_eq!(white_in(&report.image, copy, 14), 16, "a 4-pixel point covers 4 × 4 pixels (copy at {copy})");
        assert_eq!(white_in(&report.image, copy + 14, 18), 100, "a 10-pixel point covers 10 × 10 pixels (copy at {copy})");
    }
}
