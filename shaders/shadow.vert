#version 450
// Opaque shadow casters: depth from positions alone.
#include "shadow_vert.glsl"
