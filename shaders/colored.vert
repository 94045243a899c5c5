#version 450
// The "colored" material: unlit vertex colours, one model-view-projection matrix per draw.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_color;

layout(push_constant) uniform Push {
    mat4 mvp;
} push;

layout(location = 0) out vec3 v_color;

void main() {
    v_color = in_color;
    gl_Position = push.mvp * vec4(in_position, 1.0);
}
