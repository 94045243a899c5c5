#version 450
// One mesh (terrain, sphere): model matrix and colour in push constants; the colour is
// multiplied by the vertex colour (white for meshes without one).
#include "anchor.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_color;

layout(push_constant) uniform Draw {
    mat4 model;
    vec4 color;
} draw;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec3 v_color;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_normal = mat3(draw.model) * in_normal;
    v_color = draw.color.rgb * in_color;
    gl_Position = anchor.view_projection * world;
}
