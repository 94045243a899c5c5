// Shadow lookups (render::shadow plans the views, backend::batch::shadow lays them out): every
// view is a layer of one depth array, sampled with depth comparison. A frame without
// shadowed lights specializes all of this away.
#ifndef LUCERNA_SHADOW_GLSL
#define LUCERNA_SHADOW_GLSL

#include "frame.glsl"
#include "phong.glsl"

// backend::batch::MAX_SHADOW_VIEWS, CASCADE_SLOTS: a shadowed directional light d has views
// CASCADE_SLOTS·d.., then come the spot lights' (one each), then the point lights' (six each).
#define MAX_SHADOW_VIEWS 24
#define CASCADE_SLOTS 4

// Layout mirrors backend::batch::GpuShadowView.
struct ShadowView {
    mat4 view_projection; // world → the light's clip space
    vec4 params;          // x layer, y coordinate scale (resolution / map size), z 1/resolution, w normal offset
    vec4 cascade;         // cascades: xyz the camera's axis, w where the cascade ends along it
};

layout(std140, set = 0, binding = 3) uniform ShadowViews {
    ShadowView shadow_views[MAX_SHADOW_VIEWS];
};
layout(set = 0, binding = 4) uniform sampler2DArrayShadow shadow_maps;

// How many lights of each kind cast shadows: the first ones of their kind (lights are sorted
// so, backend::batch::LightLayout::shadowed). A lookup exists only for them.
layout(constant_id = 12) const uint SHADOWED_DIRECTIONAL = 0u;
layout(constant_id = 13) const uint SHADOWED_POINT = 0u;
layout(constant_id = 14) const uint SHADOWED_SPOT = 0u;
// Debug view: tint each pixel by the cascade of the first shadowed directional light it uses.
layout(constant_id = 15) const bool DEBUG_CASCADES = false;

