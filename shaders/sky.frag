#version 450
// The gradient sky: render::sky::Sky::color_towards is its CPU twin.
layout(push_constant) uniform SkyUniforms {
    mat4 inverse_view_projection;
    vec4 zenith;
    vec4 horizon;
    vec4 ground;
} sky;

layout(location = 0) in vec4 v_near;
layout(location = 1) in vec4 v_far;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 direction = normalize(v_far.xyz / v_far.w - v_near.xyz / v_near.w);
    float y = clamp(direction.y, -1.0, 1.0);
    vec3 far = y >= 0.0 ? sky.zenith.rgb : sky.ground.rgb;
    out_color = vec4(mix(sky.horizon.rgb, far, sqrt(abs(y))), 1.0);
}
