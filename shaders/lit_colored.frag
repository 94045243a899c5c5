#version 450
// Opaque and blended materials on meshes with vertex colours.
#define VERTEX_COLOR
#include "lit_frag.glsl"
