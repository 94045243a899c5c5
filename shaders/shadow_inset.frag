#version 450
// A shadow map's depth in grey (shadow_inset.vert): nothing drawn white, casters darker the
// nearer they are to the light. Depth is raised to the 32nd power: the scene sits in the far
// end of a map's depth range (cascades reach far toward the light), where small differences
// must show. A frame of 5 % around it.
layout(push_constant) uniform Inset {
    vec4 rect;
    vec4 layer;
} inset;
layout(set = 0, binding = 0) uniform sampler2DArray maps; // sampled without comparison

layout(location = 0) in vec2 v_uv;
layout(location = 0) out vec4 out_color;

void main() {
    float depth = texture(maps, vec3(v_uv, inset.layer.x)).r;
    vec2 edge = min(v_uv, inset.layer.y - v_uv) / inset.layer.y;
    bool frame = min(edge.x, edge.y) < 0.05;
    out_color = vec4(frame ? vec3(1.0, 0.8, 0.2) : vec3(pow(depth, 32.0)), 1.0);
}
