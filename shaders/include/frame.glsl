// Per-frame data shared by the lit shaders (set 0). Layout mirrors render::scene::FrameUniforms.
#ifndef LUCERNA_FRAME_GLSL
#define LUCERNA_FRAME_GLSL

layout(set = 0, binding = 0) uniform FrameUniforms {
    mat4 view_projection;
    vec4 camera_position; // xyz world position
    vec4 ambient;         // rgb linear ambient light
    uvec4 counts;         // lights: x directional, y point, z spot, w all (grouped in that order)
    vec4 fog_color;       // rgb linear (fog.glsl)
    vec4 fog;             // x end, y 1/(end - start) (linear); z density (exponential forms)
    vec4 exposure;        // x exposure multiplier (tonemap.glsl), y environment intensity (ibl.glsl)
} frame;

#endif
