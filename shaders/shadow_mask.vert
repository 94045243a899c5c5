#version 450
// Cut-out shadow casters (leaves, fences): with the texture coordinate and alpha.
#define ALPHA_MASK
#include "shadow_vert.glsl"
