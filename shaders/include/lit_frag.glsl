// The body of lit.frag, lit_mask.frag, their _colored variants and the _normal_mapped ones
// (NORMAL_MAP): Phong, metallic-roughness (PBR) or unlit shading of a material, colour × map × vertex colour. Only the ALPHA_MASK variants may discard: a shader
// that can discard keeps lavapipe (and many GPUs) from rejecting hidden fragments before
// shading them. The VERTEX_COLOR (_colored) variants interpolate the colour; the others take it
// flat, per instance.
//
// Specialization constants (backend::batch::PipelineKey::specialization) remove what a draw
// does not use: sampling absent maps (a 1×1 white texture would multiply by exactly 1),
// lighting for unlit materials, the facing test where back faces are culled. The driver folds
// them, so each variant pays only for what it shades.
// Distance fog (fog.glsl) applies to lit and unlit materials alike; shadows (shadow.glsl) dim
// the lights that cast them.
// Colours arrive linear: the material's diffuse colour × the tint per instance, vertex colours
// per vertex (both converted on the CPU, once).
#include "frame.glsl"
#include "phong.glsl"
#include "fog.glsl"
#include "shadow.glsl"
#include "tonemap.glsl"
#include "ibl.glsl"

// The vertex stage's three outputs (lit_vert.glsl says why the uv is packed in them).
layout(location = 0) in vec4 v_world;  // xyz world position, w u
layout(location = 1) in vec4 v_normal; // xyz world normal, w v
// Linear: material diffuse × the instance's tint (× the vertex colour: VERTEX_COLOR variants).
#ifdef VERTEX_COLOR
layout(location = 2) in vec4 v_color;
#else
layout(location = 2) flat in vec4 v_color;
#endif
#ifdef NORMAL_MAP
layout(location = 3) in vec4 v_tangent; // xyz world tangent, w the bitangent's sign
#endif

// Layout mirrors render::material::MaterialUniforms.
layout(set = 1, binding = 0) uniform MaterialUniforms {
    vec4 specular; // linear rgb, w shininess (metallic-roughness: x metalness, y roughness, z occlusion strength)
    vec4 params;   // x alpha cut-off (0: none), y 1 = lit, 0 = unlit, z normal-map scale
    vec4 emissive; // linear rgb, added after lighting
} material;
layout(set = 1, binding = 1) uniform sampler2D diffuse_map;
layout(set = 1, binding = 2) uniform sampler2D specular_map;  // metallic-roughness: roughness green, metalness blue
layout(set = 1, binding = 3) uniform sampler2D normal_map;    // data, OpenGL convention (green up)
layout(set = 1, binding = 4) uniform sampler2D emissive_map;  // sRGB
layout(set = 1, binding = 5) uniform sampler2D occlusion_map; // data, red

layout(location = 0) out vec4 out_color;

layout(constant_id = 0) const bool HAS_DIFFUSE_MAP = true;
layout(constant_id = 1) const bool HAS_SPECULAR_MAP = true;
layout(constant_id = 2) const bool HAS_EMISSIVE_MAP = true;
layout(constant_id = 3) const bool LIT = true;
layout(constant_id = 10) const bool BACK_FACES = true; // false: culled, never shaded
layout(constant_id = 16) const bool HAS_OCCLUSION_MAP = true;

