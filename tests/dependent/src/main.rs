//! A user's program: its own shaders (compiled by its build.rs with lucerna-build), a
//! triangle drawn headless, and a check of the result. Exit 0 only if the pixels are right.

use std::process::ExitCode;

use lucerna::prelude::*;

mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

struct Flat {
    pipeline: Pipeline,
    vertices: Buffer,
}

impl App for Flat {
    fn render(&mut self, frame: &mut Frame<'_>) -> lucerna::Result<()> {
        // Linear 1.0 / 0.5 / 0.0: the sRGB target stores 255 / 187.5 (187 or 188) / 0.
        frame.draw_with(&self.pipeline, &[&self.vertices], 0..3, &[1.0f32, 0.5, 0.0, 1.0]);
        Ok(())
    }
}

fn main() -> ExitCode {
    let settings = Settings { width: 64, height: 64, headless: true, ..Default::default() };
    let report = lucerna::run_headless(&settings, |gfx| {
        let vertices = gfx.create_vertex_buffer("dependent.vertices", &[[-0.8f32, -0.8], [0.8, -0.8], [0.0, 0.8]])?;
        let pipeline = gfx.create_pipeline(&PipelineDesc {
            name: "flat",
            vertex_spirv: shaders::get("flat.vert").unwrap_or_default(),
            fragment_spirv: shaders::get("flat.frag").unwrap_or_default(),
            vertex_layout: VertexLayout::interleaved(&[VertexFormat::Float32x2]),
            push_constant_size: 16,
            depth_test: false,
            ..Default::default()
        })?;
        Ok(Flat { pipeline, vertices })
    });
    match report {
        Ok(report) => {
            let centre = report.image.get_pixel(32, 32).0;
            let corner = report.image.get_pixel(0, 0).0;
            let orange = centre[0] == 255 && (187..=188).contains(&centre[1]) && centre[2] == 0;
            if orange && corner == [0, 0, 0, 255] {
                println!("dependent: ok, centre {centre:?}, validation {}", report.validation);
                ExitCode::SUCCESS
            } else {
                eprintln!("dependent: wrong pixels: centre {centre:?}, corner {corner:?}");
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("dependent: error: {e}");
            ExitCode::FAILURE
        }
    }
}
