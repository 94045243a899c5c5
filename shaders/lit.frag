#version 450
// Opaque and blended materials on meshes without vertex colours.
#include "lit_frag.glsl"
