#version 450
#include "color.glsl"
// egui's colours are sRGB with premultiplied alpha and its textures sRGB (sampled as linear
// here). egui mixes texture and vertex colour in sRGB, so both go there, are multiplied, and the
// product returns to linear for the sRGB target, as egui's own painters do on sRGB targets.

layout(location = 0) in vec2 v_uv;
layout(location = 1) in vec4 v_color;

layout(set = 0, binding = 0) uniform sampler2D ui_texture;

layout(location = 0) out vec4 out_color;

void main() {
    vec4 texel = texture(ui_texture, v_uv);
    vec4 srgb = vec4(linear_to_srgb(texel.rgb), texel.a) * v_color;
    out_color = vec4(srgb_to_linear(srgb.rgb), srgb.a);
}
