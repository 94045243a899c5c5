#version 450
#include "color.glsl"

layout(location = 0) in vec3 v_color;
layout(location = 0) out vec4 out_color;

void main() {
    // Vertex colours are authored in sRGB; the sRGB target encodes linear values on write.
    out_color = vec4(srgb_to_linear(v_color), 1.0);
}
