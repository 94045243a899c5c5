#version 450
// Opaque and blended materials.
#include "lit_frag.glsl"
