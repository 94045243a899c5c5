// Shadow lookups (render::shadow plans the views, backend::batch::shadow lays them out): every
// view is a layer of one depth array, sampled with hardware depth comparison. A frame without
// shadowed lights sets SHADOWS false and none of this runs.
#ifndef LUCERNA_SHADOW_GLSL
#define LUCERNA_SHADOW_GLSL

#include "phong.glsl"

// backend::batch::MAX_SHADOW_VIEWS.
#define MAX_SHADOW_VIEWS 24

// Layout mirrors backend::batch::GpuShadowView.
struct ShadowView {
    mat4 view_projection; // world → the light's clip space
    vec4 params;          // x layer, y coordinate scale (resolution / map size), z 1/resolution, w normal offset
};

layout(std140, set = 0, binding = 3) uniform ShadowViews {
    ShadowView shadow_views[MAX_SHADOW_VIEWS];
};
layout(set = 0, binding = 4) uniform sampler2DArrayShadow shadow_maps;

layout(constant_id = 12) const bool SHADOWS = false;

// How much of view `index`'s light reaches `world` (1 lit … 0 shadowed): the receiver moved
// `offset` along its normal n, then four bilinear comparisons around its texel (3×3 texels).
// `inside` says whether the point fell within the view, far enough from its edges to filter.
float view_visibility(int index, vec3 world, vec3 n, float offset, out bool inside) {
    mat4 m = shadow_views[index].view_projection;
    vec4 params = shadow_views[index].params;
    vec4 clip = m * vec4(world + n * (params.w * offset), 1.0);
    vec3 ndc = clip.xyz / clip.w;
    // The maps are drawn +Y up like the frame: row 0 is the view's top (ndc y = +1).
    vec2 uv = vec2(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    float texel = params.z;
    inside = all(greaterThan(uv, vec2(2.0 * texel))) && all(lessThan(uv, vec2(1.0 - 2.0 * texel))) && ndc.z <= 1.0 && clip.w > 0.0;
    uv = clamp(uv, vec2(1.5 * texel), vec2(1.0 - 1.5 * texel)) * params.y;
    float h = 0.5 * texel * params.y;
    float sum = texture(shadow_maps, vec4(uv + vec2(-h, -h), params.x, ndc.z))
              + texture(shadow_maps, vec4(uv + vec2(h, -h), params.x, ndc.z))
              + texture(shadow_maps, vec4(uv + vec2(-h, h), params.x, ndc.z))
              + texture(shadow_maps, vec4(uv + vec2(h, h), params.x, ndc.z));
    return sum * 0.25;
}

// A directional light's cascades: the first one the point lies well inside; lit beyond them.
float directional_visibility(Light light, vec3 world, vec3 n) {
    int first = int(light.shadow.x);
    int count = int(light.shadow.y);
    for (int i = 0; i < count; i++) {
        bool inside;
        float v = view_visibility(first + i, world, n, 1.0, inside);
        if (inside) {
            return v;
        }
    }
    return 1.0;
}

// A spot light's one view (outside it the cone gives no light anyway).
float spot_visibility(Light light, vec3 world, vec3 n) {
    bool inside;
    return view_visibility(int(light.shadow.x), world, n, distance(light.position.xyz, world), inside);
}

// A point light's cube face along the major axis from the light (render::shadow::CUBE_FACES).
float point_visibility(Light light, vec3 world, vec3 n) {
    vec3 d = world - light.position.xyz;
    vec3 a = abs(d);
    int face;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x > 0.0 ? 0 : 1;
    } else if (a.y >= a.z) {
        face = d.y > 0.0 ? 2 : 3;
    } else {
        face = d.z > 0.0 ? 4 : 5;
    }
    bool inside;
    return view_visibility(int(light.shadow.x) + face, world, n, length(d), inside);
}

#endif
