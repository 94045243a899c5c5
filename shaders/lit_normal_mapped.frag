#version 450
// Normal-mapped opaque and blended materials on meshes without vertex colours.
#define NORMAL_MAP
#include "lit_frag.glsl"