#ifdef NORMAL_MAP
// The normal-mapped normal, in MikkTSpace's frame: the tangent along +u, the bitangent the
// surface normal × tangent × the sign. A texel is decoded with 128 as zero, (255·t − 128)/127,
// and applied as slopes over the surface normal (x/z, y/z: the same direction), scaled by the
// interpolated normal's length so that the normal itself needs no normalising first: within
// half an 8-bit step of flat the slope is exactly 0, and a flat map shades bit for bit as no
// map, whatever the sampler's rounding.
vec3 mapped_normal(vec2 uv) {
    vec3 t = texture(normal_map, uv).xyz * (255.0 / 127.0) - (128.0 / 127.0);
    vec2 slope = t.xy * (material.params.z / max(t.z, 1.0 / 127.0));
    slope = mix(slope, vec2(0.0), lessThan(abs(t.xy), vec2(0.5 / 127.0)));
    vec3 normal = v_normal.xyz;
    vec3 tangent = normalize(v_tangent.xyz);
    vec3 bitangent = (v_tangent.w < 0.0 ? -1.0 : 1.0) * cross(normal, tangent); // × |normal|
    return normalize(normal + (slope.x * length(normal)) * tangent + slope.y * bitangent);
}
#endif

// One light of each kind: light `i` of the frame, the `k`-th of its kind; `casts`: it is one of
// the shadowed lights (which come first in each kind), a constant at every call.
void directional_light(inout Lighting sum, uint i, vec3 n, vec3 v, Surface s, bool casts) {
    Light light = light_at(i);
    if (casts) {
        light.color.rgb *= directional_visibility(light, i, v_world.xyz, n);
    }
    add_directional_light(sum, light, n, v, s);
}

void point_light(inout Lighting sum, uint i, uint k, vec3 n, vec3 v, Surface s, bool casts) {
    Light light = light_at(i);
    if (casts) {
        light.color.rgb *= point_visibility(light, k, v_world.xyz, n);
    }
    add_point_light(sum, light, v_world.xyz, n, v, s);
}

void spot_light(inout Lighting sum, uint i, uint k, vec3 n, vec3 v, Surface s, bool casts) {
    Light light = light_at(i);
    if (casts) {
        light.color.rgb *= spot_visibility(light, k, v_world.xyz, n);
    }
    add_spot_light(sum, light, v_world.xyz, n, v, s);
}

// M(0u) … M(3u): as many as may cast shadows (backend::batch::MAX_SHADOWED_LIGHTS).
#define EACH_SHADOWED_LIGHT(M) M(0u) M(1u) M(2u) M(3u)

