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
    mat4 lookup;          // world → layer coordinates and depth, before the divide by w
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
// Which shadowed lights filter with the 3×3 tent (ShadowFilter::Tent) rather than 2×2: bit d
// for the d-th directional light, 4 + p for the p-th point light, 8 + s for the s-th spot light
// (backend::batch::LightLayout::tent).
layout(constant_id = 17) const uint SHADOW_TENT = 0u;
// Which take the nearest texel's comparison alone (ShadowFilter::Nearest), bits as above.
layout(constant_id = 21) const uint SHADOW_NEAREST = 0u;

bool filters_tent(uint bit) {
    return ((SHADOW_TENT >> bit) & 1u) != 0u;
}

bool filters_nearest(uint bit) {
    return ((SHADOW_NEAREST >> bit) & 1u) != 0u;
}

// Layer coordinates `xy` of the view with `params` kept two of its texels inside it (the map
// has no border: texels past the view hold other views or nothing).
vec2 inside_view(vec4 params, vec2 xy) {
    float margin = 2.0 * params.z * params.y;
    return clamp(xy, vec2(margin), vec2(params.y - margin));
}

// Where `world` falls in view `index` (the receiver moved `offset` along its normal n first):
// its layer coordinates, kept two texels inside the view so the filter stays in it, and depth.
vec3 view_coords(int index, vec3 world, vec3 n, float offset) {
    vec4 params = shadow_views[index].params;
    vec4 at = shadow_views[index].lookup * vec4(world + n * (params.w * offset), 1.0);
    vec3 coords = at.xyz * (1.0 / at.w);
    return vec3(inside_view(params, coords.xy), coords.z);
}

// A gather's four comparisons weighted bilinearly by `f`, the position between their texel
// centres. Its components: x (0, 1), y (1, 1), z (1, 0), w (0, 0).
float weigh_gather(vec4 lit, vec2 f) {
    return mix(mix(lit.w, lit.z, f.x), mix(lit.x, lit.y, f.x), f.y);
}

// How much light of the view with `params` reaches `coords` (1 lit … 0 shadowed; an empty
// view lights everything) with ShadowFilter::Tent: four bilinear comparisons half a texel
// around it, a 3×3-texel tent, filtered here rather than by the sampler so every device filters
// alike (lavapipe cannot filter depth formats linearly, so hardware filtering would differ
// between backends).
//
// The four taps at ±half a texel share their bilinear weights (they sit whole texels apart),
// and bilinear filtering is linear in the texels: so the four gathers are summed first and
// weighted once.
float params_visibility(vec4 params, vec3 coords) {
    // 1 / the layer's side: this view's resolution over the share of the layer it uses.
    float texel = params.z * params.y;
    vec2 s = coords.xy * (1.0 / texel);
    vec2 f = fract(s);
    // The gathers' centres: the texel corners at floor(s) and one texel on.
    vec2 lo = floor(s) * texel;
    vec2 hi = lo + texel;
    float layer = params.x;
    vec4 lit = textureGather(shadow_maps, vec3(lo, layer), coords.z) + textureGather(shadow_maps, vec3(hi.x, lo.y, layer), coords.z)
             + textureGather(shadow_maps, vec3(lo.x, hi.y, layer), coords.z) + textureGather(shadow_maps, vec3(hi, layer), coords.z);
    // Layer −1: no caster in the view (backend::batch::ShadowView::empty).
    return layer < 0.0 ? 1.0 : weigh_gather(lit, f) * 0.25;
}

// params_visibility with one gather: a 2×2-texel bilinear filter around `coords` (the default,
// ShadowFilter::Bilinear): a quarter of the tent's gathers, which are most of a lookup's cost
// on llvmpipe (measured: the shadows bench scene's shadows take 0.33 of the frame, 0.44 with
// the tent).
float params_visibility_bilinear(vec4 params, vec3 coords) {
    float texel = params.z * params.y;
    // Texel centres sit at (i + 0.5)·texel: s's integer part is the texel below and left.
    vec2 s = coords.xy * (1.0 / texel) - 0.5;
    vec2 f = fract(s);
    vec2 corner = (floor(s) + 1.0) * texel;
    float layer = params.x;
    vec4 lit = textureGather(shadow_maps, vec3(corner, layer), coords.z);
    return layer < 0.0 ? 1.0 : weigh_gather(lit, f);
}

// ShadowFilter::Nearest: the comparison of the texel `coords` falls in, by the sampler (nearest
// filtering): one texel read, the cheapest lookup.
float params_visibility_nearest(vec4 params, vec3 coords) {
    float lit = texture(shadow_maps, vec4(coords.xy, params.x, coords.z));
    return params.x < 0.0 ? 1.0 : lit;
}

// The view with `params` filtered as light bit `bit` asks (SHADOW_NEAREST, SHADOW_TENT, else
// bilinear).
float filtered_visibility(vec4 params, vec3 coords, uint bit) {
    if (filters_nearest(bit)) {
        return params_visibility_nearest(params, coords);
    }
    return filters_tent(bit) ? params_visibility(params, coords) : params_visibility_bilinear(params, coords);
}

// The view at `index`, filtered as light bit `bit` asks.
float view_visibility(int index, vec3 coords, uint bit) {
    return filtered_visibility(shadow_views[index].params, coords, bit);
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
    vec4 params = shadow_views[at].params;
    vec3 coords = (shadow_views[at].lookup * vec4(world + n * params.w, 1.0)).xyz;
    // Outside the view altogether, beside it or before or past its depth range: beyond a
    // region's box (ShadowSettings::region), lit. (A cascade's slice lies inside its view by
    // construction.)
    bool outside = any(lessThan(coords, vec3(0.0))) || any(greaterThan(coords, vec3(params.y, params.y, 1.0)));
    coords.xy = inside_view(params, coords.xy);
    float lit = filtered_visibility(params, coords, d);
    return chosen < 0 || outside ? 1.0 : lit;
}

// The debug view's tint of cascade `i`: red, green, blue, yellow; white beyond them.
vec3 cascade_tint(int i) {
    const vec3 tints[4] = vec3[4](vec3(1.0, 0.15, 0.1), vec3(0.1, 1.0, 0.15), vec3(0.15, 0.3, 1.0), vec3(1.0, 0.9, 0.1));
    return i < 0 ? vec3(1.0) : tints[min(i, 3)];
}

// The `s`-th shadowed spot light's one view (outside it the cone gives no light anyway).
float spot_visibility(Light light, uint s, vec3 world, vec3 n) {
    int index = CASCADE_SLOTS * int(SHADOWED_DIRECTIONAL) + int(s);
    vec3 coords = view_coords(index, world, n, distance(light.position.xyz, world));
    return view_visibility(index, coords, 8u + s);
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
    vec3 coords = view_coords(index, world, n, length(d));
    return view_visibility(index, coords, 4u + p);
}

#endif
