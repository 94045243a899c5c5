#version 450
// Immediate-mode UI (egui) triangles: positions in pixels from the target's top-left.

layout(location = 0) in vec2 in_position;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color; // sRGB, alpha premultiplied

// Vertex-only push constant: the target size in pixels.
layout(push_constant) uniform Push {
    vec2 viewport;
} push;

layout(location = 0) out vec2 v_uv;
layout(location = 1) out vec4 v_color;

void main() {
    v_uv = in_uv;
    v_color = in_color;
    // As text.vert: the viewport is flipped so pixel row 0 maps to y = +1.
    vec2 ndc = vec2(in_position.x / push.viewport.x * 2.0 - 1.0, 1.0 - in_position.y / push.viewport.y * 2.0);
    gl_Position = vec4(ndc, 0.0, 1.0);
}
