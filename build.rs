//! Compiles `shaders/**/*.{vert,frag,comp}` to SPIR-V in `OUT_DIR` (see `lucerna-build`).

fn main() {
    lucerna_build::compile_shaders_or_exit("shaders");
}
