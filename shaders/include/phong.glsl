// Phong lighting in linear space. Light layout mirrors backend::batch::GpuLight (std140 = std430
// here: five vec4s).
//
// Lights come grouped by kind (directional, point, spot) and are read from a uniform block —
// uniform access the compiler can see, which llvmpipe turns into scalar loads instead of
// per-lane gathers — or, past MAX_UNIFORM_LIGHTS, from a storage buffer. How many of each kind
// there are is a specialization constant (backend::batch::LightLayout), so the loops have fixed
// trip counts; LIGHTS_DYNAMIC reads the count from the frame uniforms instead (many lights).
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
    vec4 cone;        // x cos(inner), y cos(outer) (spot); z range (> 0: (1 - d/range)² falloff)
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
    } else {
        l.position = uniform_lights[i].position;
        l.direction = uniform_lights[i].direction;
        l.color = uniform_lights[i].color;
        l.attenuation = uniform_lights[i].attenuation;
        l.cone = uniform_lights[i].cone;
    }
    return l;
}

// Diffuse + specular of light arriving along unit `l` (towards the light) with colour `c`, at a
// surface with unit normal n, seen along unit v (towards the eye).
vec3 phong(vec3 l, vec3 c, vec3 n, vec3 v, vec3 kd, vec3 ks, float shininess) {
    float lambert = max(dot(n, l), 0.0);
    vec3 r = reflect(-l, n);
    float spec = lambert > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
    return (kd * lambert + ks * spec) * c;
}

vec3 directional_light(Light light, vec3 n, vec3 v, vec3 kd, vec3 ks, float shininess) {
    return phong(-light.direction.xyz, light.color.rgb, n, v, kd, ks, shininess);
}

// A point light's direction (towards it) and distance falloff at p.
vec3 point_light(Light light, vec3 p, vec3 n, vec3 v, vec3 kd, vec3 ks, float shininess, out vec3 l, out float fall) {
    vec3 to_light = light.position.xyz - p;
    float d = length(to_light);
    l = to_light / max(d, 1e-6);
    if (light.cone.z > 0.0) {
        float t = clamp(1.0 - d / light.cone.z, 0.0, 1.0);
        fall = t * t;
    } else {
        fall = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
    }
    return phong(l, light.color.rgb, n, v, kd, ks, shininess) * fall;
}

vec3 spot_light(Light light, vec3 p, vec3 n, vec3 v, vec3 kd, vec3 ks, float shininess) {
    vec3 l;
    float fall;
    vec3 lit = point_light(light, p, n, v, kd, ks, shininess, l, fall);
    float c = dot(-l, light.direction.xyz);
    return lit * clamp((c - light.cone.y) / max(light.cone.x - light.cone.y, 1e-6), 0.0, 1.0);
}

#endif
