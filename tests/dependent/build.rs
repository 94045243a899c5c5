fn main() {
    lucerna_build::compile_shaders_or_exit("shaders");
}
