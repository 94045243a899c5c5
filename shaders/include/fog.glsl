// Distance fog, blended in linear space after lighting (render::fog::Fog::visibility is its CPU
// twin). The form is a specialization constant (backend::batch::LightLayout::fog): a frame
// without fog folds all of it away.
#ifndef LUCERNA_FOG_GLSL
#define LUCERNA_FOG_GLSL

#include "frame.glsl"

#define FOG_NONE 0u
#define FOG_LINEAR 1u
#define FOG_EXPONENTIAL 2u
#define FOG_EXPONENTIAL_SQUARED 3u

layout(constant_id = 11) const uint FOG = FOG_NONE;

// `color` (linear) of a surface at `world`, seen through the frame's fog.
vec3 apply_fog(vec3 color, vec3 world) {
    if (FOG == FOG_NONE) {
        return color;
    }
    float d = length(frame.camera_position.xyz - world);
    float visibility;
    if (FOG == FOG_LINEAR) {
        visibility = clamp((frame.fog.x - d) * frame.fog.y, 0.0, 1.0);
    } else if (FOG == FOG_EXPONENTIAL) {
        visibility = exp(-frame.fog.z * d);
    } else {
        float k = frame.fog.z * d;
        visibility = exp(-k * k);
    }
    return mix(frame.fog_color.rgb, color, visibility);
}

#endif
