// Image-based light for metallic-roughness materials (render::ibl): an atlas of equirectangular
// blocks — block 0 the diffuse irradiance, blocks 1..SPECULAR_LEVELS the radiance prefiltered
// for roughness 0, 0.2, … 1 — and the split-sum BRDF table. The IBL specialization constant
// says whether the frame has an environment (else the bindings hold 1×1 textures, never read).
#ifndef LUCERNA_IBL_GLSL
#define LUCERNA_IBL_GLSL

#include "frame.glsl"

layout(constant_id = 20) const bool IBL = false;

// render::ibl::SPECULAR_LEVELS.
#define SPECULAR_LEVELS 6.0

layout(set = 0, binding = 5) uniform sampler2D environment_atlas; // sRGB, repeat, no mips
layout(set = 0, binding = 6) uniform sampler2D brdf_table;        // x n·v, y roughness; rg scale, bias

// render::cube_map::equirectangular_at: longitude from −Z toward +X, latitude from straight up.
vec2 equirectangular(vec3 d) {
    return vec2(0.5 + atan(d.x, -d.z) / 6.28318531, acos(clamp(d.y, -1.0, 1.0)) / 3.14159265);
}

// A block's texel at `uv`, kept half a texel inside its rows (the texture repeats, and the
// blocks are stacked vertically); longitude wraps through the sampler's repeat. Level 0 by
// name: the atlas has no mips, and a lookup without derivatives is the cheapest there is.
vec3 atlas_block(float block, vec2 uv) {
    float rows = float(textureSize(environment_atlas, 0).y) / (SPECULAR_LEVELS + 1.0);
    float v = clamp(uv.y, 0.5 / rows, 1.0 - 0.5 / rows);
    return textureLod(environment_atlas, vec2(uv.x, (block + v) / (SPECULAR_LEVELS + 1.0)), 0.0).rgb;
}

vec3 environment_irradiance(vec3 n) {
    return atlas_block(0.0, equirectangular(n));
}

// The radiance along r prefiltered for `roughness`, between the two nearest levels.
vec3 environment_radiance(vec3 r, float roughness) {
    vec2 uv = equirectangular(r);
    float level = roughness * (SPECULAR_LEVELS - 1.0);
    float low = floor(level);
    float high = min(low + 1.0, SPECULAR_LEVELS - 1.0);
    return mix(atlas_block(1.0 + low, uv), atlas_block(1.0 + high, uv), level - low);
}

// f0's scale and bias from the split-sum table.
vec2 environment_brdf(float n_v, float roughness) {
    return textureLod(brdf_table, vec2(n_v, roughness), 0.0).rg;
}

#endif
