// Exposure and tonemapping of lit colour (render::tonemap): off, linear (exposure only), ACES
// (Narkowicz's fit) or Khronos PBR Neutral, folded by the TONEMAP specialization constant.
#ifndef LUCERNA_TONEMAP_GLSL
#define LUCERNA_TONEMAP_GLSL

#include "frame.glsl"

layout(constant_id = 19) const uint TONEMAP = 0u;

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// Khronos PBR Neutral (Khronos' reference implementation for glTF viewers).
vec3 pbr_neutral(vec3 color) {
    const float start = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(color.r, min(color.g, color.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    color -= offset;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < start) {
        return color;
    }
    const float d = 1.0 - start;
    float new_peak = 1.0 - d * d / (peak + d - start);
    color *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(color, vec3(new_peak), g);
}

vec3 tonemap(vec3 color) {
    if (TONEMAP == 0u) {
        return color;
    }
    color *= frame.exposure.x;
    if (TONEMAP == 2u) {
        return aces(color);
    }
    if (TONEMAP == 3u) {
        return pbr_neutral(color);
    }
    return color;
}

#endif
