//! Compiles GLSL to SPIR-V in `OUT_DIR` (see `lucerna-build`): the engine's built-in shaders
//! from `shaders/`, and the examples' own shaders from `examples/shaders/` (which examples and
//! tests include, the way a user's crate would).

fn main() {
    lucerna_build::compile_shaders_or_exit("shaders");
    lucerna_build::compile_shaders_to_or_exit("examples/shaders", "example_shaders");
}
