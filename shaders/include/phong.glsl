// Phong lighting in linear space. Light layout mirrors render::light::GpuLight (std430).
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
    vec4 cone;        // x cos(inner), y cos(outer)
};

layout(std430, set = 0, binding = 1) readonly buffer Lights {
    Light lights[];
};

// Diffuse + specular of one light at a surface point. n and v unit; v points to the eye.
vec3 phong_light(Light light, vec3 p, vec3 n, vec3 v, vec3 kd, vec3 ks, float shininess) {
    uint kind = uint(light.attenuation.w);
    vec3 l;
    float fall = 1.0;
    if (kind == LIGHT_DIRECTIONAL) {
        l = -light.direction.xyz;
    } else {
        vec3 to_light = light.position.xyz - p;
        float d = length(to_light);
        l = to_light / max(d, 1e-6);
        fall = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
        if (kind == LIGHT_SPOT) {
            float c = dot(-l, light.direction.xyz);
            fall *= clamp((c - light.cone.y) / max(light.cone.x - light.cone.y, 1e-6), 0.0, 1.0);
        }
    }
    float lambert = max(dot(n, l), 0.0);
    vec3 r = reflect(-l, n);
    float spec = lambert > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
    return (kd * lambert + ks * spec) * light.color.rgb * fall;
}

#endif
