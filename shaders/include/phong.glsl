// Phong lighting in linear space. Light layout mirrors backend::batch::GpuLight (std140 = std430
// here: six vec4s).
//
// Lights come grouped by kind (directional, point, spot) and are read from a uniform block —
// uniform access the compiler can see, which llvmpipe turns into scalar loads instead of
// per-lane gathers when the index is a constant — or, past MAX_UNIFORM_LIGHTS, from a storage
// buffer. How many of each kind there are is a specialization constant
// (backend::batch::LightLayout), so each light is written out at a fixed index (lit_frag.glsl);
// LIGHTS_DYNAMIC reads the count from the frame uniforms instead (many lights), and loops.
#ifndef LUCERNA_PHONG_GLSL
#define LUCERNA_PHONG_GLSL

#define LIGHT_DIRECTIONAL 0u
#define LIGHT_POINT 1u
#define LIGHT_SPOT 2u

struct Light {
    vec4 position;    // xyz world position (point, spot)
    vec4 direction;   // xyz direction the light travels (directional, spot), unit
    vec4 color;       // rgb linear colour × intensity
    vec4 attenuation; // x constant, y linear, z quadratic, w kind
    vec4 cone;        // x cos(inner), y cos(outer), w 1/(x − y) (spot); z 1/range (0: no window)
    vec4 shadow;      // x first shadow view (< 0: none), y views (shadow.glsl)
};

// backend::batch::MAX_UNIFORM_LIGHTS.
#define MAX_UNIFORM_LIGHTS 128
#define LIGHTS_DYNAMIC 4294967295u

layout(std140, set = 0, binding = 1) uniform UniformLights {
    Light uniform_lights[MAX_UNIFORM_LIGHTS];
};
layout(std430, set = 0, binding = 2) readonly buffer StorageLights {
    Light storage_lights[];
};

layout(constant_id = 4) const uint DIRECTIONAL_LIGHTS = LIGHTS_DYNAMIC;
layout(constant_id = 5) const uint POINT_LIGHTS = LIGHTS_DYNAMIC;
layout(constant_id = 6) const uint SPOT_LIGHTS = LIGHTS_DYNAMIC;
layout(constant_id = 7) const bool LIGHTS_IN_STORAGE = false;

// Member by member: the two blocks' Light types differ in SPIR-V (explicit layouts), so a
// whole-struct copy from either into one local is not valid SPIR-V 1.0.
Light light_at(uint i) {
    Light l;
    if (LIGHTS_IN_STORAGE) {
        l.position = storage_lights[i].position;
        l.direction = storage_lights[i].direction;
        l.color = storage_lights[i].color;
        l.attenuation = storage_lights[i].attenuation;
        l.cone = storage_lights[i].cone;
        l.shadow = storage_lights[i].shadow;
    } else {
        l.position = uniform_lights[i].position;
        l.direction = uniform_lights[i].direction;
        l.color = uniform_lights[i].color;
        l.attenuation = uniform_lights[i].attenuation;
        l.cone = uniform_lights[i].cone;
        l.shadow = uniform_lights[i].shadow;
    }
    return l;
}

layout(constant_id = 8) const bool LIGHTS_WINDOWED = true;  // some light has a range
layout(constant_id = 9) const bool LIGHTS_INVERSE = true;   // some light has 1/(c + l·d + q·d²)

// What the lights of one fragment add up to, before the material: the material's colours
// multiply each sum once, not once per light. (Metallic-roughness: the Fresnel term is in the
// sums, as it changes with each light's half vector; the diffuse colour still multiplies once.)
struct Lighting {
    vec3 diffuse;
    vec3 specular;
};

// A material's metallic-roughness shading (render::material::MetallicRoughness) instead of
// Phong: Cook-Torrance with the GGX distribution, the height-correlated Smith visibility and
// Schlick's Fresnel, as the glTF spec's appendix B gives them.
layout(constant_id = 18) const bool PBR = false;

// What shades a surface: Phong's exponent, or metallic-roughness's reflectance at normal
// incidence (f0) and GGX alpha (roughness²).
struct Surface {
    float shininess;
    vec3 f0;
    float alpha;
};

#define PI 3.14159265

