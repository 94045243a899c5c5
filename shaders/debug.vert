#version 450
// Debug lines and points (frame.debug_line and friends): world positions through the camera,
// linear colours, no lighting. Points carry their size (clamped to the device's range on the CPU).

layout(location = 0) in vec3 in_position;
layout(location = 1) in float in_size;
layout(location = 2) in vec4 in_color;

layout(push_constant) uniform Push {
    mat4 view_projection;
} push;

layout(location = 0) out vec4 v_color;

void main() {
    v_color = in_color;
    gl_Position = push.view_projection * vec4(in_position, 1.0);
    gl_PointSize = in_size;
}
