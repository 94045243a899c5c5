#version 450
// One directional and four point lights, Blinn-Phong (white specular × 0.3, exponent 32).
#include "anchor.glsl"

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_color;

layout(location = 0) out vec4 out_color;

vec3 shade(vec3 base, vec3 n, vec3 v, vec3 l, vec3 light) {
    float lambert = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = lambert > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) : 0.0;
    return light * (base * lambert + vec3(0.3 * spec));
}

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(anchor.eye.xyz - v_world);
    vec3 color = anchor.direction_color.w * v_color + shade(v_color, n, v, -anchor.direction.xyz, anchor.direction_color.rgb);
    for (int i = 0; i < 4; i++) {
        vec3 to_light = anchor.points[i].position_radius.xyz - v_world;
        float d = length(to_light);
        float fall = clamp(1.0 - d / anchor.points[i].position_radius.w, 0.0, 1.0);
        color += fall * fall * shade(v_color, n, v, to_light / d, anchor.points[i].color.rgb);
    }
    out_color = vec4(color, 1.0);
}