// Where `world` falls in view `index` (the receiver moved `offset` along its normal n first):
// `coords` is its layer position and depth; false when it lies outside the view or too near
// its edges to filter.
bool view_coords(int index, vec3 world, vec3 n, float offset, out vec3 coords) {
    vec4 params = shadow_views[index].params;
    vec4 clip = shadow_views[index].view_projection * vec4(world + n * (params.w * offset), 1.0);
    vec3 ndc = clip.xyz * (1.0 / clip.w);
    // The maps are drawn +Y up like the frame: row 0 is the view's top (ndc y = +1).
    vec2 uv = vec2(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    float texel = params.z;
    coords = vec3(clamp(uv, vec2(2.0 * texel), vec2(1.0 - 2.0 * texel)) * params.y, ndc.z);
    return all(greaterThan(uv, vec2(2.0 * texel))) && all(lessThan(uv, vec2(1.0 - 2.0 * texel))) && ndc.z <= 1.0 && clip.w > 0.0;
}

// How much light of the view with `params` reaches `coords` (1 lit … 0 shadowed; an empty
// view lights everything): four bilinear comparisons half a texel around it, a 3×3-texel tent,
// filtered here rather than by the sampler so every device filters alike (lavapipe cannot
// filter depth formats linearly, so hardware filtering would differ between backends).
//
// The four taps at ±half a texel share their bilinear weights (they sit whole texels apart),
// and bilinear filtering is linear in the texels: so the four gathers are summed first and
// weighted once. view_visibility: the same for the view at `index`.
float params_visibility(vec4 params, vec3 coords) {
    // 1 / the layer's side: this view's resolution over the share of the layer it uses.
    float texel = params.z * params.y;
    vec2 s = coords.xy * (1.0 / texel);
    vec2 f = fract(s);
    // The gathers' centres: the texel corners at floor(s) and one texel on.
    vec2 lo = floor(s) * texel;
    vec2 hi = lo + texel;
    float layer = params.x;
    // x (0, 1), y (1, 1), z (1, 0), w (0, 0): the four texels around each centre.
    vec4 lit = textureGather(shadow_maps, vec3(lo, layer), coords.z) + textureGather(shadow_maps, vec3(hi.x, lo.y, layer), coords.z)
             + textureGather(shadow_maps, vec3(lo.x, hi.y, layer), coords.z) + textureGather(shadow_maps, vec3(hi, layer), coords.z);
    float sum = mix(mix(lit.w, lit.z, f.x), mix(lit.x, lit.y, f.x), f.y);
    // Layer −1: no caster in the view (backend::batch::ShadowView::empty).
    return layer < 0.0 ? 1.0 : sum * 0.25;
}

float view_visibility(int index, vec3 coords) {
    return params_visibility(shadow_views[index].params, coords);
}

// A directional light's cascade for `world`: the first whose end along the camera's axis lies
// beyond it (unused slots end at the largest float, so they are never passed); count when it
// lies beyond them all. Comparisons at fixed slots, no branch, no per-pixel index: choosing by
// testing each cascade's box instead cost llvmpipe four view transforms per pixel.
int directional_cascade(Light light, uint d, vec3 world) {
    int first = CASCADE_SLOTS * int(d);
    float along = dot(world - frame.camera_position.xyz, shadow_views[first].cascade.xyz);
    int chosen = 0;
    for (int i = 0; i < CASCADE_SLOTS; i++) {
        chosen += along > shadow_views[first + i].cascade.w ? 1 : 0;
    }
    return chosen < int(light.shadow.y) ? chosen : -1;
}

// A directional light (the `d`-th shadowed one): its cascade's view and parameters loaded from
// the chosen slot, then one orthographic lookup (no divide); lit beyond them.
float directional_visibility(Light light, uint d, vec3 world, vec3 n) {
    int first = CASCADE_SLOTS * int(d);
    int chosen = directional_cascade(light, d, world);
    // One load at the chosen slot: llvmpipe fetches it per pixel, which is cheaper than
    // selecting among the four slots' twenty numbers (measured: 0.50 → 0.42 of the bench frame).
    int at = first + max(chosen, 0);
    mat4 view_projection = shadow_views[at].view_projection;
    vec4 params = shadow_views[at].params;
    vec3 ndc = (view_projection * vec4(world + n * params.w, 1.0)).xyz;
    vec2 uv = vec2(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    float margin = 2.0 * params.z;
    vec3 coords = vec3(clamp(uv, vec2(margin), vec2(1.0 - margin)) * params.y, ndc.z);
    return chosen < 0 ? 1.0 : params_visibility(params, coords);
}

// The debug view's tint of cascade `i`: red, green, blue, yellow; white beyond them.
vec3 cascade_tint(int i) {
    const vec3 tints[4] = vec3[4](vec3(1.0, 0.15, 0.1), vec3(0.1, 1.0, 0.15), vec3(0.15, 0.3, 1.0), vec3(1.0, 0.9, 0.1));
    return i < 0 ? vec3(1.0) : tints[min(i, 3)];
}

// The `s`-th shadowed spot light's one view (outside it the cone gives no light anyway).
float spot_visibility(Light light, uint s, vec3 world, vec3 n) {
    int index = CASCADE_SLOTS * int(SHADOWED_DIRECTIONAL) + int(s);
    vec3 coords;
    view_coords(index, world, n, distance(light.position.xyz, world), coords);
    return view_visibility(index, coords);
}

// The `p`-th shadowed point light's cube face along the major axis from the light
// (render::shadow::CUBE_FACES).
float point_visibility(Light light, uint p, vec3 world, vec3 n) {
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
    int index = CASCADE_SLOTS * int(SHADOWED_DIRECTIONAL) + int(SHADOWED_SPOT) + 6 * int(p) + face;
    vec3 coords;
    view_coords(index, world, n, length(d), coords);
    return view_visibility(index, coords);
}

#endif
