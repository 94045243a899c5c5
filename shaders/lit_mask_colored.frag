#version 450
// Alpha cut-out materials on meshes with vertex colours.
#define ALPHA_MASK
#define VERTEX_COLOR
#include "lit_frag.glsl"
