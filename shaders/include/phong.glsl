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
// multiply each sum once, not once per light.
struct Lighting {
    vec3 diffuse;
    vec3 specular;
};

// Adds light of colour `c` scaled by `fall` (its falloff), arriving along unit `l` (towards the
// light) at a surface with unit normal n, seen along unit v (towards the eye). The scalars are
// multiplied first: one vector multiply-add per sum instead of scaling the colour too.
void add_light(inout Lighting sum, vec3 l, vec3 c, float fall, vec3 n, vec3 v, float shininess) {
    float lambert = max(dot(n, l), 0.0);
    // reflect(-l, n), reusing dot(n, l): where it is negative, lambert (0) zeroes the highlight.
    vec3 r = (2.0 * lambert) * n - l;
    float spec = lambert > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
    sum.diffuse += c * (fall * lambert);
    sum.specular += c * (fall * spec);
}

void add_directional_light(inout Lighting sum, Light light, vec3 n, vec3 v, float shininess) {
    add_light(sum, -light.direction.xyz, light.color.rgb, 1.0, n, v, shininess);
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

void add_point_light(inout Lighting sum, Light light, vec3 p, vec3 n, vec3 v, float shininess) {
    vec3 l;
    float fall = falloff(light, p, l);
    add_light(sum, l, light.color.rgb, fall, n, v, shininess);
}

// cone: x cos(inner), y cos(outer), w 1 / (cos(inner) - cos(outer)).
void add_spot_light(inout Lighting sum, Light light, vec3 p, vec3 n, vec3 v, float shininess) {
    vec3 l;
    float fall = falloff(light, p, l);
    float cone = clamp((dot(-l, light.direction.xyz) - light.cone.y) * light.cone.w, 0.0, 1.0);
    add_light(sum, l, light.color.rgb, fall * cone, n, v, shininess);
}

#endif