// One light's metallic-roughness terms. Light colours are scaled by π (the Lambert 1/π folded
// into them, as Phong's lights are), so a light of intensity 1 lights a white diffuse surface
// to 1 under either model.
// The split-sum environment BRDF (scale and bias of f0) as a fit in roughness and n·v:
// Karis, "Physically Based Shading on Mobile" (2014).
vec3 env_brdf_approx(vec3 f0, float roughness, float n_v) {
    const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022);
    const vec4 c1 = vec4(1.0, 0.0425, 1.04, -0.04);
    vec4 r = roughness * c0 + c1;
    float a004 = min(r.x * r.x, exp2(-9.28 * n_v)) * r.x + r.y;
    vec2 ab = vec2(-1.04, 1.04) * a004 + r.zw;
    return f0 * ab.x + ab.y;
}

void add_light_pbr(inout Lighting sum, vec3 l, vec3 c, float fall, vec3 n, vec3 v, Surface s) {
    float n_l = max(dot(n, l), 0.0);
    float n_v = max(dot(n, v), 1e-4);
    vec3 h = normalize(l + v);
    float n_h = max(dot(n, h), 0.0);
    float v_h = max(dot(v, h), 0.0);
    float a2 = s.alpha * s.alpha;
    float d = n_h * n_h * (a2 - 1.0) + 1.0;
    float distribution = a2 / (PI * d * d);
    float visibility = 0.5 / max(n_l * sqrt(n_v * n_v * (1.0 - a2) + a2) + n_v * sqrt(n_l * n_l * (1.0 - a2) + a2), 1e-6);
    vec3 fresnel = s.f0 + (1.0 - s.f0) * pow(1.0 - v_h, 5.0);
    vec3 radiance = c * (fall * n_l);
    sum.diffuse += radiance * (1.0 - fresnel);
    sum.specular += radiance * fresnel * (PI * distribution * visibility);
}

// Adds light of colour `c` scaled by `fall` (its falloff), arriving along unit `l` (towards the
// light) at a surface with unit normal n, seen along unit v (towards the eye). The scalars are
// multiplied first: one vector multiply-add per sum instead of scaling the colour too.
void add_light(inout Lighting sum, vec3 l, vec3 c, float fall, vec3 n, vec3 v, Surface s) {
    if (PBR) {
        add_light_pbr(sum, l, c, fall, n, v, s);
        return;
    }
    float shininess = s.shininess;
    float lambert = max(dot(n, l), 0.0);
    // reflect(-l, n), reusing dot(n, l): where it is negative, lambert (0) zeroes the highlight.
    vec3 r = (2.0 * lambert) * n - l;
    float spec = lambert > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
    sum.diffuse += c * (fall * lambert);
    sum.specular += c * (fall * spec);
}

void add_directional_light(inout Lighting sum, Light light, vec3 n, vec3 v, Surface s) {
    add_light(sum, -light.direction.xyz, light.color.rgb, 1.0, n, v, s);
}

// A point light's unit direction (towards it) from p and its falloff there. Both falloff forms
// are one formula, the window (1 - d/range)² (1/range in cone.z; 0: none) over the inverse
// polynomial ((1, 0, 0) for a range light), and specialization constants drop the half no light
// of the frame uses: a division per light per fragment is a tenth of a lit frame on llvmpipe,
// and a branch on the form (uniform as it is) costs about as much.
float falloff(Light light, vec3 p, out vec3 l) {
    vec3 to_light = light.position.xyz - p;
    float d = max(length(to_light), 1e-6);
    l = to_light / d;
    float fall = 1.0;
    if (LIGHTS_WINDOWED) {
        float window = clamp(1.0 - d * light.cone.z, 0.0, 1.0);
        fall = window * window;
    }
    if (LIGHTS_INVERSE) {
        fall /= light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d;
    }
    return fall;
}

void add_point_light(inout Lighting sum, Light light, vec3 p, vec3 n, vec3 v, Surface s) {
    vec3 l;
    float fall = falloff(light, p, l);
    add_light(sum, l, light.color.rgb, fall, n, v, s);
}

// cone: x cos(inner), y cos(outer), w 1 / (cos(inner) - cos(outer)).
void add_spot_light(inout Lighting sum, Light light, vec3 p, vec3 n, vec3 v, Surface s) {
    vec3 l;
    float fall = falloff(light, p, l);
    float cone = clamp((dot(-l, light.direction.xyz) - light.cone.y) * light.cone.w, 0.0, 1.0);
    add_light(sum, l, light.color.rgb, fall * cone, n, v, s);
}

#endif