void main() {
    vec4 base = v_color;
    vec2 uv = vec2(v_world.w, v_normal.w);
    if (HAS_DIFFUSE_MAP) {
        base *= texture(diffuse_map, uv);
    }
#ifdef ALPHA_MASK
    if (base.a < material.params.x) {
        discard;
    }
#endif
    vec3 emissive = material.emissive.rgb;
    if (HAS_EMISSIVE_MAP) {
        emissive *= texture(emissive_map, uv).rgb;
    }
    if (!LIT) {
        out_color = vec4(apply_fog(base.rgb + emissive, v_world.xyz), base.a);
        return;
    }
#ifdef NORMAL_MAP
    vec3 n = mapped_normal(uv);
#else
    vec3 n = normalize(v_normal.xyz);
#endif
    vec3 v = normalize(frame.camera_position.xyz - v_world.xyz);
    if (BACK_FACES && !gl_FrontFacing) {
        n = -n; // two-sided surfaces are lit on the side seen
    }
    vec3 ks = material.specular.rgb;
    vec3 diffuse_color = base.rgb;
    Surface s = Surface(material.specular.w, vec3(0.0), 1.0);
    float roughness = 1.0;
    if (PBR) {
        // specular: x metalness, y roughness, z occlusion strength; the map: roughness in
        // green, metalness in blue (glTF's packing).
        float metallic = material.specular.x;
        roughness = material.specular.y;
        if (HAS_SPECULAR_MAP) {
            vec4 mr = texture(specular_map, uv);
            roughness *= mr.g;
            metallic *= mr.b;
        }
        // Below 0.045 the GGX peak of a point light is narrower than a pixel (and f32's range).
        roughness = clamp(roughness, 0.045, 1.0);
        s = Surface(0.0, mix(vec3(0.04), base.rgb, metallic), roughness * roughness);
        diffuse_color = base.rgb * (1.0 - metallic);
        ks = vec3(1.0); // the Fresnel colour is in the sums
    } else if (HAS_SPECULAR_MAP) {
        ks *= texture(specular_map, uv).rgb;
    }
    // One loop per kind of light (see phong.glsl), fixed trip counts unless dynamic.
    uint directional = DIRECTIONAL_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.x : DIRECTIONAL_LIGHTS;
    uint points = POINT_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.y : POINT_LIGHTS;
    uint spots = SPOT_LIGHTS == LIGHTS_DYNAMIC ? frame.counts.z : SPOT_LIGHTS;
    float occlusion = 1.0;
    if (HAS_OCCLUSION_MAP) {
        occlusion = texture(occlusion_map, uv).r;
        occlusion = PBR ? 1.0 + material.specular.z * (occlusion - 1.0) : occlusion;
    }
    vec3 ambient = frame.ambient.rgb * occlusion;
    Lighting sum = Lighting(ambient, vec3(0.0));
    if (PBR) {
        // Light from everywhere, reflected by the specular lobe: the ambient colour, plus the
        // environment prefiltered for this roughness (IBL), through the split-sum BRDF — its
        // table with an environment, Karis' analytic fit of it without ("Physically Based
        // Shading on Mobile", 2014: no texture read where there is nothing to light).
        float n_v = max(dot(n, v), 1e-4);
        vec3 around = ambient;
        vec3 scale_bias;
        if (IBL) {
            float strength = frame.exposure.y * occlusion;
            sum.diffuse += environment_irradiance(n) * strength;
            around += environment_radiance(reflect(-v, n), roughness) * strength;
            vec2 ab = environment_brdf(n_v, roughness);
            scale_bias = s.f0 * ab.x + ab.y;
        } else {
            scale_bias = env_brdf_approx(s.f0, roughness, n_v);
        }
        sum.specular = around * scale_bias;
    }
    // The shadowed lights (the first SHADOWED_* of each kind) are shaded at indices fixed when
    // the pipeline is built, the others in loops: Mesa 22.3's lavapipe keeps loops rolled, so
    // what depends on a loop's index is worked out per pixel — the views a light's lookup reads
    // loaded lane by lane, its filter (SHADOW_TENT) branched on with both sides run. At a
    // constant index the views are loaded once per draw and the choice folds. (Writing out
    // every light instead runs no faster and builds each lit pipeline slower: 85 ms more to
    // cubes-1k's first frame for 16 per kind.)
#define DIRECTIONAL_AT(k) if (k < SHADOWED_DIRECTIONAL) { directional_light(sum, k, n, v, s, true); }
#define POINT_AT(k) if (k < SHADOWED_POINT) { point_light(sum, directional + k, k, n, v, s, true); }
#define SPOT_AT(k) if (k < SHADOWED_SPOT) { spot_light(sum, directional + points + k, k, n, v, s, true); }
    EACH_SHADOWED_LIGHT(DIRECTIONAL_AT)
    EACH_SHADOWED_LIGHT(POINT_AT)
    EACH_SHADOWED_LIGHT(SPOT_AT)
    for (uint i = SHADOWED_DIRECTIONAL; i < directional; i++) {
        directional_light(sum, i, n, v, s, false);
    }
    for (uint k = SHADOWED_POINT; k < points; k++) {
        point_light(sum, directional + k, k, n, v, s, false);
    }
    for (uint k = SHADOWED_SPOT; k < spots; k++) {
        spot_light(sum, directional + points + k, k, n, v, s, false);
    }
    vec3 color = diffuse_color * sum.diffuse + ks * sum.specular + emissive;
    if (DEBUG_CASCADES && SHADOWED_DIRECTIONAL > 0u) {
        color = mix(color, cascade_tint(directional_cascade(light_at(0u), 0u, v_world.xyz)), 0.4);
    }
    out_color = vec4(apply_fog(tonemap(color), v_world.xyz), base.a);
}
